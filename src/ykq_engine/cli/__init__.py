"""Command line ``ykq-engine``.

    ykq-engine sweep CASE.toml [--csv PATH|-] [--coupling-csv PATH|-] [--xlsx OUT.xlsx [--propel]]
    ykq-engine validate
    ykq-engine check CASE.toml
    ykq-engine contact WHEEL RAIL [--inclination auto] [--gauge-mm 1435] [--flange-back-mm 1360]
                      [--radius-mm 460] [--measuring-plane-mm 70] [--max-mm 15] [--step-mm 0.5]
                      [--csv PATH|-]
    ykq-engine study CASE.toml [--vary KEY=START:STOP:COUNT [--vary ...]] [--csv PATH|-] [--xlsx OUT.xlsx]
                     (without --vary: the study the case file keeps, [study])
    ykq-engine propel CASE.toml [--positions 101] [--forces 50] [--csv PATH|-]
                      [--radius-for Z] (the smallest radius of the S-curve that holds Z)
    ykq-engine report CASE.toml --pdf OUT.pdf
                     (the PDF report; its writer is the application's, ``ykq_gui.pdf_report``: the
                     console script ``ykq_launch.engine`` hands it to ``main``, the engine imports no Qt)

Exit status (each command's ``--help`` lists its own, ``EXIT_CODES``): 0 success; 1
``validate`` out of tolerance, or ``check`` and ``study``: a limit exceeded or a case (a study
point) not assessable, or ``propel``: a limit reached below propel.force_max_kN; 2 bad input or a file or standard
output that cannot be written (one line per problem on stderr, no traceback); 130 interrupted
(Ctrl-C, at any moment: the console script ``ykq_launch.engine`` catches it while the engine is
still being imported); 141 standard output closed by its reader (``ykq-engine sweep CASE | head``:
quiet, as a program killed by SIGPIPE). Text that came from the user is shown with its control
characters escaped (``io.safe_text.terminal``; a one-line message also with its line breaks,
``io.safe_text.single_line``) and a value at most ``io.safe_text.ECHO_CHARS`` long; CSV cells of user
text that a spreadsheet would take for a formula get a leading apostrophe
(``io.safe_text.csv_cell``), CSV records end with CR LF (``io.safe_text.csv_chunks``).

Output files are checked before anything is computed: an output that is an input (the case
file, a profile file it names; also through a symbolic link) or that two options both name is
refused, as is any target ``io.atomic.check_target`` refuses. Runs are bounded so that each
finishes in seconds (docs/files.md, "Input limits"): a study by ``cli.study.MAX_LOOPED_VALUES``,
``MAX_STUDY_WORK`` and ``MAX_STUDY_ROWS``, a workbook by ``cli.sweep.MAX_WORKBOOK_ROWS`` and
``cli.study.MAX_STUDY_WORKBOOK_ROWS``, any computation by ``cli.common.COMPUTE_BUDGET_S``. A run
that takes longer than ``cli.common.PROGRESS_AFTER_S`` shows its progress on standard error when
that is a terminal.

Here: the argument parser, the exit codes and ``main``. The commands are in ``cli.sweep``
(sweep, check, report, validate), ``cli.study``, ``cli.contact`` and ``cli.propel``, on what
they share in ``cli.common`` (output, progress, the time budget, the case file read, the output
files).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import signal
import sys
from collections.abc import Sequence
from typing import TYPE_CHECKING, NoReturn

from ..case import CaseError
from ..io.atomic import WriteError
from ..io.safe_text import shorten
from ..version import __version__
from .common import RunTooLong, _Budget, _error, _out, _OutputError, _print_problems
from .contact import _cmd_contact
from .propel import _cmd_propel
from .study import _cmd_study
from .sweep import PdfWriter, _cmd_check, _cmd_report, _cmd_sweep, _cmd_validate

if TYPE_CHECKING:
    from _typeshed import SupportsWrite


EXIT_INTERRUPTED = 130  # 128 + SIGINT
EXIT_BROKEN_PIPE = 141  # 128 + SIGPIPE


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> NoReturn:  # exit 2 with one line, no usage dump on stderr's first line
        _error(message)
        sys.exit(2)

    def _print_message(self, message: str, file: SupportsWrite[str] | None = None) -> None:
        """--help, --version: on standard output through ``_out``, so that a full or closed
        standard output is an error (exit 2), not a silent exit 0."""
        if not message:
            return
        if file is None or file is sys.stdout:
            _out(message)
        else:
            _error(message.rstrip("\n"))


# --------------------------------------------------------------------------------------------
# main
# --------------------------------------------------------------------------------------------

#: the exit codes every command shares, and each command's (its ``--help`` ends with them)
EXIT_CODES_COMMON = ("exit status: 2 bad input, or a file or standard output that cannot be written (one line\n"
                     "per problem on stderr); 130 interrupted (Ctrl-C); 141 standard output closed by its reader")


def _exit_codes(first: str) -> str:
    return f"exit status: {first};\n" + EXIT_CODES_COMMON[len("exit status: "):]


EXIT_CODES = {
    "sweep": _exit_codes("0 computed (whatever the verdict: 'check' judges it)"),
    "validate": _exit_codes("0 every cell of Table 4 within its tolerance, 1 a cell out of tolerance"),
    "check": _exit_codes("0 every coupling case passes, 1 a limit exceeded or a case not assessable"),
    "contact": _exit_codes("0 computed"),
    "study": _exit_codes("0 every coupling case passes at every study point, 1 a limit exceeded or a\n"
                         "speed not assessable at some study point (as 'check' judges a case)"),
    "propel": _exit_codes("0 every limit holds up to propel.force_max_kN in every layout and load state,\n"
                          "1 a limit reached below it (Z_max < propel.force_max_kN) or a point not assessable;\n"
                          "with --radius-for Z: 0 a radius in the range holds Z, 1 none does"),
}


def _interrupts_raise() -> object:
    """Ctrl-C raises KeyboardInterrupt from now on (caught by ``main``): the console script
    (``ykq_launch.engine``) exits at once with 130 while the engine is imported, then hands over.
    Returns the launcher's handler, or None (not started by the launcher)."""
    try:
        handler = signal.getsignal(signal.SIGINT)
        if getattr(handler, "ykq_while_importing", False):
            signal.signal(signal.SIGINT, signal.default_int_handler)
            return handler
    except (ValueError, OSError, AttributeError):  # not the main thread, or no SIGINT
        pass
    return None


def main(argv: Sequence[str] | None = None, pdf_writer: PdfWriter | None = None) -> int:
    """The command line; exit status as in the module's docstring, never a traceback.
    ``pdf_writer``: the writer of ``report`` (``_cmd_report``; the console script gives the
    application's)."""
    try:
        launcher = _interrupts_raise()
        try:
            return _main(argv, pdf_writer)
        finally:
            if launcher is not None:  # the command is done: Python's exit is not interrupted
                signal.signal(signal.SIGINT, signal.SIG_IGN)  # (a Python handler would be reset to the default)
    except KeyboardInterrupt:
        with contextlib.suppress(ValueError, OSError):
            signal.signal(signal.SIGINT, signal.SIG_IGN)  # a second Ctrl-C: the same exit
        expired = _Budget.active
        if expired is not None and expired.expired:  # the budget's interrupt came just after its block
            _error(expired.message)
            return 2
        _error("interrupted")
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        # the reader has gone: say nothing, and keep Python from complaining at exit
        try:
            devnull = os.open(os.devnull, os.O_WRONLY)
            os.dup2(devnull, sys.stdout.fileno())
        except (OSError, AttributeError, ValueError):
            pass
        return EXIT_BROKEN_PIPE
    except _OutputError as exc:
        _error(f"cannot write to standard output: {exc}")
        return 2


def _main(argv: Sequence[str] | None = None, pdf_writer: PdfWriter | None = None) -> int:
    parser = _Parser(prog="ykq-engine", description="Quasi-static curving: guiding force Y1 and "
                     "Y/Q of a two-axle wagon with buffing/draw-gear moments.")
    parser.add_argument("--version", action="version", version=f"ykq-engine {__version__}")
    sub = parser.add_subparsers(dest="command", parser_class=_Parser)
    parser.epilog = "each command's --help lists its exit status; every command: " + \
        EXIT_CODES_COMMON[len("exit status: "):]
    parser.formatter_class = argparse.RawDescriptionHelpFormatter
    p = sub.add_parser("sweep", help="compute a case file and print a Table-4-style table",
                       epilog=EXIT_CODES["sweep"], formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("case", help="case file (TOML)")
    p.add_argument("--csv", metavar="PATH", help="also write CSV (one row per case and speed); '-' for stdout only")
    p.add_argument("--coupling-csv", metavar="PATH", help="also write the coupling forces as CSV (one row per "
                   "coupling case: C_T, F, BG, M_TLC, F_c at the case's radius); '-' for stdout")
    p.add_argument("--xlsx", metavar="PATH", help="also write the Excel report")
    p.add_argument("--propel", action="store_true", help="with --xlsx: the workbook's S-curve sheet also where "
                   "the case's [propel] is the defaults (it is written where [propel] differs from them)")
    p.set_defaults(func=_cmd_sweep)
    v = sub.add_parser("validate", help="compare the engine with the paper's Table 4",
                       epilog=EXIT_CODES["validate"], formatter_class=argparse.RawDescriptionHelpFormatter)
    v.set_defaults(func=_cmd_validate)
    c = sub.add_parser("check", help="assess a case file against its limits (Nadal, Y/Q, Prud'homme); "
                       "exit 0 all pass, 1 a limit exceeded or not assessable, 2 bad input",
                       epilog=EXIT_CODES["check"], formatter_class=argparse.RawDescriptionHelpFormatter)
    c.add_argument("case", help="case file (TOML)")
    c.set_defaults(func=_cmd_check)
    g = sub.add_parser("contact", help="rigid contact geometry of a wheel and a rail profile: rolling radii, "
                       "their growth and the contact angles per lateral displacement, the flange angle and "
                       "the equivalent conicity", epilog=EXIT_CODES["contact"],
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    g.add_argument("wheel", help="wheel profile: a file (.whl, .prw, .csv, .toml) or the bundled S1002")
    g.add_argument("rail", help="rail profile: a file (.ban, .prr, .csv, .toml) or the bundled 60E1")
    g.add_argument("--inclination", default="auto", help="rail inclination: auto (1:40, or as it is where the "
                   "rail's file says it is inclined and its head is tilted), 1:20, 1:30, 1:40, 1:n, none, or "
                   "inclined (the rail profile is already inclined); default auto")
    g.add_argument("--gauge-mm", type=float, default=1435.0, help="track gauge [mm], default 1435")
    g.add_argument("--flange-back-mm", type=float, default=1360.0, help="flange-back distance [mm], default 1360")
    g.add_argument("--radius-mm", type=float, default=460.0, help="nominal rolling radius r0 [mm], default 460")
    g.add_argument("--measuring-plane-mm", type=float, default=70.0,
                   help="measuring plane from the flange back [mm], default 70")
    g.add_argument("--max-mm", type=float, default=15.0, help="displacements from -MAX to +MAX [mm], default 15")
    g.add_argument("--step-mm", type=float, default=0.5, help="step of the displacements [mm], default 0.5")
    g.add_argument("--csv", metavar="PATH", help="also write the table as CSV; '-' for stdout only")
    g.set_defaults(func=_cmd_contact)
    s = sub.add_parser("study", help="worst Y/Q flange, |sum Y| and Y1 over the speeds against one or two "
                       "swept inputs, with the margins and where a limit is crossed",
                       epilog=EXIT_CODES["study"], formatter_class=argparse.RawDescriptionHelpFormatter)
    s.add_argument("case", help="case file (TOML)")
    s.add_argument("--vary", metavar="KEY=START:STOP:COUNT", action="append",
                   help="a swept input, e.g. track.radius_m=100:350:51 or coupling[4].force_kN=0:400:41 (once "
                   "or twice); without it, the study the case file keeps ([study])")
    s.add_argument("--csv", metavar="PATH",
                   help="also write CSV (one row per study point and case); '-' for stdout only")
    s.add_argument("--xlsx", metavar="PATH", help="also write a workbook with the Study sheet and its chart")
    s.set_defaults(func=_cmd_study)
    propel_help = ("propelling through an S-curve ([propel]: two opposite curves, two intermediate "
                   "straights): Y/Q, |sum Y| and the buffer overlap margin of the wagon between two neighbours "
                   "at every station and compressive force, and Z_max, the largest force that holds everywhere, "
                   "for the empty and the loaded wagon; exit 0 every limit holds up to propel.force_max_kN, "
                   "1 a limit reached below it or not assessable, 2 bad input")
    pr = sub.add_parser("propel", help=propel_help, epilog=EXIT_CODES["propel"],
                        formatter_class=argparse.RawDescriptionHelpFormatter)
    pr.add_argument("case", help="case file (TOML)")
    pr.add_argument("--positions", type=int, default=101, help="stations of the wagon along each layout, "
                    "default 101")
    pr.add_argument("--forces", type=int, default=50, help="forces of the map from 0 to propel.force_max_kN, "
                    "default 50")
    pr.add_argument("--csv", metavar="PATH", help="also write the whole map as CSV (one row per load state, "
                    "layout, station and force); '-' for stdout only")
    pr.add_argument("--radius-for", type=float, metavar="Z", help="instead: the smallest radius of the S-curve "
                    "(both curves alike) that holds the compressive force Z [kN] on both layouts, with every "
                    "radius interval that holds (propel.radius_1_m's range in steps of 2 m); exit 0 a radius "
                    "holds, 1 none in the range")
    pr.set_defaults(func=_cmd_propel)
    report_help = ("write a PDF report of a case file, to check and sign: title block, inputs with units and "
                   "sources, the Y1 and Y/Q diagrams with the limits, the verdict of every coupling case, its "
                   "notes, a prepared / checked / approved block; exit 0 written, 2 bad input or the file cannot "
                   "be written")
    r = sub.add_parser("report", help=report_help, description=report_help)
    r.add_argument("case", help="case file (TOML)")
    r.add_argument("--pdf", metavar="PATH", required=True, help="the PDF file to write (A4)")
    r.add_argument("--propel", action="store_true", help="the S-curve section also where the case's [propel] is "
                   "the defaults (it is written where [propel] differs from them)")
    r.set_defaults(func=lambda a: _cmd_report(a, pdf_writer))
    args, extra = parser.parse_known_args(argv)
    if extra:
        parser.error("unrecognized arguments: " + " ".join(shorten(x) for x in extra))
    if args.command is None:
        parser.error("a command is needed: " + ", ".join(sub.choices) + " (ykq-engine --help)")
    try:
        status: int = args.func(args)  # the command's _cmd_* (argparse.Namespace: Any)
        return status
    except CaseError as exc:
        _print_problems(exc)
        return 2
    except (WriteError, ValueError, RunTooLong) as exc:
        _error(str(exc))
        return 2

