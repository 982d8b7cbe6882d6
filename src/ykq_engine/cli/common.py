"""What the commands of ``ykq-engine`` (``cli``) share: standard output and error (a problem
a line, control characters escaped), the progress of a long run on a terminal, the time budget
of a computation, the case file read with its problems named after it, and the output files,
checked before anything is computed and written atomically.
"""

from __future__ import annotations

import contextlib
import os
import re
import sys
import time
from collections.abc import Callable, Iterable
from dataclasses import replace
from pathlib import Path
from types import TracebackType
from typing import BinaryIO, TextIO

from .. import columns
from ..case import _MISSING, Case, CaseError, show_value
from ..io.atomic import StrPath, WriteError, check_target, shown_path, write_atomic
from ..io.casefile import read_case
from ..io.safe_text import ECHO_PATH_CHARS, shorten, single_line, terminal
from ..problems import Problem

#: besides a run's size (``cli.study.MAX_STUDY_WORK`` and the other limits): what an equilibrium
#: costs depends on the case too (a wheelbase of 2 m: 25-70 times what one of 9 m does), so the
#: computation of one run (a sweep, a study) is also bounded in time: a study whose first steps
#: show that it would take longer, or any computation still running after COMPUTE_BUDGET_S, is
#: stopped with a message (exit 2)
COMPUTE_BUDGET_S = 12.0
#: a run longer than this shows its progress on standard error (a terminal only)
PROGRESS_AFTER_S = 1.0


# --------------------------------------------------------------------------------------------
# standard output and error, progress, the time budget
# --------------------------------------------------------------------------------------------

class _OutputError(Exception):
    """Standard output cannot be written (closed, disk full)."""


def _error(message: str) -> None:
    """One line on stderr, user text escaped (line breaks too); silent when stderr itself is gone."""
    try:
        if sys.stderr is not None:
            sys.stderr.write(single_line(f"ykq-engine: {message}") + "\n")
            sys.stderr.flush()
    except (OSError, ValueError):
        pass


def _out(text: str, escape: bool = True) -> None:
    """Write to standard output now (flushed), control characters escaped; ``escape`` False:
    data (CSV) written as it is, as bytes when the stream has a buffer (no newline translation)."""
    if sys.stdout is None:
        raise _OutputError("standard output is closed")
    try:
        if escape:
            sys.stdout.write(terminal(text))
        elif getattr(sys.stdout, "buffer", None) is not None:
            sys.stdout.flush()
            sys.stdout.buffer.write(text.encode("utf-8"))
        else:
            sys.stdout.write(text)
        sys.stdout.flush()
    except BrokenPipeError:
        raise
    except (OSError, ValueError) as exc:
        reason = getattr(exc, "strerror", None) or str(exc)
        raise _OutputError(reason) from exc


def _note(message: str) -> None:
    """A confirmation on stderr (stdout may carry the CSV)."""
    _error(message)


class _Progress:
    """Progress of a long run on standard error ("ykq-engine: study 40 % ..."), one line
    rewritten in place, only on a terminal and only once the run has taken ``PROGRESS_AFTER_S``;
    ``end`` clears it."""

    def __init__(self, what: str, stream: TextIO | None = None):
        self.what = what
        self.stream = sys.stderr if stream is None else stream
        self.start = time.monotonic()
        self.shown = False
        self.last = 0.0
        try:
            self.on = self.stream is not None and self.stream.isatty()
        except (OSError, ValueError, AttributeError):
            self.on = False

    def __call__(self, done: int, total: int) -> bool:
        now = time.monotonic()
        if self.on and now - self.start >= PROGRESS_AFTER_S and (now - self.last >= 0.2 or done >= total):
            self.last = now
            percent = 100.0 * done / total if total else 100.0
            self._write(f"\rykq-engine: {self.what} {percent:3.0f} % ({done} of {total})\x1b[K")
            self.shown = True
        return True

    def note(self, text: str) -> None:
        """One line of progress now (a step that reports none, the workbook), on a terminal."""
        if self.on:
            self._write(f"\rykq-engine: {text}\x1b[K")
            self.shown = True

    def end(self) -> None:
        if self.shown:
            self._write("\r\x1b[K")
            self.shown = False

    def _write(self, text: str) -> None:
        try:
            self.stream.write(text)
            self.stream.flush()
        except (OSError, ValueError):
            self.on = False


class RunTooLong(Exception):
    """A computation beyond ``COMPUTE_BUDGET_S``; the message says what and what to reduce."""


class _Budget:
    """At most ``seconds`` of computing: then the main thread is interrupted (as by Ctrl-C,
    ``_thread.interrupt_main``) and ``main`` reports ``message`` instead of "interrupted"."""

    active: _Budget | None = None  # the budget that expired (main reads it)

    def __init__(self, seconds: float, message: str):
        import threading
        self.seconds, self.message = seconds, message
        self.expired = False
        self._lock = threading.Lock()
        self._timer = threading.Timer(seconds, self._expire)
        self._timer.daemon = True
        self._running = False

    def _expire(self) -> None:
        import _thread
        with self._lock:
            if not self._running:
                return
            self.expired = True
            _Budget.active = self
        _thread.interrupt_main()

    def __enter__(self) -> _Budget:
        _Budget.active = None
        self._running = True
        self._timer.start()
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        with self._lock:
            self._running = False
        self._timer.cancel()
        if exc_type is KeyboardInterrupt and self.expired:
            raise RunTooLong(self.message) from None


def _stream(chunks: Iterable[str], total: int, what: str, escape: bool) -> None:
    """Write text pieces to standard output as they come, with progress on a terminal stderr
    (not when standard output is that terminal too: the table is the progress then)."""
    progress = _Progress(what)
    with contextlib.suppress(OSError, ValueError):
        progress.on = progress.on and not _is_tty(sys.stdout)
    try:
        for k, chunk in enumerate(chunks, 1):
            _out(chunk, escape=escape)
            progress(k, max(total, k))
    finally:
        progress.end()


def _is_tty(stream: TextIO | None) -> bool:
    try:
        return stream is not None and stream.isatty()
    except (OSError, ValueError, AttributeError):
        return False


def _unit(q: columns.Quantity) -> str:
    """A column's unit in a text table's header: "[kN]"; empty for a quantity without a unit."""
    return f"[{q.unit}]" if q.unit else ""


# --------------------------------------------------------------------------------------------
# problems as one line each
# --------------------------------------------------------------------------------------------

_UNINDEXED_COUPLING = re.compile(r"did you mean coupling\.(\w+)\?")
_LONG_WORD = re.compile(rf"\S{{{ECHO_PATH_CHARS + 1},}}")


def problem_line(key: object, value: object, message: object, key_chars: int | None = None) -> str:
    """One problem as one line: "key = value: message" (``case.format_problem``) with the key
    and the value at most ``io.safe_text.ECHO_CHARS`` characters, every line break escaped, and a
    suggested key that a case cannot have (``coupling.force_kN``) given with its case number."""
    text = str(message)
    text = _UNINDEXED_COUPLING.sub(lambda m: f"did you mean coupling[1].{m.group(1)}? a coupling case's input "
                                   "names its case: coupling[1], coupling[2], ...", text)
    text = _LONG_WORD.sub(lambda m: shorten(m.group(), ECHO_PATH_CHARS), single_line(text))
    head = shorten(single_line(str(key)), *(() if key_chars is None else (key_chars,)))
    if value is not _MISSING:
        head += " = " + shorten(single_line(show_value(value)))
    return f"{head}: {text}"


def _print_problems(exc: CaseError) -> None:
    path = getattr(exc, "path", None)
    named = path is not None and str(path).strip()
    for key, value, message in exc.problems:
        if named and key in (str(path), shown_path(path)):  # a problem of the file itself
            _error(problem_line(shown_path(path), value, message, ECHO_PATH_CHARS))
        else:
            line = problem_line(key, value, message)
            _error(f"{shown_path(path)}: {line}" if named else line)


# --------------------------------------------------------------------------------------------
# the case file, its problems named after it
# --------------------------------------------------------------------------------------------

class _FileCaseError(CaseError):
    """Problems of a case file: each line is printed after the file's name."""

    def __init__(self, path: str, problems: Iterable[Problem | tuple[str, object, str]]):
        super().__init__(problems)
        self.path = path


def load_case_named(path: StrPath) -> Case:
    """``load_case``; its problems say which file they are in ("FILE: key = value: message").
    Inputs the file leaves out are named on stderr (they take their defaults)."""
    return read_case_named(path)[0]


def read_case_named(path: StrPath) -> tuple[Case, list[str]]:
    """``load_case_named`` and the inputs the file leaves out (``io.casefile.read_case``)."""
    try:
        case, defaulted = read_case(path)
    except CaseError as exc:
        raise _FileCaseError(str(path), exc.problems) from exc
    if defaulted:
        _note(f"{shown_path(path)}: not in the file, defaults taken for: " + ", ".join(defaulted))
    return case, defaulted


def _one_line_texts(case: Case) -> Case:
    """The case with its name and labels as single lines (``io.safe_text.single_line``), for text
    that goes to the terminal whole (``assessment.verdict_text``): a line break in a name never
    forges a line. A case read from a file has single-line texts already (``io.casefile``)."""
    name, labels = single_line(case.name), [single_line(c.label) for c in case.couplings]
    if name == case.name and labels == [c.label for c in case.couplings]:
        return case
    couplings = tuple(replace(c, label=lab) for c, lab in zip(case.couplings, labels, strict=True))
    return replace(case, name=name, couplings=couplings)


# --------------------------------------------------------------------------------------------
# output files: checked before anything is computed
# --------------------------------------------------------------------------------------------

def _same_file(a: StrPath, b: StrPath) -> bool:
    try:
        return os.path.samefile(a, b)
    except (OSError, ValueError):
        try:
            return os.path.normcase(os.path.realpath(a)) == os.path.normcase(os.path.realpath(b))
        except (OSError, ValueError):
            return False


def check_outputs(outputs: Iterable[tuple[str, str | None]], inputs: Iterable[tuple[str, StrPath | None]]) -> None:
    """Refuse (WriteError, one line) an output path that ``io.atomic.check_target`` refuses, that is
    one of the ``inputs`` (after following symbolic links: a file written there would replace
    the input) or that another option names too. ``outputs``: (option, path or None or '-');
    ``inputs``: (what, path)."""
    targets: list[tuple[str, str, Path]] = []
    for option, path in outputs:
        if path is None or path == "-":
            continue
        target = check_target(path)
        for what, source in inputs:
            if source is not None and _same_file(target, source):
                raise WriteError(f"cannot write {shown_path(path)} ({option}): it is the {what} this run reads; "
                                 "give another file name")
        for other, _other_path, other_target in targets:
            if _same_file(target, other_target) or os.path.abspath(target) == os.path.abspath(other_target):
                raise WriteError(f"cannot write {shown_path(path)}: {other} and {option} name the same file")
        targets.append((option, path, target))


def _case_inputs(path: StrPath, case: Case | None = None) -> list[tuple[str, StrPath]]:
    """The files a run of the case file ``path`` reads: the case file and the profile files of
    its wheel/rail pair."""
    out: list[tuple[str, StrPath]] = [("case file", path)]
    pair = case.contact.profile if case is not None else None
    for kind in ("wheel", "rail"):
        file = getattr(getattr(pair, kind, None), "path", None)
        if file:
            out.append((f"{kind} profile file", file))
    return out


def _write_text_file(path: StrPath, chunks: Iterable[str], what: str, progress: _Progress | None = None,
                     total: int = 0) -> None:
    """Write the text ``chunks`` (an iterable of str) atomically to ``path`` and confirm it."""
    def writer(fh: BinaryIO) -> None:
        for k, chunk in enumerate(chunks, 1):
            fh.write(chunk.encode("utf-8"))
            if progress is not None:
                progress(k, max(total, k))
    try:
        written = write_atomic(path, writer=writer)
    finally:
        if progress is not None:
            progress.end()
    _note(f"{what} written to {written}")


def _write_workbook(write: Callable[..., Path], result: object, path: StrPath, case_file: StrPath) -> None:
    """A workbook, with a note on a terminal while it is built (openpyxl reports no progress)."""
    progress = _Progress("writing the workbook")
    progress.note("writing the workbook ...")
    try:
        written = write(result, path, case_file=case_file)
    finally:
        progress.end()
    _note(f"workbook written to {written}")
