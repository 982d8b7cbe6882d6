"""The main window: forms on the left; on the right two tabs: "Over the speed" (the two diagrams
and, on tabs below them, the results table and the verdict) and "Study" (``study_tab``).

Every committed edit becomes one undoable command on the ``CaseDocument``; the document's
``changed`` signal refreshes the forms and asks the ``Computer`` for a new sweep, whose result
redraws plots and table. An invalid case marks its fields and leaves the last valid result on
screen, marked stale. The file actions (``fileactions.FileActions``) and the exports
(``exports.Exports``) are their own modules; the window builds the menus and composes them."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
from PySide6.QtCore import QDeadlineTimer, QEventLoop, Qt, QTimer
from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import (
    QApplication,
    QLabel,
    QMainWindow,
    QMessageBox,
    QSizePolicy,
    QSplitter,
    QTabWidget,
    QVBoxLayout,
    QWidget,
)

import ykq_engine
from ykq_engine import Case, columns
from ykq_engine.io.safe_text import single_line

from . import settings as app_settings
from .compute import Computer
from .document import CaseDocument
from .exports import Exports
from .fileactions import FileActions
from .forms import CaseForms
from .help import show_document
from .labels import problem_text
from .plot_parts import method_text
from .plots import ResultPlots
from .propel_tab import PropelTab
from .results_table import ResultsTable
from .study_tab import StudyTab
from .verdict import ResultsTabs, verdict_word

_log = logging.getLogger(__name__)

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
        self.verdict = None  # its ykq_engine.assess verdict
        self.problems: list = []
        self.error: str | None = None

        self.forms = CaseForms(self)
        self.problems_label = QLabel(self)
        self.problems_label.setObjectName("problems")
        self.problems_label.setWordWrap(True)
        self.problems_label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.problems_label.setContentsMargins(6, 4, 6, 8)  # wrapped lines must not touch the edge
        self.problems_label.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Minimum)
        self.problems_label.hide()
        left = QWidget(self)
        lv = QVBoxLayout(left)
        lv.setContentsMargins(0, 0, 0, 0)
        lv.addWidget(self.forms.header)  # the case name and the note above the tabs
        lv.addWidget(self.forms, 1)
        lv.addWidget(self.problems_label)

        self.plots = ResultPlots(self)
        self.table = ResultsTable(self)
        self.tabs = ResultsTabs(self.table, self)  # the table and the verdict
        self.plots.loadStateChanged.connect(self.table.set_result)  # the table shows the wagon drawn
        self.right = QSplitter(Qt.Orientation.Vertical, self)
        self.right.setObjectName("splitter.right")
        self.right.addWidget(self.plots)
        self.right.addWidget(self.tabs)
        self.right.setStretchFactor(0, 3)
        self.right.setStretchFactor(1, 2)
        self.main_split = QSplitter(Qt.Orientation.Horizontal, self)
        self.main_split.setObjectName("splitter.main")
        self.study = StudyTab(self)  # the worst Y/Q against a swept input (docs/study.md)
        self.views = QTabWidget(self)
        self.views.setObjectName("views")
        self.views.setDocumentMode(True)
        self.views.addTab(self.right, "Over the speed")
        self.views.addTab(self.study, "Study")
        self.propel = PropelTab(self)  # propelling through an S-curve (docs/method.md)
        self.views.addTab(self.propel, "S-curve")
        self.views.setTabToolTip(0, "Y\u2081 and Y/Q against the speed at the case's radius, the results table "
                                    "and the verdict")
        self.views.setTabToolTip(1, "The worst Y/Q over the speeds against a swept input (radius, coupling force, "
                                    "any numeric input), and a heat map over radius \u00d7 speed")
        self.views.setTabToolTip(2, "Propelling through an S-curve: Y/Q and the buffer overlap against the compressive "
                                    "force, the layout with the wagons at the worst station, Z_max")
        self.main_split.addWidget(left)
        self.main_split.addWidget(self.views)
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
        self.study.edited.connect(self._edited)
        self.propel.edited.connect(self._edited)
        self.study.keyChanged.connect(lambda new, text: self.doc.push(new, text))
        self.forms.profileError.connect(lambda msg: QMessageBox.warning(self, "Wheel profile", msg))
        self.doc.changed.connect(self._case_changed)
        self.doc.pathChanged.connect(self._update_title)
        self.doc.changed.connect(self._update_title)  # the name is an edit
        self.doc.notice.connect(self.forms.show_note)
        self.doc.undo_stack.cleanChanged.connect(self._update_title)

        self.files = FileActions(self)
        self.exports = Exports(self)
        self._build_menus()
        if self.doc.path is not None:
            self.files.add_recent(self.doc.path)
        self._status = ""
        self.statusBar().messageChanged.connect(self._status_changed)
        self.show_status("Ready")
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
        f, x = self.files, self.exports
        self._action(m, "&New", f.new_case, QKeySequence.StandardKey.New, "action.new")
        self._action(m, "&Open\u2026", f.open_file, QKeySequence.StandardKey.Open, "action.open")
        self.recent_menu = m.addMenu("Open &recent")
        self.recent_menu.setObjectName("menu.recent")
        self._action(m, "&Save", f.save, QKeySequence.StandardKey.Save, "action.save")
        self._action(m, "Save &as\u2026", f.save_as, QKeySequence.StandardKey.SaveAs, "action.save_as")
        m.addSeparator()
        self._action(m, "Export Y\u2081 plot (PNG/SVG)\u2026", lambda: x.export_plot("Y1"), None,
                     "action.export_y1")
        self._action(m, "Export Y/Q plot (PNG/SVG)\u2026", lambda: x.export_plot("YQ"), None,
                     "action.export_yq")
        self._action(m, "Export &Excel workbook\u2026", x.export_excel, None, "action.export_excel")
        self._action(m, "Export &PDF report\u2026", x.export_pdf, None, "action.export_pdf",
                     "The report to check and sign: inputs, diagrams, the verdict and its notes, a sign-off block")
        self._action(m, "Export &study workbook\u2026", x.export_study, None, "action.export_study",
                     "The Study tab's result as a workbook: the Study sheet with its chart, and the inputs")
        m.addSeparator()
        self._action(m, "&Quit", self.close, QKeySequence.StandardKey.Quit, "action.quit")
        e = self.menuBar().addMenu("&Edit")
        self.undo_action = self.doc.undo_stack.createUndoAction(self, "&Undo")
        self.undo_action.setShortcut(QKeySequence.StandardKey.Undo)
        self.redo_action = self.doc.undo_stack.createRedoAction(self, "&Redo")
        self.redo_action.setShortcut(QKeySequence.StandardKey.Redo)
        e.addAction(self.undo_action)
        e.addAction(self.redo_action)
        e.addSeparator()
        self._action(e, "&Copy results table", self.table.copy, None, "action.copy_table")
        h = self.menuBar().addMenu("&Help")
        self._action(h, "&User guide", lambda: show_document(self, "guide"), QKeySequence.StandardKey.HelpContents,
                     "action.help_guide", "Assess a wagon step by step (docs/user-guide.md)")
        self._action(h, "&Method", lambda: show_document(self, "method"), None, "action.help_method",
                     "The paper's equations, the readings chosen and the verdict (docs/method.md)")
        h.addSeparator()
        self._action(h, "&About ykq", self._about, None, "action.about")
        f.rebuild_recent()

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
            with np.errstate(all="ignore"):  # a typed value out of range: NaN, shown as a dash, no warning
                return ykq_engine.derive(case)
        except Exception:  # an invalid input the validation names: no derived values, shown as dashes
            _log.debug("no derived values for the case", exc_info=True)
            return None

    def _case_changed(self) -> None:
        case = self.doc.case
        self.forms.refresh(case, self._derive(case))
        self.computer.request(case)
        self.study.set_case(case)
        self.propel.set_case(case)

    def _computed(self, generation, case, result, problems, error, verdict=None) -> None:
        self.problems = problems or []
        self.error = error
        if result is not None:
            self.result, self.verdict = result, verdict
            self.plots.show_result(result, verdict)
            self.tabs.set_result(self.plots.shown_result, verdict)  # the load state drawn
            self.forms.mark_problems([])
            self.problems_label.hide()
            self.problems_label.clear()
            n = len(result.cases)
            self.show_status(
                f"{n} coupling case{'s' if n != 1 else ''}, {result.speed_kmh.size} speeds, "
                f"V_max = {columns.format_number(result.derived.vmax_kmh, 3)} km/h \u2014 {method_text(result.case)}"
                + (f" \u2014 verdict: {verdict_word(verdict.verdict)}" if verdict is not None else ""))
            return
        self._unknown_derived(case, self.problems)
        lines = [problem_text(p) for p in self.problems] if self.problems else [error or "unknown error"]
        self.forms.mark_problems(self.problems)
        self.problems_label.setText("\n".join(lines))
        self.problems_label.show()
        # a wrapped label in a box layout is laid out one line short: ask for its real height
        parent = self.problems_label.parentWidget()
        assert parent is not None  # the left column holds it
        width = parent.width()
        self.problems_label.setMinimumHeight(self.problems_label.heightForWidth(width))
        self.plots.set_stale(True)
        self.tabs.set_stale(True)
        self.show_status(lines[0] + ("  (plots show the last valid result)" if self.result else ""))

    def show_status(self, text: str) -> None:
        """The status bar's lasting message (the result's summary, or the first problem): shown
        again when a passing message ("Exported ...", "Saved ...") times out."""
        self._status = text
        self.statusBar().showMessage(text)

    def _status_changed(self, text: str) -> None:
        if not text and self._status:
            self.statusBar().showMessage(self._status)

    def _unknown_derived(self, case, problems) -> None:
        """The derived values (V_max, h, S, ...) that rest on a refused input are not available:
        a dash, not the value of the refused input. A derived value rests on the input of a
        problem when it changes with that input (the input set to the paper case's value)."""
        if not problems or case != self.doc.case:
            return
        base = self._derive(case)
        if base is None:
            return  # every derived value is a dash already
        paper = ykq_engine.paper_case()
        names = set()
        for key, _, _ in problems:
            try:
                other = self._derive(case.set(str(key), paper.get(str(key))))
            except Exception:  # a key the paper case has not (a coupling case beyond its four)
                _log.debug("no paper value for %s", key, exc_info=True)
                continue
            for name in {*self.forms.derived_labels, *(w.derived_name for w in self.forms.optionals.values())}:
                a, b = getattr(base, name, None), getattr(other, name, None) if other is not None else None
                if other is None or not np.array_equal(np.asarray(a, dtype=float), np.asarray(b, dtype=float),
                                                       equal_nan=True):
                    names.add(name)
        for name in names:
            for lab in self.forms.derived_labels.get(name, ()):
                lab.show_value(None)
        for key, w in self.forms.optionals.items():
            if w.derived_name in names:
                w.show_value(case.get(key), None)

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

    # -- files and exports (fileactions.FileActions, exports.Exports) ------------------------
    def _update_title(self, *_) -> None:
        """"name — file[*] — ykq": the name and the file name as single lines, control characters
        escaped (an ESC or BEL in a name never reaches the window system); a literal [*] of
        theirs doubled, so that only the modified mark is Qt's placeholder."""
        name = single_line(self.doc.case.name) + (f" \u2014 {single_line(self.doc.path.name)}" if self.doc.path else "")
        self.setWindowTitle(f"{name.replace('[*]', '[*][*]')}[*] \u2014 ykq")
        self.setWindowModified(self.doc.modified)

    def commit_pending(self, keep_focus: bool = False) -> None:
        """Commit what is typed but not yet committed in the focused form or study field (spin
        boxes commit on Enter or focus out): the field loses the focus, which commits it."""
        w = QApplication.focusWidget()
        if w is None or not (self.forms.isAncestorOf(w) or self.study.isAncestorOf(w)
                             or self.propel.isAncestorOf(w)):
            return
        w.clearFocus()
        if keep_focus and w.isVisible() and w.isEnabled():
            w.setFocus()

    def maybe_save(self) -> bool:
        return self.files.maybe_save()

    def new_case(self) -> bool:
        return self.files.new_case()

    def open_file(self, path=None) -> bool:
        return self.files.open_file(path)

    def save(self) -> bool:
        return self.files.save()

    def save_as(self, path=None) -> bool:
        return self.files.save_as(path)

    def recent_files(self) -> list[str]:
        return self.files.recent_files()

    def export_plot(self, which: str, path=None) -> bool:
        return self.exports.export_plot(which, path)

    def export_excel(self, path=None) -> bool:
        return self.exports.export_excel(path)

    def export_pdf(self, path=None) -> bool:
        return self.exports.export_pdf(path)

    # -- settings -----------------------------------------------------------------------------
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
        self.study.shutdown()
        event.accept()
