"""The twisted track's solves and the limiting-twist search (docs/method.md, "Twisted track",
"The inverse answer"): unloadings solved on an axis of their own (one per coupling case, or the
uniform curve and the twisted track together) give bit for bit the numbers of one solve per
unloading, and the search on a few speeds, checked over every speed, gives the answer of the
search over every speed."""

import math
from dataclasses import fields

import numpy as np
import pytest
from case_helpers import paper_masses

import ykq_engine
from ykq_engine import sweeping, twist, twist_limit
from ykq_engine.axle import AXLE_FIELDS
from ykq_engine.case import CouplingCase
from ykq_engine.derived import speeds_kmh
from ykq_engine.validation import check_and_derive


def _cases():
    paper = ykq_engine.paper_case().set("twist.enabled", True)
    worst = paper.set("method.variant", "consistent").set("track.wind_direction", "worst")
    return {"paper": paper, "worst wind, one end": worst.set("method.coupling_model", "front_end"),
            "worst wind, both ends": worst.set("method.coupling_model", "both_ends")}


@pytest.mark.parametrize("name", list(_cases()))
def test_an_unloading_per_case_gives_the_numbers_of_one_solve_per_unloading(name):
    """``sweeping.twisted_flange_yq`` solves (n_ends, n_cases, *unloadings, n_speeds) with the
    wheel loads (1, n_cases, ...) and stacks the ends on the coupling axis afterwards: every
    (case, unloading, speed) gives bit for bit the numbers of the twisted track solved with
    that unloading alone (a float dQ_t: no coupling axis in the wheel loads)."""
    r = ykq_engine.sweep(_cases()[name]).assessment_results[0]
    n = len(r.cases)
    dq = np.array([[0.0, 4.0, 9.5], [2.0, 11.0, 17.25], [9.5, 6.0, 1.0], [20.0, 0.5, 13.0]])[:n]
    speeds = [0, 3, 40, r.speed_kmh.size - 1]
    yq, ok = sweeping.twisted_flange_yq(r, dq, speeds)
    assert yq.shape == ok.shape == (n, 3, len(speeds))
    yq_1, ok_1 = sweeping.twisted_flange_yq(r, dq[:, 1])  # one unloading per case, every speed
    assert yq_1.shape == (n, r.speed_kmh.size)
    np.testing.assert_array_equal(yq_1[:, speeds], yq[:, 1])
    np.testing.assert_array_equal(ok_1[:, speeds], ok[:, 1])
    case, d = r.case, r.derived
    index = [c.number - 1 for c in r.cases]
    for j in range(dq.shape[1]):
        for k in range(n):
            sol = sweeping._solve_grid(case, d, [case.couplings[i] for i in index], r.speed_kmh[speeds],
                                       sweeping._curve_of(case, d), sweeping._enabled_loads(d.coupling, index),
                                       float(dq[k, j]))
            np.testing.assert_array_equal(np.broadcast_to(sol.yq_flange, (n, len(speeds)))[k], yq[k, j])
            np.testing.assert_array_equal(np.broadcast_to(sol.admissible, (n, len(speeds)))[k], ok[k, j])


def _search_cases():
    paper = ykq_engine.paper_case().set("twist.enabled", True)
    consistent = paper.set("method.variant", "consistent").set("track.wind_direction", "worst")
    return {"paper": paper, "consistent, worst wind": consistent,
            "consistent, R = 350 m": consistent.set("track.radius_m", 350.0),
            "a soft suspension": paper.set("twist.stiffness_kN_per_mille", 0.5),
            "not reached": paper.set("track.radius_m", 350.0).set("twist.yq_limit", 3.0),  # case (1)
            "reached without twist": paper.set("twist.yq_limit", 0.8)}  # case (4)


@pytest.mark.parametrize("name", list(_search_cases()))
def test_the_search_on_the_peak_speeds_finds_the_full_searchs_limiting_twist(name):
    """The limiting-twist search steps on the speeds of the largest Y/Q (twist_limit._peak_speeds)
    and checks its answer over every verdict speed: the same unloading as the search over every
    speed at every step, to the search's tolerance, and the same reasons."""
    case = _search_cases()[name]
    r = ykq_engine.sweep(case).assessment_results[0]
    k_t = twist.stiffness_kN_per_mille(case)
    fast, why_fast = twist_limit._yq_unloading(r, k_t)
    full, why_full = twist_limit._yq_unloading(r, k_t, subset=False)
    assert list(why_fast) == list(why_full)
    np.testing.assert_allclose(fast, full, rtol=0.0, atol=twist_limit.BISECTION_TOL_KN)
    if name == "not reached":
        assert why_fast[0].startswith("not reached before a wheel keeps 10% of Q0") and math.isnan(fast[0])
        assert np.all(np.isfinite(fast[1:])) and not any(why_fast[1:])
    elif name == "reached without twist":
        assert why_fast[3] == "the limit is reached without twist" and fast[3] == 0.0
        assert np.all(fast[:3] > 0.0) and not any(why_fast[:3])
    else:
        assert np.all(np.isfinite(fast)) and not any(why_fast)


@pytest.mark.parametrize("name", ["paper", "consistent, worst wind", "a soft suspension"])
def test_the_limiting_twist_is_the_crossing_to_the_searchs_tolerance(name, monkeypatch):
    """The answer against the same search over every speed run to 1e-7 kN: within
    BISECTION_TOL_KN of the crossing (the paper case: 8.4262, 6.8798, 5.3374, 3.7997 per mille)."""
    case = _search_cases()[name]
    r = ykq_engine.sweep(case).assessment_results[0]
    k_t = twist.stiffness_kN_per_mille(case)
    found, _ = twist_limit._yq_unloading(r, k_t)
    tol = twist_limit.BISECTION_TOL_KN
    monkeypatch.setattr(twist_limit, "BISECTION_TOL_KN", 1e-7)
    monkeypatch.setattr(twist_limit, "YQ_TOL", 1e-12)
    tight, _ = twist_limit._yq_unloading(r, k_t, subset=False)
    np.testing.assert_allclose(found, tight, rtol=0.0, atol=tol)
    if name == "paper":
        np.testing.assert_allclose(tight / k_t, [8.4262, 6.8798, 5.3374, 3.7997], rtol=0.0, atol=1e-4)


def test_a_subset_that_misses_the_peak_goes_on_over_every_speed(monkeypatch):
    """Where the largest Y/Q over every speed is not on the subset's speeds (here: standstill
    only, where it is smallest), the check over every speed exceeds the limit at the subset's
    answer and the search goes on over every speed below it: the full search's answer still."""
    case = _search_cases()["paper"]
    r = ykq_engine.sweep(case).assessment_results[0]
    k_t = twist.stiffness_kN_per_mille(case)
    full, _ = twist_limit._yq_unloading(r, k_t, subset=False)
    calls = []
    real = sweeping.twisted_flange_yq

    def counted(r, dq, speeds=None):
        calls.append(speeds is None)
        return real(r, dq, speeds)

    monkeypatch.setattr(twist_limit, "_peak_speeds", lambda r: np.array([0]))
    monkeypatch.setattr(sweeping, "twisted_flange_yq", counted)
    fast, why = twist_limit._yq_unloading(r, k_t)
    assert not any(why) and sum(calls) > 1  # the check over every speed failed: full steps followed
    np.testing.assert_allclose(fast, full, rtol=0.0, atol=twist_limit.BISECTION_TOL_KN)


def _hysteresis_case():
    """Consistent with the paper's masses, R = 150 m, F = 300 kN at BG 0.6341 m, both wind
    directions and coupling ends, every 1 km/h, on twisted track: several admissible states."""
    case = paper_masses(ykq_engine.paper_case()).set("track.wind_direction", "worst")
    case = case.set("method.coupling_model", "worst").set("speed.first_kmh", 0.0).set("speed.step_kmh", 1.0)
    coupling = CouplingCase("test", True, "custom", 0.0, 300.0, 0.6341)
    return ykq_engine.Case(**{**case.__dict__, "couplings": (coupling,)}).set("twist.enabled", True)


@pytest.mark.parametrize("name", ["paper", "hysteresis"])
def test_the_uniform_curve_and_the_twisted_track_in_one_solve_are_the_two_solves(name):
    """The sweep solves the uniform curve and the twisted track together (_solve_grid_twists,
    the unloadings 0 and dQ_t on an axis of their own): bit for bit each one solved alone, its
    several admissible states too."""
    case = _cases()["paper"] if name == "paper" else _hysteresis_case()
    d = check_and_derive(case)
    enabled = [c for c in case.couplings if c.enabled]
    args = (case, d, enabled, speeds_kmh(case, d.vmax_kmh), sweeping._curve_of(case, d),
            sweeping._enabled_loads(d.coupling, range(len(enabled))))
    dq_t = twist.unloading_kN(case)
    both = sweeping._solve_grid_twists(*args, (0.0, dq_t))
    alone = sweeping._solve_grid(*args), sweeping._solve_grid(*args, dq_t)
    if name == "hysteresis":
        assert np.any(alone[0].several) and alone[0]._eq.alternatives
    names = ("yq_flange", "yq_flange_wheel", "yq_flange_configuration", "yq_flange_end", "admissible", "several",
             "other_configuration", "other_y1", "other_yq_flange", "sum_y_abs", "sum_y_end", "message", "yq",
             "q_e", "q_i", "f_v_shown", "wind_sign")
    for a, b in zip(both, alone, strict=True):
        for attr in names:
            np.testing.assert_array_equal(*np.broadcast_arrays(getattr(a, attr), getattr(b, attr)), err_msg=attr)
        for f in fields(a.eq):
            x, y = getattr(a.eq, f.name), getattr(b.eq, f.name)
            if isinstance(x, np.ndarray):
                np.testing.assert_array_equal(x, y, err_msg=f.name)
        for side in ("axle1", "axle2"):
            for n in AXLE_FIELDS:
                np.testing.assert_array_equal(getattr(getattr(a.eq, side), n), getattr(getattr(b.eq, side), n))
        np.testing.assert_array_equal(a.wheels.YQ, b.wheels.YQ)
