"""The S-curve tab: propelling through an S-curve (``ykq_engine.propelling.s_curve``; docs/method.md,
"Propelling through an S-curve").

Left: the ``[propel]`` inputs (each field's objectName its case key, edited through the
document like every input: undoable, saved with the file), a Compute button and Z_max of every
layout and load state with the station and the limit that set it. Right: the layout drawn to
scale with the three wagons at the worst station at Z_max of the layout with the smallest Z_max,
and against the compressive force Z the largest flanging-wheel Y/Q over the stations (with the
Y/Q limit) and the smallest buffer overlap margin (with 0), one curve per layout and load state.

Computing (``propelling.s_curve.propel``, about 1.5 s for the paper case) runs when Compute is pressed, on
the GUI thread with a wait cursor; an edit of the case marks the result stale.

Below: the smallest radius of the S-curve that holds a given compressive force Z
(``propelling.smallest_radius.radius_for_force``, both curves of one radius; 3-7 s, on Find radius). Z is a
question asked of the case, as ``ykq-engine propel --radius-for Z``, not one of its inputs: it
is not saved with the case (its field's objectName ``radius_for.force_kN`` is no case key).
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QGuiApplication
from PySide6.QtWidgets import (
    QDoubleSpinBox,
    QFormLayout,
    QFrame,
    QGroupBox,
    QLabel,
    QPushButton,
    QScrollArea,
    QSplitter,
    QVBoxLayout,
    QWidget,
)

import ykq_engine
from ykq_engine import CaseError
from ykq_engine.case import FIELDS, format_problem
from ykq_engine.propelling import s_curve, smallest_radius

from . import labels as L
from .fields import FieldSpin

#: the inputs of the tab, in FIELDS order
KEYS = tuple(k for k in FIELDS if k.startswith("propel."))
#: width of a wagon body as drawn (plan view; drawing only, not an input)
BODY_WIDTH_M = 2.8
COLOURS = ("#1565c0", "#2e7d32", "#6a1b9a", "#ef6c00")
LIMIT_COLOUR = "#b71c1c"


def _plot(name: str, title: str, x_label: str, y_label: str) -> pg.PlotWidget:
    w = pg.PlotWidget()
    w.setObjectName(name)
    w.setBackground("w")
    pi = w.getPlotItem()
    pi.setMenuEnabled(False)
    pi.hideButtons()
    pi.setTitle(title)
    pi.showGrid(x=True, y=True, alpha=0.25)
    pi.setLabel("bottom", x_label)
    pi.setLabel("left", y_label)
    for side in ("left", "bottom"):
        pi.getAxis(side).enableAutoSIPrefix(False)
    return w


def outline(body: s_curve.Body, width_m: float = BODY_WIDTH_M) -> np.ndarray:
    """The closed outline (5, 2) of a placed wagon body (position 0 of its arrays): length over
    buffers by ``width_m``, about its centre along its axis."""
    c, h = np.asarray(body.centre)[0], float(np.asarray(body.heading_rad)[0])
    ax, nx = np.array([np.cos(h), np.sin(h)]), np.array([-np.sin(h), np.cos(h)])
    half_l, half_w = 0.5 * body.length_over_buffers_m, 0.5 * width_m
    corners = [c + sx * half_l * ax + sy * half_w * nx for sx, sy in ((1, 1), (1, -1), (-1, -1), (-1, 1), (1, 1))]
    return np.array(corners)


class PropelTab(QWidget):
    """See the module docstring. ``edited(key, value, stepped)`` as the forms' edits."""

    edited = Signal(str, object, bool)

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self.case = None
        self.result: s_curve.PropelResult | None = None
        self.radius_scan: smallest_radius.RadiusScan | None = None
        split = QSplitter(Qt.Orientation.Horizontal, self)
        # the inputs, Z_max and the radius search scroll: their height does not set the window's
        scroll = QScrollArea(split)
        scroll.setWidgetResizable(True)
        scroll.setFrameShape(QFrame.Shape.NoFrame)
        scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        left = QWidget()
        scroll.setWidget(left)
        lay = QVBoxLayout(left)
        box = QGroupBox("Propelling through an S-curve", left)
        form = QFormLayout(box)
        self.spins: dict[str, FieldSpin] = {}
        for key in KEYS:
            spin = FieldSpin(key, box)
            spin.committed.connect(self.edited)
            caption = QLabel(L.label(key), box)
            caption.setToolTip(L.tooltip(key))
            form.addRow(caption, spin)
            self.spins[key] = spin
        lay.addWidget(box)
        self.compute_button = QPushButton("Compute", left)
        self.compute_button.setObjectName("propel.compute")
        self.compute_button.setToolTip("Y/Q, |\u03a3Y| and the buffer overlap margin at every station and force, "
                                       "and Z_max, for both layouts and the empty and loaded wagon (ykq-engine propel)")
        self.compute_button.clicked.connect(self.compute)
        lay.addWidget(self.compute_button)
        self.summary = QLabel("Press Compute.", left)
        self.summary.setObjectName("propel.summary")
        self.summary.setWordWrap(True)
        self.summary.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.summary.setAlignment(Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignTop)
        self.summary.setMinimumHeight(160)  # a wrapped label in a form column gets one line's height otherwise
        lay.addWidget(self.summary)
        lay.addWidget(self._radius_box(left))
        lay.addStretch(1)
        scroll.setMinimumWidth(left.sizeHint().width() + scroll.verticalScrollBar().sizeHint().width())
        right = QSplitter(Qt.Orientation.Vertical, split)
        self.layout_plot = _plot("propel.layout_plot", "Layout to scale", "X [m]", "Y [m]")
        self.layout_plot.getPlotItem().setAspectLocked(True)
        self.yq_plot = _plot("propel.yq_plot", "Largest flanging-wheel Y/Q over the stations",
                             "compressive force Z [kN]", "Y/Q")
        self.margin_plot = _plot("propel.margin_plot", "Smallest buffer overlap margin over the stations",
                                 "compressive force Z [kN]", "margin [mm]")
        for w in (self.layout_plot, self.yq_plot, self.margin_plot):
            right.addWidget(w)
        self.yq_plot.getPlotItem().addLegend(offset=(8, 4))
        outer = QVBoxLayout(self)
        outer.setContentsMargins(0, 0, 0, 0)
        outer.addWidget(split)
        split.setStretchFactor(0, 0)
        split.setStretchFactor(1, 1)

    def _radius_box(self, parent) -> QGroupBox:
        """The force Z, Find radius and the answer (see the module docstring)."""
        box = QGroupBox("Smallest radius for a force", parent)
        form = QFormLayout(box)
        self.radius_force = QDoubleSpinBox(box)
        self.radius_force.setObjectName("radius_for.force_kN")
        self.radius_force.setRange(0.0, 2000.0)
        self.radius_force.setDecimals(1)
        self.radius_force.setSingleStep(10.0)
        self.radius_force.setSuffix(" kN")
        self.radius_force.setValue(100.0)
        self.radius_force.setToolTip("the compressive force Z the S-curve must hold (0 ... 2000 kN; not saved "
                                     "with the case)")
        form.addRow(QLabel("compressive force Z", box), self.radius_force)
        self.radius_button = QPushButton("Find radius", box)
        self.radius_button.setObjectName("radius_for.compute")
        self.radius_button.setToolTip("the smallest radius of the S-curve (both curves alike, propel.radius_1_m's "
                                      "range in steps of 2 m) at which every limit holds at every station for "
                                      "the forces 0 ... Z on both layouts (ykq-engine propel --radius-for Z)")
        self.radius_button.clicked.connect(self.find_radius)
        form.addRow(self.radius_button)
        self.radius_answer = QLabel("Press Find radius.", box)
        self.radius_answer.setObjectName("radius_for.answer")
        self.radius_answer.setWordWrap(True)
        self.radius_answer.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.radius_answer.setMinimumHeight(120)  # wrapped text in a form row gets one line's height otherwise
        form.addRow(self.radius_answer)
        return box

    def find_radius(self) -> None:
        if self.case is None:
            return
        QGuiApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)
        try:
            with np.errstate(all="ignore"):
                scan = smallest_radius.radius_for_force(self.case, float(self.radius_force.value()))
        except CaseError as exc:
            self.radius_answer.setText("\n".join(format_problem(*p) for p in exc.problems))
            return
        finally:
            QGuiApplication.restoreOverrideCursor()
        self.radius_scan = scan
        self.radius_answer.setText(self.radius_text(scan))

    @staticmethod
    def radius_text(scan: smallest_radius.RadiusScan) -> str:
        """The answer as shown: the smallest radius (or that none holds), the holding intervals
        and the limit first exceeded over the radius grid."""
        r = scan.radius_m
        if not scan.found:
            head = f"No radius from {r[0]:g} to {r[-1]:g} m holds Z = {scan.force_kN:g} kN."
        elif scan.tolerance_m > 0.0:
            head = (f"Smallest radius that holds Z = {scan.force_kN:g} kN: R = {scan.smallest_m:.2f} m "
                    f"(to {scan.tolerance_m:.3f} m); below it {scan.below_limit} is exceeded "
                    f"({scan.below_where}).")
        else:
            head = (f"Smallest radius that holds Z = {scan.force_kN:g} kN: R = {scan.smallest_m:g} m, the "
                    "smallest of the range.")
        lines = [head]
        if scan.intervals:
            lines.append("Radii that hold: " + ", ".join(f"{a:.2f} \u2026 {b:.2f} m" for a, b in scan.intervals) + ".")
        lines.append("Limit first exceeded: " + smallest_radius.runs_text(scan).replace(" ... ", " \u2026 ") + ".")
        return "\n".join(lines)

    def set_case(self, case) -> None:
        """The document's case changed: show its [propel] values; a result shown is stale."""
        self.case = case
        for key, spin in self.spins.items():
            spin.show_value(case.get(key))  # no edit of its own
        problems = [p for p in ykq_engine.validate(case) if str(p[0]).startswith("propel.")]
        bad = {str(p[0]) for p in problems}
        for key, spin in self.spins.items():  # marked as the forms mark theirs
            if bool(spin.property("invalid")) != (key in bad):
                spin.setProperty("invalid", key in bad)
                spin.style().unpolish(spin)
                spin.style().polish(spin)
        self.compute_button.setEnabled(not problems)
        self.radius_button.setEnabled(not problems)
        if self.radius_scan is not None and self.radius_scan.case != case:
            self.radius_answer.setText("The case has changed: press Find radius.\n\n"
                                       + self.radius_text(self.radius_scan))
        if problems:
            self.summary.setText("\n".join(format_problem(*p) for p in problems))
        elif self.result is not None and self.result.case != case:
            self.summary.setText("The case has changed: press Compute.\n\n" + self._summary_text(self.result))
        elif self.result is None:
            self.summary.setText("Press Compute.")

    def compute(self) -> None:
        if self.case is None:
            return
        QGuiApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)
        try:
            with np.errstate(all="ignore"):
                result = s_curve.propel(self.case)
        except CaseError as exc:
            self.summary.setText("\n".join(format_problem(*p) for p in exc.problems))
            return
        finally:
            QGuiApplication.restoreOverrideCursor()
        self.show_result(result)

    @staticmethod
    def _summary_text(result: s_curve.PropelResult) -> str:
        lines = ["Z_max (every limit held at every station for every force up to it):"]
        for (state, straight), r in result.results.items():
            where = (f"at station {r.z_max_station_m:.2f} m by {r.z_max_limit}" if r.reached else
                     "no limit reached up to the force to endure")
            at_least = "" if r.reached else "\u2265 "
            lines.append(f"\u2022 {state} wagon, straight {straight:g} m: {at_least}{r.z_max_kN:.1f} kN, {where}")
        return "\n".join(lines)

    def show_result(self, result: s_curve.PropelResult) -> None:
        self.result = result
        self.summary.setText(self._summary_text(result))
        for w in (self.layout_plot, self.yq_plot, self.margin_plot):
            w.getPlotItem().clear()
        first = next(iter(result.results.values())).map
        for k, ((state, straight), r) in enumerate(result.results.items()):
            m = r.map
            pen = pg.mkPen(COLOURS[k % len(COLOURS)], width=2,
                           style=Qt.PenStyle.SolidLine if state == "empty" else Qt.PenStyle.DashLine)
            name = f"{state}, straight {straight:g} m"
            self.yq_plot.plot(m.force_kN, np.nanmax(np.where(m.admissible, m.yq_flange, np.nan), axis=0),
                              pen=pen, name=name, connect="finite")
            self.margin_plot.plot(m.force_kN, np.min(m.margin_mm, axis=0), pen=pen, connect="finite")
            if r.reached:
                for w in (self.yq_plot, self.margin_plot):
                    w.addItem(pg.InfiniteLine(r.z_max_kN, angle=90, pen=pg.mkPen(COLOURS[k % len(COLOURS)],
                                                                                   width=1, style=Qt.PenStyle.DotLine)))
        limit = pg.mkPen(LIMIT_COLOUR, width=1.5, style=Qt.PenStyle.DashLine)
        self.yq_plot.addItem(pg.InfiniteLine(first.yq_limit, angle=0, pen=limit))
        self.margin_plot.addItem(pg.InfiniteLine(0.0, angle=0, pen=limit))
        self._draw_layout(result)

    def _draw_layout(self, result: s_curve.PropelResult) -> None:
        """The layout of the smallest Z_max, its three wagons at the worst station at Z_max."""
        r = min(result.results.values(), key=lambda x: x.z_max_kN)
        m = r.map
        case = result.case
        s = float(m.station_m[r.worst_index])
        own, ahead, behind = s_curve.neighbours_of(case)
        t = s_curve.train(m.layout, np.array([s]), own, ahead, behind)
        u = np.linspace(m.station_m[0] - 15.0, m.station_m[-1] + 15.0, 400)
        x, y, _, _ = s_curve.centre_line(m.layout, u)
        pi = self.layout_plot.getPlotItem()
        pi.plot(x, y, pen=pg.mkPen("#9e9e9e", width=1))
        for body, colour in ((t.behind, "#616161"), (t.wagon, LIMIT_COLOUR), (t.ahead, "#616161")):
            o = outline(body)
            pi.plot(o[:, 0], o[:, 1], pen=pg.mkPen(colour, width=2))
            for u_pivot in (body.rear_pivot_m, body.front_pivot_m):
                px, py, _, _ = s_curve.centre_line(m.layout, u_pivot)
                pi.plot(px, py, pen=None, symbol="o", symbolSize=5, symbolBrush=colour, symbolPen=None)
        pi.setTitle(f"Layout to scale (straight {m.layout.straight_m:g} m), the wagon in red")
        self.summary.setText(self._summary_text(result) + f"\n\nDrawn: the {m.load_state} wagon on the layout with "
                             f"the straight {m.layout.straight_m:g} m at station {s:.2f} m, the worst at "
                             f"Z_max = {r.z_max_kN:.1f} kN.")
