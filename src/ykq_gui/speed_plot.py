"""One diagram against the speed (``SpeedPlot``): Y1 or Y/Q of every coupling case with its
contact-state markers, the crosses of points without an admissible state, the limit lines with
their labels, the twisted track's dotted curves and the read-out under the cursor."""

from __future__ import annotations

import math

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QGraphicsItem,
    QGraphicsTextItem,
    QLabel,
    QSizePolicy,
)

from ykq_engine import columns
from ykq_engine.limits import EN14363_RULE

from .plot_parts import (
    BAD_COLOUR,
    LIMIT_BELOW,
    LIMIT_LABEL_AT,
    LIMIT_PENS,
    SYMBOLS,
    TIP_FLANGE,
    TIP_TABLE4,
    TIP_Y1,
    TWIST_DOTS,
    TWIST_LEGEND,
    Curve,
    PlotLook,
    SpeedAxis,
    curve_style,
    fit_range,
    positions_text,
)


class SpeedPlot(pg.PlotWidget):
    """One diagram: ``kind`` "Y1" or "YQ". ``curves`` are the Y1 curves (Y1) or the Table 4
    quotient (YQ), ``flange_curves`` the flanging wheel's quotient (YQ), one per enabled case in
    the order of ``result.cases``; ``twist_curves`` (YQ) the flanging wheel's quotient on twisted
    track (``CaseResult.YQ_flange_twist``), dotted in the case's colour, shown where twist.enabled
    with the flanging wheel's quotient; ``markers`` the contact-state markers of the curves shown
    (all cases, one item); ``bad`` the crosses of the points that are not assessable."""

    def __init__(self, kind: str, object_name: str, look: PlotLook | None = None):
        super().__init__(axisItems={"bottom": SpeedAxis("bottom")})
        self.kind = kind
        self.look = look or PlotLook()
        self.setObjectName(object_name)
        self.base_title = "Guiding force Y\u2081 on axle 1" if kind == "Y1" else "Derailment quotient Y/Q"
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        pi = self.getPlotItem()
        pi.setMenuEnabled(False)
        pi.hideButtons()
        pi.setTitle(self.base_title, size=self.look.title)
        for side in ("left", "bottom"):
            axis = pi.getAxis(side)
            axis.enableAutoSIPrefix(False)
            if self.look.export:  # fixed sizes: pyqtgraph sizes its axes only once they are drawn
                lk = self.look
                assert lk.axis_px is not None  # an export's look has it
                axis.setStyle(tickFont=self._font(f"{lk.axis_px}px"), tickLength=-round(lk.axis_px / 2),
                              tickTextOffset=round(lk.axis_px / 3))
                axis.setPen(pg.mkPen("k", width=lk.line))
                axis.setTextPen(pg.mkPen("k"))
                if side == "left":
                    axis.setWidth(round(lk.axis_px * 3.2 + lk.label_px * 1.7))
                else:
                    axis.setHeight(round(lk.axis_px * 1.6 + lk.label_px * 1.7))
        pi.showGrid(x=True, y=True, alpha=0.25)
        self.legend = pi.addLegend(offset=(8, 4), labelTextSize=self.look.legend, colCount=4)
        self.legend.setBrush(pg.mkBrush(255, 255, 255, 225))
        self.legend.setPen(pg.mkPen("#bdbdbd"))
        self.zero = pg.InfiniteLine(pos=0.0, angle=0, pen=pg.mkPen("k", width=self.look.line))
        pi.addItem(self.zero, ignoreBounds=True)
        # V_max: a dashed line, its value in the axis label (a label on the line hides curves)
        self.vmax = pg.InfiniteLine(pos=0.0, angle=90, pen=pg.mkPen("#616161", width=self.look.line,
                                                                    style=Qt.PenStyle.DashLine))
        pi.addItem(self.vmax, ignoreBounds=True)
        self.cursor: pg.InfiniteLine | None = None
        if not self.look.export:  # the hover cursor exists on screen only
            self.cursor = pg.InfiniteLine(pos=0.0, angle=90,
                                          pen=pg.mkPen("#9e9e9e", width=1, style=Qt.PenStyle.DotLine))
            self.cursor.setVisible(False)
            pi.addItem(self.cursor, ignoreBounds=True)
        self.limits: dict[str, pg.InfiniteLine] = {}
        if kind == "YQ":
            for name, (colour, style) in LIMIT_PENS.items():
                # the labels at opposite ends of their lines (Nadal's at the right, the Y/Q limit's
                # at the left), the upper line's above it, the lower line's below it (``_limits``):
                # they never overlap, however close the lines are on the axis (a large coupling
                # force stretches it) and however narrow the diagram
                at, anchor = LIMIT_LABEL_AT[name]
                line = pg.InfiniteLine(pos=1.0, angle=0, pen=pg.mkPen(colour, width=1.5 * self.look.line,
                                                                      style=style),
                                       label="", labelOpts={"position": at, "anchors": [anchor, anchor],
                                                            "color": colour})
                line.label.setFont(self._font(self.look.legend))
                pi.addItem(line, ignoreBounds=True)
                self.limits[name] = line
        self.bad = pg.ScatterPlotItem(size=self.look.bad, symbol="x", brush=pg.mkBrush(BAD_COLOUR),
                                      pen=pg.mkPen(BAD_COLOUR, width=2 * self.look.line))
        self.bad.setZValue(5)
        pi.addItem(self.bad)
        #: the contact-state markers of the curves shown (a legend sample cannot draw a
        #: per-point symbol list: apart from the curves)
        self.markers = pg.ScatterPlotItem(size=self.look.marker, brush=pg.mkBrush("w"))
        self.markers.setZValue(2)
        pi.addItem(self.markers)
        self._marker_pens: dict[int, object] = {}
        self._bad_shown = False
        self.stale_text: QLabel | None = None  # set by ResultPlots: outside the plot area
        self.curves: list[pg.PlotCurveItem] = []
        self.flange_curves: list[pg.PlotCurveItem] = []
        self.twist_curves: list[pg.PlotCurveItem] = []
        self.twist_shown = False
        #: the legend's sample of the twisted track's curves (not in the plot)
        self.twist_sample = pg.PlotCurveItem(pen=self._twist_pen("#424242"))
        self._numbers: tuple[int, ...] | None = None
        self._legend_key: tuple[tuple[int, ...], int] | None = None  # (the items' ids, columns)
        self._mode: str | None = None  # QUOTIENTS' key, "y1" for Y1
        self._labels: dict[str, str] = {}
        self._title: tuple[str, str] | None = None  # (text, colour)
        self.x_range: tuple[float, float] | None = None
        self.y_range: tuple[float, float] | None = None
        self._range_set: tuple[tuple[float, float] | None, tuple[float, float] | None] | None = None
        self.cache_decorations()
        self.faded = False
        self.result_case = None  # the case of the result drawn

    @staticmethod
    def _font(size: str):
        from PySide6.QtGui import QFont
        font = QFont()
        if size.endswith("px"):
            font.setPixelSize(int(size[:-2]))
        else:
            font.setPointSizeF(float(size[:-2]))
        return font

    def cache_decorations(self) -> None:
        """Axes (with their grid lines) and texts drawn once into pixmaps and re-drawn only when
        they change: an edit then repaints the curves, not every text of the diagram. (Not for
        exported pictures, which are rendered at another size.)"""
        if self.look.export:
            return
        pi = self.getPlotItem()
        for name in ("left", "bottom", "top", "right"):
            pi.getAxis(name).setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)
        for item in self.scene().items():
            if isinstance(item, QGraphicsTextItem) and not isinstance(item.parentItem(), pg.TextItem):
                item.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)

    # -- items ---------------------------------------------------------------------------
    def _twist_pen(self, colour: str):
        pen = pg.mkPen(colour, width=1.6 * self.look.pen)
        pen.setCapStyle(Qt.PenCapStyle.RoundCap)
        pen.setDashPattern(list(TWIST_DOTS))
        return pen

    def _twist_curve(self, number: int) -> pg.PlotCurveItem:
        item = Curve(pen=self._twist_pen(curve_style(number)[0]), connect="finite", antialias=True)
        item.case_number = number
        item.setVisible(False)
        self.addItem(item)
        return item

    def _curve(self, number: int) -> pg.PlotCurveItem:
        colour, style = curve_style(number)
        # PlotCurveItem, not PlotDataItem: a fifth of the time per setData; "finite": NaN is a gap
        item = Curve(pen=pg.mkPen(colour, width=self.look.pen, style=style), connect="finite", antialias=True)
        item.case_number = number
        self.addItem(item)
        return item

    def _build(self, numbers: tuple[int, ...]) -> None:
        for item in self.curves + self.flange_curves + self.twist_curves:
            self.removeItem(item)
        self.curves = [self._curve(n) for n in numbers]
        self.flange_curves = [self._curve(n) for n in numbers] if self.kind == "YQ" else []
        self.twist_curves = [self._twist_curve(n) for n in numbers] if self.kind == "YQ" else []
        self.twist_shown = False
        # one marker item for all cases (each item costs its own drawing): a pen per case
        self._marker_pens = {n: pg.mkPen(curve_style(n)[0], width=self.look.line) for n in numbers}
        self._numbers = numbers
        self._legend_key = None
        self._mode = None

    def _set_mode(self, mode: str) -> None:
        """Which Y/Q curves are shown (QUOTIENTS); the Table 4 quotient is thin beside the other."""
        if mode == self._mode:
            return
        self._mode = mode
        for item in self.curves:
            colour, style = curve_style(item.case_number)
            thin = mode == "both"
            item.setPen(pg.mkPen(colour, width=self.look.thin if thin else self.look.pen, style=style))
            item.setVisible(mode in ("table4", "both"))
        for item in self.flange_curves:
            item.setVisible(mode in ("flange", "both"))
        self.set_faded(self.faded)
        self._legend_key = None

    def set_faded(self, faded: bool) -> None:
        """Stale: every curve and marker faded; the thin Table 4 curves are always lighter."""
        self.faded = faded
        base = 0.35 if faded else 1.0
        for item in self.curves:
            item.setOpacity(base * (0.7 if self._mode == "both" else 1.0))
        for item in self.flange_curves + self.twist_curves + [self.markers, self.bad]:
            item.setOpacity(base)

    def main_curves(self) -> list[pg.PlotCurveItem]:
        """The curves that carry the markers and the legend entries."""
        return self.flange_curves if self.kind == "YQ" and self._mode != "table4" else self.curves

    def _set_label(self, side: str, text: str, tip: str | None = None) -> None:
        if self._labels.get(side) != text:  # a new label re-lays out the axis: only on change
            self._labels[side] = text
            axis = self.getPlotItem().getAxis(side)
            if isinstance(axis, SpeedAxis):
                axis.set_text(text, **{"font-size": self.look.label})
            else:
                self.getPlotItem().setLabel(side, text, **{"font-size": self.look.label})
            if tip is not None:
                self.getPlotItem().getAxis(side).setToolTip(tip)

    def set_title(self, text: str, colour: str = "k") -> None:
        if self._title != (text, colour):
            self._title = (text, colour)
            pi = self.getPlotItem()
            pi.setTitle(text, color=colour, size=self.look.title)
            # pyqtgraph keeps the title's row 30 px high: the row as high as the (two-line) text
            height = math.ceil(pi.titleLabel.itemRect().height())
            pi.titleLabel.setMaximumHeight(height)
            pi.layout.setRowFixedHeight(0, height)

    # -- one result ------------------------------------------------------------------------
    def draw(self, result, mode: str, verdict=None, legend_texts=None) -> None:
        self.result_case = result.case
        cases = result.cases
        numbers = tuple(cr.number for cr in cases)
        if numbers != self._numbers:
            self._build(numbers)
        if self.kind == "YQ":
            self._set_mode(mode)
        else:
            self._mode = "y1"
        for item, cr in zip(self.curves, cases, strict=True):
            item.setData(cr.speed_kmh, cr.Y1_kN if self.kind == "Y1" else cr.Y_over_Q)
        for item, cr in zip(self.flange_curves, cases, strict=False):  # none in the Y1 diagram
            item.setData(cr.speed_kmh, cr.YQ_flange)
        self._twisted(result, cases)
        main = self.main_curves()
        mark_x, mark_y, states_all, pens, bad_x, bad_y = [], [], [], [], [], []
        for item, cr in zip(main, cases, strict=True):
            x, y = item.xData, item.yData
            ok = np.asarray(cr.admissible, dtype=bool)
            states = cr.position
            if not ok.all():
                bad_x.append(x[~ok])
                bad_y.append(y[~ok])
                x, y, states = x[ok], y[ok], states[ok]
            mark_x.append(x)
            mark_y.append(y)
            states_all.append(states)
            pens += [self._marker_pens[cr.number]] * len(x)
        names, index = np.unique(np.concatenate(states_all) if states_all else np.array([], dtype=str),
                                 return_inverse=True)
        marks = [SYMBOLS.get(str(n), ("o", ""))[0] for n in names]
        # one symbol for all points when the state never changes (much faster to draw)
        symbol = marks[0] if len(set(marks)) == 1 else [marks[i] for i in index]
        self.markers.setData(x=np.concatenate(mark_x) if mark_x else [], y=np.concatenate(mark_y) if mark_y else [],
                             symbol=symbol, pen=pens)
        if bad_x or self._bad_shown:
            self.bad.setData(x=np.concatenate(bad_x) if bad_x else [], y=np.concatenate(bad_y) if bad_y else [])
            self._bad_shown = bool(bad_x)
        self._legend(cases, main, legend_texts)
        vmax = float(result.derived.vmax_kmh)
        self.vmax.setValue(vmax)
        # the axis label names V_max (the dashed line): tests and readers look for it there
        self._set_label("bottom", f"V [km/h] (dashed: V_max = {columns.format_number(vmax, 2)} km/h)")
        if self.kind == "Y1":
            self._set_label("left", "Y\u2081 [kN]   (+ towards the exterior)", TIP_Y1)
        else:
            self._limits(result, verdict)
            assert self._mode is not None  # _set_mode above
            flange, t4 = columns.QUANTITIES["YQ_flange"], columns.Y_OVER_Q  # the names of every table
            text = {"flange": f"{flange.display_header} (flanging wheel)", "table4": t4.display_header,
                    "both": f"{flange.display_header} (flanging wheel) \u00b7 thin: {t4.symbol.split(' =')[0]}",
                    }[self._mode]
            tips = {"flange": TIP_FLANGE, "table4": TIP_TABLE4, "both": TIP_FLANGE + "<br><br>" + TIP_TABLE4}
            self._set_label("left", text, tips[self._mode])
        self._fit(result, cases, main)

    def _twisted(self, result, cases) -> None:
        """The twisted track's curves: where twist.enabled and the flanging wheel's quotient is
        shown, YQ_flange_twist of each case over the speeds with an admissible state on
        twisted track (a gap elsewhere)."""
        shown = self.kind == "YQ" and bool(result.case.twist.enabled) and self._mode in ("flange", "both")
        if shown:
            for item, cr in zip(self.twist_curves, cases, strict=True):
                ok = np.asarray(cr.twist_admissible, dtype=bool)
                item.setData(cr.speed_kmh, np.where(ok, cr.YQ_flange_twist, np.nan))
        if shown != self.twist_shown:
            self.twist_shown = shown
            for item in self.twist_curves:
                item.setVisible(shown)
            self._legend_key = None

    def _legend(self, cases, main, texts) -> None:
        texts = list(texts or [f"({cr.number}) {positions_text(cr.position)}" for cr in cases])
        if self.twist_shown:  # one entry for the dotted curves of every case
            main, texts = list(main) + [self.twist_sample], texts + [TWIST_LEGEND]
        longest = max((len(t) for t in texts), default=0)
        columns_ = max(1, min(4 if longest <= 12 else 2, len(cases)))
        key = (tuple(id(i) for i in main), columns_)
        if key != self._legend_key:  # new entries, or long texts that need two columns
            self._legend_key = key
            self.legend.clear()
            self.legend.setColumnCount(columns_)
            for item, text in zip(main, texts, strict=True):
                self.legend.addItem(item, text)
            self.cache_decorations()
            return
        changed = False
        for (_, label), text in zip(self.legend.items, texts, strict=True):  # the entries of the same key
            if label.text != text:  # in place: a new legend re-lays out the plot
                label.setText(text)
                changed = True
        if changed:
            self.legend.updateSize()  # now, as addItem does (no layout left pending)

    def _limits(self, result, verdict) -> None:
        if verdict is None:
            from ykq_engine import assess
            verdict = assess(result)
        where = "" if verdict.within_radius_rule else f" ({EN14363_RULE})"
        angle = columns.format_compact(verdict.flange_angle_deg, 4)
        pair = verdict.flange_angle_source.startswith("the wheel/rail pair")
        nadal_text = f"Nadal {columns.format_number(verdict.nadal, 3)} (\u03b3 {angle}\u00b0{', pair' if pair else ''})"
        for name, value, text in (("nadal", verdict.nadal, nadal_text),
                                  ("yq", verdict.yq_limit,
                                   f"Y/Q limit {columns.format_number(verdict.yq_limit, 3)}{where}")):
            line = self.limits[name]
            if line.value() != value:
                line.setValue(value)
            lower = value < max(verdict.nadal, verdict.yq_limit) or (name == "yq" and verdict.nadal == verdict.yq_limit)
            anchor = LIMIT_BELOW[name] if lower else LIMIT_LABEL_AT[name][1]
            if line.label.anchors[0] != anchor:
                line.label.anchors = [anchor, anchor]
                line.label.updatePosition()
            if line.label.toPlainText() != text:
                line.label.setText(text)
                line.setToolTip(f"{text}: limit of the flanging wheel's Y/Q (docs/method.md, "
                                "\u201cLimits and verdict\u201d); the verdict tab gives each case's margin")

    def _fit(self, result, cases, main) -> None:
        vmax = float(result.derived.vmax_kmh)
        self.x_range = fit_range(0.0, vmax * 1.02, intervals=10)
        ys = [item.yData for item in main]
        if self.kind == "YQ" and self._mode == "both":
            ys += [item.yData for item in self.curves]
        if self.twist_shown:
            ys += [item.yData for item in self.twist_curves]
        y = np.concatenate(ys) if ys else np.zeros(1)
        y = y[np.isfinite(y)]
        lo, hi = (min(0.0, float(y.min())), max(0.0, float(y.max()))) if y.size else (0.0, 0.0)
        if self.kind == "YQ":
            hi = max([hi] + [line.value() for line in self.limits.values()])
        span = hi - lo or 1.0
        # room above the curves for the legend row(s) (and the limit labels), so that it never hides a curve
        rows = -(-(len(cases) + self.twist_shown) // self.legend.columnCount)
        room = 0.10 + 0.13 * rows + (0.07 if self.kind == "YQ" else 0.0)
        self.y_range = fit_range(lo - 0.04 * span * (lo < 0), hi + room * span)
        if (self.x_range, self.y_range) != self._range_set:
            self._range_set = (self.x_range, self.y_range)
            self.setRange(xRange=self.x_range, yRange=self.y_range, padding=0)
