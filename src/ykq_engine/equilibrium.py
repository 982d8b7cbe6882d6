"""Force and moment equilibrium of the two-axle vehicle, eqs. (20)-(22), solved by bisection
on the polar distance; position from p_c < p < p_s; guiding forces P1, P2; Y1 and Y/Q.

Sign convention (one for all forces and moments, docs/method.md): x forward, y towards the
exterior of the curve; every force is a force *on the vehicle*; moments about the pole (the
vertical axis through Omega) are M = x F_y - y F_x, with x measured forward from the pole, so
axle 1 is at x = p, axle 2 at x = p - a, the body centre at x = p - a/2.

* P1, P2: lateral flange forces of the rails on axles 1 and 2 (signed; P1 < 0 is the exterior
  rail pushing axle 1 inwards). The paper writes -P1 and +P2 (secant) / -P2 (rope).
* T: creep forces of the rail on the wheels, eq. (18).
* F = F_cn + F_v at the body centre; M_TLC enters as -M_TLC (eqs. 20-22).
* Y1 = P1 + T_ey1 + T_iy1: the total lateral force of the track on axle 1 (the paper's
  Y = P1 - T_ey1 - T_iy1 with its P1 and T taken on the rail). Y1 < 0: guided by the exterior
  rail, Y/Q = |Y1|/Q_e; Y1 > 0: by the interior rail, Y/Q = Y1/Q_i (section 2.2).

Force:  P1 + P2 + sum T_y + F = 0
Moment: P1 p + P2 (p - a) + sum T_y,i p_i + F x_F + M_x - M_TLC = 0,
        M_x = sum_i [ -l_e T_ex,i + l_i T_ix,i ]   (longitudinal creep forces, levers l_e, l_i)
Free position: P2 = 0, unknown p (bisection); secant: p = p_s; rope: p = p_c.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

import numpy as np

from . import contact, creep, geometry
from .profile import Profile, wheel_delta_r_mm
from .units import m_to_mm, mm_to_m

FREE, SECANT, ROPE, NONE = 0, 1, 2, 3
#: NONE: no equilibrium could be evaluated (a wheel unloaded: possible in radius-speed grids
#: beyond V_max, never in a validated sweep up to V_max)
POSITION_NAMES = np.array(["free", "secant", "rope", "none"])

#: the paper's effective wind in the load transfer while F_cn < 0 (switch A5), kN
A5_LOAD_TRANSFER_WIND_KN = 0.043

BISECTION_TOL_M = 1e-10


@dataclass(frozen=True)
class Model:
    """Everything the equilibrium needs, as floats or arrays broadcastable against the speeds."""

    radius_m: np.ndarray
    pitch_m: float
    half_gauge_m: float
    wheel_radius_m: float
    overwidening_mm: np.ndarray
    flange_contact_mm: float
    p_rope_m: np.ndarray
    p_secant_m: np.ndarray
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

    delta_r_e_mm: np.ndarray
    delta_r_i_mm: np.ndarray
    nu_ex: np.ndarray
    nu_ix: np.ndarray
    nu_y: np.ndarray
    t_ex_kN: np.ndarray
    t_ix_kN: np.ndarray
    t_ey_kN: np.ndarray
    t_iy_kN: np.ndarray
    moment_x_kNm: np.ndarray  # -l_e T_ex + l_i T_ix

    @property
    def t_y_kN(self):
        return self.t_ey_kN + self.t_iy_kN


def axle_state(m: Model, p_axle_m, y_c_mm, n_e_kN, n_i_kN, eta_m) -> AxleState:
    """Creepages and creep forces of one axle at polar distance ``p_axle_m``, displaced y_c."""
    s_mm = m.overwidening_mm
    dr_e_mm, dr_i_mm = wheel_delta_r_mm(m.profile, y_c_mm, s_mm)
    dr_e, dr_i = mm_to_m(dr_e_mm), mm_to_m(dr_i_mm)
    e, r, radius = m.half_gauge_m, m.wheel_radius_m, m.radius_m
    if m.eta_zero:  # A3: eta = 0, hence K = 1
        eta = np.zeros_like(np.asarray(eta_m, dtype=float))
        k = 1.0
    else:
        eta = eta_m
        k = creep.regime(radius, eta, creep.cone_inverse_height_per_m(e, r, dr_e, dr_i))  # eq. (7)
    s_m = mm_to_m(s_mm)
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
    for nu_x, n, dr in ((nu_ex, n_e_kN, dr_e), (nu_ix, n_i_kN, dr_i)):
        # eqs. (9)-(14); the radius-dependent factor is computed on the (small) shape of dr
        chi = contact.creep_coefficient_factor(r + dr, m.rail_head_radius_m, m.shear_modulus_kN_m2,
                                               m.poisson_ratio) * contact.load_exponent(n)
        mu = contact.friction_coefficient(n, m.friction)  # eq. (15)
        tau_x, tau_y = creep.saturated_coefficients(chi, mu, nu_x, nu_y)  # eqs. (16)-(17)
        forces.append(creep.creep_forces_kN(tau_x, tau_y, n))  # eq. (18)
    (t_ex, t_ey), (t_ix, t_iy) = forces
    mx = -lever_e * t_ex + lever_i * t_ix
    return AxleState(dr_e_mm, dr_i_mm, nu_ex, nu_ix, nu_y, t_ex, t_ix, t_ey, t_iy, mx)


@dataclass(frozen=True)
class Equilibrium:
    polar_distance_m: np.ndarray
    position: np.ndarray  # FREE / SECANT / ROPE codes
    P1_kN: np.ndarray
    P2_kN: np.ndarray
    Y1_kN: np.ndarray
    axle1: AxleState
    axle2: AxleState


class _Evaluator:
    """Axle states and the equilibrium residuals at a polar distance p (arrays)."""

    def __init__(self, m: Model, f_kN, m_tlc_kNm, n_e_kN, n_i_kN, eta_m):
        self.m, self.f, self.m_tlc = m, f_kN, m_tlc_kNm
        self.n_e, self.n_i, self.eta = n_e_kN, n_i_kN, eta_m

    def subset(self, shape, sel) -> "_Evaluator":
        """The evaluator restricted to the points ``sel`` (a boolean mask of ``shape``)."""
        def take(x):
            return np.broadcast_to(x, shape)[sel]
        m = replace(self.m, radius_m=take(self.m.radius_m), overwidening_mm=take(self.m.overwidening_mm),
                    p_rope_m=take(self.m.p_rope_m), p_secant_m=take(self.m.p_secant_m))
        return _Evaluator(m, take(self.f), take(self.m_tlc), take(self.n_e), take(self.n_i), take(self.eta))

    def states(self, p):
        m = self.m
        a = m.pitch_m
        y1 = np.full(np.shape(p), m.flange_contact_mm)  # axle 1 at the exterior rail
        y2 = m.flange_contact_mm - m_to_mm(geometry.approach_m(p, a, m.radius_m))  # eq. (3)
        ax1 = axle_state(m, p, y1, self.n_e, self.n_i, self.eta)
        ax2 = axle_state(m, p - a, y2, self.n_e, self.n_i, self.eta)
        return ax1, ax2

    def linear_terms(self, p, ax1, ax2):
        """(A, B) with P1 + P2 = A and P1 p + P2 (p - a) = B (eqs. 20-22)."""
        a = self.m.pitch_m
        lever = p + a / 2.0 if self.m.lever_p_plus_half_pitch else p - a / 2.0  # A1
        big_a = -(ax1.t_y_kN + ax2.t_y_kN + self.f)
        big_b = -(ax1.t_y_kN * p + ax2.t_y_kN * (p - a) + self.f * lever
                  + ax1.moment_x_kNm + ax2.moment_x_kNm - self.m_tlc)
        return big_a, big_b

    def free_residual(self, p, states=None):
        """g(p) = A p - B: zero when the free position (P2 = 0) is in equilibrium."""
        big_a, big_b = self.linear_terms(p, *(states or self.states(p)))
        return big_a * p - big_b


def solve(m: Model, f_kN, m_tlc_kNm, n_e_kN, n_i_kN, eta_m) -> Equilibrium:
    """Position, polar distance and guiding forces for arrays of F, M_TLC and wheel loads.

    g(p) = a P2(p) is the flange force axle 2 would need at p with P1 balancing the lateral
    forces. The secant position (interior rail on axle 2, P2 > 0) is in equilibrium when
    g(p_s) > 0, the rope position (exterior rail, P2 < 0) when g(p_c) < 0, a free position at a
    root of g. Usually g decreases with p (the rear axle's lateral creep force grows with p) and
    exactly one holds; where it does not (g can rise just after p_c, where the rear axle leaves
    the steep flange part of the profile) several may hold and the engine takes, in this order,
    secant, rope, then the free root found by bisection on [p_c, p_s] to BISECTION_TOL_M.
    Points where the residual is not finite (a wheel unloaded) get position NONE and NaN.
    """
    shape = np.broadcast_shapes(np.shape(f_kN), np.shape(m_tlc_kNm), np.shape(n_e_kN),
                                np.shape(m.radius_m))
    ev = _Evaluator(m, f_kN, m_tlc_kNm, n_e_kN, n_i_kN, eta_m)
    # the axle states at p_c and p_s keep the (small) shape of the geometry where they can
    at_c, at_s = ev.states(m.p_rope_m), ev.states(m.p_secant_m)
    g_c = np.broadcast_to(ev.free_residual(m.p_rope_m, at_c), shape)
    g_s = np.broadcast_to(ev.free_residual(m.p_secant_m, at_s), shape)
    position = np.where(g_s > 0.0, SECANT, np.where(g_c < 0.0, ROPE, FREE))
    position = np.where(np.isfinite(g_c) & np.isfinite(g_s), position, NONE)
    secant = position == SECANT
    p = np.where(secant, np.broadcast_to(m.p_secant_m, shape), np.broadcast_to(m.p_rope_m, shape))
    ax1, ax2 = (_select(secant, s_, c_, shape) for s_, c_ in zip(at_s, at_c))
    free = position == FREE
    if np.any(free):
        sub = ev.subset(shape, free)
        lo, hi = p[free], np.broadcast_to(m.p_secant_m, shape)[free]
        width = float(np.max(hi - lo))
        n_iter = max(1, int(np.ceil(np.log2(max(width, BISECTION_TOL_M) / BISECTION_TOL_M))))
        for _ in range(n_iter):
            mid = 0.5 * (lo + hi)
            right = sub.free_residual(mid) > 0.0  # root beyond mid
            lo = np.where(right, mid, lo)
            hi = np.where(right, hi, mid)
        p[free] = 0.5 * (lo + hi)
        f1, f2 = sub.states(p[free])
        ax1, ax2 = _scatter(ax1, free, f1), _scatter(ax2, free, f2)
    big_a, big_b = ev.linear_terms(p, ax1, ax2)
    a = m.pitch_m
    p2 = np.where(free, 0.0, (big_a * p - big_b) / a)
    p1 = big_a - p2
    y1 = p1 + ax1.t_y_kN
    return Equilibrium(p, position, p1, p2, y1, ax1, ax2)


def _select(mask, a: AxleState, b: AxleState, shape) -> AxleState:
    """Field by field: ``a`` where mask, else ``b`` (full-shape copies)."""
    return AxleState(*(np.where(mask, np.broadcast_to(getattr(a, f.name), shape),
                                np.broadcast_to(getattr(b, f.name), shape))
                       for f in fields(AxleState)))


def _scatter(full: AxleState, mask, part: AxleState) -> AxleState:
    """``full`` with the points of ``mask`` replaced by ``part`` (in place on full's arrays)."""
    for f in fields(AxleState):
        getattr(full, f.name)[mask] = getattr(part, f.name)
    return full


def derailment_quotient(y1_kN, q_e_kN, q_i_kN):
    """Y/Q by the paper's rule: Y1 < 0 uses Q_e, Y1 > 0 uses Q_i; shown positive (section 2.2)."""
    return np.where(y1_kN < 0.0, -y1_kN / q_e_kN, y1_kN / q_i_kN)
