"""Rails placed right (ykq_engine.profiles.contact_geometry): the gauge point walked along the profile as
EN 13848-1 defines it, rails that are already inclined, and warnings where a pair's geometry
is implausible. Synthetic rails with hand-checkable numbers, and the real files of
tests/data/profiles (from the CONTACT package, github.com/eve70a/CONTACT, Apache License 2.0;
attribution in tests/data/profiles/README.md)."""

import math

import numpy as np
import pytest

from ykq_engine.profiles import contact_geometry as wr, files as pf
from ykq_engine.profiles.files import ProfilePoints

D = pf.Path(__file__).parent / "data" / "profiles"
S1002 = pf.bundled_profile("S1002")

#: a rail crown (a parabola of radius 300 mm at the top) from y = -25 to 25 mm every mm
CROWN = [(float(y), -y * y / 600.0) for y in range(-25, 26)]


def _rail(gauge_side, name="undercut rail"):
    """A rail whose points run from the gauge side's bottom (``gauge_side``, listed from the
    bottom up), over the crown, down a straight field side."""
    field = [(30.0, -1.2), (35.0, -3.0), (36.25, -6.0), (36.25, -30.0)]
    pts = list(gauge_side) + CROWN + field
    return ProfilePoints(name, "rail", tuple(p[0] for p in pts), tuple(p[1] for p in pts))


#: a gauge face that recedes below the head: the head overhangs to y = -36.25 mm between 6 and
#: 9 mm below the top (0, 0); the face runs back to y = -33 mm at 20 mm below the top
UNDERCUT = [(-33.0, -30.0), (-33.0, -20.0), (-36.25, -9.0), (-36.25, -6.0), (-35.0, -3.0), (-30.0, -1.2)]


# --------------------------------------------------------------------------- the gauge point

def test_an_undercut_gauge_face_has_its_gauge_point_at_the_overhang():
    """EN 13848-1: the innermost point within 14 mm below the top, walking along the profile:
    the overhang at y = -36.25 mm (6-9 mm below the top), not the face 14 mm down (the walk
    reaches -14 mm on the segment (-36.25, -9) - (-33, -20), at y = -33 - 3.25 * 6/11). Taken
    on the points sorted by y, the last point below the gauge height before the top was
    (-33, -20) and the crossing towards (-30, -1.2) at y = -33 + 3 * 6/18.8 = -32.04 mm: 4.2 mm
    inside."""
    pair = wr.prepare(S1002, _rail(UNDERCUT), wr.ContactSetup(rail_inclination="none"))
    assert pair.rail_top_y_mm == pytest.approx(36.25, abs=1e-9)  # the top (0, 0) from the gauge point
    assert pair.gauge_point_y_mm == pytest.approx(-36.25, abs=1e-9)
    # the outline is referenced to it: its innermost point within the gauge height is y = 0
    top = pair.rail_outline_z_mm >= -14.0
    assert pair.rail_outline_y_mm[top].min() == pytest.approx(0.0, abs=1e-9)


def test_a_lip_below_the_gauge_height_does_not_count():
    """The face narrows to y = -34 mm at 12 mm and a lip reaches y = -37 mm at 20 mm below the
    top: the gauge is measured within 0..14 mm, so the corner at y = -35 mm (3 mm down) is the
    innermost point; the walk's end at -14 mm (y = -34 - 3 * 2/8 = -34.75) lies outside it."""
    face = [(-34.0, -30.0), (-37.0, -20.0), (-34.0, -12.0), (-35.0, -3.0), (-30.0, -1.2)]
    pair = wr.prepare(S1002, _rail(face), wr.ContactSetup(rail_inclination="none"))
    assert pair.gauge_point_y_mm == pytest.approx(-35.0, abs=1e-9)


def test_a_straight_gauge_face_has_its_gauge_point_14_mm_down():
    """A face running straight down from the corner: the innermost point is where the walk
    reaches 14 mm below the top, on the segment (-35, -3) - (-36, -30): y = -35 - 11/27."""
    face = [(-36.0, -30.0), (-35.0, -3.0), (-30.0, -1.2)]
    pair = wr.prepare(S1002, _rail(face), wr.ContactSetup(rail_inclination="none"))
    assert pair.gauge_point_y_mm == pytest.approx(-35.0 - 11.0 / 27.0, abs=1e-9)


def test_the_gauge_point_of_an_inclined_undercut_rail():
    """Inclined 1:40 (rotated by atan(1/40)), the overhang's upper corner (-36.25, -6) is the
    innermost point: y' = (-36.25 * 40 + 6) / sqrt(1601) (its lower corner, 9 mm down, moves
    3/sqrt(1601) further out)."""
    pair = wr.prepare(S1002, _rail(UNDERCUT), wr.ContactSetup(rail_inclination="1:40"))
    assert pair.gauge_point_y_mm == pytest.approx((-36.25 * 40.0 + 6.0) / math.sqrt(1601.0), abs=1e-9)


def test_a_rail_listed_from_the_field_side_has_the_same_gauge_point():
    """The walk goes towards the gauge side whichever way the points run."""
    r = _rail(UNDERCUT)
    backwards = ProfilePoints(r.name, "rail", r.y_mm[::-1], r.z_mm[::-1])
    setup = wr.ContactSetup(rail_inclination="none")
    assert wr.prepare(S1002, backwards, setup).gauge_point_y_mm == pytest.approx(-36.25, abs=1e-9)


def test_a_rail_reaching_the_gauge_height_only_on_the_field_side_is_refused():
    face = [(-30.0, -8.0), (-30.0, -1.2)]  # the gauge side ends 8 mm below the top
    with pytest.raises(ValueError, match="does not reach 14 mm below its top on the gauge side"):
        wr.prepare(S1002, _rail(face), wr.ContactSetup(rail_inclination="none"))


@pytest.mark.parametrize("name, inclination, gauge_y_mm", [
    # the numbers the rule of the points sorted by y gave: these gauge faces run straight down,
    # so walking along the profile gives them bit for bit
    ("MBench_UIC60_v3.prr", "inclined", -43.031450673398275),
    ("MBench_UIC60_v3.ban", "inclined", -43.031450673398275),
    ("avg_HR.BAN", "1:40", -44.34124965339253),
    ("avg_HR.BAN", "none", -44.8748),
    ("60E1", "1:40", -35.533642217464134),
])
def test_the_real_rails_keep_their_gauge_points(name, inclination, gauge_y_mm):
    rail = pf.bundled_profile(name) if name == "60E1" else pf.read_profile(D / name)
    pair = wr.prepare(S1002, rail, wr.ContactSetup(rail_inclination=inclination))
    assert pair.gauge_point_y_mm == gauge_y_mm


# --------------------------------------------------------------------------- rails already inclined

def _box_head(alpha_rad=0.0):
    """A symmetric head with vertical sides 36 mm from its axis (the crown of CROWN between
    corners at +-36 mm, 6 mm down), 40 mm deep, rotated by alpha (its top towards -y)."""
    pts = [(-36.0, -40.0), (-36.0, -6.0), (-30.0, -1.5)] + CROWN + [(30.0, -1.5), (36.0, -6.0), (36.0, -40.0)]
    y = np.array([p[0] for p in pts])
    z = np.array([p[1] for p in pts])
    c, s = math.cos(alpha_rad), math.sin(alpha_rad)
    return ProfilePoints("box head", "rail", tuple(y * c - z * s), tuple(y * s + z * c))


def test_the_tilt_of_a_head_with_parallel_sides_is_its_rotation():
    """Horizontal chords across two parallel sides have their midpoints on the axis: the tilt
    measured is the rotation itself."""
    alpha = math.atan(1.0 / 40.0)
    assert wr.rail_head_tilt_deg(_box_head(alpha)) == pytest.approx(math.degrees(alpha), abs=1e-9)
    assert wr.rail_head_tilt_deg(_box_head(-alpha)) == pytest.approx(-math.degrees(alpha), abs=1e-9)
    assert wr.rail_head_tilt_deg(_box_head()) == pytest.approx(0.0, abs=1e-12)


def test_the_tilt_of_the_60e1_head_inclined_1_40():
    """On the 1:20 side faces the midpoint line's slope is atan(1/40) (1 + 1/400) to first order
    (profiles.contact_geometry.rail_head_tilt_deg): 1.4357 deg; the benchmark's rail, inclined 1:40 in its file,
    reads the same."""
    expected = math.degrees(math.atan(1.0 / 40.0)) * (1.0 + 1.0 / 400.0)
    r = pf.bundled_profile("60E1")
    a = math.atan(1.0 / 40.0)
    inclined = ProfilePoints("60E1 1:40", "rail", tuple(r.y * math.cos(a) - r.z * math.sin(a)),
                             tuple(r.y * math.sin(a) + r.z * math.cos(a)))
    assert wr.rail_head_tilt_deg(inclined) == pytest.approx(expected, abs=2e-4)
    assert wr.rail_head_tilt_deg(pf.read_profile(D / "MBench_UIC60_v3.prr")) == pytest.approx(expected, abs=2e-4)
    assert wr.rail_head_tilt_deg(r) == pytest.approx(0.0, abs=1e-9)
    # avg_HR.BAN was measured on its gauge side and top only: no tilt to be had
    assert wr.rail_head_tilt_deg(pf.read_profile(D / "avg_HR.BAN")) is None


def test_the_benchmark_rail_says_it_is_inclined_and_is_used_as_such():
    """MBench_UIC60_v3.prr: 'already canted' in its comment, head tilted 1.44 deg. By default
    ('auto') it is taken as it is: the benchmark's numbers (conicity 0.185, r_ref 459.906 mm,
    gamma 1.37 deg centred); inclined 1:40 once more it gave conicity 0.009 and gamma 0.49 deg."""
    w = pf.read_profile(D / "MBench_S1002_v3.prw")
    rail = pf.read_profile(D / "MBench_UIC60_v3.prr")
    assert "already canted" in rail.inclination_statement
    pair = wr.prepare(w, rail)
    assert wr.ContactSetup().rail_inclination == "auto"
    assert pair.rail_inclination_rad == 0.0
    assert wr.equivalent_conicity(pair, 3.0) == pytest.approx(0.1853, abs=1e-4)
    assert pair.reference_radius_mm == pytest.approx(459.906, abs=1e-3)
    assert wr.solve(pair, [0.0]).right.contact_angle_deg[0] == pytest.approx(1.366, abs=1e-3)
    assert any("already inclined" in n and "already canted" in n and "1.44 deg" in n and "taken as it is" in n
               for n in pair.notes)
    assert pair.setup_warnings == ()
    # bit for bit the pair of the explicit 'inclined'
    explicit = wr.prepare(w, rail, wr.ContactSetup(rail_inclination="inclined"))
    assert np.array_equal(pair.rail_z_mm, explicit.rail_z_mm)
    assert pair.reference_radius_mm == explicit.reference_radius_mm


def test_an_explicit_inclination_still_wins_with_a_warning():
    w = pf.read_profile(D / "MBench_S1002_v3.prw")
    pair = wr.prepare(w, pf.read_profile(D / "MBench_UIC60_v3.prr"), wr.ContactSetup(rail_inclination="1:40"))
    assert pair.rail_inclination_rad == math.atan(1.0 / 40.0)
    assert wr.equivalent_conicity(pair, 3.0) == pytest.approx(0.0092, abs=1e-4)
    assert wr.solve(pair, [0.0]).right.contact_angle_deg[0] == pytest.approx(0.492, abs=1e-3)
    assert len(pair.setup_warnings) == 1
    assert "inclined 1:40 once more as set: its head leans 2.87 deg" in pair.setup_warnings[0]


def test_a_tilted_head_whose_file_says_nothing_is_inclined_with_a_warning():
    """The MiniProf copy of the benchmark rail does not say it is inclined: 'auto' inclines it
    1:40 and warns that its head is tilted already."""
    rail = pf.read_profile(D / "MBench_UIC60_v3.ban")
    assert rail.inclination_statement == ""
    pair = wr.prepare(pf.read_profile(D / "MBench_S1002_v3.prw"), rail)
    assert pair.rail_inclination_rad == math.atan(1.0 / 40.0)
    assert len(pair.setup_warnings) == 1
    assert "its head is tilted 1.44 deg (inclined 1:40: 1.43 deg)" in pair.setup_warnings[0]
    assert "does not say it is inclined" in pair.setup_warnings[0]


def _csv_rail(tmp_path, rail, comment):
    text = f"# {comment}\ny_mm,z_mm\n" + "".join(f"{float(a)!r},{float(b)!r}\n"
                                                 for a, b in zip(rail.y_mm, rail.z_mm, strict=True))
    p = tmp_path / "rail.csv"
    p.write_text(text, encoding="utf-8")
    return pf.read_profile(p, "rail")


def test_a_statement_the_head_contradicts_is_not_taken(tmp_path):
    """A CSV rail whose comment says 'inclined 1:40' but whose head stands upright (the bundled
    60E1): 'auto' inclines it 1:40 as any upright rail, and warns."""
    rail = _csv_rail(tmp_path, pf.bundled_profile("60E1"), "60E1, inclined 1:40")
    assert rail.inclination_statement == "line 1: '# 60E1, inclined 1:40'"
    pair = wr.prepare(S1002, rail)
    assert pair.rail_inclination_rad == math.atan(1.0 / 40.0)
    assert "but its head is tilted 0.00 deg" in pair.setup_warnings[0]


def test_a_csv_rail_that_says_it_is_inclined(tmp_path):
    alpha = math.atan(1.0 / 40.0)
    rail = _csv_rail(tmp_path, _box_head(alpha), "measured in the track: already inclined")
    pair = wr.prepare(S1002, rail)
    assert pair.rail_inclination_rad == 0.0 and pair.setup_warnings == ()
    assert "its head is tilted 1.43 deg (inclined 1:40: 1.43 deg)" in pair.notes[0]


@pytest.mark.parametrize("text, says", [
    ("UIC60 rail profile v3 - already canted; reference point not SIMPACK standard", True),
    ("inclined 1:40", True), ("Tilted head", True),
    ("not inclined", False), ("non-inclined rail", False), ("uncanted", False), ("inclination unknown", False),
])
def test_what_counts_as_a_files_statement(text, says):
    assert pf.says_inclined(text) is says



# --------------------------------------------------------------------------- implausible geometry

def _cone_on_cylinder(lam):
    """A cone of conicity lam (z = lam (y - 70)) on a rail head of radius 20 mm, the wheelset
    level: Delta r = lam y exactly, so the equivalent conicity is lam and the contact angle
    atan(lam) (tests/test_wheelrail.py)."""
    rho, th = 20.0, math.radians(60.0)
    yt, zt, k = rho * math.sin(th), -rho * (1.0 - math.cos(th)), math.tan(th)
    ys = np.arange(-(yt + (30.0 + zt) / k), yt + (30.0 + zt) / k + 1e-9, 0.01)
    a = np.abs(ys)
    zs = np.where(a <= yt, -rho + np.sqrt(np.maximum(rho * rho - a * a, 0.0)), zt - k * (a - yt))
    rail = ProfilePoints("R20 head", "rail", tuple(ys), tuple(zs))
    yw = np.arange(0.0, 130.0 + 1e-9, 0.02)
    wheel = ProfilePoints(f"cone {lam:g}", "wheel", tuple(yw), tuple(lam * (yw - 70.0)))
    top = yt + (14.0 + zt) / k  # the top from the gauge point
    setup = wr.ContactSetup(gauge_mm=2.0 * (680.0 + 70.0 - top), rail_inclination="none", roll=False)
    return wr.prepare(wheel, rail, setup)


@pytest.mark.parametrize("lam, expected", [
    (0.05, []),
    # atan(0.005) = 0.29 deg: both checks
    (0.005, ["the contact angle in the centred position is 0.29 deg, under 0.5 deg",
             "the equivalent conicity at 3 mm is 0.005, outside 0.02-0.6"]),
    # atan(0.015) = 0.86 deg: the conicity only
    (0.015, ["the equivalent conicity at 3 mm is 0.015, outside 0.02-0.6"]),
    (0.7, ["the equivalent conicity at 3 mm is 0.700, outside 0.02-0.6"]),
])
def test_implausible_geometry_is_a_warning(lam, expected):
    pair = _cone_on_cylinder(lam)
    assert pair.reference_contact_angle_deg == pytest.approx(math.degrees(math.atan(lam)), abs=1e-3)
    assert wr.equivalent_conicity(pair, 3.0) == pytest.approx(lam, abs=1e-5)
    assert len(pair.warnings) == len(expected)
    for w, e in zip(pair.warnings, expected, strict=True):
        assert w.startswith(f"cone {lam:g} on R20 head: {e}")


def test_the_benchmark_rail_inclined_twice_warns_three_times():
    w = pf.read_profile(D / "MBench_S1002_v3.prw")
    rail = pf.read_profile(D / "MBench_UIC60_v3.prr")
    twice = wr.prepare(w, rail, wr.ContactSetup(rail_inclination="1:40"))
    assert len(twice.warnings) == 3
    assert "inclined 1:40 once more" in twice.warnings[0]
    assert "the contact angle in the centred position is 0.49 deg" in twice.warnings[1]
    assert "the equivalent conicity at 3 mm is 0.009, outside 0.02-0.6" in twice.warnings[2]
    s = wr.summary(twice)
    assert s.warnings == twice.warnings and s.notes == twice.notes
    assert wr.prepare(w, rail).warnings == ()  # 'auto': taken as it is, plausible
    assert wr.prepare(pf.bundled_profile("S1002"), pf.bundled_profile("60E1")).warnings == ()


def test_the_case_geometry_carries_the_warnings():
    from ykq_engine.profiles import pair as pp
    w, rail = pf.read_profile(D / "MBench_S1002_v3.prw"), pf.read_profile(D / "MBench_UIC60_v3.prr")
    g = pp.geometry(w, rail, wr.ContactSetup(rail_inclination="1:40"))
    assert len(g.warnings) == 3 and g.warnings == g.pair.warnings
    assert g.notes == ("MBench_UIC60_v3: rail inclined 1:40 as set",)
    assert g.conicity_harmonic == pytest.approx(0.0092, abs=1e-4)
