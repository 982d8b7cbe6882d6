"""The verdict of a sweep (docs/method.md, "Limits and verdict") against the limits of
``limits`` (Nadal, the Y/Q limit, Prud'homme) and, where enabled, the twisted track's.

Per coupling case the largest flanging-wheel quotient (``CaseResult.YQ_flange``) and the
largest |sum Y| of either axle over the speeds with an admissible contact state, where they
occur, the margin to each limit and pass / fail. A case with a point that is not in exactly
one admissible contact state is 'not assessable' (a case that exceeds a limit at an
admissible point is 'fail' whatever its other points are).
"""

from __future__ import annotations

import io
import math
import re
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from . import twist, twist_limit
from .columns import QUANTITIES
from .derived import mass_notes
from .limits import limit_values, radius_note, within_radius_rule, yq_limit_rule
from .sweeping import VERDICT_STEP_KMH
from .wind import key_is_inert

if TYPE_CHECKING:
    from .arrays import BoolArray, FloatArray
    from .case import Case
    from .derived import Derived
    from .sweeping import CaseResult, SweepResult

#: the flanging wheel's quotient under its one name (columns): "Y/Q flange"
_YQ_FLANGE = QUANTITIES["YQ_flange"].symbol

PASS, FAIL, NOT_ASSESSABLE = "pass", "fail", "not assessable"
#: the checks of the twisted-track load case (docs/method.md, "Twisted track"), after the three
TWIST_YQ, TWIST_UNLOADING = "Y/Q twist", "dQ/Q0 twist"
TWIST_CHECKS = (TWIST_YQ, TWIST_UNLOADING)


@dataclass(frozen=True)
class Check:
    """One limit of one coupling case."""

    name: str  # 'Nadal', 'Y/Q limit', "Prud'homme"
    quantity: str  # what is compared: 'Y/Q flange' (the flanging wheel's quotient) or '|sum Y| [kN]'
    limit: float
    value: float  # the largest over the admissible speeds (NaN: none admissible)
    speed_kmh: float
    where: str  # wheel or axle, and the wind, coupling end, contact state and load state it belongs to
    passed: bool
    load_state: str = "empty"  # the load state of the value: 'empty' or 'loaded'
    end: str = ""  # the coupling end of the value (Y/Q): front_end / rear_end / both_ends
    state: str = ""  # the contact state of the value (Y/Q)

    @property
    def margin(self) -> float:
        """limit - value: the reserve (negative: exceeded)."""
        return self.limit - self.value

    @property
    def utilisation(self) -> float:
        return self.value / self.limit


@dataclass(frozen=True)
class CaseVerdict:
    number: int
    label: str
    checks: tuple[Check, ...]
    n_points: int  # speeds assessed (the verdict's speed grid, every load state)
    n_not_assessable: int
    first_not_assessable: tuple[float, str] | None  # (speed, message)
    verdict: str  # PASS / FAIL / NOT_ASSESSABLE
    n_several: int = 0  # speeds with several admissible states (the worse assessed)
    #: (state, from, to [km/h], load state) of the reported state over the verdict's speeds
    bands: tuple[tuple[str, float, float, str], ...] = ()
    #: the twist at which the twisted track reaches a limit (``twist_limit.LimitingTwist``; None: twist off)
    limiting_twist: Any = None

    @property
    def twist_governs(self) -> bool:
        """The twisted track governs: the check with the highest utilisation is a twisted-track one."""
        valid = [c for c in self.checks if not math.isnan(c.value)]
        return bool(valid) and max(valid, key=lambda c: c.utilisation).name in TWIST_CHECKS


@dataclass(frozen=True)
class TwistSummary:
    """What the twisted-track checks rest on (docs/method.md, "Twisted track")."""

    twist_per_mille: float
    twist_source: str
    stiffness_kN_per_mille: float
    stiffness_source: str
    unloading_kN: float  # dQ_t, the same for every load state
    unloading_ratio: tuple[float, ...]  # dQ_t / Q0 of each load state (the twist alone)
    yq_limit: float
    yq_limit_source: str
    unloading_limit: float


@dataclass(frozen=True)
class Verdict:
    case_name: str
    radius_m: float
    nadal: float
    yq_limit: float
    prudhomme_kN: float
    cases: tuple[CaseVerdict, ...]
    notes: tuple[str, ...] = ()  # what the verdict rests on that an engineer must know
    load_states: tuple[str, ...] = ("empty",)
    flange_angle_deg: float = 70.0
    flange_angle_source: str = "limits.flange_angle_deg"
    #: the twisted-track load case where twist.enabled (``TwistSummary``), else None
    twist: TwistSummary | None = None

    @property
    def within_radius_rule(self) -> bool:
        """The curve is in EN 14363's range of the Y/Q limit (``limits.within_radius_rule``)."""
        return within_radius_rule(self.radius_m)

    @property
    def yq_limit_rule(self) -> str:
        """The Y/Q limit's radius rule as its limits line says it (``limits.yq_limit_rule``)."""
        return yq_limit_rule(self.radius_m)

    @property
    def twist_governs(self) -> bool:
        """The twisted track governs the verdict: the highest utilisation (value / limit) of any
        check of any coupling case is a twisted-track one."""
        valid = [k for c in self.cases for k in c.checks if not math.isnan(k.value)]
        return bool(valid) and max(valid, key=lambda k: k.utilisation).name in TWIST_CHECKS

    @property
    def twist_exceeded(self) -> tuple[int, ...]:
        """The coupling cases that exceed a twisted-track limit."""
        return tuple(c.number for c in self.cases if any(not k.passed and not math.isnan(k.value)
                                                          and k.name in TWIST_CHECKS for k in c.checks))

    @property
    def verdict(self) -> str:
        verdicts = {c.verdict for c in self.cases}
        if FAIL in verdicts:
            return FAIL
        if NOT_ASSESSABLE in verdicts or not self.cases:
            return NOT_ASSESSABLE
        return PASS

    @property
    def exit_code(self) -> int:
        """0 all pass, 1 a limit exceeded or not assessable (ykq-engine check)."""
        return 0 if self.verdict == PASS else 1

    @property
    def note_titles(self) -> tuple[str, ...]:
        """Each note up to its first ': ' or '; ' (a line of the GUI; the note itself is the tooltip)."""
        return tuple(re.split(r": |; ", n, maxsplit=1)[0] for n in self.notes)


def _largest(values: FloatArray, admissible: BoolArray, speeds: FloatArray, where: object) -> tuple[float, float, int]:
    """(value, speed, index) of the largest value over the admissible points."""
    v = np.where(admissible & np.isfinite(values), values, -np.inf)
    if not np.any(np.isfinite(v)):
        return math.nan, math.nan, -1
    k = int(np.argmax(v))
    return float(values[k]), float(speeds[k]), k


_END_WORDS = {"front_end": "front end angled", "rear_end": "rear end angled", "both_ends": "both ends"}


def _bands(cr: CaseResult) -> tuple[tuple[str, float, float, str], ...]:
    """Runs of equal position over the speeds: (position, first speed, last speed, load)."""
    pos, v = np.asarray(cr.position), np.asarray(cr.speed_kmh)
    if not pos.size:
        return ()
    cut = np.flatnonzero(pos[1:] != pos[:-1]) + 1
    starts, stops = np.r_[0, cut], np.r_[cut, pos.size] - 1
    return tuple((str(pos[a]), float(v[a]), float(v[b]), cr.load_state) for a, b in zip(starts, stops, strict=True))


def assess_case(cr: CaseResult, nadal: float, yq_limit: float, prudhomme_kN: float, worst: bool,
                ends: bool = False, twist_limits: tuple[float, float, str] | None = None) -> CaseVerdict:
    """The verdict of one coupling case over the speeds of ``cr`` (one load state);
    ``twist_limits``: (Y/Q limit, dQ/Q0 limit, where) of the twisted track, None: twist off."""
    ok = np.asarray(cr.admissible, dtype=bool)
    yq, v_yq, k = _largest(cr.YQ_flange, ok, cr.speed_kmh, None)
    w_yq, end, state = "no admissible point", "", ""
    if k >= 0:
        end, state = str(cr.YQ_flange_end[k]), str(cr.YQ_flange_state[k])
        parts = [f"{cr.YQ_flange_wheel[k]} wheel"]
        if worst:
            parts.append(f"wind towards the {cr.YQ_flange_wind[k]}")
        if ends and (cr.M_TLC_kNm[k] != 0.0 or cr.F_c_kN[k] != 0.0):  # no coupling force: every end alike
            parts.append(_END_WORDS.get(end, end))
        parts.append(state)
        w_yq = ", ".join(parts)
    axle2 = cr.SumY2_abs_kN > cr.SumY1_abs_kN
    sum_abs = np.where(axle2, cr.SumY2_abs_kN, cr.SumY1_abs_kN)
    s, v_s, ks = _largest(sum_abs, ok, cr.speed_kmh, None)
    w_s = "no admissible point"
    if ks >= 0:
        w_s = "axle 2" if axle2[ks] else "axle 1"
        if ends and (cr.M_TLC_kNm[ks] != 0.0 or cr.F_c_kN[ks] != 0.0):
            w_s += ", " + _END_WORDS.get(str(cr.SumY_end[ks]), str(cr.SumY_end[ks]))
    have = not math.isnan(yq)
    load = cr.load_state
    checks: tuple[Check, ...] = (
        Check("Nadal", _YQ_FLANGE, nadal, yq, v_yq, w_yq, have and yq <= nadal, load, end, state),
        Check("Y/Q limit", _YQ_FLANGE, yq_limit, yq, v_yq, w_yq, have and yq <= yq_limit, load, end, state),
        Check("Prud'homme", "|sum Y| [kN]", prudhomme_kN, s, v_s, w_s, have and s <= prudhomme_kN, load),
    )
    if twist_limits is not None:  # the twisted track (docs/method.md (T5))
        yq_t_lim, u_lim, where = twist_limits
        ok_t = np.asarray(cr.twist_admissible, dtype=bool)
        yq_t, v_t, kt = _largest(cr.YQ_flange_twist, ok_t, cr.speed_kmh, None)
        w_t = f"twisted track ({where})"
        if kt >= 0:
            end_t = str(cr.YQ_flange_twist_end[kt])
            w_t = f"{cr.YQ_flange_twist_wheel[kt]} wheel, " + (
                f"{_END_WORDS.get(end_t, end_t)}, " if ends and (cr.M_TLC_kNm[kt] != 0.0 or cr.F_c_kN[kt] != 0.0)
                else "") + w_t
        u, v_u, _ = _largest(cr.dQ_Q0_twist, np.ones_like(ok_t), cr.speed_kmh, None)
        have_t = not math.isnan(yq_t)
        checks += (
            Check(TWIST_YQ, "twisted-track Y/Q", yq_t_lim, yq_t, v_t, w_t, have_t and yq_t <= yq_t_lim, load),
            Check(TWIST_UNLOADING, "unloading dQ/Q0", u_lim, u, v_u, f"axle 1 exterior wheel, twisted track ({where})",
                  u <= u_lim, load),
        )
        bad_t = np.nonzero(~ok_t)[0]
        if bad_t.size and not (ok.size and np.any(~ok)):
            first_t = (float(cr.speed_kmh[bad_t[0]]), "twisted track: no admissible contact state")
        else:
            first_t = None
    else:
        bad_t, first_t = np.empty(0, int), None
    bad = np.nonzero(~ok)[0]
    first = (float(cr.speed_kmh[bad[0]]), str(cr.message[bad[0]])) if bad.size else first_t
    bad = np.union1d(bad, bad_t)
    if have and not all(c.passed for c in checks if not math.isnan(c.value)):
        verdict = FAIL
    elif bad.size or not have or any(math.isnan(c.value) for c in checks):
        verdict = NOT_ASSESSABLE
    else:
        verdict = PASS
    n_several = int(np.count_nonzero(np.asarray(cr.several_states) & ok))
    return CaseVerdict(cr.number, cr.label, checks, int(ok.size), int(bad.size), first, verdict,
                       n_several, _bands(cr))


def _worse(a: Check, b: Check) -> Check:
    """The check with the smaller margin (the limits of the load states can differ: Prud'homme's
    follows Q0); a NaN value loses."""
    if math.isnan(b.value) or (not math.isnan(a.value) and a.margin <= b.margin):
        return a
    return b


def combine(verdicts: list[CaseVerdict]) -> CaseVerdict:
    """One coupling case's verdict over its load states: each check the worse, the worse verdict."""
    first = verdicts[0]
    if len(verdicts) == 1:
        return first
    checks = tuple(_worse_all([v.checks[k] for v in verdicts]) for k in range(len(first.checks)))
    order = {FAIL: 2, NOT_ASSESSABLE: 1, PASS: 0}
    verdict = max((v.verdict for v in verdicts), key=order.__getitem__)
    bad = [v.first_not_assessable for v in verdicts if v.first_not_assessable is not None]
    return CaseVerdict(first.number, first.label, checks, sum(v.n_points for v in verdicts),
                       sum(v.n_not_assessable for v in verdicts), bad[0] if bad else None, verdict,
                       sum(v.n_several for v in verdicts), tuple(b for v in verdicts for b in v.bands))


def _worse_all(checks: list[Check]) -> Check:
    out = checks[0]
    for c in checks[1:]:
        out = _worse(out, c)
    return out


def coupling_notes(case: Case) -> list[str]:
    """What the coupling model leaves out: one end only, or the train force's lateral part."""
    model = case.method.coupling_model
    enabled = [c for c in case.couplings if c.enabled]
    has_couple = any(c.force_kN != 0.0 or c.force_from == "geometry" for c in enabled)
    out = []
    if model == "front_end" and has_couple:
        out.append("only the front end angled is assessed (curve entry, the paper's sign): its couple turns the nose "
                   "inwards and relieves the leading flange; the rear end (curve exit) presses it on: coupling "
                   "model 'worst' assesses both")
    elif model == "rear_end" and has_couple:
        out.append("only the rear end angled is assessed (curve exit): coupling model 'worst' assesses both ends")
    elif model == "both_ends" and has_couple:
        out.append("only a uniform curve is assessed (both ends angled, their couples cancel): the entry and the exit "
                   "of the curve (one end angled) are not; coupling model 'worst' assesses them")
    if model in ("front_end", "rear_end", "worst") and any(c.train_force_kN != 0.0 for c in enabled):
        out.append("with one end angled the train force enters through the buffer force only; its lateral part at "
                   "the angled end is not applied (with both ends it is: -2 Z sin(theta))")
    return out


def assess(result: SweepResult) -> Verdict:
    """The verdict of a sweep (``ykq_engine.sweep(case)``) against the case's limits: every
    load state, every coupling end and wind direction the case computes, every admissible
    contact state, over the verdict's own speed grid (``result.assessment_results``: from
    standstill to V_max in steps of VERDICT_STEP_KMH, refined around the maxima), so that the
    verdict does not depend on the table's speed step."""
    case, d = result.case, result.derived
    nadal, yq_limit, _ = limit_values(case, d)
    worst = case.track.wind_direction == "worst" and not key_is_inert(case.method)
    ends = case.method.coupling_model == "worst"
    per_state = []
    summary, twist_limits = None, None
    if case.twist.enabled:
        g, dq_t = twist.twist_per_mille(case), twist.unloading_kN(case)
        summary = TwistSummary(g, twist.twist_source(case), twist.stiffness_kN_per_mille(case),
                               twist.stiffness_source(case), dq_t,
                               tuple(dq_t / r.derived.wheel_load_kN for r in result.assessment_results),
                               twist.yq_limit(case, d), twist.yq_limit_source(case), case.twist.unloading_limit)
        twist_limits = (summary.yq_limit, summary.unloading_limit,
                        f"twist {g:.2f} \u2030, dQ_t = {dq_t:.2f} kN")
    for r in result.assessment_results:
        _, _, prud = limit_values(case, r.derived)
        per_state.append({cr.number: assess_case(cr, nadal, yq_limit, prud, worst, ends, twist_limits)
                          for cr in r.cases})
    numbers = [cr.number for cr in result.cases]
    cases = tuple(combine([s[n] for s in per_state]) for n in numbers)
    if summary is not None:  # the inverse answer: the twist at which a limit is reached
        limiting = twist_limit.limiting_twists(result)
        cases = tuple(replace(c, limiting_twist=limiting.get(c.number)) for c in cases)
    notes = [n for n in (radius_note(case),) if n]
    notes.extend(coupling_notes(case))
    notes.extend(mass_notes(case))
    if any(c.n_several for c in cases):
        notes.append("several admissible contact states at some speeds: the worse of them is assessed (a "
                     "hysteresis of the model: which state the wagon is in depends on how the speed was reached)")
    prud_empty = limit_values(case, d)[2]
    return Verdict(case.name, case.track.radius_m, nadal, yq_limit, prud_empty, cases, tuple(notes),
                   tuple(r.derived.load_state for r in result.assessment_results),
                   d.flange_angle_deg, d.flange_angle_source, summary)


def verdict_text(v: Verdict, case: Case | None = None, derived: Derived | None = None) -> str:
    """The verdict as text (``ykq-engine check``); the flange angle in use and where it comes
    from are the verdict's own (``derived`` is accepted for callers that pass it)."""
    out = io.StringIO()
    out.write(f"{v.case_name}\n")
    if case is not None:
        lim = case.limits
        out.write(f"R = {case.track.radius_m:g} m, method {case.method.variant}, wind {case.track.wind_direction}"
                  + (" (no effect: switches A2 and A5)" if _inert(case) else "")
                  + f", coupling end {case.method.coupling_model}, load states {' and '.join(v.load_states)}\n")
        out.write(f"limits: Nadal {v.nadal:.3f} (flange angle {v.flange_angle_deg:.2f} deg: {v.flange_angle_source}; "
                  f"flange friction {lim.flange_friction:g}); Y/Q {v.yq_limit:g}")
        out.write(f"; Prud'homme |sum Y| <= {lim.prudhomme_alpha:g} (10 + 2 Q0/3) = {v.prudhomme_kN:.2f} kN"
                  + (" (empty)" if len(v.load_states) > 1 else "") + "\n")
        out.write(f"speeds assessed: 0 to V_max every {VERDICT_STEP_KMH:g} km/h, the table's speeds, refined "
                  "around each maximum (the table's step does not change the verdict)\n")
    t = v.twist
    if t is not None:
        ratios = ", ".join(f"{x:.3f} ({s})" for x, s in zip(t.unloading_ratio, v.load_states, strict=True))
        out.write(f"twisted track: twist {t.twist_per_mille:.3f} \u2030 ({t.twist_source}); twist stiffness "
                  f"{t.stiffness_kN_per_mille:.3f} kN/\u2030 ({t.stiffness_source}); dQ_t = {t.unloading_kN:.3f} kN "
                  f"on axle 1 exterior and axle 2 interior, dQ_t/Q0 = {ratios}\n")
        out.write(f"twisted-track limits: Y/Q {t.yq_limit:.3f} ({t.yq_limit_source}); flanging-wheel dQ/Q0 "
                  f"{t.unloading_limit:g} (twist.unloading_limit; UIC 530-2 / EN 14363: 0.6)\n")
    out.write("Y/Q: the flanging wheel's lateral force over its load, positive when it presses the "
              "flange against its rail; margin = limit - value\n")
    for note in v.notes:
        out.write(f"note: {note}\n")
    for c in v.cases:
        out.write(f"\n({c.number}) {c.label}: {c.verdict.upper()}\n")
        for k in c.checks:
            if math.isnan(k.value):
                out.write(f"    {k.name:<11} limit {k.limit:8.3f}: no admissible point\n")
                continue
            unit = " kN" if "kN" in k.quantity else ""
            load = f", {k.load_state} wagon" if len(v.load_states) > 1 else ""
            out.write(f"    {k.name:<11} {k.quantity:<19} {k.value:8.3f}{unit} at {k.speed_kmh:7.3f} km/h, "
                      f"{k.where}{load}; limit {k.limit:.3f}{unit}, margin {k.margin:+.3f}{unit}: "
                      f"{'pass' if k.passed else 'EXCEEDED'}\n")
        lt = c.limiting_twist
        if lt is not None:
            yq_text = f"{lt.yq_per_mille:.3f} \u2030" if not math.isnan(lt.yq_per_mille) else "not reached"
            if lt.yq_reason:
                yq_text += f" ({lt.yq_reason})"
            u_text = f"{lt.unloading_per_mille:.3f} \u2030" if not math.isnan(lt.unloading_per_mille) else "not reached"
            out.write(f"    limiting twist: twisted Y/Q reaches its limit at {yq_text}, dQ/Q0 at {u_text} "
                      f"({lt.load_state} wagon)\n")
        if c.twist_governs and c.verdict != NOT_ASSESSABLE:
            out.write("    the twisted track governs\n")
        if c.n_several:
            out.write(f"    several admissible states at {c.n_several} of {c.n_points} speeds: the worse is assessed\n")
        if c.n_not_assessable:
            assert c.first_not_assessable is not None  # set whenever a point is not assessable
            speed, msg = c.first_not_assessable
            out.write(f"    not assessable (no admissible state) at {c.n_not_assessable} of {c.n_points} speeds; "
                      f"first at {speed:.3f} km/h: {msg}\n")
    n_pass = sum(c.verdict == PASS for c in v.cases)
    governs = ""
    if v.twist is not None:
        exceeded = ", ".join(f"({n})" for n in v.twist_exceeded)
        governs = ("; the twisted track governs" if v.twist_governs else "") + (
            f"; the twisted track exceeds its limits in {exceeded}" if exceeded else "")
    out.write(f"\nverdict: {v.verdict.upper()} ({n_pass} of {len(v.cases)} coupling cases pass){governs}\n")
    return out.getvalue()


def _inert(case: Case) -> bool:
    return key_is_inert(case.method)
