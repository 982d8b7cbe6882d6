"""What the user reads about an input key: its label, its tooltip (meaning, equation and range
from ``ykq_engine.FIELDS``) and its unit as shown. Qt-free: the document (undo texts) and the
widgets both read it."""

from __future__ import annotations

from dataclasses import replace

from ykq_engine import FIELDS
from ykq_engine.case import (
    _MISSING,
    RADIUS_MAX_WITH_EXPLICIT_S_M,
    RADIUS_MIN_WITH_EXPLICIT_S_M,
    format_problem,
    paper_case,
    spec_key,
)
from ykq_engine.input_labels import LABELS
from ykq_engine.io.safe_text import shorten, single_line
from ykq_engine.problems import BEYOND_TABLE1, TYPE, as_problem
from ykq_engine.track import TABLE1_MAX_RADIUS_M, TABLE1_MIN_RADIUS_M
from ykq_engine.validation import TABLE1_ADVICE

#: the check box text of a field the engine derives unless it is given
RULE_TEXT = {"track.cant_mm": "from eq. (1)", "track.overwidening_mm": "from Table 1",
             "twist.twist_per_mille": "EN 14363", "twist.measured_unloading": "from k_t",
             "twist.yq_limit": "Nadal"}

#: the choices of ``track.wind_direction`` as the user reads them (ykq_engine.wind.DIRECTIONS)
WIND_DIRECTIONS = {
    "worst": "worst of both directions",
    "exterior": "towards the exterior",
    "interior": "towards the interior",
    "none": "no wind",
    "with_F_cn": "with F_cn (paper's rule)",
}

#: the paper's case, and the mark of its name while a case named so has other inputs
PAPER_CASE = paper_case()
PAPER_NAME = PAPER_CASE.name
MODIFIED_MARK = " \u2014 modified"
NAME_RULE = (f"A case named as the paper's case (\u201c{PAPER_NAME}\u201d) is named "
             f"\u201c\u2026{MODIFIED_MARK}\u201d while its inputs differ from the paper case's: the first "
             "edit adds the mark (in the same undo step), an edit back to the paper's inputs takes it away.")


def modified_name(case) -> str:
    """The name ``case`` gets after an edit: the paper's name, marked ``MODIFIED_MARK`` while
    the inputs differ from the paper case's; every other name as it is."""
    if case.name not in (PAPER_NAME, PAPER_NAME + MODIFIED_MARK):
        return case.name
    # the study settings are not inputs: a study of the paper case is still the paper case
    same = replace(case, name=PAPER_NAME, study=PAPER_CASE.study) == PAPER_CASE
    return PAPER_NAME if same else PAPER_NAME + MODIFIED_MARK


#: keys whose widget range is wider than FIELDS' because the engine allows more in context
MAXIMA = {"track.radius_m": RADIUS_MAX_WITH_EXPLICIT_S_M}
#: keys whose widget goes lower than FIELDS' minimum because the engine allows it in context
#: (a radius from 50 m with the over-widening given)
MINIMA = {"track.radius_m": RADIUS_MIN_WITH_EXPLICIT_S_M}


def nice_unit(unit: str) -> str:
    return unit.replace("m2", "m\u00b2").replace("t2", "t\u00b2")


def tooltip(key: str) -> str:
    spec = FIELDS[spec_key(key)]
    parts = [f"<b>{key}</b>", spec.meaning[:1].upper() + spec.meaning[1:]]
    if spec.equation:
        parts.append(f"Paper: {spec.equation}")
    if spec.minimum is not None:
        parts.append(f"Range {range_of(key)}")
    return "<br>".join(parts)


def edit_text(case, key: str, value) -> str:
    """What an undo step of one field reads: "Curve radius R = 187.3 m", "Study: from = 120 m"
    (the study's ends in the unit of the input it sweeps), "Wind direction = worst"."""
    shown = "from rule" if value is None else value
    unit_key = case.study.key if key in ("study.start", "study.stop") else key
    spec = FIELDS.get(spec_key(unit_key)) if isinstance(unit_key, str) else None
    if spec is not None and spec.unit not in ("", "-") and isinstance(value, (int, float)) \
            and not isinstance(value, bool):
        shown = f"{value:g} {nice_unit(spec.unit)}"
    return f"{label(key)} = {shown}"


def label(key: str) -> str:
    """The label beside a key's widget (and in undo texts): ``coupling[2].force_kN`` -> "F_TLC"."""
    return LABELS.get(spec_key(key), spec_key(key).split(".", 1)[-1])


def range_of(key: str) -> str:
    """The widget's range as text: "100 \u2026 3000 m"; "" for a key without one."""
    spec = FIELDS[spec_key(key)]
    if spec.minimum is None:
        return ""
    unit = f" {nice_unit(spec.unit)}" if spec.unit not in ("", "-") else ""
    return f"{MINIMA.get(spec.key, spec.minimum):g} \u2026 {MAXIMA.get(spec.key, spec.maximum):g}{unit}"


#: what the user does in the GUI for the engine's advice for R beyond Table 1 (TABLE1_ADVICE)
_TABLE1_ACTION = (f'untick \u201c{RULE_TEXT["track.overwidening_mm"]}\u201d at {LABELS["track.overwidening_mm"]} '
                  "and enter S")


#: beside the over-widening while R is beyond Table 1 and S comes from it
TABLE1_HINT = (f"Untick \u201c{RULE_TEXT['track.overwidening_mm']}\u201d and enter S: Table 1 gives S for "
               f"{TABLE1_MIN_RADIUS_M:g} \u2026 {TABLE1_MAX_RADIUS_M:g} m only; with S given, R may go from "
               f"{RADIUS_MIN_WITH_EXPLICIT_S_M:g} up to {RADIUS_MAX_WITH_EXPLICIT_S_M:g} m")


def beyond_table1(problem) -> bool:
    """The problem (a ``ykq_engine.Problem``, or a plain (key, value, message) tuple: never)
    of a radius that only an explicit over-widening allows: its code, not its words."""
    p = as_problem(problem)
    return str(p.key) == "track.radius_m" and p.code == BEYOND_TABLE1


def problem_text(problem) -> str:
    """One problem as the GUI lists it: the engine's line (``format_problem``) on one line, the
    value at most ``io.safe_text.ECHO_CHARS`` characters, with the advice worded as the user acts
    in the GUI (untick "from Table 1", not a case-file key)."""
    key, value, message = problem
    message = str(message)
    if beyond_table1(problem):
        message = message.replace(TABLE1_ADVICE, _TABLE1_ACTION)
    return single_line(format_problem(shorten(str(key)), _Shown(value), message))


class _Shown:
    """A value in a problem line: as ``format_problem`` shows it, at most ECHO_CHARS long."""

    def __new__(cls, value):
        if value is _MISSING or isinstance(value, (int, float)) and not isinstance(value, bool):
            return value  # the marker of no value, a number (format_problem's own format)
        return super().__new__(cls)

    def __init__(self, value):
        self.text = shorten(repr(value) if isinstance(value, str) else str(value))

    def __str__(self) -> str:
        return self.text


def field_message(problem) -> str:
    """The problem as shown beside its field (which shows the value): the engine's message, and
    the range when the message does not give it (a value that is no number: code TYPE)."""
    p = as_problem(problem)
    key, value = str(p.key), p.value
    if beyond_table1(p) and isinstance(value, (int, float)) and value < TABLE1_MIN_RADIUS_M:
        return (f"Below Table 1, which gives the over-widening S from {TABLE1_MIN_RADIUS_M:g} m: "
                f"see {LABELS['track.overwidening_mm']} below")
    if beyond_table1(p):
        return (f"Beyond Table 1, which gives the over-widening S up to {TABLE1_MAX_RADIUS_M:g} m: "
                f"see {LABELS['track.overwidening_mm']} below")
    text = single_line(str(p.message))
    spec = FIELDS.get(spec_key(key))  # a key of a table's points, a profile pair: no FIELDS entry
    if spec is not None and spec.minimum is not None and p.code == TYPE:
        unit = f" {nice_unit(spec.unit)}" if spec.unit not in ("", "-") else ""
        text += f" between {MINIMA.get(spec.key, spec.minimum):g} and {MAXIMA.get(spec.key, spec.maximum):g}{unit}"
    return text[:1].upper() + text[1:]  # the value itself is in the field
