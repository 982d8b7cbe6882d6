"""The equilibrium in the secant position against its closed form (docs/method.md)."""

from dataclasses import fields

import numpy as np
import pytest
from case_helpers import paper_masses

import ykq_engine
from ykq_engine import equilibrium, forces, wheel_forces
from ykq_engine.axle import AXLE_FIELDS
from ykq_engine.case import CouplingCase
from ykq_engine.derived import derive, speeds_kmh
from ykq_engine.sweeping import _curve_of, _enabled_loads, _solve_grid, loads, model
from ykq_engine.validation import check_and_derive


def solved(case):
    d = derive(case)
    v = speeds_kmh(case)
    f_cn = forces.uncompensated_centrifugal_kN(v, case.track.radius_m, d.cant_mm / 1000,
                                                         case.track.half_gauge_m, d.suspended_mass_t,
                                                         case.wagon.flexibility)
    _, f_v_eq, dq, q_e, q_i = loads(case, d, f_cn)
    m_tlc = np.array([c.moment_kNm for c in case.couplings])[:, None]  # the front end's (eq. 19)
    eq = equilibrium.solve(model(case), f_cn + f_v_eq, m_tlc, q_e, q_i,
                           dq / d.wheel_load_kN * case.track.half_gauge_m)
    return eq, f_cn + f_v_eq, m_tlc


@pytest.mark.parametrize("variant,dy_df", [("paper", -1.5), ("consistent", -0.5)])
def test_secant_closed_form(variant, dy_df):
    """Both axles in flange contact: Y1 = dY/dF F - (M_x - M_TLC)/a with dY/dF = -0.5 for the
    printed equations and -1.5 with the paper program's lever p + a/2 (A1). (The consistent
    variant with the paper's masses: secant at every speed, as the paper.)"""
    case = ykq_engine.paper_case() if variant == "paper" else paper_masses(ykq_engine.paper_case())
    eq, f, m_tlc = solved(case)
    assert np.all(eq.position == equilibrium.SECANT)
    mx = eq.axle1.moment_x_kNm + eq.axle2.moment_x_kNm
    np.testing.assert_allclose(eq.Y1_kN, dy_df * f - (mx - m_tlc) / 9.0, rtol=0, atol=1e-10)


@pytest.mark.parametrize("variant", ["paper", "consistent"])
def test_force_and_moment_balance(variant):
    case = ykq_engine.paper_case() if variant == "paper" else paper_masses(ykq_engine.paper_case())
    eq, f, m_tlc = solved(case)
    p, a = eq.polar_distance_m, 9.0
    lever = p + a / 2 if variant == "paper" else p - a / 2
    ty1, ty2 = eq.axle1.t_y_kN, eq.axle2.t_y_kN
    np.testing.assert_allclose(eq.P1_kN + eq.P2_kN + ty1 + ty2 + f, 0.0, atol=1e-10)
    moment = (eq.P1_kN * p + eq.P2_kN * (p - a) + ty1 * p + ty2 * (p - a) + f * lever
              + eq.axle1.moment_x_kNm + eq.axle2.moment_x_kNm - m_tlc)
    np.testing.assert_allclose(moment, 0.0, atol=1e-9)
    # secant: axle 1 pushed inwards by the exterior rail, axle 2 outwards by the interior rail
    assert np.all(eq.P1_kN < 0) and np.all(eq.P2_kN > 0)


def test_coupling_offsets_are_the_moment_over_the_pitch():
    r = ykq_engine.sweep(ykq_engine.paper_case())
    base = r.by_number(1).Y1_kN
    for c in r.cases[1:]:
        np.testing.assert_allclose(c.Y1_kN - base, c.coupling.bg_m * c.coupling.force_kN / 9.0, atol=1e-10)


def test_derailment_quotient_rule():
    y1 = np.array([-2.0, 0.0, 3.0])
    np.testing.assert_array_equal(wheel_forces.derailment_quotient(y1, np.full(3, 40.0), np.full(3, 50.0)),
                                  [0.05, 0.0, 0.06])


def _equilibrium_arrays(eq):
    """Every array of an Equilibrium (the axle states' fields and the alternatives' too)."""
    out = {}
    for f in fields(eq):
        x = getattr(eq, f.name)
        if isinstance(x, np.ndarray):
            out[f.name] = x
        elif f.name in ("axle1", "axle2"):
            out.update({f"{f.name}.{n}": getattr(x, n) for n in AXLE_FIELDS})
    for k, alt in enumerate(eq.alternatives):
        out.update({f"alt{k}.{g.name}": getattr(alt, g.name) for g in fields(alt)})
    return out


def _hysteresis_case():
    """Consistent with the paper's masses, R = 150 m, one coupling case F = 300 kN at BG 0.6341 m,
    both wind directions, both coupling ends, every 1 km/h: secant, free and rope positions, and
    several admissible states (tests/test_contact_states.py)."""
    case = paper_masses(ykq_engine.paper_case()).set("track.wind_direction", "worst")
    case = case.set("method.coupling_model", "worst").set("speed.first_kmh", 0.0).set("speed.step_kmh", 1.0)
    coupling = CouplingCase("test", True, "custom", 0.0, 300.0, 0.6341)
    return ykq_engine.Case(**{**case.__dict__, "couplings": (coupling,)})


@pytest.mark.parametrize("which", ["paper", "hysteresis"])
def test_the_axle_states_of_the_nodes_batched_are_those_node_by_node(which, monkeypatch):
    """equilibrium._node_states evaluates the corners and the edges' scan nodes together: bit
    for bit the numbers of evaluating them group by group (NODE_BATCH_ELEMENTS = 1) or node by
    node where each is needed (SCAN_BATCH_ELEMENTS = 1: no batch at all)."""
    case = ykq_engine.paper_case().set("method.variant", "consistent") if which == "paper" else _hysteresis_case()

    def solve():
        d = check_and_derive(case)
        enabled = [c for c in case.couplings if c.enabled]
        sol = _solve_grid(case, d, enabled, speeds_kmh(case, d.vmax_kmh), _curve_of(case, d),
                          _enabled_loads(d.coupling, range(len(enabled))))
        return _equilibrium_arrays(sol._eq)

    ref = solve()
    if which == "hysteresis":
        assert np.any(ref["position"] == equilibrium.SEVERAL) and np.any(ref["position"] == equilibrium.FREE)
    for name, value in (("NODE_BATCH_ELEMENTS", 1), ("SCAN_BATCH_ELEMENTS", 1)):
        with monkeypatch.context() as m:
            m.setattr(equilibrium, name, value)
            got = solve()
        assert got.keys() == ref.keys()
        for key, x in ref.items():
            np.testing.assert_array_equal(got[key], x, err_msg=f"{name}: {key}")
