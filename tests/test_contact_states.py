"""Contact states of the two axles and the wheel forces (docs/method.md, "Contact states",
"Wheel forces"; issue 8).

Reference values are written out by hand from the engine's forces (sums, quotients) or come
from an independent re-implementation of the paper's rule (secant if g(p_s) > 0, rope if
g(p_c) < 0, else the bisected free root), written here as the engine had it before the
contact states were added."""

from __future__ import annotations

import numpy as np
import pytest
from case_helpers import paper_masses
from hypothesis import HealthCheck, assume, example, given, settings, strategies as st

import ykq_engine
from ykq_engine import assessment, equilibrium, forces, sweeping as sweep_mod, wheel_forces
from ykq_engine.case import CouplingCase
from ykq_engine.derived import derive, speeds_kmh

SETTINGS = settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def base(variant="paper"):
    """The paper case in ``variant`` with the front end's coupling moment (the state found for
    one moment is what these tests check); the consistent variant with the paper's masses and
    load transfer (switches A7 and A8), on which the states below were checked by hand."""
    case = ykq_engine.paper_case().set("method.coupling_model", "front_end")
    return case if variant == "paper" else paper_masses(case)


def with_coupling(case, force_kN, bg_m):
    return ykq_engine.Case(**{**case.__dict__,
                              "couplings": (CouplingCase("test", True, "custom", 0.0, force_kN, bg_m),)})


def single_speed(case, v):
    """The grid v, v + 50, ... (the tests look at v)."""
    return case.set("speed.first_kmh", v).set("speed.step_kmh", 50.0).set("speed.include_vmax", False)


def solved(case, speeds=None):
    """equilibrium.solve driven by sweep.loads, as the sweep does (one wind direction)."""
    d = derive(case)
    v = speeds_kmh(case) if speeds is None else np.asarray(speeds, dtype=float)
    f_cn = forces.uncompensated_centrifugal_kN(v, case.track.radius_m, d.cant_mm / 1000, case.track.half_gauge_m,
                                               d.suspended_mass_t, case.wagon.flexibility)
    _, f_v_eq, dq, q_e, q_i = sweep_mod.loads(case, d, f_cn)
    m_tlc = np.array([c.moment_kNm for c in case.couplings])[:, None]
    ev = equilibrium._Evaluator(sweep_mod.model(case), f_cn + f_v_eq, m_tlc, q_e, q_i,
                                dq / d.wheel_load_kN * case.track.half_gauge_m)
    eq = equilibrium.solve(ev.m, ev.f, ev.m_tlc, ev.n_e, ev.n_i, ev.eta)
    return eq, ev, q_e, q_i


def paper_rule(ev):
    """The paper's positions by its rule (the engine before issue 8): position, p, P1, P2."""
    m = ev.m
    shape = np.broadcast_shapes(np.shape(ev.f), np.shape(ev.m_tlc), np.shape(ev.n_e))
    g_c = np.broadcast_to(ev.free_residual(m.p_rope_m), shape)
    g_s = np.broadcast_to(ev.free_residual(m.p_secant_m), shape)
    pos = np.where(g_s > 0, equilibrium.SECANT, np.where(g_c < 0, equilibrium.ROPE, equilibrium.FREE))
    p = np.where(pos == equilibrium.SECANT, m.p_secant_m, m.p_rope_m) * np.ones(shape)
    free = pos == equilibrium.FREE
    if np.any(free):
        sub = ev.subset(shape, free)
        lo, hi = p[free], np.broadcast_to(m.p_secant_m, shape)[free]
        for _ in range(int(np.ceil(np.log2(float(np.max(hi - lo)) / 1e-10)))):
            mid = 0.5 * (lo + hi)
            right = sub.free_residual(mid) > 0.0
            lo, hi = np.where(right, mid, lo), np.where(right, hi, mid)
        p[free] = 0.5 * (lo + hi)
    big_a, big_b = ev.linear_terms(p, *ev.states(p))
    p2 = np.where(free, 0.0, (big_a * p - big_b) / m.pitch_m)
    return pos, p, big_a - p2, p2


# --------------------------------------------------------------------------------------------
# wheel forces of the paper case
# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("variant", ["paper", "consistent"])
def test_wheel_forces_add_up_to_the_axle_forces_and_balance(variant):
    """Secant position at every Table 4 speed: the exterior rail's flange force P1 acts on
    axle 1's exterior wheel, the interior rail's P2 on axle 2's interior wheel; the four wheel
    forces satisfy the force and the moment equation (docs/method.md, "Wheel forces")."""
    case = base(variant)
    eq, ev, q_e, q_i = solved(case)
    w = wheel_forces.wheel_forces(eq, q_e, q_i)
    assert np.all(eq.position == equilibrium.SECANT) and np.all(eq.admissible)
    ax1, ax2 = eq.axle1, eq.axle2
    np.testing.assert_array_equal(w.Y_kN[0], ax1.t_ey_kN + eq.P1_kN)  # axle 1 exterior: flange
    np.testing.assert_array_equal(w.Y_kN[1], ax1.t_iy_kN)
    np.testing.assert_array_equal(w.Y_kN[2], ax2.t_ey_kN)
    np.testing.assert_array_equal(w.Y_kN[3], ax2.t_iy_kN + eq.P2_kN)  # axle 2 interior: flange
    np.testing.assert_allclose(w.Y_kN[0] + w.Y_kN[1], eq.Y1_kN, rtol=0, atol=1e-12)
    np.testing.assert_allclose(w.Y_kN[2] + w.Y_kN[3], w.sum_Y_kN[1], rtol=0, atol=1e-12)
    p, a = eq.polar_distance_m, 9.0
    lever = p + a / 2 if variant == "paper" else p - a / 2
    f = ev.f
    y_sum = w.Y_kN.sum(axis=0)
    np.testing.assert_allclose(y_sum + f, 0.0, atol=1e-10)  # force: sum of the four wheels + F
    moment = ((w.Y_kN[0] + w.Y_kN[1]) * p + (w.Y_kN[2] + w.Y_kN[3]) * (p - a) + f * lever
              + ax1.moment_x_kNm + ax2.moment_x_kNm - ev.m_tlc)
    np.testing.assert_allclose(moment, 0.0, atol=1e-9)
    # quotients: exterior wheels -Y/Q_e, interior +Y/Q_i; the flanging wheels are e1 and i2
    np.testing.assert_array_equal(w.YQ[0], -w.Y_kN[0] / q_e)
    np.testing.assert_array_equal(w.YQ[3], w.Y_kN[3] / q_i)
    np.testing.assert_array_equal(w.in_contact, np.array([True, False, False, True])[:, None, None]
                                  * np.ones_like(w.YQ, dtype=bool))
    np.testing.assert_array_equal(w.YQ_flange, np.maximum(w.YQ[0], w.YQ[3]))


def test_flanging_wheel_quotients_of_issue_8():
    """R = 150 m, case (1): the consistent variant (paper's wind rule) at V = 0 has the
    flanging wheel's Y_e1/Q_e = 9.561/38.042 = 0.251, while the paper's quotient |Y1|/Q shows
    0.057; the trailing axle's interior wheel carries P2 = +25.68 kN and is the largest, 0.288.
    At V_max 0.308 (axle 1 exterior); the paper variant at V_max 0.496."""
    cons = ykq_engine.sweep(base("consistent")
                            .set("speed.first_kmh", 0.0)).by_number(1)
    assert cons.speed_kmh[0] == 0.0 and cons.position[0] == "secant"
    assert cons.Y_e1_kN[0] == pytest.approx(-9.561, abs=5e-4)
    assert cons.Q_e_kN[0] == pytest.approx(38.042, abs=5e-4)
    assert cons.YQ_e1[0] == pytest.approx(9.561 / 38.042, abs=2e-5)
    assert cons.Y_over_Q[0] == pytest.approx(0.0568, abs=5e-5)  # the paper's quotient, unchanged
    assert cons.P2_kN[0] == pytest.approx(25.679, abs=5e-4)
    assert cons.YQ_i2[0] == pytest.approx(0.2882, abs=5e-5)
    assert (cons.YQ_flange[0], cons.YQ_flange_wheel[0]) == (cons.YQ_i2[0], "axle 2 interior")
    assert cons.YQ_flange[-1] == pytest.approx(15.641 / 50.700, abs=5e-5)
    assert cons.YQ_flange_wheel[-1] == "axle 1 exterior"
    assert cons.YQ_flange[-1] == pytest.approx(0.3085, abs=5e-5)
    paper = ykq_engine.sweep(ykq_engine.paper_case()).by_number(1)
    assert paper.YQ_flange[-1] == pytest.approx(0.4962, abs=5e-5) and paper.YQ_flange_wheel[-1] == "axle 1 exterior"
    assert paper.YQ_flange[-1] == pytest.approx(-paper.Y_e1_kN[-1] / paper.Q_e_kN[-1], rel=1e-15)
    assert paper.Y_over_Q[-1] == pytest.approx(0.298, abs=5e-4)  # Table 4
    for cr in (cons, paper):
        np.testing.assert_array_equal(cr.SumY1_kN, cr.Y1_kN)
        np.testing.assert_allclose(cr.Y_e1_kN + cr.Y_i1_kN, cr.Y1_kN, rtol=0, atol=1e-12)
        np.testing.assert_allclose(cr.Y_e2_kN + cr.Y_i2_kN, cr.SumY2_kN, rtol=0, atol=1e-12)
        assert set(cr.contact_1) == {"exterior"} and set(cr.contact_2) == {"interior"}


# --------------------------------------------------------------------------------------------
# the paper's positions are unchanged where they are admissible
# --------------------------------------------------------------------------------------------

@st.composite
def cases(draw, variants=("paper", "consistent")):
    case = base(draw(st.sampled_from(variants)))
    case = case.set("track.radius_m", draw(st.floats(100.0, 350.0)))
    case = case.set("wagon.pitch_m", draw(st.floats(4.0, 10.0)))
    case = case.set("wagon.wheel_load_t", draw(st.floats(3.0, 10.0)))
    case = case.set("wagon.tare_t", draw(st.floats(10.0, 30.0)))
    case = case.set("track.wind_direction",
                    draw(st.sampled_from(("with_F_cn", "worst", "exterior", "interior", "none"))))
    case = case.set_coupling(1, force_kN=draw(st.floats(0.0, 400.0)), bg_m=draw(st.floats(0.0, 1.0)))
    case = case.set_coupling(2, force_kN=draw(st.floats(0.0, 400.0)))
    case = case.set_coupling(3, force_kN=draw(st.floats(0.0, 400.0)), bg_m=draw(st.floats(0.0, 1.0)))
    case = case.set("speed.first_kmh", 0.0).set("speed.step_kmh", draw(st.sampled_from((1.0, 2.5, 5.0))))
    assume(not ykq_engine.validate(case))
    return case


def _two_free_roots():
    """The consistent variant at R = 145.5 m, a = 4 m, case (2) at 146 kN with BG = 0.7 m (the
    others without moment; ``set_coupling`` counts from 0): at 41 km/h the free
    edge has a second stable root beside the paper's free position (both free, both
    admissible, 0.56 mm apart in p past a jump of the residual), so the position is "several"
    although one configuration is admissible."""
    case = base("consistent").set("track.radius_m", 145.5).set("wagon.pitch_m", 4.0)
    case = case.set("wagon.wheel_load_t", 9.0234375).set("wagon.tare_t", 14.09375)
    case = case.set_coupling(1, force_kN=146.0, bg_m=0.7).set_coupling(2, force_kN=0.0)
    case = case.set_coupling(3, force_kN=0.0, bg_m=0.0)
    return case.set("speed.first_kmh", 0.0).set("speed.step_kmh", 1.0)


@SETTINGS
@given(case=cases())
@example(case=_two_free_roots())
def test_paper_positions_unchanged_where_admissible(case):
    case = case.set("track.wind_direction", "with_F_cn")
    eq, ev, _, _ = solved(case)
    pos, p, p1, p2 = paper_rule(ev)
    ok = (p1 < 0) & np.where(pos == equilibrium.ROPE, p2 < 0, True) & np.where(pos == equilibrium.SECANT, p2 > 0, True)
    assert np.all(eq.configuration[ok] == pos[ok])
    for got, ref in ((eq.polar_distance_m, p), (eq.P1_kN, p1), (eq.P2_kN, p2)):
        np.testing.assert_array_equal(got[ok], ref[ok])  # bit-identical
    # where the paper's position is the only admissible state, it is the position; a second
    # root of the same configuration (an edge's other stable root, ``eq.alternatives``) is a
    # second state although it sets no other bit of the mask
    other_root = np.zeros(pos.shape, bool)
    for alt in eq.alternatives:
        other_root |= alt.where
    single = ok & (eq.admissible_mask == (1 << pos)) & ~other_root
    assert np.all(eq.position[single] == pos[single]) and np.all(eq.admissible[single])
    assert np.all(eq.position[ok & other_root] == equilibrium.SEVERAL)


def test_a_second_free_root_makes_the_position_several():
    """The example above by its numbers: case (2) at 41 km/h has two free positions."""
    eq, ev, _, _ = solved(_two_free_roots().set("track.wind_direction", "with_F_cn"))
    k = 41
    assert eq.configuration[1, k] == equilibrium.FREE and eq.position[1, k] == equilibrium.SEVERAL
    assert eq.admissible_mask[1, k] == 1 << equilibrium.FREE
    (alt,) = [a for a in eq.alternatives if a.where[1, k]]
    assert alt.configuration == equilibrium.FREE
    assert eq.P1_kN[1, k] == pytest.approx(-24.0505, abs=1e-4)
    assert alt.P2_kN[0] == 0.0 and alt.P1_kN[0] < 0.0  # free: P2 = 0, axle 1 on the exterior rail
    # a different root, not the same one twice: 0.56 mm further along p (axle 2 0.0154 mm further
    # in), past an upward jump of the residual (g goes from -0.035 to +0.015 kN m at p = 3.14581 m)
    assert eq.y_c2_mm[1, k] - alt.y_c2_mm[0] == pytest.approx(0.0154, abs=2e-4)
    assert alt.P1_kN[0] == pytest.approx(eq.P1_kN[1, k], abs=2e-3)


# --------------------------------------------------------------------------------------------
# the inadmissible states issue 8 lists
# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("variant,radius,force,expected,p1,p2", [
    ("consistent", 150.0, 300.0, "rope-interior", 1.671, 5.090),
    ("consistent", 150.0, 400.0, "secant-reversed", 9.264, -1.534),
    ("consistent", 250.0, 250.0, "rope-interior", 0.769, 10.668),
    ("consistent", 350.0, 250.0, "rope-interior", 3.422, 12.691),
    ("paper", 350.0, 200.0, "rope-interior", 11.286, 1.699),
])
def test_states_with_axle_1_pulled_onto_the_exterior_rail_are_replaced(variant, radius, force, expected, p1, p2):
    """BG = 0.6341 m, V = 0: the paper's rule puts axle 1 on the exterior rail with P1 > 0 (the
    rail pulling the flange); the solver returns the admissible state instead: axle 1 on the
    interior rail (P1 > 0 pushes its interior wheel outwards), axle 2 on the interior rail
    (P2 > 0) or the exterior rail (P2 < 0)."""
    case = single_speed(with_coupling(base(variant)
                                      .set("track.radius_m", radius), force, 0.6341), 0.0)
    eq, ev, _, _ = solved(case, [0.0])
    pos, _, old_p1, _ = paper_rule(ev)
    assert pos[0, 0] in (equilibrium.SECANT, equilibrium.ROPE) and old_p1[0, 0] > 0.0
    cr = ykq_engine.sweep(case).cases[0]
    assert cr.position[0] == expected and cr.admissible[0]
    assert cr.P1_kN[0] == pytest.approx(p1, abs=5e-4) and cr.P2_kN[0] == pytest.approx(p2, abs=5e-4)
    d = derive(case)
    lo = -(5.0 + d.overwidening_mm)
    assert cr.contact_1[0] == "interior" and cr.y_c1_mm[0] == lo
    p_expected = 4.5 if expected == "rope-interior" else 4.5 - radius * (10.0 + d.overwidening_mm) / 1000 / 9.0
    assert cr.polar_distance_m[0] == pytest.approx(p_expected, abs=1e-12)
    assert cr.y_c2_mm[0] == pytest.approx(lo if expected == "rope-interior" else 5.0, abs=1e-9)
    # the interior wheel of axle 1 carries P1 (the exterior one only its creep force) and
    # presses its flange against the interior rail
    assert cr.Y_i1_kN[0] == pytest.approx(cr.T_y1_kN[0] - cr.Y_e1_kN[0] + cr.P1_kN[0], abs=1e-12)
    assert cr.YQ_i1[0] == pytest.approx(cr.Y_i1_kN[0] / cr.Q_i_kN[0], rel=1e-15) and cr.YQ_i1[0] > 0


def test_paper_variant_r350_reports_what_issue_8_found():
    """Paper variant, R = 350 m, F = 200 kN (BG 0.6341 m), V = 0: the paper's rule gives the
    secant position with P1 = +10.5 kN and Y/Q 0.617 (issue 8); now both axles on the interior rail."""
    case = single_speed(with_coupling(base().set("track.radius_m", 350.0), 200.0, 0.6341), 0.0)
    eq, ev, q_e, q_i = solved(case, [0.0])
    pos, p, p1, p2 = paper_rule(ev)
    assert pos[0, 0] == equilibrium.SECANT and p1[0, 0] == pytest.approx(10.5, abs=0.05)
    y1_old = (p1 + ev.states(p)[0].t_y_kN)[0, 0]
    assert wheel_forces.derailment_quotient(y1_old, q_e, q_i)[0] == pytest.approx(0.617, abs=5e-4)
    assert eq.position[0, 0] == equilibrium.ROPE_INTERIOR and eq.admissible[0, 0]


def test_several_admissible_states_are_flagged():
    """Consistent, R = 150 m, F = 300 kN, BG 0.6341 m, V = 20 km/h: the secant position
    (P1 = -0.265 kN) and both axles on the interior rail are both admissible (the saturated
    creep forces give a hysteresis band): 'several', assessable with the worse of the two, the
    secant's numbers shown and the other state's beside them."""
    case = single_speed(with_coupling(base("consistent"), 300.0, 0.6341), 20.0)
    cr = ykq_engine.sweep(case).cases[0]
    assert cr.position[0] == "several" and cr.configuration[0] == "secant" and cr.admissible[0]
    assert cr.P1_kN[0] == pytest.approx(-0.2646, abs=5e-5) and cr.P2_kN[0] == pytest.approx(3.1055, abs=5e-5)
    assert cr.message[0].startswith("several admissible contact states (secant, rope-interior; hysteresis): "
                                    "the worse is assessed")
    assert cr.other_state[0] == "rope-interior"
    # the other state by hand: both axles on the interior rail (p = a/2, y_c = -(5 + 25) mm)
    ri = single_speed(with_coupling(base("consistent"), 300.0, 0.6341), 20.0)
    d = derive(ri)
    f_cn = forces.uncompensated_centrifugal_kN(np.array([20.0]), 150.0, d.cant_mm / 1000, 0.75,
                                               d.suspended_mass_t, ri.wagon.flexibility)
    _, f_v_eq, dq, q_e, q_i = sweep_mod.loads(ri, d, f_cn)
    ev = equilibrium._Evaluator(sweep_mod.model(ri, d), f_cn + f_v_eq, np.array([0.6341 * 300.0]), q_e, q_i,
                                dq / d.wheel_load_kN * 0.75)
    st = ev.states(np.array([4.5]), y1_mm=np.array([-30.0]))
    p1, p2 = ev.flange_forces(np.array([4.5]), st)
    assert p1[0] > 0 and p2[0] > 0  # both interior flanges pushed outwards: admissible
    y1_other = p1[0] + st[0].t_y_kN[0]
    assert cr.Y1_other_kN[0] == pytest.approx(y1_other, abs=1e-9)
    yq_ri = max((st[0].t_iy_kN[0] + p1[0]) / q_i[0], (st[1].t_iy_kN[0] + p2[0]) / q_i[0])  # interior wheels
    assert cr.YQ_flange_other[0] == pytest.approx(yq_ri, abs=1e-9)
    secant_yq = max(cr.YQ_e1[0], cr.YQ_i2[0])  # the secant's flanging wheels
    assert cr.YQ_flange[0] == pytest.approx(max(secant_yq, yq_ri), abs=1e-12)


def test_no_admissible_state_is_flagged():
    """Paper variant, a = 4 m, R = 140 m, F = 150 kN, BG 0.634 m, V = 20 km/h: the rope
    position has P1 = +0.070 kN, and no other state is found (axle 2's own equilibrium folds:
    docs/method.md): 'none', not assessable, the rope position's numbers."""
    case = single_speed(with_coupling(base().set("wagon.pitch_m", 4.0).set("track.radius_m", 140.0),
                                      150.0, 0.634), 20.0)
    cr = ykq_engine.sweep(case).cases[0]
    assert cr.position[0] == "none" and cr.configuration[0] == "rope" and not cr.admissible[0]
    assert cr.P1_kN[0] == pytest.approx(0.0701, abs=5e-5)
    assert cr.message[0] == ("no admissible contact state found: not assessable; the numbers are those of rope "
                             "(axle 1 flange on the exterior rail, axle 2 flange on the exterior rail), which is "
                             "not admissible: P1 >= 0 would pull axle 1's flange onto the exterior rail")
    assert assessment.assess(ykq_engine.sweep(case)).verdict == "not assessable"


def test_no_flange_contact_on_either_axle():
    """A = 4 m pitch in a wide curve (R = 2000 m, S = 0 given), F = 50 kN, BG 0.634 m,
    V = 84 km/h: neither flange touches (the nested bisection on y_c1 and p): P1 = P2 = 0, both
    axles inside their play, and the creep forces alone balance F (to the bisection's tolerance)."""
    case = single_speed(with_coupling(base("consistent")
                                      .set("wagon.pitch_m", 4.0).set("track.overwidening_mm", 0.0)
                                      .set("track.radius_m", 2000.0), 50.0, 0.634), 84.0)
    cr = ykq_engine.sweep(case).cases[0]
    assert cr.position[0] == "no-flange" and cr.admissible[0]
    assert cr.P1_kN[0] == 0.0 and cr.P2_kN[0] == 0.0
    assert -5.0 < cr.y_c1_mm[0] < 5.0 and -5.0 < cr.y_c2_mm[0] < 5.0
    assert cr.y_c1_mm[0] - cr.y_c2_mm[0] == pytest.approx(4.0 / 2000.0 * (cr.polar_distance_m[0] - 2.0) * 1000,
                                                          abs=1e-9)
    assert abs(cr.T_y1_kN[0] + cr.T_y2_kN[0] + cr.F_cn_kN[0] + cr.F_v_kN[0]) < 1e-9
    assert (cr.YQ_flange[0], cr.YQ_flange_wheel[0]) == (0.0, "none")
    assert cr.contact_1[0] == cr.contact_2[0] == "none"


# --------------------------------------------------------------------------------------------
# no inadmissible state is ever returned as valid
# --------------------------------------------------------------------------------------------

@SETTINGS
@given(case=cases())
def test_no_inadmissible_state_is_returned_as_valid(case):
    """Every point flagged admissible: its flange forces push the wheels away from the rails
    they touch, a free axle has no flange force and lies inside its play, the axles lie where
    the configuration puts them, y_c1 - y_c2 = (a/R)(p - a/2) (eq. 3), and the force
    equation holds. Every other point is 'none' or has an inadmissible wind direction, and
    says so in its message."""
    res = ykq_engine.sweep(case)
    d = res.derived
    a, radius = case.wagon.pitch_m, case.track.radius_m
    hi, lo = 5.0, -(5.0 + d.overwidening_mm)
    for cr in res.cases:
        ok = cr.admissible
        for c, p_ax, y in ((cr.contact_1, cr.P1_kN, cr.y_c1_mm), (cr.contact_2, cr.P2_kN, cr.y_c2_mm)):
            ext, inn, free = ok & (c == "exterior"), ok & (c == "interior"), ok & (c == "none")
            assert np.all(p_ax[ext] < 0) and np.all(p_ax[inn] > 0) and np.all(p_ax[free] == 0.0)
            np.testing.assert_allclose(y[ext], hi, atol=1e-9)
            np.testing.assert_allclose(y[inn], lo, atol=1e-9)
            assert np.all(y[free] > lo - 1e-9) and np.all(y[free] < hi + 1e-9)
        np.testing.assert_allclose((cr.y_c1_mm - cr.y_c2_mm)[ok],
                                   (a / radius * (cr.polar_distance_m - a / 2) * 1000)[ok], atol=1e-9)
        assert np.all(cr.position[ok] != "none")
        one = ok & (cr.position != "several")
        assert np.all(cr.position[one] == cr.configuration[one])
        states = [n for n in equilibrium.POSITION_NAMES if n not in ("several", "none")]
        assert np.all(np.isin(cr.configuration[ok], states))
        f_v_eq = np.full_like(cr.F_v_kN, d.wind_kN) if case.method.a2_wind_always_exterior else cr.F_v_kN
        total = cr.P1_kN + cr.P2_kN + cr.T_y1_kN + cr.T_y2_kN + cr.F_cn_kN + f_v_eq
        assert np.all(np.abs(total[ok]) <= 1e-8)
        bad = ~ok
        flagged = (cr.position == "none") | np.char.startswith(cr.message.astype(str), "wind towards")
        assert np.all(flagged[bad])
        assert all("not assessable" in m or "no equilibrium" in m for m in cr.message[bad])


@SETTINGS
@given(case=cases())
def test_corner_states_are_admissible_exactly_when_their_flange_forces_say_so(case):
    """The four states with both axles on a rail, written out here (p from eqs. 3-4, both
    flange forces from the two linear equations): each is flagged admissible exactly when its
    forces push both wheels away from their rails."""
    case = case.set("track.wind_direction", "with_F_cn")
    eq, ev, _, _ = solved(case)
    m = ev.m
    a, radius = m.pitch_m, float(m.radius_m)
    sigma_m = (10.0 + derive(case).overwidening_mm) / 1000.0
    hi, lo = 5.0, -(5.0 + derive(case).overwidening_mm)
    corners = {  # configuration: (p, y_c1, sign of P1, sign of P2)
        equilibrium.SECANT: (a / 2 + radius * sigma_m / a, hi, -1, +1),
        equilibrium.ROPE: (a / 2, hi, -1, -1),
        equilibrium.ROPE_INTERIOR: (a / 2, lo, +1, +1),
        equilibrium.SECANT_REVERSED: (a / 2 - radius * sigma_m / a, lo, +1, -1),
    }
    for config, (p, y1, s1, s2) in corners.items():
        p_arr = np.asarray(p)
        p1, p2 = ev.flange_forces(p_arr, ev.states(p_arr, np.asarray(y1)))
        expected = (s1 * p1 > 0) & (s2 * p2 > 0)
        flagged = (eq.admissible_mask >> config) & 1 == 1
        np.testing.assert_array_equal(flagged, np.broadcast_to(expected, flagged.shape), err_msg=str(config))


def test_sweep_grid_uses_the_same_solver():
    """A radius study at the case's radius gives the sweep's states and numbers."""
    case = with_coupling(base("consistent")
                         .set("track.wind_direction", "worst").set("speed.first_kmh", 0.0)
                         .set("speed.step_kmh", 1.0), 300.0, 0.6341)
    cr = ykq_engine.sweep(case).cases[0]
    grid = ykq_engine.sweep_grid(case, [150.0], cr.speed_kmh)
    np.testing.assert_array_equal(grid.Y1_kN[0, 0], cr.Y1_kN)
    np.testing.assert_array_equal(grid.YQ_flange[0, 0], cr.YQ_flange)
    assert list(equilibrium.POSITION_NAMES[grid.position[0, 0]]) == list(cr.position)
    np.testing.assert_array_equal(grid.state_admissible[0, 0], cr.admissible)
    # the exterior wind's states are reported (axle 1 on the exterior rail: the smaller Y1);
    # at 19-21 km/h the interior wind's state is 'several': assessed with the worse of them
    assert set(cr.position) == {"secant", "free", "rope"} and set(cr.wind) == {"exterior"}
    assert np.all(cr.admissible)
    np.testing.assert_array_equal(grid.admissible[0], cr.admissible)  # every V <= V_max
    interior = ykq_engine.sweep(case.set("track.wind_direction", "interior")).cases[0]
    several = interior.position == "several"
    assert list(interior.speed_kmh[several]) == [19.0, 20.0, 21.0]
    # worst takes the worse of both directions, and of both states in the interior one
    assert np.all(cr.YQ_flange >= interior.YQ_flange - 1e-12)
