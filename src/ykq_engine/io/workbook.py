"""Excel report of a sweep: the paper's Table 4 layout, the inputs and two native charts.

One function for the CLI (``ykq-engine sweep CASE.toml --xlsx OUT.xlsx``) and the GUI
(File -> Export Excel)::

    from ykq_engine.io.workbook import write_workbook
    write_workbook(result, "out.xlsx", case_file="my.toml")

Sheets
------
``Results``  row 1: the case name; rows 2-3: the header of Table 4 (V, note, F_cn, F_v merged
             over both rows, then per coupling case a merged row-2 header "(n) label" over
             the five columns Y1, Q_e, Q_i, Y/Q, position of row 3); data from row 4, one row
             per speed. Column A holds V (always a number); column B says "= V_max" on the
             V_max row. Panes are frozen at C4.
``Verdict``  the verdict of every coupling case, its limits (the EN 14363 radius rule) and notes;
             where twist.enabled also the twisted-track checks, each case's limiting twist,
             "the twisted track governs", the verdict line as ``ykq-engine check`` prints it
             and what the twisted track rests on (docs/method.md, "Twisted track").
``Assessment`` per coupling case and speed the contact state, wheel forces and Y/Q flange.
``Twisted track`` where twist.enabled only: per coupling case and speed the twisted track's
             quantities (columns.TWIST), laid out and printed as Assessment.
``Inputs``   every input, the derived values and the profile points (``io.workbook_inputs``).
``Contact``  with a wheel/rail pair only: its contact table (``io.workbook_inputs``).
``Charts``   Y1, Y/Q (T4) and Y/Q flange (with its limits) against V, native scatter charts
             referring to ``Results`` and ``Assessment``; where twist.enabled, on a second page,
             Y/Q twist with its limit (from ``Twisted track``).

Printed (A4, the header rows repeated): every text wraps in its cells and the rows are as tall
as it needs, so nothing is cut (``io.workbook_cells.fit_row``: LibreOffice does not grow an xlsx's
rows itself).

The sheet ``S-curve`` follows Charts where the case's [propel] differs from the defaults
(``write_workbook_with_s_curve``: whatever it is): propelling through an S-curve
(``io.workbook_s_curve``): the layouts, the [propel] inputs, Z_max per load state and layout, the
chart of Y/Q against Z and the stations at Z_max.

Text that came from the user (case name, labels, file names, profile name) is always a text
cell, also when it starts with = + - @ (never a formula). The file is written atomically
(``io.atomic.write_atomic``): an existing workbook stays intact until the new one is complete;
failures raise ``io.atomic.WriteError`` naming the file. The cells, styles and saving are
``io.workbook_cells``'s, shared with the study's workbook (``io.workbook_study``).

Pure numerics and openpyxl: no Qt.
"""

from __future__ import annotations

import datetime as _dt
import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from openpyxl import Workbook
from openpyxl.cell.cell import ILLEGAL_CHARACTERS_RE
from openpyxl.chart import Reference, ScatterChart, Series
from openpyxl.styles import Alignment, Font
from openpyxl.utils import get_column_letter
from openpyxl.worksheet.pagebreak import Break

from .. import columns, twist
from ..assessment import FAIL, NOT_ASSESSABLE, PASS, assess
from ..case import Case
from ..limits import EN14363_MIN_RADIUS_M, EN14363_RULE, limit_values
from ..version import __version__
from . import workbook_cells as wc, workbook_inputs, workbook_s_curve
from .atomic import StrPath

if TYPE_CHECKING:
    from openpyxl.worksheet.worksheet import Worksheet

    from ..assessment import CaseVerdict, Verdict
    from ..propelling.s_curve import PropelResult
    from ..sweeping import CaseResult, SweepResult
    from ..twist_limit import LimitingTwist

__all__ = [
    "RESULTS_SHEET", "VERDICT_SHEET", "ASSESSMENT_SHEET", "TWIST_SHEET", "CHARTS_SHEET", "TITLE_ROW", "CASE_HEADER_ROW",
    "COLUMN_HEADER_ROW", "FIRST_DATA_ROW", "V_COLUMN", "NOTE_COLUMN", "COMMON_COLUMNS", "F_CN_COLUMN",
    "F_V_COLUMN", "FIRST_BLOCK_COLUMN", "BLOCK_COLUMNS", "VMAX_NOTE",
    "case_header", "block_column", "build_workbook", "write_workbook",
]

RESULTS_SHEET = "Results"
VERDICT_SHEET = "Verdict"  # the verdict block again, for printing (Results prints Table 4)
ASSESSMENT_SHEET = "Assessment"
CHARTS_SHEET = "Charts"

TITLE_ROW = 1          # the case name
CASE_HEADER_ROW = 2    # merged "(n) label" over each block
COLUMN_HEADER_ROW = 3  # Y1 [kN], Q_e [kN], ...
FIRST_DATA_ROW = 4

#: the quantities of the Results sheet (columns.RESULTS): V, then the note, then the other
#: quantities shown once per speed, then one block per coupling case
_COMMON = columns.common(columns.RESULTS)
_PER_CASE = columns.per_case(columns.RESULTS)
assert _COMMON[0] is columns.SPEED

V_COLUMN = 1           # A
NOTE_COLUMN = 2        # B: "= V_max"
#: the columns of the quantities shown once per speed, after the note: C (F_cn), D (F_v)
COMMON_COLUMNS = {q.key: NOTE_COLUMN + j for j, q in enumerate(_COMMON[1:], 1)}
F_CN_COLUMN = COMMON_COLUMNS["F_cn_kN"]  # C
F_V_COLUMN = COMMON_COLUMNS["F_v_kN"]    # D
FIRST_BLOCK_COLUMN = NOTE_COLUMN + len(_COMMON)  # E: first coupling case

#: per coupling case: (attribute of CaseResult, header, kind)
BLOCK_COLUMNS = tuple((q.key, q.header, "text" if q.is_text else "number") for q in _PER_CASE)

CASES_PER_PAGE = 2  # printed Results: two coupling cases per page, as Table 4
VMAX_NOTE = "= V_max"


# ---------------------------------------------------------------------------------------------
# Results

def case_header(case_result: CaseResult) -> str:
    """The merged header of a coupling case, as the paper names it: "(2) no initial screw
    tightening"."""
    return f"({case_result.number}) {case_result.label}"


def block_column(index: int, attribute: str) -> int:
    """1-based column of ``attribute`` (e.g. "Y1_kN") of the ``index``-th (0-based) case block
    on the Results sheet."""
    names = [a for a, _, _ in BLOCK_COLUMNS]
    return FIRST_BLOCK_COLUMN + index * len(BLOCK_COLUMNS) + names.index(attribute)


def _width(q: columns.Quantity) -> float:
    """Column width in characters: 7.5 for dimensionless and text quantities, else 8.5; a number's
    header fits in three wrapped lines ("Y/Q (T4) = |Y1|/Q [-]": 9.5)."""
    base = 7.5 if q.is_text or q.unit == "-" else 8.5
    return base if q.is_text else wc.header_width(q.header, base, 3)


def _results_sheet(ws: Worksheet, result: SweepResult) -> None:
    cases = list(result.cases)
    v = np.asarray(result.speed_kmh, dtype=float)
    n = v.size
    wc.text(ws, TITLE_ROW, 1, result.case.name, font=Font(bold=True, size=12))
    wc.text(ws, TITLE_ROW, FIRST_BLOCK_COLUMN, method_line(result.case), font=Font(italic=True))
    ws.row_dimensions[TITLE_ROW].height = 20

    head = dict(font=wc.BOLD, fill=wc.HEADER_FILL, border=wc.BOX, alignment=wc.CENTER_WRAP)
    fixed = ((V_COLUMN, columns.SPEED.header), (NOTE_COLUMN, "note"),
             *((COMMON_COLUMNS[q.key], q.header) for q in _COMMON[1:]))
    for col, text in fixed:
        wc.text(ws, CASE_HEADER_ROW, col, text, **head)
        wc.style_cell(ws.cell(row=COLUMN_HEADER_ROW, column=col), fill=wc.HEADER_FILL, border=wc.BOX)
        ws.merge_cells(start_row=CASE_HEADER_ROW, start_column=col,
                       end_row=COLUMN_HEADER_ROW, end_column=col)

    width = len(BLOCK_COLUMNS)
    for k, cr in enumerate(cases):
        first = FIRST_BLOCK_COLUMN + k * width
        wc.text(ws, CASE_HEADER_ROW, first, case_header(cr), **head)
        for j in range(1, width):
            wc.style_cell(ws.cell(row=CASE_HEADER_ROW, column=first + j), fill=wc.HEADER_FILL, border=wc.BOX)
        ws.merge_cells(start_row=CASE_HEADER_ROW, start_column=first,
                       end_row=CASE_HEADER_ROW, end_column=first + width - 1)
        for j, (_, text, _) in enumerate(BLOCK_COLUMNS):
            wc.text(ws, COLUMN_HEADER_ROW, first + j, text, **head)

    vmax_row = result.vmax_index
    first_cr = cases[0] if cases else None
    for i in range(n):
        r = FIRST_DATA_ROW + i
        wc.number(ws, r, V_COLUMN, v[i], columns.SPEED.number_format, border=wc.BOX)
        note = ws.cell(row=r, column=NOTE_COLUMN)
        wc.style_cell(note, border=wc.BOX)
        if i == vmax_row:
            wc.text(ws, r, NOTE_COLUMN, VMAX_NOTE, font=wc.BOLD)
            ws.cell(row=r, column=V_COLUMN).font = wc.BOLD
        if first_cr is not None:
            for q in _COMMON[1:]:
                wc.number(ws, r, COMMON_COLUMNS[q.key], getattr(first_cr, q.key)[i], q.number_format, border=wc.BOX)
        for k, cr in enumerate(cases):
            for j, q in enumerate(_PER_CASE):
                col = FIRST_BLOCK_COLUMN + k * width + j
                x = getattr(cr, q.key)[i]
                if q.is_text:
                    wc.text(ws, r, col, x, border=wc.BOX, alignment=Alignment(horizontal="center"))
                else:
                    wc.number(ws, r, col, x, q.number_format, border=wc.BOX)
    if not cases:
        wc.text(ws, FIRST_DATA_ROW + n + 1, 1, "no coupling case is enabled: nothing was computed")

    # widths (in characters) and the header height: the case headers wrap
    widths = {V_COLUMN: 9, NOTE_COLUMN: 8, **{COMMON_COLUMNS[q.key]: 9.5 for q in _COMMON[1:]}}
    block_widths = tuple(_width(q) for q in _PER_CASE)
    for k in range(len(cases)):
        for j, w in enumerate(block_widths):
            widths[FIRST_BLOCK_COLUMN + k * width + j] = w
    for col, w in widths.items():
        ws.column_dimensions[get_column_letter(col)].width = w
    block_chars = sum(block_widths) * 1.1
    lines = max([1] + [math.ceil(len(case_header(cr)) / block_chars) for cr in cases])
    ws.row_dimensions[CASE_HEADER_ROW].height = lines * 15 + 4
    ws.row_dimensions[COLUMN_HEADER_ROW].height = 17
    heads = [q.header for q in _PER_CASE]
    # a header wraps ("Y/Q (T4) = |Y1|/Q [-]": 3 lines)
    if any(wc.text_lines(h, w) > 1 for h, w in zip(heads, block_widths, strict=True)):
        wc.fit_row(ws, COLUMN_HEADER_ROW, zip(heads, block_widths, strict=True), line_pt=13)
    if cases:  # below the table, with the widths set: the row heights follow them
        _verdict_block(ws, result, FIRST_DATA_ROW + n + 1)

    ws.freeze_panes = ws.cell(row=FIRST_DATA_ROW, column=F_CN_COLUMN).coordinate  # C4
    # printed as the paper prints Table 4: V, F_cn, F_v and two cases per landscape page, the
    # columns V...F_v and the header rows repeated on every page
    wc.print_setup(ws, f"{CASE_HEADER_ROW}:{COLUMN_HEADER_ROW}", fit_width=False)
    ws.print_title_cols = f"A:{get_column_letter(FIRST_BLOCK_COLUMN - 1)}"
    ws.page_setup.scale = 80
    last_col = max(FIRST_BLOCK_COLUMN - 1, FIRST_BLOCK_COLUMN + len(cases) * width - 1)
    # printed: Table 4 only (the repeated columns A:D would cut the verdict block in two); the
    # verdict block prints on its own sheet, VERDICT_SHEET
    ws.print_area = f"A{CASE_HEADER_ROW}:{get_column_letter(last_col)}{max(COLUMN_HEADER_ROW, FIRST_DATA_ROW + n - 1)}"
    for k in range(CASES_PER_PAGE, len(cases), CASES_PER_PAGE):
        ws.col_breaks.append(Break(id=FIRST_BLOCK_COLUMN - 1 + k * width))


def method_line(case: Case, radius: bool = True) -> str:
    """The method variant, wind direction and (``radius``: not in a study that sweeps it) the
    radius, for the Results, Assessment and Study headers."""
    m = case.method
    what = {"paper": "paper (reproduces Table 4)", "consistent": "consistent (the printed equations)"}
    return (f"method {what.get(m.variant, m.variant + ' switches')}; wind {case.track.wind_direction}"
            + (f"; R = {case.track.radius_m:g} m" if radius else ""))


#: the verdict block (below the Results table): per coupling case a title row, then one row per
#: limit in these columns, each (first column, last column) merged so that the texts fit
_VERDICT_COLUMNS = (("limit", 1, 2), ("quantity", 3, 4), ("largest", 5, 5), ("at V [km/h]", 6, 6),
                    ("where", 7, 9), ("limit value", 10, 10), ("margin", 11, 11), ("result", 12, 12))

#: the Assessment sheet's rows
ASSESSMENT_NOTE_ROW = 2
ASSESSMENT_CASE_ROW = 3
ASSESSMENT_COLUMN_ROW = 4
ASSESSMENT_FIRST_DATA_ROW = 5

_SIGN_NOTE = ("Y/Q: the flanging wheel's flange-climb quotient (lateral force of the track on the wheel over its "
              "load, positive when it presses the flange against its rail); sum Y: the lateral force on an axle, "
              "y towards the curve exterior; margin = limit - largest value (< 0: exceeded).")



def _verdict_block(ws: Worksheet, result: SweepResult, row: int) -> int:
    """The verdict of every coupling case (``assessment.assess``): failing cells red, passing
    green, not assessable grey; every text wraps in its cells, the rows as tall as it needs
    (the widths of ``ws`` set before). Returns the last row written."""
    v = assess(result)
    fills = {PASS: wc.PASS_FILL, FAIL: wc.FAIL_FILL, NOT_ASSESSABLE: wc.GREY_FILL}
    last_col = _VERDICT_COLUMNS[-1][2]
    wide = wc.span_chars(ws, 1, last_col)

    def line(text: str, **style: Any) -> None:  # a text over the whole table, as tall as it wraps
        nonlocal row
        row += 1
        wc.merged_text(ws, row, 1, last_col, text, **{"alignment": wc.TOP_WRAP, **style})
        wc.fit_row(ws, row, [(text, wide)])

    wc.merged_text(ws, row, 1, 3, f"Verdict: {v.verdict.upper()}", font=Font(bold=True, size=12),
                   fill=fills[v.verdict], alignment=Alignment(vertical="top"))
    wc.merged_text(ws, row, 4, last_col, _SIGN_NOTE, font=wc.GREY_FONT, alignment=wc.TOP_WRAP)
    wc.fit_row(ws, row, [(_SIGN_NOTE, wc.span_chars(ws, 4, last_col))], minimum_pt=20)
    head = dict(font=wc.BOLD, fill=wc.HEADER_FILL, border=wc.BOX, alignment=wc.CENTER_WRAP)
    row += 1
    for name, first, last in _VERDICT_COLUMNS:
        wc.merged_text(ws, row, first, last, name, **head)
    wc.fit_row(ws, row, [(name, wc.span_chars(ws, first, last)) for name, first, last in _VERDICT_COLUMNS], line_pt=13)
    wrap = Alignment(vertical="center", wrap_text=True)
    middle = Alignment(vertical="center")
    for cv in v.cases:
        line(f"({cv.number}) {cv.label}: {cv.verdict}", font=wc.BOLD, fill=fills[cv.verdict], border=wc.BOX)
        for check in cv.checks:
            row += 1
            fill = wc.FAIL_FILL if not check.passed and math.isfinite(check.value) else None
            where = check.where + (f", {check.load_state} wagon" if len(v.load_states) > 1 else "")
            texts = ((1, 2, check.name), (3, 4, check.quantity), (7, 9, where))
            for first, last, text in texts:
                wc.merged_text(ws, row, first, last, text, border=wc.BOX, alignment=wrap)
            wc.number(ws, row, 5, check.value, border=wc.BOX, fill=fill, alignment=middle)
            wc.number(ws, row, 6, check.speed_kmh, border=wc.BOX, alignment=middle)
            wc.number(ws, row, 10, check.limit, border=wc.BOX, alignment=middle)
            wc.number(ws, row, 11, check.margin, border=wc.BOX, fill=fill, alignment=middle)
            wc.text(ws, row, 12, "pass" if check.passed else ("fail" if fill else NOT_ASSESSABLE), border=wc.BOX,
                    fill=fill or (wc.PASS_FILL if check.passed else wc.GREY_FILL), alignment=wrap)
            wc.fit_row(ws, row, [(t, wc.span_chars(ws, a, b)) for a, b, t in texts])
        if cv.n_not_assessable:
            assert cv.first_not_assessable is not None  # set whenever a point is not assessable
            speed, message = cv.first_not_assessable
            line(f"not assessable at {cv.n_not_assessable} of {cv.n_points} speeds (no admissible contact state), "
                 f"first at {speed:g} km/h: {message}", font=wc.GREY_FONT, fill=wc.GREY_FILL, border=wc.BOX)
        if cv.n_several:
            line(f"several admissible contact states at {cv.n_several} of {cv.n_points} speeds (hysteresis): the "
                 "worse is assessed", font=wc.GREY_FONT, border=wc.BOX)
        for text in _case_twist_lines(cv):
            line(text, font=wc.BOLD if text == TWIST_GOVERNS else None, border=wc.BOX)
    if v.twist is not None:
        line(twist_verdict_line(v), font=wc.BOLD, fill=fills[v.verdict])
        for text in twist_summary_lines(v):
            line(text, font=wc.GREY_FONT)
    line(f"Nadal's limit {v.nadal:.3f}: flange angle {v.flange_angle_deg:.2f} deg, {v.flange_angle_source}; "
         f"assessed: {' and '.join(v.load_states)} wagon, every speed from 0 to V_max (every 0.25 km/h, refined at "
         "the maxima), every admissible contact state", font=wc.GREY_FONT)
    below = result.case.track.radius_m < EN14363_MIN_RADIUS_M
    line(f"Y/Q limit {v.yq_limit:.3f}: {EN14363_RULE} only"
         + (f"; applied as given at R = {result.case.track.radius_m:g} m" if below else ""), font=wc.GREY_FONT)
    for note in v.notes:
        line(f"Note: {note}", font=wc.GREY_FONT)
    return row


#: the line of a coupling case whose highest utilisation is a twisted-track check (as
#: ``ykq-engine check`` prints it)
TWIST_GOVERNS = "the twisted track governs"


def _per_mille(x: float) -> str:
    return "not reached" if math.isnan(x) else f"{columns.format_number(x, 3)} \u2030"


def limiting_twist_text(lt: LimitingTwist) -> str:
    """The limiting twist of a coupling case (``twist_limit.LimitingTwist``) as ``ykq-engine check``
    words it: "limiting twist: twisted Y/Q reaches its limit at 3.800 \u2030, dQ/Q0 at 9.957 \u2030
    (empty wagon)"."""
    yq = _per_mille(lt.yq_per_mille) + (f" ({lt.yq_reason})" if lt.yq_reason else "")
    return (f"limiting twist: twisted Y/Q reaches its limit at {yq}, dQ/Q0 at {_per_mille(lt.unloading_per_mille)} "
            f"({lt.load_state} wagon)")


def _case_twist_lines(cv: CaseVerdict) -> list[str]:
    """Below a coupling case's checks, where twist.enabled: its limiting twist and, where a
    twisted-track check has its highest utilisation, TWIST_GOVERNS."""
    out = []
    if cv.limiting_twist is not None:
        out.append(limiting_twist_text(cv.limiting_twist))
    if cv.twist_governs and cv.verdict != NOT_ASSESSABLE:
        out.append(TWIST_GOVERNS)
    return out


def twist_verdict_line(v: Verdict) -> str:
    """The verdict's last line as ``ykq-engine check`` prints it with the twisted track: "verdict:
    FAIL (3 of 4 coupling cases pass); the twisted track exceeds its limits in (4)"."""
    n_pass = sum(c.verdict == PASS for c in v.cases)
    exceeded = ", ".join(f"({n})" for n in v.twist_exceeded)
    return (f"verdict: {v.verdict.upper()} ({n_pass} of {len(v.cases)} coupling cases pass)"
            + ("; the twisted track governs" if v.twist_governs else "")
            + (f"; the twisted track exceeds its limits in {exceeded}" if exceeded else ""))


def twist_summary_lines(v: Verdict) -> list[str]:
    """What the twisted-track checks rest on (``assessment.TwistSummary``): the twist and its
    source, k_t (or the measured dQ/Q0 it comes from), dQ_t, the limits with their sources."""
    t = v.twist
    assert t is not None, "twist_summary_lines: a verdict of the twisted track (twist.enabled)"
    f = columns.format_number
    ratios = ", ".join(f"{f(x, 3)} ({s})" for x, s in zip(t.unloading_ratio, v.load_states, strict=True))
    return [f"Twisted track: twist {f(t.twist_per_mille, 3)} \u2030 ({t.twist_source}); twist stiffness k_t = "
            f"{f(t.stiffness_kN_per_mille, 3)} kN/\u2030 ({t.stiffness_source}); dQ_t = {f(t.unloading_kN, 3)} kN on "
            f"axle 1 exterior and axle 2 interior, dQ_t/Q0 = {ratios}",
            f"Twisted-track limits: Y/Q {f(t.yq_limit, 3)} ({t.yq_limit_source}); flanging-wheel dQ/Q0 "
            f"{columns.format_compact(t.unloading_limit, 3)} (twist.unloading_limit; UIC 530-2 / EN 14363: 0.6)"]


#: the Verdict sheet's column widths (A ... L): "where" (G:I) holds "axle 2 interior wheel, rear
#: end angled, secant" on one line
_VERDICT_WIDTHS = (9, 8, 9.5, 9.5, 8.5, 8.5, 14, 14, 14, 8.5, 8.5, 9)


def _verdict_sheet(ws: Worksheet, result: SweepResult) -> None:
    """The verdict block on a sheet of its own, printed on landscape A4 pages fitted to the
    width (one page for a few coupling cases)."""
    for col, w in zip("ABCDEFGHIJKL", _VERDICT_WIDTHS, strict=True):
        ws.column_dimensions[col].width = w
    wc.text(ws, TITLE_ROW, 1, result.case.name, font=Font(bold=True, size=12))
    wc.text(ws, TITLE_ROW + 1, 1, method_line(result.case), font=wc.GREY_FONT)
    if not result.cases:
        wc.text(ws, TITLE_ROW + 3, 1, "no coupling case is enabled: nothing was computed")
        return
    last = _verdict_block(ws, result, TITLE_ROW + 3)
    wc.print_setup(ws, pages_down=1 if len(result.cases) <= 6 else 0)
    ws.print_area = f"A1:L{last}"


# ---------------------------------------------------------------------------------------------
# Assessment

#: the sheet of the twisted track's quantities (columns.TWIST), where twist.enabled
TWIST_SHEET = "Twisted track"

#: printable width of a landscape A4 page at the sheet margins (0.5 in each side), mm; and the
#: width of one character of column width as LibreOffice 7.4 prints it at 100 %, mm (measured
#: on its print of the Assessment sheet)
_LANDSCAPE_MM = 297.0 - 2 * 12.7
_CHAR_MM = 2.5


def _assessment_sheet(ws: Worksheet, result: SweepResult, twisted: bool = False) -> None:
    """Per coupling case and speed: the contact state, the four wheel forces, the assessment
    quotient and |sum Y| of both axles (columns.ASSESSMENT_SHEET); ``twisted``: the twisted
    track's quantities instead (columns.TWIST, the sheet TWIST_SHEET). Cells beyond a limit are
    red; a speed without a single admissible contact state is grey, with the engine's message
    (on twisted track: its own contact state; the unloading dQ/Q0 is the wheel loads' alone).
    Printed one coupling case per landscape page: the case name and the notes head every block
    (merged over it), and rows 1-4 and column A repeat on every page."""
    cases = list(result.cases)
    qs = columns.TWIST if twisted else columns.ASSESSMENT_SHEET
    if twisted:
        g, dq_t = twist.twist_per_mille(result.case), twist.unloading_kN(result.case)
        note = (method_line(result.case) + f". Twisted track (docs/method.md, \"Twisted track\"): twist "
                f"{columns.format_number(g, 3)} \u2030, dQ_t = {columns.format_number(dq_t, 3)} kN off axle 1's "
                "exterior and axle 2's interior wheel; Y/Q twist: the flanging wheel's quotient on twisted "
                "track, positive when it presses the flange against its rail. Red: beyond a limit; grey: no "
                "admissible contact state on twisted track.")
    else:
        note = (method_line(result.case) + ". Forces of the track on the wheels, y towards the curve exterior "
                "(> 0 outwards); Y/Q flange: the flanging wheel's quotient, positive when it presses the flange "
                "against its rail. Red: beyond a limit; grey: not assessable.")
    title_font = Font(bold=True, size=12)
    ws.column_dimensions["A"].width = 9
    if not cases:
        wc.text(ws, TITLE_ROW, 1, result.case.name, font=title_font)
        wc.text(ws, ASSESSMENT_NOTE_ROW, 1, note, font=wc.GREY_FONT)
        wc.text(ws, ASSESSMENT_FIRST_DATA_ROW, 1, "no coupling case is enabled: nothing was computed")
        return
    nadal, yq_limit, prudhomme = limit_values(result.case, result.derived)
    yq_bound = min(nadal, yq_limit)
    # the twisted track's limits (docs/method.md (T5)): a cell beyond one is red too
    beyond_limit = {"YQ_flange": yq_bound}
    if twisted:
        beyond_limit.update(YQ_flange_twist=twist.yq_limit(result.case, result.derived),
                            dQ_Q0_twist=result.case.twist.unloading_limit)
    head = dict(font=wc.BOLD, fill=wc.HEADER_FILL, border=wc.BOX, alignment=wc.CENTER_WRAP)
    wc.text(ws, ASSESSMENT_CASE_ROW, 1, columns.SPEED.header, **head)
    ws.merge_cells(start_row=ASSESSMENT_CASE_ROW, start_column=1, end_row=ASSESSMENT_COLUMN_ROW, end_column=1)
    width = len(qs)
    widths = [wc.header_width(q.header, 15 if q.is_text else 9) for q in qs]
    block_chars = sum(widths)
    for k, cr in enumerate(cases):
        first = 2 + k * width
        for j, (_q, w) in enumerate(zip(qs, widths, strict=True)):
            ws.column_dimensions[get_column_letter(first + j)].width = w
        wc.merged_text(ws, TITLE_ROW, first, first + width - 1, result.case.name, font=title_font)
        wc.merged_text(ws, ASSESSMENT_NOTE_ROW, first, first + width - 1, note, font=wc.GREY_FONT,
                       alignment=wc.TOP_WRAP)
        wc.merged_text(ws, ASSESSMENT_CASE_ROW, first, first + width - 1, case_header(cr), **head)
        for j, q in enumerate(qs):
            wc.text(ws, ASSESSMENT_COLUMN_ROW, first + j, q.header, **head)
    ws.row_dimensions[TITLE_ROW].height = 20
    wc.fit_row(ws, ASSESSMENT_NOTE_ROW, [(note, block_chars)])
    wc.fit_row(ws, ASSESSMENT_CASE_ROW, [(case_header(cr), block_chars) for cr in cases], minimum_pt=20)
    wc.fit_row(ws, ASSESSMENT_COLUMN_ROW, zip((q.header for q in qs), widths, strict=True), minimum_pt=30, line_pt=13)
    v = result.speed_kmh
    for i in range(v.size):
        r = ASSESSMENT_FIRST_DATA_ROW + i
        wc.number(ws, r, 1, v[i], columns.SPEED.number_format, border=wc.BOX)
        for k, cr in enumerate(cases):
            ok = bool(cr.admissible[i])
            # the twisted track's cells by its own contact state (dQ/Q0 is the wheel load's alone)
            ok_twist = bool(cr.twist_admissible[i]) if twisted else ok
            for j, q in enumerate(qs):
                col = 2 + k * width + j
                x = getattr(cr, q.key)[i]
                good = True if q.key.startswith(("dQ_Q0", "Q_e1", "margin_unloading")) else ok_twist
                style = dict(border=wc.BOX) if good else dict(border=wc.BOX, fill=wc.GREY_FILL, font=wc.GREY_FONT)
                if q.is_text:
                    wc.text(ws, r, col, x, **style)
                else:
                    beyond = good and ((q.key in beyond_limit and x > beyond_limit[q.key])
                                     or (q.key.startswith("margin_") and x < 0.0)
                                     or (q.key.endswith("_abs_kN") and x > prudhomme))
                    wc.number(ws, r, col, x, q.number_format, **(dict(style, fill=wc.FAIL_FILL) if beyond else style))
            if not ok and not twisted:  # the message in full below the table (it would make the row tall)
                ws.cell(row=r, column=2 + k * width).value = "not assessable"
    # below each block: why its speeds are not assessable, one row per message, over the block
    row = ASSESSMENT_FIRST_DATA_ROW + v.size
    notes = [[] if twisted else _not_assessable_notes(cr) for cr in cases]
    for j in range(max((len(n) for n in notes), default=0)):
        for k, texts in enumerate(notes):
            if j < len(texts):
                first = 2 + k * width
                wc.merged_text(ws, row, first, first + width - 1, texts[j], font=wc.GREY_FONT, fill=wc.GREY_FILL,
                               border=wc.BOX, alignment=wc.TOP_WRAP)
                wc.fit_row(ws, row, [(texts[j], block_chars)])
        row += 1
    ws.freeze_panes = ws.cell(row=ASSESSMENT_FIRST_DATA_ROW, column=2).coordinate
    wc.print_setup(ws, f"{TITLE_ROW}:{ASSESSMENT_COLUMN_ROW}", fit_width=False)
    ws.print_title_cols = "A:A"
    # one block on a page: 70 %, smaller where the twisted track's columns make the block wider
    block_mm = (sum(widths) + ws.column_dimensions["A"].width) * _CHAR_MM
    ws.page_setup.scale = min(70, int(100 * _LANDSCAPE_MM / block_mm))
    for k in range(1, len(cases)):  # one coupling case per printed page
        ws.col_breaks.append(Break(id=1 + k * width))


def _not_assessable_notes(cr: CaseResult, most: int = 6) -> list[str]:
    """Why the speeds of a coupling case are not assessable, a text per message: "not
    assessable at 20, 21 km/h (2 speeds): <the engine's message>"."""
    by_message: dict[str, list[float]] = {}
    for i in np.flatnonzero(~np.asarray(cr.admissible, dtype=bool)).tolist():
        by_message.setdefault(str(cr.message[i]), []).append(float(cr.speed_kmh[i]))
    out = []
    for message, speeds in by_message.items():
        shown = ", ".join(columns.format_compact(x, columns.SPEED.places) for x in speeds[:most])
        more = ", \u2026" if len(speeds) > most else ""
        count = f" ({len(speeds)} speeds)" if len(speeds) > 1 else ""
        out.append(f"not assessable at {shown}{more} km/h{count}: {message}")
    return out


# ---------------------------------------------------------------------------------------------
# Charts

def _chart(title: str, y_title: str, results_ws: Worksheet, result: SweepResult, attribute: str,
           with_series: bool = True) -> ScatterChart:
    ch = ScatterChart()
    ch.title = title
    ch.style = 2
    ch.scatterStyle = "lineMarker"
    ch.x_axis.title = columns.SPEED.header
    ch.y_axis.title = y_title
    ch.x_axis.delete = False  # openpyxl 3.1 hides the axes otherwise
    ch.y_axis.delete = False
    ch.x_axis.tickLblPos = "low"  # labels below the plot even when Y1 < 0
    ch.y_axis.tickLblPos = "low"
    ch.x_axis.number_format = "0"
    ch.y_axis.number_format = "0.0" if attribute == "Y1_kN" else "0.00"
    ch.x_axis.majorTickMark = ch.y_axis.majorTickMark = "out"
    ch.x_axis.scaling.min = 0
    v = np.asarray(result.speed_kmh, dtype=float)
    if v.size:
        ch.x_axis.scaling.max = float(10 * math.ceil(v.max() / 10.0)) or None
    ch.legend.position = "b"
    ch.width = 18  # cm
    ch.height = 11.5  # three charts on one A4 page (22 rows of 15 pt each)
    last = FIRST_DATA_ROW + v.size - 1
    xref = Reference(results_ws, min_col=V_COLUMN, min_row=FIRST_DATA_ROW, max_row=last)
    for k, cr in enumerate(result.cases if with_series else ()):
        col = block_column(k, attribute)
        yref = Reference(results_ws, min_col=col, min_row=FIRST_DATA_ROW, max_row=last)
        s = Series(yref, xref, title=ILLEGAL_CHARACTERS_RE.sub("\ufffd", case_header(cr)))
        wc.case_line(s, cr.number)
        ch.series.append(s)
    return ch


def _charts_sheet(ws: Worksheet, results_ws: Worksheet, result: SweepResult, assessment_ws: Worksheet | None = None,
                  twist_ws: Worksheet | None = None) -> None:
    r = result.case.track.radius_m
    if not result.cases:
        wc.text(ws, 1, 1, "no coupling case is enabled: no chart")
        return
    ws.add_chart(_chart(f"Guiding force Y1, R = {r:g} m", columns.Y1.header,
                        results_ws, result, "Y1_kN"), "A1")
    ws.add_chart(_chart(f"{columns.Y_OVER_Q.symbol} (Table 4's, not assessed), R = {r:g} m",
                        columns.Y_OVER_Q.header, results_ws, result, "Y_over_Q"), "A23")
    if assessment_ws is not None:
        ws.add_chart(_assessment_chart(ws, assessment_ws, result), "A45")
    if twist_ws is not None:  # twist.enabled: the twisted track's Y/Q on a second page, at the scale
        # the three charts print at on the first (68 rows of 15 pt at 70 % fill 252 of its 256 mm)
        ws.add_chart(_twist_chart(ws, twist_ws, result), "A69")
        ws.row_breaks.append(Break(id=68))  # below the third chart (rows 45 to 67)
        wc.print_setup(ws, orientation="portrait", fit_width=False)
        ws.page_setup.scale = 70
        ws.print_area = "A1:K91"
        return
    wc.print_setup(ws, orientation="portrait", pages_down=1)
    ws.print_area = "A1:K66"


#: where the Charts sheet keeps the limit lines' points (beside the charts)
_LIMIT_LINES_COLUMN = 14  # N


def _assessment_chart(ws: Worksheet, assessment_ws: Worksheet, result: SweepResult) -> ScatterChart:
    """The flanging wheel's Y/Q of every coupling case (from the Assessment sheet) with
    Nadal's limit and the Y/Q limit as horizontal lines."""
    flange = columns.QUANTITIES["YQ_flange"]
    r = result.case.track.radius_m
    ch = _chart(f"{flange.symbol} (the flanging wheel's, assessed) and its limits, R = {r:g} m", flange.header,
                assessment_ws, result, "YQ_flange", with_series=False)
    v = np.asarray(result.speed_kmh, dtype=float)
    _case_series(ch, assessment_ws, result, columns.ASSESSMENT_SHEET, "YQ_flange")
    nadal, yq_limit, _ = limit_values(result.case, result.derived)
    x_end = float(10 * math.ceil(v.max() / 10.0)) if v.size else 1.0
    c = _LIMIT_LINES_COLUMN
    wc.text(ws, 1, c, "limit lines of the third chart", font=wc.GREY_FONT)
    for i, (name, value) in enumerate((("Nadal", nadal), ("Y/Q limit", yq_limit))):
        ch.series.append(_limit_series(ws, 3 + 3 * i, name, value, x_end))
    # from the data: a flanging wheel's quotient is negative where the flange is pulled off its rail
    ch.y_axis.scaling.min, ch.y_axis.scaling.max = wc.axis_range([cr.YQ_flange for cr in result.cases],
                                                                 (nadal, yq_limit))
    ch.y_axis.majorUnit = wc.major_unit(ch.y_axis.scaling.min, ch.y_axis.scaling.max)
    return ch


def _case_series(ch: ScatterChart, data_ws: Worksheet, result: SweepResult, sheet_columns: Sequence[columns.Quantity],
                 key: str) -> None:
    """One line per coupling case on ``ch``: the column ``key`` of each case's block (of
    ``sheet_columns``) on ``data_ws`` against the speed in its first column."""
    last = ASSESSMENT_FIRST_DATA_ROW + np.size(result.speed_kmh) - 1
    xref = Reference(data_ws, min_col=1, min_row=ASSESSMENT_FIRST_DATA_ROW, max_row=last)
    width = len(sheet_columns)
    j = [q.key for q in sheet_columns].index(key)
    for k, cr in enumerate(result.cases):
        yref = Reference(data_ws, min_col=2 + k * width + j, min_row=ASSESSMENT_FIRST_DATA_ROW, max_row=last)
        s = Series(yref, xref, title=ILLEGAL_CHARACTERS_RE.sub("\ufffd", case_header(cr)))
        wc.case_line(s, cr.number)
        ch.series.append(s)


def _limit_series(ws: Worksheet, row: int, name: str, value: float, x_end: float) -> Series:
    """A limit's horizontal line from 0 to ``x_end`` km/h: its label at ``row`` and its two
    points below it in the limit-line column of ``ws``, as a chart series in the limit's style."""
    c = _LIMIT_LINES_COLUMN
    wc.text(ws, row, c, f"{name} = {value:.3f}", font=wc.BOLD)
    for t, x in enumerate((0.0, x_end)):
        wc.number(ws, row + 1 + t, c, x)
        wc.number(ws, row + 1 + t, c + 1, value)
    s = Series(Reference(ws, min_col=c + 1, min_row=row + 1, max_row=row + 2),
               Reference(ws, min_col=c, min_row=row + 1, max_row=row + 2), title=f"{name} {value:.3f}")
    wc.limit_line(s, name)
    return s


def _twist_chart(ws: Worksheet, twist_ws: Worksheet, result: SweepResult) -> ScatterChart:
    """The flanging wheel's Y/Q on twisted track of every coupling case (from the Twisted track
    sheet) with its limit (twist.yq_limit, or Nadal's) as a horizontal line."""
    q = columns.QUANTITIES["YQ_flange_twist"]
    r = result.case.track.radius_m
    ch = _chart(f"{q.symbol} and its limit, R = {r:g} m", q.header,
                twist_ws, result, q.key, with_series=False)
    v = np.asarray(result.speed_kmh, dtype=float)
    _case_series(ch, twist_ws, result, columns.TWIST, q.key)
    limit = twist.yq_limit(result.case, result.derived)
    x_end = float(10 * math.ceil(v.max() / 10.0)) if v.size else 1.0
    # below the third chart's two lines
    ch.series.append(_limit_series(ws, 9, "Y/Q twist limit", limit, x_end))
    ch.y_axis.scaling.min, ch.y_axis.scaling.max = wc.axis_range([cr.YQ_flange_twist for cr in result.cases], (limit,))
    ch.y_axis.majorUnit = wc.major_unit(ch.y_axis.scaling.min, ch.y_axis.scaling.max)
    return ch



# ---------------------------------------------------------------------------------------------
# workbook

def build_workbook(result: SweepResult, case_file: StrPath | None = None, *,
                   now: _dt.datetime | None = None) -> Workbook:
    """The report of a ``SweepResult`` as an openpyxl Workbook (sheets Results, Inputs,
    Charts). ``case_file``: the case file's name or path (None: unsaved case); ``now``: the
    report date (default: the current local time)."""
    now = (now or _dt.datetime.now()).replace(microsecond=0)
    wb = Workbook()
    results = wb.active
    results.title = RESULTS_SHEET
    verdict = wb.create_sheet(VERDICT_SHEET)
    assessment = wb.create_sheet(ASSESSMENT_SHEET)
    twisted = [wb.create_sheet(TWIST_SHEET)] if result.case.twist.enabled else []
    inputs = workbook_inputs.inputs_sheets(wb, result, case_file, now)
    charts = wb.create_sheet(CHARTS_SHEET)
    _results_sheet(results, result)
    _verdict_sheet(verdict, result)
    _assessment_sheet(assessment, result)
    for ws in twisted:
        _assessment_sheet(ws, result, twisted=True)
    _charts_sheet(charts, results, result, assessment, twisted[0] if twisted else None)
    footer = f"ykq {__version__}, {now.isoformat(sep=' ', timespec='minutes')}"
    for ws in (results, verdict, assessment, *twisted, *inputs, charts):
        wc.page_header(ws, result.case.name, footer)
    wb.properties.creator = f"ykq {__version__}"
    wb.properties.title = ILLEGAL_CHARACTERS_RE.sub("\ufffd", str(result.case.name))
    wb.properties.created = now
    _s_curve_sheet(wb, result, footer)
    wb.active = 0
    return wb


def write_workbook(result: SweepResult, path: StrPath, case_file: StrPath | None = None) -> Path:
    """Write the Excel report of ``result`` to ``path`` atomically and return the path.

    The workbook is built completely in memory first, then written through a temporary file
    beside ``path`` and renamed over it: an existing file stays intact until the new one is
    complete. Raises ``ykq_engine.io.atomic.WriteError`` (an OSError whose message names the
    file) when the folder does not exist, is not writable, or the file is locked."""
    wb = build_workbook(result, case_file)
    return wc.write_workbook_file(wb, path)


# ---------------------------------------------------------------------------------------------
# S-curve (propelling; ``io.workbook_s_curve``)

def _s_curve_sheet(wb: Workbook, result: SweepResult, footer: str) -> Worksheet | None:
    """The S-curve sheet where the case asks for it (``io.workbook_s_curve.wanted``)."""
    return workbook_s_curve.add_sheet(wb, result, footer)


def write_workbook_with_s_curve(result: SweepResult, path: StrPath, case_file: StrPath | None = None,
                                propel_result: PropelResult | None = None) -> Path:
    """``write_workbook`` with the S-curve sheet whatever the case's [propel] (also its
    defaults: ``ykq-engine sweep --xlsx OUT --propel``); ``propel_result``: ``propelling.s_curve.propel``
    of the case where it is at hand (computed when None)."""
    wb = build_workbook(result, case_file)
    if workbook_s_curve.SHEET not in wb.sheetnames:
        footer = f"ykq {__version__}, {wb.properties.created.isoformat(sep=' ', timespec='minutes')}"
        workbook_s_curve.add_sheet(wb, result, footer, force=True, propel_result=propel_result)
    return wc.write_workbook_file(wb, path)
