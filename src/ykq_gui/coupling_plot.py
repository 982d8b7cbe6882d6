"""The Coupling tab's small diagram: the buffer force F of the coupling geometry against the curve
radius for the three screw-tightening levels (``coupling.geometry.force_against_radius``, no
train force), the case's radius marked. The widget draws what the engine gives; no physics here."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QSizePolicy

from ykq_engine.case import RADIUS_MIN_WITH_EXPLICIT_S_M
from ykq_engine.coupling import geometry as cg

#: the levels drawn, with their colours (Okabe-Ito, as the result plots) and line styles
LEVELS = (("none", "#0072B2", None), ("half", "#D55E00", (6, 3)), ("full", "#009E73", (2, 2)))
R_MIN_M, R_MAX_M, R_STEP_M = 100.0, 350.0, 2.5


def radii_for(radius_m: float | None) -> np.ndarray:
    """The radii of the diagram: 100-350 m every 2.5 m, on to the case's radius if it is wider
    or tighter (from 50 m with the over-widening given)."""
    if radius_m is None or not np.isfinite(radius_m):
        lo, hi = R_MIN_M, R_MAX_M
    else:
        hi = max(R_MAX_M, float(radius_m))
        lo = min(R_MIN_M, max(RADIUS_MIN_WITH_EXPLICIT_S_M, R_STEP_M * np.floor(float(radius_m) / R_STEP_M)))
    return np.arange(lo, hi + 0.5 * R_STEP_M, R_STEP_M)


class _Markers(pg.PlotDataItem):
    """The markers at the case's radius, set when the diagram is shown or the data is read
    (``getData``): the engine's F at that radius is not computed on every edit of a hidden tab."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.pending: Callable[[], None] | None = None  # sets the data

    def catch_up(self) -> None:
        if self.pending is not None:
            set_data, self.pending = self.pending, None
            set_data()

    def getData(self):  # noqa: N802 (pyqtgraph's name)
        self.catch_up()
        return super().getData()


class CouplingForcePlot(pg.PlotWidget):
    """F [kN] against R [m]: one curve per tightening level, a vertical line at the case's radius
    and a marker where each curve crosses it. ``curves[level]`` and ``radius_line`` are the
    items (tests read them)."""

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self.setObjectName("coupling.force_plot")
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Fixed)
        self.setFixedHeight(max(150, self.fontMetrics().height() * 10))
        self.setToolTip("Buffer force F of the inner buffers from the coupling geometry "
                        "(docs/coupling-geometry.md, section 7), no train force; the line marks the "
                        "case's radius")
        pi = self.getPlotItem()
        pi.setMenuEnabled(False)
        pi.hideButtons()
        pi.showGrid(x=True, y=True, alpha=0.25)
        pi.setLabel("bottom", "R [m]")
        pi.setLabel("left", "F [kN]")
        pi.setMouseEnabled(x=False, y=False)
        self.legend = pi.addLegend(offset=(-6, 2), labelTextSize="8pt", verSpacing=-6, colCount=3,
                                   brush=pg.mkBrush(255, 255, 255, 230))
        self.curves: dict[str, pg.PlotDataItem] = {}
        for level, colour, dash in LEVELS:
            pen = pg.mkPen(colour, width=2)
            if dash is not None:
                pen.setDashPattern(list(dash))
            self.curves[level] = pi.plot([], [], pen=pen, name=f"screw {level}", connect="finite")
        self.markers = _Markers([], [], pen=None, symbol="o", symbolSize=7,
                                symbolBrush=[c for _, c, _ in LEVELS], symbolPen="w")
        pi.addItem(self.markers)
        self.radius_line = pg.InfiniteLine(angle=90, movable=False, pen=pg.mkPen("#37474f", width=1,
                                                                                   style=Qt.PenStyle.DashLine))
        pi.addItem(self.radius_line)
        self.radii = radii_for(None)
        self._shown: tuple[cg.CouplingGeometry, int] | None = None  # (geometry, radii range) drawn
        self._marked: tuple[tuple[cg.CouplingGeometry, int], float] | None = None  # (that, radius) marked

    def show_geometry(self, geometry: cg.CouplingGeometry | None, radius_m: float | None) -> None:
        """Draw F(R) of ``geometry`` (None or an invalid geometry: empty) and mark ``radius_m``."""
        valid = geometry if geometry is not None and not cg.problems(geometry) else None
        radii = radii_for(radius_m)
        key = (valid, radii.size) if valid is not None else None
        if key != self._shown:
            self._shown = key
            self.radii = radii
            if valid is not None:
                states = cg.force_against_radius(valid, radii, tuple(lv for lv, _, _ in LEVELS))
                for level, item in self.curves.items():
                    item.setData(radii, states[level].inner_force_kN)
                top = np.nanmax([np.nanmax(states[lv].inner_force_kN) for lv in self.curves] + [1.0])
                self.getPlotItem().setYRange(0.0, 1.4 * float(top), padding=0)  # room for the legend
            else:
                for item in self.curves.values():
                    item.setData([], [])
            self.getPlotItem().setXRange(float(radii[0]), float(radii[-1]), padding=0.02)
        r = float(radius_m) if radius_m is not None and np.isfinite(radius_m) and radius_m > 0 else None
        self.radius_line.setVisible(r is not None)
        if r is not None:
            self.radius_line.setValue(r)
        marked = (key, r) if key is not None and r is not None else None
        if marked == self._marked:
            return
        self._marked = marked
        if valid is not None and r is not None:  # marked: when shown or read
            self.markers.pending = lambda: self._mark(valid, r)
            if self.isVisible():
                self.markers.catch_up()
        else:
            self.markers.pending = None
            self.markers.setData([], [])

    def _mark(self, geometry: cg.CouplingGeometry, radius_m: float) -> None:
        at = cg.force_against_radius(geometry, [radius_m], tuple(lv for lv, _, _ in LEVELS))
        f = [float(at[lv].inner_force_kN[0]) for lv, _, _ in LEVELS]
        self.markers.setData([radius_m] * len(f), f)

    def showEvent(self, event) -> None:  # noqa: N802 (Qt's name)
        self.markers.catch_up()  # the markers of the radius edited while the tab was hidden
        super().showEvent(event)
