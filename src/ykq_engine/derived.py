"""Values the engine derives from a case: cant h, over-widening S, clearance sigma, V_max,
polar distances p_c and p_s, Q0, G_cs, F_v, the flange-contact displacement y_f and the flange
angle of Nadal's limit (both from a wheel/rail pair when the case gives one, profiles.pair), and
the speed grid. Also the cross-field checks (profile coverage, Hertz/Kalker table range,
friction, wheel unloading)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from . import contact_mechanics, curving_geometry, forces, track
from .arrays import FloatArray
from .columns import DERIVED
from .problems import BEYOND_TABLE1, CROSS_FIELD, SIZE, Problem
from .profiles import pair as profile_pair
from .profiles.delta_r import MAX_DELTA_R_MM
from .units import G_ACC_M_S2, daN_m2_to_kN_m2, kN_to_tf, mm_to_m, tf_to_kN

if TYPE_CHECKING:
    from .case import Case

#: at most this many speeds in a case's grid (speed.step_kmh must not be finer)
MAX_SPEEDS = 5000
#: a speed this close to V_max is V_max (the grid does not add V_max again; it is the V_max row)
VMAX_MATCH_KMH = 1e-9


@dataclass(frozen=True)
class Derived:
    cant_mm: float
    overwidening_mm: float
    clearance_mm: float
    vmax_kmh: float
    p_rope_m: float
    p_secant_m: float
    wheel_load_kN: float
    suspended_mass_t: float
    wind_kN: float
    #: "empty" or "loaded" (the payload added): the load state these values are of
    load_state: str
    #: y_c of an axle at the exterior rail: +c/2, or with a wheel/rail pair its flange contact
    flange_contact_mm: float
    #: the flange angle of Nadal's limit and where it comes from (limits.flange_angle_deg or the pair)
    flange_angle_deg: float
    flange_angle_source: str
    #: the coupling forces of every coupling case at the case's radius (``coupling.loads.loads``):
    #: set by the validation (``validation.check_and_derive``), None from ``derive`` alone
    coupling: Any = field(default=None, compare=False, repr=False)

    def as_rows(self) -> list[tuple[str, float, str, str]]:
        """(symbol, value, unit, meaning) rows for reports, as ``columns.DERIVED`` lists them."""
        return [(q.symbol, getattr(self, q.name), q.unit, q.meaning) for q in DERIVED.values()]


@dataclass(frozen=True)
class Curve:
    """What the track gives at a curve radius: floats for the case's own radius (``derive``),
    arrays over the radii of a radius study (``sweeping.sweep_grid``)."""

    radius_m: Any
    cant_mm: Any
    overwidening_mm: Any
    clearance_mm: Any
    vmax_kmh: Any
    p_secant_m: Any


def flange_contact_mm(case: Case) -> float:
    """y_f, the displacement of an axle in flange contact with the exterior rail: c/2 (half
    track.base_clearance_mm, the paper's), or the flange contact of the case's wheel/rail pair
    (docs/method.md, "Wheel profile")."""
    g = profile_pair.case_geometry(case)
    return case.track.base_clearance_mm / 2.0 if g is None else g.flange_contact_mm


def flange_angle(case: Case) -> tuple[float, str]:
    """(angle, where it comes from) of Nadal's limit: the pair's flange angle when the case gives
    a wheel/rail pair and limits.flange_angle_from_profile is on, else limits.flange_angle_deg."""
    g = profile_pair.case_geometry(case)
    if g is not None and case.limits.flange_angle_from_profile:
        return g.flange_angle_deg, (f"the wheel/rail pair {case.contact.profile.name}: the largest contact "
                                    "angle on the flange")
    source = "limits.flange_angle_deg"
    if g is not None:
        source += (f" (given; the wheel/rail pair's flange angle {g.flange_angle_deg:.2f} deg is not used: "
                   "limits.flange_angle_from_profile is off)")
    return case.limits.flange_angle_deg, source


def curve(case: Case, radius_m: float | FloatArray) -> Curve:
    """h (eq. 1), S (Table 1), sigma, V_max and p_s (eq. 4) at ``radius_m`` (float or array),
    unless the case gives h or S. With a wheel/rail pair the play of an axle in straight track is
    2 y_f (its flange contact on either side) in place of track.base_clearance_mm."""
    t, w = case.track, case.wagon
    s = t.overwidening_mm if t.overwidening_mm is not None else track.overwidening_mm(radius_m)
    h = t.cant_mm if t.cant_mm is not None else track.cant_mm(radius_m)
    sigma = track.clearance_mm(s, 2.0 * flange_contact_mm(case))  # sigma = c + S
    return Curve(radius_m, h, s, sigma, track.vmax_kmh(radius_m, h, t.cant_deficiency_mm),
                 curving_geometry.secant_polar_distance_m(w.pitch_m, radius_m, mm_to_m(sigma)))


#: the load states of a wagon: without and with its payload (wagon.payload_t)
EMPTY, LOADED = "empty", "loaded"


def load_states(case: Case) -> tuple[str, ...]:
    """("empty",) or, where the case gives a payload, ("empty", "loaded")."""
    return (EMPTY, LOADED) if case.wagon.payload_t > 0.0 else (EMPTY,)


def masses(case: Case, load_state: str = EMPTY) -> tuple[float, float]:
    """(Q0 [kN], G_cs [t]) of a load state (docs/method.md, "Masses"): the suspended mass
    G_cs = tare (+ payload) - 2 M_axle (eq. 23). Q0 with switch A8 (the paper): the entered
    wheel load (+ payload / 4), 1 t = 10 kN as Table 4; without: the wagon's weight on its
    four wheels, (tare (+ payload)) g / 4."""
    w = case.wagon
    payload = w.payload_t if load_state == LOADED else 0.0
    g_cs = w.tare_t + payload - 2.0 * w.axle_mass_t  # eq. (23)
    if case.method.a8_wheel_load_as_entered:  # A8
        return tf_to_kN(w.wheel_load_t + payload / 4.0), g_cs
    return (w.tare_t + payload) * G_ACC_M_S2 / 4.0, g_cs


def mass_notes(case: Case) -> list[str]:
    """Where the masses entered disagree (a note, not a refusal): with A8 the wheel load is
    independent of the tare (the paper's 4.3 t per wheel carry 17.2 t, its tare is 13.2 t)."""
    w = case.wagon
    if not case.method.a8_wheel_load_as_entered:
        return []
    carried_t = 4.0 * w.wheel_load_t
    if abs(carried_t - w.tare_t) <= 0.05 * w.tare_t:
        return []
    return [f"masses disagree: 4 wheels of Q0 = {w.wheel_load_t:g} t carry {carried_t:g} t, the tare is "
            f"{w.tare_t:g} t ({carried_t - w.tare_t:+.1f} t); switch A8 takes Q0 as entered (the paper's "
            "inputs), the consistent variant takes Q0 = tare g / 4"]


def derive(case: Case, load_state: str = EMPTY) -> Derived:
    t, w = case.track, case.wagon
    c = curve(case, t.radius_m)
    angle, source = flange_angle(case)
    q0_kN, g_cs_t = masses(case, load_state)
    return Derived(
        cant_mm=float(c.cant_mm),
        overwidening_mm=float(c.overwidening_mm),
        clearance_mm=float(c.clearance_mm),
        vmax_kmh=float(c.vmax_kmh),
        p_rope_m=curving_geometry.rope_polar_distance_m(w.pitch_m),
        p_secant_m=float(c.p_secant_m),
        wheel_load_kN=q0_kN,
        suspended_mass_t=g_cs_t,
        wind_kN=forces.wind_kN(w.lateral_surface_m2, daN_m2_to_kN_m2(t.wind_pressure_daN_m2),
                               0.5 if case.method.a6_half_wind else 1.0),
        flange_contact_mm=flange_contact_mm(case),
        flange_angle_deg=float(angle),
        flange_angle_source=source,
        load_state=load_state,
    )


def speeds_kmh(case: Case, vmax: float | None = None) -> FloatArray:
    """The speed grid: first, first + step, ... up to V_max, then V_max itself if asked for
    and not already on the grid (within VMAX_MATCH_KMH)."""
    sp = case.speed
    vmax = derive(case).vmax_kmh if vmax is None else vmax
    n = int(math.floor((vmax - sp.first_kmh) / sp.step_kmh + 1e-9)) + 1 if vmax >= sp.first_kmh else 0
    grid = sp.first_kmh + sp.step_kmh * np.arange(max(n, 0))
    if sp.include_vmax and (grid.size == 0 or vmax - grid[-1] > VMAX_MATCH_KMH):
        grid = np.concatenate((grid, [vmax]))
    return grid


#: spacing of the points where the interpolated profile is checked (derived.problems)
INTERPOLATION_CHECK_STEP_MM = 0.05


def problems(case: Case, d: Derived) -> list[Problem]:
    """Cross-field problems of a case whose single fields are in range; ``d`` = derive(case)."""
    out: list[Problem] = []
    t, c = case.track, case.contact
    if t.overwidening_mm is None and not (track.TABLE1_MIN_RADIUS_M <= t.radius_m <= track.TABLE1_MAX_RADIUS_M):
        out.append(Problem("track.radius_m", t.radius_m, track.TABLE1_RADIUS_PROBLEM, BEYOND_TABLE1))
        return out
    n = (d.vmax_kmh - case.speed.first_kmh) / case.speed.step_kmh + 2
    if d.vmax_kmh < case.speed.first_kmh:
        out.append(Problem("speed.first_kmh", case.speed.first_kmh,
                           f"must not exceed V_max = {d.vmax_kmh:.3f} km/h", CROSS_FIELD))
    elif n > MAX_SPEEDS:
        out.append(Problem("speed.step_kmh", case.speed.step_kmh,
                           f"gives {int(n)} speeds up to V_max; at most {MAX_SPEEDS} (use a larger step)", SIZE))
    lo, hi = -(d.flange_contact_mm + d.overwidening_mm), d.flange_contact_mm
    table = profile_pair.delta_r_table(case)
    pair = profile_pair.is_pair(c.profile)
    ys = table.lateral_mm
    if ys[0] > lo + 1e-12 or ys[-1] < hi - 1e-12:
        if profile_pair.is_pair(c.profile):  # the table runs to y_f; the interior wheel's side is its field side
            out.append(Problem(profile_pair.WHEEL_KEY, c.profile.wheel.spec,
                               f"on {c.profile.rail.name} the wheel {c.profile.wheel.name} touches its rail only "
                               f"from y = {ys[0]:g} mm; the interior wheel at its rail's flange contact needs "
                               f"-(y_f + S) = {lo:g} mm (the wheel profile is too narrow on its field side)",
                               CROSS_FIELD))
        else:
            out.append(Problem("contact.profile.lateral_mm", f"{ys[0]:g}..{ys[-1]:g}",
                               f"must cover {lo:g}..{hi:g} mm (flange contact at the interior and exterior rail)",
                               CROSS_FIELD))
        return out
    # the interpolated curve between the points, where the axles can be (both rails' flange
    # contact and the play between): finite, within MAX_DELTA_R_MM, and inside Tables 2 and 3
    n_grid = int(np.ceil((hi - lo) / INTERPOLATION_CHECK_STEP_MM)) + 1
    grid = np.union1d(np.linspace(lo, hi, n_grid), [y for y in ys if lo <= y <= hi])
    dr = table.delta_r_at_mm(grid)
    dr_key = profile_pair.WHEEL_KEY if pair else "contact.profile.delta_r_mm"
    worst = int(np.argmax(np.abs(np.nan_to_num(dr, nan=np.inf))))
    if not np.isfinite(dr[worst]) or abs(dr[worst]) > MAX_DELTA_R_MM:
        out.append(Problem(dr_key, f"{float(dr[worst]):.4g} at {grid[worst]:.2f} mm",
                           f"the three-point interpolation between the points reaches {float(dr[worst]):.4g} mm at "
                           f"lateral {grid[worst]:.2f} mm; it must stay within +-{MAX_DELTA_R_MM:g} mm over "
                           f"{lo:g}..{hi:g} mm (add points where the curve bends, or smooth the step)", CROSS_FIELD))
        return out
    radii = case.wagon.wheel_radius_m + mm_to_m(dr)
    beta = contact_mechanics.hertz_angle_deg(radii, c.rail_head_radius_m)
    g = contact_mechanics.ellipse_ratio(*contact_mechanics.hertz_mn(beta))
    if np.any(beta < 10.0) or np.any(g < 0.1):
        # blame the profile when the nominal wheel radius alone would be inside the tables
        beta0 = contact_mechanics.hertz_angle_deg(np.array([case.wagon.wheel_radius_m]), c.rail_head_radius_m)
        g0 = contact_mechanics.ellipse_ratio(*contact_mechanics.hertz_mn(beta0))
        k = int(np.argmin(np.minimum(beta / 10.0, g / 0.1)))
        where = f"beta = {float(beta[k]):.1f} deg, g = {float(g[k]):.3f}: outside Tables 2 and 3 " \
                "(beta >= 10 deg, g >= 0.1)"
        if beta0[0] >= 10.0 and g0[0] >= 0.1:
            out.append(Problem(dr_key, f"{float(dr[k]):g} at {grid[k]:.2f} mm",
                               f"at lateral {grid[k]:.2f} mm the rolling radius {radii[k]:.4f} m gives {where}",
                               CROSS_FIELD))
        else:
            out.append(Problem("contact.rail_head_radius_m", c.rail_head_radius_m,
                               f"with wheel radius {case.wagon.wheel_radius_m:g} m gives {where}", CROSS_FIELD))
    # wheel unloading at V_max and at standstill: Q_i must stay positive
    f_cn = forces.uncompensated_centrifugal_kN(np.array([d.vmax_kmh, 0.0]), t.radius_m, mm_to_m(d.cant_mm),
                                               t.half_gauge_m, d.suspended_mass_t, case.wagon.flexibility)
    dq = float(np.abs(forces.load_transfer_kN(f_cn, case.wagon.cg_height_m, np.copysign(d.wind_kN, f_cn),
                                              case.wagon.wind_height_m, t.half_gauge_m,
                                              case.method.a7_load_transfer_each_axle)).max())
    if dq >= 0.9 * d.wheel_load_kN:
        out.append(Problem("wagon.wheel_load_t", case.wagon.wheel_load_t,
                           f"the load transfer dQ = {dq:.1f} kN unloads a wheel below 10 % of Q0 = "
                           f"{d.wheel_load_kN:.1f} kN: quasi-static curving does not apply", CROSS_FIELD))
        return out
    qs = np.array([d.wheel_load_kN - dq, d.wheel_load_kN + dq])
    mu = contact_mechanics.friction_coefficient(qs, c.friction)
    if np.any(mu <= 0.01) or np.any(mu > 1.5):
        # name the coefficients that differ from the paper's law (all of them), else c0
        names = [f"contact.friction_c{k}" for k in range(3) if c.friction[k] != contact_mechanics.PAPER_FRICTION[k]]
        for key in names or ["contact.friction_c0"]:
            out.append(Problem(key, c.friction[int(key[-1])],
                               f"the friction law mu = c0 + c1 Q + c2 Q^2 gives mu = {float(mu.min()):.3f}.."
                               f"{float(mu.max()):.3f} for the wheel loads Q = {kN_to_tf(qs[0]):.2f}.."
                               f"{kN_to_tf(qs[1]):.2f} t of this case; it must stay between 0.01 and 1.5",
                               CROSS_FIELD))
    return out
