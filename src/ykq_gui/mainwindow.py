"""The main window: forms on the left; the two diagrams and the Table 4 results on the right.

Every committed edit becomes one undoable command on the ``CaseDocument``; the document's
``changed`` signal refreshes the forms and asks the ``Computer`` for a new sweep, whose result
redraws plots and table. An invalid case marks its fields and leaves the last valid result on
screen, marked stale."""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QByteArray, QDeadlineTimer, QEventLoop, QSaveFile, Qt, QTimer
from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import (QSizePolicy, QApplication, QFileDialog, QLabel, QMainWindow, QMessageBox, QSplitter,
                               QVBoxLayout, QWidget)

import ykq_engine
from ykq_engine import Case
from ykq_engine.case import format_problem

from . import settings as app_settings
from .compute import Computer
from .document import CaseDocument
from .forms import CaseForms
from .plots import ResultPlots
from .results_table import ResultsTable

MAX_RECENT = 8


def _mtime_ns(path) -> int | None:
    try:
        return Path(path).stat().st_mtime_ns
    except OSError:
        return None


def open_error_text(path, exc) -> str:
    """The reason a case file cannot be opened, naming the file once."""
    text = str(exc) or type(exc).__name__
    return text if str(path) in text else f"{path}:\n{text}"

FILE_FILTER = "ykq case files (*.toml);;All files (*)"

STYLE = """
*[invalid="true"] { border: 2px solid #c62828; background-color: #ffebee; }
QLabel[derived="true"] { color: #37474f; }
QLabel#problems { color: #b71c1c; }
"""


class MainWindow(QMainWindow):
    def __init__(self, case: Case | None = None, path=None, parent=None):
        """The window on ``case`` (default: the paper's case); ``path`` is the file it was read
        from (title, Save, recent files)."""
        super().__init__(parent)
        self.setObjectName("ykq.main")
        self.setStyleSheet(STYLE)
        self.doc = CaseDocument(case if case is not None else ykq_engine.paper_case(), self)
        self.doc.path = Path(path) if path is not None else None
        self.result = None  # last valid SweepResult
        self.problems: list = []
        self.error: str | None = None

        self.forms = CaseForms(self)
        self.problems_label = QLabel(self)
        self.problems_label.setObjectName("problems")
        self.problems_label.setWordWrap(True)
        self.problems_label.setTextInteractionFlags(Qt.TextSelectableByMouse)
        self.problems_label.setContentsMargins(6, 4, 6, 8)  # wrapped lines must not touch the edge
        self.problems_label.setSizePolicy(QSizePolicy.Preferred, QSizePolicy.Minimum)
        self.problems_label.hide()
        left = QWidget(self)
        lv = QVBoxLayout(left)
        lv.setContentsMargins(0, 0, 0, 0)
        lv.addWidget(self.forms, 1)
        lv.addWidget(self.problems_label)

        self.plots = ResultPlots(self)
        self.table = ResultsTable(self)
        self.right = QSplitter(Qt.Vertical, self)
        self.right.setObjectName("splitter.right")
        self.right.addWidget(self.plots)
        self.right.addWidget(self.table)
        self.right.setStretchFactor(0, 3)
        self.right.setStretchFactor(1, 2)
        self.main_split = QSplitter(Qt.Horizontal, self)
        self.main_split.setObjectName("splitter.main")
        self.main_split.addWidget(left)
        self.main_split.addWidget(self.right)
        self.main_split.setStretchFactor(0, 0)
        self.main_split.setStretchFactor(1, 1)
        self.setCentralWidget(self.main_split)

        self.computer = Computer(self)
        self.computer.finished.connect(self._computed)
        self.forms.edited.connect(self._edited)
        self.forms.presetRequested.connect(self.doc.apply_preset)
        self.forms.addRequested.connect(self.doc.add_coupling)
        self.forms.removeRequested.connect(self.doc.remove_coupling)
        self.forms.profileRequested.connect(self.doc.set_profile)
        self.forms.profileError.connect(lambda msg: QMessageBox.warning(self, "Wheel profile", msg))
        self.doc.changed.connect(self._case_changed)
        self.doc.pathChanged.connect(self._update_title)
        self.doc.undo_stack.cleanChanged.connect(self._update_title)

        self._build_menus()
        if self.doc.path is not None:
            self._add_recent(self.doc.path)
        self.statusBar().showMessage("Ready")
        self._restore_settings()
        self._case_changed()
        self._update_title()

    # -- menus ----------------------------------------------------------------------------
    def _action(self, menu, text, slot, shortcut=None, name=None, tip=None) -> QAction:
        act = QAction(text, self)
        if shortcut is not None:
            act.setShortcut(shortcut)
        if name:
            act.setObjectName(name)
        if tip:
            act.setStatusTip(tip)
        act.triggered.connect(lambda checked=False: slot())
        menu.addAction(act)
        return act

    def _build_menus(self) -> None:
        m = self.menuBar().addMenu("&File")
        self._action(m, "&New", self.new_case, QKeySequence.New, "action.new")
        self._action(m, "&Open\u2026", self.open_file, QKeySequence.Open, "action.open")
        self.recent_menu = m.addMenu("Open &recent")
        self.recent_menu.setObjectName("menu.recent")
        self._action(m, "&Save", self.save, QKeySequence.Save, "action.save")
        self._action(m, "Save &as\u2026", self.save_as, QKeySequence.SaveAs, "action.save_as")
        m.addSeparator()
        self._action(m, "Export Y\u2081 plot (PNG/SVG)\u2026", lambda: self.export_plot("Y1"), None,
                     "action.export_y1")
        self._action(m, "Export Y/Q plot (PNG/SVG)\u2026", lambda: self.export_plot("YQ"), None,
                     "action.export_yq")
        self._action(m, "Export &Excel workbook\u2026", self.export_excel, None, "action.export_excel")
        m.addSeparator()
        self._action(m, "&Quit", self.close, QKeySequence.Quit, "action.quit")
        e = self.menuBar().addMenu("&Edit")
        self.undo_action = self.doc.undo_stack.createUndoAction(self, "&Undo")
        self.undo_action.setShortcut(QKeySequence.Undo)
        self.redo_action = self.doc.undo_stack.createRedoAction(self, "&Redo")
        self.redo_action.setShortcut(QKeySequence.Redo)
        e.addAction(self.undo_action)
        e.addAction(self.redo_action)
        e.addSeparator()
        self._action(e, "&Copy results table", self.table.copy, None, "action.copy_table")
        h = self.menuBar().addMenu("&Help")
        self._action(h, "&About ykq", self._about, None, "action.about")
        self._rebuild_recent()

    def _about(self) -> None:
        QMessageBox.about(self, "About ykq", f"<b>ykq</b> {ykq_engine.__version__}<br>Guiding force Y and "
                          "derailment quotient Y/Q of a two-axle wagon in a tight curve, with the "
                          "buffing/draw-gear moment.")

    # -- edits and results -----------------------------------------------------------------
    def _edited(self, key: str, value, stepped: bool) -> None:
        if isinstance(value, str) and key.endswith(".label") and not value:
            self.forms.refresh(self.doc.case, self._derive(self.doc.case))
            self.statusBar().showMessage("A coupling case needs a name", 5000)
            return
        self.doc.edit(key, value, stepped)

    @staticmethod
    def _derive(case):
        try:
            return ykq_engine.derive(case)
        except Exception:
            return None

    def _case_changed(self) -> None:
        case = self.doc.case
        self.forms.refresh(case, self._derive(case))
        self.computer.request(case)

    def _computed(self, generation, case, result, problems, error) -> None:
        self.problems = problems or []
        self.error = error
        if result is not None:
            self.result = result
            self.plots.show_result(result)
            self.table.set_result(result)
            self.forms.mark_problems([])
            self.problems_label.hide()
            self.problems_label.clear()
            n = len(result.cases)
            self.statusBar().showMessage(
                f"{n} coupling case{'s' if n != 1 else ''}, {result.speed_kmh.size} speeds, "
                f"V_max = {result.derived.vmax_kmh:.3f} km/h")
            return
        lines = [format_problem(*p) for p in self.problems] if self.problems else [error or "unknown error"]
        self.forms.mark_problems(self.problems)
        self.problems_label.setText("\n".join(lines))
        self.problems_label.show()
        # a wrapped label in a box layout is laid out one line short: ask for its real height
        width = self.problems_label.parentWidget().width()
        self.problems_label.setMinimumHeight(self.problems_label.heightForWidth(width))
        self.plots.set_stale(True)
        self.table.set_stale(True)
        self.statusBar().showMessage(lines[0] + ("  (plots show the last valid result)" if self.result else ""))

    def wait_for_result(self, timeout_ms: int = 5000) -> bool:
        """Process events until the newest requested sweep has been shown (tests, scripts).
        Sleeps in a local event loop between events (no busy loop)."""
        deadline = QDeadlineTimer(timeout_ms)
        while self.computer.busy and not deadline.hasExpired():
            loop = QEventLoop()
            timer = QTimer(loop)
            timer.setSingleShot(True)
            timer.timeout.connect(loop.quit)
            timer.start(max(1, min(50, deadline.remainingTime())))
            self.computer.finished.connect(loop.quit)
            try:
                loop.exec()
            finally:
                self.computer.finished.disconnect(loop.quit)
        return not self.computer.busy

    # -- files --------------------------------------------------------------------------------
    def _update_title(self, *_) -> None:
        name = self.doc.path.name if self.doc.path else self.doc.case.name
        self.setWindowTitle(f"{name}[*] \u2014 ykq")
        self.setWindowModified(self.doc.modified)

    def _commit_pending(self, keep_focus: bool = False) -> None:
        """Commit what is typed but not yet committed in the focused form field (spin boxes
        commit on Enter or focus out): the field loses the focus, which commits it."""
        w = QApplication.focusWidget()
        if w is None or not self.forms.isAncestorOf(w):
            return
        w.clearFocus()
        if keep_focus and w.isVisible() and w.isEnabled():
            w.setFocus()

    def maybe_save(self) -> bool:
        """True when it is fine to drop the current case (saved, discarded, or unchanged)."""
        self._commit_pending()
        if not self.doc.modified:
            return True
        answer = QMessageBox.question(
            self, "Unsaved changes", "The case has unsaved changes. Save them?",
            QMessageBox.Save | QMessageBox.Discard | QMessageBox.Cancel, QMessageBox.Save)
        if answer == QMessageBox.Save:
            return self.save()
        return answer == QMessageBox.Discard

    def new_case(self) -> bool:
        if not self.maybe_save():
            return False
        self.doc.reset(Case())
        return True

    def open_file(self, path=None) -> bool:
        """Read the case first; only a case that could be read replaces the current one (after
        the unsaved-changes prompt). A recent file that is gone leaves the recent list."""
        self._commit_pending()
        if path is None:
            path, _ = QFileDialog.getOpenFileName(self, "Open case", self._last_dir(), FILE_FILTER)
            if not path:
                return False
        path = Path(path)
        try:
            case = ykq_engine.load_case(path)
        except (ValueError, OSError) as exc:  # CaseError is a ValueError; anything else read-related too
            if not path.is_file():
                self._remove_recent(path)
            QMessageBox.warning(self, "Cannot open the case", open_error_text(path, exc))
            return False
        if not self.maybe_save():
            return False
        self.doc.reset(case, path)
        self._add_recent(path)
        return True

    def save(self) -> bool:
        self._commit_pending(keep_focus=True)
        if self.doc.path is None:
            return self.save_as()
        return self._write(self.doc.path)

    def save_as(self, path=None) -> bool:
        self._commit_pending(keep_focus=True)
        if path is None:
            start = str(self.doc.path) if self.doc.path else str(Path(self._last_dir()) / "case.toml")
            path, _ = QFileDialog.getSaveFileName(self, "Save case", start, FILE_FILTER)
            if not path:
                return False
            if not Path(path).suffix:
                path += ".toml"
        return self._write(Path(path))

    def _write(self, path: Path) -> bool:
        problems = ykq_engine.validate(self.doc.case)
        if problems:
            QMessageBox.warning(self, "Cannot save the case", "Correct these fields first:\n"
                                + "\n".join(format_problem(*p) for p in problems))
            return False
        f = QSaveFile(str(path))
        ok = f.open(QSaveFile.WriteOnly)
        if ok:
            f.write(QByteArray(ykq_engine.dumps_case(self.doc.case).encode("utf-8")))
            ok = f.commit()
        else:
            f.cancelWriting()
        if not ok:
            QMessageBox.critical(self, "Cannot save the case", f"{path}: {f.errorString()}")
            return False
        self.doc.mark_saved(path)
        self._add_recent(path)
        self.statusBar().showMessage(f"Saved {path}", 5000)
        return True

    def export_plot(self, which: str, path=None) -> bool:
        import pyqtgraph.exporters as exporters
        self._commit_pending(keep_focus=True)
        if not self._result_is_current():
            QMessageBox.warning(self, "Export plot", "The plots show the last valid result, not this case; "
                                "correct its problems before exporting.")
            return False
        plot = self.plots.y1 if which == "Y1" else self.plots.yq
        if path is None:
            base = "Y1" if which == "Y1" else "YQ"
            path, chosen = QFileDialog.getSaveFileName(
                self, "Export plot", str(Path(self._last_dir()) / f"{base}.png"),
                "PNG image (*.png);;SVG drawing (*.svg)")
            if not path:
                return False
            if not Path(path).suffix:
                path += ".svg" if "svg" in chosen.lower() else ".png"
        path = str(path)
        before = _mtime_ns(path)
        try:
            if path.lower().endswith(".svg"):
                try:
                    exporters.SVGExporter(plot.getPlotItem()).export(path)
                except ValueError:
                    # pyqtgraph 0.14's SVGExporter cannot parse the path syntax Qt >= 6.9 writes
                    self._svg_by_qt(plot, path)
            else:
                ex = exporters.ImageExporter(plot.getPlotItem())
                ex.parameters()["width"] = max(1600, int(plot.width() * 2))
                if ex.export(path) is False:  # QImage.save failed: an old file may still be there
                    raise OSError("the image could not be saved")
        except Exception as exc:  # exporter failures: disk, format
            QMessageBox.critical(self, "Export plot", f"Cannot write {path}: {exc}")
            return False
        after = _mtime_ns(path)
        if after is None or after == before:  # not written (an old file is not an export)
            QMessageBox.critical(self, "Export plot", f"Cannot write {path}")
            return False
        self.statusBar().showMessage(f"Exported {path}", 5000)
        return True

    @staticmethod
    def _svg_by_qt(plot, path: str) -> None:
        from PySide6.QtCore import QRect, QSize
        from PySide6.QtGui import QPainter
        from PySide6.QtSvg import QSvgGenerator
        gen = QSvgGenerator()
        gen.setFileName(path)
        size = QSize(plot.width(), plot.height())
        gen.setSize(size)
        gen.setViewBox(QRect(0, 0, size.width(), size.height()))
        gen.setTitle(plot.base_title)
        gen.setDescription("ykq: " + plot.base_title)
        painter = QPainter(gen)
        try:
            plot.render(painter)
        finally:
            painter.end()

    def _result_is_current(self) -> bool:
        """Wait for the pending sweep; True when the shown result is the current case's."""
        self.wait_for_result()
        return (self.result is not None and not self.problems and not self.error
                and self.result.case == self.doc.case)

    def export_excel(self, path=None) -> bool:
        self._commit_pending(keep_focus=True)
        if not self._result_is_current():
            QMessageBox.warning(self, "Export Excel", "The case has problems; correct them before exporting.")
            return False
        if path is None:
            start = (self.doc.path.with_suffix(".xlsx") if self.doc.path
                     else Path(self._last_dir()) / "ykq-results.xlsx")
            path, _ = QFileDialog.getSaveFileName(self, "Export Excel workbook", str(start),
                                                  "Excel workbook (*.xlsx)")
            if not path:
                return False
            if not Path(path).suffix:
                path += ".xlsx"
        try:
            from ykq_engine import report
            out = report.write_workbook(self.result, path, case_file=self.doc.path)
        except (OSError, ImportError, ValueError) as exc:
            QMessageBox.critical(self, "Export Excel", str(exc))
            return False
        self.statusBar().showMessage(f"Exported {out}", 5000)
        return True

    # -- settings -----------------------------------------------------------------------------
    def _last_dir(self) -> str:
        if self.doc.path:
            return str(self.doc.path.parent)
        return str(app_settings.settings().value("lastDir", str(Path.home())))

    def recent_files(self) -> list[str]:
        value = app_settings.settings().value("recentFiles", [])
        if isinstance(value, str):
            value = [value]
        return [str(v) for v in (value or [])]

    def _add_recent(self, path: Path) -> None:
        s = app_settings.settings()
        p = str(Path(path).resolve())
        files = [p] + [f for f in self.recent_files() if f != p]
        s.setValue("recentFiles", files[:MAX_RECENT])
        s.setValue("lastDir", str(Path(p).parent))
        self._rebuild_recent()

    def _remove_recent(self, path: Path) -> None:
        p = str(Path(path).resolve())
        files = self.recent_files()
        if p in files:
            app_settings.settings().setValue("recentFiles", [f for f in files if f != p])
            self._rebuild_recent()

    def _rebuild_recent(self) -> None:
        self.recent_menu.clear()
        files = self.recent_files()
        for f in files:
            act = self.recent_menu.addAction(f)
            act.triggered.connect(lambda checked=False, f=f: self.open_file(f))
        self.recent_menu.setEnabled(bool(files))

    def _restore_settings(self) -> None:
        s = app_settings.settings()
        geo = s.value("window/geometry")
        if geo is not None:
            self.restoreGeometry(geo)
        else:
            self.resize(1366, 768)
        state = s.value("window/state")
        if state is not None:
            self.restoreState(state)
        for split in (self.main_split, self.right):
            st = s.value(f"window/{split.objectName()}")
            if st is not None:
                split.restoreState(st)
        if s.value("window/splitter.main") is None:
            QTimer.singleShot(0, self._default_split)  # once the caller has sized the window

    def _default_split(self) -> None:
        w = max(self.width(), 800)
        left = min(max(int(w * 0.32), self.forms.sizeHint().width()), int(w * 0.45))
        self.main_split.setSizes([left, w - left])
        h = max(self.height(), 500)
        self.right.setSizes([int(h * 0.58), int(h * 0.42)])

    def save_settings(self) -> None:
        s = app_settings.settings()
        s.setValue("window/geometry", self.saveGeometry())
        s.setValue("window/state", self.saveState())
        for split in (self.main_split, self.right):
            s.setValue(f"window/{split.objectName()}", split.saveState())
        s.sync()

    def closeEvent(self, event) -> None:
        if not self.maybe_save():
            event.ignore()
            return
        self.save_settings()
        self.computer.shutdown()  # no sweep left running into a deleted window
        event.accept()
