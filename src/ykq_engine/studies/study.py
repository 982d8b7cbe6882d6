"""Studies: the worst Y/Q, |sum Y| and Y1 over the speeds, against one or two swept inputs
(docs/study.md; the quantities of docs/method.md, "Wheel forces" and "Limits and verdict").

A study is a base case and one or two swept inputs (any numeric case-file key of
``case.FIELDS``, coupling keys as ``coupling[n].force_kN``), each a range (start, stop, count).
For every enabled coupling case and study point it gives, over the case's own speed grid at
that point (``speed.first_kmh`` in steps of ``speed.step_kmh`` up to V_max, and V_max itself
with ``speed.include_vmax``; V_max follows the radius) and over the speeds with an
admissible contact state:

* the flanging wheel's quotient ``YQ_flange`` (largest), its speed and wheel;
* the larger |sum Y| of the two axles (largest), its speed and axle;
* Y1 with the largest |Y1| (signed: < 0 guided by the exterior rail), its speed;
* the margins to Nadal's limit, ``limits.yq_limit`` and Prud'homme's limit
  (``limits.limit_values``), and whether every speed was admissible.

Here: the swept inputs (``Axis``, ``Study``) and their problems, the study a case keeps
(``[study]``), the result (``StudyResult``, ``StudyCase``) and its columns, the crossings of
the limits and the lines that say them. The run, in steps: ``studies.run``; the radius x speed
heat map: ``studies.maps``.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field, replace

import numpy as np
import numpy.typing as npt

from .. import assessment, columns, twist
from ..arrays import BoolArray, FloatArray, IntArray, StrArray
from ..case import (
    _MISSING,
    FIELDS,
    PROFILE_SETUP_KEYS,
    RADIUS_MAX_WITH_EXPLICIT_S_M,
    RADIUS_MIN_WITH_EXPLICIT_S_M,
    Case,
    CaseError,
    parse_coupling_key,
    range_text,
    spec_key,
    uses_coupling_geometry,
)
from ..problems import BEYOND_TABLE1, CROSS_FIELD, FORMAT, RANGE, REQUIRED, SIZE, TYPE, UNKNOWN_KEY, Problem
from ..profiles.pair import is_pair
from ..validation import TABLE1_ADVICE, check_and_derive

RADIUS_KEY = "track.radius_m"
MAX_COUNT = 100_000  # values of one swept input
MAX_STUDY_POINTS = 1_000_000  # study points (product of the counts)


@dataclass(frozen=True)
class Axis:
    """One swept input: ``count`` values from ``start`` to ``stop`` (evenly spaced)."""

    key: str
    start: float
    stop: float
    count: int

    @property
    def values(self) -> FloatArray:
        return np.linspace(self.start, self.stop, self.count) if self.count > 1 else np.array([float(self.start)])

    @property
    def unit(self) -> str:
        s = FIELDS.get(spec_key(self.key))
        return s.unit if s is not None else ""

    @property
    def symbol(self) -> str:
        """Short name for texts: R for the radius, else the key."""
        return "R" if self.key == RADIUS_KEY else self.key

    def text(self) -> str:
        """``track.radius_m=100:350:51``: the form ``parse_axis`` reads."""
        return f"{self.key}={self.start:g}:{self.stop:g}:{self.count}"


_AXIS = re.compile(r"^\s*([^=\s]+)\s*=\s*([^:]+):([^:]+):([^:]+)\s*$")


def parse_axis(text: str) -> Axis:
    """``KEY=START:STOP:COUNT`` -> Axis (CaseError naming the text when it is not that form;
    the key and range are checked by ``validate_study``)."""
    m = _AXIS.match(text)
    if not m:
        raise CaseError([Problem(str(text).split("=", 1)[0] or text, _MISSING,
                                 f"'{text}': a swept input is KEY=START:STOP:COUNT, e.g. track.radius_m=100:350:51",
                                 FORMAT)])
    key, a, b, n = m.groups()
    try:
        start, stop = float(a), float(b)
    except ValueError:
        raise CaseError([Problem(key, f"{a}:{b}", "START and STOP must be numbers", TYPE)]) from None
    try:
        count = int(n)
    except ValueError:
        raise CaseError([Problem(key, n, "COUNT must be a whole number", TYPE)]) from None
    return Axis(key, start, stop, count)


@dataclass(frozen=True)
class Study:
    case: Case
    axes: tuple[Axis, ...]

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(a.count for a in self.axes)


def numeric_keys(case: Case) -> list[str]:
    """Every numeric input a study can sweep, in FIELDS order; coupling fields once per case."""
    out: list[str] = []
    for key, spec in FIELDS.items():
        if spec.kind is not float or key.startswith("propel."):  # [propel]: the S-curve's, not the sweep's
            continue
        if key.startswith("coupling."):
            name = key.split(".", 1)[1]
            out.extend(f"coupling[{i}].{name}" for i in range(1, len(case.couplings) + 1))
        else:
            out.append(key)
    return out


def at_value(case: Case, key: str, value: float) -> Case:
    """The case at one study point: ``Case.set``, except that a swept flange angle is always the
    angle given (``Case.set`` turns ``limits.flange_angle_from_profile`` off only for a value
    that differs from the case's, so the case's own value would take the pair's angle)."""
    if key == "limits.flange_angle_deg":
        case = case.set("limits.flange_angle_from_profile", False)
    out: Case = case.set(key, float(value))
    return out


def _key_problems(case: Case, key: str) -> list[Problem]:
    """Why ``key`` cannot be swept for ``case`` (an unknown key with the closest one, a
    non-numeric input, a coupling case the case does not have); empty when it can."""
    spec = FIELDS.get(spec_key(key))
    if spec is None or spec.kind is not float or (spec.key.startswith("coupling.") and
                                                  parse_coupling_key(key) is None):
        try:
            case.get(key)  # an unknown key: CaseError with the closest one
        except CaseError as exc:
            return list(exc.problems)
        return [Problem(key, _MISSING, "is not a numeric input (a study sweeps numbers: "
                        + ", ".join(numeric_keys(case)[:3]) + ", ...)", TYPE)]
    ck = parse_coupling_key(key)
    if ck is not None and not 0 <= ck[0] < len(case.couplings):
        return [Problem(key, _MISSING, f"unknown key: the case has {len(case.couplings)} coupling cases", UNKNOWN_KEY)]
    return []


def _count_problem(key: str, count: object) -> Problem | None:
    """A count that is not a whole number from 1 to MAX_COUNT (the message without the word
    for the count: "COUNT", "the number of values")."""
    if isinstance(count, bool) or not isinstance(count, int):
        return Problem(key, count, f"must be a whole number from 1 to {MAX_COUNT}", TYPE)
    if not 1 <= count <= MAX_COUNT:
        return Problem(key, count, f"must be a whole number from 1 to {MAX_COUNT}", RANGE)
    return None


def _finite_problem(key: str, v: object) -> Problem | None:
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return Problem(key, v, "must be a number", TYPE)
    if not math.isfinite(v):
        return Problem(key, v, "must be a finite number", TYPE)
    return None


#: the parts of a swept input that its own problems are about (``end_problems``)
PARTS = ("count", "start", "stop")


def end_problems(case: Case, a: Axis) -> list[tuple[str, Problem]]:
    """The problems of a swept input's own values, each with the part it is about (``PARTS``):
    a count that is not a whole number from 1 to MAX_COUNT, ends that are not finite numbers or
    lie outside the key's range (BEYOND_TABLE1 for a radius below or above Table 1 that an
    over-widening given would allow, while the over-widening comes from Table 1); the messages
    without the part's name (``part_problem`` names it, as ``study_problems`` does). ``a.key``
    must be one a study can sweep (``_key_problems``)."""
    spec = FIELDS[spec_key(a.key)]
    count_problem = _count_problem(a.key, a.count)
    if count_problem:
        return [("count", count_problem)]
    lo, hi = spec.minimum, spec.maximum
    if a.key == RADIUS_KEY and case.track.overwidening_mm is not None:
        lo, hi = RADIUS_MIN_WITH_EXPLICIT_S_M, RADIUS_MAX_WITH_EXPLICIT_S_M
    assert lo is not None and hi is not None
    out: list[tuple[str, Problem]] = []
    for name, v in (("start", a.start), ("stop", a.stop)):
        finite_problem = _finite_problem(a.key, v)
        if finite_problem:
            out.append((name, finite_problem))
        elif not lo <= v <= hi:
            msg, code = range_text(replace(spec, minimum=lo, maximum=hi)), RANGE
            if a.key == RADIUS_KEY and hi == spec.maximum and v > hi:
                msg += f" (Table 1; {TABLE1_ADVICE} for wider curves, then up to " \
                       f"{RADIUS_MAX_WITH_EXPLICIT_S_M:g} m)"
                code = BEYOND_TABLE1
            elif a.key == RADIUS_KEY and lo == spec.minimum and RADIUS_MIN_WITH_EXPLICIT_S_M <= v < lo:
                msg += f" (Table 1; {TABLE1_ADVICE} for tighter curves, then from " \
                       f"{RADIUS_MIN_WITH_EXPLICIT_S_M:g} m)"
                code = BEYOND_TABLE1
            out.append((name, Problem(a.key, v, msg, code)))
    return out


def part_problem(part: str, p: Problem) -> Problem:
    """A problem of ``end_problems`` as ``study_problems`` gives it, naming its part: "COUNT
    must be ...", "start must be a number", "stop: must be between ..."."""
    if part == "count":
        return p.replace(message=f"COUNT {p.message}")
    return p.replace(message=f"{part} {p.message}" if p.code == TYPE else f"{part}: {p.message}")


def study_problems_by_part(study: Study) -> list[tuple[str | None, Problem]]:
    """Every problem of ``study_problems``, each with the part of a swept input it is about
    ("count", "start", "stop": a problem of ``end_problems``, its message without the part's
    name; None for every other problem)."""
    case = study.case
    out: list[tuple[str | None, Problem]] = []
    if not 1 <= len(study.axes) <= 2:
        return [(None, Problem("study", len(study.axes), "needs one or two swept inputs",
                               REQUIRED if not study.axes else SIZE))]
    if not any(c.enabled for c in case.couplings):
        return [(None, Problem("coupling", _MISSING, "no coupling case is enabled: a study needs one", REQUIRED))]
    keys = [a.key for a in study.axes]
    if len(set(keys)) != len(keys):
        out.append((None, Problem(keys[0], _MISSING, "is swept twice", CROSS_FIELD)))
    for a in study.axes:
        key_problems = _key_problems(case, a.key)
        if key_problems:
            out.extend((None, p) for p in key_problems)
            continue
        out.extend(end_problems(case, a))
    if out:
        return out
    if math.prod(study.shape) > MAX_STUDY_POINTS:
        out.append((None, Problem(keys[-1], math.prod(study.shape), f"at most {MAX_STUDY_POINTS} study points",
                                  SIZE)))
        return out
    # the whole case at the ends of every range (cross-field checks: profile coverage, wheel
    # unloading at V_max, friction); each problem says at which value it was found
    ends = [(a.key, v) for a in study.axes for v in sorted({a.start, a.stop})]
    for key, v in ends:
        try:
            check_and_derive(at_value(case, key, v))
        except CaseError as exc:
            out.extend((None, p.replace(message=f"{p.message} (with {key} = {v:g})")) for p in exc.problems)
    return out


def study_problems(study: Study) -> list[Problem]:
    """Every problem of a study's swept inputs (``Problem``: key, value, message, with its
    code); empty when it can run."""
    return [p if part is None else part_problem(part, p) for part, p in study_problems_by_part(study)]


# --------------------------------------------------------------------------------------------
# the study a case keeps ([study] of the case file)
# --------------------------------------------------------------------------------------------

def settings_problems(case: Case) -> list[Problem]:
    """What is wrong with ``case.study`` as such (keys ``study.key``, ``study.count``,
    ``study.start``, ``study.stop``): a key that cannot be swept, a count out of 1..MAX_COUNT,
    ends that are not finite numbers. Whether the ends lie in the key's range is asked when the
    study runs (``study_problems``, naming the key): a case whose radius range narrowed (S back
    from Table 1) still loads and saves with its study."""
    st = case.study
    out: list[Problem] = []
    if not isinstance(st.key, str):
        out.append(Problem("study.key", st.key, "must be a text", TYPE))
    else:
        out.extend(p.replace(key="study.key", value=st.key, message=f"{p.key}: {p.message}" if p.key != st.key
                             else p.message) for p in _key_problems(case, st.key))
    count_problem = _count_problem("study.count", st.count)
    if count_problem:
        out.append(count_problem.replace(message=f"the number of values {count_problem.message}"))
    for name in ("start", "stop"):
        finite_problem = _finite_problem(f"study.{name}", getattr(st, name))
        if finite_problem:
            out.append(finite_problem)
    return out


def inert_reason(case: Case, key: str) -> str | None:
    """Why sweeping ``key`` cannot change any result of ``case`` (None: it may): an input the
    case's model does not use. The Study tab marks such inputs; tests/test_study.py checks each
    rule by sweeping the input."""
    pair = is_pair(case.contact.profile)
    if key.startswith("coupling_geometry.") and not uses_coupling_geometry(case):
        return "no enabled coupling case takes its forces from the coupling geometry"
    if key in PROFILE_SETUP_KEYS and not pair:
        return "the case has no wheel/rail profile pair (the rolling-radius table is used)"
    if key == "track.base_clearance_mm" and pair:
        return "with a wheel/rail profile pair the clearance comes from the profiles"
    if key.startswith("twist.") and not case.twist.enabled:
        return "the twisted track is not assessed (twist.enabled is off)"
    if key == "twist.stiffness_kN_per_mille" and case.twist.measured_unloading is not None:
        return "the twist's unloading comes from twist.measured_unloading (T2)"
    if key == "twist.twist_per_mille" and case.twist.measured_unloading is not None:
        return ("with twist.measured_unloading the unloading is the one measured whatever the twist "
                "(dQ_t = (dQ/Q0)_meas Q0, T2)")
    ck = parse_coupling_key(key)
    if ck is None or not 0 <= ck[0] < len(case.couplings):
        return None
    c, n = case.couplings[ck[0]], ck[0] + 1
    if not c.enabled:
        return f"coupling case ({n}) is not enabled"
    if c.force_from == "entered" and case.method.coupling_model == "both_ends" and \
            ck[1] in ("compression_mm", "force_kN", "bg_m", "tightening_mm"):
        return (f"with the both-ends model the couples of coupling case ({n}) cancel: only its train force "
                "and the coupling angle enter (CG11)")
    if c.force_from == "geometry" and (ck[1] == "compression_mm" or
                                       (ck[1] == "tightening_mm" and c.tightening != "entered")):
        return (f"coupling case ({n}) takes C_T and F from the coupling geometry at its tightening level"
                + (f" ({c.tightening})" if ck[1] == "tightening_mm" else ""))
    model = case.method.coupling_model
    if c.force_from != "entered" or model == "both_ends":
        return None
    # entered forces at one end (eq. 19): M_TLC = BG F_TLC, nothing else of the coupling case
    # enters; with the worst of the ends, the train force also enters the both-ends model (CG11)
    if ck[1] in ("compression_mm", "tightening_mm") or (ck[1] == "train_force_kN" and model != "worst"):
        return f"coupling case ({n}) has entered forces: only F_TLC and BG enter (M_TLC = BG F_TLC, eq. 19)"
    if ck[1] == "force_kN" and c.bg_m == 0:
        return f"coupling case ({n}) has BG = 0: M_TLC = BG F_TLC = 0 whatever F_TLC (eq. 19)"
    if ck[1] == "bg_m" and c.force_kN == 0:
        return f"coupling case ({n}) has F_TLC = 0: M_TLC = BG F_TLC = 0 whatever BG (eq. 19)"
    return None


def settings_study(case: Case) -> Study:
    """The study ``case.study`` describes, on ``case`` itself."""
    st = case.study
    return Study(case, (Axis(st.key, float(st.start), float(st.stop), int(st.count)),))


def default_range(case: Case, key: str) -> tuple[float, float]:
    """The range a study of ``key`` starts with: Table 1's radii for the radius, else the
    case's value +-50 % inside the key's range (the key's range when the value is 0 or None)."""
    if key == RADIUS_KEY:
        return (100.0, 350.0)
    spec = FIELDS[spec_key(key)]
    assert spec.minimum is not None and spec.maximum is not None
    v = case.get(key)
    if key == "twist.twist_per_mille" and v is None:  # empty: EN 14363's test twist (T1)
        v = twist.twist_per_mille(case)
    if v is None or not isinstance(v, (int, float)) or v == 0:
        return (float(spec.minimum), float(spec.maximum))
    lo, hi = sorted((0.5 * float(v), 1.5 * float(v)))
    return (max(float(spec.minimum), lo), min(float(spec.maximum), hi))


def check_study(study: Study) -> Study:
    problems = study_problems(study)
    if problems:
        raise CaseError(problems)
    return study


@dataclass(frozen=True)
class StudyCase:
    """One coupling case over the study points: arrays of the study's shape."""

    number: int
    label: str
    YQ_flange: FloatArray  # the largest flanging-wheel quotient over the admissible speeds (NaN: none)
    YQ_flange_speed_kmh: FloatArray
    YQ_flange_wheel: StrArray  # 'axle 1 exterior' ... 'none'
    SumY_abs_kN: FloatArray  # the largest |sum Y| of either axle
    SumY_speed_kmh: FloatArray
    SumY_axle: IntArray  # 1 or 2
    Y1_kN: FloatArray  # Y1 of the largest |Y1|, signed (< 0: guided by the exterior rail)
    Y1_speed_kmh: FloatArray
    all_admissible: BoolArray  # every speed in an admissible contact state
    n_not_admissible: IntArray
    margin_nadal: FloatArray  # limit - value; < 0 exceeded
    margin_yq_limit: FloatArray
    margin_prudhomme_kN: FloatArray
    # the twisted-track load case (docs/method.md, "Twisted track"); NaN where twist.enabled is
    # off at the study point (None: a StudyCase made without them)
    YQ_flange_twist: FloatArray | None = None  # the largest flanging-wheel Y/Q on twisted track
    YQ_flange_twist_speed_kmh: FloatArray | None = None
    dQ_Q0_twist: FloatArray | None = None  # the largest unloading of the flanging wheel (T5)
    margin_yq_twist: FloatArray | None = None  # the twisted-track Y/Q limit - YQ_flange_twist
    margin_unloading_twist: FloatArray | None = None  # twist.unloading_limit - dQ_Q0_twist
    n_not_admissible_twist: IntArray | None = None  # speeds without an admissible state on twisted track

    @property
    def verdict(self) -> StrArray:
        """'fail' (a limit exceeded at an admissible speed), 'not assessable', or 'pass' per
        point, as ``assessment.assess_case`` (the twisted track's checks where it is enabled)."""
        have = np.isfinite(self.YQ_flange)
        fail = have & ((self.margin_nadal < 0) | (self.margin_yq_limit < 0) | (self.margin_prudhomme_kN < 0))
        ok = self.all_admissible & have
        yq_t, u_t = self.YQ_flange_twist, self.dQ_Q0_twist
        m_yq, m_u, bad_t = self.margin_yq_twist, self.margin_unloading_twist, self.n_not_admissible_twist
        if yq_t is not None and u_t is not None and m_yq is not None and m_u is not None and bad_t is not None:
            on = np.isfinite(u_t)  # twist enabled at the point
            have_t = np.isfinite(yq_t)
            fail = fail | (have_t & (m_yq < 0)) | (on & (m_u < 0))
            ok = ok & (~on | (have_t & (bad_t == 0)))
        return np.where(fail, assessment.FAIL, np.where(ok, assessment.PASS, assessment.NOT_ASSESSABLE))


@dataclass(frozen=True)
class Crossing:
    """Where a worst value crosses a limit along a 1-D study (linear between study points)."""

    number: int  # coupling case
    label: str
    limit_name: str  # 'Nadal', 'Y/Q limit', "Prud'homme"
    limit: float
    value: float  # the swept input at the crossing
    exceeds_below: bool  # the limit is exceeded for inputs below ``value`` (else above)
    text: str  # "(4) ...: Y/Q flange exceeds 0.8 (Y/Q limit) above R = 313 m"
    #: the short form for a label on the plot: "exceeds 0.8 above R = 313 m", "exceeds 0.8 below
    #: 1.54 t" (an input other than the radius is named by the plot's x axis)
    phrase: str = ""


@dataclass(frozen=True)
class StudyResult:
    study: Study
    values: tuple[FloatArray, ...]  # per axis
    cases: list[StudyCase]
    nadal: FloatArray  # the limits per study point (they may follow the swept input)
    yq_limit: FloatArray
    prudhomme_kN: FloatArray
    crossings: list[Crossing] = field(default_factory=list)
    #: the twisted track's limits per study point (NaN where twist.enabled is off; None: not given)
    yq_twist_limit: FloatArray | None = None
    unloading_limit: FloatArray | None = None

    @property
    def twist_enabled(self) -> bool:
        """The twisted-track load case is computed at some study point."""
        return self.yq_twist_limit is not None and bool(np.any(np.isfinite(self.yq_twist_limit)))

    def by_number(self, number: int) -> StudyCase:
        return next(c for c in self.cases if c.number == number)


#: the study's output quantities (per coupling case and study point), in the order the CLI's
#: CSV and the workbook's Study sheet show them; units and signs as columns.QUANTITIES
COLUMNS: tuple[columns.Quantity, ...] = (
    columns.Quantity("YQ_flange", "worst Y/Q flange", "worst Y/Q flange", "-",
                     "the largest flanging-wheel quotient over the admissible speeds up to V_max (NaN: none)"),
    columns.Quantity("YQ_flange_speed_kmh", "V at Y/Q", "V at Y/Q", "km/h", "the speed of the worst Y/Q flange"),
    columns.Quantity("YQ_flange_wheel", "Y/Q wheel", "Y/Q wheel", "", "the wheel of the worst Y/Q flange",
                     decimals=None),
    columns.Quantity("margin_nadal", "margin Nadal", "margin Nadal", "-",
                     "Nadal's limit - worst Y/Q flange; < 0 exceeded"),
    columns.Quantity("margin_yq_limit", "margin Y/Q", "margin Y/Q", "-",
                     "limits.yq_limit - worst Y/Q flange; < 0 exceeded"),
    columns.Quantity("SumY_abs_kN", "max |SumY|", "max |\u03a3Y|", "kN",
                     "the largest |sum Y| of either axle over the admissible speeds (Prud'homme)"),
    columns.Quantity("SumY_speed_kmh", "V at |SumY|", "V at |\u03a3Y|", "km/h", "the speed of the largest |sum Y|"),
    columns.Quantity("SumY_axle", "axle", "axle", "-", "the axle of the largest |sum Y| (1 leading, 2 trailing)",
                     decimals=0),
    columns.Quantity("margin_prudhomme_kN", "margin Prud'homme", "margin Prud'homme", "kN",
                     "Prud'homme's limit - the largest |sum Y|; < 0 exceeded"),
    columns.Quantity("Y1_kN", "Y1 of max |Y1|", "Y\u2081 of max |Y\u2081|", "kN",
                     "Y1 of the largest |Y1| (signed: < 0 guided by the exterior rail, > 0 by the interior rail)"),
    columns.Quantity("Y1_speed_kmh", "V at Y1", "V at Y1", "km/h", "the speed of the largest |Y1|"),
    columns.Quantity("n_not_admissible", "not admissible", "not admissible", "-",
                     "speeds without an admissible contact state (0: every speed assessable)", decimals=0),
    columns.Quantity("verdict", "verdict", "verdict", "", "pass, fail (a limit exceeded) or not assessable",
                     decimals=None),
)
#: the twisted track's outputs (docs/method.md, "Twisted track"), shown after COLUMNS where the
#: case enables it (``study_columns``)
TWIST_COLUMNS: tuple[columns.Quantity, ...] = (
    columns.Quantity("YQ_flange_twist", "worst Y/Q twist", "worst Y/Q twist", "-",
                     "the largest flanging-wheel Y/Q on twisted track over the admissible speeds (NaN: none)"),
    columns.Quantity("YQ_flange_twist_speed_kmh", "V at Y/Q twist", "V at Y/Q twist", "km/h",
                     "the speed of the worst Y/Q on twisted track"),
    columns.Quantity("margin_yq_twist", "margin Y/Q twist", "margin Y/Q twist", "-",
                     "the twisted-track Y/Q limit - worst Y/Q twist; < 0 exceeded"),
    columns.Quantity("dQ_Q0_twist", "max dQ/Q0 twist", "max \u0394Q/Q\u2080 twist", "-",
                     "the largest unloading (Q0 - Q_e1)/Q0 of the flanging wheel on twisted track (T5)"),
    columns.Quantity("margin_unloading_twist", "margin dQ/Q0 twist", "margin \u0394Q/Q\u2080 twist", "-",
                     "twist.unloading_limit - max dQ/Q0 twist; < 0 exceeded"),
    columns.Quantity("n_not_admissible_twist", "not admissible twist", "not admissible twist", "-",
                     "speeds without an admissible contact state on twisted track", decimals=0),
)


def study_columns(case: Case) -> tuple[columns.Quantity, ...]:
    """The study's output columns for ``case``: COLUMNS, and TWIST_COLUMNS where twist.enabled."""
    return COLUMNS + TWIST_COLUMNS if case.twist.enabled else COLUMNS


# --------------------------------------------------------------------------------------------
# crossings
# --------------------------------------------------------------------------------------------

#: the limits a study checks: (name, the StudyCase quantity, the StudyResult limit, its words)
_LIMITS = (("Nadal", "YQ_flange", "nadal", "Y/Q flange"), ("Y/Q limit", "YQ_flange", "yq_limit", "Y/Q flange"),
           ("Prud'homme", "SumY_abs_kN", "prudhomme_kN", "|sum Y|"),
           # the twisted track's (NaN, so never crossed, where twist.enabled is off)
           (assessment.TWIST_YQ, "YQ_flange_twist", "yq_twist_limit", "Y/Q on twisted track"),
           (assessment.TWIST_UNLOADING, "dQ_Q0_twist", "unloading_limit", "dQ/Q0 on twisted track"))


def _limit_quantities(result: StudyResult) -> list[tuple[str, str, str, str]]:
    """``_LIMITS`` the result has values for (the twisted track's where it is enabled)."""
    return [x for x in _LIMITS if getattr(result, x[2]) is not None and
            getattr(result.cases[0] if result.cases else None, x[1], None) is not None]


def _limit_text(name: str, limit: float) -> str:
    return f"{limit:.2f} kN" if name == "Prud'homme" else f"{limit:.3g}"


def _unit_text(axis: Axis) -> str:
    return f" {axis.unit}" if axis.unit and axis.unit != "-" else ""


def crossings(result: StudyResult) -> list[Crossing]:
    """Where the worst Y/Q flange (Nadal, Y/Q limit) or |sum Y| (Prud'homme) crosses its limit
    along a 1-D study: linear interpolation of value - limit between neighbouring study points
    with a value (points without an admissible speed are skipped)."""
    if len(result.study.axes) != 1:
        return []
    axis = result.study.axes[0]
    x = result.values[0]
    out: list[Crossing] = []
    for c in result.cases:
        for name, quantity_key, limit_key, quantity in _limit_quantities(result):
            value, limit = getattr(c, quantity_key), getattr(result, limit_key)
            have = np.nonzero(np.isfinite(value))[0]
            g = value[have] - limit[have]
            change = np.nonzero((g[:-1] > 0) != (g[1:] > 0))[0]  # neighbours with a value on either side
            for k in change:
                a, b = have[k], have[k + 1]
                ga, gb = g[k], g[k + 1]
                t = ga / (ga - gb)
                xc = float(x[a] + t * (x[b] - x[a]))
                lc = float(limit[a] + t * (limit[b] - limit[a]))
                below = ga > 0  # exceeded at the smaller input (x ascending or not: a comes first)
                if x[b] < x[a]:
                    below = not below
                side = "below" if below else "above"
                where = f"{side} {axis.symbol} = {_round(xc)}{_unit_text(axis)}"
                lim_text = _limit_text(name, lc)
                text = f"({c.number}) {c.label}: {quantity} exceeds {lim_text} ({name}) {where}"
                # the short form beside the plot's x axis: the input named only when it is R
                short = where if axis.key == RADIUS_KEY else f"{side} {_round(xc)}{_unit_text(axis)}"
                out.append(Crossing(c.number, c.label, name, lc, xc, below, text, f"exceeds {lim_text} {short}"))
    return out


def limit_lines(result: StudyResult) -> list[str]:
    """What a 1-D study says about the limits, a line each: every crossing (``Crossing.text``);
    every coupling case and limit exceeded at every study point with a value ("... exceeds 0.8
    (Y/Q limit) over the whole range R = 320 ... 350 m", "... at R = 150 m" for one point, "...
    at every assessable point" when some have no value; a limit that varies along the study is
    given as its range); every case with study points without a value ("not assessable at 2 of
    3 points"); and "no limit is exceeded ..." (at the assessable points, when some are not)
    when no point exceeds one. The CLI, the workbook and the Study tab print these lines."""
    if len(result.study.axes) != 1:
        return []
    axis = result.study.axes[0]
    x = result.values[0]
    unit = _unit_text(axis)
    one = float(x.min()) == float(x.max())
    where = f"at {axis.symbol} = {_round(float(x[0]))}{unit}" if one else \
        f"over {axis.symbol} = {_range_text(float(x.min()), float(x.max()))}{unit}"
    lines = [cr.text for cr in result.crossings]
    exceeded_somewhere = False
    missing_somewhere = False
    for c in result.cases:
        have_any = np.zeros(x.shape, dtype=bool)
        for name, quantity_key, limit_key, quantity in _limit_quantities(result):
            value, limit = getattr(c, quantity_key), getattr(result, limit_key)
            have = np.isfinite(value)
            if name not in assessment.TWIST_CHECKS:  # dQ/Q0 has a value at every speed
                have_any |= have
            over = have & (value > limit)
            exceeded_somewhere |= bool(over.any())
            if have.any() and bool(np.all(over[have])):
                lo, hi = float(np.min(limit[have])), float(np.max(limit[have]))
                lim = _limit_text(name, lo) if _limit_text(name, lo) == _limit_text(name, hi) else \
                    f"its limit ({_limit_text(name, lo)} \u2026 {_limit_text(name, hi)})"
                span = ("at every assessable point " + where) if not have.all() else \
                    (where if one else where.replace("over ", "over the whole range ", 1))
                worst = float(np.max(value[have] - limit[have]))
                lines.append(f"({c.number}) {c.label}: {quantity} exceeds {lim} ({name}) {span} "
                             f"(by up to {_limit_text(name, worst)})")
        if not have_any.all():
            missing_somewhere = True
            n_missing, n = int(np.sum(~have_any)), x.size
            count = "at the study's one point" if n == 1 else (f"at every point ({n})" if n_missing == n
                                                               else f"at {n_missing} of {n} points")
            lines.append(f"({c.number}) {c.label}: not assessable {count} (no speed with an "
                         "admissible contact state)")
        # some speeds without an admissible state (and no limit exceeded at the others)
        partly = have_any & (np.asarray(c.verdict) == assessment.NOT_ASSESSABLE)
        if partly.any():
            missing_somewhere = True
            lines.append(f"({c.number}) {c.label}: not assessable at {int(partly.sum())} of {x.size} points "
                         f"({_values_text(axis, x[partly])}: a speed without an admissible contact state; the worst "
                         "values shown are those of the other speeds)")
    if not exceeded_somewhere:
        lines.append("no limit is exceeded " + ("at the assessable points " if missing_somewhere else "") + where)
    if result.study.case.wagon.payload_t > 0.0:
        lines.append("the study is of the empty wagon; the loaded wagon (payload "
                     f"{result.study.case.wagon.payload_t:g} t) is assessed by the case's verdict only")
    return lines


def _values_text(axis: Axis, values: npt.ArrayLike, most: int = 6) -> str:
    """Some values of a swept input: "R = 140, 210, 220 m", or their range and number beyond
    ``most``: "R = 100 \u2026 230 m, 14 values"."""
    v = sorted({float(x) for x in np.ravel(values)})
    unit = _unit_text(axis)
    if len(v) <= most:
        return f"{axis.symbol} = {', '.join(_round(x) for x in v)}{unit}"
    return f"{axis.symbol} = {_range_text(v[0], v[-1])}{unit}, {len(v)} values"


def study_verdict(result: StudyResult) -> str:
    """The verdict over every study point and coupling case, as ``ykq-engine check`` decides a
    case's (``assessment.Verdict.verdict``): 'fail' where a limit is exceeded at a point, else
    'not assessable' where a point has a speed without an admissible contact state (or no case
    is enabled), else 'pass'."""
    verdicts = {str(v) for c in result.cases for v in np.ravel(c.verdict).tolist()}
    if assessment.FAIL in verdicts:
        return assessment.FAIL
    if assessment.NOT_ASSESSABLE in verdicts or not result.cases:
        return assessment.NOT_ASSESSABLE
    return assessment.PASS


def verdict_lines(result: StudyResult) -> list[str]:
    """The study's verdict, a line per coupling case ("(4) ...: fail at 10, not assessable at 3
    of 26 points; not assessable at 3 of 26 radii (R = 140, 210, 220 m)") and the verdict over
    them all (``study_verdict``), with what ``ykq-engine study`` exits with."""
    study = result.study
    radius_axis = next((j for j, a in enumerate(study.axes) if a.key == RADIUS_KEY), None)
    lines = []
    for c in result.cases:
        v = np.asarray(c.verdict)
        n = v.size
        counts = [(int(np.sum(v == word)), word) for word in (assessment.FAIL, assessment.NOT_ASSESSABLE)]
        shown = [f"{word} at {k}" for k, word in counts if k]
        text = (f"({c.number}) {c.label}: " + (", ".join(shown) + f" of {n} points" if shown else
                                               f"pass at every point ({n})"))
        bad = v == assessment.NOT_ASSESSABLE
        if radius_axis is not None and bad.any():
            others = tuple(j for j in range(v.ndim) if j != radius_axis)
            per_radius = bad.any(axis=others) if others else bad
            radii = _values_text(study.axes[radius_axis], result.values[radius_axis][per_radius])
            text += (f"; not assessable at {int(per_radius.sum())} of {per_radius.size} radii ({radii})" if others
                     else f" (not assessable: {radii})")
        lines.append(text)
    verdict = study_verdict(result)
    n_pass = sum(bool(np.all(np.asarray(c.verdict) == assessment.PASS)) for c in result.cases)
    lines.append(f"verdict: {verdict.upper()} ({n_pass} of {len(result.cases)} coupling cases pass at every point)")
    return lines


def _range_text(lo: float, hi: float) -> str:
    """ "lo ... hi" with ``_round``'s digits, more where they would show the ends alike
    (139.8 ... 140, not 140 ... 140)."""
    a, b = _round(lo), _round(hi)
    for extra in range(1, 6):
        if a != b:
            break
        a, b = (f"{x:.{extra}f}".rstrip("0").rstrip(".") for x in (lo, hi))
    return f"{a} \u2026 {b}"


def _round(x: float) -> str:
    """A crossing's input to 3 significant digits, at least whole units: 187, 0.634."""
    if x == 0 or not math.isfinite(x):
        return f"{x:g}"
    digits = max(0, 2 - int(math.floor(math.log10(abs(x)))))
    return f"{x:.{digits}f}"
