"""Issue 8 in the workbook: the verdict block on Results, the Assessment sheet, margins and marks."""

import pytest

import ykq_engine
from ykq_engine.assessment import assess
from ykq_engine.io.workbook import (
    ASSESSMENT_COLUMN_ROW,
    ASSESSMENT_FIRST_DATA_ROW,
    ASSESSMENT_SHEET,
    FIRST_DATA_ROW,
    RESULTS_SHEET,
    build_workbook,
)

RED = "00F4C7C3"
GREY = "00E0E0E0"


def _verdict_rows(ws):
    """(first row of the block, the rows of the limit checks as [limit, quantity, largest, at V,
    where, limit value, margin, result] with the case title before them)."""
    start = next(r for r in range(1, ws.max_row + 1) if str(ws.cell(row=r, column=1).value).startswith("Verdict"))
    rows = []
    title = None
    for r in range(start + 1, ws.max_row + 1):
        first = ws.cell(row=r, column=1).value
        if first and first.startswith("("):
            title = first
        elif first in ("Nadal", "Y/Q limit", "Prud'homme"):
            rows.append([title] + [ws.cell(row=r, column=c).value for c in (1, 3, 5, 6, 7, 10, 11, 12)])
    return start, rows


def test_the_verdict_block_equals_the_assessment():
    result = ykq_engine.sweep(ykq_engine.paper_case())
    v = assess(result)
    ws = build_workbook(result)[RESULTS_SHEET]
    start, rows = _verdict_rows(ws)
    assert start == FIRST_DATA_ROW + result.speed_kmh.size + 1
    assert ws.cell(row=start, column=1).value == "Verdict: FAIL"
    expected = [[f"({cv.number}) {cv.label}: {cv.verdict}", ch.name, ch.quantity, ch.value, ch.speed_kmh, ch.where,
                 ch.limit, ch.margin, "pass" if ch.passed else "fail"] for cv in v.cases for ch in cv.checks]
    assert rows == expected
    assert [r[-1] for r in rows[9:]] == ["pass", "fail", "pass"]  # (4): the Y/Q limit, rear end angled
    notes = [ws.cell(row=r, column=1).value for r in range(start, ws.max_row + 1)]
    assert any(str(n).startswith("Note: EN 14363 gives the Y/Q limit 0.8") for n in notes)
    assert rows[0][3] == pytest.approx(0.49621, abs=1e-5) and rows[0][7] == pytest.approx(0.70407, abs=1e-5)
    assert "method paper (reproduces Table 4)" in ws.cell(row=1, column=5).value


def test_a_case_beyond_nadal_is_marked_red():
    case = ykq_engine.paper_case().set("limits.flange_angle_deg", 45.0)  # Nadal 0.47 < 0.496 of case (1)
    result = ykq_engine.sweep(case)
    wb = build_workbook(result)
    ws = wb[RESULTS_SHEET]
    start, rows = _verdict_rows(ws)
    assert ws.cell(row=start, column=1).value == "Verdict: FAIL"
    assert rows[0][:2] == ["(1) without buffing/draw-gear moment: fail", "Nadal"] and rows[0][-1] == "fail"
    nadal_row = next(r for r in range(start, ws.max_row + 1) if ws.cell(row=r, column=1).value == "Nadal")
    cell = ws.cell(row=nadal_row, column=11)
    assert cell.value == pytest.approx(rows[0][7]) and cell.value < 0 and cell.fill.fgColor.rgb == RED
    # the Assessment sheet: the V_max cell of case (1)'s Y/Q flange is red, the largest value
    a = wb[ASSESSMENT_SHEET]
    heads = [c.value for c in a[ASSESSMENT_COLUMN_ROW]]
    col = heads.index("Y/Q flange [-]") + 1
    last = ASSESSMENT_FIRST_DATA_ROW + result.speed_kmh.size - 1
    assert a.cell(row=last, column=col).value == pytest.approx(float(result.cases[0].YQ_flange[-1]), abs=0)
    assert a.cell(row=last, column=col).fill.fgColor.rgb == RED
    assert a.cell(row=ASSESSMENT_FIRST_DATA_ROW, column=col).fill.fgColor.rgb != RED  # 0.196 at 2 km/h


def test_an_inadmissible_speed_is_grey_with_the_message():
    # paper variant, a = 4 m, R = 140 m, F = 150 kN, BG = 0.634 m: no admissible state at 20 km/h
    case = ykq_engine.paper_case().set("wagon.pitch_m", 4.0).set("track.radius_m", 140.0) \
        .set("method.coupling_model", "front_end").set("speed.first_kmh", 20.0).set("speed.step_kmh", 1.0)
    case = case.set("coupling[2].force_kN", 150.0).set("coupling[2].bg_m", 0.634)
    result = ykq_engine.sweep(case)
    cr = result.by_number(2)
    bad = [i for i in range(cr.speed_kmh.size) if not cr.admissible[i]]
    assert bad, "the case must have a point that is not assessable"
    a = build_workbook(result)[ASSESSMENT_SHEET]
    width = len([c for c in a[ASSESSMENT_COLUMN_ROW] if c.value]) // len(result.cases)
    first = 2 + 1 * width  # case (2)'s block
    cell = a.cell(row=ASSESSMENT_FIRST_DATA_ROW + bad[0], column=first)
    assert cell.value == "not assessable"
    assert cell.fill.fgColor.rgb == GREY
    # the engine's message in full below the block, over its width (a row of normal height above)
    below = [a.cell(row=r, column=first).value for r in range(ASSESSMENT_FIRST_DATA_ROW + cr.speed_kmh.size,
                                                               a.max_row + 1)]
    assert below[0] == f"not assessable at {cr.speed_kmh[bad[0]]:g} km/h: {cr.message[bad[0]]}"
    assert a.row_dimensions[ASSESSMENT_FIRST_DATA_ROW + bad[0]].height is None
    ws = build_workbook(result)[RESULTS_SHEET]
    start, rows = _verdict_rows(ws)
    assert any(r[0].endswith(": not assessable") for r in rows)


def test_the_verdict_sheet_repeats_the_block_for_printing():
    result = ykq_engine.sweep(ykq_engine.paper_case())
    wb = build_workbook(result)
    _, on_results = _verdict_rows(wb[RESULTS_SHEET])
    _, on_sheet = _verdict_rows(wb["Verdict"])
    assert on_sheet == on_results and len(on_sheet) == 12
    end = FIRST_DATA_ROW + result.speed_kmh.size - 1
    assert wb[RESULTS_SHEET].print_area.endswith(f"$X${end}")  # Results prints Table 4 only


def test_the_third_chart_shows_the_flanging_wheel_quotient_and_the_limit_lines():
    from openpyxl.utils import column_index_from_string
    result = ykq_engine.sweep(ykq_engine.paper_case())
    wb = build_workbook(result)
    chart = wb["Charts"]._charts[2]
    assert len(chart.series) == len(result.cases) + 2
    a = wb[ASSESSMENT_SHEET]
    for s, cr in zip(chart.series, result.cases, strict=False):  # the cases' series; the two limit lines below
        ref = s.yVal.numRef.f
        assert ref.startswith("'Assessment'!")
        col = column_index_from_string(ref.split("!")[1].split(":")[0].split("$")[1])
        rows = range(ASSESSMENT_FIRST_DATA_ROW, ASSESSMENT_FIRST_DATA_ROW + result.speed_kmh.size)
        assert [a.cell(row=r, column=col).value for r in rows] == [float(x) for x in cr.YQ_flange]
    charts_ws = wb["Charts"]
    nadal_line = chart.series[-2]
    rows = nadal_line.yVal.numRef.f.split("!")[1].replace("$", "").split(":")
    assert [charts_ws[c].value for c in rows] == [pytest.approx(1.2002851, abs=1e-6)] * 2
