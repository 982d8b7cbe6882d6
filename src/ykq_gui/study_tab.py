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
import pyqtgraph as pg
from PySide6.QtCore import QRectF, Qt, QTimer, Signal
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
from ykq_engine.case import format_problem, parse_coupling_key
from ykq_engine.studies.maps import MAP_CHUNK_RADII, MAP_RADII, case_admissible, heat_map_axes, radius_speed_map_steps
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
from .plot_parts import curve_style
from .steps import StepRunner

PROGRESS_DELAY_MS = 500
#: the engine's chunk for the GUI: about 40 ms a step (docs/study.md, "Speed")
GUI_CHUNK_POINTS = 25_000
#: the swept-input list's role holding why an input has no effect on the case (None: it has)
INERT_ROLE = Qt.ItemDataRole.UserRole + 1
#: what the line plot can show: (StudyCase attribute, the title, the left axis, the limits drawn as
#: (name as in Crossing.limit_name, StudyResult attribute, decimals of its label, unit))
QUANTITIES = {
    "YQ_flange": ("worst Y/Q flange", "Worst flanging-wheel Y/Q over the speeds V \u2264 V_max",
                  "worst Y/Q flange [\u2013]  (> 0: flange pressed on its rail)",
                  (("Nadal", "nadal", 2, ""), ("Y/Q limit", "yq_limit", 2, ""))),
    "SumY_abs_kN": ("max |\u03a3Y|", "Largest |\u03a3Y| of either axle over the speeds V \u2264 V_max",
                    "max |\u03a3Y| [kN]  (lateral force of the track on an axle)",
                    (("Prud'homme", "prudhomme_kN", 2, " kN"),)),
    "Y1_kN": ("Y\u2081 of max |Y\u2081|", "Y\u2081 of the largest |Y\u2081| over the speeds V \u2264 V_max",
              "Y\u2081 [kN]  (< 0: axle 1 guided by the exterior rail)", ()),
    # the twisted-track load case (listed where the case enables it: TWIST_QUANTITIES)
    "YQ_flange_twist": ("worst Y/Q twisted track",
                        "Worst Y/Q on twisted track over the speeds V \u2264 V_max",
                        "worst Y/Q on twisted track [\u2013]",
                        (("Y/Q twist", "yq_twist_limit", 2, ""),)),
    "dQ_Q0_twist": ("max \u0394Q/Q\u2080 twisted track",
                    "Largest unloading \u0394Q/Q\u2080 of the flanging wheel on twisted track",
                    "\u0394Q/Q\u2080 of the flanging wheel [\u2013]",
                    (("dQ/Q0 twist", "unloading_limit", 2, ""),)),
}
#: the QUANTITIES of the twisted track: offered only where twist.enabled
TWIST_QUANTITIES = ("YQ_flange_twist", "dQ_Q0_twist")
MAP_NOTE = "Blank: V > V_max(R), or no single admissible contact state. Red line: the Y/Q limit."
LIMIT_COLOURS = {"Nadal": "#000000", "Y/Q limit": "#d50000", "Prud'homme": "#6a1b9a", "Y/Q twist": "#e65100",
                 "dQ/Q0 twist": "#e65100"}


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


#: at most about this many points per drawn line (two per bin): far more than a plot is wide
DRAWN_BINS = 2000


def drawn_points(x: np.ndarray, y: np.ndarray, bins: int = DRAWN_BINS) -> tuple[np.ndarray, np.ndarray]:
    """The points of a long study line worth drawing: in each of ``bins`` runs of points its
    highest and its lowest, the first and the last point, and the points on either side of a gap
    (NaN), all in their order. A 100 000-point line is then drawn from about 4000 of its own
    points with every peak, end and gap in place (pyqtgraph's own 'peak' downsampling drops the
    points after the last whole run, the end of the range, and blanks a run with one NaN), and a
    repaint does not hold the window."""
    n = y.size
    if n <= 2 * bins:
        return x, y
    per = -(-n // bins)
    runs = -(-n // per)
    padded = np.full(runs * per, np.nan)
    padded[:n] = y
    r = padded.reshape(runs, per)
    missing = np.isnan(r)
    start = np.arange(runs) * per
    hi = np.argmax(np.where(missing, -np.inf, r), axis=1) + start
    lo = np.argmin(np.where(missing, np.inf, r), axis=1) + start
    gap = np.isnan(y)
    edges = np.flatnonzero(gap[1:] != gap[:-1])
    keep = np.unique(np.concatenate([hi, lo, edges, edges + 1, [0, n - 1]]))
    keep = keep[keep < n]
    return x[keep], y[keep]


def map_title(case: str, yq: np.ndarray, limit: float, contour_x) -> str:
    """The heat map's title: which case, and the red line where Y/Q reaches the limit, or
    that it is not reached anywhere (the largest value) or exceeded everywhere (the smallest)."""
    head = f"Y/Q flange of case {case}"
    finite = yq[np.isfinite(yq)]
    if contour_x is not None and len(contour_x):
        return f"{head}; red line: Y/Q = {limit:g}"
    if not finite.size:
        return f"{head}: no admissible point"
    if float(finite.max()) < limit:
        return f"{head}; {limit:g} not reached (max {finite.max():.3f}): no red line"
    if float(finite.min()) > limit:
        return f"{head}; above {limit:g} everywhere (min {finite.min():.3f}): no red line"
    return f"{head}; {limit:g} only at single points: no red line"


def limit_contour(data: np.ndarray, level: float, radii: np.ndarray, speeds: np.ndarray):
    """The line where ``data`` (radii x speeds, NaN where blank) equals ``level``, as x, y arrays
    of segment pairs in (R, V): marching squares (``pyqtgraph.functions.isocurve``) on the
    grid, keeping only the cells whose four corners have a value, so that no line is drawn
    along a blank (beyond V_max, not assessable)."""
    finite = np.isfinite(data)
    if not finite.any() or data.shape[0] < 2 or data.shape[1] < 2:
        return np.zeros(0), np.zeros(0)
    filled = np.where(finite, data, float(np.nanmin(data)) - 1.0)
    segments = pg.functions.isocurve(filled, level, connected=False)
    if not segments:
        return np.zeros(0), np.zeros(0)
    pts = np.asarray(segments, dtype=float)  # (n, 2 ends, 2): isocurve's coordinates are index + 0.5
    mid = pts.mean(axis=1) - 0.5
    i = np.clip(np.floor(mid[:, 0]).astype(int), 0, data.shape[0] - 2)
    j = np.clip(np.floor(mid[:, 1]).astype(int), 0, data.shape[1] - 2)
    keep = finite[i, j] & finite[i + 1, j] & finite[i, j + 1] & finite[i + 1, j + 1]
    pts = pts[keep] - 0.5
    dr = (radii[-1] - radii[0]) / (radii.size - 1)
    dv = (speeds[-1] - speeds[0]) / (speeds.size - 1)
    return (radii[0] + pts[..., 0] * dr).ravel(), (speeds[0] + pts[..., 1] * dv).ravel()


#: the line plot's items are stacked by their Z: the curves (and their rings) at 0, 1, ... per
#: case, the limit lines and their labels above them, the crossings above those
_LIMIT_Z = 1000.0
_CROSSING_Z = 2000.0


def _hide(item) -> None:
    """Hide an item of the line plot no longer needed; a label says nothing while hidden."""
    if item.isVisible():
        item.setVisible(False)
        if isinstance(item, pg.TextItem):
            item.setText("")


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


def key_text(key: str) -> str:
    """A swept input as the combo box lists it: "Curve radius R  (track.radius_m)"."""
    ck = parse_coupling_key(key)
    name = f"{label(key)} of case ({ck[0] + 1})" if ck is not None else label(key)
    return f"{name}  ({key})"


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
        self._map_data: np.ndarray | None = None  # the heat map's values shown (None: no map)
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

        # named after construction: PlotWidget passes its keyword arguments to its PlotItem, which
        # plotted an empty curve for objectName= and left the widget without its name
        self.line_plot = _named(pg.PlotWidget(), "study.line_plot")
        lp = self.line_plot.getPlotItem()
        lp.showGrid(x=True, y=True, alpha=0.25)
        self.legend = lp.addLegend(offset=(-10, 10))
        # the line plot's items, made once and given new data by each draw (``_draw_lines``)
        self._line_numbers: tuple[int, ...] | None = None  # the coupling cases of the curves
        self._curves: list[pg.PlotDataItem] = []
        self._rings: list[pg.PlotDataItem] = []
        self._legend_texts: list[str] | None = None
        self._limit_items: dict[str, tuple[pg.PlotDataItem, pg.TextItem]] = {}
        self._crossings: list[tuple[pg.PlotDataItem, pg.TextItem]] = []
        self._line_texts: dict[str, str] = {}
        self.map_plot = _named(pg.PlotWidget(), "study.map_plot")
        mp = self.map_plot.getPlotItem()
        mp.setLabel("bottom", "curve radius R [m]")
        mp.setLabel("left", "speed V [km/h]")
        self.image = pg.ImageItem(axisOrder="col-major")
        mp.addItem(self.image)
        self.colour_bar = pg.ColorBarItem(values=(0.0, 1.0), colorMap=pg.colormap.get("viridis"),
                                          label="Y/Q flange [\u2013]", interactive=False)
        self.colour_bar.setImageItem(self.image, insert_in=mp)
        self.contour = pg.PlotCurveItem(pen=pg.mkPen("#ff1744", width=2.5), connect="pairs")
        self.contour.setZValue(5)
        mp.addItem(self.contour)
        self.contour_level: float | None = None
        self.readout = _named(QLabel(MAP_NOTE), "study.readout")
        self.readout.setToolTip("The heat map's value under the cursor")
        self.map_plot.scene().sigMouseMoved.connect(self._hover)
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
        """The quantity chosen (``QUANTITIES``) per coupling case against the swept input, its
        limits dashed and labelled on the left, and where each is crossed. The items are made
        once (``_line_items``, ``_limit_item``, ``_crossing_items``) and given new data here, as
        the speed diagrams do: a redraw then costs the new points, not new items; those not
        needed are hidden."""
        r = self.result
        assert r is not None  # a study is shown
        a = r.study.axes[0]
        x = r.values[0]
        name = self.quantity.currentData()
        _short, title, left, limits = QUANTITIES[name]
        lp = self.line_plot.getPlotItem()
        unit = a.unit if a.unit not in ("", "-") else ""
        self._line_text("title", title)
        self._line_text("left", left)
        self._line_text("bottom", f"{key_text(a.key)}" + (f" [{unit}]" if unit else ""))
        values = [getattr(c, name) for c in r.cases]
        finite = [y[np.isfinite(y)] for y in values]
        top = max([0.0] + [float(f.max()) for f in finite if f.size])
        low = min([0.0] + [float(f.min()) for f in finite if f.size])
        curves, rings = self._line_items(r.cases)
        symbol = "o" if x.size <= 60 else None
        new_symbol = bool(curves) and curves[0].opts["symbol"] != symbol  # a study of more (or fewer) points
        resample = new_symbol
        for c, y, curve, ring in zip(r.cases, values, curves, rings, strict=True):
            curve.setData(*drawn_points(x, y))
            if new_symbol:
                curve.setSymbol(symbol)
            if not curve.isVisible():  # hidden by a click on its legend entry: shown again by a redraw
                curve.setVisible(True)
                resample = True
            if name in TWIST_QUANTITIES:
                assert c.n_not_admissible_twist is not None  # a study with the twisted track (y above)
                bad = (c.n_not_admissible_twist > 0) & np.isfinite(y)
            else:
                bad = ~c.all_admissible & np.isfinite(y)
            if np.any(bad):
                ring.setData(x[bad], y[bad])
                ring.setVisible(True)
            else:
                _hide(ring)
        if resample:  # the legend's samples draw the curves' symbol and visibility too
            for sample, _label in self.legend.items:
                sample.update()
        names = [n for n, *_ in limits]
        for limit_name, (line, text) in self._limit_items.items():
            if limit_name not in names:
                _hide(line)
                _hide(text)
        for j, (limit_name, attr, decimals, limit_unit) in enumerate(limits):
            line, text = self._limit_item(limit_name)
            lv = getattr(r, attr)
            if lv is None or not np.any(np.isfinite(lv)):  # the twisted track is off
                _hide(line)
                _hide(text)
                continue
            # one above the other in the order of ``limits``, each label above its own line
            line.setZValue(_LIMIT_Z + 2 * j)
            text.setZValue(_LIMIT_Z + 2 * j + 1)
            line.setData(*drawn_points(x, lv))
            line.setVisible(True)
            lo_text, hi_text = f"{float(np.min(lv)):.{decimals}f}", f"{float(np.max(lv)):.{decimals}f}"
            value_text = lo_text if lo_text == hi_text else f"{lo_text} \u2026 {hi_text}"  # follows the input
            text.setText(f"{limit_name} {value_text}{limit_unit}")
            text.setPos(float(np.min(x)), float(lv[0]))
            text.setVisible(True)
            top = max(top, float(np.max(lv)))
        raw_span = float(np.ptp(x))
        span = raw_span or 1.0
        below_line: dict[str, int] = {}  # labels already under each limit line
        shown = [cr for cr in r.crossings if cr.limit_name in names]
        for cr, (marker, t) in zip(shown, self._crossing_items(len(shown)), strict=False):
            colour, _ = curve_style(cr.number)
            marker.setData([cr.value], [cr.limit])
            marker.setVisible(True)
            right = (cr.value - float(np.min(x))) > 0.5 * span  # the label runs towards the middle
            # under the limit line (its name is above it, on the left), one row per crossing, on a
            # white ground: "(4) exceeds 0.8 above R = 313 m" (the whole text is listed below the plot)
            row = below_line.get(cr.limit_name, 0)
            below_line[cr.limit_name] = row + 1
            t.setColor(colour)
            t.setText(f"({cr.number}) {cr.phrase}")
            t.setAnchor((1.0 if right else 0.0, -0.15 - 1.1 * row))
            t.setPos(cr.value, cr.limit)
            t.setVisible(True)
        for marker, t in self._crossings[len(shown):]:  # the spare ones of a study with more crossings
            _hide(marker)
            _hide(t)
        x0 = float(np.min(x))
        if raw_span > 0:
            lp.setXRange(x0, float(np.max(x)), padding=0.02)
        else:  # one study point: a window around it
            half = 0.05 * abs(x0) or 1.0
            lp.setXRange(x0 - half, x0 + half, padding=0)
        low *= 1.1
        height = (top - low) or 1.0
        # head room above the highest line for the legend (one row per case)
        lp.setYRange(low, top + height * (0.08 + 0.055 * len(r.cases)) + 0.02 * height, padding=0)

    def _line_text(self, where: str, text: str) -> None:
        """The line plot's title ("title") or an axis label: set only when it changes (a new
        label lays the plot out again)."""
        if self._line_texts.get(where) == text:
            return
        self._line_texts[where] = text
        lp = self.line_plot.getPlotItem()
        if where == "title":
            lp.setTitle(text, size="9pt")
        else:
            lp.setLabel(where, text)

    def _line_items(self, cases) -> tuple[list[pg.PlotDataItem], list[pg.PlotDataItem]]:
        """The curve of every coupling case (in the legend) and its rings around the points that
        are not assessable: made anew when the coupling cases' numbers change; the legend made
        anew when its texts change (a case renamed)."""
        lp = self.line_plot.getPlotItem()
        numbers = tuple(c.number for c in cases)
        if numbers != self._line_numbers:
            for item in self._curves + self._rings:
                lp.removeItem(item)  # and its legend entry
            self._curves, self._rings = [], []
            for k, n in enumerate(numbers):
                colour, style = curve_style(n)
                curve = pg.PlotDataItem(pen=pg.mkPen(colour, width=2, style=style), connect="finite", symbol=None,
                                        symbolSize=4, symbolPen=colour, symbolBrush=colour)
                ring = pg.PlotDataItem(pen=None, symbol="o", symbolSize=9, symbolBrush=None,
                                       symbolPen=pg.mkPen(colour, width=1.5))
                # each case's rings above its own curve and below the next case's curve
                curve.setZValue(2 * k)
                ring.setZValue(2 * k + 1)
                ring.setVisible(False)
                lp.addItem(curve)  # no name yet: the legend is filled below
                lp.addItem(ring)
                self._curves.append(curve)
                self._rings.append(ring)
            self._line_numbers = numbers
            self._legend_texts = None
        texts = [f"({c.number}) {c.label}" for c in cases]
        if texts != self._legend_texts:
            self.legend.clear()
            for curve, text in zip(self._curves, texts, strict=True):
                curve.opts["name"] = text  # the curve's name is its legend entry (PlotDataItem.name)
                self.legend.addItem(curve, text)
            self._legend_texts = texts
        return self._curves, self._rings

    def _limit_item(self, limit_name: str) -> tuple[pg.PlotDataItem, pg.TextItem]:
        """The dashed line of limit ``limit_name`` and its label, made when first drawn."""
        if limit_name not in self._limit_items:
            colour = LIMIT_COLOURS[limit_name]
            line = pg.PlotDataItem(pen=pg.mkPen(colour, width=1.5, style=Qt.PenStyle.DashLine))
            text = pg.TextItem("", color=colour, anchor=(0, 1))
            lp = self.line_plot.getPlotItem()
            lp.addItem(line)
            lp.addItem(text)
            self._limit_items[limit_name] = (line, text)
        return self._limit_items[limit_name]

    def _crossing_items(self, count: int) -> list[tuple[pg.PlotDataItem, pg.TextItem]]:
        """At least ``count`` crossings' cross and label (a pool that grows as a study needs)."""
        lp = self.line_plot.getPlotItem()
        while len(self._crossings) < count:
            i = len(self._crossings)
            marker = pg.PlotDataItem(pen=None, symbol="x", symbolSize=14, symbolPen=pg.mkPen("k", width=2.5))
            t = pg.TextItem("", fill=pg.mkBrush(255, 255, 255, 210))
            # above the limit lines, each label above its own cross and below the next cross
            marker.setZValue(_CROSSING_Z + 2 * i)
            t.setZValue(_CROSSING_Z + 2 * i + 1)
            lp.addItem(marker)
            lp.addItem(t)
            self._crossings.append((marker, t))
        return self._crossings

    def _draw_map(self, *_) -> None:
        mp = self.map_plot.getPlotItem()
        if self.map is None or self.result is None or not self.result.cases:
            self.image.clear()
            self.contour.setData([], [])
            self._map_data = None
            if self.map_problems:
                mp.setTitle("No heat map (see below)", size="9pt")
            return
        g = self.map
        k = min(max(0, self.map_case.currentIndex()), len(self.result.cases) - 1)
        yq = np.where(case_admissible(g, k), g.YQ_flange[k], np.nan)  # blank where this case is not assessable
        self._map_data = yq
        r, v = g.radius_m, g.speed_kmh
        limit = float(self.result.study.case.limits.yq_limit)  # the map is of the base case
        finite = yq[np.isfinite(yq)]
        hi = max(float(finite.max()) if finite.size else 1.0, limit * 1.05)
        lo = min(0.0, float(finite.min()) if finite.size else 0.0)
        self.image.setImage(yq, autoLevels=False, levels=(lo, hi))
        dr = (float(r[-1] - r[0]) / max(r.size - 1, 1)) or 1.0
        dv = (float(v[-1] - v[0]) / max(v.size - 1, 1)) or 1.0
        self.image.setRect(QRectF(float(r[0]) - dr / 2, float(v[0]) - dv / 2, dr * r.size, dv * v.size))
        self.colour_bar.setLevels((lo, hi))
        self.contour_level = limit
        self.contour.setData(*limit_contour(yq, limit, r, v))
        mp.setTitle(map_title(self.map_case.currentText().split(" ")[0], yq, limit, self.contour.xData), size="9pt")

    def _hover(self, pos) -> None:
        data = self._map_data
        if self.map is None or data is None:
            return
        p = self.map_plot.getPlotItem().vb.mapSceneToView(pos)
        r, v = self.map.radius_m, self.map.speed_kmh
        if not (r[0] <= p.x() <= r[-1] and v[0] <= p.y() <= v[-1]):
            self.readout.setText(MAP_NOTE)
            return
        i, j = int(np.abs(r - p.x()).argmin()), int(np.abs(v - p.y()).argmin())
        value = data[i, j]
        if np.isfinite(value):
            text = f"Y/Q flange {value:.3f}"
        elif v[j] > self.map.vmax_kmh[i]:
            text = f"beyond V_max = {self.map.vmax_kmh[i]:.1f} km/h"
        else:
            text = "not assessable (no single admissible contact state)"
        self.readout.setText(f"R = {r[i]:.1f} m, V = {v[j]:.1f} km/h: {text}")
