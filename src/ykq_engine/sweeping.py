"""The sweep: coupling cases times speeds (and radii for radius studies), vectorised.

Every array operation runs over all speeds (and radii), all enabled coupling cases and, with
``track.wind_direction = "worst"``, both wind directions at once: there is no Python loop over
speeds. Each point gets its contact state (equilibrium.solve), the wheel forces and the
assessment quantities (docs/method.md: "Contact states", "Wheel forces", "Wind direction").
"""

from __future__ import annotations

import functools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, fields, replace
from typing import Any

import numpy as np
import numpy.typing as npt

from . import axle, creep, equilibrium, forces, layouts, track, twist, wheel_forces, wind
from .arrays import BoolArray, FloatArray, FloatLike, IntArray, StrArray
from .case import Case, CaseError, CouplingCase
from .coupling import loads as coupling
from .derived import LOADED, VMAX_MATCH_KMH, Curve, Derived, curve, derive, load_states, speeds_kmh
from .limits import limit_values
from .problems import BEYOND_TABLE1, CROSS_FIELD, Problem
from .profiles import pair as profile_pair
from .units import mm_to_m, tf_cm2_to_kN_m2
from .validation import check_and_derive


@dataclass(frozen=True)
class CaseResult:
    """One coupling case over the speed grid (numpy arrays over speed)."""

    number: int  # 1, 2, 3 ... in file order (the paper's (1)-(4))
    label: str
    coupling: CouplingCase
    load_state: str  # 'empty' or 'loaded' (derived.load_states)
    speed_kmh: FloatArray
    F_cn_kN: FloatArray
    F_v_kN: FloatArray  # with A2 (paper) as Table 4 prints it (F_cn's orientation); else the reported state's wind
    Q_e_kN: FloatArray
    Q_i_kN: FloatArray
    Y1_kN: FloatArray
    Y_over_Q: FloatArray
    position: StrArray  # 'free', 'secant', 'rope', another contact state, 'several' or 'none'
    polar_distance_m: FloatArray
    P1_kN: FloatArray
    P2_kN: FloatArray
    T_y1_kN: FloatArray  # lateral creep forces on axle 1 (both wheels)
    T_y2_kN: FloatArray
    # --- assessment (docs/method.md: "Contact states", "Wheel forces", "Wind direction") -------
    # y positive towards the exterior of the curve; forces of the track on the wheels
    wind: StrArray  # 'exterior' / 'interior' / 'none': the wind in the reported state's equilibrium
    #: the contact state the numbers belong to (= position where one state is admissible; where
    #: several are, the first in equilibrium.PRIORITY)
    configuration: StrArray
    contact_1: StrArray  # flange contact of axle 1: 'exterior' / 'interior' / 'none'
    contact_2: StrArray
    y_c1_mm: FloatArray  # lateral positions of the axles in the track
    y_c2_mm: FloatArray
    Y_e1_kN: FloatArray  # lateral force on each wheel: creep force + its flange force
    Y_i1_kN: FloatArray
    Y_e2_kN: FloatArray
    Y_i2_kN: FloatArray
    SumY2_kN: FloatArray  # Y_e2 + Y_i2 (axle 1: Y1_kN)
    YQ_e1: FloatArray  # flange-climb quotients: exterior wheels -Y_e/Q_e, interior +Y_i/Q_i
    YQ_i1: FloatArray
    YQ_e2: FloatArray
    YQ_i2: FloatArray
    #: the assessment quotient: the largest flange-climb quotient of the wheels in flange
    #: contact (0 where no flange touches); with wind 'worst' the larger of both directions
    YQ_flange: FloatArray
    YQ_flange_wheel: StrArray  # 'axle 1 exterior' ... or 'none'
    YQ_flange_wind: StrArray  # the wind direction it belongs to
    YQ_flange_state: StrArray  # the contact state it belongs to (the worse where several are admissible)
    YQ_flange_end: StrArray  # the coupling end it belongs to: front_end / rear_end / both_ends
    SumY1_abs_kN: FloatArray  # |sum Y| of each axle (Prud'homme); 'worst': the larger of both
    SumY2_abs_kN: FloatArray
    SumY_end: StrArray  # the coupling end the larger of the two |sum Y| belongs to
    #: at least one admissible contact state (in every wind direction and coupling end computed)
    admissible: BoolArray
    message: StrArray  # the contact state, or why the point is not assessable
    # --- several admissible states (hysteresis): the first one beside the reported state ----
    #: several admissible states in any wind direction or at any coupling end (the worse assessed)
    several_states: BoolArray
    other_state: StrArray  # its name, '' where the state shown is the only admissible one
    Y1_other_kN: FloatArray  # its Y1 (NaN: none)
    YQ_flange_other: FloatArray  # its flanging-wheel Y/Q (NaN: none)
    # --- the coupling forces at the case's radius (coupling.loads.loads; the same at every speed) ---
    C_T_mm: FloatArray  # buffer compression: entered, or the inner buffers' from the geometry
    F_buffer_kN: FloatArray  # buffer force F: entered, or the inner buffers' from the geometry
    BG_m: FloatArray  # the lever of eq. (19): entered, or the geometric lever
    M_TLC_kNm: FloatArray  # the couple of one end, eq. (19) (in the equilibrium with coupling_model one_end)
    F_c_kN: FloatArray  # lateral force of the couplings at the body centre (both_ends; one_end: 0)
    # --- margins to the case's limits (docs/method.md, "Limits and verdict"): limit - value,
    # negative where the limit is exceeded; read them only where ``admissible``
    margin_nadal: FloatArray  # Nadal's limit - YQ_flange
    margin_yq_limit: FloatArray  # limits.yq_limit - YQ_flange
    margin_prudhomme_kN: FloatArray  # Prud'homme's limit - the larger |sum Y| of the two axles
    # --- the twisted-track load case (docs/method.md, "Twisted track"; NaN / False where
    # twist.enabled is off): the leading axle's exterior wheel and axle 2's interior unloaded
    Q_e1_twist_kN: FloatArray  # load of the flanging wheel (axle 1), Q0 + dQ - dQ_t (T3), the smaller over the winds
    dQ_Q0_twist: FloatArray  # its unloading (Q0 - Q_e1)/Q0, the larger of the wind directions (T5)
    YQ_flange_twist: FloatArray  # the flanging-wheel Y/Q on twisted track (as YQ_flange)
    YQ_flange_twist_wheel: StrArray  # its wheel ('axle 1 exterior' ...; '' where twist is off)
    YQ_flange_twist_end: StrArray  # its coupling end ('' where twist is off)
    twist_admissible: BoolArray  # an admissible contact state on twisted track
    margin_yq_twist: FloatArray  # the twisted-track Y/Q limit - YQ_flange_twist
    margin_unloading_twist: FloatArray  # twist.unloading_limit - dQ_Q0_twist

    @property
    def SumY1_kN(self) -> FloatArray:
        """Y_e1 + Y_i1: the guiding force Y1."""
        return self.Y1_kN

    # the load transfer is the body's: both axles carry Q_e on the exterior, Q_i on the interior wheel
    Q_e1_kN = Q_e2_kN = property(lambda self: self.Q_e_kN)
    Q_i1_kN = Q_i2_kN = property(lambda self: self.Q_i_kN)


@dataclass(frozen=True)
class SweepResult:
    case: Case
    derived: Derived
    speed_kmh: FloatArray
    cases: list[CaseResult]
    #: the loaded wagon's sweep where the case gives a payload (wagon.payload_t), else None
    loaded: SweepResult | None = None
    #: the same load state solved at the verdict's speeds (``verdict_speeds``), from the one
    #: solve of ``sweep`` (the table's rows are taken from it); None: solved when assessed
    verdict_grid: SweepResult | None = field(default=None, compare=False, repr=False)

    @property
    def load_results(self) -> list[SweepResult]:
        """The sweep of every load state: the empty wagon, and the loaded one where computed."""
        return [self] if self.loaded is None else [self, self.loaded]

    @functools.cached_property
    def assessment_results(self) -> list[SweepResult]:
        """Every load state swept over the verdict's speeds (``verdict_speeds``), refined
        around each coupling case's largest Y/Q and |sum Y| (docs/method.md, "Verdict speeds"):
        what ``assessment.assess`` judges, so that the verdict does not depend on the table's
        speed step. Computed once, when first asked for."""
        return [_assessment_sweep(r) for r in self.load_results]

    def by_number(self, number: int) -> CaseResult:
        return next(c for c in self.cases if c.number == number)

    @property
    def vmax_index(self) -> int | None:
        """Index of the V_max row in ``speed_kmh`` (the last speed, when it is V_max within
        ``derived.VMAX_MATCH_KMH``), else None."""
        v = self.speed_kmh
        if v.size and abs(float(v[-1]) - self.derived.vmax_kmh) <= VMAX_MATCH_KMH:
            return v.size - 1
        return None


def _signed_like(value: float | FloatArray, reference: float | FloatArray) -> FloatArray:
    """``value`` with the sign of ``reference`` (positive where reference == 0)."""
    return np.where(reference < 0.0, -value, value)


def loads(case: Case, d: Derived, f_cn_kN: FloatArray, wind_sign: FloatArray | None = None
          ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
    """(F_v shown, F_v in the equilibrium, dQ, Q_e, Q_i) for an array of F_cn and the signs of
    the wind (+1 exterior, -1 interior, 0 none; default: the case's track.wind_direction, the
    exterior one for 'worst'), docs/method.md "Wind direction"."""
    meth, w, t = case.method, case.wagon, case.track
    sign = wind.signs(case, f_cn_kN)[0] if wind_sign is None else wind_sign
    f_v_key = sign * d.wind_kN
    f_v_cn = _signed_like(d.wind_kN, f_cn_kN)  # "same orientation as F_cn, the worst case"
    f_v_shown = f_v_cn if meth.a2_wind_always_exterior else f_v_key  # Table 4 prints F_cn's orientation
    f_v_eq = np.full_like(f_v_key, d.wind_kN) if meth.a2_wind_always_exterior else f_v_key  # A2
    f_v_dq = np.where(f_cn_kN < 0.0, equilibrium.A5_LOAD_TRANSFER_WIND_KN, f_v_cn) \
        if meth.a5_load_transfer_wind_slip else f_v_key  # A5
    dq = forces.load_transfer_kN(f_cn_kN, w.cg_height_m, f_v_dq, w.wind_height_m, t.half_gauge_m,
                                 meth.a7_load_transfer_each_axle)  # eq. (25); A7
    return f_v_shown, f_v_eq, dq, d.wheel_load_kN + dq, d.wheel_load_kN - dq


def _curve_of(case: Case, d: Derived) -> Curve:
    """The case's own curve, from its derived values (nothing recomputed)."""
    return Curve(case.track.radius_m, d.cant_mm, d.overwidening_mm, d.clearance_mm, d.vmax_kmh, d.p_secant_m)


def model(case: Case, derived: Derived | None = None, at: Curve | None = None) -> axle.Model:
    """The equilibrium's inputs for ``case`` on the curve ``at`` (default: the case's own)."""
    d = derive(case) if derived is None else derived
    at = _curve_of(case, d) if at is None else at
    t, w, c, meth = case.track, case.wagon, case.contact, case.method
    return axle.Model(
        radius_m=np.asarray(at.radius_m, dtype=float),
        pitch_m=w.pitch_m,
        half_gauge_m=t.half_gauge_m,
        wheel_radius_m=w.wheel_radius_m,
        overwidening_mm=np.asarray(at.overwidening_mm, dtype=float),
        flange_contact_mm=d.flange_contact_mm,
        p_rope_m=np.asarray(d.p_rope_m),
        p_secant_m=np.asarray(at.p_secant_m, dtype=float),
        profile=profile_pair.delta_r_table(case),  # the points, or the wheel/rail pair's table
        rail_head_radius_m=c.rail_head_radius_m,
        shear_modulus_kN_m2=tf_cm2_to_kN_m2(c.shear_modulus_tf_cm2),
        poisson_ratio=c.poisson_ratio,
        friction=c.friction,
        lever_p_plus_half_pitch=meth.a1_lateral_lever_p_plus_half_pitch,
        eta_zero=meth.a3_eta_zero,
        overwidening_contact=meth.a4_overwidening_contact,
    )


class _Solution:
    """The solved grid: the states of every wind direction and coupling end computed and, for
    each output, the direction and end it is taken from (docs/method.md, "Wind direction",
    "Coupling end", "Several admissible states").

    The equilibrium's arrays have shape ([n_dir,] n_end * n_couplings, *grid): a leading axis
    of wind directions for 'worst', the coupling ends stacked on the coupling axis (end-major).
    The properties give (n_couplings, *grid): the reported state (Table 4's columns) is the
    first end's (the front end for 'worst': the paper's sign) in the direction pressing axle 1
    harder onto its rail; every assessed quantity is the worse over the admissible states, the
    directions and the ends, with where it comes from."""

    def __init__(self, f_cn: FloatArray, f_v_shown: FloatArray, f_v_eq: FloatArray, q_e: FloatArray, q_i: FloatArray,
                 eq: equilibrium.Equilibrium, n_dir: int, ends: Sequence[str] = (coupling.FRONT_END,),
                 q_axle2: tuple[FloatArray, FloatArray] | None = None) -> None:
        self.f_cn, self._f_v_shown, self._f_v_eq, self.n_dir = f_cn, f_v_shown, f_v_eq, n_dir
        self.ends, self.n_end = tuple(ends), len(ends)
        self._q_e, self._q_i, self._eq = q_e, q_i, eq  # axle 1's where q_axle2 gives axle 2's (twist)
        self._ndim = eq.P1_kN.ndim - (1 if n_dir > 1 else 0)  # (n_end * n_couplings, *grid)
        self.wheels_all = wheel_forces.wheel_forces(eq, q_e, q_i, q_axle2)
        self.env_all = wheel_forces.state_envelope(eq, q_e, q_i, self.wheels_all, q_axle2)
        # worst: the state of the direction pressing axle 1 harder onto its rail
        self.g: IntArray | None = wind.governing_index(eq.Y1_kN, eq.contact1) if n_dir > 1 else None

    # --- the reported state: the chosen wind direction, the first end ------------------------
    def _first_end(self, x: npt.ArrayLike) -> npt.NDArray[Any]:
        """x (coupling axis first, ends stacked) at the first end: its first n_couplings rows."""
        x = np.asarray(x)
        if self.n_end == 1 or x.ndim < self._ndim or x.shape[0] == 1:  # no coupling axis of its own
            return x
        return x[: x.shape[0] // self.n_end]

    def pick(self, x: npt.NDArray[Any], index: IntArray | None = None) -> npt.NDArray[Any]:
        """x (leading axis: wind direction, for several) in the reported (or ``index``) direction,
        all ends."""
        g = self.g if index is None else index
        if g is None:
            return x
        x = np.broadcast_to(x, (self.n_dir,) + g.shape)
        out: npt.NDArray[Any] = np.where(g == 1, x[1], x[0])
        return out

    def report(self, x: npt.NDArray[Any], index: IntArray | None = None) -> npt.NDArray[Any]:
        """x in the reported direction, at the first end."""
        return self._first_end(self.pick(x, index))

    @functools.cached_property
    def eq(self) -> equilibrium.Equilibrium:
        e = self._eq
        if self.g is None and self.n_end == 1:
            return e
        values: list[Any] = [
            axle.AxleState(*(self.report(getattr(v, f.name)) for f in fields(axle.AxleState)))
            if isinstance(v, axle.AxleState) else (() if f.name == "alternatives" else self.report(v))
            for v, f in ((getattr(e, f.name), f) for f in fields(equilibrium.Equilibrium))]
        return equilibrium.Equilibrium(*values)

    @functools.cached_property
    def wheels(self) -> wheel_forces.WheelForces:
        w = self.wheels_all
        if self.g is None and self.n_end == 1:
            return w
        return wheel_forces.WheelForces(*(
            np.stack([self.report(x) for x in v]) if v.ndim == self._eq.P1_kN.ndim + 1 else self.report(v)
            for v in (getattr(w, f.name) for f in fields(wheel_forces.WheelForces))))

    f_v_shown = property(lambda self: self.report(self._f_v_shown))
    q_e = property(lambda self: self.report(self._q_e))
    q_i = property(lambda self: self.report(self._q_i))
    #: the sign of the wind in the equilibrium: +1 exterior, -1 interior, 0 none
    wind_sign = property(lambda self: self.report(self._eq_sign))

    @functools.cached_property
    def _eq_sign(self) -> FloatArray:
        return np.sign(self._f_v_eq) * np.ones(self._eq.P1_kN.shape)

    @functools.cached_property
    def yq(self) -> FloatArray:
        """The paper's Y/Q (section 2.2) of the reported state."""
        return wheel_forces.derailment_quotient(self.eq.Y1_kN, self.q_e, self.q_i)

    # --- the assessed quantities: the worse over states, directions and ends ------------------
    def _by_end(self, x: npt.ArrayLike) -> npt.NDArray[Any]:
        """(n_end, n_couplings, *grid) from x of shape (n_end * n_couplings, *grid)."""
        x = np.asarray(x)
        return x.reshape((self.n_end, x.shape[0] // self.n_end) + x.shape[1:])

    @functools.cached_property
    def _yq_choice(self) -> tuple[IntArray | None, IntArray]:
        """(direction index, end index) of the larger flanging-wheel quotient per point."""
        yq = np.where(np.isnan(self.env_all.YQ_flange), -np.inf, self.env_all.YQ_flange)
        d = None if self.g is None else np.argmax(yq, axis=0)
        best = yq if d is None else self.pick(yq, d)  # (n_end * n_c, *grid)
        e = np.argmax(self._by_end(best), axis=0)
        return d, e

    def _assessed(self, x: npt.NDArray[Any], choice: tuple[IntArray | None, IntArray] | None = None
                  ) -> npt.NDArray[Any]:
        """x of the state envelope at the chosen direction and end (default: Y/Q's)."""
        d, e = self._yq_choice if choice is None else choice
        xd = self._by_end(x if d is None else self.pick(x, d))
        out: npt.NDArray[Any] = np.take_along_axis(xd, e[None], axis=0)[0]
        return out

    @property
    def yq_flange(self) -> FloatArray:
        yq = self.env_all.YQ_flange
        nan = np.any(np.isnan(yq), axis=0) if self.g is not None else np.isnan(yq)
        nan = np.any(self._by_end(nan), axis=0)
        return np.where(nan, np.nan, self._assessed(yq))

    yq_flange_wheel = property(lambda self: self._assessed(self.env_all.YQ_flange_wheel))
    yq_flange_configuration = property(lambda self: self._assessed(self.env_all.YQ_flange_configuration))
    yq_flange_wind_sign = property(lambda self: self._assessed(self._eq_sign))

    @property
    def yq_flange_end(self) -> IntArray:
        """Index in ``ends`` of the end the flanging-wheel quotient comes from."""
        return self._yq_choice[1]

    @functools.cached_property
    def _sum_y(self) -> tuple[FloatArray, IntArray]:
        """(|sum Y| of axles 1 and 2, (2, n_c, *grid), the larger over the states, directions and
        ends; the index in ``ends`` of the end of the larger of the two axles' values)."""
        a = self.env_all.sum_Y_abs_kN  # (2, [n_dir,] n_end * n_c, *grid)
        if self.g is not None:
            a = a.max(axis=1)
        by_end = self._by_end(np.moveaxis(a, 0, 1))  # (n_end, n_c, 2, *grid)
        per_end = np.max(np.nan_to_num(by_end, nan=-np.inf), axis=2)  # the larger axle, per end
        return by_end.max(axis=0).swapaxes(0, 1), np.argmax(per_end, axis=0)

    @property
    def sum_y_abs(self) -> FloatArray:
        """|sum Y| of axles 1 and 2, (2, ...); the larger over the states, directions and ends."""
        return self._sum_y[0]

    @property
    def sum_y_end(self) -> IntArray:
        """Index in ``ends`` of the end the larger |sum Y| of the two axles comes from."""
        return self._sum_y[1]

    # the first admissible state beside the one shown (Table 4's columns: the reported direction
    # and the first end); ``several`` flags several states in any direction or at any end
    other_configuration = property(lambda self: self.report(self.env_all.other_configuration))
    other_y1 = property(lambda self: self.report(self.env_all.other_Y1_kN))
    other_yq_flange = property(lambda self: self.report(self.env_all.other_YQ_flange))

    @property
    def several(self) -> BoolArray:
        """Several admissible states in any wind direction or at any coupling end computed."""
        s = self._eq.position == equilibrium.SEVERAL
        if self.g is not None:
            s = np.any(s, axis=0)
        out: BoolArray = np.any(self._by_end(s), axis=0)
        return out

    @property
    def admissible(self) -> BoolArray:
        ok = self._eq.admissible if self.g is None else np.all(self._eq.admissible, axis=0)
        out: BoolArray = np.all(self._by_end(ok), axis=0)
        return out

    @functools.cached_property
    def message(self) -> StrArray:
        msg = wheel_forces.messages(self._eq)
        bad = ~self._eq.admissible
        if self.g is not None:
            first_bad = np.where(self.pick(bad), self.g, 1 - self.g)  # the reported one if it is bad
            names = np.array(["wind towards the exterior: ", "wind towards the interior: "])
            msg = _where_joined(bad[0] | bad[1], names[first_bad], self.pick(msg, first_bad), self.pick(msg))
            bad = bad[0] | bad[1]
        if self.n_end == 1:
            return msg
        msg_e, bad_e = self._by_end(msg), self._by_end(bad)
        out = msg_e[0]
        for k in range(self.n_end - 1, 0, -1):  # the first end that is not assessable names itself
            end_text = f"{coupling.END_TEXT[self.ends[k]]}: "
            out = _where_joined(bad_e[k] & ~bad_e[0], end_text, msg_e[k], out)
        return _where_joined(bad_e[0] & (self.n_end > 1), f"{coupling.END_TEXT[self.ends[0]]}: ", out, out)


def _where_joined(where: BoolArray, prefix: str | StrArray, text: StrArray, other: StrArray) -> StrArray:
    """The strings of np.where(where, np.char.add(prefix, text), other), joined only where
    ``where`` holds (usually nowhere: then ``other`` itself)."""
    where = np.asarray(where)
    if not np.any(where):
        return other
    shape = np.broadcast_shapes(where.shape, np.shape(prefix), np.shape(text), np.shape(other))
    empty = np.char.add(np.asarray(prefix).ravel()[:0], np.asarray(text).ravel()[:0])
    out: StrArray = np.array(np.broadcast_to(other, shape), dtype=np.result_type(empty.dtype, np.asarray(other).dtype))
    at = np.broadcast_to(where, shape)
    out[at] = np.char.add(np.broadcast_to(prefix, shape)[at], np.broadcast_to(text, shape)[at])
    return out


def _solve_grid(case: Case, d: Derived, couplings: Sequence[CouplingCase], speed_kmh: FloatLike, at: Curve,
                couplings_at: coupling.CouplingLoads, twist_dq_kN: float | FloatArray | None = None) -> _Solution:
    """Every coupling case at every speed on the curve ``at`` (``_solved``), as a ``_Solution``."""
    return _Solution(*_solved(case, d, couplings, speed_kmh, at, couplings_at, twist_dq_kN))


def _solve_grid_twists(case: Case, d: Derived, couplings: Sequence[CouplingCase], speed_kmh: FloatLike, at: Curve,
                       couplings_at: coupling.CouplingLoads, twist_dq_kN: Sequence[float]) -> list[_Solution]:
    """``_solve_grid`` on twisted track at each unloading of ``twist_dq_kN`` (0: the uniform
    curve, bit for bit), the unloadings on an axis of their own of one solve (its fixed cost
    paid once), split into one solution per unloading."""
    dq = np.asarray(twist_dq_kN, dtype=float)[None, :]  # every coupling case alike
    f_cn, f_v_shown, f_v_eq, q_e, q_i, eq, n_dir, ends, q_axle2 = _solved(case, d, couplings, speed_kmh, at,
                                                                           couplings_at, dq)
    axis = -eq.P1_kN.ndim + (2 if n_dir > 1 else 1)  # the unloadings' axis, after the coupling axis
    out = []
    for j in range(dq.shape[1]):
        take = layouts.Taken(axis, j)
        assert q_axle2 is not None
        out.append(_Solution(f_cn, take(f_v_shown), take(f_v_eq), take(q_e), take(q_i), take.equilibrium(eq), n_dir,
                             ends, q_axle2=(take(q_axle2[0]), take(q_axle2[1]))))
    return out


def _solved(case: Case, d: Derived, couplings: Sequence[CouplingCase], speed_kmh: FloatLike, at: Curve,
            couplings_at: coupling.CouplingLoads, twist_dq_kN: float | FloatArray | None = None
            ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, equilibrium.Equilibrium, int,
                       tuple[str, ...], tuple[FloatArray, FloatArray] | None]:
    """Every coupling case at every speed on the curve ``at`` (one radius or an array of radii),
    in every wind direction the case's track.wind_direction asks for (one, or two for 'worst':
    a leading axis) and at every coupling end method.coupling_model asks for (stacked on the
    coupling axis). ``couplings_at``: the coupling forces of ``couplings`` on that curve.
    ``twist_dq_kN``: the twisted track's wheel unloading dQ_t (docs/method.md "Twisted track"):
    a float, or an array (n_couplings, *extra) of unloadings per coupling case (the solution's
    arrays then have the axes ``extra`` between the coupling axis and the speeds'); None: the
    uniform curve. Returns the arguments of ``_Solution``."""
    t, w = case.track, case.wagon
    f_cn = forces.uncompensated_centrifugal_kN(speed_kmh, at.radius_m, mm_to_m(at.cant_mm), t.half_gauge_m,
                                               d.suspended_mass_t, w.flexibility)  # eq. (23)
    signs = wind.signs(case, f_cn)  # (n_directions, *shape of f_cn)
    n_dir = signs.shape[0]
    dq_t = None if twist_dq_kN is None else np.asarray(twist_dq_kN, dtype=float)
    per_case = dq_t is not None and dq_t.ndim > 0
    extra = dq_t.shape[1:] if dq_t is not None and per_case else ()
    # (n_couplings, *radius shape) against the speeds: eq. (19) / (CG10), and (CG11)
    shape = (len(couplings),) + (1,) * (len(extra) + np.ndim(f_cn) - couplings_at.radius_m.ndim) \
        + couplings_at.radius_m.shape
    end_loads = couplings_at.end_loads()
    ends = tuple(e for e, _, _ in end_loads)
    # the ends stacked on the coupling axis (end-major); with an unloading per coupling case on
    # an axis of their own, (n_ends, n_couplings, ...), so that the creep forces (which do not
    # depend on the end) are computed once for all ends (``layouts.EndMajor`` stacks them after)
    join = np.stack if per_case else np.concatenate
    m_tlc = join([np.broadcast_to(m, couplings_at.moment_one_end_kNm.shape).reshape(shape) for _, m, _ in end_loads])
    f_c = None
    if any(fc is not None for _, _, fc in end_loads):
        f_c = join([np.zeros(shape) if fc is None else fc.reshape(shape) for _, _, fc in end_loads])
    if n_dir > 1:  # a leading axis of wind directions: (n_dir, 1, *shape) against (n_couplings, *shape)
        lead = (1,) * (np.ndim(m_tlc) - np.ndim(f_cn))
        f_cn_d, signs = f_cn.reshape((1,) + lead + f_cn.shape), signs.reshape((n_dir,) + lead + f_cn.shape)
    else:
        f_cn_d, signs = f_cn, signs[0]
    f_v_shown, f_v_eq, dq, q_e, q_i = loads(case, d, f_cn_d, signs)
    if dq_t is not None:  # (T3), (T4): the twist's unloading on top of dQ, per axle
        if per_case:  # one per coupling case (and ``extra``): against the speeds
            dq_t = dq_t.reshape(dq_t.shape + (1,) * np.ndim(f_cn))
        ax1, ax2 = twist.axle_loads(q_e, q_i, dq, dq_t, d.wheel_load_kN, t.half_gauge_m)
        eq = equilibrium.solve(model(case, d, at), f_cn_d + f_v_eq, m_tlc, ax1[0], ax1[1], ax1[2], f_c, axle2=ax2)
        q: list[FloatArray] = [f_v_shown, f_v_eq, ax1[0], ax1[1], ax2[0], ax2[1]]
        if per_case:
            stack = layouts.EndMajor(len(shape) - 1, len(ends))
            eq, q = stack.equilibrium(eq), [stack(x) for x in q]
        return f_cn, q[0], q[1], q[2], q[3], eq, n_dir, ends, (q[4], q[5])
    eta = creep.load_offset_m(dq, d.wheel_load_kN, t.half_gauge_m)  # eq. (7)
    eq = equilibrium.solve(model(case, d, at), f_cn_d + f_v_eq, m_tlc, q_e, q_i, eta, f_c)
    return f_cn, f_v_shown, f_v_eq, q_e, q_i, eq, n_dir, ends, None


def twisted_flange_yq(r: SweepResult, dq_t_kN: FloatLike, speed_index: npt.ArrayLike | None = None
                      ) -> tuple[FloatArray, BoolArray]:
    """(flanging-wheel Y/Q, admissible), each (n_cases, *extra, n_speeds), of the coupling cases
    of ``r`` (one load state) at its speeds (or those of ``speed_index``) on twisted track with
    the unloadings ``dq_t_kN``, (n_cases, *extra): one solve for every case and unloading
    (``twist_limit.limiting_twists``). A point's numbers do not depend on the others solved."""
    case, d = r.case, r.derived
    index = [c.number - 1 for c in r.cases]
    v = r.speed_kmh if speed_index is None else r.speed_kmh[np.asarray(speed_index, dtype=int)]
    dq_t = np.asarray(dq_t_kN, dtype=float)
    sol = _solve_grid(case, d, [case.couplings[i] for i in index], v, _curve_of(case, d),
                      _enabled_loads(d.coupling, index), dq_t)
    shape = dq_t.shape + v.shape
    return np.broadcast_to(sol.yq_flange, shape), np.broadcast_to(sol.admissible, shape)


def _rows(x: npt.ArrayLike, shape: tuple[int, ...]) -> npt.NDArray[Any]:
    """A new array of ``shape`` holding ``x`` (broadcast)."""
    x = np.asarray(x)
    out = np.empty(shape, dtype=x.dtype)
    out[...] = x
    return out


def sweep(case: Case, speeds: FloatLike | None = None) -> SweepResult:
    """Y1 and Y/Q of every enabled coupling case over the case's speed grid (or ``speeds``, an
    array of speeds in km/h), for the empty wagon and, where the case gives a payload, the
    loaded one (``SweepResult.loaded``).

    Raises ``CaseError`` (one line per bad field) for an invalid case. The case is validated
    and its values derived once."""
    d = check_and_derive(case)
    v = speeds_kmh(case, d.vmax_kmh) if speeds is None else np.asarray(speeds, dtype=float).ravel()
    result = _table_and_verdict_grid(case, d, v)
    if LOADED in load_states(case):
        loaded = _table_and_verdict_grid(case, replace(derive(case, LOADED), coupling=d.coupling), v)
        result = replace(result, loaded=loaded)
    return result


def _table_and_verdict_grid(case: Case, d: Derived, v: FloatArray) -> SweepResult:
    """The table's speeds ``v`` and the verdict's speeds in one solve: the table's rows are
    taken from it (a point's numbers do not depend on the points solved with it)."""
    grid = verdict_speeds(v, d.vmax_kmh)
    both = np.union1d(grid, v)
    full = _sweep_state(case, d, both)
    table = _rows_at(full, np.searchsorted(both, v))
    # the table's speeds above V_max are not the verdict's; else the verdict's speeds are all
    return replace(table, verdict_grid=full if both.size == grid.size else _rows_at(full, np.searchsorted(both, grid)))


def _speed_fields(c: CaseResult) -> list[str]:
    """The names of the fields of ``c`` that are arrays over its speeds."""
    n = c.speed_kmh.shape
    return [f.name for f in fields(CaseResult) if isinstance(x := getattr(c, f.name), np.ndarray) and x.shape == n]


def _rows_at(r: SweepResult, index: npt.ArrayLike) -> SweepResult:
    """``r`` at the speeds ``r.speed_kmh[index]``."""
    index = np.asarray(index, dtype=int)
    names = _speed_fields(r.cases[0]) if r.cases else []
    cases = []
    for c in r.cases:
        changes: dict[str, Any] = {name: getattr(c, name)[index] for name in names}
        cases.append(replace(c, **changes))
    return SweepResult(r.case, r.derived, r.speed_kmh[index], cases)


def _sweep_state(case: Case, d: Derived, v: FloatArray) -> SweepResult:
    """The sweep of one load state (``d``: its derived values, with the coupling loads)."""
    enabled = [(i, c) for i, c in enumerate(case.couplings, 1) if c.enabled]
    results: list[CaseResult] = []
    if enabled and v.size:
        at_r = _enabled_loads(d.coupling, [i - 1 for i, _ in enabled])
        couplings = [c for _, c in enabled]
        if case.twist.enabled:  # the uniform curve and the twisted track in one solve
            sol, sol_twist = _solve_grid_twists(case, d, couplings, v, _curve_of(case, d), at_r,
                                                (0.0, twist.unloading_kN(case)))
        else:
            sol, sol_twist = _solve_grid(case, d, couplings, v, _curve_of(case, d), at_r), None
        eq, wh = sol.eq, sol.wheels
        shape = (len(enabled), v.size)
        per_case = (len(enabled), 1)
        # every output once at (cases x speeds), in a new array: a case's arrays are its rows
        full = {name: _rows(x, shape) for name, x in (
            ("speed_kmh", v), ("F_cn_kN", sol.f_cn), ("F_v_kN", sol.f_v_shown), ("Q_e_kN", sol.q_e),
            ("Q_i_kN", sol.q_i), ("Y1_kN", eq.Y1_kN), ("Y_over_Q", sol.yq),
            ("position", equilibrium.POSITION_NAMES[eq.position]),
            ("polar_distance_m", eq.polar_distance_m), ("P1_kN", eq.P1_kN), ("P2_kN", eq.P2_kN),
            ("T_y1_kN", eq.axle1.t_y_kN), ("T_y2_kN", eq.axle2.t_y_kN),
            ("wind", wind.sign_names(np.broadcast_to(sol.wind_sign, shape))),
            ("configuration", equilibrium.POSITION_NAMES[eq.configuration]),
            ("contact_1", equilibrium.CONTACT_NAMES[eq.contact1 + 1]),
            ("contact_2", equilibrium.CONTACT_NAMES[eq.contact2 + 1]),
            ("y_c1_mm", eq.y_c1_mm), ("y_c2_mm", eq.y_c2_mm),
            ("Y_e1_kN", wh.Y_kN[0]), ("Y_i1_kN", wh.Y_kN[1]), ("Y_e2_kN", wh.Y_kN[2]), ("Y_i2_kN", wh.Y_kN[3]),
            ("SumY2_kN", wh.sum_Y_kN[1]),
            ("YQ_e1", wh.YQ[0]), ("YQ_i1", wh.YQ[1]), ("YQ_e2", wh.YQ[2]), ("YQ_i2", wh.YQ[3]),
            ("YQ_flange", sol.yq_flange),
            ("YQ_flange_wheel", wheel_forces.WHEEL_NAMES[sol.yq_flange_wheel]),
            ("YQ_flange_wind", wind.sign_names(np.broadcast_to(sol.yq_flange_wind_sign, shape))),
            ("YQ_flange_state", equilibrium.POSITION_NAMES[sol.yq_flange_configuration]),
            ("YQ_flange_end", np.array(sol.ends)[sol.yq_flange_end]),
            ("SumY1_abs_kN", sol.sum_y_abs[0]), ("SumY2_abs_kN", sol.sum_y_abs[1]),
            ("SumY_end", np.array(sol.ends)[sol.sum_y_end]),
            ("admissible", sol.admissible), ("message", sol.message),
        )}
        nadal, yq_limit, prudhomme_kN = limit_values(case, d)
        full["margin_nadal"] = nadal - full["YQ_flange"]
        full["margin_yq_limit"] = yq_limit - full["YQ_flange"]
        full["margin_prudhomme_kN"] = prudhomme_kN - np.maximum(full["SumY1_abs_kN"], full["SumY2_abs_kN"])
        _refuse_non_finite(case, full, [n for n, _ in enabled])
        # after the check: NaN where there is no other admissible state
        other = sol.other_configuration
        full["other_state"] = _rows(np.where(other == equilibrium.NONE, "",
                                             equilibrium.POSITION_NAMES[other]), shape)
        full["several_states"] = _rows(sol.several, shape)
        full["Y1_other_kN"] = _rows(sol.other_y1, shape)
        full["YQ_flange_other"] = _rows(sol.other_yq_flange, shape)
        full.update(_twisted(case, d, sol_twist, v, shape, [n for n, _ in enabled]))
        # after the check: BG is NaN (no lever) where the geometry gives no buffer force
        full.update((key, _rows(at_r.quantity(key).reshape(per_case), shape)) for key in coupling.QUANTITY_FIELDS)
        for k, (number, c) in enumerate(enabled):
            results.append(CaseResult(number=number, label=c.label, coupling=c, load_state=d.load_state,
                                      **{name: x[k] for name, x in full.items()}))
    return SweepResult(case, d, v, results)


def _twisted(case: Case, d: Derived, sol: _Solution | None, v: FloatArray, shape: tuple[int, ...],
             numbers: list[int]) -> dict[str, npt.NDArray[Any]]:
    """The twisted track's arrays of one load state (docs/method.md, "Twisted track"): ``sol``,
    the equilibrium with the twist's wheel loads where twist.enabled, else NaN."""
    names = ("Q_e1_twist_kN", "dQ_Q0_twist", "YQ_flange_twist", "margin_yq_twist", "margin_unloading_twist")
    if sol is None:
        out = {name: np.full(shape, np.nan) for name in names}
        out["twist_admissible"] = np.zeros(shape, bool)
        out["YQ_flange_twist_wheel"] = out["YQ_flange_twist_end"] = np.full(shape, "")
        return out
    q0 = d.wheel_load_kN
    q_e1 = np.asarray(sol._q_e)  # axle 1's exterior wheel in every wind direction computed (T3)
    if sol.n_dir > 1:  # the smaller load of the two wind directions
        q_e1 = np.min(np.broadcast_to(q_e1, (sol.n_dir,) + np.shape(q_e1)[1:]), axis=0)
    out = {"Q_e1_twist_kN": _rows(sol._first_end(q_e1), shape), "YQ_flange_twist": _rows(sol.yq_flange, shape)}
    out["dQ_Q0_twist"] = (q0 - out["Q_e1_twist_kN"]) / q0  # (T5)
    out["margin_yq_twist"] = twist.yq_limit(case, d) - out["YQ_flange_twist"]
    out["margin_unloading_twist"] = case.twist.unloading_limit - out["dQ_Q0_twist"]
    _refuse_non_finite(case, {"speed_kmh": _rows(v, shape), **out}, numbers)
    out["twist_admissible"] = _rows(sol.admissible, shape)
    out["YQ_flange_twist_wheel"] = _rows(wheel_forces.WHEEL_NAMES[sol.yq_flange_wheel], shape)
    out["YQ_flange_twist_end"] = _rows(np.array(sol.ends)[sol.yq_flange_end], shape)
    return out


#: the assessed speed grid (docs/method.md, "Verdict speeds"): every VERDICT_STEP_KMH from
#: standstill to V_max, V_max and the table's own speeds, then REFINE_POINTS speeds across the
#: two steps around each case's largest Y/Q and |sum Y| (a step of VERDICT_STEP_KMH / 10)
VERDICT_STEP_KMH = 0.25
REFINE_POINTS = 21


def verdict_speeds(table_kmh: FloatLike, vmax_kmh: float) -> FloatArray:
    """The verdict's speed grid: 0, VERDICT_STEP_KMH, ... up to V_max, V_max, and the table's
    speeds (so that no value the table shows is above the verdict's largest)."""
    step = VERDICT_STEP_KMH
    n = int(np.floor(vmax_kmh / step + 1e-9)) + 1
    table = np.asarray(table_kmh, dtype=float)
    return np.union1d(np.union1d(step * np.arange(n), [vmax_kmh]), table[(table >= 0.0) & (table <= vmax_kmh)])


def _assessment_sweep(r: SweepResult) -> SweepResult:
    """``r``'s load state on the verdict's speeds, with REFINE_POINTS speeds across the two
    grid steps around each case's largest flanging-wheel Y/Q and |sum Y| (a peak or a jump
    between two grid speeds is found to a tenth of the step)."""
    if not r.cases:
        return r
    coarse = r.verdict_grid
    if coarse is None:
        coarse = _sweep_state(r.case, r.derived, verdict_speeds(r.speed_kmh, r.derived.vmax_kmh))
    v = coarse.speed_kmh
    windows = []
    for c in coarse.cases:
        for x, ok in ((c.YQ_flange, c.admissible), (np.maximum(c.SumY1_abs_kN, c.SumY2_abs_kN), c.admissible),
                      (c.YQ_flange_twist, c.twist_admissible)):  # NaN without twist: no window
            xa = np.where(ok & np.isfinite(x), x, -np.inf)
            if not np.any(np.isfinite(xa)):
                continue
            k = int(np.argmax(xa))
            windows.append(np.linspace(v[max(k - 1, 0)], v[min(k + 1, v.size - 1)], REFINE_POINTS))
    extra = np.setdiff1d(np.concatenate(windows), v) if windows else np.empty(0)
    if not extra.size:
        return coarse
    return _merged(coarse, _sweep_state(r.case, r.derived, extra))


def _merged(a: SweepResult, b: SweepResult) -> SweepResult:
    """The sweeps ``a`` and ``b`` of the same case and load state at other speeds, as one sweep
    in the order of the speeds."""
    v = np.concatenate((a.speed_kmh, b.speed_kmh))
    order = np.argsort(v, kind="stable")
    n = v.size
    names = _speed_fields(a.cases[0]) if a.cases else []
    cases = []
    for ca, cb in zip(a.cases, b.cases, strict=True):
        changes: dict[str, Any] = {name: np.concatenate((getattr(ca, name), getattr(cb, name)))[order]
                                   for name in names}
        cases.append(replace(ca, **changes))
    assert all(c.speed_kmh.size == n for c in cases)
    return SweepResult(a.case, a.derived, v[order], cases)


def _enabled_loads(loads: coupling.CouplingLoads, index: npt.ArrayLike) -> coupling.CouplingLoads:
    """The coupling loads of the cases ``index`` (their first axis)."""
    index = np.asarray(index, dtype=int)
    return replace(loads, force_from=tuple(loads.force_from[i] for i in index), state=None,
                   **{f.name: getattr(loads, f.name)[index] for f in fields(loads)
                      if f.name not in ("force_from", "state", "model", "radius_m")})


def _refuse_non_finite(case: Case, arrays: Mapping[str, npt.NDArray[Any]], numbers: list[int]) -> None:
    """A valid case must give finite numbers everywhere; where it does not, that is an error
    naming the input that most likely caused it, never a result."""
    for name, x in arrays.items():
        if x.dtype.kind != "f" or np.all(np.isfinite(x)):
            continue
        k, i = np.argwhere(~np.isfinite(x))[0]
        where = f"gives a non-finite {name} at V = {float(arrays['speed_kmh'][k, i]):g} km/h in coupling case " \
                f"({numbers[k]}): outside what the method can compute"
        key = "track.radius_m" if case.contact.profile.is_builtin else "contact.profile.delta_r_mm"
        raise CaseError([Problem(key, case.get(key) if key == "track.radius_m" else case.contact.profile.name, where,
                                 CROSS_FIELD)])


@dataclass(frozen=True)
class GridResult:
    """Radius-and-speed study: arrays of shape (n_couplings, n_radii, n_speeds)."""

    radius_m: FloatArray
    speed_kmh: FloatArray
    vmax_kmh: FloatArray  # per radius
    #: (n_radii, n_speeds): speed <= V_max(R) and every case in an admissible contact state
    admissible: BoolArray
    labels: list[str]
    Y1_kN: FloatArray
    Y_over_Q: FloatArray
    position: IntArray  # codes: equilibrium.FREE / SECANT / ROPE / NONE / SEVERAL / ...
    YQ_flange: FloatArray  # the flanging wheel's quotient (see CaseResult)
    state_admissible: BoolArray  # (n_couplings, n_radii, n_speeds)
    configuration: IntArray  # codes: the contact state the numbers belong to
    #: the coupling forces per case and radius, (n_couplings, n_radii): C_T [mm], F [kN], the
    #: couple of one end M_TLC [kN m] and the lateral force F_c [kN] (coupling.loads.loads)
    C_T_mm: FloatArray
    F_buffer_kN: FloatArray
    M_TLC_kNm: FloatArray
    F_c_kN: FloatArray


def sweep_grid(case: Case, radii_m: FloatLike, speeds_kmh: FloatLike) -> GridResult:
    """Every enabled coupling case at every (radius, speed) pair. Cant and over-widening follow
    eq. (1) and Table 1 per radius unless the case fixes them; radii must lie in the range the
    case allows (Table 1's range, track.TABLE1_*_RADIUS_M, unless the case gives S)."""
    d = check_and_derive(case)
    radii = np.asarray(radii_m, dtype=float).reshape(-1, 1)
    v = np.asarray(speeds_kmh, dtype=float).reshape(1, -1)
    at = curve(case, radii)  # h, S, sigma, V_max and p_s per radius
    s_mm = np.broadcast_to(at.overwidening_mm, radii.shape)
    if np.any(~np.isfinite(s_mm)):
        bad = radii[~np.isfinite(s_mm)].ravel()[0]
        raise CaseError([Problem("track.radius_m", float(bad), track.TABLE1_RADIUS_PROBLEM, BEYOND_TABLE1)])
    enabled = [c for c in case.couplings if c.enabled]
    at_r = coupling.loads(case, radii, enabled)  # per radius: the geometry's forces follow R
    with np.errstate(invalid="ignore", divide="ignore"):  # unloaded wheels beyond V_max -> NONE
        sol = _solve_grid(case, d, enabled, v, at, at_r)
    eq = sol.eq
    shape = (len(enabled), radii.size, v.size)
    vmax = np.broadcast_to(at.vmax_kmh, radii.shape).ravel()
    # a coupling geometry without a result at a radius (solid buffers, heads off): not admissible
    state_ok = np.broadcast_to(sol.admissible, shape) & at_r.admissible.reshape(len(enabled), radii.size, 1)
    return GridResult(radii.ravel(), v.ravel(), vmax, (v <= vmax[:, None] + VMAX_MATCH_KMH) & np.all(state_ok, axis=0),
                      [c.label for c in enabled], np.broadcast_to(eq.Y1_kN, shape),
                      np.broadcast_to(sol.yq, shape), np.broadcast_to(eq.position, shape),
                      np.broadcast_to(sol.yq_flange, shape), state_ok, np.broadcast_to(eq.configuration, shape),
                      *(x.reshape(len(enabled), radii.size) for x in (
                          at_r.compression_mm, at_r.force_kN, at_r.moment_one_end_kNm, at_r.lateral_force_kN)))
