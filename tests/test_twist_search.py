"""The limiting-twist search's solves (docs/method.md, "Twisted track", "The inverse answer"):
an unloading per coupling case solved on its own axis gives bit for bit the numbers of one
solve per unloading."""

import numpy as np
import pytest

import ykq_engine
from ykq_engine import sweeping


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
