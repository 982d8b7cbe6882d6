"""The twisted-track load case (docs/method.md, "Twisted track"): the track twist over the
wheelbase unloads the leading axle's exterior (flanging) wheel and the diagonally opposite
wheel (axle 2 interior) by dQ_t and loads the other two by as much, on top of the curve's load
transfer dQ (eq. 25). The wheel loads enter the equilibrium (the creep forces saturate with Q,
eqs. 14-18), so the guiding force follows the twist, not only the quotient.

    (T1) g = twist.twist_per_mille, or EN 14363's test twist g_lim(2a*), 2a* = wagon.pitch_m
    (T2) dQ_t = k_t g, k_t = twist.stiffness_kN_per_mille, or k_t = (dQ/Q0)_meas Q0,empty / g
    (T3) Q_e1 = Q0 + dQ - dQ_t, Q_i1 = Q0 - dQ + dQ_t, Q_e2 = Q0 + dQ + dQ_t, Q_i2 = Q0 - dQ - dQ_t
    (T4) eta_1 = (dQ - dQ_t)/Q0 e, eta_2 = (dQ + dQ_t)/Q0 e (eq. 7 per axle)
    (T5) dQ/Q0 of the flanging wheel = (Q0 - Q_e1)/Q0 <= twist.unloading_limit (0.6), and its
         Y/Q <= twist.yq_limit (Nadal with the flange angle in use)

The inverse answer, the twist at which the flanging-wheel Y/Q on twisted track reaches its
limit, is ``twist_limit.limiting_twists`` (it solves sweeps, which read this module)."""

from __future__ import annotations

from typing import TYPE_CHECKING, TypeAlias

import numpy as np

from . import creep, forces
from .derived import EMPTY, masses
from .limits import nadal_limit
from .problems import CROSS_FIELD, Problem
from .units import mm_to_m

if TYPE_CHECKING:
    from .arrays import FloatArray
    from .case import Case
    from .derived import Derived

#: EN 14363's test twist for a two-axle vehicle: 7 per mille below 2a* = 4 m, 20/2a* + 2 up to
#: 20 m, 3 above (assumed from the standard's formula: docs/method.md, "Twisted track")
G_LIM_SHORT_PER_MILLE, G_LIM_LONG_PER_MILLE = 7.0, 3.0
G_LIM_SHORT_M, G_LIM_LONG_M = 4.0, 20.0
#: below this share of Q0 a wheel is taken as lifted: quasi-static curving does not apply (as
#: ``derived.problems`` for the load transfer)
MIN_WHEEL_LOAD_SHARE = 0.1


def en14363_test_twist_per_mille(wheelbase_m: float) -> float:
    """g_lim of EN 14363 for the wheelbase 2a* (T1)."""
    if wheelbase_m < G_LIM_SHORT_M:
        return G_LIM_SHORT_PER_MILLE
    if wheelbase_m > G_LIM_LONG_M:
        return G_LIM_LONG_PER_MILLE
    return 20.0 / wheelbase_m + 2.0  # EN 14363: g_lim = 20/2a* + 2 [per mille]


def twist_per_mille(case: Case) -> float:
    """The twist of the case (T1): twist.twist_per_mille, or the test twist of its wheelbase."""
    g = case.twist.twist_per_mille
    return en14363_test_twist_per_mille(case.wagon.pitch_m) if g is None else float(g)


def twist_source(case: Case) -> str:
    if case.twist.twist_per_mille is None:
        return f"EN 14363's test twist g_lim for 2a* = {case.wagon.pitch_m:g} m (twist.twist_per_mille empty)"
    return "twist.twist_per_mille"


def stiffness_kN_per_mille(case: Case) -> float:
    """k_t (T2): the entered twist stiffness, or the measured unloading of the empty wagon over the
    twist it was measured at (a linear suspension: the unloading grows with the twist)."""
    t = case.twist
    if t.measured_unloading is None:
        return float(t.stiffness_kN_per_mille)
    g = twist_per_mille(case)
    return t.measured_unloading * masses(case, EMPTY)[0] / g if g > 0.0 else 0.0


def stiffness_source(case: Case) -> str:
    t = case.twist
    if t.measured_unloading is None:
        return f"twist.stiffness_kN_per_mille = {t.stiffness_kN_per_mille:g} kN/\u2030"
    return (f"twist.measured_unloading = {t.measured_unloading:g} (dQ/Q0 of the empty wagon at "
            f"{twist_per_mille(case):g} \u2030)")


def unloading_kN(case: Case, twist: float | None = None) -> float:
    """dQ_t = k_t g (T2), the same for the empty and the loaded wagon (a linear suspension)."""
    g = twist_per_mille(case) if twist is None else twist
    return stiffness_kN_per_mille(case) * g


def yq_limit(case: Case, d: Derived) -> float:
    """The flanging wheel's Y/Q limit on twisted track (T5): twist.yq_limit, or Nadal's limit
    with the flange angle in use (``derived.flange_angle``) and limits.flange_friction."""
    lim = case.twist.yq_limit
    return nadal_limit(d.flange_angle_deg, case.limits.flange_friction) if lim is None else float(lim)


def yq_limit_source(case: Case) -> str:
    if case.twist.yq_limit is None:
        return "Nadal with the flange angle in use (twist.yq_limit empty)"
    return "twist.yq_limit"


#: (Q_e, Q_i, eta) of one axle
AxleLoads: TypeAlias = "tuple[FloatArray, FloatArray, float | FloatArray]"


def axle_loads(q_e_kN: FloatArray, q_i_kN: FloatArray, dq_kN: FloatArray, dq_t_kN: FloatArray | float,
               wheel_load_kN: float, half_gauge_m: float) -> tuple[AxleLoads, AxleLoads]:
    """((Q_e1, Q_i1, eta_1), (Q_e2, Q_i2, eta_2)) of the twisted track (T3), (T4)."""
    ax1 = (q_e_kN - dq_t_kN, q_i_kN + dq_t_kN, creep.load_offset_m(dq_kN - dq_t_kN, wheel_load_kN, half_gauge_m))
    ax2 = (q_e_kN + dq_t_kN, q_i_kN - dq_t_kN, creep.load_offset_m(dq_kN + dq_t_kN, wheel_load_kN, half_gauge_m))
    return ax1, ax2


def largest_transfer_kN(case: Case, d: Derived) -> float:
    """The largest |dQ| of the curve (eq. 25) between standstill and V_max, either wind."""
    t, w = case.track, case.wagon
    f_cn = forces.uncompensated_centrifugal_kN(np.array([d.vmax_kmh, 0.0]), t.radius_m, mm_to_m(d.cant_mm),
                                               t.half_gauge_m, d.suspended_mass_t, w.flexibility)
    dq = forces.load_transfer_kN(f_cn, w.cg_height_m, np.copysign(d.wind_kN, f_cn), w.wind_height_m,
                                 t.half_gauge_m, case.method.a7_load_transfer_each_axle)
    return float(np.abs(dq).max())


def largest_unloading_kN(case: Case, d: Derived) -> float:
    """The largest twist unloading dQ_t that leaves every wheel above MIN_WHEEL_LOAD_SHARE of Q0
    at every speed (the curve's dQ on top)."""
    return (1.0 - MIN_WHEEL_LOAD_SHARE) * d.wheel_load_kN - largest_transfer_kN(case, d)


def problems(case: Case, d: Derived) -> list[Problem]:
    """Cross-field problems of an enabled twist (single fields valid); ``d``: one load state."""
    t = case.twist
    if not t.enabled:
        return []
    if t.measured_unloading is not None and twist_per_mille(case) <= 0.0:
        return [Problem("twist.twist_per_mille", t.twist_per_mille, "must be above 0 with twist.measured_unloading "
                        "(the twist the unloading was measured at)", CROSS_FIELD)]
    dq_t, most = unloading_kN(case), largest_unloading_kN(case, d)
    if dq_t > most:
        key = ("twist.measured_unloading" if t.measured_unloading is not None
               else "twist.twist_per_mille" if t.twist_per_mille is not None else "twist.stiffness_kN_per_mille")
        return [Problem(key, case.get(key), f"the twist unloads a wheel by dQ_t = {dq_t:.1f} kN; with the curve's "
                        f"load transfer a wheel of the {d.load_state} wagon (Q0 = {d.wheel_load_kN:.1f} kN) keeps "
                        f"less than {MIN_WHEEL_LOAD_SHARE:.0%} of Q0 (dQ_t at most {max(most, 0.0):.1f} kN): the "
                        "wheel lifts, quasi-static curving does not apply", CROSS_FIELD)]
    return []
