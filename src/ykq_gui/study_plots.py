"""The Study tab's diagrams (docs/study.md): ``StudyLines``, the line plot of the worst value of
a quantity (``QUANTITIES``) against the swept input for every coupling case, with its limits
and their crossings, and ``StudyMap``, the heat map of Y/Q flange over radius x speed with the
Y/Q limit as a red contour line, a colour bar and a hover read-out. Each owns its plot widget
and its items; the tab (``study_tab``) builds them and draws a study into them."""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QRectF, Qt
from PySide6.QtWidgets import QLabel

from ykq_engine import GridResult
from ykq_engine.case import parse_coupling_key
from ykq_engine.studies.maps import case_admissible
from ykq_engine.studies.study import StudyResult

from .labels import label
from .plot_parts import curve_style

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
                    "Largest \u0394Q/Q\u2080 of the flanging wheel on twisted track",
                    "\u0394Q/Q\u2080 of the flanging wheel [\u2013]",
                    (("dQ/Q0 twist", "unloading_limit", 2, ""),)),
}
#: the QUANTITIES of the twisted track: offered only where twist.enabled
TWIST_QUANTITIES = ("YQ_flange_twist", "dQ_Q0_twist")
MAP_NOTE = "Blank: V > V_max(R), or no single admissible contact state. Red line: the Y/Q limit."
LIMIT_COLOURS = {"Nadal": "#000000", "Y/Q limit": "#d50000", "Prud'homme": "#6a1b9a", "Y/Q twist": "#e65100",
                 "dQ/Q0 twist": "#e65100"}


def key_text(key: str) -> str:
    """A swept input as the tab's combo box lists it and the line plot's axis names it:
    "Curve radius R  (track.radius_m)"."""
    ck = parse_coupling_key(key)
    name = f"{label(key)} of case ({ck[0] + 1})" if ck is not None else label(key)
    return f"{name}  ({key})"


#: at most about this many points per drawn line (two per bin): far more than a plot is wide
DRAWN_BINS = 2000



def _set_title(plot_item: pg.PlotItem, text: str) -> None:
    """The plot's title in 9 pt."""
    plot_item.setTitle(text, size="9pt")


def _cut_long_titles(plot_item: pg.PlotItem) -> None:
    """A title wider than the plot is cut at its ends instead of widening the plot's layout
    beyond its view (which pushed the right end of the x axis and the heat map's colour bar out
    of sight): the title label asks for no minimum width each time it measures its text (its
    ``updateMin``, on every new text and every resize)."""
    label = plot_item.titleLabel
    measure = label.updateMin

    def update_min() -> None:
        measure()
        label.setMinimumWidth(0)

    label.updateMin = update_min
    update_min()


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


class StudyLines:
    """The line plot (``plot``, "study.line_plot") and its ``legend``; ``draw`` shows a study in it."""

    def __init__(self) -> None:
        # named after construction: PlotWidget passes its keyword arguments to its PlotItem, which
        # plotted an empty curve for objectName= and left the widget without its name
        self.plot = pg.PlotWidget()
        self.plot.setObjectName("study.line_plot")
        lp = self.plot.getPlotItem()
        lp.showGrid(x=True, y=True, alpha=0.25)
        lp.getAxis("left").enableAutoSIPrefix(False)  # quotients below 1 read as they are, not "(x0.001)"
        _cut_long_titles(lp)
        self.legend = lp.addLegend(offset=(-10, 10))
        # the line plot's items, made once and given new data by each draw (``draw``)
        self._line_numbers: tuple[int, ...] | None = None  # the coupling cases of the curves
        self._curves: list[pg.PlotDataItem] = []
        self._rings: list[pg.PlotDataItem] = []
        self._legend_texts: list[str] | None = None
        self._limit_items: dict[str, tuple[pg.PlotDataItem, pg.TextItem]] = {}
        self._crossings: list[tuple[pg.PlotDataItem, pg.TextItem]] = []
        self._line_texts: dict[str, str] = {}

    def draw(self, r: StudyResult, name: str) -> None:
        """The quantity ``name`` (a key of ``QUANTITIES``) of study ``r`` per coupling case against
        the swept input, its limits dashed and labelled on the left, and where each is crossed.
        The items are made once (``_line_items``, ``_limit_item``, ``_crossing_items``) and given
        new data here, as the speed diagrams do: a redraw then costs the new points, not new
        items; those not needed are hidden."""
        a = r.study.axes[0]
        x = r.values[0]
        _short, title, left, limits = QUANTITIES[name]
        lp = self.plot.getPlotItem()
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
        lp = self.plot.getPlotItem()
        if where == "title":
            _set_title(lp, text)
        else:
            lp.setLabel(where, text)

    def _line_items(self, cases) -> tuple[list[pg.PlotDataItem], list[pg.PlotDataItem]]:
        """The curve of every coupling case (in the legend) and its rings around the points that
        are not assessable: made anew when the coupling cases' numbers change; the legend made
        anew when its texts change (a case renamed)."""
        lp = self.plot.getPlotItem()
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
            lp = self.plot.getPlotItem()
            lp.addItem(line)
            lp.addItem(text)
            self._limit_items[limit_name] = (line, text)
        return self._limit_items[limit_name]

    def _crossing_items(self, count: int) -> list[tuple[pg.PlotDataItem, pg.TextItem]]:
        """At least ``count`` crossings' cross and label (a pool that grows as a study needs)."""
        lp = self.plot.getPlotItem()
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


class StudyMap:
    """The heat map (``plot``, "study.map_plot": ``image``, ``colour_bar``, the limit's ``contour``
    at ``contour_level``) and its hover ``readout`` ("study.readout"); ``draw`` shows a study's map."""

    def __init__(self) -> None:
        self.plot = pg.PlotWidget()
        self.plot.setObjectName("study.map_plot")
        mp = self.plot.getPlotItem()
        mp.setLabel("bottom", "curve radius R [m]")
        mp.setLabel("left", "speed V [km/h]")
        _cut_long_titles(mp)
        self.image = pg.ImageItem(axisOrder="col-major")
        mp.addItem(self.image)
        self.colour_bar = pg.ColorBarItem(values=(0.0, 1.0), colorMap=pg.colormap.get("viridis"),
                                          label="Y/Q flange [\u2013]", interactive=False)
        self.colour_bar.setImageItem(self.image, insert_in=mp)
        self.contour = pg.PlotCurveItem(pen=pg.mkPen("#ff1744", width=2.5), connect="pairs")
        self.contour.setZValue(5)
        mp.addItem(self.contour)
        self.contour_level: float | None = None
        self._grid: GridResult | None = None  # the map shown (None: no map)
        self._data: np.ndarray | None = None  # its values shown, of the coupling case chosen
        self.readout = QLabel(MAP_NOTE)
        self.readout.setObjectName("study.readout")
        self.readout.setToolTip("The heat map's value under the cursor")
        self.plot.scene().sigMouseMoved.connect(self._hover)

    def draw(self, result: StudyResult | None, g: GridResult | None, problems: list, index: int, chosen: str) -> None:
        """The heat map of study ``result`` (its map ``g``, or None with the map's ``problems``) for
        the coupling case at ``index`` of the study's cases, ``chosen`` its label "(4) ..."."""
        mp = self.plot.getPlotItem()
        if g is None or result is None or not result.cases:
            self.image.clear()
            self.contour.setData([], [])
            self._grid, self._data = None, None
            if problems:
                _set_title(mp, "No heat map (see below)")
            return
        k = min(max(0, index), len(result.cases) - 1)
        yq = np.where(case_admissible(g, k), g.YQ_flange[k], np.nan)  # blank where this case is not assessable
        self._grid, self._data = g, yq
        r, v = g.radius_m, g.speed_kmh
        limit = float(result.study.case.limits.yq_limit)  # the map is of the base case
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
        _set_title(mp, map_title(chosen.split(" ")[0], yq, limit, self.contour.xData))

    def _hover(self, pos) -> None:
        """The read-out of the point under the cursor (``pos`` in the scene)."""
        data = self._data
        if self._grid is None or data is None:
            return
        p = self.plot.getPlotItem().vb.mapSceneToView(pos)
        r, v = self._grid.radius_m, self._grid.speed_kmh
        if not (r[0] <= p.x() <= r[-1] and v[0] <= p.y() <= v[-1]):
            self.readout.setText(MAP_NOTE)
            return
        i, j = int(np.abs(r - p.x()).argmin()), int(np.abs(v - p.y()).argmin())
        value = data[i, j]
        if np.isfinite(value):
            text = f"Y/Q flange {value:.3f}"
        elif v[j] > self._grid.vmax_kmh[i]:
            text = f"beyond V_max = {self._grid.vmax_kmh[i]:.1f} km/h"
        else:
            text = "not assessable (no single admissible contact state)"
        self.readout.setText(f"R = {r[i]:.1f} m, V = {v[j]:.1f} km/h: {text}")
