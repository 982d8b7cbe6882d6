"""The Study tab (docs/study.md): the worst flanging-wheel Y/Q against one swept input for every
coupling case, with the limit lines and the crossings labelled, and a heat map of Y/Q flange
over radius x speed with the limit as a contour line, a colour bar and a hover read-out.

The study is part of the case (``[study]``: key, start, stop, count), so its settings are
edited through the document like every input: undoable, saved with the file.

How it stays out of the way of editing: the engine gives the study as steps
(``ykq_engine.studies.run.study_steps``, then ``radius_speed_map_steps`` for the heat map), and
``steps.StepRunner`` runs them on the GUI thread, as many as fit in its ``SLICE_S`` per turn of
the event loop (one step is one chunk of ``GUI_CHUNK_POINTS`` points or one value of a looped
input: some 5-50 ms). Every event (typing, the other tab's sweep, Cancel) is handled between
two turns; no thread shares the interpreter with the window. Cancel closes the generator: nothing
is left running and the previous result stays as it was. A progress bar with Cancel shows for
a study still running after ``PROGRESS_DELAY_MS``.

With "Run after each edit" (the default) an edit of the case starts the study again (the
running one is dropped) while the tab is shown; a hidden tab runs when it is shown again.
"""

from __future__ import annotations

from typing import TypeVar

import numpy as np
from PySide6.QtCore import Qt, QTimer, Signal
from PySide6.QtGui import QBrush, QColor, QStandardItemModel
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QHBoxLayout,
    QLabel,
    QProgressBar,
    QPushButton,
    QSpinBox,
    QSplitter,
    QVBoxLayout,
    QWidget,
)

from ykq_engine import Case, CaseError, GridResult
from ykq_engine.case import format_problem
from ykq_engine.studies.maps import MAP_CHUNK_RADII, MAP_RADII, heat_map_axes, radius_speed_map_steps
from ykq_engine.studies.run import study_steps
from ykq_engine.studies.study import (
    MAX_COUNT,
    RADIUS_KEY,
    StudyResult,
    default_range,
    end_problems,
    inert_reason,
    limit_lines,
    numeric_keys,
    part_problem,
    settings_problems,
    settings_study,
)

from .fields import FieldSpin
from .labels import label
from .steps import StepRunner
from .study_plots import QUANTITIES, TWIST_QUANTITIES, StudyLines, StudyMap, key_text

PROGRESS_DELAY_MS = 500
#: the engine's chunk for the GUI: about 40 ms a step (docs/study.md, "Speed")
GUI_CHUNK_POINTS = 25_000
#: the swept-input list's role holding why an input has no effect on the case (None: it has)
INERT_ROLE = Qt.ItemDataRole.UserRole + 1


def study_job(study):
    """The study, then its heat map, as one step generator: yields (done, total) with the heat
    map's steps counted in; returns (StudyResult, GridResult or None, the map's problems)."""
    map_steps = -(-MAP_RADII // MAP_CHUNK_RADII)
    steps, total = study_steps(study, GUI_CHUNK_POINTS), 0
    while True:
        try:
            done, total = next(steps)
        except StopIteration as stop:
            result = stop.value
            break
        yield done, total + map_steps
    try:
        radii, speeds = heat_map_axes(study)
        steps = radius_speed_map_steps(study.case, radii, speeds)
        while True:
            try:
                done, _ = next(steps)
            except StopIteration as stop:
                return result, stop.value, []
            yield total + done, total + map_steps
    except CaseError as exc:  # the study stands without its map (a radius the case cannot take)
        return result, None, list(exc.problems)


class CountSpin(QSpinBox):
    """``study.count``: ``stepping`` is True while an arrow or wheel step changes the value."""

    stepping = False

    def stepBy(self, steps: int) -> None:
        self.stepping = True
        try:
            super().stepBy(steps)
        finally:
            self.stepping = False


class RangeSpin(FieldSpin):
    """``study.start`` / ``study.stop``: a number field with the unit and range of the swept input."""

    def __init__(self, name: str, swept_key: str, parent=None):
        super().__init__(swept_key, parent)
        self.key = name
        self.setObjectName(name)


_W = TypeVar("_W", bound=QWidget)


def _named(widget: _W, name: str) -> _W:
    """``widget`` with the object name ``name`` (tests find the study's widgets by it)."""
    widget.setObjectName(name)
    return widget


def _column(caption: str, choice: QComboBox, plot: QWidget, *below: QWidget) -> QWidget:
    """A plot with its choice above it ("Heat map of [case]") and ``below`` under it."""
    column = QWidget()
    bar = QHBoxLayout()
    bar.addWidget(QLabel(caption))
    bar.addWidget(choice, 1)
    lay = QVBoxLayout(column)
    lay.setContentsMargins(0, 0, 0, 0)
    lay.addLayout(bar)
    lay.addWidget(plot, 1)
    for w in below:
        lay.addWidget(w)
    return column


class StudyTab(QWidget):
    """The study settings of the document's case, Run / Cancel, the line plot and the heat map."""

    #: a study ended: shown, cancelled or refused
    finished = Signal()
    #: (key, value, stepped): an edit of a study setting, for the document
    edited = Signal(str, object, bool)
    #: (new case, undo text): a new swept input with its default range, one undo step
    keyChanged = Signal(object, str)

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self.setObjectName("study.tab")
        self.case: Case | None = None
        self.result: StudyResult | None = None  # the last complete StudyResult
        self.map: GridResult | None = None  # its GridResult (None: no map)
        self.map_problems: list = []
        self._running_case: Case | None = None
        self._stale = False
        self._spec_key: str | None = None  # the input whose unit and range start and stop show
        self.runner = StepRunner(self)
        self.runner.progress.connect(self._progress)
        self.runner.finished.connect(self._done)
        self._delay = QTimer(self)
        self._delay.setSingleShot(True)
        self._delay.timeout.connect(self._show_progress)
        self._again = QTimer(self)  # several edits in one turn: one run
        self._again.setSingleShot(True)
        self._again.setInterval(0)
        self._again.timeout.connect(self.run)
        self._build()

    # --- widgets ------------------------------------------------------------------------
    def _build(self) -> None:
        self.key = _named(QComboBox(), "study.key")
        self.key.setToolTip("The input the study sweeps (any numeric input of the case)")
        self.key.activated.connect(self._key_chosen)
        self.start = RangeSpin("study.start", RADIUS_KEY, self)
        self.stop = RangeSpin("study.stop", RADIUS_KEY, self)
        self.count = _named(CountSpin(minimum=1, maximum=MAX_COUNT), "study.count")
        self.count.setKeyboardTracking(False)
        self.count.setToolTip(f"Values of the swept input, evenly spaced from start to stop (1 to {MAX_COUNT})")
        for spin in (self.start, self.stop):
            spin.committed.connect(self.edited)
        # arrow and wheel steps merge into one undo step, as FieldSpin's do
        self.count.valueChanged.connect(lambda n: self.edited.emit("study.count", int(n), self.count.stepping))
        self.run_button = _named(QPushButton("Run"), "study.run")
        self.run_button.setToolTip("Run the study of the current case")
        self.run_button.clicked.connect(self.run)
        self.live = _named(QCheckBox("Run after each edit"), "study.live")
        self.live.setChecked(True)
        self.live.setToolTip("Run the study again after every edit of the case while this tab is shown "
                             "(a running study is dropped)")
        self.live.toggled.connect(self._live_toggled)
        self.progress = _named(QProgressBar(), "study.progress")
        self.progress.setMaximumWidth(200)
        self.progress.setFormat("%v / %m steps")
        self.cancel_button = _named(QPushButton("Cancel"), "study.cancel")
        self.cancel_button.clicked.connect(self.runner.cancel)
        self.progress.hide()
        self.cancel_button.hide()
        self.quantity = _named(QComboBox(), "study.quantity")
        for key, (name, *_rest) in QUANTITIES.items():
            self.quantity.addItem(name, key)
        self.quantity.setToolTip("The worst value the line plot shows against the swept input, with its limits")
        self.quantity.currentIndexChanged.connect(self._quantity_chosen)
        self.map_case = _named(QComboBox(), "study.map_case")
        self.map_case.setToolTip("The coupling case the heat map shows")
        self.map_case.currentIndexChanged.connect(self._draw_map)

        bar = QHBoxLayout()
        for text, w in (("Swept input", self.key), ("from", self.start), ("to", self.stop), ("values", self.count)):
            bar.addWidget(QLabel(text))
            bar.addWidget(w)
        bar.addWidget(self.run_button)
        bar.addWidget(self.live)
        bar.addWidget(self.progress)
        bar.addWidget(self.cancel_button)
        bar.addStretch(1)
        self.status = _named(QLabel(), "study.status")
        self.status.setWordWrap(True)
        self.status.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)

        self.lines = StudyLines()
        self.line_plot, self.legend = self.lines.plot, self.lines.legend
        self.heat_map = StudyMap()
        self.map_plot, self.image, self.contour = self.heat_map.plot, self.heat_map.image, self.heat_map.contour
        self.readout = self.heat_map.readout
        split = QSplitter(Qt.Orientation.Horizontal)
        split.addWidget(_column("Line plot of", self.quantity, self.line_plot))
        split.addWidget(_column("Heat map of", self.map_case, self.map_plot, self.readout))
        split.setSizes([600, 600])
        split.setChildrenCollapsible(False)
        layout = QVBoxLayout(self)
        layout.addLayout(bar)
        layout.addWidget(split, 1)
        layout.addWidget(self.status)

    # --- the case ----------------------------------------------------------------------
    def set_case(self, case) -> None:
        """The document's case changed: show its study settings; run again (``live``) or mark the
        result stale."""
        self.case = case
        keys = numeric_keys(case)
        inert = [inert_reason(case, k) for k in keys]
        if [(self.key.itemData(i), self.key.itemData(i, INERT_ROLE)) for i in range(self.key.count())] != \
                list(zip(keys, inert, strict=True)):
            self.key.blockSignals(True)
            self.key.clear()
            for k, why in zip(keys, inert, strict=True):
                self.key.addItem(key_text(k) + (" \u2014 no effect here" if why else ""), k)
                i = self.key.count() - 1
                self.key.setItemData(i, why, INERT_ROLE)
                if why:  # listed (a user may still want it), greyed, the reason as tooltip
                    self.key.setItemData(i, QBrush(QColor("#8a8a8a")), Qt.ItemDataRole.ForegroundRole)
                    self.key.setItemData(i, f"No effect on this case: {why}", Qt.ItemDataRole.ToolTipRole)
            self.key.blockSignals(False)
        self._offer_twist(bool(case.twist.enabled))
        st = case.study
        i = self.key.findData(st.key)
        self.key.setCurrentIndex(i)
        if isinstance(st.key, str) and st.key in keys and st.key != self._spec_key:
            self._spec_key = st.key
            for spin in (self.start, self.stop):
                spin.set_spec(st.key)
                spin.setToolTip(self._tip(st.key, spin.key))
        self.start.show_value(st.start)
        self.stop.show_value(st.stop)
        if isinstance(st.count, int) and not isinstance(st.count, bool):
            self.count.blockSignals(True)
            self.count.setValue(st.count)
            self.count.blockSignals(False)
        problems = settings_problems(case)
        for w in (self.key, self.start, self.stop, self.count):
            self._mark(w, next((m for k, _v, m in problems if k == w.objectName()), None))
        if self.result is not None and case == self.result.study.case:
            # back to the case of the result shown (an undo): it is current again
            self._stop_running()
            self._again.stop()
            self._stale = False
            self._show_status(self._summary())
            return
        shown_case = self._running_case if self.runner.busy else (self.result.study.case if self.result else None)
        if case != shown_case:
            self._stale = True
            if self.live.isChecked() and self.isVisible():
                self._run_soon()
            elif self.result is not None and not self.runner.busy:
                self._show_status(self._summary())

    def _offer_twist(self, enabled: bool) -> None:
        """The twisted track's quantities can be chosen where the case enables it (greyed, with
        why, where not); one chosen while it is switched off goes back to the first quantity."""
        model = self.quantity.model()
        assert isinstance(model, QStandardItemModel)  # a QComboBox's own model
        for key in TWIST_QUANTITIES:
            item = model.item(self.quantity.findData(key))
            item.setEnabled(enabled)
            item.setToolTip("" if enabled else "The twisted track is not assessed: switch on twist.enabled")
        if not enabled and self.quantity.currentData() in TWIST_QUANTITIES:
            self.quantity.setCurrentIndex(0)

    @staticmethod
    def _mark(w, problem: str | None) -> None:
        """Mark a settings field invalid with ``problem`` in its tooltip, or clear the mark."""
        tip = w.toolTip().split("<br><b>problem:")[0] + (f"<br><b>problem:</b> {problem}" if problem else "")
        if bool(w.property("invalid")) != bool(problem) or w.toolTip() != tip:
            w.setProperty("invalid", bool(problem))
            w.setToolTip(tip)
            w.style().unpolish(w)
            w.style().polish(w)

    def _show_status(self, text: str, error: bool = False) -> None:
        self.status.setStyleSheet("color: #b71c1c;" if error else "")
        self.status.setText(text)

    def _stop_running(self) -> None:
        """Drop a running study (no ``finished``) and hide its progress."""
        self.runner.stop()
        self._running_case = None
        self._delay.stop()
        self.progress.hide()
        self.cancel_button.hide()

    @staticmethod
    def _tip(key: str, name: str) -> str:
        return f"<b>{name}</b><br>{'First' if name.endswith('start') else 'Last'} value of {key_text(key)}"

    def _key_chosen(self, index: int) -> None:
        key = self.key.itemData(index)
        if self.case is None or key == self.case.study.key:
            return
        lo, hi = default_range(self.case, key)
        new = self.case.set("study.key", key).set("study.start", lo).set("study.stop", hi)
        self.keyChanged.emit(new, f"{label('study.key')} = {key}")

    def showEvent(self, event) -> None:
        super().showEvent(event)
        if self._stale and self.live.isChecked() and self.case is not None:
            self._run_soon()

    def _run_soon(self) -> None:
        self._again.start()

    def _live_toggled(self, on: bool) -> None:
        if on and self._stale:
            self._run_soon()

    def _quantity_chosen(self, _index: int) -> None:
        if self.result is not None:
            self._draw_lines()

    # --- running ------------------------------------------------------------------------
    @property
    def busy(self) -> bool:
        return self.runner.busy

    def run(self) -> None:
        """Start the study of the current case (a running one is dropped)."""
        if self.case is None:
            return
        problems = settings_problems(self.case)
        if problems:
            self._stop_running()  # a running study of older settings must not overwrite the refusal
            self._refused(problems)
            self.finished.emit()
            return
        self._stale = False
        self._running_case = self.case
        self.progress.setValue(0)
        self._delay.start(PROGRESS_DELAY_MS)
        self.runner.start(study_job(settings_study(self.case)))

    def cancel(self) -> None:
        self.runner.cancel()

    def shutdown(self) -> None:
        """The window closes: drop a running study without a word."""
        self._again.stop()
        self._stop_running()

    def _show_progress(self) -> None:
        if self.busy:
            self.progress.show()
            self.cancel_button.show()
            self.status.setText("computing the study \u2026")

    def _progress(self, done: int, total: int) -> None:
        self.progress.setMaximum(total)
        self.progress.setValue(done)

    def _done(self, value, error) -> None:
        case = self._running_case
        self._stop_running()  # the runner has ended: this hides the progress
        if value is not None:
            self.result, self.map, self.map_problems = value
            self._stale = case != self.case
            self._draw()
            self._show_status(self._summary())
            if self._stale and self.live.isChecked() and self.isVisible():
                self._run_soon()
        elif isinstance(error, list):
            self._refused(error)
        else:
            self._stale = True
            self._show_status(f"Study {error}" + ("; the previous result is kept." if self.result else "."))
        self.finished.emit()

    def _refused(self, problems) -> None:
        """Mark the settings the refusal names: study.start / stop, and the swept input's own
        start and stop (``end_problems``: which end a problem is about, not read from its words)."""
        case = self.case
        ends = []
        if case is not None and not settings_problems(case):  # a key that can be swept, numbers
            ends = [(part, part_problem(part, p)) for part, p in end_problems(case, settings_study(case).axes[0])]
        for w, end in ((self.start, "start"), (self.stop, "stop")):
            bad = [m for k, _v, m in problems if k == w.objectName()]
            bad += [p.message for part, p in ends if part == end and p in problems]
            if bad:
                self._mark(w, bad[0])
        self._show_status("Study refused: " + "; ".join(format_problem(*p) for p in problems)
                          + ("; the previous result is kept." if self.result is not None else "."), error=True)

    # --- drawing ------------------------------------------------------------------------
    def _summary(self) -> str:
        r = self.result
        if r is None:
            return ""
        lines = limit_lines(r)
        lines[0] = lines[0][:1].upper() + lines[0][1:]
        reason = inert_reason(r.study.case, r.study.axes[0].key)
        if reason:
            lines.append(f"{r.study.axes[0].key} has no effect on this case: {reason}.")
        if any(np.any(~c.all_admissible & np.isfinite(c.YQ_flange)) for c in r.cases):  # hollow markers drawn
            lines.append("Hollow markers: a study point with a speed that has no single admissible contact state "
                         "(not assessable there; the worst value is over the other speeds).")
        if self.map_problems:
            lines.append("No heat map: " + "; ".join(format_problem(*p) for p in self.map_problems))
        if r.study.case != self.case:
            lines.insert(0, "The case has changed since this study: Run to update it.")
        return "\n".join(lines)

    def _fill_map_cases(self) -> None:
        assert self.result is not None  # a study is shown
        labels = [f"({c.number}) {c.label}" for c in self.result.cases]
        if [self.map_case.itemText(i) for i in range(self.map_case.count())] != labels:
            current = self.map_case.currentText()
            self.map_case.blockSignals(True)
            self.map_case.clear()
            self.map_case.addItems(labels)
            # the case shown before, if it is still there; else the last (the paper's (4))
            self.map_case.setCurrentIndex(labels.index(current) if current in labels else len(labels) - 1)
            self.map_case.blockSignals(False)

    def _draw(self) -> None:
        self._draw_lines()
        self._fill_map_cases()
        self._draw_map()

    def _draw_lines(self) -> None:
        """The line plot of the study shown, the quantity chosen (``quantity``)."""
        assert self.result is not None  # a study is shown
        self.lines.draw(self.result, self.quantity.currentData())

    def _draw_map(self, *_) -> None:
        """The heat map of the study shown, the coupling case chosen (``map_case``)."""
        self.heat_map.draw(self.result, self.map, self.map_problems, self.map_case.currentIndex(),
                           self.map_case.currentText())

    @property
    def contour_level(self) -> float | None:
        """The level of the heat map's red line: the Y/Q limit of the study shown."""
        return self.heat_map.contour_level

