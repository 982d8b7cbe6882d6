"""The sweep: coupling cases times speeds (and radii for radius studies), vectorised.

Every array operation runs over all speeds (and radii) and all enabled coupling cases at once:
there is no Python loop over speeds.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import creep, equilibrium, forces, track
from .geometry import rope_polar_distance_m, secant_polar_distance_m
from .case import Case, CouplingCase, check
from .derived import Derived, derive, speeds_kmh
from .units import mm_to_m, tf_cm2_to_kN_m2
from .case import CaseError


@dataclass(frozen=True)
class CaseResult:
    """One coupling case over the speed grid (numpy arrays over speed)."""

    number: int  # 1, 2, 3 ... in file order (the paper's (1)-(4))
    label: str
    coupling: CouplingCase
    speed_kmh: np.ndarray
    F_cn_kN: np.ndarray
    F_v_kN: np.ndarray  # with F_cn's orientation, as Table 4 prints it
    Q_e_kN: np.ndarray
    Q_i_kN: np.ndarray
    Y1_kN: np.ndarray
    Y_over_Q: np.ndarray
    position: np.ndarray  # 'free', 'secant' or 'rope'
    polar_distance_m: np.ndarray
    P1_kN: np.ndarray
    P2_kN: np.ndarray
    T_y1_kN: np.ndarray  # lateral creep forces on axle 1 (both wheels)
    T_y2_kN: np.ndarray

    @property
    def M_TLC_kNm(self) -> float:
        return self.coupling.moment_kNm


@dataclass(frozen=True)
class SweepResult:
    case: Case
    derived: Derived
    speed_kmh: np.ndarray
    cases: list[CaseResult]

    def by_number(self, number: int) -> CaseResult:
        return next(c for c in self.cases if c.number == number)


def _signed_like(value, reference):
    """``value`` with the sign of ``reference`` (positive where reference == 0)."""
    return np.where(reference < 0.0, -value, value)


def loads(case: Case, d: Derived, f_cn_kN):
    """(F_v shown, F_v in the equilibrium, dQ, Q_e, Q_i) for an array of F_cn."""
    meth, w, t = case.method, case.wagon, case.track
    f_v_shown = _signed_like(d.wind_kN, f_cn_kN)  # "same orientation as F_cn, the worst case"
    f_v_eq = np.full_like(f_cn_kN, d.wind_kN) if meth.a2_wind_always_exterior else f_v_shown  # A2
    f_v_dq = np.where(f_cn_kN < 0.0, equilibrium.A5_LOAD_TRANSFER_WIND_KN, f_v_shown) \
        if meth.a5_load_transfer_wind_slip else f_v_shown  # A5
    dq = forces.load_transfer_kN(f_cn_kN, w.cg_height_m, f_v_dq, w.wind_height_m, t.half_gauge_m)  # (25)
    return f_v_shown, f_v_eq, dq, d.wheel_load_kN + dq, d.wheel_load_kN - dq


def model(case: Case, radius_m=None, overwidening_mm=None, derived: Derived | None = None) -> equilibrium.Model:
    d = derive(case) if derived is None else derived
    t, w, c, meth = case.track, case.wagon, case.contact, case.method
    radius = t.radius_m if radius_m is None else radius_m
    s_mm = d.overwidening_mm if overwidening_mm is None else overwidening_mm
    sigma_m = mm_to_m(track.clearance_mm(s_mm, t.base_clearance_mm))
    return equilibrium.Model(
        radius_m=np.asarray(radius, dtype=float),
        pitch_m=w.pitch_m,
        half_gauge_m=t.half_gauge_m,
        wheel_radius_m=w.wheel_radius_m,
        overwidening_mm=np.asarray(s_mm, dtype=float),
        flange_contact_mm=d.flange_contact_mm,
        p_rope_m=np.asarray(rope_polar_distance_m(w.pitch_m)),
        p_secant_m=np.asarray(secant_polar_distance_m(w.pitch_m, radius, sigma_m)),
        profile=c.profile,
        rail_head_radius_m=c.rail_head_radius_m,
        shear_modulus_kN_m2=tf_cm2_to_kN_m2(c.shear_modulus_tf_cm2),
        poisson_ratio=c.poisson_ratio,
        friction=c.friction,
        lever_p_plus_half_pitch=meth.a1_lateral_lever_p_plus_half_pitch,
        eta_zero=meth.a3_eta_zero,
        overwidening_contact=meth.a4_overwidening_contact,
    )


def _solve_grid(case: Case, d: Derived, couplings, speed_kmh, radius_m, cant_mm, s_mm):
    """Arrays of shape (n_couplings, *shape of speed/radius broadcast)."""
    t, w = case.track, case.wagon
    f_cn = forces.uncompensated_centrifugal_kN(speed_kmh, radius_m, mm_to_m(cant_mm), t.half_gauge_m,
                                               d.suspended_mass_t, w.flexibility)  # eq. (23)
    f_v_shown, f_v_eq, dq, q_e, q_i = loads(case, d, f_cn)
    m_tlc = np.array([c.moment_kNm for c in couplings], dtype=float)  # eq. (19)
    m_tlc = m_tlc.reshape((-1,) + (1,) * np.ndim(f_cn))
    eta = creep.load_offset_m(dq, d.wheel_load_kN, t.half_gauge_m)  # eq. (7)
    mod = model(case, radius_m, s_mm, d)
    eq = equilibrium.solve(mod, f_cn + f_v_eq, m_tlc, q_e, q_i, eta)
    yq = equilibrium.derailment_quotient(eq.Y1_kN, q_e, q_i)
    return f_cn, f_v_shown, q_e, q_i, eq, yq


def sweep(case: Case) -> SweepResult:
    """Y1 and Y/Q of every enabled coupling case over the case's speed grid.

    Raises ``CaseError`` (one line per bad field) for an invalid case."""
    check(case)
    d = derive(case)
    v = speeds_kmh(case, d.vmax_kmh)
    enabled = [(i, c) for i, c in enumerate(case.couplings, 1) if c.enabled]
    results: list[CaseResult] = []
    if enabled and v.size:
        f_cn, f_v, q_e, q_i, eq, yq = _solve_grid(case, d, [c for _, c in enabled], v,
                                                 case.track.radius_m, d.cant_mm, d.overwidening_mm)
        shape = (len(enabled), v.size)

        def row(x, k):
            return np.broadcast_to(x, shape)[k].copy()

        for k, (number, c) in enumerate(enabled):
            results.append(CaseResult(
                number=number, label=c.label, coupling=c, speed_kmh=v.copy(),
                F_cn_kN=f_cn.copy(), F_v_kN=f_v.copy(), Q_e_kN=q_e.copy(), Q_i_kN=q_i.copy(),
                Y1_kN=row(eq.Y1_kN, k), Y_over_Q=row(yq, k),
                position=equilibrium.POSITION_NAMES[row(eq.position, k)],
                polar_distance_m=row(eq.polar_distance_m, k),
                P1_kN=row(eq.P1_kN, k), P2_kN=row(eq.P2_kN, k),
                T_y1_kN=row(eq.axle1.t_y_kN, k), T_y2_kN=row(eq.axle2.t_y_kN, k),
            ))
    return SweepResult(case, d, v, results)


@dataclass(frozen=True)
class GridResult:
    """Radius-and-speed study: arrays of shape (n_couplings, n_radii, n_speeds)."""

    radius_m: np.ndarray
    speed_kmh: np.ndarray
    vmax_kmh: np.ndarray  # per radius
    admissible: np.ndarray  # (n_radii, n_speeds): speed <= V_max(R) and every case solved
    labels: list[str]
    Y1_kN: np.ndarray
    Y_over_Q: np.ndarray
    position: np.ndarray  # codes: equilibrium.FREE / SECANT / ROPE / NONE


def sweep_grid(case: Case, radii_m, speeds_kmh) -> GridResult:
    """Every enabled coupling case at every (radius, speed) pair. Cant and over-widening follow
    eq. (1) and Table 1 per radius unless the case fixes them; radii must lie in the range the
    case allows (100-350 m for Table 1)."""
    check(case)
    radii = np.asarray(radii_m, dtype=float).reshape(-1, 1)
    v = np.asarray(speeds_kmh, dtype=float).reshape(1, -1)
    t = case.track
    s_mm = np.full_like(radii, t.overwidening_mm) if t.overwidening_mm is not None else track.overwidening_mm(radii)
    h_mm = np.full_like(radii, t.cant_mm) if t.cant_mm is not None else track.cant_mm(radii)
    if np.any(~np.isfinite(s_mm)):
        bad = radii[~np.isfinite(s_mm)].ravel()[0]
        raise CaseError([("track.radius_m", float(bad), "must be between 100 and 350 m (Table 1) "
                          "unless track.overwidening_mm is given")])
    d = derive(case)
    enabled = [c for c in case.couplings if c.enabled]
    with np.errstate(invalid="ignore", divide="ignore"):  # unloaded wheels beyond V_max -> NONE
        _, _, _, _, eq, yq = _solve_grid(case, d, enabled, v, radii, h_mm, s_mm)
    shape = (len(enabled), radii.size, v.size)
    vmax = track.vmax_kmh(radii, h_mm, t.cant_deficiency_mm).ravel()
    solved = np.all(eq.position != equilibrium.NONE, axis=0) if eq.position.ndim == 3 else eq.position != equilibrium.NONE
    return GridResult(radii.ravel(), v.ravel(), vmax, (v <= vmax[:, None] + 1e-9) & solved,
                      [c.label for c in enabled], np.broadcast_to(eq.Y1_kN, shape),
                      np.broadcast_to(yq, shape), np.broadcast_to(eq.position, shape))
