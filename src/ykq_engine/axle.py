"""One axle at a polar distance (docs/method.md, "Creep forces"): its rolling-radius
differences from the profile (eqs. 11-12), the creepages (eqs. 5-8), Kalker's coefficients with
the wheel loads (eqs. 9-15) and the saturated creep forces (eqs. 16-18), with ``Model``, what the
equilibrium (``equilibrium.solve``) knows of the vehicle and the track."""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import TypeAlias

import numpy as np

from . import contact_mechanics, creep
from .arrays import FloatArray, FloatLike
from .profiles.delta_r import Profile, wheel_delta_r_mm
from .units import mm_to_m


@dataclass(frozen=True)
class Model:
    """Everything the equilibrium needs, as floats or arrays broadcastable against the speeds."""

    radius_m: FloatArray
    pitch_m: float
    half_gauge_m: float
    wheel_radius_m: float
    overwidening_mm: FloatArray
    flange_contact_mm: float
    p_rope_m: FloatArray
    p_secant_m: FloatArray
    profile: Profile
    rail_head_radius_m: float
    shear_modulus_kN_m2: float
    poisson_ratio: float
    friction: tuple[float, float, float]
    lever_p_plus_half_pitch: bool  # A1
    eta_zero: bool  # A3
    overwidening_contact: bool  # A4


@dataclass(frozen=True)
class AxleState:
    """Creep quantities of one axle (arrays)."""

    delta_r_e_mm: FloatArray
    delta_r_i_mm: FloatArray
    nu_ex: FloatArray
    nu_ix: FloatArray
    nu_y: FloatArray
    t_ex_kN: FloatArray
    t_ix_kN: FloatArray
    t_ey_kN: FloatArray
    t_iy_kN: FloatArray
    moment_x_kNm: FloatArray  # -l_e T_ex + l_i T_ix

    @property
    def t_y_kN(self) -> FloatArray:
        return self.t_ey_kN + self.t_iy_kN


AXLE_FIELDS = tuple(f.name for f in fields(AxleState))
#: ``wheel_load_terms``: ((N_e^(-1/3), mu_e), (N_i^(-1/3), mu_i)), one pair per wheel
LoadTerms: TypeAlias = tuple[tuple[FloatArray, FloatArray], ...]


def wheel_load_terms(n_e_kN: FloatLike, n_i_kN: FloatLike, friction: tuple[float, float, float]) -> LoadTerms:
    """((N_e^(-1/3), mu_e), (N_i^(-1/3), mu_i)): the parts of the creep forces that depend on the
    wheel loads only, eqs. (14)-(15) (the same for both axles and every polar distance)."""
    return tuple((contact_mechanics.load_exponent(n),  # eq. (14)
                  contact_mechanics.friction_coefficient(n, friction))  # eq. (15)
                 for n in (n_e_kN, n_i_kN))


def axle_state(m: Model, p_axle_m: float | FloatArray, y_c_mm: FloatLike, n_e_kN: float | FloatArray,
               n_i_kN: float | FloatArray, eta_m: float | FloatArray, load_terms: LoadTerms | None = None
               ) -> AxleState:
    """Creepages and creep forces of one axle at polar distance ``p_axle_m``, displaced y_c.
    ``load_terms``: ``wheel_load_terms`` of n_e_kN, n_i_kN (computed here when not given)."""
    s_mm = m.overwidening_mm
    dr_e_mm, dr_i_mm = wheel_delta_r_mm(m.profile, y_c_mm, s_mm)
    dr_e, dr_i = mm_to_m(dr_e_mm), mm_to_m(dr_i_mm)
    e, r, radius = m.half_gauge_m, m.wheel_radius_m, m.radius_m
    eta: float | FloatArray
    k: float | FloatArray
    if m.eta_zero:  # A3: eta = 0, hence K = 1
        eta = np.zeros_like(np.asarray(eta_m, dtype=float))
        k = 1.0
    else:
        eta = eta_m
        k = creep.regime(radius, eta, creep.cone_inverse_height_per_m(e, r, dr_e, dr_i))  # eq. (7)
    s_m = mm_to_m(s_mm)
    creep_lever_i: float | FloatArray
    lever_e: float | FloatArray
    lever_i: float | FloatArray
    if m.overwidening_contact:  # A4: contact at the rails of the widened track
        y_c = mm_to_m(np.asarray(y_c_mm, dtype=float))
        creep_lever_i = e + s_m
        lever_e, lever_i = e - eta - y_c, e + eta + s_m + y_c
    else:
        creep_lever_i = e
        lever_e, lever_i = e - eta, e + eta
    nu_ex, nu_ix = creep.longitudinal_creepages(k, r, radius, e, creep_lever_i, dr_e, dr_i)  # (5)-(6)
    nu_y = creep.lateral_creepage(p_axle_m, radius)  # eq. (8)
    forces = []
    # eqs. (9)-(13): the radius-dependent factor of chi of both wheels at once, on the (small)
    # shape of dr
    factor_e, factor_i = contact_mechanics.creep_coefficient_factor(_pair(r + dr_e, r + dr_i), m.rail_head_radius_m,
                                                          m.shear_modulus_kN_m2, m.poisson_ratio)
    (exp_e, mu_e), (exp_i, mu_i) = wheel_load_terms(n_e_kN, n_i_kN, m.friction) if load_terms is None \
        else load_terms
    for nu_x, n, factor, n_exp, mu in ((nu_ex, n_e_kN, factor_e, exp_e, mu_e), (nu_ix, n_i_kN, factor_i, exp_i, mu_i)):
        chi = factor * n_exp  # eq. (14)
        tau_x, tau_y = creep.saturated_coefficients(chi, mu, nu_x, nu_y)  # eqs. (16)-(17)
        forces.append(creep.creep_forces_kN(tau_x, tau_y, n))  # eq. (18)
    (t_ex, t_ey), (t_ix, t_iy) = forces
    mx = -lever_e * t_ex + lever_i * t_ix
    return AxleState(dr_e_mm, dr_i_mm, nu_ex, nu_ix, nu_y, t_ex, t_ix, t_ey, t_iy, mx)


def _pair(a: FloatLike, b: FloatLike) -> FloatArray:
    """``a`` and ``b`` (broadcast to each other) on a new leading axis of 2."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return np.stack((a, b) if a.shape == b.shape else np.broadcast_arrays(a, b))
