"""The S-curve sheet of the workbook: propelling through an S-curve (``propelling.s_curve.propel``;
docs/method.md, "Propelling through an S-curve").

Written where the case asks for it (``wanted``): its ``[propel]`` section differs from the
defaults (a case file holds the section only then, ``io.casefile``), or the command line's
``--propel`` (``ykq-engine sweep --xlsx OUT --propel``). The sheet holds the two layouts, the
``[propel]`` inputs with their units, Z_max per load state and layout with the station and the
limit that sets it, the chart of the largest flanging-wheel Y/Q over the stations against Z per
layout with the Y/Q limit (its data beside it), and per load state and layout the stations at
Z_max as ``ykq-engine propel`` prints them. Printed as the other sheets: A4 portrait, fitted
to the page width, every text wrapped in its cells.

Pure numerics and openpyxl: no Qt.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, SupportsFloat

import numpy as np
from openpyxl.chart import Reference, ScatterChart, Series
from openpyxl.styles import Font
from openpyxl.utils import get_column_letter

from ..case import FIELDS, Case, Propel
from . import workbook_cells as wc

if TYPE_CHECKING:
    from openpyxl import Workbook
    from openpyxl.worksheet.worksheet import Worksheet

    from ..arrays import FloatArray
    from ..propelling.s_curve import PropelMap, PropelResult
    from ..sweeping import SweepResult

SHEET = "S-curve"
#: the station table's columns: header, unit, number format (the last one: the limit, a text)
STATION_COLUMNS = (("station", "m", "0.00"), ("theta front", "mrad", "0.00"), ("theta rear", "mrad", "0.00"),
                   ("e front", "mm", "0.0"), ("e rear", "mm", "0.0"), ("F_c", "kN", "0.00"),
                   ("M", "kNm", "0.00"), ("Y/Q", "-", "0.000"), ("|sum Y|", "kN", "0.00"),
                   ("margin", "mm", "0.0"), ("limit", "", None))
_WIDTHS = (9.0, 8.5, 8.5, 8.5, 8.5, 8.5, 8.5, 8.5, 8.5, 8.5, 14.0)
_LAST = len(_WIDTHS)  # K: the printed width
#: where the chart's data lies: beside the printed columns
_DATA_COLUMN = _LAST + 3  # N
#: the chart's line colours per layout and load state, as the S-curve tab draws them
_COLOURS = ("1565C0", "2E7D32", "6A1B9A", "EF6C00")
_CHART_ROWS = 24


def wanted(case: Case) -> bool:
    """Whether the reports hold the S-curve: the case's ``[propel]`` differs from the defaults."""
    return case.propel != Propel()


def largest_yq(m: PropelMap) -> FloatArray:
    """(N,) the largest flanging-wheel Y/Q over the stations at each force, where admissible
    (NaN where no station is), as the S-curve tab draws it."""
    with np.errstate(all="ignore"):
        yq = np.where(m.admissible, m.yq_flange, np.nan)
        finite = np.any(np.isfinite(yq), axis=0)
        return np.where(finite, np.nanmax(np.where(np.isfinite(yq), yq, -np.inf), axis=0), np.nan)


def z_max_rows(result: PropelResult) -> list[tuple[str, float, str, str, str]]:
    """Per load state and layout: (load state, straight [m], Z_max text [kN], station text [m],
    what sets it), as ``ykq-engine propel`` words it."""
    p = result.case.propel
    out = []
    for (state, straight), r in result.results.items():
        if r.reached:
            out.append((state, float(straight), f"{r.z_max_kN:.2f}", f"{r.z_max_station_m:.2f}",
                        f"{r.z_max_limit} at station {r.z_max_station_m:.2f} m"))
        else:
            out.append((state, float(straight), f"\u2265 {r.z_max_kN:.2f}", "\u2013",
                        f"no limit reached up to propel.force_max_kN = {p.force_max_kN:g} kN"))
    return out


def layouts_text(case: Case) -> str:
    p = case.propel
    return (f"Propelling through an S-curve (docs/method.md, \"Propelling through an S-curve\"): R1 = "
            f"{p.radius_1_m:g} m turning left, an intermediate straight, R2 = {p.radius_2_m:g} m turning right; "
            f"two layouts, straight {p.straight_1_m:g} m and {p.straight_2_m:g} m; the wagon between two "
            f"neighbours at V = {p.speed_kmh:g} km/h under a compressive force Z from 0 to {p.force_max_kN:g} kN")


def limits_text(m: PropelMap) -> str:
    return (f"limits: flanging-wheel Y/Q <= {m.yq_limit:.3f} (the smaller of Nadal's and the Y/Q limit), "
            f"|sum Y| <= {m.sum_y_limit_kN:.2f} kN (Prud'homme), buffer contact inside the heads (margin >= 0 mm); "
            "Z_max: the largest compressive force for which every limit holds at every station, for every force "
            "from 0 up to it")


def add_sheet(wb: Workbook, result: SweepResult, footer: str, force: bool = False,
              propel_result: PropelResult | None = None) -> Worksheet | None:
    """Add the S-curve sheet to ``wb`` (the workbook of the ``SweepResult`` ``result``) where
    ``wanted`` or ``force``; ``propel_result``: ``propelling.s_curve.propel`` of the case (computed when
    None). Returns the sheet, or None."""
    case = result.case
    if not (force or wanted(case)):
        return None
    from ..propelling.s_curve import propel  # the propelling model (~10 ms to import): only when the sheet is written
    pr = propel_result if propel_result is not None else propel(case)
    ws = wb.create_sheet(SHEET)
    _fill(ws, pr)
    wc.page_header(ws, case.name, footer)
    return ws


def _fill(ws: Worksheet, pr: PropelResult) -> None:
    from ..propelling.s_curve import LIMIT_NAMES  # s_curve only when the sheet is written (add_sheet)
    case = pr.case
    for j, w in enumerate(_WIDTHS, 1):
        ws.column_dimensions[get_column_letter(j)].width = w
    span = sum(_WIDTHS)
    head = dict(font=wc.BOLD, fill=wc.HEADER_FILL, border=wc.BOX, alignment=wc.CENTER_WRAP)

    def para(row: int, text: str, **style: Any) -> int:
        wc.merged_text(ws, row, 1, _LAST, text, alignment=wc.TOP_WRAP, **style)
        wc.fit_row(ws, row, [(text, span)])
        return row + 1

    first = next(iter(pr.results.values())).map
    wc.text(ws, 1, 1, case.name, font=Font(bold=True, size=13))
    row = para(2, layouts_text(case))
    row = para(row, limits_text(first), font=wc.GREY_FONT)
    row += 1
    # the [propel] inputs
    wc.text(ws, row, 1, "Inputs [propel]", font=wc.BOLD)
    row += 1
    for h, a, b in (("key", 1, 3), ("value", 4, 4), ("unit", 5, 5), ("meaning", 6, _LAST)):
        wc.merged_text(ws, row, a, b, h, **head)
    row += 1
    for key, spec in FIELDS.items():
        if not key.startswith("propel."):
            continue
        wc.merged_text(ws, row, 1, 3, key, border=wc.BOX, alignment=wc.TOP_WRAP)
        wc.number(ws, row, 4, case.get(key), number_format=None, border=wc.BOX, alignment=wc.TOP_WRAP)
        wc.text(ws, row, 5, spec.unit, border=wc.BOX, alignment=wc.TOP_WRAP)
        wc.merged_text(ws, row, 6, _LAST, spec.meaning, border=wc.BOX, alignment=wc.TOP_WRAP)
        wc.fit_row(ws, row, [(key, sum(_WIDTHS[:3])), (spec.meaning, sum(_WIDTHS[5:]))])
        row += 1
    row += 1
    # Z_max
    wc.text(ws, row, 1, "Z_max per load state and layout", font=wc.BOLD)
    row += 1
    z_heads = (("load state", 1, 1), ("straight [m]", 2, 2), ("Z_max [kN]", 3, 3), ("station [m]", 4, 4),
               ("set by", 5, _LAST))
    for h, a, b in z_heads:
        wc.merged_text(ws, row, a, b, h, **head)
    wc.fit_row(ws, row, [(h, sum(_WIDTHS[a - 1:b])) for h, a, b in z_heads])
    row += 1
    for (state, straight, z, station, limit), r in zip(z_max_rows(pr), pr.results.values(), strict=True):
        fill = wc.FAIL_FILL if r.reached else wc.PASS_FILL
        wc.text(ws, row, 1, state, border=wc.BOX)
        wc.number(ws, row, 2, straight, number_format="0.0", border=wc.BOX)
        if r.reached:
            wc.number(ws, row, 3, r.z_max_kN, number_format="0.00", border=wc.BOX, fill=fill)
            wc.number(ws, row, 4, r.z_max_station_m, number_format="0.00", border=wc.BOX)
        else:
            wc.text(ws, row, 3, z, border=wc.BOX, fill=fill)
            wc.text(ws, row, 4, station, border=wc.BOX)
        wc.merged_text(ws, row, 5, _LAST, limit, border=wc.BOX, alignment=wc.TOP_WRAP)
        wc.fit_row(ws, row, [(limit, sum(_WIDTHS[4:]))])
        row += 1
    row = para(row, "red: a limit is reached below propel.force_max_kN at Z_max (ykq-engine propel exits 1); green: "
               "every limit holds up to it", font=wc.GREY_FONT)
    row += 1
    # the chart of the largest Y/Q against Z, its data beside the printed columns
    chart_row = row
    row = _chart(ws, pr, chart_row) + 1
    # the stations at Z_max
    for (state, straight), r in pr.results.items():
        m, k = r.at_z_max, 0
        wc.text(ws, row, 1, f"{state} wagon, intermediate straight {straight:g} m, at Z = Z_max = "
                f"{r.z_max_kN:.2f} kN (red: a limit exceeded)", font=wc.BOLD)
        row += 1
        texts = []
        for j, (h, unit, _) in enumerate(STATION_COLUMNS, 1):
            text = f"{h} [{unit}]" if unit else h
            wc.text(ws, row, j, text, **head)
            texts.append((text, _WIDTHS[j - 1]))
        wc.fit_row(ws, row, texts, line_pt=13)
        row += 1
        gov = m.governing[:, k]
        for i, s in enumerate(m.station_m):
            yq, sy, mg = m.yq_flange[i, k], m.sum_y_max_kN[i, k], m.margin_mm[i, k]
            values = (s, 1e3 * m.front_angle_rad[i], 1e3 * m.rear_angle_rad[i], m.front_offset_mm[i],
                      m.rear_offset_mm[i], m.lateral_kN[i, k], m.moment_kNm[i, k], yq, sy, mg)
            bad = {8: yq > m.yq_limit, 9: sy > m.sum_y_limit_kN, 10: mg < 0.0}
            # the last column, the limit, is text (below): one column more than the values
            for j, (x, (_, _, fmt)) in enumerate(zip(values, STATION_COLUMNS, strict=False), 1):
                wc.number(ws, row, j, x, number_format=fmt, border=wc.BOX,
                          fill=wc.FAIL_FILL if bad.get(j) else None)
            wc.text(ws, row, _LAST, LIMIT_NAMES[gov[i]] if gov[i] >= 0 else "", border=wc.BOX)
            row += 1
        w = r.worst_index
        row = para(row, f"worst station at Z_max: {m.station_m[w]:.2f} m (Y/Q {_fmt(m.yq_flange[w, k], '.3f')} on "
                   f"{m.yq_wheel[w, k]}, |sum Y| {_fmt(m.sum_y_max_kN[w, k], '.2f')} kN, buffer margin "
                   f"{_fmt(m.margin_mm[w, k], '.1f')} mm)", font=wc.GREY_FONT)
        row += 1
    wc.print_setup(ws, orientation="portrait")
    ws.print_area = f"A1:{get_column_letter(_LAST)}{row}"


def _fmt(x: SupportsFloat, spec: str) -> str:
    return format(float(x), spec) if math.isfinite(float(x)) else "-"


def _chart(ws: Worksheet, pr: PropelResult, top: int) -> int:
    """The chart at row ``top`` and its data from column ``_DATA_COLUMN``; returns the row after it."""
    c = _DATA_COLUMN
    wc.text(ws, top, c, "data of the chart: the largest flanging-wheel Y/Q over the stations", font=wc.GREY_FONT)
    heads = ["Z [kN]"] + [f"{state}, straight {straight:g} m" for state, straight in pr.results]
    limits = sorted({r.map.yq_limit for r in pr.results.values()})
    heads += [f"Y/Q limit {v:.3f}" for v in limits]
    for j, h in enumerate(heads):
        wc.text(ws, top + 1, c + j, h, font=wc.BOLD)
        ws.column_dimensions[ws.cell(row=top + 1, column=c + j).column_letter].width = max(10.0, len(h) + 2.0)
    first = next(iter(pr.results.values())).map
    z = first.force_kN
    curves = [largest_yq(r.map) for r in pr.results.values()]
    for i, zi in enumerate(z):
        rr = top + 2 + i
        wc.number(ws, rr, c, zi, number_format="0.0")
        for j, y in enumerate(curves, 1):
            wc.number(ws, rr, c + j, y[i])
        for j, v in enumerate(limits, 1 + len(curves)):
            wc.number(ws, rr, c + j, v)
    last = top + 1 + z.size
    ch = ScatterChart()
    ch.title = "Largest Y/Q flange over the stations against Z"
    ch.style = 2
    ch.scatterStyle = "lineMarker"
    ch.x_axis.title = "compressive force Z [kN]"
    ch.y_axis.title = "Y/Q flange [-]"
    ch.x_axis.delete = ch.y_axis.delete = False
    ch.x_axis.tickLblPos = ch.y_axis.tickLblPos = "low"
    ch.x_axis.majorTickMark = ch.y_axis.majorTickMark = "out"
    ch.x_axis.number_format = "0"
    ch.y_axis.number_format = "0.00"
    ch.x_axis.scaling.min, ch.x_axis.scaling.max = float(z[0]), float(z[-1])
    ch.y_axis.scaling.min, ch.y_axis.scaling.max = wc.axis_range(curves, limits)
    ch.y_axis.majorUnit = wc.major_unit(ch.y_axis.scaling.min, ch.y_axis.scaling.max)
    ch.legend.position = "b"
    ch.width, ch.height = 18, 11.5
    xref = Reference(ws, min_col=c, min_row=top + 2, max_row=last)
    for j, h in enumerate(heads[1:], 1):
        s = Series(Reference(ws, min_col=c + j, min_row=top + 2, max_row=last), xref, title=h)
        if j <= len(curves):
            s.marker.symbol = "none"
            s.smooth = False
            s.graphicalProperties.line.width = 22000
            s.graphicalProperties.line.solidFill = _COLOURS[(j - 1) % len(_COLOURS)]
            if heads[j].startswith("loaded"):
                s.graphicalProperties.line.dashStyle = "dash"
        else:
            wc.limit_line(s, "Y/Q limit")
        ch.series.append(s)
    ws.add_chart(ch, f"A{top}")
    return top + _CHART_ROWS
