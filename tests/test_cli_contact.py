"""``ykq-engine contact WHEEL RAIL``: the contact table of a wheel and a rail profile, its
summary, CSV, exit codes; and a case naming profile files, from the command line.

The profile files are those of tests/data/profiles and examples/profiles, taken from the
open-source CONTACT package (github.com/eve70a/CONTACT, commit d431cdb, Apache License 2.0;
attribution in tests/data/profiles/README.md)."""

import csv
import io
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import ykq_engine
from ykq_engine.cli import main
from ykq_engine.profiles import contact_geometry as wr, files as pf

ROOT = Path(__file__).parents[1]
DATA = Path(__file__).parent / "data" / "profiles"
WHEEL, RAIL = DATA / "Car7216_0001r.whl", DATA / "MBench_UIC60_v3.ban"
EXAMPLE = ROOT / "examples" / "car7216_uic60_r150.toml"


def run(*args, cwd=None):
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")]))
    return subprocess.run([sys.executable, "-m", "ykq_engine.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=120, cwd=cwd, env=env)


def expected_table(wheel, rail, inclination, ys):
    pair = wr.prepare(pf.read_profile(wheel) if isinstance(wheel, Path) else pf.bundled_profile(wheel),
                      pf.read_profile(rail) if isinstance(rail, Path) else pf.bundled_profile(rail),
                      wr.ContactSetup(rail_inclination=inclination))
    return pair, wr.table(wr.solve(pair, ys))


def test_the_measured_wheel_on_uic60_as_text(capsys):
    assert main(["contact", str(WHEEL), str(RAIL), "--inclination", "inclined"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0] == f"wheel: Car7216_0001r (645 points, {WHEEL})"
    assert out[1] == f"rail: MBench_UIC60 (476 points, {RAIL})"
    head = out.index(next(ln for ln in out if ln.split()[:3] == ["y", "roll", "r_R"]))
    assert out[head].split() == ["y", "roll", "r_R", "r_L", "dr_R", "dr_L", "gamma_R", "gamma_L", "2pt_R", "2pt_L",
                                 "fl_R", "fl_L"]
    rows = out[head + 2:head + 2 + 61]
    assert [float(r.split()[0]) for r in rows] == [-15.0 + 0.5 * k for k in range(61)]
    _, t = expected_table(WHEEL, RAIL, "inclined", np.linspace(-15, 15, 61))
    row5 = rows[40].split()  # y = +5 mm: still on the tread, dr 0.328 mm (docs/contact-geometry.md)
    assert row5[:8] == ["5.00", f"{t['roll_mrad'][40]:.3f}", f"{t['rolling_radius_right_mm'][40]:.3f}",
                        f"{t['rolling_radius_left_mm'][40]:.3f}", "0.328", "-0.591", "3.84", "2.25"]
    row6 = rows[42].split()  # y = +6 mm: on the flange, dr 14.871 mm at 56.6 deg
    assert row6[4] == "14.871" and row6[6] == "56.57" and row6[10:] == ["1", "0"]
    assert rows[60].split()[1:8] == ["-"] * 7  # 15 mm: riding on its flange, no geometry
    assert "flange contact from y = 5.15 mm (right wheel, 0.01 mm steps)" in out
    assert ("flange angle 73.00 deg (the largest contact angle on the flange over 0..15 mm; the flank's steepest "
            "slope 77.32 deg)") in out
    assert out[-1] == "equivalent conicity at 3 mm: 0.0766 (harmonic linearisation), 0.0867 (secant)"
    assert "rolling radius in the centred position r_ref = 460.424 mm" in out


def test_bundled_standard_profiles_by_name(capsys):
    """S1002 on 60E1 1:40 (the defaults): flange angle 70.15 deg, conicity 0.179 / 0.160."""
    assert main(["contact", "S1002", "60E1"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[:2] == ["wheel: S1002 (1305 points, bundled:S1002.toml)", "rail: 60E1 (1485 points, bundled:60E1.toml)"]
    assert "gauge 1435 mm, flange back 1360 mm, rail inclination auto, r0 460 mm" in out[2]
    # what 'auto' did, said (60E1 is upright in its file: inclined 1:40)
    assert out[3].startswith("note: ") and "rail inclined 1:40 (rail_inclination 'auto'" in out[3]
    assert "flange contact from y = 6.20 mm (right wheel, 0.01 mm steps)" in out
    assert any(ln.startswith("flange angle 70.15 deg") for ln in out)
    assert out[-1] == "equivalent conicity at 3 mm: 0.1787 (harmonic linearisation), 0.1600 (secant)"


def test_csv_to_stdout_and_to_a_file(tmp_path, capsys):
    assert main(["contact", str(WHEEL), str(RAIL), "--inclination", "inclined", "--max-mm", "6",
                 "--step-mm", "0.25", "--csv", "-"]) == 0
    text = capsys.readouterr().out
    rows = list(csv.reader(io.StringIO(text)))
    assert rows[0] == [name for name, _ in wr.TABLE_COLUMNS]
    assert len(rows) == 1 + 49
    _, t = expected_table(WHEEL, RAIL, "inclined", np.round(-6 + 0.25 * np.arange(49), 10))
    for j, (name, _) in enumerate(wr.TABLE_COLUMNS):
        np.testing.assert_array_equal([float(r[j]) for r in rows[1:]], t[name])  # full precision
    out = tmp_path / "c.csv"
    assert main(["contact", str(WHEEL), str(RAIL), "--inclination", "inclined", "--max-mm", "6",
                 "--step-mm", "0.25", "--csv", str(out)]) == 0
    captured = capsys.readouterr()
    assert text.endswith("1.0,0.0\r\n")  # RFC 4180 records on standard output too
    assert out.read_bytes().decode("utf-8") == text
    assert "flange angle" in captured.out and f"CSV written to {out}" in captured.err


def test_miniprof_and_simpack_rails_give_the_same_table(capsys):
    tables = []
    for rail in ("MBench_UIC60_v3.ban", "MBench_UIC60_v3.prr"):
        assert main(["contact", "S1002", str(DATA / rail), "--inclination", "inclined", "--csv", "-"]) == 0
        rows = list(csv.reader(io.StringIO(capsys.readouterr().out)))[1:]
        tables.append(np.array([[float(x) for x in r] for r in rows]))
    np.testing.assert_allclose(tables[0], tables[1], rtol=0, atol=0.01, equal_nan=True)


def test_bad_files_and_options_exit_2_naming_them(tmp_path):
    bad = tmp_path / "bad.whl"
    lines = WHEEL.read_text(encoding="latin-1").splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.split() == ["0.0024000", "-19.2776000"])
    lines[k] = "0.0024000    -19.27x76"
    bad.write_text("\n".join(lines) + "\n", encoding="latin-1")
    p = run("contact", bad, RAIL)
    assert p.returncode == 2 and p.stdout == ""
    assert p.stderr == f"ykq-engine: {bad}: line {k + 1}: '-19.27x76' is not a number (a MiniProf point)\n"
    p = run("contact", "missing.whl", RAIL, cwd=tmp_path)
    assert (p.returncode, p.stderr) == (2, f"ykq-engine: {tmp_path / 'missing.whl'}: no such file\n")
    p = run("contact", RAIL, WHEEL)
    assert p.returncode == 2 and p.stderr == f"ykq-engine: {RAIL}: a .ban file holds a rail profile, not a wheel\n"
    p = run("contact", "S1002", "60E1", "--gauge-mm", "5000", "--inclination", "1:2", "--step-mm", "0")
    assert p.returncode == 2
    assert p.stderr.splitlines() == [
        "ykq-engine: --gauge-mm = 5000: must be between 900 and 1700",
        "ykq-engine: --inclination = '1:2': must be '1:n' (5 <= n <= 200, e.g. 1:20, 1:30, 1:40), 'none', 'inclined' "
        "or 'auto'",
        "ykq-engine: --step-mm = 0: must be between 0.01 and 5 mm"]
    p = run("contact", "S1002", "60E1", "--flange-back-mm", "1500")
    assert p.returncode == 2
    assert p.stderr == "ykq-engine: --flange-back-mm = 1500: must be less than the gauge (1435 mm)\n"
    p = run("contact", "S1002", "60E1", "--radius-mm", "nan")
    assert p.returncode == 2 and p.stderr == "ykq-engine: --radius-mm = nan: must be a number\n"
    p = run("contact", "S1002", "60E1", "--gauge-mm", "wide")
    assert p.returncode == 2 and "argument --gauge-mm: invalid float value: 'wide'" in p.stderr
    p = run("contact", "S1002")
    assert p.returncode == 2 and "rail" in p.stderr
    p = run("contact", "S1002", "60E1", "--max-mm", "40", "--step-mm", "0.01")
    assert p.returncode == 2 and "gives more than 4001 displacements" in p.stderr


def test_a_reader_that_goes_away_is_a_quiet_exit():
    for extra in ([], ["--csv", "-"]):
        proc = subprocess.Popen([sys.executable, "-m", "ykq_engine.cli", "contact", "S1002", "60E1", *extra],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        proc.stdout.close()  # like `| true`: nobody reads
        err = proc.stderr.read()
        assert proc.wait(timeout=120) == 141 and err == b"", extra


def test_a_case_file_naming_profile_files_runs_from_any_folder(tmp_path):
    p = run("sweep", EXAMPLE, "--xlsx", tmp_path / "r.xlsx", cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert "sigma = 35.3 mm" in p.stdout.splitlines()[1]
    assert p.stderr == f"ykq-engine: workbook written to {tmp_path / 'r.xlsx'}\n"
    p = run("check", EXAMPLE, cwd=tmp_path)
    assert p.returncode == 0, p.stderr
    assert ("limits: Nadal 1.337 (flange angle 73.00 deg: the wheel/rail pair Car7216_0001r on MBench_UIC60: the "
            "largest contact angle on the flange; flange friction 0.36)") in p.stdout
    moved = tmp_path / "moved.toml"
    moved.write_text(EXAMPLE.read_text())  # the profiles are not beside it
    p = run("sweep", moved)
    assert p.returncode == 2
    assert p.stderr.splitlines() == [
        f"ykq-engine: {moved}: contact.profile.wheel = 'profiles/Car7216_0001r.whl': "
        f"{tmp_path / 'profiles' / 'Car7216_0001r.whl'}: no such file",
        f"ykq-engine: {moved}: contact.profile.rail = 'profiles/MBench_UIC60_v3.ban': "
        f"{tmp_path / 'profiles' / 'MBench_UIC60_v3.ban'}: no such file"]


@pytest.mark.parametrize("wheel", ["S1002", str(WHEEL)])
def test_the_text_summary_is_the_case_geometrys(wheel, capsys):
    """The CLI's summary (profiles.contact_geometry.summary) and a case's pair (profiles.pair.geometry) agree."""
    inclination = "1:40"
    assert main(["contact", wheel, "60E1", "--inclination", inclination]) == 0
    out = capsys.readouterr().out
    case = ykq_engine.paper_case().set("contact.profile", ykq_engine.profiles.pair.WheelRailPair(
        ykq_engine.profiles.pair.load_ref(wheel, "wheel"), ykq_engine.profiles.pair.load_ref("60E1", "rail")))
    g = ykq_engine.profiles.pair.case_geometry(case)
    assert f"flange contact from y = {g.flange_contact_mm:.2f} mm" in out
    assert f"flange angle {g.flange_angle_deg:.2f} deg" in out
    assert f"{g.conicity_harmonic:.4f} (harmonic linearisation), {g.conicity_secant:.4f} (secant)" in out
