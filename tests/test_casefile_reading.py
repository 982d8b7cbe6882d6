"""ykq_engine.io.casefile: only regular files are read as case files (a device, a named pipe, a
socket or a folder is refused by name at once), the size is capped before parsing, and a case
name or coupling case label must be a single line."""

import os
import socket
import threading
import time
from pathlib import Path

import pytest

import ykq_engine
from ykq_engine.io.casefile import MAX_CASE_FILE_BYTES, loads_case

EXAMPLE = Path(__file__).parents[1] / "examples" / "paper_ks_r150.toml"


def _refusal(path, timeout=5.0) -> str:
    """The one problem of load_case(path), which must come within ``timeout``."""
    out = []

    def load():
        try:
            ykq_engine.load_case(path)
            out.append("loaded")
        except ykq_engine.CaseError as exc:
            out.append(str(exc))
        except BaseException as exc:  # a MemoryError, anything else: the test fails on it
            out.append(f"{type(exc).__name__}: {exc}")
    t = threading.Thread(target=load, daemon=True)
    t.start()
    t.join(timeout)
    assert out, f"load_case({path}) did not return within {timeout} s"
    return out[0]


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom"])
def test_a_device_is_refused_without_reading_it(device):
    """/dev/zero grew to all memory and ended in a MemoryError; /dev/urandom never ended."""
    if not os.path.exists(device):
        pytest.skip(f"no {device}")
    assert _refusal(device) == f"{device}: is a device, not a regular file"


def test_a_fifo_is_refused_at_once(tmp_path):
    """A FIFO hung for ever (waiting for a writer)."""
    fifo = tmp_path / "case.toml"
    os.mkfifo(fifo)
    t0 = time.monotonic()
    assert _refusal(fifo) == f"{fifo}: is a named pipe (FIFO), not a regular file"
    assert time.monotonic() - t0 < 1.0


def test_a_folder_and_a_socket_are_refused_by_name(tmp_path):
    assert _refusal(tmp_path) == f"{tmp_path}: is a folder, not a case file"
    path = tmp_path / "sock"
    s = socket.socket(socket.AF_UNIX)
    s.bind(str(path))
    try:
        assert _refusal(path) == f"{path}: is a socket, not a regular file"
    finally:
        s.close()


def test_the_size_is_checked_before_parsing(tmp_path):
    big = tmp_path / "big.toml"
    big.write_bytes(EXAMPLE.read_bytes() + b"\n#" + b"x" * MAX_CASE_FILE_BYTES)
    assert _refusal(big) == f"{big}: is larger than 5 MB: not a case file"


def test_an_empty_file_name_says_so():
    """``sweep ""`` said ": .: cannot be read" (Path("") is the working folder)."""
    for name in ("", "  "):
        with pytest.raises(ykq_engine.CaseError) as err:
            ykq_engine.load_case(name)
        assert str(err.value) == "case file: no file name given (empty path)"


def test_a_file_that_is_not_utf8_names_the_byte(tmp_path):
    f = tmp_path / "latin1.toml"
    f.write_bytes(b'name = "Wagen \xfc"\n')
    assert _refusal(f) == f"{f}: is not UTF-8 text (byte 15 is 0xfc): not a case file"


@pytest.mark.parametrize("toml_value, key, shown, what", [
    ('"x\\nverdict: PASS (forged)"', "name", "'x\\nverdict: PASS (forged)'", "a line break (\\n)"),
    ('"x\\u001b]0;pwned\\u0007"', "name", "'x\\x1b]0;pwned\\x07'", "the control character \\x1b"),
])
def test_a_name_with_a_line_break_or_a_control_character_is_refused(tmp_path, toml_value, key, shown, what):
    f = tmp_path / "c.toml"
    f.write_text(EXAMPLE.read_text().replace('name = "Ks flat wagon, R = 150 m (paper, Table 4)"',
                                             f"name = {toml_value}", 1))
    assert _refusal(f) == f"{key} = {shown}: must be a single line without control characters: character 2 is {what}"


def test_a_label_with_a_carriage_return_is_refused_naming_its_key():
    text = EXAMPLE.read_text().replace('label = "without buffing/draw-gear moment"',
                                       'label = "harmless\\r=cmd|\' /C calc\'!A0"', 1)
    with pytest.raises(ykq_engine.CaseError) as err:
        loads_case(text, "c.toml")
    assert err.value.problems[0][0] == "coupling[1].label"
    assert str(err.value) == ("coupling[1].label = \"harmless\\r=cmd|' /C calc'!A0\": must be a single line "
                              "without control characters: character 9 is a carriage return (\\r)")


def test_save_refuses_what_load_would_refuse(tmp_path):
    from dataclasses import replace
    case = replace(ykq_engine.paper_case(), name="two\nlines")
    with pytest.raises(ykq_engine.CaseError) as err:
        ykq_engine.save_case(case, tmp_path / "c.toml")
    assert err.value.problems[0][0] == "name"
    assert not (tmp_path / "c.toml").exists()


def test_a_regular_case_file_and_a_link_to_it_still_load(tmp_path):
    link = tmp_path / "link.toml"
    link.symlink_to(EXAMPLE)
    assert ykq_engine.load_case(link) == ykq_engine.load_case(EXAMPLE)
