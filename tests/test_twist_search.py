"""The limiting-twist search (docs/method.md, "Twisted track", "The inverse answer"): an
unloading per coupling case solved on its own axis gives bit for bit the numbers of one solve
per unloading, and the search on a few speeds, checked over every speed, gives the answer of
the search over every speed."""

import math

import numpy as np
import pytest

import ykq_engine
from ykq_engine import sweeping, twist, twist_limit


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
