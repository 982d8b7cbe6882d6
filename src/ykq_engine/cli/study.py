"""``ykq-engine study`` (``cli``): a study over one or two swept inputs (``study``,
``studies.run``), bounded before it runs (``MAX_LOOPED_VALUES``, ``MAX_STUDY_WORK``,
``MAX_STUDY_ROWS``, with ``--xlsx`` ``MAX_STUDY_WORKBOOK_ROWS``) and while it runs (by its first
steps and ``cli.common.COMPUTE_BUDGET_S``), written as a text table, CSV or workbook; and the
problems of the study a case file keeps (``[study]``), which ``sweep`` and ``check`` note too.
"""

from __future__ import annotations

import argparse
import io
import math
import time
from collections.abc import Iterable, Iterator, Sequence
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from .. import columns
from ..case import _MISSING, FIELDS, Case, CaseError
from ..io.atomic import StrPath, WriteError, shown_path
from ..io.safe_text import csv_cell, csv_chunks, shorten, single_line
from ..problems import SIZE, UNKNOWN_KEY, Problem
from .common import (
    COMPUTE_BUDGET_S,
    RunTooLong,
    _Budget,
    _case_inputs,
    _FileCaseError,
    _note,
    _Progress,
    _stream,
    _unit,
    _write_text_file,
    _write_workbook,
    check_outputs,
    load_case_named,
    problem_line,
)

if TYPE_CHECKING:
    from ..arrays import FloatArray
    from ..studies.study import Axis, Study, StudyResult


#: limits of one run, so that every run inside them ends within seconds on one core
#: (docs/files.md): the values of inputs a study solves one value at a time (every input but
#: the radius and a coupling case's F_TLC, BG and C_T, which are solved together; the product
#: for two), each up to 0.6 s ...
MAX_LOOPED_VALUES = 1000
#: ... the (study point, speed, coupling case) equilibria it solves, weighted by their cost
#: (``study_size``: 0.3-0.6 us each on this machine for a wheelbase of 9 m) ...
MAX_STUDY_WORK = 15_000_000
#: ... the rows of its table and CSV (study points x enabled coupling cases) ...
MAX_STUDY_ROWS = 400_000
#: ... and of its workbook (openpyxl builds every cell in memory: about 0.5 ms a row)
MAX_STUDY_WORKBOOK_ROWS = 20_000
#: a study is judged by its first steps once it has run this long
PROJECT_AFTER_S = 1.5
#: (case, radius, speed) points of a study step: studies.run.CHUNK_POINTS (smaller steps cost time)
STUDY_CHUNK_POINTS = None
#: lines of text written to standard output at once
TEXT_CHUNK_LINES = 20_000


# --------------------------------------------------------------------------------------------
# the study a case file keeps ([study]): its problems under study.start / stop / count
# --------------------------------------------------------------------------------------------

def settings_study_problems(case: Case, whole: bool) -> list[Problem]:
    """The problems ``ykq-engine study`` finds with the case's [study], under the keys of the
    case file (``study.start``, ``study.stop``, ``study.count``) and naming the input swept;
    ``whole`` False: only those of [study] itself (its range and count, what ``sweep`` and
    ``check`` refuse too), not those of the case at the range's ends."""
    from ..studies.study import part_problem, settings_study, study_problems_by_part
    st = case.study
    out: list[Problem] = []
    for part, p in study_problems_by_part(settings_study(case)):
        if part == "count" and p.key == st.key:
            out.append(p.replace(key="study.count", message=f"the number of values {p.message}"))
        elif part is not None and p.key == st.key:
            out.append(p.replace(key=f"study.{part}", message=f"{p.message}; [study] of the case file sweeps {st.key}"))
        elif whole:
            out.append(p if part is None else part_problem(part, p))
    return out


def _note_settings(case: Case, path: StrPath) -> None:
    """``sweep`` and ``check`` do not use [study] (docs/study.md: a case whose radius range
    narrowed keeps its study), but say on stderr what ``ykq-engine study`` would refuse in it."""
    for key, value, message in settings_study_problems(case, whole=False):
        _note(f"{shown_path(path)}: {problem_line(key, value, message)} (ykq-engine study refuses it; this "
              "command does not use [study])")


# --------------------------------------------------------------------------------------------
# study
# --------------------------------------------------------------------------------------------

def _study_widths(study: Study) -> tuple[list[columns.Quantity], list[int], list[tuple[Axis, int]]]:
    from ..studies.study import study_columns
    shown = [q for q in study_columns(study.case) if q.key != "YQ_flange_wheel"]
    widths = [16 if q.key == "verdict" else max(9, len(q.symbol) + 2) for q in shown]
    inputs = [(a, max(10, len(a.key) + 1)) for a in study.axes]
    return shown, widths, inputs


def _point_texts(result: StudyResult, inputs: list[tuple[Axis, int]]) -> list[str]:
    """The swept inputs' columns of every study point (np.ndindex order), as text."""
    import itertools
    per_axis = [[f"{columns.format_compact(v, 4):>{w}}" for v in result.values[j].tolist()]
                for j, (_a, w) in enumerate(inputs)]
    return ["".join(p) for p in itertools.product(*per_axis)]


def _column_texts(q: columns.Quantity, x: npt.ArrayLike, width: int) -> list[str]:
    """One column of the study table, every study point (C order), right-aligned in ``width``:
    ``q.format`` (``columns.format_number``), "-" for a number without a value (NaN)."""
    flat = np.asarray(x).ravel()
    if q.is_text:
        return [f"{str(v):>{width}}" for v in flat.tolist()]
    texts = columns.format_numbers(flat, q.decimals or 0)  # a number's decimals (text returned above)
    if flat.dtype.kind in "fc":
        dash = f"{'-':>{width}}"
        return [f"{t:>{width}}" if math.isfinite(v) else dash
                for t, v in zip(texts, flat.astype(float).tolist(), strict=True)]
    return [f"{t:>{width}}" for t in texts]


def study_table_chunks(result: StudyResult) -> Iterator[str]:
    """``study_table_text`` in pieces of about ``TEXT_CHUNK_LINES`` lines (a 400 000-row study
    is written as it is formatted, never held as one text)."""
    study = result.study
    case = study.case
    head = io.StringIO()
    head.write(f"{single_line(case.name)}\n")
    head.write("study over " + " x ".join(f"{a.key} = {a.start:g}..{a.stop:g} ({a.count} values)"
                                          for a in study.axes)
               + f"; method {case.method.variant}, wind {case.track.wind_direction}\n")
    head.write("worst over the speeds up to V_max with an admissible contact state (the worse where several are); "
               "Y/Q: the flanging wheel's quotient; margin = limit - value (< 0 exceeded); Y1 < 0: guided by the "
               "exterior rail\n")
    if len(study.axes) == 1 and np.all(result.yq_limit == result.yq_limit.flat[0]):
        head.write(f"limits: Nadal {result.nadal.flat[0]:.3f}, Y/Q {result.yq_limit.flat[0]:g}, "
                   f"Prud'homme {result.prudhomme_kN.flat[0]:.2f} kN\n")
    if result.twist_enabled and result.yq_twist_limit is not None and result.unloading_limit is not None:
        lo, hi = float(np.nanmin(result.yq_twist_limit)), float(np.nanmax(result.yq_twist_limit))
        head.write("twisted track: Y/Q limit " + (f"{lo:.3f}" if f"{lo:.3f}" == f"{hi:.3f}" else f"{lo:.3f}..{hi:.3f}")
                   + f", dQ/Q0 limit {float(np.nanmax(result.unloading_limit)):g}\n")
    yield head.getvalue()
    shown, widths, inputs = _study_widths(study)
    points = _point_texts(result, inputs)
    for c in result.cases:
        block = io.StringIO()
        block.write(f"\n({c.number}) {single_line(c.label)}\n")
        block.write("".join(f"{a.key:>{w}}" for a, w in inputs)
                    + "".join(f"{q.symbol:>{w}}" for q, w in zip(shown, widths, strict=True)) + "\n")
        block.write("".join(f"{'[' + a.unit + ']':>{w}}" for a, w in inputs)
                    + "".join(f"{_unit(q):>{w}}" for q, w in zip(shown, widths, strict=True)) + "\n")
        yield block.getvalue()
        verdict = c.verdict
        cols = [_column_texts(q, verdict if q.key == "verdict" else getattr(c, q.key), w)
                for q, w in zip(shown, widths, strict=True)]
        for a in range(0, len(points), TEXT_CHUNK_LINES):
            b = min(a + TEXT_CHUNK_LINES, len(points))
            rows = zip(*(col[a:b] for col in cols), strict=True)
            yield "".join(p + "".join(row) + "\n" for p, row in zip(points[a:b], rows, strict=True))
    if len(study.axes) == 1:
        from ..studies.study import limit_lines
        yield "\nlimits (crossings linear between study points):\n" + "".join(
            f"  {single_line(line)}\n" for line in limit_lines(result))
    from ..studies.study import verdict_lines
    *per_case, overall = verdict_lines(result)
    yield "\nassessed (as ykq-engine check judges a case, at every study point):\n" + "".join(
        f"  {single_line(line)}\n" for line in per_case) + single_line(overall) + "\n"


def study_table_text(result: StudyResult) -> str:
    """The worst values and margins per study point, one block per coupling case, then the
    crossings of the limits (``ykq-engine study``)."""
    return "".join(study_table_chunks(result))


def _study_records(result: StudyResult) -> Iterator[Sequence[object]]:
    from ..studies.study import study_columns
    study = result.study
    COLUMNS = study_columns(study.case)  # noqa: N806 - the twisted track's after studies.study.COLUMNS where enabled
    yield [a.key for a in study.axes] + ["case", "label"] + [q.key for q in COLUMNS]
    import itertools
    points = list(itertools.product(*([repr(v) for v in np.asarray(vals, float).tolist()] for vals in result.values)))
    for c in result.cases:
        verdict = c.verdict
        cols: list[list[str]] = []
        for q in COLUMNS:
            flat = np.asarray(verdict if q.key == "verdict" else getattr(c, q.key)).ravel()
            if q.is_text:
                cols.append([str(v) for v in flat.tolist()])
            elif q.decimals == 0:
                cols.append([str(int(v)) for v in flat.tolist()])
            else:
                cols.append([repr(v) for v in flat.astype(float).tolist()])
        head = [c.number, csv_cell(c.label)]
        for p, row in zip(points, zip(*cols, strict=True), strict=True):
            yield [*p, *head, *row]


def study_csv_chunks(result: StudyResult) -> Iterator[str]:
    """``study_csv_text`` in pieces (``io.safe_text.csv_chunks``)."""
    return csv_chunks(_study_records(result))


def study_csv_text(result: StudyResult) -> str:
    """One row per study point and coupling case: the swept inputs, case, label, then
    studies.study.COLUMNS at full precision."""
    return "".join(study_csv_chunks(result))


def study_size(study: Study) -> dict[str, float]:
    """What a study costs, known before it runs: ``rows`` (study points x enabled coupling
    cases), ``looped`` (the values solved one at a time: the product of the counts of the
    inputs other than the radius and a coupling case's F_TLC, BG or C_T), ``equilibria`` (rows
    x the speeds of each radius up to its V_max, at the ends of the other ranges the larger) and
    ``work`` (the equilibria weighted by what one costs: 3 with the wind direction "worst",
    both directions being solved, 2 with a wheel/rail pair, twice that with the twisted track)."""
    import itertools

    from ..derived import curve, derive
    from ..profiles.pair import is_pair
    from ..studies.run import _kind
    from ..studies.study import RADIUS_KEY, at_value
    from ..wind import key_is_inert
    case = study.case
    n_cases = sum(1 for c in case.couplings if c.enabled)
    points = math.prod(a.count for a in study.axes)
    looped = math.prod(a.count for a in study.axes if _kind(a.key) == "case")
    radius = next((a for a in study.axes if a.key == RADIUS_KEY), None)
    others = [a for a in study.axes if a is not radius]
    sp = case.speed

    def n_speeds(vmax: npt.ArrayLike) -> FloatArray:
        n = np.floor((np.asarray(vmax, float) - sp.first_kmh) / sp.step_kmh + 1e-9) + 1 + (1 if sp.include_vmax else 0)
        return np.where(np.isfinite(n), np.maximum(n, 1.0), 1.0)

    speeds = 1.0  # per study point: the mean over the radii, the largest over the other ends
    for combo in itertools.product(*(sorted({a.start, a.stop}) for a in others)):
        c = case
        for a, v in zip(others, combo, strict=True):
            c = at_value(c, a.key, v)
        with np.errstate(all="ignore"):
            vmax = curve(c, radius.values).vmax_kmh if radius is not None else derive(c).vmax_kmh
        speeds = max(speeds, float(np.mean(n_speeds(vmax))))
    equilibria = points * n_cases * speeds
    weight = (3 if case.track.wind_direction == "worst" and not key_is_inert(case.method) else 1) \
        * (2 if is_pair(case.contact.profile) else 1) * (2 if case.twist.enabled else 1)  # twist: a second solve
    return {"rows": points * n_cases, "looped": looped, "equilibria": equilibria, "work": equilibria * weight,
            "speeds": speeds, "weight": weight}


def study_limit_problems(study: Study, xlsx: bool) -> list[Problem]:
    """The limits of one ``ykq-engine study`` run (``MAX_LOOPED_VALUES``, ``MAX_STUDY_WORK``,
    ``MAX_STUDY_ROWS``, with ``xlsx`` also ``MAX_STUDY_WORKBOOK_ROWS``), each naming the swept
    inputs and what to reduce."""
    from ..studies.run import _kind
    size = study_size(study)
    keys = " x ".join(f"{a.key} ({a.count} values)" for a in study.axes)
    out: list[Problem] = []
    if size["looped"] > MAX_LOOPED_VALUES:
        names = " x ".join(f"{a.key} ({a.count} values)" for a in study.axes if _kind(a.key) == "case")
        out.append(Problem("--vary", _MISSING, f"{names}: at most {MAX_LOOPED_VALUES} values of an input solved one "
                           "value at a time (each takes up to 0.6 s); only the radius and a coupling case's force_kN, "
                           "bg_m and compression_mm are solved together: fewer values", SIZE))
    if size["work"] > MAX_STUDY_WORK:
        weight = f" x {size['weight']:g} (wind 'worst' 3, a wheel/rail pair 2)" if size["weight"] != 1 else ""
        out.append(Problem("--vary", _MISSING, f"{keys}: {size['equilibria']:.3g} equilibria ({size['rows']} rows x "
                           f"{size['speeds']:.0f} speeds){weight}; at most {MAX_STUDY_WORK:.3g}: fewer values, a "
                           "larger speed.step_kmh or fewer coupling cases", SIZE))
    if size["rows"] > MAX_STUDY_ROWS:
        out.append(Problem("--vary", _MISSING, f"{keys}: {size['rows']} rows (study points x enabled coupling cases); "
                           f"at most {MAX_STUDY_ROWS}: fewer values", SIZE))
    elif xlsx and size["rows"] > MAX_STUDY_WORKBOOK_ROWS:
        out.append(Problem("--xlsx", _MISSING, f"the study workbook would hold {size['rows']} rows (study points x "
                           f"enabled coupling cases); at most {MAX_STUDY_WORKBOOK_ROWS}: fewer values, or write --csv "
                           f"(up to {MAX_STUDY_ROWS} rows)", SIZE))
    return out


def _parse_axes(texts: Iterable[str] | None) -> list[Axis]:
    """The --vary options as study axes; CaseError naming each bad one (its text shortened)."""
    from ..studies.study import parse_axis
    axes, problems = [], []
    for text in texts or ():
        try:
            axes.append(parse_axis(text))
        except CaseError as exc:
            for p in exc.problems:
                short = shorten(text)
                problems.append(p.replace(key=shorten(p.key), message=str(p.message).replace(text, short)))
    if problems:
        raise CaseError(problems)
    return axes


def _unindexed_coupling_keys(case: Case, axes: Iterable[Axis]) -> list[Problem]:
    """A swept ``coupling.force_kN``: the key a case cannot have; which it can."""
    out: list[Problem] = []
    for a in axes:
        name = a.key[len("coupling."):] if a.key.startswith("coupling.") else None
        if name and f"coupling.{name}" in FIELDS:
            n = len(case.couplings)
            which = f"coupling[1].{name}" if n == 1 else f"one of coupling[1].{name} ... coupling[{n}].{name}"
            out.append(Problem(a.key, _MISSING, f"unknown key: a coupling case's input names its case (did you mean "
                               f"{which}?)", UNKNOWN_KEY))
    return out


def _cmd_study(args: argparse.Namespace) -> int:
    from ..studies.study import Study, check_study, settings_study
    if args.xlsx == "-":
        raise WriteError("cannot write the workbook to standard output: --xlsx needs a file name")
    axes = _parse_axes(args.vary)
    outputs = [("--csv", args.csv), ("--xlsx", args.xlsx)]
    check_outputs(outputs, _case_inputs(args.case))
    case = load_case_named(args.case)
    check_outputs(outputs, _case_inputs(args.case, case))
    if axes:
        problems = _unindexed_coupling_keys(case, axes)
        if problems:
            raise CaseError(problems)
        study = Study(case, tuple(axes))
        check_study(study)
    else:
        problems = settings_study_problems(case, whole=True)
        if problems:
            raise _FileCaseError(str(args.case), problems)
        study = settings_study(case)
    problems = study_limit_problems(study, args.xlsx is not None)
    if problems:
        raise CaseError(problems)
    result = _timed_study(study)
    rows = int(study_size(study)["rows"])
    n_chunks = max(1, math.ceil(rows / TEXT_CHUNK_LINES))
    if args.csv == "-":
        _stream(study_csv_chunks(result), n_chunks, "writing the CSV", escape=False)
    else:
        _stream(study_table_chunks(result), n_chunks, "writing the table", escape=True)
        if args.csv is not None:
            _write_text_file(args.csv, study_csv_chunks(result), "CSV", _Progress("writing the CSV"), n_chunks)
    if args.xlsx is not None:
        from ..io.workbook_study import write_study_workbook
        _write_workbook(write_study_workbook, result, args.xlsx, args.case)
    from ..assessment import PASS
    from ..studies.study import study_verdict
    return 0 if study_verdict(result) == PASS else 1  # as check: 1 a limit exceeded or not assessable


def _timed_study(study: Study) -> StudyResult:
    """Run the study in steps of ``STUDY_CHUNK_POINTS``, with progress on a terminal, within
    ``COMPUTE_BUDGET_S``: stopped as soon as its first steps show it would take longer."""
    from ..studies.run import drain, study_steps
    keys = " x ".join(f"{a.key} ({a.count} values)" for a in study.axes)
    advice = ("fewer values, a larger speed.step_kmh or fewer coupling cases (the application's Study tab runs "
              "any study in the background)")
    shown = _Progress("study")
    start = time.monotonic()

    def progress(done: int, total: int) -> bool:
        shown(done, total)
        elapsed = time.monotonic() - start
        if done < total and elapsed >= PROJECT_AFTER_S:
            projected = elapsed * total / done
            if projected > COMPUTE_BUDGET_S:
                raise RunTooLong(f"--vary: {keys}: this study would compute for about {math.ceil(projected)} s "
                                 f"({100 * done / total:.0f} % in {elapsed:.1f} s); one run computes for at most "
                                 f"{COMPUTE_BUDGET_S:g} s: {advice}")
        return True

    message = f"--vary: {keys}: stopped after {COMPUTE_BUDGET_S:g} s of computing; {advice}"
    try:
        with _Budget(COMPUTE_BUDGET_S, message):
            result = drain(study_steps(study, STUDY_CHUNK_POINTS), progress)
    finally:
        shown.end()
    return result
