"""User text on its way to other programs: spreadsheets (CSV, workbook cells) and terminals.

* A CSV cell or a spreadsheet cell that starts with = + - @, a tab or a carriage return is a
  formula to Excel and LibreOffice ("CSV injection", OWASP). ``csv_cell`` prefixes such text
  with an apostrophe, which keeps it readable and makes it plain text; the workbook writer
  stores user text as text cells instead (``io.workbook_cells.text``).
* Every CSV ykq writes goes through ``csv_chunks``: records end with CR LF (RFC 4180) and a
  field holding a CR or an LF is quoted, so no program that splits records at either sees a
  record start inside a field.
* Control characters in a terminal (ESC sequences set the window title, move the cursor,
  clear the screen) are shown escaped by ``terminal``: "\\x1b" for ESC, so nothing the user
  typed into a case file acts on the terminal. ``single_line`` escapes line breaks and tabs
  too: for one-line messages, a window title, a case name or label inside a table.
* ``shorten`` keeps an echoed value to ``ECHO_CHARS`` characters (a 100 000-character value
  gives a one-line message, not a 100 kB one).
* ``line_problem`` says why a text cannot be a case name or a coupling case label (a line
  break or another control character): names and labels are single lines everywhere.
"""

from __future__ import annotations

import csv
import io
import re
from collections.abc import Iterable, Iterator

#: first characters that make a spreadsheet read a cell as a formula (OWASP)
FORMULA_START = ("=", "+", "-", "@", "\t", "\r")

#: at most this many characters of a value are echoed in a message (and of a file name longer
#: than ``ECHO_PATH_CHARS``)
ECHO_CHARS = 80
ECHO_PATH_CHARS = 200

# C0 controls except tab and newline, DEL, C1 controls; and the bidirectional overrides
_CONTROL = re.compile("[\x00-\x08\x0b-\x1f\x7f-\x9f\u202a-\u202e\u2066-\u2069]")
# the same and tab, newline and the Unicode line and paragraph separators
_NOT_ONE_LINE = re.compile("[\x00-\x1f\x7f-\x9f\u2028\u2029\u202a-\u202e\u2066-\u2069]")
# what a case name or label may not hold: every C0 and C1 control (tab, CR, LF too), DEL and the
# Unicode line and paragraph separators
_NOT_IN_A_NAME = re.compile("[\x00-\x1f\x7f-\x9f\u2028\u2029]")
_NAMED = {"\n": "a line break (\\n)", "\r": "a carriage return (\\r)", "\t": "a tab (\\t)",
          "\u2028": "a line separator (\\u2028)", "\u2029": "a paragraph separator (\\u2029)"}

#: records of a CSV file per chunk that ``csv_chunks`` yields
CSV_CHUNK_RECORDS = 20_000


def csv_cell(text: str) -> str:
    """User text for a CSV cell: prefixed with ' when a spreadsheet would take it as a formula."""
    text = str(text)
    return "'" + text if text.startswith(FORMULA_START) else text


def csv_chunks(records: Iterable[Iterable[object]], chunk: int = CSV_CHUNK_RECORDS) -> Iterator[str]:
    """The CSV text of ``records`` (the header first), in pieces of ``chunk`` records: CR LF after
    every record, a field quoted when it holds a comma, a quote, a CR or an LF. The one CSV
    writer of ykq (every ``--csv`` of the command line)."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\r\n")  # minimal quoting quotes every CR and LF then
    n = 0
    for record in records:
        writer.writerow(record)
        n += 1
        if n >= chunk:
            yield buf.getvalue()
            buf.seek(0)
            buf.truncate()
            n = 0
    if buf.tell():
        yield buf.getvalue()


def csv_document(records: Iterable[Iterable[object]]) -> str:
    """``csv_chunks`` as one text."""
    return "".join(csv_chunks(records))


def _escape(m: re.Match[str]) -> str:
    c = ord(m.group())
    if c == 0x0a:
        return "\\n"
    if c == 0x0d:
        return "\\r"
    if c == 0x09:
        return "\\t"
    return f"\\x{c:02x}" if c < 0x100 else f"\\u{c:04x}"


def terminal(text: str) -> str:
    """Text for a terminal: control characters shown as \\xNN / \\uNNNN escapes (line breaks and
    tabs kept: a table's lines)."""
    return _CONTROL.sub(_escape, str(text))


def single_line(text: str) -> str:
    """Text for one line of a terminal or a window title: ``terminal``, and line breaks and tabs
    shown as \\n, \\r, \\t."""
    return _NOT_ONE_LINE.sub(_escape, str(text))


def shorten(text: str, limit: int = ECHO_CHARS) -> str:
    """``text`` if it has at most ``limit`` characters, else its start and end around '...' with
    its length: at most ``limit`` characters of it are shown."""
    text = str(text)
    if len(text) <= limit:
        return text
    tail = max(1, limit // 6)
    return f"{text[:limit - tail - 3]}...{text[-tail:]} ({len(text)} characters)"


def line_problem(text: str) -> str | None:
    """Why ``text`` cannot be a case name or label (a line break, a tab or another control
    character, naming the first and where it is); None when it is a single line."""
    m = _NOT_IN_A_NAME.search(str(text))
    if m is None:
        return None
    c = m.group()
    what = _NAMED.get(c) or f"the control character \\x{ord(c):02x}"
    return f"must be a single line without control characters: character {m.start() + 1} is {what}"
