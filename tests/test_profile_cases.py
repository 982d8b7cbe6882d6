"""A wheel/rail pair as a case's wheel profile: case files naming profile files (relative to the
case file), the pair's table, flange contact and flange angle in the equilibrium and the
assessment, the workbook's rows, and the cache (docs/contact-geometry.md, "In a case").

The profile files are those of tests/data/profiles and examples/profiles, taken from the
open-source CONTACT package (github.com/eve70a/CONTACT, commit d431cdb, Apache License 2.0;
attribution in tests/data/profiles/README.md, licence in LICENSE-CONTACT.md)."""

import math
import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np
import openpyxl
import pytest

import ykq_engine
from ykq_engine import CaseError, assessment, derived, limits
from ykq_engine.case import FIELDS
from ykq_engine.profiles import contact_geometry as wr, pair as pp
from ykq_engine.table4 import compare_table4

ROOT = Path(__file__).parents[1]
DATA = Path(__file__).parent / "data" / "profiles"
EXAMPLE = ROOT / "examples" / "car7216_uic60_r150.toml"
PAPER_EXAMPLE = ROOT / "examples" / "paper_ks_r150.toml"


def copy_example(folder: Path) -> Path:
    """The example case and its profiles copied into ``folder`` (as a user would move them)."""
    (folder / "profiles").mkdir(parents=True)
    for name in ("Car7216_0001r.whl", "MBench_UIC60_v3.ban"):
        shutil.copy(ROOT / "examples" / "profiles" / name, folder / "profiles" / name)
    target = folder / EXAMPLE.name
    shutil.copy(EXAMPLE, target)
    return target


def pair_case(wheel="S1002", rail="60E1", inclination="1:40", base=None):
    case = ykq_engine.paper_case().set("contact.profile", pp.WheelRailPair(
        pp.load_ref(wheel, "wheel", base), pp.load_ref(rail, "rail", base)))
    return case.set("contact.profile.rail_inclination", inclination)


@pytest.fixture(scope="module")
def example():
    return ykq_engine.load_case(EXAMPLE)


# --------------------------------------------------------------------------- case files

def test_relative_paths_are_taken_from_the_case_files_folder(tmp_path, monkeypatch):
    path = copy_example(tmp_path / "moved")
    monkeypatch.chdir(ROOT / "src")  # the working folder has no profiles/ folder
    case = ykq_engine.load_case(path)
    p = case.contact.profile
    assert pp.is_pair(p)
    assert (p.wheel.spec, p.rail.spec) == ("profiles/Car7216_0001r.whl", "profiles/MBench_UIC60_v3.ban")
    assert p.wheel.path == str(tmp_path / "moved" / "profiles" / "Car7216_0001r.whl")
    assert p.rail.path == str(tmp_path / "moved" / "profiles" / "MBench_UIC60_v3.ban")
    assert len(p.wheel.points.y_mm) == 645 and len(p.rail.points.y_mm) == 476
    assert case.get("contact.profile.wheel") == "profiles/Car7216_0001r.whl"
    assert case.get("contact.profile.rail_inclination") == "inclined"
    # the same case as the one read in place: only the resolved paths differ
    original = ykq_engine.load_case(EXAMPLE).contact.profile
    assert p.wheel.points.y_mm == original.wheel.points.y_mm and p.rail.points.z_mm == original.rail.points.z_mm


def test_a_missing_file_names_the_path_as_resolved(tmp_path):
    path = copy_example(tmp_path)
    (tmp_path / "profiles" / "Car7216_0001r.whl").unlink()
    with pytest.raises(CaseError) as err:
        ykq_engine.load_case(path)
    assert err.value.problems[0][0] == "contact.profile.wheel"
    assert str(err.value).splitlines()[0] == (
        f"contact.profile.wheel = 'profiles/Car7216_0001r.whl': {tmp_path / 'profiles' / 'Car7216_0001r.whl'}: "
        "no such file")


def test_a_bad_file_names_the_file_the_line_and_the_fault(tmp_path):
    path = copy_example(tmp_path)
    whl = tmp_path / "profiles" / "Car7216_0001r.whl"
    lines = whl.read_text(encoding="latin-1").splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.split() == ["0.0024000", "-19.2776000"])
    lines[k] = "0.0024000    -19.27x76"
    whl.write_text("\n".join(lines) + "\n", encoding="latin-1")
    with pytest.raises(CaseError) as err:
        ykq_engine.load_case(path)
    assert str(err.value).splitlines() == [
        f"contact.profile.wheel = 'profiles/Car7216_0001r.whl': {whl}: line {k + 1}: '-19.27x76' is not a number "
        "(a MiniProf point)"]
    # a wheel file named as the rail: the reader says what it holds
    text = path.read_text().replace('rail = "profiles/MBench_UIC60_v3.ban"', 'rail = "profiles/Car7216_0001r.whl"')
    path.write_text(text)
    with pytest.raises(CaseError) as err:
        ykq_engine.load_case(path)
    keys = [p[0] for p in err.value.problems]
    assert keys == ["contact.profile.wheel", "contact.profile.rail"]
    assert "a .whl file holds a wheel profile, not a rail" in str(err.value).splitlines()[1]


def test_pair_keys_are_checked_all_at_once(tmp_path):
    f = tmp_path / "c.toml"
    f.write_text("[contact.profile]\nwheel = 'S1002'\nname = 'x'\ngauge_mm = 5000\nrail_inclination = '1:2'\n"
                 "flange_bck_mm = 1\n")
    with pytest.raises(CaseError) as err:
        ykq_engine.load_case(f)
    assert str(err.value).splitlines() == [
        "contact.profile.flange_bck_mm: unknown key (did you mean contact.profile.flange_back_mm?)",
        "contact.profile.name: belongs to a table of points; a wheel/rail pair (wheel, rail) takes no name, "
        "lateral_mm or delta_r_mm",
        "contact.profile.rail: a wheel/rail pair needs both wheel and rail: give the rail ('60E1' or a file)"]
    f.write_text("[contact.profile]\nwheel = 'S1002'\nrail = '60E1'\ngauge_mm = 5000\nrail_inclination = '1:2'\n")
    with pytest.raises(CaseError) as err:
        ykq_engine.load_case(f)
    assert str(err.value).splitlines() == [
        "contact.profile.rail_inclination = '1:2': must be '1:n' (5 <= n <= 200, e.g. 1:20, 1:30, 1:40), 'none', "
        "'inclined' or 'auto'",
        "contact.profile.gauge_mm = 5000: must be between 900 and 1700 mm"]
    f.write_text("[contact.profile]\nwheel = 'S1002'\nrail = '60E1'\nflange_back_mm = 1500\ngauge_mm = 1435\n")
    with pytest.raises(CaseError) as err:
        ykq_engine.load_case(f)
    assert str(err.value) == ("contact.profile.flange_back_mm = 1500: must be less than the gauge "
                              "contact.profile.gauge_mm = 1435 mm")
    f.write_text("[contact.profile]\nwheel = 'S1002'\nrail = 7\n")
    with pytest.raises(CaseError) as err:
        ykq_engine.load_case(f)
    assert str(err.value) == "contact.profile.rail = 7: must be a text: a bundled profile's name or a file name"


def test_a_pair_the_geometry_cannot_use_is_named(tmp_path):
    # the flange backs 40 mm further apart: the flanges stand on the rails
    with pytest.raises(CaseError) as err:
        ykq_engine.sweep(pair_case().set("contact.profile.flange_back_mm", 1400.0))
    assert [p[0] for p in err.value.problems] == ["contact.profile"]
    assert str(err.value).startswith("contact.profile = 'S1002 on 60E1': S1002 on 60E1: ")
    # a wheel profile that stops before the measuring plane: the wheel is named
    s = ykq_engine.profiles.files.bundled_profile("S1002")
    short = tmp_path / "short.csv"
    points = "".join(f"{float(y)!r},{float(z)!r}\n" for y, z in zip(s.y_mm, s.z_mm, strict=True) if y <= 60.0)
    short.write_text("y_mm,z_mm\n" + points)
    case = pair_case(str(short), "60E1")
    problems = ykq_engine.validate(case)
    assert [p[:2] for p in problems] == [("contact.profile.wheel", str(short))]
    assert problems[0][2].startswith(f"{short}: the wheel profile (")
    assert "does not reach the measuring plane at 70 mm" in problems[0][2]


def test_saving_keeps_the_relative_paths(tmp_path, example):
    src = copy_example(tmp_path / "a")
    case = ykq_engine.load_case(src)
    same = ykq_engine.save_case(case, tmp_path / "a" / "again.toml")
    text = same.read_text()
    assert 'wheel = "profiles/Car7216_0001r.whl"' in text and 'rail = "profiles/MBench_UIC60_v3.ban"' in text
    assert ykq_engine.load_case(same) == case  # the same specs, the same files: the same case
    (tmp_path / "b" / "deeper").mkdir(parents=True)
    other = ykq_engine.save_case(case, tmp_path / "b" / "deeper" / "moved.toml")
    text = other.read_text()
    assert 'wheel = "../../a/profiles/Car7216_0001r.whl"' in text
    back = ykq_engine.load_case(other)
    assert back.contact.profile.wheel.path == case.contact.profile.wheel.path
    assert back.contact.profile.wheel.points == case.contact.profile.wheel.points
    # the set-up is written with the pair, every key
    for key in ("rail_inclination = \"inclined\"", "gauge_mm = 1435.0", "flange_back_mm = 1360.0",
                "measuring_plane_mm = 70.0", "gauge_height_mm = 14.0", "flange_angle_from_profile = true"):
        assert key in text
    # a bundled pair round-trips by name
    bundled = pair_case()
    p = ykq_engine.save_case(bundled, tmp_path / "bundled.toml")
    assert 'wheel = "S1002"' in p.read_text() and ykq_engine.load_case(p) == bundled


def test_a_table_case_keeps_its_file_layout():
    """S78 and point tables are written as before: no set-up keys unless changed."""
    text = ykq_engine.dumps_case(ykq_engine.paper_case())
    assert '[contact.profile]\nname = "S78"\n\n' in text
    case = ykq_engine.paper_case().set("contact.profile.gauge_mm", 1440.0)
    text = ykq_engine.dumps_case(case)
    assert '[contact.profile]\nname = "S78"\ngauge_mm = 1440.0\n' in text
    assert ykq_engine.loads_case(text) == case


def test_keys_a_pair_leaves_out_are_named(tmp_path):
    f = tmp_path / "short.toml"
    f.write_text("[contact.profile]\nwheel = 'S1002'\nrail = '60E1'\ngauge_mm = 1435\n")
    case, defaulted = ykq_engine.io.casefile.read_case(f)
    assert [k for k in defaulted if k.startswith("contact.profile")] == [
        "contact.profile.rail_inclination", "contact.profile.flange_back_mm", "contact.profile.measuring_plane_mm",
        "contact.profile.gauge_height_mm"]
    _, defaulted = ykq_engine.io.casefile.read_case(PAPER_EXAMPLE)
    assert defaulted == []


def test_case_keys_of_the_pair():
    case = ykq_engine.paper_case()
    assert case.get("contact.profile.wheel") is None and case.get("contact.profile.gauge_mm") == 1435.0
    pair = pair_case()
    assert pair.get("contact.profile.wheel") == "S1002" and pair.get("contact.profile.rail") == "60E1"
    ref = pp.load_ref(str(DATA / "MBench_UIC60_v3.prr"), "rail")
    changed = pair.set("contact.profile.rail", ref)
    assert changed.contact.profile.rail is ref and changed.contact.profile.wheel == pair.contact.profile.wheel
    with pytest.raises(CaseError, match="contact.profile.rail: takes a profiles.pair.ProfileRef of a wheel/rail pair"):
        case.set("contact.profile.rail", ref)  # a table of points has no rail
    for key in ("contact.profile.gauge_mm", "contact.profile.flange_back_mm", "contact.profile.measuring_plane_mm",
                "contact.profile.gauge_height_mm"):
        spec = FIELDS[key]
        assert spec.unit == "mm" and spec.meaning
        # the ranges are those the contact geometry checks
        name = key.rsplit(".", 1)[1]

        def out_of_range(value, name=name):
            return [p for p in wr.ContactSetup(**{name: value}).problems() if p[0].endswith("." + name)
                    and "between" in p[2]]
        assert not out_of_range(spec.minimum) and not out_of_range(spec.maximum)
        assert out_of_range(spec.minimum - 0.01) and out_of_range(spec.maximum + 0.01)
    assert pp.BUNDLED_BY_KIND == {"wheel": ("S1002",), "rail": ("60E1",)}
    for kind, names in pp.BUNDLED_BY_KIND.items():
        assert all(ykq_engine.profiles.files.bundled_profile(n).kind == kind for n in names)


# --------------------------------------------------------------------------- the equilibrium

def test_table4_is_unchanged_with_s78():
    case = ykq_engine.paper_case()
    assert case.contact.profile == ykq_engine.s78() and not pp.is_pair(case.contact.profile)
    d = ykq_engine.derive(case)
    assert (d.flange_contact_mm, d.clearance_mm, d.flange_angle_deg) == (5.0, 35.0, 70.0)
    assert d.flange_angle_source == "limits.flange_angle_deg"
    assert compare_table4(ykq_engine.sweep(case)).ok
    # a set-up edited while the profile is S78 changes nothing
    edited = case.set("contact.profile.gauge_mm", 1450.0).set("contact.profile.rail_inclination", "1:20")
    other = ykq_engine.sweep(edited)
    ref = ykq_engine.sweep(case)
    for a, b in zip(other.cases, ref.cases, strict=True):
        np.testing.assert_array_equal(a.Y1_kN, b.Y1_kN)


def test_the_flange_contact_comes_from_the_geometry(example):
    """y_f replaces c/2: the first 0.01 mm step at which the flange touches (5.15 mm for the
    measured wheel, 6.20 mm for S1002 on 60E1 1:40), the last point of the table, whose value is
    the rigid geometry's there; sigma = 2 y_f + S and p_s = a/2 + R sigma / a (eq. 4)."""
    for case, y_f in ((example, 5.15), (pair_case(), 6.20)):
        g = pp.case_geometry(case)
        assert g.flange_contact_mm == pytest.approx(y_f, abs=1e-9)
        s = wr.summary(g.pair)
        assert (g.flange_contact_mm, g.flange_angle_deg, g.conicity_harmonic, g.conicity_secant) == (
            s.flange_contact_lateral_mm, s.flange_angle_deg, s.conicity_harmonic, s.conicity_secant)
        t = g.delta_r
        assert t.lateral_mm[-1] == g.flange_contact_mm and t.lateral_mm[0] == -50.0
        rigid = wr.solve(g.pair, [y_f])
        assert t.delta_r_mm[-1] == pytest.approx(float(rigid.right.delta_r_mm[0]), abs=1e-6)
        assert bool(rigid.right.flange_contact[0]) and not bool(wr.solve(g.pair, [y_f - 0.01]).right.flange_contact[0])
        # the table ends on the wheel's resting point: no jump into its last point
        assert abs(t.delta_r_mm[-1] - t.delta_r_mm[-2]) < 0.5
        d = ykq_engine.derive(case)
        assert d.flange_contact_mm == y_f
        assert d.clearance_mm == pytest.approx(2 * y_f + 25.0, abs=1e-12)
        assert d.p_secant_m == pytest.approx(4.5 + 150.0 * (2 * y_f + 25.0) / 1000.0 / 9.0, rel=1e-12)
        res = ykq_engine.sweep(case)
        sec = res.cases[0].position == "secant"
        assert sec.any()
        np.testing.assert_allclose(res.cases[0].y_c1_mm[sec], y_f, atol=1e-12)
        np.testing.assert_allclose(res.cases[0].y_c2_mm[sec], -(y_f + 25.0), atol=1e-12)
    g = pp.case_geometry(example)
    # the measured wheel: two-point contact at the onset, tread 0.339 mm, its flange point 11.47 mm
    assert g.delta_r.delta_r_mm[-1] == pytest.approx(0.339, abs=5e-4)
    assert g.flange_point_delta_r_mm == pytest.approx(11.467, abs=5e-3)


def test_the_equilibrium_reads_the_pairs_table(example):
    """The sweep of a pair case is the sweep of the same case with the pair's table as points
    (and c/2 = y_f): the pair enters through its table and y_f only."""
    g = pp.case_geometry(example)
    as_points = replace(example, contact=replace(example.contact, profile=replace(g.delta_r, name="table")),
                        track=replace(example.track, base_clearance_mm=2 * g.flange_contact_mm))
    a, b = ykq_engine.sweep(example), ykq_engine.sweep(as_points)
    for ca, cb in zip(a.cases, b.cases, strict=True):
        np.testing.assert_array_equal(ca.Y1_kN, cb.Y1_kN)
        np.testing.assert_array_equal(ca.position, cb.position)
    assert all(c.admissible.all() for c in a.cases)
    # the consistent variant: Q0 = 13.2 t g / 4, dQ over 4e (0.624 kN with the paper's masses and
    # eq. (25) as printed); the cases' offsets are the couples over the pitch, M_TLC / a (secant)
    assert round(float(a.cases[0].Y1_kN[0]), 3) == 0.753
    for c, m in zip(a.cases[1:], (0.5284 * 80.0, 0.6039 * 140.0, 0.6341 * 200.0), strict=True):
        assert float(c.Y1_kN[0] - a.cases[0].Y1_kN[0]) == pytest.approx(m / 9.0, abs=1e-9)


def test_miniprof_and_simpack_copies_of_the_rail_give_the_same_results():
    ban = pair_case("S1002", str(DATA / "MBench_UIC60_v3.ban"), "inclined")
    prr = pair_case("S1002", str(DATA / "MBench_UIC60_v3.prr"), "inclined")
    ga, gb = pp.case_geometry(ban), pp.case_geometry(prr)
    assert ga.delta_r.lateral_mm == gb.delta_r.lateral_mm
    np.testing.assert_allclose(ga.delta_r.delta_r_mm, gb.delta_r.delta_r_mm, rtol=0, atol=0.01)
    assert np.max(np.abs(np.subtract(ga.delta_r.delta_r_mm, gb.delta_r.delta_r_mm))) < 1e-9
    assert ga.flange_contact_mm == gb.flange_contact_mm == pytest.approx(6.19)
    assert ga.flange_angle_deg == pytest.approx(gb.flange_angle_deg, abs=1e-9)
    for name in ("rolling_radius_right_mm", "contact_angle_right_deg"):
        np.testing.assert_allclose(wr.table(ga.contact)[name], wr.table(gb.contact)[name], rtol=0, atol=0.01,
                                   equal_nan=True)
    for ca, cb in zip(ykq_engine.sweep(ban).cases, ykq_engine.sweep(prr).cases, strict=True):
        np.testing.assert_allclose(ca.Y1_kN, cb.Y1_kN, rtol=0, atol=1e-9)


def test_the_table_is_cached_per_profiles_and_set_up(example):
    pp.geometry.cache_clear()
    a = pp.case_geometry(example)
    assert pp.case_geometry(example.set("speed.step_kmh", 0.5).set("track.radius_m", 200.0)) is a
    ykq_engine.sweep(example.set("speed.step_kmh", 1.0))
    assert pp.geometry.cache_info().misses == 1
    b = pp.case_geometry(example.set("contact.profile.gauge_mm", 1437.0))
    assert b is not a and pp.geometry.cache_info().misses == 2
    c = pp.case_geometry(example.set("wagon.wheel_radius_m", 0.45))  # r0 enters the set-up
    assert c.pair.setup.nominal_radius_mm == 450.0 and pp.geometry.cache_info().misses == 3


# --------------------------------------------------------------------------- Nadal

def test_a_pair_cases_nadal_limit_uses_the_profiles_flange_angle(example):
    """Car7216 on UIC60: flange angle 73.00 deg; Nadal (tan 73 - 0.36)/(1 + 0.36 tan 73) = 1.337."""
    g = pp.case_geometry(example)
    assert g.flange_angle_deg == pytest.approx(73.00, abs=0.005)
    v = ykq_engine.assess(ykq_engine.sweep(example))
    t = math.tan(math.radians(g.flange_angle_deg))
    assert v.nadal == pytest.approx((t - 0.36) / (1 + 0.36 * t), rel=1e-12)
    assert v.nadal == pytest.approx(1.3368, abs=5e-4)
    assert all(c.checks[0].limit == v.nadal for c in v.cases)
    d = ykq_engine.derive(example)
    assert d.flange_angle_source == ("the wheel/rail pair Car7216_0001r on MBench_UIC60: the largest contact "
                                     "angle on the flange")
    text = assessment.verdict_text(v, example, d)
    assert ("limits: Nadal 1.337 (flange angle 73.00 deg: the wheel/rail pair Car7216_0001r on MBench_UIC60: "
            "the largest contact angle on the flange; flange friction 0.36)") in text
    # the switch off: limits.flange_angle_deg, and the verdict says so
    off = example.set("limits.flange_angle_from_profile", False)
    v = ykq_engine.assess(ykq_engine.sweep(off))
    assert v.nadal == pytest.approx(limits.nadal_limit(70.0, 0.36), rel=1e-15)
    assert ykq_engine.derive(off).flange_angle_source.startswith(
        "limits.flange_angle_deg (given; the wheel/rail pair's flange angle 73.00 deg is not used")


def test_an_angle_given_with_a_pair_is_taken(tmp_path, example):
    # an edit of the angle (the GUI's spin box, Case.set) turns the pair's angle off ...
    given = example.set("limits.flange_angle_deg", 60.0)
    assert given.limits.flange_angle_from_profile is False
    assert ykq_engine.derive(given).flange_angle_deg == 60.0
    assert ykq_engine.paper_case().set("limits.flange_angle_deg", 60.0).limits.flange_angle_from_profile is True
    # ... and so does a file that gives the angle but not the switch
    path = copy_example(tmp_path)
    path.write_text(path.read_text().replace("flange_angle_from_profile = true\n", "").replace(
        "flange_angle_deg = 70.0", "flange_angle_deg = 65.0"))
    case = ykq_engine.load_case(path)
    assert case.limits.flange_angle_from_profile is False and ykq_engine.derive(case).flange_angle_deg == 65.0
    # a file with neither takes the pair's
    path.write_text(path.read_text().replace("flange_angle_deg = 65.0\n", ""))
    assert ykq_engine.derive(ykq_engine.load_case(path)).flange_angle_deg == pytest.approx(73.0, abs=0.005)


def test_nadal_cross_check_takes_the_angle_in_use():
    """Nadal's limit must stay positive: mu < tan(gamma); with a pair the pair's angle counts."""
    case = pair_case().set("limits.flange_friction", 0.95)  # tan(70.15) = 2.77 > 0.95
    assert ykq_engine.validate(case) == []
    case = case.set("limits.flange_angle_deg", 40.0)  # now the given 40 deg: tan = 0.839 < 0.95
    assert ykq_engine.validate(case) == [("limits.flange_friction", 0.95, "must be below tan(flange angle) = 0.839: "
                                          "Nadal's limit would not be positive")]


# --------------------------------------------------------------------------- the workbook

def test_the_inputs_sheet_lists_the_pair(tmp_path, example):
    from ykq_engine.io.workbook import write_workbook
    result = ykq_engine.sweep(example)
    path = write_workbook(result, tmp_path / "pair.xlsx", case_file=EXAMPLE)
    ws = openpyxl.load_workbook(path)["Inputs"]
    values = list(ws.iter_rows(values_only=True))
    rows = {}
    for r in values:
        if r[0] is not None and r[0] not in rows:
            rows[r[0]] = r[1:]
    g = pp.case_geometry(example)
    assert rows["contact.profile.wheel"][0] == "profiles/Car7216_0001r.whl"
    assert rows["contact.profile.rail"][0] == "profiles/MBench_UIC60_v3.ban"
    assert rows["contact.profile.rail_inclination"][0] == "inclined"
    assert rows["contact.profile.name"][0] == "Car7216_0001r on MBench_UIC60"
    assert rows["contact.profile.points"][0] == len(g.delta_r.lateral_mm) == 553
    assert rows["wheel profile"][0] == "Car7216_0001r"
    assert rows["wheel file"][0] == str(ROOT / "examples" / "profiles" / "Car7216_0001r.whl")
    assert rows["rail file"][0] == str(ROOT / "examples" / "profiles" / "MBench_UIC60_v3.ban")
    assert rows["y_f"][:2] == (g.flange_contact_mm, "mm")
    assert rows["flange angle"][:2] == (g.flange_angle_deg, "deg")
    assert "used by Nadal's limit" in rows["flange angle"][2]
    assert rows["conicity (harmonic)"][0] == g.conicity_harmonic
    assert rows["conicity (secant)"][0] == g.conicity_secant
    assert rows["r_ref"][0] == g.reference_radius_mm
    assert rows["dr(y_f)"][0] == g.delta_r.delta_r_mm[-1]
    assert rows["gamma_N"][0] == g.flange_angle_deg  # Derived values: the angle Nadal takes
    # the contact table, on a sheet of its own: TABLE_COLUMNS in order, headed by symbol and
    # unit, every 0.5 mm over -15..15, the engine's numbers
    book = openpyxl.load_workbook(path)
    assert book.sheetnames == ["Results", "Verdict", "Assessment", "Inputs", "Contact", "Charts"]
    contact = list(book["Contact"].iter_rows(values_only=True))
    head = next(i for i, r in enumerate(contact) if r[0] == "y [mm]")
    assert contact[head][:len(wr.TABLE_COLUMNS)] == ("y [mm]", "roll [mrad]", "r_R [mm]", "r_L [mm]", "dr_R [mm]",
                                                     "dr_L [mm]", "gamma_R [deg]", "gamma_L [deg]", "2pt_R", "2pt_L",
                                                     "fl_R", "fl_L")
    assert book["Contact"].print_title_rows == f"${head + 1}:${head + 1}"
    table = contact[head + 1:head + 62]
    assert [r[0] for r in table] == [round(-15.0 + 0.5 * k, 10) for k in range(61)]
    cols = wr.table(g.contact)
    k = int(np.nonzero(cols["lateral_mm"] == 5.0)[0][0])
    row5 = next(r for r in table if r[0] == 5.0)
    assert row5[4] == cols["delta_r_right_mm"][k] and row5[6] == cols["contact_angle_right_deg"][k]
    assert next(r for r in table if r[0] == 15.0)[4] == "n/a"  # riding on its flange: no number
    assert not any(r[0] == "lateral_mm" or r[0] == "y [mm]" for r in values)  # not on Inputs
    # the table the equilibrium reads, listed every 0.5 mm over -(y_f + S) - 0.5 .. y_f: bounded
    start = next(i for i, r in enumerate(values) if str(r[0]).startswith("Profile points"))
    end = next(i for i, r in enumerate(values) if str(r[0]).startswith("Buffer characteristic points"))
    listed = [r for r in values[start + 2:end] if isinstance(r[0], (int, float))]
    assert len(listed) == 73 and listed[-1][1] == g.flange_contact_mm and listed[0][1] == -30.5
    assert listed[-1][2] == g.delta_r.delta_r_mm[-1]
    assert len(values) < 400


def test_the_example_case_runs(example):
    res = ykq_engine.sweep(example)
    assert all(c.admissible.all() for c in res.cases)
    assert res.derived.flange_contact_mm == 5.15 and res.derived.clearance_mm == pytest.approx(35.3)
    readme = (ROOT / "examples" / "profiles" / "README.md").read_text()
    assert "github.com/eve70a/CONTACT" in readme and "Apache License 2.0" in readme
    licence = (ROOT / "examples" / "profiles" / "LICENSE-CONTACT.md").read_text()
    assert licence == (DATA / "LICENSE-CONTACT.md").read_text()
    for name in ("Car7216_0001r.whl", "MBench_UIC60_v3.ban"):
        assert (ROOT / "examples" / "profiles" / name).read_bytes() == (DATA / name).read_bytes()


def test_derive_of_a_table_case_needs_no_geometry():
    assert derived.flange_contact_mm(ykq_engine.paper_case().set("track.base_clearance_mm", 12.0)) == 6.0


from hypothesis import given, settings, strategies as st  # noqa: E402

_PAIR_VALUES = (st.none() | st.booleans() | st.integers() | st.floats(allow_nan=True) | st.text(max_size=6)
                | st.sampled_from(["S1002", "60E1", "UIC60", str(DATA / "MBench_UIC60_v3.ban"),
                                   str(DATA / "Car7216_0001r.whl"), "1:40", "inclined", "", "."])
                | st.lists(st.floats(allow_nan=True), max_size=3))
_PAIR_KEYS = ["wheel", "rail", "name", "lateral_mm", "delta_r_mm", "rail_inclination", "gauge_mm",
              "flange_back_mm", "measuring_plane_mm", "gauge_height_mm", "colour"]


@settings(max_examples=60, deadline=None)
@given(profile=st.dictionaries(st.sampled_from(_PAIR_KEYS), _PAIR_VALUES, max_size=6))
def test_any_profile_table_gives_a_case_or_a_case_error(profile):
    """Whatever [contact.profile] holds: a valid case or CaseError lines naming their keys."""
    try:
        case = ykq_engine.case_from_dict({"contact": {"profile": profile}})
    except CaseError as exc:
        assert exc.problems and all(isinstance(p[0], str) and p[0].startswith(("contact", "limits"))
                                    for p in exc.problems)
    else:
        assert ykq_engine.validate(case) == []
