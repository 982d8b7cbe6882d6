"""The workbook as printed: no text cut at a cell's edge, the print set-up of every sheet, the
charts' axes and colours, the contact table on a sheet of its own.

Checked on the cells (openpyxl), with a lower bound of what a text needs: a text of n characters
in cells w characters wide takes at least ceil(n / (1.15 w)) lines of at least 12 pt (the ratio
LibreOffice 7.4 prints the default fonts with; its renderings were looked at page by page when
this was written: docs/report-*.png)."""

import math
from pathlib import Path

import numpy as np
import pytest
from openpyxl.cell.cell import MergedCell
from openpyxl.utils import get_column_letter

import ykq_engine
from ykq_engine import columns
from ykq_engine.io import workbook as report, workbook_inputs as report_inputs, workbook_study as report_study
from ykq_engine.io.casefile import read_case
from ykq_engine.limits import EN14363_RULE
from ykq_engine.studies.run import run_study
from ykq_engine.studies.study import Axis, Study

ROOT = Path(__file__).parents[1]
CHARS_PER_WIDTH = 1.15
MIN_LINE_PT = 12.0


def _width(ws, col: int) -> float:
    dim = ws.column_dimensions.get(get_column_letter(col))
    return dim.width if dim is not None and dim.customWidth and dim.width else 8.43


def clipped(ws) -> list[str]:
    """The text cells of ``ws`` whose text does not fit: a wrapped text taller than its row(s),
    or a text that does not wrap, wider than its cell(s), with a value in the cell after it."""
    merges = {(m.min_row, m.min_col): m for m in ws.merged_cells.ranges}
    out = []
    for row in ws.iter_rows():
        for c in row:
            if isinstance(c, MergedCell) or not isinstance(c.value, str) or not c.value:
                continue
            m = merges.get((c.row, c.column))
            last_col, last_row = (m.max_col, m.max_row) if m else (c.column, c.row)
            chars = CHARS_PER_WIDTH * sum(_width(ws, j) for j in range(c.column, last_col + 1))
            height = sum(ws.row_dimensions[r].height or 15.0 for r in range(c.row, last_row + 1))
            if c.alignment.wrap_text:
                need = math.ceil(len(c.value) / chars) * MIN_LINE_PT
                if height < need:
                    out.append(f"{ws.title}!{c.coordinate}: {len(c.value)} characters need {need:g} pt, "
                               f"the row has {height:g}: {c.value[:40]!r}")
            elif len(c.value) > chars and ws.cell(row=c.row, column=last_col + 1).value not in (None, ""):
                out.append(f"{ws.title}!{c.coordinate}: {len(c.value)} characters in {chars:.0f}: {c.value[:40]!r}")
    return out


@pytest.fixture(scope="module")
def paper():
    return report.build_workbook(ykq_engine.sweep(ykq_engine.paper_case()))


@pytest.fixture(scope="module")
def pair():
    case, _ = read_case(ROOT / "examples" / "car7216_uic60_r150.toml")
    return report.build_workbook(ykq_engine.sweep(case))


def _not_assessable_case():
    # paper variant, a = 4 m, R = 140 m, F = 150 kN, BG = 0.634 m in case (2), front end: no
    # admissible contact state at 20 km/h (docs/method.md, "Contact states")
    return ykq_engine.paper_case().set("wagon.pitch_m", 4.0).set("track.radius_m", 140.0) \
        .set("method.coupling_model", "front_end").set("speed.first_kmh", 20.0).set("speed.step_kmh", 1.0) \
        .set("coupling[2].force_kN", 150.0).set("coupling[2].bg_m", 0.634)


def test_no_text_is_cut_on_any_sheet(paper, pair):
    bad = _not_assessable_case()
    books = [paper, pair, report.build_workbook(ykq_engine.sweep(bad)),
             report.build_workbook(ykq_engine.sweep(ykq_engine.paper_case().set("wagon.payload_t", 20.0))),
             # the twisted track: its checks' long "where", its summary and limiting twists, its columns
             report.build_workbook(ykq_engine.sweep(ykq_engine.paper_case().set("twist.enabled", True)))]
    study = run_study(Study(ykq_engine.paper_case(), (Axis("track.radius_m", 100.0, 350.0, 6),)))
    books.append(report_study.build_study_workbook(study))
    twist = run_study(Study(ykq_engine.paper_case().set("twist.enabled", True),
                            (Axis("twist.twist_per_mille", 2.0, 6.0, 3),)))
    books.append(report_study.build_study_workbook(twist))  # the twisted track's columns at the end
    problems = [p for wb in books for ws in wb.worksheets for p in clipped(ws)]
    assert problems == []


def test_the_checker_finds_a_cut_text(paper):
    ws = report.build_workbook(ykq_engine.sweep(ykq_engine.paper_case()))[report.VERDICT_SHEET]
    row = next(r for r in range(1, ws.max_row + 1) if ws.cell(row=r, column=1).value == "Nadal")
    ws.cell(row=row, column=7).value = "x " * 60  # 120 characters in the 42-wide "where" cells
    assert len(clipped(ws)) == 1


def test_every_sheet_prints_on_a4_with_its_header_rows(paper, pair):
    for ws in pair.worksheets:
        assert str(ws.page_setup.paperSize) == ws.PAPERSIZE_A4 == "9", ws.title
    fitted = {report.VERDICT_SHEET, report_inputs.INPUTS_SHEET, report_inputs.CONTACT_SHEET, report.CHARTS_SHEET}
    for name in fitted:
        ws = pair[name]
        assert ws.sheet_properties.pageSetUpPr.fitToPage and ws.page_setup.fitToWidth == 1, name
    assert pair[report.RESULTS_SHEET].print_title_rows == "$2:$3"
    assert pair[report.ASSESSMENT_SHEET].print_title_rows == "$1:$4"
    assert pair[report.ASSESSMENT_SHEET].print_title_cols == "$A:$A"
    contact, header_row = pair[report_inputs.CONTACT_SHEET], report_inputs.CONTACT_HEADER_ROW
    assert contact.print_title_rows == f"${header_row}:${header_row}"
    assert contact.page_setup.orientation == "portrait"
    assert paper.sheetnames == ["Results", "Verdict", "Assessment", "Inputs", "Charts"]  # no pair: no Contact


def test_the_assessment_blocks_each_carry_the_title_and_the_notes(paper):
    ws = paper[report.ASSESSMENT_SHEET]
    width = len(columns.ASSESSMENT_SHEET)
    merged = {str(m) for m in ws.merged_cells.ranges}
    for k in range(4):  # one block per coupling case, printed one per page
        first, last = get_column_letter(2 + k * width), get_column_letter(1 + (k + 1) * width)
        assert f"{first}1:{last}1" in merged and f"{first}2:{last}2" in merged
        assert ws[f"{first}1"].value == "Ks flat wagon, R = 150 m (paper, Table 4)"
        assert ws[f"{first}2"].value.startswith("method paper (reproduces Table 4); wind with_F_cn; R = 150 m. ")
    # the note, 260 characters over a block of about 150: two lines at least
    assert ws.row_dimensions[report.ASSESSMENT_NOTE_ROW].height >= 2 * MIN_LINE_PT
    heads = [c.value for c in ws[report.ASSESSMENT_COLUMN_ROW]]
    col = heads.index("Y/Q flange other [-]") + 1
    assert _width(ws, col) >= 12.5  # "Y/Q flange" / "other [-]" on two lines (was 9: a third line cut)


def test_the_verdict_sheet_says_the_en14363_rule_and_the_whole_reason(paper):
    ws = paper[report.VERDICT_SHEET]
    texts = [ws.cell(row=r, column=1).value for r in range(1, ws.max_row + 1)]
    assert "Y/Q limit 0.800: EN 14363: R \u2265 250 m only; applied as given at R = 150 m" in texts
    assert EN14363_RULE == "EN 14363: R \u2265 250 m"
    at300 = report.build_workbook(ykq_engine.sweep(ykq_engine.paper_case().set("track.radius_m", 300.0)))
    ws300 = at300[report.VERDICT_SHEET]
    assert "Y/Q limit 0.800: EN 14363: R \u2265 250 m only" in \
        [ws300.cell(row=r, column=1).value for r in range(1, ws300.max_row + 1)]
    assert ws.print_area == f"'Verdict'!$A$1:$L${ws.max_row}"
    # not assessable: the reason whole, wrapped over the table's width, its row as tall as it needs
    wb = report.build_workbook(ykq_engine.sweep(_not_assessable_case()))
    ws = wb[report.VERDICT_SHEET]
    row = next(r for r in range(1, ws.max_row + 1)
               if str(ws.cell(row=r, column=1).value).startswith("not assessable at"))
    text = ws.cell(row=row, column=1).value
    assert "no admissible contact state found" in text and len(text) > 150
    assert f"A{row}:L{row}" in {str(m) for m in ws.merged_cells.ranges}
    assert ws.cell(row=row, column=1).alignment.wrap_text
    width = sum(_width(ws, j) for j in range(1, 13))
    assert ws.row_dimensions[row].height >= math.ceil(len(text) / (CHARS_PER_WIDTH * width)) * MIN_LINE_PT


def test_the_flanging_wheel_chart_shows_negative_values():
    # the front end angled: cases (3) and (4) pull the flange off at low speed, Y/Q flange down to
    # -0.108 (case (4) at 2 km/h); the axis runs from -0.2 to 1.4 (Nadal 1.2003, up to the next
    # 0.1 and a step more)
    result = ykq_engine.sweep(ykq_engine.paper_case().set("method.coupling_model", "front_end"))
    low = min(float(np.nanmin(cr.YQ_flange)) for cr in result.cases)
    assert low == pytest.approx(-0.108, abs=0.001)
    chart = report.build_workbook(result)[report.CHARTS_SHEET]._charts[2]
    assert (chart.y_axis.scaling.min, chart.y_axis.scaling.max) == (-0.2, 1.4)
    assert chart.y_axis.majorUnit == 0.2
    paper_chart = report.build_workbook(ykq_engine.sweep(ykq_engine.paper_case()))[report.CHARTS_SHEET]._charts[2]
    assert paper_chart.y_axis.scaling.min == 0.0  # all values >= 0.196: from 0


def _colours(chart):
    return [s.graphicalProperties.line.solidFill.srgbClr for s in chart.series]


def test_every_case_and_limit_line_has_its_own_colour(paper):
    for chart in paper[report.CHARTS_SHEET]._charts:
        colours = _colours(chart)
        assert len(set(colours)) == len(colours)
    assert _colours(paper[report.CHARTS_SHEET]._charts[2]) == ["0072B2", "D55E00", "009E73", "CC79A7", "000000",
                                                                "D50000"]


def test_the_study_chart_spans_the_data_with_distinct_lines():
    case = ykq_engine.paper_case()
    study = run_study(Study(case, (Axis("track.radius_m", 100.0, 350.0, 6),)))
    ws = report_study.build_study_workbook(study)[report_study.STUDY_SHEET]
    chart = ws._charts[0]
    assert (chart.x_axis.scaling.min, chart.x_axis.scaling.max) == (100.0, 350.0)
    colours = _colours(chart)
    assert len(colours) == 6 and len(set(colours)) == 6  # four cases, Nadal, the Y/Q limit
    assert [s.graphicalProperties.line.dashStyle for s in chart.series][-2:] == ["dash", "dash"]
    texts = [ws.cell(row=r, column=1).value for r in range(1, ws.max_row + 1)]
    assert "verdict: FAIL (3 of 4 coupling cases pass at every point)" in texts  # (4) beyond 0.8 everywhere
    subtitle = ws["A2"].value
    assert subtitle.startswith("study over track.radius_m = 100..350 (6 values); method paper") \
        and "R = 150 m" not in subtitle
    # a study of another input keeps the radius it is made at
    other = run_study(Study(case, (Axis("wagon.pitch_m", 8.0, 9.0, 2),)))
    assert report_study.build_study_workbook(other)[report_study.STUDY_SHEET]["A2"].value.endswith("; R = 150 m")
