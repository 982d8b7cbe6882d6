"""Rigid contact geometry (ykq_engine.profiles.contact_geometry) against closed forms: a conical wheel on a
cylindrical (and a knife-edge) rail, a circular wheel on a circular rail, two-point contact,
the harmonic linearisation of a bi-conical wheel, the roll, symmetry and over-widening.
docs/contact-geometry.md, "Validation", derives each expected value."""

import math

import numpy as np
import pytest

from ykq_engine.profiles import contact_geometry as wr, contact_search as cs
from ykq_engine.profiles.delta_r import Profile
from ykq_engine.profiles.files import ProfilePoints

R0 = 460.0
B = 1360.0


def wheel(fn, y0=0.0, y1=130.0, step=0.02):
    y = np.arange(y0, y1 + 1e-9, step)
    return ProfilePoints("test wheel", "wheel", tuple(y), tuple(fn(y)))


def rail(fn, half, step=0.01):
    y = np.arange(-half, half + 1e-9, step)
    return ProfilePoints("test rail", "rail", tuple(y), tuple(fn(y)))


def cylinder(rho, theta_deg=60.0, depth=30.0):
    """Rail head: circle of radius rho on top (to theta from the top), then tangent straight
    sides down to ``depth``; (profile, y of the top from the gauge point, 14 mm below)."""
    th = math.radians(theta_deg)
    yt, zt = rho * math.sin(th), -rho * (1.0 - math.cos(th))
    k = math.tan(th)

    def f(y):
        a = np.abs(y)
        top = -rho + np.sqrt(np.maximum(rho * rho - a * a, 0.0))
        return np.where(a <= yt, top, zt - k * (a - yt))

    half = yt + (depth + zt) / k
    top_from_gauge = yt + (14.0 + zt) / k
    return rail(f, half), top_from_gauge


def knife(slope=10.0, depth=30.0):
    return rail(lambda y: -slope * np.abs(y), depth / slope), 14.0 / slope


def cone(lam):
    return wheel(lambda y: lam * (y - 70.0))


def setup(gauge_mm=1435.0, **kw):
    return wr.ContactSetup(gauge_mm=gauge_mm, flange_back_mm=B, nominal_radius_mm=R0,
                           rail_inclination="inclined", **kw)


def centred_gauge(top_from_gauge, wheel_y=70.0):
    """Gauge that puts the rail's top under the wheel point wheel_y of the centred wheelset."""
    return 2.0 * (0.5 * B + wheel_y - top_from_gauge)


# --------------------------------------------------------------------------- cone on cylinder

LAM = 0.05
Y = np.linspace(-6.0, 6.0, 25)


def test_cone_on_cylinder_without_roll_is_exactly_linear():
    """Wheelset kept level: the cone touches the circle where its slope is lambda, a fixed rail
    point, so the wheel point moves by -y and Delta r = lambda y exactly; gamma = atan(lambda)."""
    r, top = cylinder(20.0)
    pair = wr.prepare(cone(LAM), r, setup(centred_gauge(top), roll=False))
    res = wr.solve(pair, Y)
    assert res.valid.all()
    assert np.max(np.abs(res.right.delta_r_mm - LAM * Y)) < 1e-5
    assert np.max(np.abs(res.left.delta_r_mm + LAM * Y)) < 1e-5
    assert np.max(np.abs(res.right.contact_angle_deg - math.degrees(math.atan(LAM)))) < 1e-3
    # the rail point: on the gauge side of the top, rho sin(gamma) from it
    rail_point = top - 20.0 * math.sin(math.atan(LAM))
    assert np.max(np.abs(res.right.rail_y_mm - rail_point)) < 1e-4
    assert not res.right.two_point.any() and not res.right.flange_contact.any()
    assert np.all(res.roll_rad == 0.0)


def _line_circle_distance(res, pair, side, rho, top):
    """Distance from the rail circle's centre to the cone line of the placed, rolled wheel
    (per-side coordinates: u = q y, roll_q = q roll)."""
    q = 1.0 if side == "right" else -1.0
    s = pair.setup
    g = 0.5 * s.gauge_mm + (0.0 if side == "right" else s.overwidening_mm)
    u, phi = q * res.lateral_mm, q * res.roll_rad
    c, sn = np.cos(phi), np.sin(phi)
    # cone point at wheel y = 70 (z = 0) and its direction, rolled about the axle
    p_y = u + c * (0.5 * B + 70.0) + sn * R0 - g   # rail coordinates (from the gauge point)
    p_z = res.axle_height_mm + sn * (0.5 * B + 70.0) - c * R0
    d_y, d_z = c - sn * LAM, sn + c * LAM
    cy, cz = top, -rho
    return np.abs(d_y * (cz - p_z) - d_z * (cy - p_y)) / np.hypot(d_y, d_z)


def test_cone_on_cylinder_with_roll_touches_both_rails():
    """Roll solved: both cones are tangent to their rail circles (distance from the circle's
    centre to the placed cone line = rho). The rolled cone touches the circle where the circle's
    slope angle is atan(lambda) + roll; the wheel point there follows from the rigid motion, so
    Delta r is known in closed form for the solver's roll: lambda y plus the slide of the
    rolled wheel over its rail, about lambda r0 roll."""
    rho = 20.0
    r, top = cylinder(rho)
    s = setup(centred_gauge(top))
    pair = wr.prepare(cone(LAM), r, s)
    res = wr.solve(pair, Y)
    for side in ("right", "left"):
        assert np.max(np.abs(_line_circle_distance(res, pair, side, rho, top) - rho)) < 1e-4
    assert np.all(np.sign(res.roll_rad[Y != 0]) == np.sign(Y[Y != 0]))  # lifts the +y wheel

    def radius(u, phi):
        th = math.atan(LAM) + phi
        rail_y = top - rho * np.sin(th)
        c, sn = np.cos(phi), np.sin(phi)
        # rail_y = u + c (B/2 + wy) - sn (LAM (wy - 70) - r0) - g, solved for wy
        wy = (rail_y - u - c * 0.5 * B - sn * (R0 + 70.0 * LAM) + 0.5 * s.gauge_mm) / (c - sn * LAM)
        return R0 - LAM * (wy - 70.0)

    assert np.max(np.abs(res.right.rolling_radius_mm - radius(Y, res.roll_rad))) < 1e-4
    assert np.max(np.abs(res.left.rolling_radius_mm - radius(-Y, -res.roll_rad))) < 1e-4
    slide = res.right.delta_r_mm - LAM * Y
    assert np.allclose(slide, LAM * R0 * res.roll_rad, rtol=0.1, atol=1e-6)


def test_cone_on_knife_edge():
    """A knife edge is the limit the method samples worst: the gap has a corner at the edge, so
    the contact is found to within half a fine wheel node; Delta r = lambda y to lambda * that."""
    r, top = knife()
    pair = wr.prepare(cone(LAM), r, setup(centred_gauge(top), roll=False))
    res = wr.solve(pair, Y)
    tol = LAM * 0.5 * cs.FINE_STEP_MM
    assert np.max(np.abs(res.right.delta_r_mm - LAM * Y)) <= tol + 1e-9
    assert np.max(np.abs(res.right.wheel_y_mm - (70.0 - Y))) <= 0.5 * cs.FINE_STEP_MM + 1e-9


# --------------------------------------------------------------------------- circle on circle

def test_circular_wheel_on_circular_rail():
    """Wheel profile a circle of radius Rw (lowest at the measuring plane), rail head a circle
    of radius Rr: the contact lies on the line of the centres, sin(gamma) = -(lateral offset of
    the wheel's centre from the rail's)/(Rw + Rr) and r = r0 - Rw (1 - cos gamma)."""
    rw, rr = 40.0, 80.0
    w = wheel(lambda y: rw - np.sqrt(rw * rw - (y - 70.0) ** 2), 70.0 - 36.0, 70.0 + 36.0)
    r, top = cylinder(rr, theta_deg=25.0)
    s = setup(roll=False)
    pair = wr.prepare(w, r, s)
    y = np.linspace(-10.0, 10.0, 21)
    res = wr.solve(pair, y)
    offset = (y + 0.5 * B + 70.0 - 0.5 * s.gauge_mm) - top  # wheel centre - rail centre, laterally
    gamma = -np.degrees(np.arcsin(offset / (rw + rr)))
    expect_r = R0 - rw * (1.0 - np.cos(np.radians(gamma)))
    # Tolerance: the rail is linear between grid points RAIL_STEP apart, its slope off by up to
    # RAIL_STEP/(2 Rr); in this conformal pair the gap's curvature is only 1/Rw + 1/Rr, so the
    # contact can slide by dy = RAIL_STEP/(2 Rr)/(1/Rw + 1/Rr), changing gamma by dy/Rw and r by
    # dy tan(gamma).
    dy = cs.RAIL_STEP_MM / (2.0 * rr) / (1.0 / rw + 1.0 / rr)
    assert np.max(np.abs(res.right.contact_angle_deg - gamma)) < math.degrees(dy / rw)
    assert np.max(np.abs(res.right.rolling_radius_mm - expect_r)) < dy * math.tan(math.radians(13.0))
    assert gamma.min() > 2.5 and gamma.max() < 13.0  # the cases reach real angles


# --------------------------------------------------------------------------- two-point contact

def _two_lobes(depth_2):
    """Two round lobes (R 30) 20 mm apart at y = 60 and 80 mm, the second ``depth_2`` deeper."""
    def f(y):
        z1 = 30.0 - np.sqrt(np.maximum(900.0 - (y - 60.0) ** 2, 0.0))
        z2 = 30.0 - np.sqrt(np.maximum(900.0 - (y - 80.0) ** 2, 0.0)) - depth_2
        return np.minimum(z1, z2)
    return wheel(f, 40.0, 100.0)


def _flat_head():
    def f(y):
        a = np.abs(y)
        return np.where(a <= 30.0, -a * a / 4000.0, -0.225 - 15.0 * (a - 30.0))
    return rail(f, 32.0), 30.0 + (14.0 - 0.225) / 15.0


@pytest.mark.parametrize("depth_2, two", [(0.0, True), (0.05, True), (0.2, False)])
def test_two_point_contact(depth_2, two):
    """The crown is centred between the lobes, so the shallower lobe floats exactly depth_2
    above its rail when the deeper one touches: a second contact within the 0.1 mm tolerance
    is reported as a two-point contact."""
    r, top = _flat_head()
    pair = wr.prepare(_two_lobes(depth_2), r, setup(centred_gauge(top, 70.0)))
    res = wr.solve(pair, [0.0])
    c = res.right
    assert bool(c.two_point[0]) is two
    assert c.second_gap_mm[0] == pytest.approx(depth_2, abs=2e-4)
    # each lobe touches on the line of the centres (lobe R 30, crown R 2000, 10 mm apart)
    shift = 30.0 * 10.0 / 2030.0
    if depth_2:
        assert c.wheel_y_mm[0] == pytest.approx(80.0 - shift, abs=2e-3)
    if two:
        assert sorted([c.wheel_y_mm[0], c.second_wheel_y_mm[0]]) == pytest.approx(
            [60.0 + shift, 80.0 - shift], abs=2e-3)
    else:
        assert np.isnan(c.second_wheel_y_mm[0])


# --------------------------------------------------------------------------- conicity

def test_harmonic_linearisation_of_a_biconical_wheel():
    """Wheel radius growth f(x) = 0.05 x for |x| <= 1 mm, slope 0.25 beyond (x towards the flange),
    on a knife edge with the wheelset level: Delta r(y) = 2 f(y), whose describing function at
    amplitude A is lambda = k2 + (k1 - k2) (2/pi) (asin(a/A) + (a/A) sqrt(1 - (a/A)^2)); the
    secant value is f(A)/A. Tolerance: the knife edge's sampling, lambda * FINE_STEP / A."""
    k1, k2, a, amp = 0.05, 0.25, 1.0, 3.0

    def growth(x):
        return np.where(np.abs(x) <= a, k1 * x, np.sign(x) * (k1 * a + k2 * (np.abs(x) - a)))

    r, top = knife()
    pair = wr.prepare(wheel(lambda y: -growth(70.0 - y)), r, setup(centred_gauge(top), roll=False))
    expect = k2 + (k1 - k2) * (2.0 / math.pi) * (math.asin(a / amp) + (a / amp) * math.sqrt(1 - (a / amp) ** 2))
    tol = k2 * cs.FINE_STEP_MM / amp
    assert wr.equivalent_conicity(pair, amp) == pytest.approx(expect, abs=tol)
    assert wr.equivalent_conicity(pair, amp, "secant") == pytest.approx(float(growth(amp)) / amp, abs=tol)
    assert expect == pytest.approx(0.1667, abs=1e-4)


def test_conicity_arguments():
    r, top = cylinder(20.0)
    pair = wr.prepare(cone(LAM), r, setup(centred_gauge(top), roll=False))
    assert wr.equivalent_conicity(pair, 3.0) == pytest.approx(LAM, abs=1e-6)
    with pytest.raises(ValueError, match="amplitude_mm"):
        wr.equivalent_conicity(pair, 0.0)
    with pytest.raises(ValueError, match="'harmonic' or 'secant'"):
        wr.equivalent_conicity(pair, 3.0, "klingel")


# --------------------------------------------------------------------------- the paper's table

def test_delta_r_profile_is_the_single_wheel_table():
    r, top = cylinder(20.0)
    pair = wr.prepare(cone(LAM), r, setup(centred_gauge(top), overwidening_mm=20.0, roll=False))
    prof = wr.delta_r_profile(pair, np.linspace(-8.0, 8.0, 33))
    assert isinstance(prof, Profile) and prof.problems() == []
    assert prof.lateral_mm[0] == -8.0 and prof.lateral_mm[-1] == 8.0
    # on the symmetric track (the over-widening is the equilibrium's business)
    assert np.max(np.abs(np.array(prof.delta_r_mm) - LAM * np.array(prof.lateral_mm))) < 1e-5
    assert float(prof.delta_r_at_mm(3.3)) == pytest.approx(LAM * 3.3, abs=1e-5)
    with pytest.raises(ValueError, match="strictly increasing"):
        wr.delta_r_profile(pair, [0.0, 0.0, 1.0])


# --------------------------------------------------------------------------- roll, symmetry, widening

def test_symmetry_of_the_solution():
    r, top = cylinder(20.0)
    w = wheel(lambda y: LAM * (y - 70.0) + 0.002 * (y - 70.0) ** 2)
    pair = wr.prepare(w, r, setup(centred_gauge(top)))
    y = np.linspace(-5.0, 5.0, 11)
    a, b = wr.solve(pair, y), wr.solve(pair, -y)
    assert np.allclose(a.right.rolling_radius_mm, b.left.rolling_radius_mm, atol=1e-6)
    assert np.allclose(a.roll_rad, -b.roll_rad, atol=1e-9)
    assert np.allclose(a.right.track_y_mm, -b.left.track_y_mm, atol=1e-5)


def test_overwidening_sets_the_left_rail_out():
    """Level wheelset: with the left rail set out by S, the left wheel at y sits as at y + S on
    the nominal gauge; the right wheel does not change."""
    r, top = cylinder(20.0)
    w = wheel(lambda y: LAM * (y - 70.0) + 0.002 * (y - 70.0) ** 2)
    y = np.linspace(-4.0, 4.0, 9)
    s = 5.0
    wide = wr.solve(wr.prepare(w, r, setup(centred_gauge(top), overwidening_mm=s, roll=False)), y)
    nominal = wr.prepare(w, r, setup(centred_gauge(top), roll=False))
    assert np.allclose(wide.right.rolling_radius_mm, wr.solve(nominal, y).right.rolling_radius_mm, atol=1e-9)
    assert np.allclose(wide.left.rolling_radius_mm, wr.solve(nominal, y + s).left.rolling_radius_mm, atol=1e-6)


def test_batch_equals_one_at_a_time():
    r, top = cylinder(20.0)
    w = wheel(lambda y: LAM * (y - 70.0) + 0.002 * (y - 70.0) ** 2)
    pair = wr.prepare(w, r, setup(centred_gauge(top)))
    y = np.array([-3.7, 0.0, 1.1, 4.9])
    batch = wr.solve(pair, y)
    for i, yi in enumerate(y):
        one = wr.solve(pair, [yi])
        assert one.right.rolling_radius_mm[0] == pytest.approx(batch.right.rolling_radius_mm[i], abs=1e-6)
        assert one.roll_rad[0] == pytest.approx(batch.roll_rad[i], abs=1e-9)


# --------------------------------------------------------------------------- inputs

def test_setup_problems_name_the_keys():
    bad = wr.ContactSetup(gauge_mm=2000.0, rail_inclination="1:3", flange_back_mm=float("nan"))
    keys = {k for k, _, _ in bad.problems()}
    assert keys == {"contact.geometry.gauge_mm", "contact.geometry.rail_inclination",
                    "contact.geometry.flange_back_mm"}
    assert wr.ContactSetup().problems() == []
    assert wr.inclination_rad("1:40") == pytest.approx(math.atan(1 / 40))
    assert wr.inclination_rad("none") == 0.0 and wr.inclination_rad("inclined") is None


def test_prepare_refuses_unusable_profiles():
    r, top = cylinder(20.0)
    with pytest.raises(ValueError, match="does not reach the measuring plane at 70 mm"):
        wr.prepare(wheel(lambda y: 0.0 * y, 0.0, 60.0), r, setup(centred_gauge(top)))
    shallow = rail(lambda y: -0.01 * y * y, 20.0)  # only 4 mm deep: no gauge point
    with pytest.raises(ValueError, match="does not reach 14 mm below its top"):
        wr.prepare(cone(LAM), shallow, setup())
    with pytest.raises(ValueError, match="is a rail profile, not a wheel"):
        wr.prepare(r, r, setup())
    with pytest.raises(ValueError, match="contact.geometry.gauge_mm"):
        wr.prepare(cone(LAM), r, wr.ContactSetup(gauge_mm=10.0))


def test_delta_r_profile_roll_on_the_flange_side_level_on_the_other():
    """y >= 0: the rigid wheelset with its roll; y < 0: the wheelset level (on the nominal gauge
    the other wheel would be climbing its flange, which the over-widening prevents in a curve)."""
    r, top = cylinder(20.0)
    w = wheel(lambda y: LAM * (y - 70.0) + 0.002 * (y - 70.0) ** 2)
    pair = wr.prepare(w, r, setup(centred_gauge(top)))
    y = np.linspace(-5.0, 5.0, 21)
    prof = wr.delta_r_profile(pair, y)
    level = wr.solve(wr.prepare(w, r, setup(centred_gauge(top), roll=False)), y).right.delta_r_mm
    rolled = wr.solve(pair, y).right.delta_r_mm
    dr = np.array(prof.delta_r_mm)
    assert np.allclose(dr[y < 0], level[y < 0], atol=1e-9)
    assert np.allclose(dr[y >= 0], rolled[y >= 0], atol=1e-9)
    assert np.max(np.abs(level[y > 0] - rolled[y > 0])) > 1e-3  # the roll matters, and is kept


def test_a_wheel_riding_on_its_flange_has_no_geometry():
    """S1002 on 60E1: beyond about 15 mm the contact passes the flank's steepest point and falls
    below 30 deg towards the flange tip: derailed, NaN, and the table stops there."""
    from ykq_engine.profiles import files as pf
    pair = wr.prepare(pf.bundled_profile("S1002"), pf.bundled_profile("60E1"))
    res = wr.solve(pair, [10.0, 20.0, -20.0])
    assert res.valid.tolist() == [True, False, False]
    assert res.derailed.tolist() == [False, True, True]
    assert np.isnan(res.right.delta_r_mm[1]) and np.isnan(res.roll_rad[2])
    assert res.right.contact_angle_deg[0] > 30.0  # at 10 mm still on the flank


def test_placed_outlines_touch_at_the_contact_points():
    r, top = cylinder(20.0)
    w = wheel(lambda y: LAM * (y - 70.0) + 0.002 * (y - 70.0) ** 2)
    pair = wr.prepare(w, r, setup(centred_gauge(top)))
    res = wr.solve(pair, [3.0])
    out = wr.placed_outlines(pair, 3.0)
    for side in ("right", "left"):
        c = getattr(res, side)
        wy, wz = out[f"{side}_wheel"]
        ry, rz = out[f"{side}_rail"]
        yc = c.track_y_mm[0]
        order_w, order_r = np.argsort(wy), np.argsort(ry)
        gap = np.interp(yc, wy[order_w], wz[order_w]) - np.interp(yc, ry[order_r], rz[order_r])
        assert abs(gap) < 1e-3  # the placed wheel touches the rail at the contact point
    with pytest.raises(ValueError, match="no contact"):
        wr.placed_outlines(pair, 250.0)
