"""Propelling through an S-curve (ykq_engine.propelling.s_curve; docs/method.md, "Propelling through an
S-curve"): the geometry, the end forces, the equilibrium along the layout and Z_max."""

import math
from dataclasses import replace

import numpy as np
import pytest

import ykq_engine
from ykq_engine.case import CouplingCase
from ykq_engine.coupling import loads as coupling
from ykq_engine.propelling import s_curve as sc

PAPER = "examples/paper_ks_r150.toml"


@pytest.fixture(scope="module")
def paper():
    return ykq_engine.load_case(PAPER)


def _wagon(case):
    g = coupling.geometry_of(case)
    return g, sc.Wagon(g.length_over_buffers_m, g.pitch_m)


#: theta at R = 150 m for L = 13.86 m, a = 9 m, by hand: atan(6.93 / sqrt(150^2 - 4.5^2))
#: = atan(6.93 / 149.932485) = atan(0.0462208) = 0.0461879 rad
THETA_150 = 0.0461879


def test_in_a_curve_the_end_angles_are_the_uniform_curves(paper):
    g, w = _wagon(paper)
    t = sc.train(sc.Layout(150.0, 150.0, 0.0), np.array([-40.0, 40.0]), w)
    assert t.front.angle_rad == pytest.approx([THETA_150, -THETA_150], abs=1e-7)
    assert t.rear.angle_rad == pytest.approx([THETA_150, -THETA_150], abs=1e-7)
    assert np.max(np.abs([t.front.offset_mm, t.rear.offset_mm])) < 1e-9  # the ends meet
    assert t.front.angle_rad[0] == pytest.approx(0.5 * float(
        ykq_engine.coupling.geometry.relative_yaw_rad(150.0, 13.86, 9.0)), abs=1e-12)


def test_lateral_components_are_z_times_the_end_angles(paper):
    """Deep in a 150 m curve, buffers pushing Z = 200 kN: each end's lateral component is
    Z sin(theta) = 200 x 0.0461715 = 9.2343 kN outwards, 18.4686 kN together; the moment is 0.
    Tension through the draw gear (Z = -200 kN) gives the same inwards."""
    g, w = _wagon(paper)
    t = sc.train(sc.Layout(150.0, 150.0, 0.0), np.array([-40.0]), w)
    f = sc.end_forces(t, g, np.array([[200.0, -200.0]]))
    assert f.end_lateral_kN[0, 0] == pytest.approx([9.2343, 9.2343], abs=1e-4)
    assert f.lateral_kN[0] == pytest.approx([18.4686, -18.4686], abs=1e-4)
    assert f.moment_kNm[0] == pytest.approx([0.0, 0.0], abs=1e-9)
    # as the uniform-curve model's -2 Z sin(theta) with the train force -Z
    assert f.lateral_kN[0, 0] == pytest.approx(-2.0 * -200.0 * math.sin(THETA_150), rel=1e-5)


def test_across_the_inflection_the_offset_tilts_the_buffer_force(paper):
    """With the coupling slack (Z = 300 kN) the buffers carry Z along their contact normal,
    tilted by phi = asin(e / 2 rho) from the bisector: the front end's lateral force is
    Z sin(theta_f - phi_f) (S6)-(S7)."""
    g, w = _wagon(paper)
    t = sc.train(sc.Layout(150.0, 150.0, 0.0), np.array([-5.0]), w)
    f = sc.end_forces(t, g, np.array([[300.0]]))
    theta, e = float(t.front.angle_rad[0]), float(t.front.offset_mm[0])
    assert abs(e) > 100.0  # the neighbour ahead is in the other curve: the ends are offset
    phi = math.asin(e / (2.0 * g.buffer_head_radius_mm))
    assert f.states[0].coupling_slack[0, 0]
    assert f.end_lateral_kN[0, 0, 0] == pytest.approx(300.0 * math.sin(theta - phi), rel=1e-9)
    assert f.end_longitudinal_kN[0, 0, 0] == pytest.approx(-300.0 * math.cos(theta - phi), rel=1e-9)


def test_a_straight_line_gives_no_lateral_force(paper):
    g, w = _wagon(paper)
    t = sc.train(sc.Layout(150.0, 150.0, 200.0), np.linspace(-20.0, 20.0, 5), w)
    f = sc.end_forces(t, g, np.array([[0.0, 100.0, 400.0, -300.0]]))
    assert np.all(t.front.angle_rad == 0.0) and np.all(t.rear.angle_rad == 0.0)
    assert np.max(np.abs(f.lateral_kN)) == 0.0
    assert np.max(np.abs(f.moment_kNm)) < 1e-12
    # the front end is pushed back by a compressive force, pulled forward by a tensile one
    assert f.end_longitudinal_kN[1, :, 0] == pytest.approx([0.0, -100.0, -400.0, 300.0], abs=1e-9)
    assert f.end_longitudinal_kN[1, :, 1] == pytest.approx([0.0, 100.0, 400.0, -300.0], abs=1e-9)


def _uniform(case, z_kN, speed_kmh):
    """Today's uniform-curve (both ends) sweep of one geometry coupling case at train force -Z."""
    c = replace(CouplingCase.from_preset("b36_none", force_from="geometry"), train_force_kN=-z_kN)
    u = replace(case, couplings=(c,), method=replace(case.method, coupling_model="both_ends"))
    return ykq_engine.sweep(u, speeds=[speed_kmh]).cases[0]


@pytest.mark.parametrize("wind", ["with_F_cn", "worst"])
@pytest.mark.parametrize("z_kN", [0.0, 150.0])
def test_in_the_curves_the_results_are_the_uniform_curves(paper, z_kN, wind):
    """Stations where the three wagons lie in one curve give the both-ends uniform-curve result
    (the same equilibrium, Y/Q and |sum Y| to 1e-9), at Z = 0 and with a compressive force, with
    the paper's wind rule and with both wind directions."""
    paper = paper.set("track.wind_direction", wind)
    lay = sc.Layout(150.0, 150.0, 0.0)
    m = sc.evaluate(paper, lay, [-40.0, 40.0], [z_kN])
    ref = _uniform(paper, z_kN, paper.propel.speed_kmh)
    for i in (0, 1):  # curve 1 and curve 2 (the mirror image)
        assert m.yq_flange[i, 0] == pytest.approx(ref.YQ_flange[0], abs=1e-9)
        assert m.sum_y_abs_kN[0, i, 0] == pytest.approx(ref.SumY1_abs_kN[0], abs=1e-9)
        assert m.sum_y_abs_kN[1, i, 0] == pytest.approx(ref.SumY2_abs_kN[0], abs=1e-9)
    assert m.admissible.all()
    assert m.yq_flange[0, 0] > 0.2  # a flange touches: the comparison is not of zeros


def test_mirrored_layout_gives_mirrored_results(paper):
    lay = sc.Layout(150.0, 200.0, 3.0)
    s, z = np.linspace(-25.0, 25.0, 11), np.array([0.0, 120.0, 250.0])
    a, b = sc.evaluate(paper, lay, s, z), sc.evaluate(paper, lay.mirrored(), s, z)
    assert b.front_angle_rad == pytest.approx(-a.front_angle_rad, abs=1e-12)
    assert b.rear_offset_mm == pytest.approx(-a.rear_offset_mm, abs=1e-9)
    assert b.lateral_kN == pytest.approx(-a.lateral_kN, abs=1e-9)
    assert b.moment_kNm == pytest.approx(-a.moment_kNm, abs=1e-9)
    for x, y in ((a.yq_flange, b.yq_flange), (a.sum_y_abs_kN, b.sum_y_abs_kN), (a.margin_mm, b.margin_mm)):
        assert y == pytest.approx(x, abs=1e-9)
    assert (b.yq_wheel == a.yq_wheel).all()
    assert np.ptp(a.yq_flange[:, 1]) > 0.1  # the stations differ: the comparison is not trivial


def test_the_reverse_curve_is_worse_than_the_uniform_curve(paper):
    """Across the inflection the ends' lateral forces turn the wagon: Y/Q rises above the
    uniform curve's at the same force, and the buffer overlap margin falls."""
    lay = sc.Layout(150.0, 150.0, 0.0)
    s = sc.stations_m(paper, lay, 41)
    m = sc.evaluate(paper, lay, s, [100.0])
    in_curve = m.yq_flange[0, 0]
    assert np.nanmax(m.yq_flange[:, 0]) > in_curve + 0.2
    assert np.min(m.margin_mm[:, 0]) < m.margin_mm[0, 0] - 20.0
    # the margin in the curve: half the 370 mm head less rho sin(theta) = 1500 x 0.0461715
    assert m.margin_mm[0, 0] == pytest.approx(185.0 - 69.257, abs=1e-3)


def test_z_max_of_the_paper_wagon(paper):
    r = sc.propel(paper)
    assert set(r.results) == {("empty", 0.0), ("empty", 6.0)}
    no_straight, short = r.results[("empty", 0.0)], r.results[("empty", 6.0)]
    for res in (no_straight, short):
        assert res.reached and res.z_max_limit == "Y/Q"
        m = sc.evaluate(paper, res.map.layout, res.map.station_m, [res.z_max_kN - 0.01, res.z_max_kN + 0.01])
        assert m.passes[:, 0].all() and not m.passes[:, 1].all()  # Z_max to 0.01 kN
    assert no_straight.z_max_kN == pytest.approx(116.85, abs=0.01)
    assert short.z_max_kN == pytest.approx(118.63, abs=0.01)


def test_the_loaded_wagon_is_assessed_too(paper):
    """With a payload the empty and the loaded wagon are both assessed on both layouts; the
    heavier wheels hold a larger force, Prud'homme's |sum Y| (whose limit grows with Q0 by
    2/3 only) sets it."""
    r = sc.propel(paper.set("wagon.payload_t", 26.8), count=51, forces=26)
    assert set(r.results) == {(s, x) for s in ("empty", "loaded") for x in (0.0, 6.0)}
    for straight in (0.0, 6.0):
        empty, loaded = r.results[("empty", straight)], r.results[("loaded", straight)]
        assert loaded.z_max_kN > 2.0 * empty.z_max_kN
        assert loaded.z_max_limit == "sum Y" and empty.z_max_limit == "Y/Q"
        assert loaded.map.sum_y_limit_kN > empty.map.sum_y_limit_kN


def test_each_axles_quotient_and_the_largest(paper):
    """The flanging wheel's Y/Q of each axle (over every admissible state, wind and curve): the
    larger of the two is the wagon's Y/Q at every station and force; the axle it names is the
    one of the wheel reported."""
    for wind in ("with_F_cn", "worst"):
        case = paper.set("track.wind_direction", wind)
        lay = sc.Layout(150.0, 150.0, 0.0)
        m = sc.evaluate(case, lay, sc.stations_m(case, lay, 41), np.linspace(0.0, 300.0, 7))
        ok = np.isfinite(m.yq_flange)
        np.testing.assert_allclose(np.max(m.yq_axle, axis=0)[ok], m.yq_flange[ok], rtol=0, atol=1e-12)
        axle1 = np.char.startswith(m.yq_wheel.astype(str), "axle 1")
        assert np.all(m.yq_axle[0][ok & axle1] == m.yq_flange[ok & axle1])
        assert np.any(ok & ~axle1) and np.any(ok & axle1)  # both axles flange somewhere
