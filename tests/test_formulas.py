"""Each formula of the paper (buffing-draw-gear-curve-YQ) against values computed by hand.

The expected values are written out as the arithmetic of the paper's equations (Table 1,
eqs. 1-25), not obtained by calling the function under test a second time. Closed forms are
compared to 1e-12 relative.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import ykq_engine
from ykq_engine import (
    contact_mechanics as contact,
    creep,
    curving_geometry as geometry,
    forces,
    interpolation,
    track,
    units,
)
from ykq_engine.coupling import loads as coupling
from ykq_engine.profiles.delta_r import Profile, load_profile_csv, wheel_delta_r_mm

REL = 1e-12


def close(actual, expected, rel=REL, abs_=0.0):
    return actual == pytest.approx(expected, rel=rel, abs=abs_)


# --------------------------------------------------------------------------------------------
# track: Table 1, eq. (1), sigma, V_max
# --------------------------------------------------------------------------------------------

TABLE1_CASES = [(100.0, 25.0), (120.0, 25.0), (150.0, 25.0), (150.5, 20.0), (151.0, 20.0),
                (200.0, 20.0), (250.0, 20.0), (250.5, 10.0), (251.0, 10.0), (300.0, 10.0),
                (350.0, 10.0)]


@pytest.mark.parametrize("radius, s_mm", TABLE1_CASES)
def test_table1_overwidening(radius, s_mm):
    assert track.overwidening_mm(radius) == s_mm


@pytest.mark.parametrize("radius", [0.0, 50.0, 99.9, 350.1, 400.0, 1000.0])
def test_table1_outside_range_is_nan(radius):
    assert math.isnan(track.overwidening_mm(radius))


def test_table1_array():
    radii = np.array([r for r, _ in TABLE1_CASES] + [99.0, 351.0])
    expected = np.array([s for _, s in TABLE1_CASES] + [np.nan, np.nan])
    out = track.overwidening_mm(radii)
    assert isinstance(out, np.ndarray) and out.shape == radii.shape
    np.testing.assert_array_equal(out, expected)


@pytest.mark.parametrize("radius, h_mm", [(150.0, (150.0 - 50.0) / 2.0),  # 50 mm
                                           (100.0, (100.0 - 50.0) / 2.0),  # 25 mm
                                           (349.0, (349.0 - 50.0) / 2.0),  # 149.5 mm
                                           (350.0, 150.0), (400.0, 150.0), (3000.0, 150.0)])
def test_eq1_cant(radius, h_mm):
    assert close(track.cant_mm(radius), h_mm)


def test_eq1_cant_values_and_array():
    assert track.cant_mm(150.0) == 50.0
    assert track.cant_mm(349.0) == 149.5
    out = track.cant_mm(np.array([150.0, 349.0, 350.0, 400.0]))
    assert isinstance(out, np.ndarray)
    np.testing.assert_array_equal(out, [50.0, 149.5, 150.0, 150.0])


def test_clearance_sigma_is_10_plus_s():
    assert track.clearance_mm(25.0) == 35.0
    assert track.clearance_mm(20.0) == 30.0
    assert track.clearance_mm(10.0) == 20.0
    assert track.clearance_mm(25.0, base_clearance_mm=12.0) == 37.0
    np.testing.assert_array_equal(track.clearance_mm(np.array([25.0, 20.0, 10.0])), [35.0, 30.0, 20.0])


def test_vmax_paper_case():
    expected = math.sqrt(150.0 / 11.8 * (50.0 + 90.0))
    assert close(track.vmax_kmh(150.0, 50.0, 90.0), expected)
    assert round(float(track.vmax_kmh(150.0, 50.0, 90.0)), 3) == 42.186  # Table 4, last row


def test_vmax_array():
    radii = np.array([100.0, 150.0, 350.0])
    h = np.array([25.0, 50.0, 150.0])
    out = track.vmax_kmh(radii, h, 90.0)
    expected = [math.sqrt(100.0 / 11.8 * 115.0), math.sqrt(150.0 / 11.8 * 140.0),
                math.sqrt(350.0 / 11.8 * 240.0)]
    assert out.shape == (3,)
    np.testing.assert_allclose(out, expected, rtol=REL, atol=0)


def test_derived_paper_case():
    d = ykq_engine.derive(ykq_engine.paper_case())
    assert d.cant_mm == 50.0 and d.overwidening_mm == 25.0 and d.clearance_mm == 35.0
    assert close(d.vmax_kmh, math.sqrt(150.0 / 11.8 * 140.0))
    assert close(d.p_rope_m, 9.0 / 2.0)
    assert close(d.p_secant_m, 9.0 / 2.0 + 150.0 * 0.035 / 9.0)
    assert d.wheel_load_kN == 43.0
    assert close(d.suspended_mass_t, 13.2 - 2 * 1.1)
    assert close(d.wind_kN, 0.5 * 4.17 * 50.0 * 0.01)  # paper variant: A6, half wind


# --------------------------------------------------------------------------------------------
# geometry: eqs. (2)-(4)
# --------------------------------------------------------------------------------------------

def test_eq2_pole_offset():
    assert close(geometry.pole_offset_m(5.0, 150.0), 5.0 ** 2 / (2 * 150.0))
    assert close(geometry.pole_offset_m(4.5, 230.0), 4.5 ** 2 / (2 * 230.0))
    np.testing.assert_allclose(geometry.pole_offset_m(np.array([1.0, 2.0]), 100.0),
                               [1.0 / 200.0, 4.0 / 200.0], rtol=REL)


def test_eq3_approach():
    # (a/R)(p - a/2) for a = 9, R = 150, p = 5
    assert close(geometry.approach_m(5.0, 9.0, 150.0), 9.0 / 150.0 * (5.0 - 4.5))
    # (p^2 - (a - p)^2)/(2R) is the same expression
    assert close(geometry.approach_m(5.0, 9.0, 150.0), (5.0 ** 2 - (9.0 - 5.0) ** 2) / (2 * 150.0))


def test_eq4_polar_distance_for_approach():
    assert close(geometry.polar_distance_for_approach_m(0.035, 9.0, 150.0), 4.5 + 150.0 * 0.035 / 9.0)


def test_rope_and_secant_polar_distances_paper():
    assert geometry.rope_polar_distance_m(9.0) == 4.5
    p_s = geometry.secant_polar_distance_m(9.0, 150.0, 0.035)
    assert close(p_s, 9.0 / 2.0 + 150.0 * 0.035 / 9.0)
    assert round(p_s, 4) == 5.0833
    # the rear axle of the secant position is at q_A = sigma
    assert close(geometry.approach_m(p_s, 9.0, 150.0), 0.035)
    assert geometry.approach_m(4.5, 9.0, 150.0) == 0.0


@settings(max_examples=60, deadline=None)
@given(a=st.floats(2.0, 20.0), radius=st.floats(50.0, 3000.0), q=st.floats(-0.05, 0.05))
def test_eq3_eq4_round_trip(a, radius, q):
    p = geometry.polar_distance_for_approach_m(q, a, radius)
    assert geometry.approach_m(p, a, radius) == pytest.approx(q, rel=1e-9, abs=1e-15)
    p2 = geometry.polar_distance_for_approach_m(geometry.approach_m(p, a, radius), a, radius)
    assert p2 == pytest.approx(p, rel=1e-12)


# --------------------------------------------------------------------------------------------
# interpolation: eqs. (11)-(12)
# --------------------------------------------------------------------------------------------

def eq12(x, x1, x2, x3, y1, y2, y3):
    return ((x - x2) * (x - x3) / ((x1 - x2) * (x1 - x3)) * y1
            + (x - x1) * (x - x3) / ((x2 - x1) * (x2 - x3)) * y2
            + (x - x1) * (x - x2) / ((x3 - x1) * (x3 - x2)) * y3)


def test_lagrange3_nodes_exact():
    xs = (-3.0, -1.0, 0.5, 2.0, 7.0)
    ys = (4.0, -2.0, 9.5, 0.25, 3.0)
    # every node is the expansion point of its own window (interpolation._windows), so every
    # node comes back bit-exact: the interior ones are checked exactly here, the end nodes and
    # the vectorised call to 1e-14
    for x, y in zip(xs[1:-1], ys[1:-1], strict=True):
        assert interpolation.lagrange3(xs, ys, x) == y
    for x, y in ((xs[0], ys[0]), (xs[-1], ys[-1])):
        assert interpolation.lagrange3(xs, ys, x) == pytest.approx(y, rel=1e-14)
    np.testing.assert_allclose(interpolation.lagrange3(xs, ys, np.array(xs)), ys, rtol=1e-14, atol=0)


@settings(max_examples=60, deadline=None)
@given(data=st.data())
def test_lagrange3_exact_on_quadratics(data):
    n = data.draw(st.integers(5, 12))
    raw = data.draw(st.lists(st.floats(-100.0, 100.0), min_size=n, max_size=n, unique=True))
    xs = np.sort(np.array(raw))
    if np.min(np.diff(xs)) < 1e-3:  # strictly increasing with a sensible spacing
        xs = np.cumsum(np.r_[xs[0], np.maximum(np.diff(xs), 1e-3)])
    c0, c1, c2 = (data.draw(st.floats(-10.0, 10.0)) for _ in range(3))
    x = data.draw(st.floats(float(xs[0]), float(xs[-1])))
    ys = c0 + c1 * xs + c2 * xs ** 2
    expected = c0 + c1 * x + c2 * x * x
    scale = abs(c0) + abs(c1) * 100 + abs(c2) * 100 ** 2 + 1e-300
    got = float(interpolation.lagrange3(xs, ys, x))
    assert abs(got - expected) <= 1e-9 * scale
    # decreasing storage gives the same value
    got_dec = float(interpolation.lagrange3(xs[::-1], ys[::-1], x))
    assert abs(got_dec - expected) <= 1e-9 * scale


def test_lagrange3_uses_window_around_nearest_node():
    # y = x^3 is not quadratic, so the window used is visible in the result
    xs = (0.0, 1.0, 2.0, 3.0, 4.0)
    ys = (0.0, 1.0, 8.0, 27.0, 64.0)
    # x = 2.4: nearest node 2 -> points 1, 2, 3
    assert close(interpolation.lagrange3(xs, ys, 2.4), eq12(2.4, 1.0, 2.0, 3.0, 1.0, 8.0, 27.0))
    # x = 2.6: nearest node 3 -> points 2, 3, 4
    assert close(interpolation.lagrange3(xs, ys, 2.6), eq12(2.6, 2.0, 3.0, 4.0, 8.0, 27.0, 64.0))
    # the two windows give different values (the test can tell them apart)
    assert abs(eq12(2.4, 1.0, 2.0, 3.0, 1.0, 8.0, 27.0) - eq12(2.4, 2.0, 3.0, 4.0, 8.0, 27.0, 64.0)) > 0.1
    # table ends: the first / last three points
    assert close(interpolation.lagrange3(xs, ys, 0.2), eq12(0.2, 0.0, 1.0, 2.0, 0.0, 1.0, 8.0))
    assert close(interpolation.lagrange3(xs, ys, 3.9), eq12(3.9, 2.0, 3.0, 4.0, 8.0, 27.0, 64.0))
    # vectorised
    np.testing.assert_allclose(interpolation.lagrange3(xs, ys, np.array([2.4, 2.6])),
                               [eq12(2.4, 1.0, 2.0, 3.0, 1.0, 8.0, 27.0),
                                eq12(2.6, 2.0, 3.0, 4.0, 8.0, 27.0, 64.0)], rtol=REL)


def test_lagrange3_decreasing_table():
    xs = (4.0, 3.0, 2.0, 1.0, 0.0)
    ys = (64.0, 27.0, 8.0, 1.0, 0.0)
    assert close(interpolation.lagrange3(xs, ys, 2.6), eq12(2.6, 2.0, 3.0, 4.0, 8.0, 27.0, 64.0))
    assert close(interpolation.lagrange3(xs, ys, 1.2), eq12(1.2, 0.0, 1.0, 2.0, 0.0, 1.0, 8.0))
    for x, y in zip(xs, ys, strict=True):
        assert interpolation.lagrange3(xs, ys, x) == y


def test_lagrange3_rejects_bad_tables():
    with pytest.raises(ValueError):
        interpolation.lagrange3((0.0, 1.0), (0.0, 1.0), 0.5)
    with pytest.raises(ValueError):
        interpolation.lagrange3((0.0, 1.0, 2.0), (0.0, 1.0), 0.5)


# --------------------------------------------------------------------------------------------
# contact: eqs. (9)-(15), Tables 2 and 3
# --------------------------------------------------------------------------------------------

R_WHEEL, RHO = 0.46, 0.3
BETA_DEG = math.degrees(math.acos(abs(R_WHEEL - RHO) / (R_WHEEL + RHO)))  # 77.8468 deg
# Table 2 around beta = 77.85 (nearest node 80): points 90, 80, 70
M_HAND = eq12(BETA_DEG, 90.0, 80.0, 70.0, 1.0, 1.128, 1.284)
N_HAND = eq12(BETA_DEG, 90.0, 80.0, 70.0, 1.0, 0.893, 0.802)
G_HAND = N_HAND / M_HAND  # 0.7523, nearest Table 3 node 0.8: points 0.9, 0.8, 0.7
C11_HAND = eq12(G_HAND, 0.9, 0.8, 0.7, 4.4, 4.54, 4.72)
C22_HAND = eq12(G_HAND, 0.9, 0.8, 0.7, 3.87, 4.06, 4.29)
G_SHEAR = 840.0 * 10.0 * 1.0e4  # 840 tf/cm^2 = 8.4e7 kN/m^2
A_PLUS_B = (R_WHEEL + RHO) / (R_WHEEL * RHO)
K_HAND = M_HAND * N_HAND * (3.0 * math.sqrt(G_SHEAR) * (1.0 - 0.3) / (2.0 * A_PLUS_B)) ** (2.0 / 3.0)


def test_eq9_curvature_sum_and_beta():
    assert close(contact.curvature_sum_per_m(0.46, 0.3), (0.46 + 0.3) / (0.46 * 0.3))
    assert close(contact.hertz_angle_deg(0.46, 0.3), math.degrees(math.acos(0.16 / 0.76)))
    assert round(float(contact.hertz_angle_deg(0.46, 0.3)), 3) == 77.847
    # |r - rho|: a rail radius larger than the wheel's gives the same angle for swapped radii
    assert close(contact.hertz_angle_deg(0.3, 0.46), contact.hertz_angle_deg(0.46, 0.3))


def test_table2_hertz_mn_by_hand():
    m, n = contact.hertz_mn(BETA_DEG)
    assert 0.75 < G_HAND < 0.75 + 0.01  # the window check below relies on it
    assert close(m, M_HAND)
    assert close(n, N_HAND)


def test_eq10_ellipse_ratio():
    assert close(contact.ellipse_ratio(M_HAND, N_HAND), N_HAND / M_HAND)
    assert contact.ellipse_ratio(1.128, 0.893) == 0.893 / 1.128


def test_table3_kalker_by_hand():
    c11, c22 = contact.kalker_c11_c22(G_HAND)
    assert close(c11, C11_HAND)
    assert close(c22, C22_HAND)


def test_tables_reproduce_nodes_exactly():
    beta = [90, 80, 70, 60, 50, 40, 30, 20, 10]
    m_tab = [1, 1.128, 1.284, 1.486, 1.754, 2.136, 2.731, 3.778, 6.612]
    n_tab = [1, 0.893, 0.802, 0.717, 0.641, 0.567, 0.493, 0.408, 0.319]
    m, n = contact.hertz_mn(np.array(beta, dtype=float))
    np.testing.assert_array_equal(m, m_tab)
    np.testing.assert_array_equal(n, n_tab)
    g = [1, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1]
    c11_tab = [4.3, 4.4, 4.54, 4.72, 4.96, 5.27, 5.74, 6.52, 7.97, 11.92]
    c22_tab = [3.72, 3.87, 4.06, 4.29, 4.6, 5.02, 5.63, 6.59, 8.43, 13.35]
    c11, c22 = contact.kalker_c11_c22(np.array(g, dtype=float))
    np.testing.assert_array_equal(c11, c11_tab)
    np.testing.assert_array_equal(c22, c22_tab)


def test_units_shear_modulus():
    assert units.tf_cm2_to_kN_m2(840.0) == 8.4e7
    assert units.tf_to_kN(4.3) == 43.0
    assert units.kN_to_tf(43.0) == pytest.approx(4.3, rel=1e-15)
    assert units.daN_m2_to_kN_m2(50.0) == 0.5


def test_eq13_profile_constant():
    k = contact.profile_constant(M_HAND, N_HAND, 8.4e7, 0.3, (0.46 + 0.3) / (0.46 * 0.3))
    expected = M_HAND * N_HAND * (3.0 * math.sqrt(8.4e7) * (1.0 - 0.3)
                                  / (2.0 * (0.46 + 0.3) / (0.46 * 0.3))) ** (2.0 / 3.0)
    assert close(k, expected)
    # sqrt(G)^(2/3) = G^(1/3)
    assert close(k, M_HAND * N_HAND * 8.4e7 ** (1.0 / 3.0) * (3.0 * 0.7 / (2.0 * A_PLUS_B)) ** (2.0 / 3.0))


def test_eq14_reduced_creep_coefficient():
    chi = contact.reduced_creep_coefficient(43.0, 0.46, 0.3, 8.4e7, 0.3)
    expected = K_HAND * 43.0 ** (2.0 / 3.0) / 43.0 * (C11_HAND + C22_HAND) / 2.0
    assert close(chi, expected)
    # vectorised over the wheel load
    chis = contact.reduced_creep_coefficient(np.array([30.0, 43.0, 60.0]), 0.46, 0.3, 8.4e7, 0.3)
    np.testing.assert_allclose(
        chis, [K_HAND * q ** (2.0 / 3.0) / q * (C11_HAND + C22_HAND) / 2.0 for q in (30.0, 43.0, 60.0)],
        rtol=REL)


def test_eq15_friction():
    assert close(contact.friction_coefficient(43.0), 0.35 - 0.02425 * 4.3 + 0.001 * 4.3 ** 2)
    assert round(float(contact.friction_coefficient(43.0)), 6) == 0.264215
    assert close(contact.friction_coefficient(86.0), 0.35 - 0.02425 * 8.6 + 0.001 * 8.6 ** 2)
    assert close(contact.friction_coefficient(43.0, (0.4, -0.01, 0.002)), 0.4 - 0.01 * 4.3 + 0.002 * 4.3 ** 2)
    np.testing.assert_allclose(contact.friction_coefficient(np.array([39.624, 46.376])),
                               [0.35 - 0.02425 * 3.9624 + 0.001 * 3.9624 ** 2,
                                0.35 - 0.02425 * 4.6376 + 0.001 * 4.6376 ** 2], rtol=REL)


# --------------------------------------------------------------------------------------------
# creep: eqs. (5)-(8), (16)-(18)
# --------------------------------------------------------------------------------------------

def test_eq7_regime_is_one_without_offset():
    assert creep.regime(150.0, 0.0, 1.0 / 245.0) == 1.0
    assert creep.regime(230.0, 0.0, 0.0) == 1.0


def test_eq7_regime_formula():
    s, radius, eta = 245.0, 150.0, 0.06
    expected = (s / radius) * (radius + eta) / (s + eta)
    assert close(creep.regime(radius, eta, 1.0 / s), expected)
    s2, eta2 = 80.0, -0.04
    assert close(creep.regime(radius, eta2, 1.0 / s2), (s2 / radius) * (radius + eta2) / (s2 + eta2))


def test_eq7_load_offset():
    assert close(creep.load_offset_m(3.376, 43.0, 0.75), 3.376 / 43.0 * 0.75)
    assert close(creep.load_offset_m(-2.0, 50.0, 0.75), -2.0 / 50.0 * 0.75)


def test_eq5_eq6_longitudinal_creepages_k1():
    r, radius, e = 0.46, 150.0, 0.75
    dr_e, dr_i = 1.42e-3, -1.39e-3
    nu_ex, nu_ix = creep.longitudinal_creepages(1.0, r, radius, e, e, dr_e, dr_i)
    assert close(nu_ex, 0.75 / 150.0 - 1.42e-3 / 0.46)
    assert close(nu_ix, -0.75 / 150.0 + 1.39e-3 / 0.46)
    # interior lever e + S (switch A4) enters the interior creepage only
    nu_ex2, nu_ix2 = creep.longitudinal_creepages(1.0, r, radius, e, e + 0.025, dr_e, dr_i)
    assert close(nu_ex2, 0.75 / 150.0 - 1.42e-3 / 0.46)
    assert close(nu_ix2, -0.775 / 150.0 + 1.39e-3 / 0.46)


def test_eq5_eq6_longitudinal_creepages_general_k():
    k, r, radius, e = 1.002, 0.46, 150.0, 0.75
    dr_e, dr_i = 1.0e-3, -0.5e-3
    nu_ex, nu_ix = creep.longitudinal_creepages(k, r, radius, e, e, dr_e, dr_i)
    assert close(nu_ex, (1 - 1.002) + 0.75 / 150.0 - 1.002 * 1.0e-3 / 0.46)
    assert close(nu_ix, (1 - 1.002) - 0.75 / 150.0 + 1.002 * 0.5e-3 / 0.46)


def test_eq8_lateral_creepage():
    assert close(creep.lateral_creepage(5.0833, 150.0), -5.0833 / 150.0)
    assert close(creep.lateral_creepage(5.0833 - 9.0, 150.0), -(5.0833 - 9.0) / 150.0)


def test_eq16_eq17_hand_value():
    chi, mu, nu_x, nu_y = 140.0, 0.264215, 0.001, -0.03
    nu = math.sqrt(0.001 ** 2 + 0.03 ** 2)
    denom = math.sqrt(1.0 + (140.0 * nu / 0.264215) ** 2)
    tx, ty = creep.saturated_coefficients(chi, mu, nu_x, nu_y)
    assert close(tx, 140.0 * 0.001 / denom)
    assert close(ty, 140.0 * -0.03 / denom)


@settings(max_examples=80, deadline=None)
@given(chi=st.floats(1e-3, 1e4), mu=st.floats(0.01, 1.5),
       nu_x=st.floats(-0.1, 0.1), nu_y=st.floats(-0.1, 0.1))
def test_eq16_eq17_saturation_bound(chi, mu, nu_x, nu_y):
    tx, ty = creep.saturated_coefficients(chi, mu, nu_x, nu_y)
    tau = math.hypot(tx, ty)
    assert tau < mu
    # same direction as the creepage
    assert tx * nu_x >= 0.0 and ty * nu_y >= 0.0


def test_eq16_eq17_limits():
    # small chi nu / mu: linear Kalker law tau = chi nu (relative error (chi nu/mu)^2 / 2)
    tx, ty = creep.saturated_coefficients(10.0, 0.3, 3e-6, -4e-6)
    assert tx == pytest.approx(10.0 * 3e-6, rel=1e-8)
    assert ty == pytest.approx(10.0 * -4e-6, rel=1e-8)
    # large chi: full sliding tau = mu nu/|nu|
    tx, ty = creep.saturated_coefficients(1e9, 0.3, 3e-2, -4e-2)
    assert tx == pytest.approx(0.3 * 3.0 / 5.0, rel=1e-12)
    assert ty == pytest.approx(0.3 * -4.0 / 5.0, rel=1e-12)


def test_eq18_creep_forces():
    tx, ty = creep.creep_forces_kN(0.1, -0.2, 43.0)
    assert tx == -0.1 * 43.0 and ty == 0.2 * 43.0


# --------------------------------------------------------------------------------------------
# forces: eqs. (23)-(25)
# --------------------------------------------------------------------------------------------

def fcn_paper(v):
    return (v ** 2 / (3.6 ** 2 * 150.0) - 9.81 * 0.050 / (2 * 0.75)) * (13.2 - 2 * 1.1) * (1 + 0.3)


@pytest.mark.parametrize("v, table4", [(2.0, -4.647), (28.0, 1.091), (math.sqrt(150 / 11.8 * 140), 8.415),
                                       (20.0, -1.734), (42.0, 8.300)])
def test_eq23_centrifugal(v, table4):
    got = forces.uncompensated_centrifugal_kN(v, 150.0, 0.050, 0.75, 11.0, 0.3)
    assert close(got, (v ** 2 / (3.6 ** 2 * 150.0) - 9.81 * 0.05 / 1.5) * 11.0 * 1.3)
    assert close(got, fcn_paper(v))
    assert round(float(got), 3) == table4  # Table 4 prints 1.010 at 28 km/h: a misprint for 1.091


def test_eq23_paper_values():
    assert round(fcn_paper(2.0), 4) == -4.6467
    assert round(fcn_paper(28.0), 4) == 1.0910
    assert round(fcn_paper(math.sqrt(150 / 11.8 * 140)), 4) == 8.4150
    v = np.array([2.0, 28.0])
    np.testing.assert_allclose(forces.uncompensated_centrifugal_kN(v, 150.0, 0.05, 0.75, 11.0, 0.3),
                               [fcn_paper(2.0), fcn_paper(28.0)], rtol=REL)


def test_eq24_wind():
    assert close(forces.wind_kN(4.17, 50.0 * 0.01), 4.17 * 0.5)
    assert close(forces.wind_kN(4.17, 0.5), 2.085)
    assert close(forces.wind_kN(4.17, 0.5, 0.5), 1.0425)


def test_eq25_load_transfer():
    f_cn, f_v = fcn_paper(42.0), 1.0425
    # as printed (switch A7): every axle carries the vehicle's moment, over 2e
    assert close(forces.load_transfer_kN(f_cn, 1.1, f_v, 1.1, 0.75, True), (f_cn * 1.1 + 1.0425 * 1.1) / (2 * 0.75))
    assert close(forces.load_transfer_kN(-4.0, 1.2, -2.085, 1.8, 0.75, True), (-4.0 * 1.2 - 2.085 * 1.8) / 1.5)
    # shared by the two axles (the default): over 4e
    assert close(forces.load_transfer_kN(-4.0, 1.2, -2.085, 1.8, 0.75), (-4.0 * 1.2 - 2.085 * 1.8) / 3.0)
    # Table 4 at 42 km/h: Q_e = 43 + dQ = 49.851
    assert round(43.0 + (8.300 * 1.1 + 1.043 * 1.1) / 1.5, 2) == 49.85


# --------------------------------------------------------------------------------------------
# coupling: eq. (19) and the ERRI B36 RP 32 presets
# --------------------------------------------------------------------------------------------

def test_eq19_moment():
    assert close(coupling.moment_kNm(0.5284, 80.0), 0.5284 * 80.0)
    assert close(coupling.moment_kNm(0.6039, 140.0), 0.6039 * 140.0)
    assert close(coupling.moment_kNm(0.6341, 200.0), 0.6341 * 200.0)


def test_b36_presets():
    got = [(p.compression_mm, p.force_kN, p.bg_m) for p in coupling.B36_PRESETS]
    assert got == [(36.0, 80.0, 0.5284), (48.0, 140.0, 0.6039), (59.0, 200.0, 0.6341)]
    assert coupling.WITHOUT_MOMENT.force_kN == 0.0 and coupling.WITHOUT_MOMENT.bg_m == 0.0
    case = ykq_engine.paper_case()
    moments = [c.moment_kNm for c in case.couplings]
    assert moments[0] == 0.0
    assert close(moments[1], 0.5284 * 80.0)
    assert close(moments[2], 0.6039 * 140.0)
    assert close(moments[3], 0.6341 * 200.0)
    # Table 4: offsets of cases 2-4 over case 1 are 4.697, 9.394, 14.091 kN = M / a, a = 9 m
    assert [round(m / 9.0, 3) for m in moments[1:]] == [4.697, 9.394, 14.091]


# --------------------------------------------------------------------------------------------
# profile
# --------------------------------------------------------------------------------------------

def test_s78_passes_through_nodes():
    prof = ykq_engine.s78()
    assert len(prof.lateral_mm) >= 3
    assert all(b > a for a, b in zip(prof.lateral_mm, prof.lateral_mm[1:], strict=False))
    for y, d in zip(prof.lateral_mm, prof.delta_r_mm, strict=True):
        assert prof.delta_r_at_mm(y) == d
    assert prof.delta_r_at_mm(0.0) == 0.0
    assert prof.lateral_mm[0] <= -30.0 and prof.lateral_mm[-1] >= 5.0


def test_wheel_delta_r_sign_convention():
    prof = ykq_engine.s78()
    dr_e, dr_i = wheel_delta_r_mm(prof, 5.0, 25.0)
    assert dr_e == prof.delta_r_at_mm(5.0)
    assert dr_i == prof.delta_r_at_mm(-30.0)
    assert dr_e > 0 > dr_i
    # a profile with a known quadratic shape: the interior wheel reads -(y_c + S)
    lin = Profile("q", (-40.0, -20.0, 0.0, 10.0, 20.0), tuple(0.01 * y * y + 0.1 * y for y in
                                                               (-40.0, -20.0, 0.0, 10.0, 20.0)))
    dr_e, dr_i = wheel_delta_r_mm(lin, np.array([2.0, -7.0]), 20.0)
    np.testing.assert_allclose(dr_e, [0.01 * 4 + 0.2, 0.01 * 49 - 0.7], rtol=1e-12)
    np.testing.assert_allclose(dr_i, [0.01 * 22 ** 2 - 2.2, 0.01 * 13 ** 2 - 1.3], rtol=1e-12)


def test_load_profile_csv_header_and_comments(tmp_path):
    path = tmp_path / "worn.csv"
    path.write_text("# a measured profile\nlateral_mm,delta_r_mm\n-35,-1.5\n# mid comment\n"
                    "-10,-0.4\n0,0\n5,1.2\n10,4.5\n", encoding="utf-8")
    prof = load_profile_csv(path)
    assert prof.name == "worn"
    assert prof.lateral_mm == (-35.0, -10.0, 0.0, 5.0, 10.0)
    assert prof.delta_r_mm == (-1.5, -0.4, 0.0, 1.2, 4.5)
    no_header = tmp_path / "plain.csv"
    no_header.write_text("-35,-1.5\n0,0\n10,4.5\n", encoding="utf-8")
    p2 = load_profile_csv(no_header, name="X")
    assert p2.name == "X" and p2.lateral_mm == (-35.0, 0.0, 10.0)


def test_load_profile_csv_rejects_non_numeric(tmp_path):
    path = tmp_path / "bad_row.csv"
    path.write_text("lateral_mm,delta_r_mm\n-35,-1.5\n0,zero\n10,4.5\n", encoding="utf-8")
    with pytest.raises(ValueError) as err:
        load_profile_csv(path)
    assert str(path) in str(err.value)


def test_load_profile_csv_rejects_non_increasing(tmp_path):
    path = tmp_path / "unsorted.csv"
    path.write_text("lateral_mm,delta_r_mm\n-35,-1.5\n5,1.2\n0,0\n10,4.5\n", encoding="utf-8")
    with pytest.raises(ValueError) as err:
        load_profile_csv(path)
    assert str(path) in str(err.value)
    assert "increasing" in str(err.value)
    dup = tmp_path / "duplicate.csv"
    dup.write_text("-35,-1.5\n0,0\n0,0.1\n10,4.5\n", encoding="utf-8")
    with pytest.raises(ValueError) as err:
        load_profile_csv(dup)
    assert str(dup) in str(err.value)


def test_pchip_equals_scipys_monotone_cubic():
    """interpolation.pchip (the buffer characteristic's curve) is SciPy's PchipInterpolator,
    written in numpy so that the engine needs no SciPy at run time."""
    from scipy.interpolate import PchipInterpolator

    from ykq_engine.interpolation import pchip
    rng = np.random.default_rng(7)
    for _ in range(300):
        x = np.sort(rng.choice(np.arange(0.0, 120.0, 0.5), size=rng.integers(2, 9), replace=False))
        y = rng.normal(size=x.size) * 50.0
        if rng.random() < 0.5:
            y = np.cumsum(np.abs(y))
        xq = np.linspace(x[0], x[-1], 41)
        np.testing.assert_allclose(pchip(x, y, xq), PchipInterpolator(x, y)(xq), rtol=0, atol=1e-12 * np.abs(y).max())
    # the default buffer characteristic through the paper's points is monotone between them
    from ykq_engine.coupling.geometry import default_buffer_characteristic
    b = default_buffer_characteristic()
    f = b.force_at_kN(np.linspace(0.0, b.max_stroke_mm, 1001))
    assert np.all(np.diff(f) > 0) and abs(b.force_at_kN(48.0) - 140.0) < 1e-12
