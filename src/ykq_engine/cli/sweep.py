"""``ykq-engine sweep``, ``check``, ``report`` and ``validate`` (``cli``): one case over its
speeds, as the Table-4-style text table, the CSVs and the workbook (``sweep``), the verdict
(``check``) or the PDF report (``report``); and the engine beside the paper's Table 4
(``validate``).
"""

from __future__ import annotations

import argparse
import io
import math
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, SupportsFloat

import numpy as np

from .. import columns
from ..case import _MISSING, Case, CaseError, paper_case
from ..io.atomic import WriteError
from ..io.safe_text import csv_cell, csv_document, single_line
from ..problems import SIZE, Problem
from ..sweeping import SweepResult, sweep
from .common import (
    COMPUTE_BUDGET_S,
    _Budget,
    _case_inputs,
    _note,
    _one_line_texts,
    _out,
    _Progress,
    _unit,
    _write_text_file,
    _write_workbook,
    check_outputs,
    load_case_named,
    read_case_named,
)
from .study import _note_settings

if TYPE_CHECKING:
    from ..assessment import Verdict
    from ..table4 import Table4Check


#: the writer of ``ykq-engine report``: ``pdf_writer(result, path, verdict=, case_file=, defaulted=)``
#: returns the file written (``_cmd_report``)
PdfWriter = Callable[..., Path]

#: the CSV header: the coupling case's number and label, then the quantities of columns.CSV
CSV_COLUMNS = ("case", "label", *(q.key for q in columns.CSV), "load_state")
CASES_PER_BLOCK = 2  # Table 4 prints two coupling cases side by side
#: the quantities of the text table: those shown once per speed, then per coupling case
TEXT_COMMON = columns.common(columns.RESULTS)
TEXT_PER_CASE = columns.per_case(columns.RESULTS)
GAP = 4  # spaces after each coupling case's columns
#: the rows of a sweep's workbook (speeds x enabled coupling cases: Results, Assessment, Charts)
MAX_WORKBOOK_ROWS = 20_000


def _width(q: columns.Quantity) -> int:
    """Width of a text-table column: 9 for the common quantities, 7 dimensionless, else 8; at
    least one more than its header ("Y/Q(T4)": 8)."""
    return max(9 if q.common else 7 if q.unit == "-" else 8, len(q.short or q.symbol) + 1)


def _text(q: columns.Quantity, value: SupportsFloat | str, vmax_row: bool = False) -> str:
    """A cell of the text table; speeds compact ("2"), V_max with all its decimals."""
    if q is columns.SPEED and not vmax_row:
        return columns.format_compact(value, q.places)
    return q.format(value)


# --------------------------------------------------------------------------------------------
# sweep: the text table and the CSVs
# --------------------------------------------------------------------------------------------

def table_text(result: SweepResult) -> str:
    """Table-4-style text: V, F_cn, F_v, then Y1, Q_e, Q_i, Y/Q and position per coupling case,
    two cases per block as in the paper. The case name and the labels are single lines."""
    d = result.derived
    out = io.StringIO()
    out.write(f"{single_line(result.case.name)}\n")
    out.write(f"R = {result.case.track.radius_m:g} m, h = {d.cant_mm:g} mm, S = {d.overwidening_mm:g} mm, "
              f"sigma = {d.clearance_mm:g} mm, V_max = {d.vmax_kmh:.3f} km/h, p_c = {d.p_rope_m:.3f} m, "
              f"p_s = {d.p_secant_m:.3f} m, Q0 = {d.wheel_load_kN:g} kN; method {result.case.method.variant}\n")
    if not result.cases:
        out.write("no coupling case enabled\n")
        return out.getvalue()
    cases = result.cases
    vmax_row = result.vmax_index
    case_width = sum(_width(q) for q in TEXT_PER_CASE) + GAP
    for b in range(0, len(cases), CASES_PER_BLOCK):
        block = cases[b:b + CASES_PER_BLOCK]
        out.write("\n")
        head1 = "".join(f"{'':>{_width(q)}}" for q in TEXT_COMMON) + "".join(
            f"  {f'({c.number}) {single_line(c.label)}'[:case_width]:<{case_width}}" for c in block)
        head2 = "".join(f"{q.short or q.symbol:>{_width(q)}}" for q in TEXT_COMMON) + "".join(
            "  " + "".join(f"{q.short or q.symbol:>{_width(q)}}" for q in TEXT_PER_CASE) + " " * GAP for _ in block)
        head3 = "".join(f"{_unit(q):>{_width(q)}}" for q in TEXT_COMMON) + "".join(
            "  " + "".join(f"{_unit(q):>{_width(q)}}" for q in TEXT_PER_CASE) + " " * GAP for _ in block)
        out.write(head1.rstrip() + "\n" + head2.rstrip() + "\n" + head3.rstrip() + "\n")
        first = block[0]
        for k in range(result.speed_kmh.size):
            line = "".join(f"{_text(q, getattr(first, q.key)[k], k == vmax_row):>{_width(q)}}" for q in TEXT_COMMON)
            for c in block:
                line += "  " + "".join(f"{_text(q, getattr(c, q.key)[k]):>{_width(q)}}" for q in TEXT_PER_CASE)
                line += ("!" if not c.admissible[k] else " ") + " " * (GAP - 1)
            out.write(line.rstrip() + "\n")
    if any(not c.admissible.all() for c in cases):
        out.write("\n! not assessable: no single admissible contact state (ykq-engine check, CSV column message)\n")
    from ..assessment import assess
    v = assess(result)
    out.write(f"\nY/Q(T4) = |Y1|/Q: the paper's Table 4 quotient, shown as printed and not assessed; the verdict "
              f"judges {_YQ_FLANGE.symbol}, the flanging wheel's quotient\n")
    out.write(f"verdict: {v.verdict.upper()} (" + ", ".join(f"({c.number}) {c.verdict}" for c in v.cases) + ")\n")
    out.write(_worst_flange_line(v) + "\n")
    return out.getvalue()


_YQ_FLANGE = columns.QUANTITIES["YQ_flange"]


def _worst_flange_line(v: Verdict) -> str:
    """The largest Y/Q flange of every coupling case beside the verdict, and where the worst of
    them is (``assessment.Verdict``: the Nadal check carries it)."""
    values = [(c.number, c.checks[0]) for c in v.cases]
    have = [(n, k) for n, k in values if math.isfinite(k.value)]
    per_case = ", ".join(f"({n}) " + (_YQ_FLANGE.format(k.value) if math.isfinite(k.value) else "none")
                         for n, k in values)
    text = f"worst {_YQ_FLANGE.symbol}: {per_case}"
    if have:
        n, k = max(have, key=lambda nk: nk[1].value)
        load = f", {k.load_state} wagon" if len(v.load_states) > 1 else ""
        text += (f"; the largest ({n}) {_YQ_FLANGE.format(k.value)} at {columns.format_number(k.speed_kmh, 3)} km/h, "
                 f"{k.where}{load}")
    return (text + f"; limits Nadal {columns.format_number(v.nadal, 3)}, Y/Q {columns.format_number(v.yq_limit, 3)} "
            "(ykq-engine check for the margins and |sum Y| against Prud'homme)")


def _csv_records(result: SweepResult) -> Iterator[Sequence[object]]:
    # the twisted track's columns (columns.TWIST) after load_state, where twist.enabled
    twist = columns.TWIST if result.case.twist.enabled else ()
    yield CSV_COLUMNS + tuple(q.key for q in twist)
    for c in (c for r in result.load_results for c in r.cases):
        arrays = [[str(x) for x in getattr(c, q.key)] if q.is_text else [repr(x) for x in
                                                                          np.asarray(getattr(c, q.key), float).tolist()]
                  for q in (*columns.CSV, *twist)]
        label = csv_cell(c.label)
        n = len(columns.CSV)
        for k in range(c.speed_kmh.size):
            yield [c.number, label] + [a[k] for a in arrays[:n]] + [c.load_state] + [a[k] for a in arrays[n:]]


def csv_text(result: SweepResult) -> str:
    """One row per coupling case and speed, full precision (repr of the floats); the empty
    wagon's rows, then the loaded wagon's where the case gives a payload (column load_state)."""
    return csv_document(_csv_records(result))


#: the coupling CSV (``--coupling-csv``): one row per coupling case, its inputs of the coupling
#: forces, then the forces at the case's radius (columns.COUPLING_CSV)
COUPLING_CSV_INPUTS = ("enabled", "force_from", "tightening", "tightening_mm", "train_force_kN",
                       "compression_mm", "force_kN", "bg_m")
COUPLING_CSV_COLUMNS = ("case", "label", "coupling_model", *(f"input_{n}" for n in COUPLING_CSV_INPUTS),
                        "radius_m", *(q.key for q in columns.COUPLING_CSV))


def coupling_csv_text(result: SweepResult) -> str:
    """One row per coupling case (enabled or not): the inputs of its coupling forces and the
    forces at the case's radius (``coupling.loads.loads``), full precision; an empty cell where an
    input is not set (bg_m: the geometric lever) or a force has no value (n/a in the geometry)."""
    case, loads = result.case, result.derived.coupling

    def cell(x: SupportsFloat | str | None) -> str:
        if x is None:
            return ""
        if isinstance(x, bool):
            return str(x).lower()
        if isinstance(x, str):
            return csv_cell(x)
        x = float(x)
        return repr(x) if math.isfinite(x) else ""

    records: list[list[object]] = [list(COUPLING_CSV_COLUMNS)]
    for i, c in enumerate(case.couplings):
        records.append([i + 1, csv_cell(c.label), case.method.coupling_model]
                       + [cell(getattr(c, n)) for n in COUPLING_CSV_INPUTS] + [cell(case.track.radius_m)]
                       + [cell(loads.quantity(q.key)[i]) for q in columns.COUPLING_CSV])
    return csv_document(records)


# --------------------------------------------------------------------------------------------
# the commands: sweep, report, validate, check
# --------------------------------------------------------------------------------------------

def _cmd_sweep(args: argparse.Namespace) -> int:
    if args.xlsx == "-":
        raise WriteError("cannot write the workbook to standard output: --xlsx needs a file name")
    if args.csv == "-" and args.coupling_csv == "-":
        raise WriteError("only one of --csv and --coupling-csv can go to standard output")
    if args.propel and args.xlsx is None:
        raise WriteError("--propel puts the S-curve into the workbook: it needs --xlsx OUT.xlsx")
    outputs = [("--csv", args.csv), ("--coupling-csv", args.coupling_csv), ("--xlsx", args.xlsx)]
    check_outputs(outputs, _case_inputs(args.case))
    case = load_case_named(args.case)
    check_outputs(outputs, _case_inputs(args.case, case))
    _note_settings(case, args.case)
    if args.xlsx is not None:
        _check_workbook_rows(case)
    result = _timed_sweep(case)
    if args.csv == "-":
        _out(csv_text(result), escape=False)
    elif args.coupling_csv == "-":
        _out(coupling_csv_text(result), escape=False)
    else:
        _out(table_text(result))
    for option, text, what in ((args.csv, csv_text, "CSV"), (args.coupling_csv, coupling_csv_text, "coupling CSV")):
        if option is not None and option != "-":
            _write_text_file(option, [text(result)], what)
    if args.xlsx is not None:
        from ..io.workbook import write_workbook, write_workbook_with_s_curve
        _write_workbook(write_workbook_with_s_curve if args.propel else write_workbook, result, args.xlsx, args.case)
    return 0


def _cmd_report(args: argparse.Namespace, pdf_writer: PdfWriter | None) -> int:
    """The PDF report: ``pdf_writer(result, path, verdict=, case_file=, defaulted=)`` writes it
    (``ykq_gui.pdf_report.write_pdf``, given by the console script) and returns the file."""
    if pdf_writer is None:
        raise WriteError("the PDF report is written by the application's PDF writer (PySide6): run it as "
                         "the ykq-engine command (the console script), not as a module of the engine")
    if args.pdf == "-":
        raise WriteError("cannot write the PDF report to standard output: --pdf needs a file name")
    outputs = [("--pdf", args.pdf)]
    check_outputs(outputs, _case_inputs(args.case))
    case, defaulted = read_case_named(args.case)
    check_outputs(outputs, _case_inputs(args.case, case))
    _note_settings(case, args.case)
    result = _timed_sweep(case)
    from ..assessment import assess
    verdict = assess(result)
    progress = _Progress("writing the PDF report")
    progress.note("writing the PDF report ...")
    try:
        written = pdf_writer(result, args.pdf, verdict=verdict, case_file=args.case, defaulted=defaulted,
                             **({"s_curve": True} if args.propel else {}))
    finally:
        progress.end()
    _note(f"PDF report written to {written}")
    return 0


def _timed_sweep(case: Case) -> SweepResult:
    """``sweep(case)`` within ``COMPUTE_BUDGET_S``."""
    n_cases = sum(1 for c in case.couplings if c.enabled)
    message = (f"stopped after {COMPUTE_BUDGET_S:g} s of computing: this case ({n_cases} coupling cases; "
               f"speed.step_kmh = {case.speed.step_kmh:g}, wagon.pitch_m = {case.wagon.pitch_m:g}) takes longer than "
               f"one run may compute; a larger speed.step_kmh or fewer coupling cases")
    with _Budget(COMPUTE_BUDGET_S, message):
        result = sweep(case)
    return result


def _check_workbook_rows(case: Case) -> None:
    """A sweep's workbook holds a row per speed and enabled coupling case (Results,
    Assessment, the charts' data): at most ``MAX_WORKBOOK_ROWS``."""
    from ..derived import speeds_kmh
    from ..validation import check_and_derive
    d = check_and_derive(case)
    n_speeds = speeds_kmh(case, d.vmax_kmh).size
    n_cases = sum(1 for c in case.couplings if c.enabled)
    rows = n_speeds * n_cases
    if rows > MAX_WORKBOOK_ROWS:
        raise CaseError([Problem("--xlsx", _MISSING, f"the workbook would hold {rows} rows ({n_speeds} speeds x "
                                 f"{n_cases} coupling cases); at most {MAX_WORKBOOK_ROWS}: take a larger "
                                 "speed.step_kmh or fewer coupling cases, or write --csv (no limit)", SIZE)])


def comparison_text(check: Table4Check) -> str:
    """Table 4 beside the engine: per column paper, engine and difference; * marks a misprint
    (compared with its corrected value), ! a cell out of tolerance."""
    from .. import table4
    cells = {(c.case, c.quantity, c.speed_kmh): c for c in check.cells}
    speeds = sorted({c.speed_kmh for c in check.cells})
    blocks: list[tuple[str, int | None, tuple[columns.Quantity, ...]]] = [("lateral forces", None, table4.COMMON)]
    blocks += [(f"coupling case ({n})", n, table4.PER_CASE) for n in table4.CASES]
    out = io.StringIO()
    for title, case, quantities in blocks:
        shown = [q for q in quantities if speeds and (case, q.key, speeds[0]) in cells]
        if not shown:
            continue
        out.write(f"\nTable 4, {title}: paper / engine / difference\n")
        out.write(f"{'V':>8}" + "".join(f"  {q.header:>25}" for q in shown) + "\n")
        for v in speeds:
            line = f"{columns.format_compact(v, columns.SPEED.places):>8}"
            for q in shown:
                c = cells[(case, q.key, v)]
                mark = ("*" if c.misprint else " ") + ("!" if not c.ok else " ")
                line += f"  {q.format(c.paper):>8}{q.format(c.engine):>8}{c.error:>+8.4f}{mark}"
            out.write(line.rstrip() + "\n")
    out.write("\n* misprint in the paper, compared with its corrected value "
              "(data/table4_misprints.csv); ! out of tolerance (0.002 kN, 0.002 for Y/Q)\n")
    for p in check.problems:
        out.write(p + "\n")
    out.write(check.summary() + "\n")
    return out.getvalue()


def _cmd_validate(args: argparse.Namespace) -> int:
    from ..table4 import compare_table4
    check = compare_table4(sweep(paper_case()))
    _out(comparison_text(check))
    return 0 if check.ok else 1


def _cmd_check(args: argparse.Namespace) -> int:
    from ..assessment import assess, verdict_text
    check_outputs([], _case_inputs(args.case))
    case = load_case_named(args.case)
    _note_settings(case, args.case)
    case = _one_line_texts(case)
    result = _timed_sweep(case)
    verdict = assess(result)
    _out(verdict_text(verdict, case, result.derived))
    return verdict.exit_code
