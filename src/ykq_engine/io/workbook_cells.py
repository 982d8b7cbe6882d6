"""The cells, styles, page set-up and chart pieces both workbooks are written with (the sweep's,
``report``, and the study's, ``io.workbook_study``, with their S-curve and Inputs sheets,
``io.workbook_s_curve`` and ``io.workbook_inputs``): the fills, fonts, borders and alignments, the case and
limit colours, text cells that are never a formula, numbers at full precision, merged and
wrapped texts with rows as tall as they need (``fit_row``: LibreOffice does not grow an xlsx's
rows itself), the printed page (A4, header and footer), the lines and axis ranges of the native
charts, and ``save_exact``, which writes every cell number at full float precision.

Pure numerics and openpyxl: no Qt.
"""

from __future__ import annotations

import io
import math
import threading
from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import IO, TYPE_CHECKING, Any, SupportsFloat

import numpy as np
import numpy.typing as npt
from openpyxl.cell.cell import ILLEGAL_CHARACTERS_RE
from openpyxl.chart import Series
from openpyxl.styles import Alignment, Border, Font, PatternFill, Side
from openpyxl.utils import get_column_letter

from .. import columns
from .atomic import WriteError, write_atomic

if TYPE_CHECKING:
    from openpyxl import Workbook
    from openpyxl.cell.cell import Cell
    from openpyxl.worksheet.worksheet import Worksheet

    from .atomic import StrPath

NUMBER_FORMAT = columns.SPEED.number_format  # "0.000": every result has 3 decimals

FORMULA_START = ("=", "+", "-", "@")
FAIL_FILL = PatternFill("solid", fgColor="F4C7C3")  # a limit exceeded
PASS_FILL = PatternFill("solid", fgColor="D9EAD3")
GREY_FILL = PatternFill("solid", fgColor="E0E0E0")  # not assessable
GREY_FONT = Font(color="808080", italic=True)
BOLD = Font(bold=True)
HEADER_FILL = PatternFill("solid", fgColor="DDE6F0")
THIN = Side(style="thin", color="808080")
BOX = Border(left=THIN, right=THIN, top=THIN, bottom=THIN)
CENTER_WRAP = Alignment(horizontal="center", vertical="center", wrap_text=True)
TOP_WRAP = Alignment(vertical="top", wrap_text=True)
#: the coupling cases' line colours by case number, as the application's plots draw them
#: (Okabe-Ito), and the limit lines': Nadal black, the Y/Q limit red, both dashed
CASE_COLOURS = ("0072B2", "D55E00", "009E73", "CC79A7", "E69F00", "56B4E9", "000000", "F0E442")
LIMIT_COLOURS = {"Nadal": "000000", "Y/Q limit": "D50000", "Y/Q twist limit": "000000"}
#: characters of text per unit of column width, and points per wrapped line, for the row
#: heights of wrapped text (LibreOffice does not grow the rows of an xlsx by itself); chosen so
#: that the text fits as LibreOffice 7.4 prints it with its default fonts
CHARS_PER_WIDTH = 1.15
LINE_PT = 14.5
DEFAULT_WIDTH = 8.43  # a column without a width of its own


# ---------------------------------------------------------------------------------------------
# cells

def text(ws: Worksheet, row: int, column: int, value: object, **style: Any) -> Cell:
    """Write ``value`` as a text cell: never a formula, whatever it starts with.

    openpyxl turns a str starting with "=" into a formula; forcing ``data_type = "s"`` makes it
    write an inline string with the exact text. ``quotePrefix`` also keeps Excel from turning
    it into a formula when the user edits the cell. Characters XML cannot hold (control
    characters) are replaced by U+FFFD, the only change ever made to the text."""
    text = "" if value is None else str(value)
    text = ILLEGAL_CHARACTERS_RE.sub("\ufffd", text)
    cell = ws.cell(row=row, column=column)
    cell.value = text
    cell.data_type = "s"
    if text.startswith(FORMULA_START):
        cell.quotePrefix = True
    style_cell(cell, **style)
    return cell


def number(ws: Worksheet, row: int, column: int, value: SupportsFloat, number_format: str | None = NUMBER_FORMAT,
           **style: Any) -> Cell:
    """Write a number at full precision (numpy scalars become Python floats). A non-finite
    value, which Excel cannot store, becomes the text "n/a"."""
    cell = ws.cell(row=row, column=column)
    if isinstance(value, (bool, np.bool_)):
        cell.value = bool(value)
    else:
        x = float(value)
        if math.isfinite(x):
            cell.value = x
            if number_format:
                cell.number_format = number_format
        else:
            cell.value = "n/a"
            cell.data_type = "s"
    style_cell(cell, **style)
    return cell


def value(ws: Worksheet, row: int, column: int, value: SupportsFloat | str | None, **style: Any) -> Cell:
    """A number, a boolean or a text (the text always as text)."""
    if value is None or isinstance(value, str):
        return text(ws, row, column, value, **style)
    if isinstance(value, (bool, np.bool_)):
        cell = ws.cell(row=row, column=column, value=bool(value))
        style_cell(cell, **style)
        return cell
    return number(ws, row, column, value, number_format=None, **style)


def style_cell(cell: Cell, font: Font | None = None, fill: PatternFill | None = None, border: Border | None = None,
               alignment: Alignment | None = None) -> None:
    if font is not None:
        cell.font = font
    if fill is not None:
        cell.fill = fill
    if border is not None:
        cell.border = border
    if alignment is not None:
        cell.alignment = alignment


def span_chars(ws: Worksheet, first: int, last: int) -> float:
    """The width in characters of the columns ``first`` .. ``last`` (1-based) as printed."""
    total = 0.0
    for col in range(first, last + 1):
        dim = ws.column_dimensions.get(get_column_letter(col))
        total += dim.width if dim is not None and dim.customWidth and dim.width else DEFAULT_WIDTH
    return total


def text_lines(text: object, chars: float) -> int:
    """Lines of ``text`` wrapped in ``chars`` characters (word by word, as a spreadsheet wraps)."""
    width = max(1, int(chars * CHARS_PER_WIDTH) - 1)
    lines = 0
    for paragraph in str(text).split("\n"):
        n, used = 1, 0
        for word in paragraph.split(" "):
            w = len(word)
            if used and used + 1 + w > width:
                n, used = n + 1, 0
            while w > width:  # a word longer than the line is broken
                n, w = n + 1, w - width
            used = used + (1 if used else 0) + w
        lines += n
    return max(1, lines)


def fit_row(ws: Worksheet, row: int, texts_and_chars: Iterable[tuple[object, float]], minimum_pt: float = 0.0,
            line_pt: float = LINE_PT) -> None:
    """Make ``row`` tall enough for each (text, width in characters) wrapped in its cell."""
    lines = max(text_lines(t, c) for t, c in texts_and_chars)
    height = max(minimum_pt, lines * line_pt + 2)
    current = ws.row_dimensions[row].height or 0
    if height > current:
        ws.row_dimensions[row].height = height


def header_width(text: str, base: float, lines: int = 2) -> float:
    """A column width that holds the header ``text`` in ``lines`` wrapped lines, at least ``base``."""
    longest = max((len(w) for w in str(text).split()), default=0)
    return max(base, longest + 1.5, math.ceil(len(str(text)) / lines) + 2.5)


def header_text(text: object) -> str:
    """User text for a print header/footer: '&' starts a code there, '&&' is a literal '&'."""
    shown: str = ILLEGAL_CHARACTERS_RE.sub("\ufffd", str(text)).replace("&", "&&")[:200]  # openpyxl's re: Any
    return shown


def page_header(ws: Worksheet, case_name: str, footer: str) -> None:
    """The printed page header names the case and the sheet, the footer the program, the
    date and the page."""
    ws.oddHeader.left.text = header_text(case_name)
    ws.oddHeader.right.text = "&A"
    ws.oddFooter.left.text = header_text(footer)
    ws.oddFooter.right.text = "page &P"


def print_setup(ws: Worksheet, title_rows: str | None = None, orientation: str = "landscape",
                pages_down: int = 0, fit_width: bool = True) -> None:
    """A4; ``fit_width``: scaled to the page width, ``pages_down`` pages down (0: as many as
    needed)."""
    ws.page_setup.orientation = orientation
    ws.page_setup.paperSize = ws.PAPERSIZE_A4
    if fit_width:
        ws.page_setup.fitToWidth = 1
        ws.page_setup.fitToHeight = pages_down
        ws.sheet_properties.pageSetUpPr.fitToPage = True
    ws.page_margins.left = ws.page_margins.right = 0.5
    ws.page_margins.top = ws.page_margins.bottom = 0.8
    ws.page_margins.header = ws.page_margins.footer = 0.3
    ws.print_options.horizontalCentered = True
    if title_rows:
        ws.print_title_rows = title_rows


def merged_text(ws: Worksheet, row: int, first: int, last: int, value: object, **style: Any) -> Cell:
    cell = text(ws, row, first, value, **style)
    for col in range(first + 1, last + 1):
        style_cell(ws.cell(row=row, column=col), border=style.get("border"), fill=style.get("fill"))
    if last > first:
        ws.merge_cells(start_row=row, start_column=first, end_row=row, end_column=last)
    return cell


# ---------------------------------------------------------------------------------------------
# charts

def case_line(s: Series, number: int) -> None:
    """A coupling case's line: solid, 1.75 pt, its colour (``CASE_COLOURS`` by case number)."""
    s.marker.symbol = "none"
    s.smooth = False
    s.graphicalProperties.line.width = 22000  # EMU, about 1.75 pt
    s.graphicalProperties.line.solidFill = CASE_COLOURS[(number - 1) % len(CASE_COLOURS)]


def limit_line(s: Series, name: str) -> None:
    """A limit's line: dashed, 2.2 pt, Nadal black, the Y/Q limit red (``LIMIT_COLOURS``)."""
    s.marker.symbol = "none"
    s.smooth = False
    s.graphicalProperties.line.width = 28000
    s.graphicalProperties.line.dashStyle = "dash"
    s.graphicalProperties.line.solidFill = LIMIT_COLOURS.get(name, "808080")


def axis_range(values: Iterable[npt.ArrayLike], limits: Iterable[float] = (),
               step: float = 0.1) -> tuple[float, float]:
    """The y range of a quotient chart: from 0, or lower where a value is negative, to above the
    largest value and limit, in ``step`` steps."""
    finite = [float(x) for v in values for x in np.ravel(v) if math.isfinite(float(x))] + [float(x) for x in limits]
    if not finite:
        return 0.0, 1.0
    lo = min(0.0, math.floor(min(finite) / step - 1e-9) * step)
    hi = (math.ceil(max(finite) / step - 1e-9) + 1) * step
    return round(lo, 10), round(hi, 10)


def major_unit(lo: float, hi: float) -> float:
    """Ticks of a quotient axis on round values: 0.1, 0.2 or 0.5 apart, 4 to 10 of them."""
    return next((u for u in (0.1, 0.2, 0.5) if (hi - lo) / u <= 10), 1.0)


# ---------------------------------------------------------------------------------------------
# saving

SAVE_LOCK = threading.Lock()


def exact_string(value: object, _fallback: Callable[[object], str]) -> str:
    if isinstance(value, float) and math.isfinite(value):
        return repr(float(value))  # shortest text that reads back as the same float
    return _fallback(value)


@contextmanager
def exact_floats() -> Iterator[None]:
    """openpyxl 3.1 writes cell numbers with "%.16g", which loses the 17th digit of some
    floats (42.186028693741164 -> 42.18602869374116). While saving, write them with repr()
    instead, which Excel and LibreOffice read back exactly. Only the cell writer's
    formatting is replaced, and only for the duration of the save."""
    try:
        from openpyxl.cell import _writer
    except ImportError:  # another openpyxl layout: keep its own formatting
        yield
        return
    with SAVE_LOCK:
        original = getattr(_writer, "safe_string", None)
        if original is None:
            yield
            return
        _writer.safe_string = lambda value: exact_string(value, original)
        try:
            yield
        finally:
            _writer.safe_string = original


def save_exact(wb: Workbook, fileobj: IO[bytes] | StrPath) -> None:
    """``wb.save(fileobj)`` with every cell number written at full float precision."""
    with exact_floats():
        wb.save(fileobj)


def write_workbook_file(wb: Workbook, path: StrPath) -> Path:
    """Write ``wb`` to ``path`` atomically (``io.atomic.write_atomic``), zipped in memory first, so
    that a full disk can only fail the plain write; ``WriteError`` names the path."""
    buffer = io.BytesIO()
    try:
        save_exact(wb, buffer)
    except OSError as exc:
        raise WriteError(f"cannot write {path}: {exc.strerror or exc}") from exc
    return write_atomic(path, buffer.getvalue())
