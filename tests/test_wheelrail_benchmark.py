"""The Manchester Contact Benchmark pair S1002 / UIC60 1:40 (gauge 1435 mm, flange back 1360 mm,
r0 = 460 mm) against CONTACT's results, the MiniProf and SIMPACK copies of its rail, the bundled
standard profiles, and a measured wheel. Profile files and reference numbers are from the
CONTACT package (github.com/eve70a/CONTACT, Apache License 2.0, tests/data/profiles/README.md).
docs/contact-geometry.md, "Validation", discusses every tolerance."""

import csv

import numpy as np
import pytest

from ykq_engine.profiles import contact_geometry as wr, files as pf

D = pf.Path(__file__).parent / "data" / "profiles"
MBENCH = wr.ContactSetup(gauge_mm=1435.0, flange_back_mm=1360.0, nominal_radius_mm=460.0,
                         measuring_plane_mm=70.0, rail_inclination="inclined")


def _rows(name):
    with open(D / name, encoding="utf-8") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


@pytest.fixture(scope="module")
def mbench():
    return wr.prepare(pf.read_profile(D / "MBench_S1002_v3.prw"), pf.read_profile(D / "MBench_UIC60_v3.prr"), MBENCH)


@pytest.fixture(scope="module")
def reference(mbench):
    """CONTACT's contact points converted to our conventions, with ours at the same y."""
    rows = _rows("contact_mbench_reference.csv")
    ys = sorted({float(r["y_ws_mm"]) for r in rows})
    res = wr.solve(mbench, np.array(ys))
    # the rail file's coordinates: our gauge point lies at y = -43.031 in them
    gauge = pf.read_profile(D / "MBench_UIC60_v3.prr").y[0] - mbench.rail_outline_y_mm[0]
    out = []
    for r in rows:
        i = ys.index(float(r["y_ws_mm"]))
        sgn = 1.0 if r["side"] == "right" else -1.0  # CONTACT mirrors the left side
        ours = getattr(res, r["side"])
        out.append({
            "y": ys[i], "side": r["side"],
            "d_wheel": ours.wheel_y_mm[i] - (70.0 + sgn * float(r["ycp_w_mm"])),
            "d_rail": ours.rail_y_mm[i] - (sgn * float(r["ycp_r_mm"]) - gauge),
            "d_radius": ours.rolling_radius_mm[i] - (460.0 + float(r["zcp_w_mm"])),
            "d_gamma": ours.contact_angle_deg[i] - np.degrees(-sgn * float(r["deltcp_rad"])),
            "gamma": ours.contact_angle_deg[i], "two_point": bool(ours.two_point[i]),
            "second_gap": ours.second_gap_mm[i],
        })
    return out


# Rows where the rigid contact point is not a well-defined comparison: within 0.5 mm of the
# centred position, a two-point contact 0.008 mm apart in height, where the contact moves 3 mm
# per mm of displacement, and the right wheel at 5.0 mm, where a second contact lies 0.03 mm
# above the first (the elastic reference spreads one patch over both and reports a point
# between them).
ILL_CONDITIONED = {(0.0, "right"), (0.0, "left"), (0.5, "right"), (0.5, "left"), (5.0, "right")}


def test_contact_points_agree_with_contact(reference):
    """Tread (gamma < 10 deg): the reference is the centre of an elastic patch under 10 kN,
    whose 0.02 mm approach puts its rolling radius 0.01-0.05 mm below ours, and in this near-conformal
    contact a 0.01 mm change of the gap moves the point by tenths of a mm; the yaw of case A-2.2
    (up to 16 mrad) shifts the flange contact ahead of the axle, which tilts it by up to 1 deg."""
    tread = [r for r in reference if (r["y"], r["side"]) not in ILL_CONDITIONED and r["gamma"] < 10]
    flange = [r for r in reference if (r["y"], r["side"]) not in ILL_CONDITIONED and r["gamma"] >= 10]
    assert len(tread) == 20 and len(flange) == 3
    for r in tread:
        assert abs(r["d_wheel"]) < 0.4 and abs(r["d_rail"]) < 0.4, r
        assert 0.0 < r["d_radius"] < 0.05, r
        assert abs(r["d_gamma"]) < 0.15, r
    for r in flange:
        assert abs(r["d_wheel"]) < 0.25 and abs(r["d_rail"]) < 0.25, r
        assert 0.0 < r["d_radius"] < 0.15, r
        assert abs(r["d_gamma"]) < 1.2, r


def test_the_centred_position_is_a_two_point_contact(reference):
    """Centred, S1002 on UIC60 1:40 touches in two places 0.01 mm apart in height: the rigid
    contact point jumps from 3.3 mm outside to 8.5 mm inside the measuring circle as soon as the
    wheelset moves (CONTACT's elastic patch covers both and reports 1.9 mm)."""
    centred = [r for r in reference if r["y"] == 0.0]
    assert all(r["two_point"] and r["second_gap"] < 0.01 for r in centred)
    assert abs(next(r for r in reference if (r["y"], r["side"]) == (0.5, "right"))["d_wheel"]) > 2.0


def test_roll_agrees_with_the_benchmark(mbench):
    """The benchmark prescribes the roll of case A-2.2 (with yaw); ours at zero yaw is within
    8 % on the tread and 3 % in flange contact."""
    rows = _rows("mbench_roll_reference.csv")
    y = np.array([float(r["y_ws_mm"]) for r in rows])
    ref = -np.array([float(r["roll_ws_rad"]) for r in rows])  # CONTACT: negative lifts the right wheel
    res = wr.solve(mbench, y)
    rel = (res.roll_rad[1:] - ref[1:]) / ref[1:]
    assert np.all(np.abs(rel[y[1:] <= 6.0]) < 0.08)
    assert np.all(np.abs(rel[y[1:] >= 6.5]) < 0.03)
    assert res.roll_rad[0] == 0.0


def test_miniprof_and_simpack_rails_give_the_same_delta_r(mbench):
    ban = wr.prepare(pf.read_profile(D / "MBench_S1002_v3.prw"), pf.read_profile(D / "MBench_UIC60_v3.ban"), MBENCH)
    y = np.linspace(-15.0, 15.0, 601)
    a, b = wr.solve(mbench, y), wr.solve(ban, y)
    assert a.valid.all() and b.valid.all()
    for side in ("right", "left"):
        assert np.max(np.abs(getattr(a, side).delta_r_mm - getattr(b, side).delta_r_mm)) < 0.01


def test_flange_of_s1002(mbench):
    """S1002's flank (section E) is the 70 deg line; in flange contact the wheelset has rolled
    by up to 4 mrad, which tilts the flange contact to 70.2 deg in the track frame. The flange
    touches between 6.0 and 6.5 mm (CONTACT: tread at 6.0, flange at 6.5)."""
    res = wr.solve(mbench, np.linspace(0.0, 15.0, 1501))
    assert wr.flank_angle_deg(mbench) == pytest.approx(70.0, abs=0.01)
    assert 70.0 < wr.flange_angle_deg(res) < 70.3
    assert 6.0 < wr.flange_contact_lateral_mm(res) < 6.5
    # below the flange contact, no flange; above, the flange carries it
    y, fc = res.lateral_mm, res.right.flange_contact
    assert not fc[y < 6.0].any() and fc[y >= 6.5].all()


def test_bundled_standard_profiles_agree_with_the_benchmark_files(mbench):
    """S1002 and 60E1 1:40 defined from the standards against the benchmark's files: the rails
    differ by up to 0.04 mm, which moves the near-conformal tread contacts by up to 0.06 mm in
    rolling radius; the flange angle and the conicity agree."""
    ours = wr.prepare(pf.bundled_profile("S1002"), pf.bundled_profile("60E1"),
                      wr.ContactSetup(rail_inclination="1:40"))
    y = np.linspace(-10.0, 10.0, 201)
    a, b = wr.solve(mbench, y), wr.solve(ours, y)
    # away from the displacements where the contact jumps (to the gauge side of the crown near
    # 0.2 mm, to the flange root near 4.8 mm, to the flank near 6.2 mm), which the two rails
    # reach a few 0.1 mm apart: rows where both touch at the same place of the wheel
    same = np.abs(a.right.wheel_y_mm - b.right.wheel_y_mm) < 1.0
    assert same.mean() > 0.95
    diff = np.abs(a.right.delta_r_mm - b.right.delta_r_mm)
    tread = same & (a.right.contact_angle_deg < 10.0)
    assert np.max(diff[tread]) < 0.1
    # on the flange a rail deviation dn normal to the surface lifts the wheel by dn / cos(gamma),
    # 0.04 mm / cos(70 deg) = 0.12 mm, and the roll passes some of it on
    assert np.max(diff[same & ~tread]) < 0.25
    assert wr.equivalent_conicity(ours) == pytest.approx(wr.equivalent_conicity(mbench), abs=0.01)
    full_a, full_b = wr.solve(mbench, np.linspace(0, 15, 301)), wr.solve(ours, np.linspace(0, 15, 301))
    assert wr.flange_angle_deg(full_b) == pytest.approx(wr.flange_angle_deg(full_a), abs=0.1)


def test_measured_wheel_on_uic60():
    """Car7216_0001r.whl (measured, worn) on the benchmark rail: contact everywhere in +-10 mm,
    a single-wheel table over the paper's range, a flange angle the flank can offer."""
    pair = wr.prepare(pf.read_profile(D / "Car7216_0001r.whl"), pf.read_profile(D / "MBench_UIC60_v3.prr"), MBENCH)
    res = wr.solve(pair, np.linspace(-10.0, 10.0, 401))
    assert res.valid.all()
    angle = wr.flange_angle_deg(res)
    assert 60.0 < angle <= wr.flank_angle_deg(pair) + 0.5
    prof = wr.delta_r_profile(pair)
    assert prof.problems() == [] and prof.lateral_mm[0] == -35.0
    # the table stops where the wheel rides on its flange (beyond the flank, below 30 deg)
    assert 10.0 < prof.lateral_mm[-1] < 15.0
    beyond = wr.solve(pair, [prof.lateral_mm[-1] + 0.1])
    assert beyond.derailed[0] and np.isnan(beyond.right.rolling_radius_mm[0])
    assert float(prof.delta_r_at_mm(0.0)) == pytest.approx(0.0, abs=1e-9)


def test_summary_and_table(mbench):
    """The numbers the case, the CLI and the GUI take from a pair, in one call."""
    s = wr.summary(mbench)
    res = wr.solve(mbench, np.linspace(0.0, 15.0, 1501))
    assert s.flange_angle_deg == pytest.approx(wr.flange_angle_deg(res), abs=0.05)
    assert s.flange_contact_lateral_mm == pytest.approx(wr.flange_contact_lateral_mm(res), abs=0.011)
    assert s.conicity_harmonic == pytest.approx(wr.equivalent_conicity(mbench), abs=1e-9)
    assert s.delta_r.problems() == [] and s.reference_radius_mm == mbench.reference_radius_mm
    t = wr.table(wr.solve(mbench, [-2.0, 0.0, 7.0]))
    assert list(t) == [name for name, _ in wr.TABLE_COLUMNS]
    assert t["flange_contact_right"].tolist() == [0.0, 0.0, 1.0]
    assert t["delta_r_right_mm"][1] == pytest.approx(0.0, abs=1e-9)
    assert t["roll_mrad"][2] == pytest.approx(1e3 * wr.solve(mbench, [7.0]).roll_rad[0], abs=1e-6)
