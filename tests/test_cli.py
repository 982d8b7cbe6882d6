"""The ykq-engine command line: output, CSV columns and exit codes."""

import csv
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import ykq_engine

EXAMPLE = Path(__file__).parents[1] / "examples" / "paper_ks_r150.toml"


def run(*args):
    return subprocess.run([sys.executable, "-m", "ykq_engine.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=120)


def test_validate_passes_on_the_paper_case():
    p = run("validate")
    assert p.returncode == 0, p.stderr
    assert "Table 4 PASS" in p.stdout.splitlines()[-1]
    assert "Table 4, coupling case (4): paper / engine / difference" in p.stdout
    row28 = next(ln for ln in p.stdout.splitlines() if ln.split()[:1] == ["28"] and "*" in ln)
    assert row28.split()[1:3] == ["1.091", "1.091"]


def test_sweep_table_and_csv(tmp_path):
    out = tmp_path / "r.csv"
    p = run("sweep", EXAMPLE, "--csv", out)
    assert p.returncode == 0, p.stderr
    assert "(4) maximum initial screw tightening" in p.stdout
    assert "42.186" in p.stdout
    rows = list(csv.DictReader(out.open()))
    # Table 4's columns first, then the assessment (issue 8)
    assert list(rows[0])[:10] == ["case", "label", "speed_kmh", "F_cn_kN", "F_v_kN", "Q_e_kN", "Q_i_kN",
                                  "Y1_kN", "Y_over_Q", "position"]
    assert list(rows[0])[10:] == [
        "admissible", "message", "configuration", "wind", "contact_1", "contact_2", "y_c1_mm", "y_c2_mm",
        "Y_e1_kN", "Y_i1_kN", "Y_e2_kN", "Y_i2_kN", "SumY2_kN", "YQ_e1", "YQ_i1", "YQ_e2", "YQ_i2", "YQ_flange",
        "YQ_flange_wheel", "YQ_flange_wind", "YQ_flange_state", "YQ_flange_end", "SumY1_abs_kN", "SumY2_abs_kN",
        "margin_nadal", "margin_yq_limit", "margin_prudhomme_kN", "several_states", "other_state", "Y1_other_kN",
        "YQ_flange_other",
        "load_state"]
    last = rows[21]  # case (1) at V_max
    assert float(last["YQ_flange"]) == float(ykq_engine.sweep(ykq_engine.paper_case()).cases[0].YQ_flange[-1])
    assert float(last["margin_nadal"]) + float(last["YQ_flange"]) == pytest.approx(1.2002851, abs=1e-6)
    assert last["admissible"] == "True" and last["YQ_flange_wheel"] == "axle 1 exterior"
    assert len(rows) == 4 * 22
    assert [r["case"] for r in rows[::22]] == ["1", "2", "3", "4"]
    res = ykq_engine.sweep(ykq_engine.paper_case())
    for n, c in enumerate(res.cases):
        y1 = np.array([float(r["Y1_kN"]) for r in rows[22 * n:22 * (n + 1)]])
        np.testing.assert_array_equal(y1, c.Y1_kN)  # full precision
    stdout_csv = run("sweep", EXAMPLE, "--csv", "-")
    assert stdout_csv.stdout == out.read_text()


def test_bad_input_exit_2_one_line_per_problem(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[track]\nradius_m = -150\nfoo = 1\n")
    p = run("sweep", bad)
    assert p.returncode == 2
    assert p.stderr.splitlines() == [f"ykq-engine: {bad}: track.foo: unknown key",
                                     f"ykq-engine: {bad}: track.radius_m = -150: must be between 100 and 350 m"]
    assert "Traceback" not in p.stderr
    p = run("sweep", tmp_path / "missing.toml")
    assert p.returncode == 2 and "no such file" in p.stderr and "Traceback" not in p.stderr
    p = run("sweep", EXAMPLE, "--csv", tmp_path / "no" / "dir" / "x.csv")
    assert p.returncode == 2 and "does not exist" in p.stderr and "Traceback" not in p.stderr
    p = run("frobnicate")
    assert p.returncode == 2 and "Traceback" not in p.stderr


def test_table_text_layout():
    from ykq_engine.cli.sweep import table_text
    text = table_text(ykq_engine.sweep(ykq_engine.paper_case()))
    first = next(ln for ln in text.splitlines() if ln.split()[:1] == ["2"])
    assert first.split() == ["2", "-4.647", "-1.043", "4.720", "39.624", "46.376", "0.102", "secant",
                             "9.417", "39.624", "46.376", "0.203", "secant"]


def test_sweep_prints_the_worst_flanging_wheel_quotient_beside_the_verdict():
    """The table's Y/Q(T4) = |Y1|/Q of case (1) peaks at 0.298 (V_max); the verdict judges the
    flanging wheel's Y/Q flange, 0.496 there: both named, never a bare 'Y/Q'."""
    from ykq_engine.cli.sweep import table_text
    lines = table_text(ykq_engine.sweep(ykq_engine.paper_case())).splitlines()
    vmax_row = next(ln for ln in lines if ln.split()[:1] == ["42.186"])
    assert vmax_row.split()[6] == "0.298"  # Y/Q(T4) of case (1)
    i = lines.index("verdict: FAIL ((1) pass, (2) pass, (3) pass, (4) fail)")
    assert lines[i - 1].startswith("Y/Q(T4) = |Y1|/Q: the paper's Table 4 quotient, shown as printed and not "
                                   "assessed; the verdict judges Y/Q flange")
    assert lines[i + 1] == ("worst Y/Q flange: (1) 0.496, (2) 0.616, (3) 0.746, (4) 0.876; the largest (4) 0.876 at "
                            "42.186 km/h, axle 2 interior wheel, rear end angled, secant; limits Nadal 1.200, Y/Q "
                            "0.800 (ykq-engine check for the margins and |sum Y| against Prud'homme)")
