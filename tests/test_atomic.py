"""ykq_engine.io.atomic: every OSError of an output path is a WriteError naming the path (one
line), and read_regular reads regular files only, never waiting on a pipe or a device."""

import errno
import os
import socket
import threading
import time
from pathlib import Path

import pytest

from ykq_engine.io import atomic
from ykq_engine.io.atomic import ReadError, WriteError, check_target, read_regular, resolve_target, write_atomic


def test_a_file_name_too_long_is_a_write_error_naming_it(tmp_path):
    """resolve_target called is_symlink() unguarded: ENAMETOOLONG came out as an OSError traceback."""
    path = tmp_path / ("a" * 300 + ".csv")
    with pytest.raises(WriteError) as err:
        write_atomic(path, b"x")
    text = str(err.value)
    assert "\n" not in text and text.endswith(": File name too long")
    assert text.startswith(f"cannot write {str(path)[:60]}") and f"({len(str(path))} characters)" in text
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("where", ["is_symlink", "stat"])
def test_a_folder_without_permission_is_a_write_error(tmp_path, monkeypatch, where):
    """As a normal user a folder without search permission makes lstat/stat fail with EACCES
    (the tests run as root, where it cannot fail: simulated)."""
    def denied(self, *a, **k):
        raise PermissionError(errno.EACCES, "Permission denied", str(self))
    monkeypatch.setattr(Path, where, denied)
    target = tmp_path / "locked" / "r.csv"
    with pytest.raises(WriteError) as err:
        resolve_target(target)
    assert str(err.value) == f"cannot write {target}: permission denied"


def test_a_folder_that_refuses_the_part_file_is_a_write_error(tmp_path, monkeypatch):
    def denied(*a, **k):
        raise PermissionError(errno.EACCES, "Permission denied")
    monkeypatch.setattr(atomic.tempfile, "mkstemp", denied)
    with pytest.raises(WriteError) as err:
        write_atomic(tmp_path / "r.csv", b"x")
    assert str(err.value) == f"cannot write {tmp_path / 'r.csv'}: permission denied"


def test_a_nul_character_in_the_name_is_a_write_error(tmp_path):
    with pytest.raises(WriteError, match="holds a NUL character"):
        write_atomic(str(tmp_path / "a\0b.csv"), b"x")


def test_check_target_names_a_missing_folder(tmp_path):
    with pytest.raises(WriteError) as err:
        check_target(tmp_path / "no" / "r.csv")
    assert str(err.value) == f"cannot write {tmp_path / 'no' / 'r.csv'}: the folder {tmp_path / 'no'} does not exist"
    assert check_target(tmp_path / "r.csv") == tmp_path / "r.csv"


@pytest.mark.parametrize("kind, message", [("fifo", "is a named pipe (FIFO), not a regular file"),
                                           ("dir", "is a folder, not a regular file"),
                                           ("socket", "is a socket, not a regular file")])
def test_read_regular_refuses_what_is_not_a_regular_file_at_once(tmp_path, kind, message):
    path = tmp_path / kind
    sock = None
    if kind == "fifo":
        os.mkfifo(path)
    elif kind == "dir":
        path.mkdir()
    else:
        sock = socket.socket(socket.AF_UNIX)
        sock.bind(str(path))
    try:
        t0 = time.monotonic()
        with pytest.raises(ReadError) as err:
            read_regular(path, 1000)
        assert str(err.value) == message and time.monotonic() - t0 < 1.0
    finally:
        if sock is not None:
            sock.close()


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom", "/dev/null"])
def test_read_regular_never_reads_a_device(device):
    """The case reader trusted st_size (0 for a device): /dev/zero grew to all memory."""
    if not os.path.exists(device):
        pytest.skip(f"no {device}")
    with pytest.raises(ReadError, match="^is a device, not a regular file$"):
        read_regular(device, 5_000_000)


def test_read_regular_checks_the_size_before_and_while_reading(tmp_path, monkeypatch):
    big = tmp_path / "big"
    big.write_bytes(b"x" * 1001)
    with pytest.raises(ReadError, match="^is larger than 1 kB$"):
        read_regular(big, 1000)
    ok = tmp_path / "ok"
    ok.write_bytes(b"y" * 1000)
    assert read_regular(ok, 1000) == b"y" * 1000
    # a file that grows after the size was looked at: read no more than the limit + 1
    real_stat = os.stat

    def small(p, *a, **k):  # st_size 10, the rest as it is
        st = real_stat(p)
        return os.stat_result((*st[:6], 10, *st[7:]))
    monkeypatch.setattr(atomic.os, "stat", small)
    with pytest.raises(ReadError, match="^is larger than 1 kB$"):
        read_regular(big, 1000)


def test_read_regular_names_missing_and_empty_paths(tmp_path):
    with pytest.raises(ReadError, match="^no such file$"):
        read_regular(tmp_path / "missing.toml", 10)
    with pytest.raises(ReadError, match=r"^no such file \(a part of its path is not a folder\)$"):
        (tmp_path / "f").write_text("x")
        read_regular(tmp_path / "f" / "x.toml", 10)
    with pytest.raises(ReadError, match=r"^no file name given \(empty path\)$"):
        read_regular("", 10)


def test_a_fifo_replacing_the_file_after_the_stat_is_not_waited_on(tmp_path, monkeypatch):
    """Between the stat and the open the file may become a FIFO: opened without waiting for a
    writer (O_NONBLOCK), then refused."""
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    regular = tmp_path / "regular"
    regular.write_text("x")
    real_stat = os.stat
    monkeypatch.setattr(atomic.os, "stat", lambda p, *a, **k: real_stat(regular))
    done = threading.Event()
    errors = []

    def read():
        try:
            read_regular(fifo, 100)
        except ReadError as exc:
            errors.append(str(exc))
        done.set()
    threading.Thread(target=read, daemon=True).start()
    assert done.wait(5.0), "read_regular waited on the FIFO"
    assert errors == ["is a named pipe (FIFO), not a regular file"]
