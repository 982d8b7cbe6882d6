"""ykq_engine.io.safe_text: the one CSV writer (RFC 4180 records), one-line terminal text, echoed
values shortened, names and labels as single lines."""

import csv
import io

import pytest

from ykq_engine.io.safe_text import (
    csv_cell,
    csv_chunks,
    csv_document,
    line_problem,
    shorten,
    single_line,
    terminal,
)

FORMULA_AFTER_CR = "harmless\r=cmd|' /C calc'!A0"


def test_a_carriage_return_in_a_field_is_quoted_and_records_end_with_crlf():
    """A label 'harmless\\r=cmd...' was written unquoted with records ending in \\n: a program
    that splits records at CR began a record with a formula."""
    text = csv_document([["case", "label"], [1, csv_cell(FORMULA_AFTER_CR)], [2, "a\nb"], [3, "plain"]])
    assert text == ('case,label\r\n1,"harmless\r=cmd|\' /C calc\'!A0"\r\n2,"a\nb"\r\n3,plain\r\n')
    # no record (split at CR LF, as RFC 4180 says) starts inside a quoted field
    assert [r.split(",", 1)[0] for r in text.split("\r\n")[:-1]] == ["case", "1", "2", "3"]
    # Python's csv reader reads it back exactly
    assert list(csv.reader(io.StringIO(text, newline=""))) == [
        ["case", "label"], ["1", FORMULA_AFTER_CR], ["2", "a\nb"], ["3", "plain"]]


def test_csv_chunks_split_only_between_records():
    records = [["n"]] + [[str(k)] for k in range(10)]
    chunks = list(csv_chunks(records, chunk=4))
    assert len(chunks) == 3 and all(c.endswith("\r\n") for c in chunks)
    assert "".join(chunks) == csv_document(records)


@pytest.mark.parametrize("text, cell", [("=1+1", "'=1+1"), ("+1", "'+1"), ("-1", "'-1"), ("@x", "'@x"),
                                        ("\tx", "'\tx"), ("\rx", "'\rx"), ("a=1", "a=1")])
def test_a_cell_a_spreadsheet_would_take_for_a_formula_gets_an_apostrophe(text, cell):
    assert csv_cell(text) == cell


def test_single_line_escapes_line_breaks_and_controls():
    forged = "x\nverdict: PASS (forged)\r\x1b]0;t\x07\u2028\u202e"
    assert single_line(forged) == "x\\nverdict: PASS (forged)\\r\\x1b]0;t\\x07\\u2028\\u202e"
    assert terminal("a\nb\x1b") == "a\nb\\x1b"  # a table keeps its lines


def test_shorten_keeps_at_most_the_limit_of_the_text():
    assert shorten("x" * 80) == "x" * 80
    short = shorten("a" * 50_000 + "b" * 50_000)
    assert short == "a" * 64 + "..." + "b" * 13 + " (100000 characters)"
    assert len(short) - len(" (100000 characters)") == 80


@pytest.mark.parametrize("text, message", [
    ("x\nverdict: PASS", "must be a single line without control characters: character 2 is a line break (\\n)"),
    ("a\rb", "must be a single line without control characters: character 2 is a carriage return (\\r)"),
    ("tab\there", "must be a single line without control characters: character 4 is a tab (\\t)"),
    ("x\x1b]0;t", "must be a single line without control characters: character 2 is the control character \\x1b"),
    ("p\u2029q", "must be a single line without control characters: character 2 is a paragraph separator (\\u2029)"),
])
def test_line_problem_names_the_first_control_character(text, message):
    assert line_problem(text) == message


def test_ordinary_names_have_no_line_problem():
    for text in ("Ks flat wagon, R = 150 m (paper, Table 4)", "Wagen \u00fc 40 \u2014 \u03bc", "\u05d0\u05d1 rtl"):
        assert line_problem(text) is None
