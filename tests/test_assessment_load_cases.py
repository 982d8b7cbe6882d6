"""The verdict an engineer signs (ykq_engine.assessment, docs/method.md "Verdict"): the speeds it
is taken over, every admissible state, the coupling ends, the load transfer per axle, the masses
with the empty and the loaded wagon, and the flange angle in use."""

from __future__ import annotations

import numpy as np
import pytest
from case_helpers import q0_kN

import ykq_engine
from ykq_engine import assessment, equilibrium, forces, limits, sweeping
from ykq_engine.derived import EMPTY, LOADED, derive, masses

# -- the verdict's own speeds: independent of the table's step ----------------------------------

@pytest.mark.parametrize("radius", [250.0, 280.0])
def test_the_verdict_does_not_depend_on_the_speed_step(radius):
    """The paper case at R = 250 m and 280 m: pass or fail for every coupling case, the same
    for steps of 2, 1 and 0.5 km/h, the worst values within 0.002 (they were 'not assessable'
    with some steps while 'several' states were refused)."""
    verdicts = []
    for step in (2.0, 1.0, 0.5):
        case = ykq_engine.paper_case().set("track.radius_m", radius).set("speed.step_kmh", step)
        verdicts.append(ykq_engine.assess(ykq_engine.sweep(case)))
    for v in verdicts:
        assert all(c.verdict in ("pass", "fail") for c in v.cases)
        assert [c.verdict for c in v.cases] == [c.verdict for c in verdicts[0].cases]
    for k in range(4):
        for j in range(3):
            values = [v.cases[k].checks[j].value for v in verdicts]
            assert max(values) - min(values) <= 0.002, (k, j, values)


def test_the_verdict_speeds_run_from_standstill_to_vmax_and_hold_the_table_speeds():
    r = ykq_engine.sweep(ykq_engine.paper_case())
    pts = r.assessment_results[0]
    v = pts.speed_kmh
    assert v[0] == 0.0 and v[-1] == pytest.approx(42.186, abs=5e-4) and np.all(np.diff(v) > 0)
    assert set(r.speed_kmh) <= set(v)
    assert np.max(np.diff(v)) <= sweeping.VERDICT_STEP_KMH + 1e-12
    # refined around the largest Y/Q of every case: a tenth of the grid step there
    for c in pts.cases:
        k = int(np.argmax(np.where(c.admissible, c.YQ_flange, -np.inf)))
        near = np.abs(v - v[k]) <= sweeping.VERDICT_STEP_KMH
        assert np.min(np.diff(v[near]), initial=1.0) <= sweeping.VERDICT_STEP_KMH / 10 + 1e-12


def test_a_peak_between_the_table_speeds_is_found():
    """With a 10 km/h table step the table misses the V_max row's neighbours; the verdict does
    not: its worst Y/Q is at least the table's and the same as with a 0.5 km/h step."""
    coarse = ykq_engine.paper_case().set("speed.step_kmh", 10.0).set("speed.include_vmax", False)
    fine = ykq_engine.paper_case().set("speed.step_kmh", 0.5)
    rc, rf = ykq_engine.sweep(coarse), ykq_engine.sweep(fine)
    vc, vf = ykq_engine.assess(rc), ykq_engine.assess(rf)
    for cc, cf, table in zip(vc.cases, vf.cases, rc.cases, strict=True):
        assert cc.checks[0].value >= float(np.max(table.YQ_flange)) - 1e-12
        assert cc.checks[0].value == pytest.approx(cf.checks[0].value, abs=0.002)
    # V_max is not in the table: 0.4939 at 42 km/h against 0.4962 at 42.186 km/h
    assert float(np.max(rc.by_number(1).YQ_flange)) < vc.cases[0].checks[0].value - 0.002


# -- every admissible state: an edge's second root -------------------------------------------

def test_a_second_root_on_an_edge_is_found_and_assessed():
    """The paper case at R = 250 m, front end, case (4), 22 km/h: both axles on the interior rail
    (rope-interior), and axle 1 free near its exterior flange (about +4.70 mm) with axle 2 on the
    interior rail (trailing-interior): the needed force of axle 1 along that edge is positive at
    both ends and crosses zero twice (an unstable root near +1 mm, the stable one near +4.7 mm)."""
    case = (ykq_engine.paper_case().set("track.radius_m", 250.0).set("method.coupling_model", "front_end")
            .set("speed.first_kmh", 22.0).set("speed.step_kmh", 10.0).set("speed.include_vmax", False))
    cr = ykq_engine.sweep(case).by_number(4)
    assert cr.position[0] == "several" and cr.configuration[0] == "rope-interior"
    assert cr.other_state[0] == "trailing-interior" and cr.admissible[0]
    # the other state by hand: axle 2 at the interior rail (y_c = -(5 + 20) mm), axle 1 free at
    # y_c1 = y_c2 + (a/R)(p - a/2) (eq. 3) inside its play, P1 = 0 and P2 > 0
    eq = _solve_point(case, 22.0, 3)
    trailing = [a for a in eq.alternatives if a.configuration == equilibrium.TRAILING_INTERIOR]
    assert len(trailing) == 1
    alt = trailing[0]
    assert alt.P1_kN[0] == 0.0 and alt.P2_kN[0] > 0.0
    assert alt.y_c2_mm[0] == pytest.approx(-25.0, abs=1e-9) and 4.5 < alt.y_c1_mm[0] < 5.0
    assert cr.Y1_other_kN[0] == pytest.approx(float(alt.Y1_kN[0]), abs=1e-12)


def _solve_point(case, speed, k):
    from ykq_engine import creep, sweeping
    d = sweeping.check_and_derive(case)
    f_cn = forces.uncompensated_centrifugal_kN(np.array([speed]), case.track.radius_m, d.cant_mm / 1000,
                                               case.track.half_gauge_m, d.suspended_mass_t, case.wagon.flexibility)
    _, f_v_eq, dq, q_e, q_i = sweeping.loads(case, d, f_cn)
    eta = creep.load_offset_m(dq, d.wheel_load_kN, case.track.half_gauge_m)
    m_tlc = np.array([d.coupling.moment_kNm[k]])
    return equilibrium.solve(sweeping.model(case, d), f_cn + f_v_eq, m_tlc, q_e, q_i, eta)


# -- load transfer per axle ------------------------------------------------------------------

@pytest.mark.parametrize("variant, share", [("consistent", 1.0), ("paper", 2.0)])
def test_the_wheel_loads_balance_the_rolling_moment(variant, share):
    """The wheels of both axles carry F_cn h_c + F_v h_v: sum_j (Q_e,j - Q_i,j) e equals it once
    (the moment shared by the two axles, dQ over 4e) or twice (eq. (25) as printed, switch A7)."""
    case = ykq_engine.paper_case().set("method.variant", variant).set("track.wind_direction", "exterior") \
        .set("method.coupling_model", "front_end")
    r = ykq_engine.sweep(case)
    d, e, h = r.derived, case.track.half_gauge_m, case.wagon.cg_height_m
    for cr in r.cases:
        f_v = d.wind_kN if variant == "consistent" else cr.F_v_kN  # A5 in the paper: its own wind
        wheels = 2 * (cr.Q_e_kN - cr.Q_i_kN) * e  # two axles
        if variant == "consistent":
            np.testing.assert_allclose(wheels, share * (cr.F_cn_kN * h + f_v * case.wagon.wind_height_m),
                                       rtol=1e-12, atol=1e-9)
        else:  # the paper's dQ: twice the moment (with A5's wind slip in it)
            dq = cr.Q_e_kN - 43.0
            np.testing.assert_allclose(wheels, 4 * dq * e, rtol=1e-12)
            np.testing.assert_allclose(dq, forces.load_transfer_kN(cr.F_cn_kN, h, np.where(
                cr.F_cn_kN < 0, 0.043, 1.0425), 1.1, e, True), rtol=1e-12)


def test_load_transfer_per_axle_by_hand():
    # F_cn = 8.415 kN at V_max, h = 1.1 m, no wind, e = 0.75 m: dQ = 8.415 * 1.1 / 3 = 3.0855 kN
    assert forces.load_transfer_kN(8.415, 1.1, 0.0, 1.1, 0.75) == pytest.approx(3.0855, abs=1e-12)
    assert forces.load_transfer_kN(8.415, 1.1, 0.0, 1.1, 0.75, True) == pytest.approx(6.171, abs=1e-12)


# -- masses, empty and loaded ----------------------------------------------------------------

def test_masses_of_both_variants_by_hand():
    paper = ykq_engine.paper_case()
    assert masses(paper) == (43.0, 11.0)  # Q0 = 4.3 t as entered (1 t = 10 kN); G_cs = 13.2 - 2.2
    cons = paper.set("method.variant", "consistent")
    q0, g_cs = masses(cons)
    assert q0 == pytest.approx(13.2 * 9.81 / 4, rel=1e-15) == pytest.approx(32.373, abs=5e-4)
    assert g_cs == pytest.approx(11.0, rel=1e-15) and derive(cons).wheel_load_kN == q0 == q0_kN(cons)
    loaded = cons.set("wagon.payload_t", 20.0)
    assert masses(loaded, LOADED) == pytest.approx((33.2 * 9.81 / 4, 31.0), rel=1e-15)
    assert masses(loaded, EMPTY) == masses(cons)
    # the paper variant: the payload adds to the entered wheel load and to G_cs
    assert masses(paper.set("wagon.payload_t", 20.0), LOADED) == pytest.approx((93.0, 31.0), rel=1e-15)


def test_the_paper_masses_disagree_and_the_verdict_says_so():
    v = ykq_engine.assess(ykq_engine.sweep(ykq_engine.paper_case()))
    assert any(n.startswith("masses disagree: 4 wheels of Q0 = 4.3 t carry 17.2 t, the tare is 13.2 t (+4.0 t)")
               for n in v.notes)
    cons = ykq_engine.assess(ykq_engine.sweep(ykq_engine.paper_case().set("method.variant", "consistent")))
    assert not any(n.startswith("masses disagree") for n in cons.notes)


def test_empty_and_loaded_are_both_assessed_and_the_governing_one_named():
    case = ykq_engine.paper_case().set("method.variant", "consistent").set("wagon.payload_t", 20.0)
    r = ykq_engine.sweep(case)
    assert r.loaded is not None and [c.load_state for c in r.loaded.cases] == ["loaded"] * 4
    assert r.loaded.derived.wheel_load_kN == pytest.approx(33.2 * 9.81 / 4, rel=1e-15)
    v = ykq_engine.assess(r)
    assert v.load_states == ("empty", "loaded")
    for cv in v.cases:
        per_state = [assessment.assess_case(pts.by_number(cv.number), v.nadal, v.yq_limit,
                                            limits.limit_values(case, pts.derived)[2], True, True)
                     for pts in r.assessment_results]
        for k, check in enumerate(cv.checks):
            best = min(per_state, key=lambda s: s.checks[k].margin)
            assert check.value == best.checks[k].value and check.load_state == best.checks[k].load_state
    # the heavier wagon: a larger Prud'homme limit (Q0 in it)
    prud = {pts.derived.load_state: limits.limit_values(case, pts.derived)[2] for pts in r.assessment_results}
    assert prud["loaded"] - prud["empty"] == pytest.approx(0.85 * 2 / 3 * 20 * 9.81 / 4, rel=1e-12)
    from ykq_engine.cli.sweep import csv_text
    rows = csv_text(r).splitlines()
    assert len(rows) == 1 + 2 * 4 * r.speed_kmh.size and rows[-1].endswith(",loaded")


# -- the flange angle in use -----------------------------------------------------------------

def test_the_verdict_names_the_flange_angle_in_use():
    v = ykq_engine.assess(ykq_engine.sweep(ykq_engine.paper_case()))
    assert (v.flange_angle_deg, v.flange_angle_source) == (70.0, "limits.flange_angle_deg")
    from pathlib import Path
    pair = ykq_engine.load_case(Path(__file__).parents[1] / "examples" / "car7216_uic60_r150.toml")
    vp = ykq_engine.assess(ykq_engine.sweep(pair))
    d = ykq_engine.derive(pair)
    assert vp.flange_angle_deg == d.flange_angle_deg != 70.0
    assert vp.flange_angle_source.startswith("the wheel/rail pair")
    assert vp.nadal == pytest.approx(limits.nadal_limit(d.flange_angle_deg, 0.36), rel=1e-15)
    text = assessment.verdict_text(vp, pair)
    assert f"flange angle {d.flange_angle_deg:.2f} deg: the wheel/rail pair" in text


def test_a_study_of_a_case_with_a_payload_says_it_is_of_the_empty_wagon():
    from ykq_engine.studies.run import run_study
    from ykq_engine.studies.study import Axis, Study, limit_lines
    case = ykq_engine.paper_case().set("wagon.payload_t", 20.0)
    lines = limit_lines(run_study(Study(case, (Axis("track.radius_m", 150.0, 200.0, 2),))))
    assert lines[-1] == ("the study is of the empty wagon; the loaded wagon (payload 20 t) is assessed by the "
                         "case's verdict only")


def test_one_end_alone_and_a_train_force_at_one_end_are_noted():
    front = ykq_engine.assess(ykq_engine.sweep(ykq_engine.paper_case().set("method.coupling_model", "front_end")))
    assert front.verdict == "pass" and any(n.startswith("only the front end angled is assessed") for n in front.notes)
    pulled = ykq_engine.paper_case().set("coupling[4].train_force_kN", 100.0)
    v = ykq_engine.assess(ykq_engine.sweep(pulled))
    assert any("its lateral part at the angled end is not applied" in n for n in v.notes)
