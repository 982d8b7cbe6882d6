"""The main window's file actions: New, Open, Open recent, Save, Save as and the
unsaved-changes prompt. Saving goes through the engine (``ykq_engine.save_case``: the case's
validation, then an atomic write); the recent files and the last folder live in QSettings."""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from PySide6.QtWidgets import QFileDialog, QMessageBox

import ykq_engine
from ykq_engine import Case, CaseError, wind
from ykq_engine.case import format_problem
from ykq_engine.io.atomic import WriteError, shown_path
from ykq_engine.io.casefile import read_case

from . import labels as L, settings as app_settings

MAX_RECENT = 8
FILE_FILTER = "ykq case files (*.toml);;All files (*)"


def open_error_text(path, exc) -> str:
    """The reason a case file cannot be opened, naming the file once (a long name shortened)."""
    text = str(exc) or type(exc).__name__
    shown = shown_path(path)
    return text if str(path) in text or shown in text else f"{shown}:\n{text}"


#: the note after File > New: why the curves differ from the paper case's
NEW_CASE_NOTE = (
    "New case: the paper's inputs with the method variant \u201cconsistent\u201d (the printed equations "
    f"read in one sign convention) and the wind direction \u201c{L.WIND_DIRECTIONS[wind.DEFAULT]}\u201d, "
    "so its curves differ from the paper's Table 4. The variant \u201cpaper\u201d on the Method tab "
    "reproduces Table 4.")


def defaulted_note(path, defaulted: list[str]) -> str:
    """The note after opening ``path``: the inputs the file left out, which took default values
    ("" when the file gives every input)."""
    if not defaulted:
        return ""
    return (f"Opened {Path(path).name}. Not in the file, so these took the default (paper) values: "
            + ", ".join(_DEFAULTED_TEXT.get(k, f"{k} (every key)" if "." not in k else k) for k in defaulted) + ".")


_DEFAULTED_TEXT = {"coupling": "coupling (the paper's four coupling cases)"}


def _is_file(path) -> bool:
    """``Path.is_file`` that says False for a name the system refuses (too long, no permission)."""
    try:
        return Path(path).is_file()
    except (OSError, ValueError):
        return False


def _absolute(path) -> str:
    """The file's absolute path, links followed (a loop of links or a name too long: as given)."""
    try:
        return os.path.realpath(os.path.abspath(path))
    except (OSError, ValueError):
        return str(path)


def defaulted_keys(path) -> list[str]:
    """The inputs the case file at ``path`` leaves out (``ykq_engine.io.casefile.read_case``);
    [] when it cannot be read again."""
    try:
        return read_case(path)[1]
    except (ValueError, OSError):
        return []


class FileActions:
    """The file actions of ``window`` (a ``MainWindow``: its document, status bar, the
    ``commit_pending`` of its forms and the menu ``recent_menu`` it builds)."""

    def __init__(self, window):
        self.win = window
        self.doc = window.doc

    # -- actions --------------------------------------------------------------------------
    def maybe_save(self) -> bool:
        """True when it is fine to drop the current case (saved, discarded, or unchanged)."""
        self.win.commit_pending()
        if not self.doc.modified:
            return True
        answer = QMessageBox.question(
            self.win, "Unsaved changes", "The case has unsaved changes. Save them?",
            QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Discard | QMessageBox.StandardButton.Cancel,
            QMessageBox.StandardButton.Save)
        if answer == QMessageBox.StandardButton.Save:
            return self.save()
        return answer == QMessageBox.StandardButton.Discard

    def new_case(self) -> bool:
        if not self.maybe_save():
            return False
        self.doc.reset(Case())
        self.doc.notify(NEW_CASE_NOTE)
        return True

    def open_file(self, path=None) -> bool:
        """Read the case first; only a case that could be read replaces the current one (after
        the unsaved-changes prompt). A recent file that is gone leaves the recent list."""
        self.win.commit_pending()
        if path is None:
            path, _ = QFileDialog.getOpenFileName(self.win, "Open case", self.last_dir(), FILE_FILTER)
            if not path:
                return False
        path = Path(path)
        try:
            case = ykq_engine.load_case(path)
        except (ValueError, OSError) as exc:  # CaseError is a ValueError; anything else read-related too
            if not _is_file(path):
                self.remove_recent(path)
            QMessageBox.warning(self.win, "Cannot open the case", open_error_text(path, exc))
            return False
        if not self.maybe_save():
            return False
        self.doc.reset(case, path)
        self.doc.notify(defaulted_note(path, defaulted_keys(path)))
        self.add_recent(path)
        return True

    def save(self) -> bool:
        self.win.commit_pending(keep_focus=True)
        if self.doc.path is None:
            return self.save_as()
        return self.write(self.doc.path)

    def save_as(self, path=None) -> bool:
        self.win.commit_pending(keep_focus=True)
        if path is None:
            start = str(self.doc.path) if self.doc.path else str(Path(self.last_dir()) / "case.toml")
            path, _ = QFileDialog.getSaveFileName(self.win, "Save case", start, FILE_FILTER)
            if not path:
                return False
            if not Path(path).suffix:
                path += ".toml"
        return self.write(Path(path))

    def write(self, path: Path) -> bool:
        """Save the case to ``path`` with the engine's validation and atomic writer."""
        try:
            ykq_engine.save_case(self.doc.case, path)
        except CaseError as exc:
            QMessageBox.warning(self.win, "Cannot save the case", "Correct these fields first:\n"
                                + "\n".join(format_problem(*p) for p in exc.problems))
            return False
        except (WriteError, OSError) as exc:
            text = str(exc) if str(path) in str(exc) or shown_path(path) in str(exc) else f"{shown_path(path)}: {exc}"
            QMessageBox.critical(self.win, "Cannot save the case", text)
            return False
        self.doc.mark_saved(path)
        self.add_recent(path)
        self.win.statusBar().showMessage(f"Saved {path}", 5000)
        return True

    # -- recent files and the last folder (QSettings) ------------------------------------
    def last_dir(self) -> str:
        if self.doc.path:
            return str(self.doc.path.parent)
        return str(app_settings.settings().value("lastDir", str(Path.home())))

    def recent_files(self) -> list[str]:
        value = app_settings.settings().value("recentFiles", [])
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, Iterable):
            return []  # none stored (None)
        return [str(v) for v in value]

    def add_recent(self, path: Path) -> None:
        s = app_settings.settings()
        p = _absolute(path)
        files = [p] + [f for f in self.recent_files() if f != p]
        s.setValue("recentFiles", files[:MAX_RECENT])
        s.setValue("lastDir", str(Path(p).parent))
        self.rebuild_recent()

    def remove_recent(self, path: Path) -> None:
        p = _absolute(path)
        files = self.recent_files()
        if p in files:
            app_settings.settings().setValue("recentFiles", [f for f in files if f != p])
            self.rebuild_recent()

    def rebuild_recent(self) -> None:
        menu = self.win.recent_menu
        menu.clear()
        files = self.recent_files()
        for f in files:
            act = menu.addAction(f)
            act.triggered.connect(lambda checked=False, f=f: self.open_file(f))
        menu.setEnabled(bool(files))
