"""``ykq-engine propel`` (``cli``): propelling through an S-curve (``s_curve``): the map over
stations and compressive forces and Z_max, or with ``--radius-for`` the smallest radius of the
S-curve that holds a force; as text or CSV.
"""

from __future__ import annotations

import argparse
from collections.abc import Iterable

from ..case import Case
from ..io.safe_text import csv_chunks, csv_document
from .common import (
    COMPUTE_BUDGET_S,
    _Budget,
    _case_inputs,
    _one_line_texts,
    _out,
    _write_text_file,
    check_outputs,
    load_case_named,
)


def _cmd_propel(args: argparse.Namespace) -> int:
    from ..propelling.s_curve import csv_records, exit_code, propel, table_text
    for option, value, lo, hi in (("--positions", args.positions, 3, 1001), ("--forces", args.forces, 2, 501)):
        if not lo <= value <= hi:
            raise ValueError(f"{option} = {value}: must be between {lo} and {hi}")
    if args.radius_for is not None and not 0.0 <= args.radius_for <= 2000.0:
        raise ValueError(f"--radius-for = {args.radius_for:g}: must be between 0 and 2000 kN")
    outputs = [("--csv", args.csv)]
    check_outputs(outputs, _case_inputs(args.case))
    case = load_case_named(args.case)
    check_outputs(outputs, _case_inputs(args.case, case))
    case = _one_line_texts(case)
    if args.radius_for is not None:
        return _propel_radius_for(case, args)
    with _Budget(COMPUTE_BUDGET_S, f"stopped after {COMPUTE_BUDGET_S:g} s of computing: fewer --positions "
                 "or --forces"):
        result = propel(case, args.positions, args.forces)
    _text_or_csv(args.csv, table_text(result), csv_records(result))
    return exit_code(result)


def _text_or_csv(csv_path: str | None, text: str, records: Iterable[Iterable[object]]) -> None:
    """The table's CSV on stdout (``--csv -``), else its ``text`` and, with ``--csv FILE``, the
    CSV in FILE (``propel`` and ``propel --radius-for``)."""
    if csv_path == "-":
        _out(csv_document(records), escape=False)
    else:
        _out(text)
        if csv_path is not None:
            _write_text_file(csv_path, csv_chunks(records), "CSV")


def _propel_radius_for(case: Case, args: argparse.Namespace) -> int:
    """``propel --radius-for Z``: the radius scan (propelling.smallest_radius.radius_for_force), its text or CSV."""
    from ..propelling.smallest_radius import radius_csv_records, radius_exit_code, radius_for_force, radius_text
    with _Budget(COMPUTE_BUDGET_S, f"stopped after {COMPUTE_BUDGET_S:g} s of computing: fewer --positions"):
        scan = radius_for_force(case, args.radius_for, count=args.positions)
    _text_or_csv(args.csv, radius_text(scan), radius_csv_records(scan))
    return radius_exit_code(scan)
