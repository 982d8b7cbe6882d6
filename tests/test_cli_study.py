"""``ykq-engine study`` and the study workbook (docs/study.md)."""

import csv
import io
from pathlib import Path

import numpy as np
import openpyxl
import pytest

import ykq_engine
from ykq_engine import cli
from ykq_engine.io import workbook_inputs as report_inputs, workbook_study as report_study
from ykq_engine.studies.run import run_study
from ykq_engine.studies.study import COLUMNS, Axis, Study

EXAMPLE = Path(__file__).parents[1] / "examples" / "paper_ks_r150.toml"


def run(capsys, *args):
    code = cli.main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def test_study_table_csv_and_workbook(capsys, tmp_path):
    csv_path, xlsx = tmp_path / "s.csv", tmp_path / "s.xlsx"
    code, out, err = run(capsys, "study", EXAMPLE, "--vary", "track.radius_m=100:350:6",
                         "--csv", csv_path, "--xlsx", xlsx)
    assert code == 1, err  # as check: case (4) exceeds the Y/Q limit 0.8 at every radius (0.870-0.880)
    assert "study over track.radius_m = 100..350 (6 values)" in out
    assert "(4) maximum initial screw tightening" in out
    row150 = next(ln for ln in out.splitlines() if ln.split()[:1] == ["150"])
    assert row150.split()[1:5] == ["0.496", "42.186", "0.704", "0.304"]  # case (1), as `check` says
    assert f"CSV written to {csv_path}" in err and f"workbook written to {xlsx}" in err
    rows = list(csv.DictReader(io.StringIO(csv_path.read_text())))
    assert len(rows) == 6 * 4
    assert list(rows[0]) == ["track.radius_m", "case", "label", *(q.key for q in COLUMNS)]
    direct = run_study(Study(ykq_engine.load_case(EXAMPLE), (Axis("track.radius_m", 100, 350, 6),)))
    r = rows[6 * 3 + 5]  # case (4) at 350 m
    assert float(r["track.radius_m"]) == 350.0 and r["case"] == "4"
    assert float(r["YQ_flange"]) == direct.cases[3].YQ_flange[5]  # full precision
    assert r["verdict"] == direct.cases[3].verdict[5]
    wb = openpyxl.load_workbook(xlsx)
    assert wb.sheetnames == [report_study.STUDY_SHEET, report_inputs.INPUTS_SHEET]
    ws = wb[report_study.STUDY_SHEET]
    assert ws.cell(report_study.STUDY_HEADER_ROW, 1).value == "track.radius_m [m]"
    assert ws.cell(report_study.STUDY_HEADER_ROW, 6).value == "Nadal's limit"
    xs = [ws.cell(report_study.STUDY_FIRST_DATA_ROW + i, 1).value for i in range(6)]
    assert xs == list(np.linspace(100, 350, 6))
    assert ws.cell(report_study.STUDY_FIRST_DATA_ROW + 1, 2).value == direct.cases[0].YQ_flange[1]
    assert ws.cell(report_study.STUDY_FIRST_DATA_ROW + 1, 7).value == 0.8
    (chart,) = ws._charts
    assert len(chart.series) == 4 + 2  # four coupling cases and the two limit lines


def test_study_csv_on_stdout_two_inputs(capsys):
    code, out, err = run(capsys, "study", EXAMPLE, "--vary", "track.radius_m=150:250:3",
                         "--vary", "coupling[4].force_kN=0:400:2", "--csv", "-")
    assert code == 1, err  # F_TLC = 400 kN in case (4): beyond the Y/Q limit
    rows = list(csv.reader(io.StringIO(out)))
    assert rows[0][:4] == ["track.radius_m", "coupling[4].force_kN", "case", "label"]
    assert len(rows) == 1 + 3 * 2 * 4


def test_study_crossings_are_printed(capsys, tmp_path):
    case = ykq_engine.load_case(EXAMPLE).set("wagon.pitch_m", 4.0).set("method.coupling_model", "front_end")
    path = tmp_path / "a4.toml"
    ykq_engine.save_case(case, path)
    code, out, err = run(capsys, "study", path, "--vary", "track.radius_m=100:350:26")
    assert code == 1, err
    assert "limits (crossings linear between study points):" in out
    assert "(4) maximum initial screw tightening: Y/Q flange exceeds 0.8 (Y/Q limit) above R = 313 m" in out


@pytest.mark.parametrize("vary, message", [
    ("track.radiuss_m=100:350:5", "track.radiuss_m: unknown key (did you mean track.radius_m?)"),
    ("track.radius_m=50:350:5", "track.radius_m = 50: start: must be between 100 and 350 m"),
    ("coupling[7].force_kN=0:10:2", "coupling[7].force_kN: unknown key: the case has 4 coupling cases"),
    ("track.radius_m=100:350", "a swept input is KEY=START:STOP:COUNT"),
    ("speed.include_vmax=0:1:2", "speed.include_vmax: is not a numeric input"),
])
def test_bad_keys_and_ranges_exit_2_naming_them(capsys, vary, message):
    code, out, err = run(capsys, "study", EXAMPLE, "--vary", vary)
    assert code == 2
    assert out == ""
    assert message in err
    assert "Traceback" not in err


def test_without_vary_the_study_of_the_case_file_runs(capsys, tmp_path):
    path = tmp_path / "s.toml"
    ykq_engine.save_case(ykq_engine.paper_case().set("study.key", "coupling[4].force_kN").set("study.start", 0.0)
                         .set("study.stop", 400.0).set("study.count", 5), path)
    code, out, err = run(capsys, "study", path, "--csv", "-")
    assert code == 1, err  # case (4) from 300 kN on beyond the Y/Q limit
    rows = list(csv.DictReader(io.StringIO(out)))
    assert [float(r["coupling[4].force_kN"]) for r in rows if r["case"] == "4"] == [0.0, 100.0, 200.0, 300.0, 400.0]
    # F = 0 in case (4) is case (1), without moment: the same worst Y/Q
    by = {(r["case"], r["coupling[4].force_kN"]): float(r["YQ_flange"]) for r in rows}
    assert by[("4", "0.0")] == pytest.approx(by[("1", "0.0")], abs=1e-9)
    # the example's [study]: the radius 100-350 m in 51 values
    code, out, err = run(capsys, "study", EXAMPLE)
    assert code == 1, err  # case (4) beyond the Y/Q limit at every radius
    assert "study over track.radius_m = 100..350 (51 values)" in out


def test_a_case_file_study_out_of_range_exits_2_naming_the_key(capsys, tmp_path):
    path = tmp_path / "s.toml"
    ykq_engine.save_case(ykq_engine.paper_case().set("study.stop", 600.0), path)
    code, out, err = run(capsys, "study", path)
    assert code == 2
    assert err == (f"ykq-engine: {path}: study.stop = 600: must be between 100 and 350 m (Table 1; give "
                   "track.overwidening_mm for wider curves, then up to 3000 m); [study] of the case file sweeps "
                   "track.radius_m\n")


def _partly_inadmissible(tmp_path):
    """a = 4 m, the front end angled, F_TLC = 150 kN at BG = 0.634 m in case (4): at R = 140 m a
    speed without an admissible contact state (docs/method.md, "Contact states")."""
    case = ykq_engine.load_case(EXAMPLE).set("wagon.pitch_m", 4.0).set("method.coupling_model", "front_end") \
        .set("coupling[4].force_kN", 150.0).set("coupling[4].bg_m", 0.634)
    path = tmp_path / "partly.toml"
    ykq_engine.save_case(case, path)
    return path


def test_study_counts_the_points_that_are_not_assessable_and_exits_1(capsys, tmp_path):
    path = _partly_inadmissible(tmp_path)
    code, out, err = run(capsys, "study", path, "--vary", "track.radius_m=130:150:3")
    assert code == 1, err  # no limit exceeded, but a point not assessable: check's 1
    lines = out.splitlines()
    assert "  no limit is exceeded at the assessable points over R = 130 \u2026 150 m" in lines
    assert ("  (4) maximum initial screw tightening: not assessable at 1 of 3 points (R = 140 m: a speed without "
            "an admissible contact state; the worst values shown are those of the other speeds)") in lines
    assert "  (4) maximum initial screw tightening: not assessable at 1 of 3 points (not assessable: R = 140 m)" \
        in lines
    assert "  (1) without buffing/draw-gear moment: pass at every point (3)" in lines
    assert lines[-1] == "verdict: NOT ASSESSABLE (3 of 4 coupling cases pass at every point)"
    # over 100-350 m: case (4) fails at 10 radii and is not assessable at 3 more (140, 210, 220 m)
    code, out, err = run(capsys, "study", path, "--vary", "track.radius_m=100:350:26")
    assert code == 1
    assert ("  (4) maximum initial screw tightening: fail at 10, not assessable at 3 of 26 points (not assessable: "
            "R = 140, 210, 220 m)") in out.splitlines()
    # two swept inputs: the points and the radii counted
    code, out, err = run(capsys, "study", path, "--vary", "track.radius_m=130:150:3",
                         "--vary", "coupling[4].force_kN=140:150:2")
    assert code == 1
    assert ("  (4) maximum initial screw tightening: not assessable at 1 of 6 points; not assessable at 1 of 3 radii "
            "(R = 140 m)") in out.splitlines()


def test_a_study_that_passes_everywhere_exits_0(capsys, tmp_path):
    path = tmp_path / "three.toml"
    ykq_engine.save_case(ykq_engine.load_case(EXAMPLE).set("coupling[4].enabled", False), path)
    code, out, err = run(capsys, "study", path, "--vary", "track.radius_m=100:350:3")
    assert code == 0, err
    assert out.splitlines()[-1] == "verdict: PASS (3 of 3 coupling cases pass at every point)"


def test_the_signed_y1_is_labelled_as_such(capsys):
    code, out, err = run(capsys, "study", EXAMPLE, "--vary", "track.radius_m=100:150:2")
    head = next(ln for ln in out.splitlines() if "V at Y/Q" in ln)
    assert "Y1 of max |Y1|" in head and "Y1 max" not in head and "max |SumY|" in head
    row = next(ln for ln in out.splitlines() if ln.split()[:1] == ["100"])
    assert row.split()[9] == "-14.846"  # case (1): Y1 < 0, the exterior rail guides; |Y1| = 14.846 kN


@pytest.mark.parametrize("command, first", [
    ("sweep", "0 computed"), ("validate", "0 every cell of Table 4 within its tolerance, 1 a cell out"),
    ("check", "0 every coupling case passes, 1 a limit exceeded or a case not assessable"),
    ("contact", "0 computed"), ("study", "0 every coupling case passes at every study point, 1 a limit exceeded"),
])
def test_every_command_s_help_lists_its_exit_codes(capsys, command, first):
    with pytest.raises(SystemExit) as done:
        cli.main([command, "--help"])
    assert done.value.code == 0
    out = capsys.readouterr().out
    assert f"exit status: {first}" in out
    assert "2 bad input" in out and "130 interrupted" in out and "141 standard output closed" in out
