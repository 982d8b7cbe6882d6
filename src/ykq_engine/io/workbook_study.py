"""The workbook of a study (``studies.study.StudyResult``; docs/study.md): the Study sheet, then the
base case's Inputs (and Contact, with a wheel/rail pair: ``io.workbook_inputs``).

``Study``    the chart table (the swept input, per coupling case the worst Y/Q flange over the
             speeds, the Nadal and Y/Q limits) with its native scatter chart and the crossings
             of the limits, where one input is swept; the verdict as ``ykq-engine check`` judges
             every study point; then the full table, one row per study point and coupling case
             with studies.study.COLUMNS, cells of a limit exceeded red, points with an inadmissible
             speed grey.

One function for the CLI (``ykq-engine study CASE.toml --xlsx OUT.xlsx``) and the GUI (File ->
Export study workbook): ``write_study_workbook``, atomic as ``io.workbook.write_workbook``.

Pure numerics and openpyxl: no Qt.
"""

from __future__ import annotations

import datetime as _dt
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from openpyxl import Workbook
from openpyxl.cell.cell import ILLEGAL_CHARACTERS_RE
from openpyxl.chart import Reference, ScatterChart, Series
from openpyxl.styles import Font
from openpyxl.utils import get_column_letter

from ..studies.study import RADIUS_KEY, limit_lines, study_columns, verdict_lines
from ..sweeping import sweep
from ..version import __version__
from . import workbook_cells as wc, workbook_inputs
from .atomic import StrPath
from .workbook import method_line

if TYPE_CHECKING:
    from openpyxl.worksheet.worksheet import Worksheet

    from ..studies.study import StudyResult

__all__ = ["STUDY_SHEET", "STUDY_HEADER_ROW", "STUDY_FIRST_DATA_ROW", "build_study_workbook", "write_study_workbook"]

STUDY_SHEET = "Study"
STUDY_HEADER_ROW = 5  # the chart table: swept input, worst Y/Q flange per case, the limits
STUDY_FIRST_DATA_ROW = 6


def _study_sheet(ws: Worksheet, study_result: StudyResult) -> None:
    """The study's chart table (the swept input, per coupling case the worst Y/Q flange, then
    the Nadal and Y/Q limits), a native scatter chart of it, the crossings, then the full
    table: one row per study point and coupling case with studies.study.COLUMNS; cells of a limit
    exceeded red, points with an inadmissible speed grey."""
    study = study_result.study
    case = study.case
    COLUMNS = study_columns(case)  # the twisted track's after the others where twist.enabled
    axes = study.axes
    wc.text(ws, 1, 1, case.name, font=Font(bold=True, size=13))
    swept_radius = any(a.key == RADIUS_KEY for a in axes)
    wc.text(ws, 2, 1, "study over " + " x ".join(f"{a.key} = {a.start:g}..{a.stop:g} ({a.count} values)"
                                                for a in axes) + f"; {method_line(case, radius=not swept_radius)}")
    wc.text(ws, 3, 1, "worst over the speeds up to V_max with an admissible contact state (the worse where several "
              "are); Y/Q: the flanging wheel's lateral force over its load, positive when it presses the flange "
              "against its rail; margin = limit - value (< 0: exceeded); Y1 < 0: guided by the exterior rail")
    row = STUDY_HEADER_ROW
    x_unit = f" [{axes[0].unit}]" if axes[0].unit else ""
    n = axes[0].count
    if len(axes) == 1:
        heads = [axes[0].key + x_unit] + [f"({c.number}) {c.label}: worst Y/Q flange" for c in study_result.cases] \
            + ["Nadal's limit", "Y/Q limit"]
        chart_widths = [16] + [18] * len(study_result.cases) + [10, 10]
        for j, (h, _w) in enumerate(zip(heads, chart_widths, strict=True), 1):
            wc.text(ws, row, j, h, font=wc.BOLD, fill=wc.HEADER_FILL, border=wc.BOX, alignment=wc.CENTER_WRAP)
        wc.fit_row(ws, row, zip(heads, chart_widths, strict=True), line_pt=13)
        for i in range(n):
            r = STUDY_FIRST_DATA_ROW + i
            wc.number(ws, r, 1, study_result.values[0][i], number_format=None)
            for k, c in enumerate(study_result.cases):
                ok = bool(c.all_admissible[i])
                wc.number(ws, r, 2 + k, c.YQ_flange[i], fill=None if ok else wc.GREY_FILL,
                          font=None if ok else wc.GREY_FONT)
            wc.number(ws, r, 2 + len(study_result.cases), study_result.nadal[i])
            wc.number(ws, r, 3 + len(study_result.cases), study_result.yq_limit[i])
        last = STUDY_FIRST_DATA_ROW + n - 1
        ch = ScatterChart()
        ch.title = f"Worst Y/Q flange against {axes[0].key}"
        ch.style = 13
        ch.scatterStyle = "lineMarker"
        ch.x_axis.title = axes[0].key + x_unit
        ch.y_axis.title = "worst Y/Q flange [-]"
        ch.x_axis.delete = ch.y_axis.delete = False
        ch.x_axis.tickLblPos = ch.y_axis.tickLblPos = "low"
        ch.x_axis.majorTickMark = ch.y_axis.majorTickMark = "out"
        # the x axis spans the study's values, the y axis the values and the limits (from 0)
        x = np.asarray(study_result.values[0], dtype=float)
        if x.size and float(x.min()) < float(x.max()):
            ch.x_axis.scaling.min, ch.x_axis.scaling.max = float(x.min()), float(x.max())
        ch.y_axis.scaling.min, ch.y_axis.scaling.max = wc.axis_range(
            [c.YQ_flange for c in study_result.cases], (float(np.nanmax(study_result.nadal)),
                                                        float(np.nanmax(study_result.yq_limit))))
        ch.y_axis.majorUnit = wc.major_unit(ch.y_axis.scaling.min, ch.y_axis.scaling.max)
        ch.legend.position = "b"
        ch.width, ch.height = 22, 13
        xref = Reference(ws, min_col=1, min_row=STUDY_FIRST_DATA_ROW, max_row=last)
        n_cases = len(study_result.cases)
        for col in range(2, 4 + n_cases):
            yref = Reference(ws, min_col=col, min_row=STUDY_FIRST_DATA_ROW, max_row=last)
            s = Series(yref, xref, title=ILLEGAL_CHARACTERS_RE.sub("\ufffd", str(ws.cell(row, col).value)))
            if col < 2 + n_cases:  # a coupling case: its colour; the limit lines dashed, theirs
                wc.case_line(s, study_result.cases[col - 2].number)
            else:
                wc.limit_line(s, ("Nadal", "Y/Q limit")[col - 2 - n_cases])
            ch.series.append(s)
        ws.add_chart(ch, f"{get_column_letter(5 + len(study_result.cases))}{STUDY_HEADER_ROW}")
        row = max(last, STUDY_HEADER_ROW + 26) + 2
        wc.text(ws, row, 1, "limits (crossings linear between study points)", font=wc.BOLD)
        row += 1
        for line in limit_lines(study_result):
            wc.text(ws, row, 1, line)
            row += 1
        row += 1
    else:
        wc.text(ws, row, 1, "two swept inputs: the table below (the chart is drawn for one swept input)")
        row += 2
    wc.text(ws, row, 1, "assessed (as ykq-engine check judges a case, at every study point)", font=wc.BOLD)
    row += 1
    for line in verdict_lines(study_result):
        wc.text(ws, row, 1, line, font=wc.BOLD if line.startswith("verdict: ") else None)
        row += 1
    row += 1
    heads = [a.key + (f" [{a.unit}]" if a.unit else "") for a in axes] + ["case", "label"] + \
        [q.header for q in COLUMNS]
    table_header = row
    # widths: what the full table's headers and texts need, and the chart table's above (one
    # swept input) where it needs more; the label as long as the longest
    label_col = len(axes) + 2
    text_cols = {len(axes) + 3 + m for m, q in enumerate(COLUMNS) if q.is_text}
    widths = {j: wc.header_width(h, 16.0 if j in text_cols else 10.0) for j, h in enumerate(heads, 1)}
    widths[label_col] = min(40.0, 2.0 + max((len(c.label) for c in study_result.cases), default=0))
    widths[label_col - 1] = 7.0  # the case's number
    if len(axes) == 1:
        for j, w in enumerate(chart_widths, 1):
            widths[j] = max(widths.get(j, 0.0), w)
    for j, h in enumerate(heads, 1):
        wc.text(ws, row, j, h, font=wc.BOLD, fill=wc.HEADER_FILL, border=wc.BOX, alignment=wc.CENTER_WRAP)
    wc.fit_row(ws, row, [(h, widths[j]) for j, h in enumerate(heads, 1)], minimum_pt=30, line_pt=13)
    first_q = len(axes) + 3
    limit_cols = {"margin_nadal", "margin_yq_limit", "margin_prudhomme_kN", "margin_yq_twist",
                  "margin_unloading_twist"}
    for c in study_result.cases:
        verdict = c.verdict
        for index in np.ndindex(*study.shape):
            row += 1
            for j in range(len(axes)):
                wc.number(ws, row, 1 + j, study_result.values[j][index[j]], number_format=None)
            wc.number(ws, row, len(axes) + 1, c.number, number_format="0")
            wc.text(ws, row, len(axes) + 2, c.label)
            grey = not bool(c.all_admissible[index])
            for m, q in enumerate(COLUMNS):
                x = verdict[index] if q.key == "verdict" else getattr(c, q.key)[index]
                fail = (q.key in limit_cols and float(x) < 0) or (q.key == "verdict" and x == "fail")
                style = {"fill": wc.FAIL_FILL} if fail else {"fill": wc.GREY_FILL, "font": wc.GREY_FONT} if grey else {}
                if q.is_text:
                    wc.text(ws, row, first_q + m, x, **style)
                else:
                    wc.number(ws, row, first_q + m, x, number_format=q.number_format, **style)
    ws.freeze_panes = ws.cell(table_header + 1, 1) if len(axes) == 2 else None
    for j, width in widths.items():
        ws.column_dimensions[get_column_letter(j)].width = width
    wc.print_setup(ws)


def build_study_workbook(study_result: StudyResult, case_file: StrPath | None = None, *,
                         now: _dt.datetime | None = None) -> Workbook:
    """The workbook of a ``studies.study.StudyResult``: the Study sheet and the base case's Inputs."""
    now = (now or _dt.datetime.now()).replace(microsecond=0)
    wb = Workbook()
    ws = wb.active
    ws.title = STUDY_SHEET
    _study_sheet(ws, study_result)
    inputs = workbook_inputs.inputs_sheets(wb, sweep(study_result.study.case), case_file, now)
    footer = f"ykq {__version__}, {now.isoformat(sep=' ', timespec='minutes')}"
    for sheet in (ws, *inputs):
        wc.page_header(sheet, study_result.study.case.name, footer)
    wb.properties.creator = f"ykq {__version__}"
    wb.properties.title = ILLEGAL_CHARACTERS_RE.sub("\ufffd", str(study_result.study.case.name))
    wb.properties.created = now
    return wb


def write_study_workbook(study_result: StudyResult, path: StrPath, case_file: StrPath | None = None) -> Path:
    """Write the study's workbook to ``path`` atomically (as ``write_workbook``)."""
    wb = build_study_workbook(study_result, case_file)
    return wc.write_workbook_file(wb, path)
