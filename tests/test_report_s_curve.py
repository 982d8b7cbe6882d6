"""The workbook's S-curve sheet (``io.workbook_s_curve``): written where the case's [propel] differs
from the defaults, its Z_max and stations the engine's (``propelling.s_curve.propel``), its chart, its print
set-up and no text cut at a cell's edge (``test_report_print.clipped``)."""

import numpy as np
import pytest
from test_report_print import clipped

import ykq_engine
from ykq_engine.io import workbook as report, workbook_s_curve as report_s_curve
from ykq_engine.propelling import s_curve

#: the paper's wagon with its own [propel]: the force to endure 400 kN (the default 500 kN)
FORCE_MAX_KN = 400.0


@pytest.fixture(scope="module")
def propelled():
    case = ykq_engine.paper_case().set("propel.force_max_kN", FORCE_MAX_KN)
    return case, s_curve.propel(case), report.build_workbook(ykq_engine.sweep(case))


def _rows(ws):
    return [[c.value for c in row] for row in ws.iter_rows()]


def test_a_case_without_its_own_propel_has_no_s_curve_sheet():
    wb = report.build_workbook(ykq_engine.sweep(ykq_engine.paper_case()))
    assert report_s_curve.SHEET not in wb.sheetnames
    assert not report_s_curve.wanted(ykq_engine.paper_case())


def test_the_sheet_holds_z_max_of_both_layouts_as_the_engine_computes_it(propelled):
    case, pr, wb = propelled
    assert wb.sheetnames[-1] == "S-curve"
    ws = wb["S-curve"]
    rows = _rows(ws)
    z = {(r.map.layout.straight_m): r for (state, _), r in pr.results.items() if state == "empty"}
    # the paper's wagon: about 116.85 kN with no straight, 118.63 kN with 6 m, set by Y/Q
    assert z[0.0].z_max_kN == pytest.approx(116.85, abs=0.01)
    assert z[6.0].z_max_kN == pytest.approx(118.63, abs=0.01)
    for straight, r in z.items():
        row = next(x for x in rows if x[0] == "empty" and x[1] == straight and isinstance(x[2], float))
        assert row[2] == pytest.approx(r.z_max_kN, abs=1e-9)       # the full double in the cell
        assert row[3] == pytest.approx(r.z_max_station_m, abs=1e-9)
        assert row[4] == f"Y/Q at station {r.z_max_station_m:.2f} m"
    # the inputs with their units
    inputs = {x[0]: (x[3], x[4]) for x in rows if isinstance(x[0], str) and x[0].startswith("propel.")}
    assert inputs["propel.force_max_kN"] == (FORCE_MAX_KN, "kN")
    assert inputs["propel.radius_1_m"] == (150.0, "m")
    assert len(inputs) == 8


def test_the_stations_at_z_max_are_the_table_propel_prints(propelled):
    case, pr, wb = propelled
    ws = wb["S-curve"]
    rows = _rows(ws)
    r = pr.results[("empty", 0.0)]
    m = r.at_z_max
    start = next(i for i, x in enumerate(rows) if isinstance(x[0], str)
                 and x[0].startswith("empty wagon, intermediate straight 0 m, at Z = Z_max = 116.85 kN"))
    assert rows[start + 1][:11] == ["station [m]", "theta front [mrad]", "theta rear [mrad]", "e front [mm]",
                                    "e rear [mm]", "F_c [kN]", "M [kNm]", "Y/Q [-]", "|sum Y| [kN]", "margin [mm]",
                                    "limit"]
    body = rows[start + 2:start + 2 + m.station_m.size]
    assert [x[0] for x in body] == pytest.approx(list(m.station_m), abs=1e-12)
    w = r.worst_index
    assert body[w][7] == pytest.approx(float(m.yq_flange[w, 0]), abs=1e-12)
    assert body[w][1] == pytest.approx(1e3 * float(m.front_angle_rad[w]), abs=1e-9)
    # the same rounded numbers as ykq-engine propel prints for that station
    line = next(x for x in s_curve.table_text(pr).splitlines() if x.startswith(f"{m.station_m[w]:8.2f} "))
    assert f"{m.yq_flange[w, 0]:6.3f}" in line and f"{m.lateral_kN[w, 0]:8.2f}" in line


def test_the_chart_draws_the_largest_yq_against_z_with_the_limit(propelled):
    case, pr, wb = propelled
    ws = wb["S-curve"]
    (chart,) = ws._charts
    assert len(chart.series) == 3  # two layouts, the Y/Q limit
    refs = [s.yVal.numRef.f for s in chart.series]
    col = refs[0].split("!")[1].split("$")[1]
    first = int(refs[0].split("$")[2].split(":")[0])
    values = [ws[f"{col}{first + i}"].value for i in range(50)]
    expect = report_s_curve.largest_yq(pr.results[("empty", 0.0)].map)
    assert values == pytest.approx(list(expect), abs=1e-12)
    assert np.nanmin(expect) < 0.8 < np.nanmax(expect)  # the chart crosses its limit
    limit_col = refs[2].split("!")[1].split("$")[1]
    assert ws[f"{limit_col}{first}"].value == pytest.approx(0.8)


def test_the_sheet_prints_on_a4_fitted_to_the_width_and_no_text_is_cut(propelled):
    _, _, wb = propelled
    ws = wb["S-curve"]
    assert str(ws.page_setup.paperSize) == ws.PAPERSIZE_A4
    assert ws.sheet_properties.pageSetUpPr.fitToPage and ws.page_setup.fitToWidth == 1
    assert ws.page_setup.orientation == "portrait"
    assert ws.print_area.startswith("'S-curve'!$A$1:$K$")
    assert clipped(ws) == []
    loaded = ykq_engine.paper_case().set("wagon.payload_t", 20.0).set("propel.straight_2_m", 10.0)
    wb2 = report.build_workbook(ykq_engine.sweep(loaded))
    assert clipped(wb2["S-curve"]) == []
    heads = [x[0] for x in _rows(wb2["S-curve"]) if isinstance(x[0], str) and " wagon, intermediate" in x[0]]
    assert [h.split(",")[0] + "," + h.split(",")[1] for h in heads] == [
        "empty wagon, intermediate straight 0 m", "empty wagon, intermediate straight 10 m",
        "loaded wagon, intermediate straight 0 m", "loaded wagon, intermediate straight 10 m"]


def test_sweep_propel_writes_the_sheet_for_the_default_layouts(tmp_path, capsys):
    from openpyxl import load_workbook

    from ykq_engine import cli
    from ykq_engine.io.casefile import read_case
    example = report_s_curve.__file__.replace("src/ykq_engine/io/workbook_s_curve.py", "examples/paper_ks_r150.toml")
    case, _ = read_case(example)
    assert not report_s_curve.wanted(case)  # the example has no [propel]
    out = tmp_path / "out.xlsx"
    assert cli.main(["sweep", example, "--xlsx", str(out), "--propel"]) == 0
    wb = load_workbook(out)
    assert wb.sheetnames[-1] == "S-curve"
    z = s_curve.propel(case).results[("empty", 6.0)].z_max_kN
    cells = [c.value for row in wb["S-curve"].iter_rows() for c in row]
    assert z in cells  # the full double, 118.63 kN with the 6 m straight
    assert cli.main(["sweep", example, "--xlsx", str(tmp_path / "plain.xlsx")]) == 0
    assert "S-curve" not in load_workbook(tmp_path / "plain.xlsx").sheetnames
    capsys.readouterr()
    assert cli.main(["sweep", example, "--propel"]) == 2
    assert capsys.readouterr().err.strip() == "ykq-engine: --propel puts the S-curve into the workbook: it needs " \
        "--xlsx OUT.xlsx"
