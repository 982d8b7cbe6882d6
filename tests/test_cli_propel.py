"""``ykq-engine propel`` and the [propel] section of a case file."""

import csv
import io
from dataclasses import replace
from pathlib import Path

import pytest

import ykq_engine
from ykq_engine import cli
from ykq_engine.case import Propel

EXAMPLE = Path(__file__).parents[1] / "examples" / "paper_ks_r150.toml"


def run(capsys, *args):
    code = cli.main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def test_propel_prints_z_max_of_the_paper_wagon_for_both_layouts(capsys, tmp_path):
    path = tmp_path / "map.csv"
    code, out, err = run(capsys, "propel", EXAMPLE, "--positions", 21, "--forces", 11, "--csv", path)
    assert code == 1, err  # the Y/Q limit is reached below propel.force_max_kN = 500 kN
    z_lines = [ln for ln in out.splitlines() if ln.startswith("  ") and "Z_max =" in ln]
    assert len(z_lines) == 2
    assert z_lines[0].startswith("  empty wagon, straight 0 m: Z_max = ")
    assert z_lines[1].startswith("  empty wagon, straight 6 m: Z_max = ")
    assert all(ln.endswith("by Y/Q") for ln in z_lines)
    assert "empty wagon, intermediate straight 0 m, at Z = Z_max" in out
    assert f"CSV written to {path}" in err
    rows = list(csv.DictReader(io.StringIO(path.read_text())))
    assert len(rows) == 2 * 21 * 11
    assert rows[0]["load_state"] == "empty" and float(rows[0]["force_kN"]) == 0.0
    assert float(rows[-1]["force_kN"]) == 500.0 and float(rows[-1]["straight_m"]) == 6.0
    # the first station lies in curve 1: the ends' lateral force is 2 Z sin(theta), 0 at Z = 0
    assert float(rows[0]["F_c_kN"]) == pytest.approx(0.0, abs=1e-9)
    assert float(rows[0]["theta_front_mrad"]) == pytest.approx(46.1879, abs=1e-4)


def test_the_default_map_gives_the_engines_z_max(capsys):
    code, out, err = run(capsys, "propel", EXAMPLE)
    assert code == 1, err
    assert "  empty wagon, straight 0 m: Z_max = 116.85 kN, reached at station -3.57 m by Y/Q" in out
    assert "  empty wagon, straight 6 m: Z_max = 118.63 kN, reached at station -3.28 m by Y/Q" in out


def test_propel_exits_0_when_every_limit_holds_up_to_the_force_asked_for(capsys, tmp_path):
    case = ykq_engine.load_case(EXAMPLE)
    case = replace(case, propel=replace(case.propel, force_max_kN=60.0))
    path = tmp_path / "light.toml"
    ykq_engine.save_case(case, path)
    code, out, err = run(capsys, "propel", path, "--positions", 21, "--forces", 5)
    assert code == 0, err
    assert "Z_max = >= 60.00 kN, no limit reached up to propel.force_max_kN = 60 kN" in out


def test_bad_propel_input_exits_2_naming_the_field(capsys, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(EXAMPLE.read_text() + "\n[propel]\nradius_1_m = 50.0\nstraigth_2_m = 6.0\n")
    code, out, err = run(capsys, "propel", path)
    assert code == 2 and out == ""
    assert "propel.radius_1_m = 50: must be between 100 and 350 m" in err
    assert "propel.straigth_2_m: unknown key (did you mean propel.straight_2_m?)" in err
    code, out, err = run(capsys, "propel", EXAMPLE, "--positions", 2)
    assert code == 2 and "--positions = 2: must be between 3 and 1001" in err


def test_a_file_without_propel_reads_and_writes_as_before(tmp_path):
    case = ykq_engine.load_case(EXAMPLE)
    assert case.propel == Propel()
    assert "propel" not in ykq_engine.io.casefile.case_to_dict(case)
    changed = replace(case, propel=Propel(radius_2_m=200.0, straight_2_m=10.0, speed_kmh=5.0))
    path = tmp_path / "p.toml"
    ykq_engine.save_case(changed, path)
    assert "[propel]" in path.read_text()
    assert ykq_engine.load_case(path) == changed
    assert changed.get("propel.radius_2_m") == 200.0
