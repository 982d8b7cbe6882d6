"""The limiting twist (docs/method.md, "Twisted track", "The inverse answer"): per coupling case
the twist at which the flanging-wheel Y/Q on twisted track reaches its limit (a bracketing
search over the wheel unloading dQ_t, every coupling case at once, each step one solve of the
twisted track: ``sweeping.twisted_flange_yq``), and the twist at which the flanging wheel's
unloading dQ/Q0 reaches its limit (T5, linear in the twist)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from . import sweeping
from .twist import MIN_WHEEL_LOAD_SHARE, largest_unloading_kN, stiffness_kN_per_mille, unloading_kN, yq_limit

if TYPE_CHECKING:
    from .arrays import BoolArray, FloatArray, IntArray, StrArray
    from .sweeping import SweepResult

#: the search of ``limiting_twists`` stops at this width of the wheel unloading's bracket, kN
BISECTION_TOL_KN = 0.005


@dataclass(frozen=True)
class LimitingTwist:
    """The twist at which the twisted track reaches a limit, for one coupling case (the smaller
    over the load states): its flanging-wheel Y/Q (bisection) and its unloading dQ/Q0 (T5)."""

    yq_per_mille: float  # NaN: the Y/Q limit is not reached before the wheel lifts (see ``yq_reason``)
    yq_reason: str
    unloading_per_mille: float  # NaN: no twist unloads (k_t = 0)
    load_state: str

    @property
    def per_mille(self) -> float:
        """The smaller of the two (NaN where neither is reached)."""
        v = [x for x in (self.yq_per_mille, self.unloading_per_mille) if not math.isnan(x)]
        return min(v) if v else math.nan


def limiting_twists(result: SweepResult) -> dict[int, LimitingTwist]:
    """Per enabled coupling case the limiting twist over every load state (the smaller), from
    the load states' verdict speeds (``SweepResult.assessment_results``)."""
    case = result.case
    k_t = stiffness_kN_per_mille(case)
    out: dict[int, LimitingTwist] = {}
    for r in result.assessment_results:
        if not r.cases:
            continue
        d = r.derived
        numbers = [c.number for c in r.cases]
        dq_yq, reason = _yq_unloading(r, k_t)
        # (T5) the flanging wheel's unloading grows by (dQ_t' - dQ_t)/Q0 from the case's twist
        dq_case = unloading_kN(case)
        u_case = float(np.nanmax([np.max(c.dQ_Q0_twist) for c in r.cases]))
        dq_u = dq_case + (case.twist.unloading_limit - u_case) * d.wheel_load_kN
        for k, number in enumerate(numbers):
            g_yq = float(dq_yq[k]) / k_t if k_t > 0.0 and not math.isnan(dq_yq[k]) else math.nan
            text = str(reason[k])
            g_u = max(dq_u, 0.0) / k_t if k_t > 0.0 else math.nan
            new = LimitingTwist(g_yq, text, g_u, d.load_state)
            old = out.get(number)
            if old is None or _smaller(new.per_mille, old.per_mille):
                out[number] = new
    return out


def _yq_unloading(r: SweepResult, k_t: float, subset: bool = True) -> tuple[FloatArray, StrArray]:
    """(dQ_t, reason) per coupling case of the load state ``r``: the unloading at which the
    largest flanging-wheel Y/Q on twisted track over the verdict's speeds reaches its limit (NaN
    where it is not reached, with the reason). Searched on a few speeds first (``subset``,
    those of the largest Y/Q without twist and at the case's twist, where the largest is found
    in the cases tried), then checked over every speed: the largest over every speed is never
    below the subset's, so the subset's bracket is the search's where the full grid agrees at
    its lower end (and its answer, to BISECTION_TOL_KN or YQ_TOL); where it does not, the
    search goes on over every speed below that point. ``subset=False``: every step over every
    speed."""
    case, d = r.case, r.derived
    lim = yq_limit(case, d)
    most = max(largest_unloading_kN(case, d), 0.0)

    def excess(yq: FloatArray) -> FloatArray:
        """1/lim - 1/Y/Q: >= 0 where Y/Q reaches the limit; nearly linear in dQ_t (Y/Q ~ Y/(Q - dQ_t)
        with Y almost constant), which the search below converges on in a few steps."""
        with np.errstate(divide="ignore"):
            return 1.0 / lim - 1.0 / np.maximum(yq, 1e-12)

    def worst_yq(speeds: IntArray | None) -> Callable[[FloatArray], FloatArray]:
        """``excess`` of the largest flanging-wheel Y/Q on twisted track per coupling case at dQ_t,
        over the verdict's speeds ``speeds`` (None: all)."""
        def fn(dq_t: FloatArray) -> FloatArray:
            yq, ok = sweeping.twisted_flange_yq(r, dq_t, speeds)
            return excess(np.max(np.where(ok & np.isfinite(yq), yq, -np.inf), axis=-1))
        return fn

    n = len(r.cases)
    dq_case = unloading_kN(case)
    # the two ends the sweep has solved already: no twist (the uniform curve, bit for bit
    # the twisted track at dQ_t = 0) and the case's own twist
    f_0 = excess(np.array([_largest(c.YQ_flange, c.admissible) for c in r.cases]))
    f_case = excess(np.array([_largest(c.YQ_flange_twist, c.twist_admissible) for c in r.cases]))
    reason = np.full(n, "", dtype=object)
    dq_yq = np.full(n, np.nan)
    dq_yq[f_0 >= 0.0] = 0.0
    reason[f_0 >= 0.0] = "the limit is reached without twist"
    if k_t <= 0.0:
        reason[f_0 < 0.0] = "the twist unloads no wheel (twist stiffness 0)"
        return dq_yq, reason
    if not np.any(f_0 < 0.0):
        return dq_yq, reason
    # the largest known end below the limit over every speed
    lo_full = np.where(f_case < 0.0, dq_case, 0.0)
    f_lo_full = np.where(f_case < 0.0, f_case, f_0)
    full = worst_yq(None)
    fn = worst_yq(_peak_speeds(r)) if subset else full
    active = f_0 < 0.0
    # the bracket: [0, the case's twist] where the case's twist reaches the limit, else
    # [the case's twist, ``most``] (a wheel at 10 % of Q0) with the value at ``most`` unknown
    beyond = active & (f_case < 0.0)
    hi = np.where(beyond, most, dq_case)
    f_hi = np.where(beyond, np.nan, f_case)
    found, lo, hi, f_hi = _search(fn, lo_full, hi, f_lo_full, f_hi, active)
    not_reached = active & (f_hi < 0.0)
    go = active & ~not_reached
    if subset:
        # over every speed: the answer's lower end stays below the limit (collapsed on a root:
        # the root is within YQ_TOL), and the limit is not reached at ``most`` either
        at = np.where(not_reached, most, lo)
        f_at = full(np.where(active, at, 0.0))
        ok = np.where(go & (lo == hi), f_at <= YQ_TOL, f_at < 0.0)
        again = active & ~ok
        if np.any(again):  # the subset missed the largest Y/Q: search on [lo_full, at] over every speed
            found = np.where(again, _search(full, lo_full, at, f_lo_full, f_at, again)[0], found)
            not_reached &= ~again
            go |= again
    reason[not_reached] = (f"not reached before a wheel keeps {MIN_WHEEL_LOAD_SHARE:.0%} of "
                           f"Q0 (dQ_t = {most:.1f} kN)")
    dq_yq[go] = found[go]
    return dq_yq, reason


def _peak_speeds(r: SweepResult) -> IntArray:
    """Indices of the verdict's speeds where each coupling case's flanging-wheel Y/Q is largest
    without twist and at the case's twist, with their neighbours, and the first and last speed."""
    n = r.speed_kmh.size
    peaks = [0, n - 1]
    for c in r.cases:
        for yq, ok in ((c.YQ_flange, c.admissible), (c.YQ_flange_twist, c.twist_admissible)):
            v = np.where(np.asarray(ok, bool) & np.isfinite(yq), yq, -np.inf)
            k = int(np.argmax(v))
            peaks.extend((max(k - 1, 0), k, min(k + 1, n - 1)))
    return np.unique(peaks)


def _largest(values: FloatArray, admissible: BoolArray) -> float:
    """The largest of ``values`` over the admissible points (-inf: none)."""
    v = np.where(np.asarray(admissible, bool) & np.isfinite(values), values, -np.inf)
    return float(np.max(v)) if v.size else -math.inf


#: the search stops where 1/lim - 1/(Y/Q) is this close to 0 (Y/Q within about 1e-4 of 1.2)
YQ_TOL = 1e-4
#: at most this many steps of ``_search`` (it stops long before: BISECTION_TOL_KN)
MAX_STEPS = 60
#: the first step of ``_search`` cuts each bracket into this many equal parts
FIRST_PARTS = 16
#: each later step evaluates the false position of the bracket moved by these multiples of
#: BISECTION_TOL_KN to either side, and the bracket's middle
STEP_OFFSETS = (0.45, 1.8, 7.2, 28.8)


def _search(fn: Callable[[FloatArray], FloatArray], lo: FloatArray, hi: FloatArray, f_lo: FloatArray,
            f_hi: FloatArray, go: BoolArray) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """(x, lo, hi, f_hi) per element where ``go``: dQ_t = x in [lo, hi] where fn(dQ_t) crosses 0
    (f_lo < 0 <= f_hi; f_hi NaN: not known, the first step evaluates ``hi`` too), to
    BISECTION_TOL_KN, with the final bracket (lo = hi = x where the value at x is within YQ_TOL
    of 0) and the value at its upper end (< 0 where fn does not reach 0 up to ``hi``). A
    bracketing search like bisection, each step one solve of every coupling case at several
    points of its own bracket (a trailing axis of ``fn``'s argument), keeping the first part
    where fn crosses 0: the first step cuts the bracket into FIRST_PARTS, each later one
    evaluates points close to either side of the bracket's false position (STEP_OFFSETS;
    1/lim - 1/(Y/Q) is nearly linear in dQ_t, so the crossing is usually among them) and its
    middle (so the bracket at least halves). It stops where the bracket is narrower than
    BISECTION_TOL_KN or a value is within YQ_TOL of 0. The bracket always holds the crossing."""
    lo, hi, f_lo, f_hi = (np.array(x, dtype=float) for x in (lo, hi, f_lo, f_hi))
    active = np.array(go, dtype=bool)
    for step in range(MAX_STEPS):
        active &= ((hi - lo) > BISECTION_TOL_KN) | np.isnan(f_hi)  # an unknown upper end: evaluated
        if not np.any(active):
            break
        width = (hi - lo)[:, None]
        if step == 0:  # FIRST_PARTS equal parts, and the upper end (its value may be unknown)
            x = lo[:, None] + width * (np.arange(1, FIRST_PARTS + 1) / FIRST_PARTS)
        else:
            with np.errstate(divide="ignore", invalid="ignore"):
                guess = lo - f_lo * (hi - lo) / (f_hi - f_lo)  # false position
            guess = np.where(np.isfinite(guess), guess, 0.5 * (lo + hi))[:, None]
            offsets = BISECTION_TOL_KN * np.array(STEP_OFFSETS)
            x = np.concatenate((guess - offsets[::-1], guess + offsets, lo[:, None] + 0.5 * width), axis=1)
            x = np.sort(np.clip(x, lo[:, None], hi[:, None]), axis=1)
        f = fn(np.where(active[:, None], x, lo[:, None]))
        f_hi = np.where(active & np.isnan(f_hi), f[:, -1], f_hi)  # the first step's last point is ``hi``
        # the first point at or above 0 (``hi`` where none is), and the one before it
        xs = np.concatenate((lo[:, None], x, hi[:, None]), axis=1)
        fs = np.concatenate((f_lo[:, None], f, f_hi[:, None]), axis=1)
        up = np.argmax(np.concatenate((fs[:, :-1] >= 0.0, np.ones_like(lo, bool)[:, None]), axis=1), axis=1)
        x_lo, x_hi = np.take_along_axis(xs, (up - 1)[:, None], 1)[:, 0], np.take_along_axis(xs, up[:, None], 1)[:, 0]
        v_lo, v_hi = np.take_along_axis(fs, (up - 1)[:, None], 1)[:, 0], np.take_along_axis(fs, up[:, None], 1)[:, 0]
        lo, f_lo = np.where(active, x_lo, lo), np.where(active, v_lo, f_lo)
        hi, f_hi = np.where(active, x_hi, hi), np.where(active, v_hi, f_hi)
        # a crossing found to within YQ_TOL of the limit ends it (dY/Q per kN is about 0.02),
        # unless the bracket is narrow enough already (its false position is closer)
        for x_end, v_end in ((x_hi, v_hi), (x_lo, v_lo)):
            done = active & (np.abs(v_end) <= YQ_TOL) & (hi - lo > BISECTION_TOL_KN)
            lo, hi = np.where(done, x_end, lo), np.where(done, x_end, hi)
        active &= ~(f_hi < 0.0)  # not reached up to ``hi``
    with np.errstate(divide="ignore", invalid="ignore"):
        x = np.where(f_hi - f_lo != 0.0, lo - f_lo * (hi - lo) / (f_hi - f_lo), 0.5 * (lo + hi)).clip(lo, hi)
    return x, lo, hi, f_hi


def _smaller(a: float, b: float) -> bool:
    return not math.isnan(a) and (math.isnan(b) or a < b)
