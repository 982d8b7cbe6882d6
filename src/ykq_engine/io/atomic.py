"""Atomic file writes (the CLI, the report and the GUI's Save): the data goes to a temporary
file beside the target, is flushed to disk, then renamed over the target in one step, so a
crash or a full disk never leaves a half-written file and an existing file stays intact until
the new one is complete. And the one rule of what ykq reads: regular files only
(``read_regular``).

Write rules (docs/files.md):

* an empty path is refused;
* a symbolic link is written through: the file it points to is replaced, the link stays;
* a target that exists and is not a regular file (a folder, a FIFO, a device) is refused;
* a read-only target is refused unless ``force=True``;
* every other reason the system gives (a name too long, a folder without permission) is a
  ``WriteError`` naming the file, never another exception;
* the temporary file is ``.NAME.<pid>.<random>.part`` beside the target; part files of the
  same target left by a writer that no longer runs (killed during a write) are removed on the
  next write.
"""

from __future__ import annotations

import contextlib
import os
import stat
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import BinaryIO, TypeAlias

from .safe_text import ECHO_PATH_CHARS, shorten

#: a file name as the writers and ``read_regular`` take it: a text or a path object
StrPath: TypeAlias = str | os.PathLike[str]

#: part files of a dead writer are recognised by their process id (POSIX); elsewhere by age
STALE_PART_AGE_S = 3600.0


class WriteError(OSError):
    """A file could not be written; the message names the file and the reason."""


class ReadError(OSError):
    """A file could not be read (``read_regular``); the message says why, without the file's
    name (the caller names it)."""


def shown_path(path: object) -> str:
    """A file name as a message shows it: whole up to ``ECHO_PATH_CHARS`` characters."""
    return shorten(os.fspath(path) if isinstance(path, (str, os.PathLike)) else str(path), ECHO_PATH_CHARS)


def file_kind(mode: int) -> str:
    """What a file that is not a regular file is, for a message: "a folder", "a named pipe (FIFO)"..."""
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a named pipe (FIFO)"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def _reason(exc: OSError) -> str:
    if isinstance(exc, PermissionError):
        return "permission denied"
    return exc.strerror or str(exc) or type(exc).__name__


def resolve_target(path: StrPath | None, force: bool = False) -> Path:
    """The file a write to ``path`` replaces, after the rules above; WriteError if refused."""
    if path is None or not str(path).strip():
        raise WriteError("cannot write: no file name given (empty path)")
    target = Path(path)
    try:
        if target.is_symlink():
            target = Path(os.path.realpath(target))
        st = target.stat()
    except FileNotFoundError:
        st = None
    except OSError as exc:  # a name too long, a folder without permission, a loop of links
        raise WriteError(f"cannot write {shown_path(target)}: {_reason(exc)}") from exc
    except ValueError as exc:  # a NUL character in the name
        raise WriteError(f"cannot write {shown_path(target)}: the file name holds a NUL character") from exc
    if st is not None:
        if stat.S_ISDIR(st.st_mode):
            raise WriteError(f"cannot write {shown_path(target)}: it is a folder")
        if not stat.S_ISREG(st.st_mode):
            raise WriteError(f"cannot write {shown_path(target)}: it is {file_kind(st.st_mode)}, "
                             "not a regular file")
        if not force and not st.st_mode & (stat.S_IWUSR | stat.S_IWGRP | stat.S_IWOTH):
            raise WriteError(f"cannot write {shown_path(target)}: the file is read-only (make it writable first)")
    return target


def check_target(path: StrPath | None, force: bool = False) -> Path:
    """``resolve_target`` and the folder it goes to exists: what ``write_atomic`` checks before
    it writes, for a caller that checks its output paths before a long computation."""
    target = resolve_target(path, force)
    folder = target.parent if str(target.parent) else Path(".")
    try:
        is_dir = folder.is_dir()
    except (OSError, ValueError) as exc:
        raise WriteError(f"cannot write {shown_path(target)}: the folder {shown_path(folder)} cannot be "
                         f"read ({_reason(exc) if isinstance(exc, OSError) else exc})") from exc
    if not is_dir:
        raise WriteError(f"cannot write {shown_path(target)}: the folder {shown_path(folder)} does not exist")
    return target


def write_atomic(path: StrPath | None, data: bytes | None = None, writer: Callable[[BinaryIO], object] | None = None,
                 force: bool = False) -> Path:
    """Write ``data`` (or call ``writer(fileobj)``) atomically to ``path``; returns the file
    written (the target of a symbolic link)."""
    target = check_target(path, force)
    folder = target.parent if str(target.parent) else Path(".")
    remove_stale_parts(target)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.{os.getpid()}.", suffix=".part", dir=folder)
    except OSError as exc:  # no permission for the folder, a name too long, a full disk
        raise WriteError(f"cannot write {shown_path(target)}: {_reason(exc)}") from exc
    try:
        with os.fdopen(fd, "wb") as fh:
            if writer is not None:
                writer(fh)
            else:
                assert data is not None, "write_atomic needs data or a writer"
                fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        try:
            mode = target.stat().st_mode & 0o777
        except OSError:
            mode = 0o666 & ~_umask()  # a new file
        with contextlib.suppress(OSError):
            os.chmod(tmp, mode)
        os.replace(tmp, target)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, WriteError):
            raise
        if isinstance(exc, PermissionError):
            raise WriteError(f"cannot write {shown_path(target)}: permission denied or the file is open "
                             "in another program") from exc
        if isinstance(exc, OSError):
            raise WriteError(f"cannot write {shown_path(target)}: {_reason(exc)}") from exc
        raise
    return target


def remove_stale_parts(target: Path) -> list[Path]:
    """Remove the part files of ``target`` whose writer no longer runs; returns them."""
    folder = target.parent if str(target.parent) else Path(".")
    removed: list[Path] = []
    try:
        candidates = list(folder.glob(f".{_glob_escape(target.name)}.*.part"))
    except OSError:
        return removed
    for part in candidates:
        if _writer_gone(part, target.name):
            try:
                part.unlink()
                removed.append(part)
            except OSError:
                pass
    return removed


def _writer_gone(part: Path, name: str) -> bool:
    middle = part.name[len(name) + 2:-len(".part")]  # "<pid>.<random>" (or "<random>": old)
    pid_text = middle.split(".", 1)[0]
    if os.name == "posix" and pid_text.isdigit():
        pid = int(pid_text)
        if pid == os.getpid():
            return False
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return True
        except OSError:  # exists, owned by someone else
            return False
        return False
    try:
        return time.time() - part.stat().st_mtime > STALE_PART_AGE_S
    except OSError:
        return False


def _glob_escape(name: str) -> str:
    return "".join(f"[{c}]" if c in "*?[]" else c for c in name)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


# --------------------------------------------------------------------------------------------
# reading: regular files only
# --------------------------------------------------------------------------------------------

_READ_FLAGS = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0) | getattr(os, "O_BINARY", 0)


def read_regular(path: StrPath, max_bytes: int) -> bytes:
    """The bytes of the regular file ``path``, at most ``max_bytes``; ReadError (its message
    without the file's name) for an empty name, a file that is missing, not a regular file (a
    folder, a named pipe, a device, a socket: refused at once, never read), larger than
    ``max_bytes`` (checked before reading, and again while reading: a file that grows) or that
    cannot be read. A named pipe is opened without waiting for a writer."""
    name = os.fspath(path) if isinstance(path, (str, os.PathLike)) else str(path)
    if not str(name).strip():
        raise ReadError("no file name given (empty path)")
    try:
        st = os.stat(name)
        if not stat.S_ISREG(st.st_mode):
            raise ReadError(_not_regular(st.st_mode))
        if st.st_size > max_bytes:
            raise ReadError(_too_large(max_bytes))
        fd = os.open(name, _READ_FLAGS)
    except ReadError:
        raise
    except FileNotFoundError as exc:
        raise ReadError("no such file") from exc
    except NotADirectoryError as exc:
        raise ReadError("no such file (a part of its path is not a folder)") from exc
    except OSError as exc:
        raise ReadError(f"cannot be read ({_reason(exc)})") from exc
    except ValueError as exc:  # a NUL character in the name
        raise ReadError("cannot be read (the file name holds a NUL character)") from exc
    try:
        st = os.fstat(fd)  # the file opened: it may have been replaced since the stat
        if not stat.S_ISREG(st.st_mode):
            raise ReadError(_not_regular(st.st_mode))
        chunks, size = [], 0
        while size <= max_bytes:
            block = os.read(fd, min(1 << 20, max_bytes + 1 - size))
            if not block:
                break
            chunks.append(block)
            size += len(block)
        if size > max_bytes:
            raise ReadError(_too_large(max_bytes))
        return b"".join(chunks)
    except ReadError:
        raise
    except OSError as exc:
        raise ReadError(f"cannot be read ({_reason(exc)})") from exc
    finally:
        os.close(fd)


def _not_regular(mode: int) -> str:
    kind = file_kind(mode)
    return f"is {kind}, not a regular file" if kind != "not a regular file" else "is not a regular file"


def _too_large(max_bytes: int) -> str:
    size = f"{max_bytes / 1_000_000:g} MB" if max_bytes >= 1_000_000 else f"{max_bytes / 1000:g} kB"
    return f"is larger than {size}"
