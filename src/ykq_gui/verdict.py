"""The verdict of the shown result (``ykq_engine.assess``, docs/method.md "Limits and
verdict"): per coupling case the largest flanging-wheel Y/Q and the largest |sum Y|, where they
occur (speed, wheel or axle), the margin to each limit and pass / fail / not assessable; the
overall verdict and the limits above. ``ResultsTabs`` puts it on a tab beside the results
table, the overall verdict in the tab's title, so that it shows without hiding the diagrams.
It follows every result and goes stale with the diagrams."""

from __future__ import annotations

import html
import math
import re
from collections.abc import Callable

from PySide6.QtCore import QEvent, QRect, Qt
from PySide6.QtGui import QBrush, QColor, QFont, QFontMetrics
from PySide6.QtWidgets import (
    QAbstractItemView,
    QHeaderView,
    QLabel,
    QStyle,
    QTableWidget,
    QTableWidgetItem,
    QTabWidget,
    QVBoxLayout,
    QWidget,
)

from ykq_engine import columns
from ykq_engine.assessment import FAIL, NOT_ASSESSABLE, PASS, Verdict

from .plot_parts import curve_style

#: text and background colour of each verdict
COLOURS = {PASS: ("#1b5e20", "#e8f5e9"), FAIL: ("#b71c1c", "#ffebee"), NOT_ASSESSABLE: ("#e65100", "#fff3e0")}
STALE = "#9e9e9e"
YQ = columns.QUANTITIES["YQ_flange"]
SUM_Y = columns.QUANTITIES["SumY1_abs_kN"]
SPEED = columns.SPEED

#: (header, tooltip) of the verdict table's columns: the verdict, the values and margins first,
#: where they occur after them
HEADERS = (
    ("Case", "The coupling case (its number and label)"),
    ("Verdict", "pass: every limit kept at every speed; fail: a limit exceeded at an admissible point; not "
                "assessable: a speed without an admissible contact state (and no limit exceeded)"),
    ("Y/Q\nmax", "The largest flange-climb quotient of the flanging wheel (YQ_flange) over the speeds with an "
                "admissible contact state: the wheel's lateral force over its load, positive when it presses "
                "the flange against its rail"),
    ("Nadal\nmargin", "Nadal limit \u2212 Y/Q max (negative: exceeded)"),
    ("Y/Q-limit\nmargin", "Y/Q limit \u2212 Y/Q max (negative: exceeded)"),
    ("|\u03a3Y| max\n[kN]", "The largest |sum Y| of either axle (the lateral force of the track on the axle) over "
                           "the admissible speeds"),
    ("Prud'homme\nmargin\n[kN]", "Prud'homme limit \u2212 |\u03a3Y| max (negative: exceeded)"),
    ("Y/Q max\nat V\n[km/h]", "The speed of the largest Y/Q"),
    ("wheel", "The wheel of the largest Y/Q (e1 / i1: the exterior / interior wheel of axle 1; e2 / i2: of axle "
              "2), and the wind direction (wind 'worst'), the coupling end (coupling model 'worst') and the "
              "contact state it belongs to; in full as the cell's tooltip"),
    ("|\u03a3Y| max\nat V\n[km/h]", "The speed of the largest |\u03a3Y|"),
    ("axle", "The axle of the largest |\u03a3Y| (and the coupling end); in full as the cell's tooltip"),
    ("not\nassessable", "Speeds without an admissible contact state (the first one's reason as tooltip)"),
)
MARGINS = (3, 4, 6)  # the margin columns
TEXT_COLUMNS = (0, 1, 8, 10, 11)  # left-aligned
VERDICT_COLUMN = 1
NOT_ASSESSABLE_COLUMN = 11


#: (header, tooltip) of the twisted-track table (docs/method.md, "Twisted track"), shown where
#: twist.enabled
TWIST_HEADERS = (
    ("Case", "The coupling case (its number and label)"),
    ("Y/Q twist\nmax", "The largest flanging-wheel Y/Q on twisted track (YQ_flange_twist) over the admissible "
                       "speeds"),
    ("Y/Q twist\nmargin", "The twisted-track Y/Q limit \u2212 Y/Q twist max (negative: exceeded)"),
    ("at\nV [km/h]", "The speed of the largest twisted-track Y/Q"),
    ("wheel", "The wheel of the largest twisted-track Y/Q (and its coupling end)"),
    ("\u0394Q/Q\u2080\nmax", "The largest unloading of the flanging wheel on twisted track, (Q0 \u2212 Q_e1)/Q0: "
                                 "the twist's and the curve's load transfer"),
    ("\u0394Q/Q\u2080\nmargin", "twist.unloading_limit \u2212 \u0394Q/Q\u2080 max (negative: exceeded)"),
    ("limiting twist\nY/Q [\u2030]", "The twist at which the twisted-track Y/Q reaches its limit (the smaller "
                                      "over the load states)"),
    ("limiting twist\n\u0394Q/Q\u2080 [\u2030]", "The twist at which \u0394Q/Q\u2080 reaches its limit"),
)
TWIST_MARGINS = (2, 6)
TWIST_TEXT_COLUMNS = (0, 4)


_BREAKS = re.compile(r"\s+|(?<=[/-])")  # where a wrapped line may break: spaces, after "/" and "-"
_WHEEL = re.compile(r"axle ([12]) (exterior|interior) wheel")


def short_where(where: str) -> str:
    """Where a largest value occurs, as the table shows it (in full in the cell's tooltip):
    "axle 2 interior wheel, rear end angled, secant" -> "i2, rear end, secant", the wheels
    named as in the diagrams' read-out; "wind towards the exterior" -> "wind exterior"."""
    where = _WHEEL.sub(lambda m: f"{m.group(2)[0]}{m.group(1)}", where)
    return where.replace("wind towards the ", "wind ").replace(" end angled", " end")


def _share(free: int, natural: dict[int, int], minimum: dict[int, int],
           lines: Callable[[int, int], tuple[int, int]]) -> dict[int, int]:
    """Widths for columns that want ``natural`` and need ``minimum``: the natural widths where
    their sum fits ``free`` (the first column takes what is left over); else, from the minima,
    the room given step by step to the column whose cells wrap into the most lines
    (``lines(column, width)``: the most in one cell, the sum), so that the rows are as low as
    the width allows."""
    if sum(natural.values()) <= free:
        out = dict(natural)
        first = next(iter(out))
        out[first] += free - sum(out.values())
        return out
    out = dict(minimum)
    left, step = free - sum(out.values()), 4
    count = {c: lines(c, out[c]) for c in out}
    while left >= step:
        open_ = [c for c in out if out[c] < natural[c]]
        if not open_:
            break
        # the most lines in a cell, then the most lines in all, then the nearest to one line
        c = max(open_, key=lambda k: (count[k][0], count[k][1], out[k] - natural[k]))
        out[c] += step
        left -= step
        count[c] = lines(c, out[c])
    first = next(iter(out))
    out[first] += max(0, left)
    return out


def margin_text(margin: float, decimals: int = 3) -> str:
    """limit - value with its sign: "+0.704", "-0.120" (columns.format_number)."""
    text = columns.format_number(margin, decimals)
    return text if text.startswith("-") else "+" + text


def limits_text(verdict, case) -> str:
    """The limits line: Nadal with the flange angle in use and where it comes from (the wheel/rail
    pair's or limits.flange_angle_deg), the Y/Q limit with the EN 14363 radius rule, Prud'homme."""
    lim = case.limits
    yq = f"Y/Q limit {columns.format_number(verdict.yq_limit, 3)} ({verdict.yq_limit_rule})"
    source = "the wheel/rail pair" if verdict.flange_angle_source.startswith("the wheel/rail pair") else "as entered"
    return (f"Limits: Nadal {columns.format_number(verdict.nadal, 3)} (flange angle "
            f"{columns.format_compact(verdict.flange_angle_deg, 4)}\u00b0 {source}, "
            f"\u03bc = {columns.format_compact(lim.flange_friction, 3)}) \u00b7 {yq} \u00b7 Prud'homme "
            f"|\u03a3Y| \u2264 {columns.format_compact(lim.prudhomme_alpha, 3)} (10 + 2 Q0/3) = "
            f"{columns.format_number(verdict.prudhomme_kN, 3)} kN"
            + (" (empty wagon; the loaded wagon's is larger, Q0 in it)" if len(verdict.load_states) > 1 else "")
            + ". Y/Q: the flanging wheel's lateral force over "
            "its load, > 0 when it presses the flange against its rail; margin = limit \u2212 value")


def verdict_word(verdict: str) -> str:
    return verdict.upper() if verdict in (PASS, FAIL) else verdict


def case_row(cv, load_states=("empty",)) -> list[str]:
    """The texts of one coupling case's row (HEADERS), from its ``ykq_engine.assess`` verdict;
    with several load states each value says which one it belongs to."""
    nadal, yq_lim, prud = cv.checks[:3]  # the twisted track's checks follow (twist.enabled)

    def where(check):
        return check.where + (f", {check.load_state} wagon" if len(load_states) > 1 else "")
    dash = "\u2013"
    have_yq, have_sum = not math.isnan(nadal.value), not math.isnan(prud.value)
    row = [f"({cv.number}) {cv.label}", verdict_word(cv.verdict),
           YQ.format(nadal.value) if have_yq else dash,
           margin_text(nadal.margin) if have_yq else dash,
           margin_text(yq_lim.margin) if have_yq else dash,
           SUM_Y.format(prud.value) if have_sum else dash,
           margin_text(prud.margin) if have_sum else dash,
           SPEED.format(nadal.speed_kmh) if have_yq else dash, short_where(where(nadal)),
           SPEED.format(prud.speed_kmh) if have_sum else dash, short_where(where(prud))]
    if cv.n_not_assessable:
        text = (f"{cv.n_not_assessable} of {cv.n_points} speeds, first at "
                f"{SPEED.format(cv.first_not_assessable[0])} km/h")
    else:
        text = "none"
    if cv.n_several:
        text += f"; several states at {cv.n_several} speeds (the worse assessed)"
    row.append(text)
    return row


def twist_row(cv, load_states=("empty",)) -> list[str]:
    """The texts of one coupling case's twisted-track row (TWIST_HEADERS)."""
    yq, u = cv.checks[3], cv.checks[4]
    dash = "\u2013"
    have = not math.isnan(yq.value)
    lt = cv.limiting_twist

    def per_mille(x):
        return dash if lt is None else (columns.format_number(x, 3) if not math.isnan(x) else "not reached")

    wheel = dash
    if have:
        wheel = yq.where.split(", twisted track")[0] + (f", {yq.load_state} wagon" if len(load_states) > 1 else "")
    return [f"({cv.number}) {cv.label}", YQ.format(yq.value) if have else dash,
            margin_text(yq.margin) if have else dash, SPEED.format(yq.speed_kmh) if have else dash, wheel,
            columns.format_number(u.value, 3), margin_text(u.margin),
            per_mille(lt.yq_per_mille) if lt is not None else dash,
            per_mille(lt.unloading_per_mille) if lt is not None else dash]


def twist_text(verdict) -> str:
    """The twisted track's line: the twist, the stiffness, the unloading and the limits, with their sources."""
    t = verdict.twist
    ratios = ", ".join(f"{columns.format_number(x, 3)} Q0 ({state})"
                       for x, state in zip(t.unloading_ratio, verdict.load_states, strict=True))
    text = (f"Twisted track: twist {columns.format_number(t.twist_per_mille, 3)} \u2030 ({t.twist_source}); "
            f"twist stiffness {columns.format_number(t.stiffness_kN_per_mille, 3)} kN/\u2030 ({t.stiffness_source}); "
            f"\u0394Q_t = {columns.format_number(t.unloading_kN, 2)} kN = {ratios} on axle 1 exterior and axle 2 "
            f"interior. Limits: Y/Q {columns.format_number(t.yq_limit, 3)} ({t.yq_limit_source}), "
            f"\u0394Q/Q\u2080 {columns.format_compact(t.unloading_limit, 3)} (UIC 530-2 / EN 14363: 0.6)")
    if verdict.twist_governs:
        text += ". The twisted track governs."
    return text


def notes_text(verdict) -> str:
    """One line: what the verdict covers and the title of each of its notes (the notes in full:
    ``notes_tooltip``)."""
    text = (f"Assessed: {' and '.join(verdict.load_states)} wagon, 0 to V_max (every 0.25 km/h, refined at "
            "the maxima), every admissible contact state")
    return text + "".join(f" \u00b7 <b>Note:</b> {html.escape(t)}" for t in verdict.note_titles)


def notes_tooltip(verdict) -> str:
    return "<br>".join(f"<b>Note:</b> {html.escape(n)}" for n in verdict.notes) or "no notes"


def summary_text(verdict) -> str:
    n_pass = sum(c.verdict == PASS for c in verdict.cases)
    governs = " \u2014 the twisted track governs" if verdict.twist is not None and verdict.twist_governs else ""
    return (f"Verdict: {verdict_word(verdict.verdict)} \u2014 {n_pass} of {len(verdict.cases)} coupling "
            f"case{'s' if len(verdict.cases) != 1 else ''} pass{governs}")


def _cell(table: QTableWidget, r: int, c: int) -> QTableWidgetItem:
    """The item of a cell the panel has filled (``VerdictPanel._fill``)."""
    item = table.item(r, c)
    assert item is not None
    return item


class VerdictPanel(QWidget):
    """The verdict of one result: a summary line, the limits and one row per coupling case."""

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self.setObjectName("verdict")
        self.summary = QLabel(self)
        self.summary.setObjectName("verdict.summary")
        self.summary.setTextFormat(Qt.TextFormat.RichText)
        self.limits = QLabel(self)
        self.limits.setObjectName("verdict.limits")
        self.limits.setWordWrap(True)
        self.limits.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.notes = QLabel(self)
        self.notes.setObjectName("verdict.notes")
        self.notes.setWordWrap(True)
        self.notes.setTextFormat(Qt.TextFormat.RichText)
        self.notes.setProperty("derived", True)
        self.notes.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.table = QTableWidget(0, len(HEADERS), self)
        self.table.setObjectName("verdict.table")
        self.table.verticalHeader().setVisible(False)
        self.table.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
        # the table fits its width (``_fit_columns``): the number columns as wide as their
        # texts, the text columns share the rest and wrap their lines, rows as high as they need
        self.table.setWordWrap(True)
        self.table.setTextElideMode(Qt.TextElideMode.ElideNone)
        self.table.verticalHeader().setSectionResizeMode(QHeaderView.ResizeMode.ResizeToContents)
        for c, (text, tip) in enumerate(HEADERS):
            item = QTableWidgetItem(text)
            item.setToolTip(tip)
            self.table.setHorizontalHeaderItem(c, item)
        self.table.horizontalHeader().setSectionResizeMode(QHeaderView.ResizeMode.Fixed)
        self.table.horizontalHeader().setStretchLastSection(False)
        self.table.viewport().installEventFilter(self)
        lay = QVBoxLayout(self)
        lay.setContentsMargins(4, 4, 4, 4)
        lay.addWidget(self.summary)
        lay.addWidget(self.limits)
        lay.addWidget(self.notes)
        lay.addWidget(self.table, 1)
        # the twisted-track load case, where twist.enabled (docs/method.md, "Twisted track")
        self.twist = QLabel(self)
        self.twist.setObjectName("verdict.twist")
        self.twist.setWordWrap(True)
        self.twist.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.twist_table = QTableWidget(0, len(TWIST_HEADERS), self)
        self.twist_table.setObjectName("verdict.twist_table")
        self.twist_table.verticalHeader().setVisible(False)
        self.twist_table.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
        self.twist_table.setWordWrap(False)
        self.twist_table.verticalHeader().setDefaultSectionSize(int(self.fontMetrics().height() * 1.5))
        for c, (text, tip) in enumerate(TWIST_HEADERS):
            item = QTableWidgetItem(text)
            item.setToolTip(tip)
            self.twist_table.setHorizontalHeaderItem(c, item)
        self.twist_table.horizontalHeader().setStretchLastSection(True)
        lay.addWidget(self.twist)
        lay.addWidget(self.twist_table, 1)
        self.twist.setVisible(False)
        self.twist_table.setVisible(False)
        self._twist_rows: int | None = None
        self.verdict: Verdict | None = None
        self.stale = False
        self._dirty = False
        self._widths: tuple[int, ...] | None = None
        # (the room, the texts) the text columns' widths were shared for, and those widths
        self._text_key: tuple[int, tuple[tuple[str, ...], ...]] | None = None
        self._text_widths: dict[int, int] = {}
        self._bold = QFont(self.font())
        self._bold.setBold(True)

    def set_result(self, result, verdict) -> None:
        self.verdict, self.case, self.stale = verdict, result.case, False
        self._update()

    def set_stale(self, stale: bool) -> None:
        if stale != self.stale and self.verdict is not None:
            self.stale = stale
            self._update()

    def _update(self) -> None:
        # filled when shown: a hidden tab is not refilled on every edit
        self._dirty = True
        if self.isVisible():
            self._fill()

    def showEvent(self, event) -> None:
        if self._dirty and self.verdict is not None:
            self._fill()
        super().showEvent(event)

    def rows(self) -> list[list[str]]:
        """The texts the table shows (tests, copy)."""
        if self._dirty and self.verdict is not None:
            self._fill()
        return [[_cell(self.table, r, c).text() for c in range(self.table.columnCount())]
                for r in range(self.table.rowCount())]

    def _fill(self) -> None:
        self._dirty = False
        v = self.verdict
        assert v is not None  # filled only with a verdict to show
        fg, bg = COLOURS[v.verdict]
        if self.stale:
            fg = STALE
        stale = " &nbsp; <span style='color:#b71c1c'>(stale: last valid result)</span>" if self.stale else ""
        self.summary.setText(f"<b style='color:{fg}'>{summary_text(v)}</b>{stale}")
        self.limits.setText(limits_text(v, self.case))
        self.notes.setText(notes_text(v))
        self.notes.setToolTip(notes_tooltip(v))
        self.table.setRowCount(len(v.cases))
        for r, cv in enumerate(v.cases):
            texts = case_row(cv, v.load_states)
            for c, text in enumerate(texts):
                item = self.table.item(r, c)
                if item is None:
                    item = QTableWidgetItem()
                    self.table.setItem(r, c, item)
                    if c not in TEXT_COLUMNS:
                        item.setTextAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
                item.setText(text)
                colour = None
                if self.stale:
                    colour = STALE
                elif c == 0:
                    colour = curve_style(cv.number)[0]
                elif c == 1:
                    colour = COLOURS[cv.verdict][0]
                elif text.startswith("-") and c in MARGINS:
                    colour = COLOURS[FAIL][0]
                item.setForeground(QBrush(QColor(colour)) if colour else QBrush())
                item.setBackground(QBrush(QColor(COLOURS[cv.verdict][1])) if c == 1 and not self.stale else QBrush())
                if c in (0, 1):
                    item.setFont(self._bold)
            _cell(self.table, r, 0).setToolTip(f"({cv.number}) {cv.label}")
            first = cv.first_not_assessable  # (speed, message), set whenever a point is not assessable
            tip = (f"first not assessable point: {SPEED.format(first[0])} km/h: {first[1]}"
                   if cv.n_not_assessable and first is not None else "every speed has an admissible contact state")
            _cell(self.table, r, NOT_ASSESSABLE_COLUMN).setToolTip(tip)
            load = len(v.load_states) > 1
            for c, check in ((8, cv.checks[0]), (10, cv.checks[2])):
                _cell(self.table, r, c).setToolTip(check.where + (f", {check.load_state} wagon" if load else ""))
        self._fit_columns()
        self._fill_twist(v)

    def twist_rows(self) -> list[list[str]]:
        """The texts the twisted-track table shows (tests); empty where the twist is off."""
        if self._dirty and self.verdict is not None:
            self._fill()
        if self.verdict is None or self.verdict.twist is None:
            return []
        return [[_cell(self.twist_table, r, c).text() for c in range(self.twist_table.columnCount())]
                for r in range(self.twist_table.rowCount())]

    def _fill_twist(self, v) -> None:
        on = v.twist is not None
        self.twist.setVisible(on)
        self.twist_table.setVisible(on)
        if not on:
            self._twist_rows = None
            return
        self.twist.setText(twist_text(v))
        self.twist_table.setRowCount(len(v.cases))
        for r, cv in enumerate(v.cases):
            for c, text in enumerate(twist_row(cv, v.load_states)):
                item = self.twist_table.item(r, c)
                if item is None:
                    item = QTableWidgetItem()
                    self.twist_table.setItem(r, c, item)
                    if c not in TWIST_TEXT_COLUMNS:
                        item.setTextAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
                item.setText(text)
                colour = STALE if self.stale else (curve_style(cv.number)[0] if c == 0 else (
                    COLOURS[FAIL][0] if c in TWIST_MARGINS and text.startswith("-") else None))
                item.setForeground(QBrush(QColor(colour)) if colour else QBrush())
                if c == 0:
                    item.setFont(self._bold)
        if len(v.cases) != self._twist_rows:
            self._twist_rows = len(v.cases)
            self.twist_table.resizeColumnsToContents()
            self.twist_table.setColumnWidth(0, min(self.twist_table.columnWidth(0), 170))

    def _text_width(self, text: str, bold: bool = False) -> int:
        metrics = QFontMetrics(self._bold if bold else self.table.font())
        return max((metrics.horizontalAdvance(line) for line in text.split("\n")), default=0)

    def _fit_columns(self) -> None:
        """Column widths that fit the table's width: the number columns as wide as their
        longest text or header line, the verdict as its longest word, the text columns
        (case, wheel, axle, not assessable) share the rest (``_share``: their whole texts where
        there is room, else wrapped into as few lines as the room allows, never narrower than
        their longest word); then the rows as high as their wrapped lines."""
        t = self.table
        n = t.rowCount()
        pad = 2 * t.style().pixelMetric(QStyle.PixelMetric.PM_FocusFrameHMargin, None, t) + 8
        head = QFontMetrics(t.horizontalHeader().font())
        texts = [[item.text() for r in range(n) if (item := t.item(r, c)) is not None] for c in range(t.columnCount())]
        widths: dict[int, int] = {}
        minimum: dict[int, int] = {}
        natural: dict[int, int] = {}
        for c in range(t.columnCount()):
            header = max(head.horizontalAdvance(line) for line in HEADERS[c][0].split("\n")) + pad
            bold = c in (0, 1)
            if c in TEXT_COLUMNS:
                words = [w for text in texts[c] for w in _BREAKS.split(text) if w]  # where Qt may break
                longest_word = max((self._text_width(w, bold) for w in words), default=0) + pad
                minimum[c] = max(longest_word, header)
                natural[c] = max([minimum[c]] + [self._text_width(x, bold) + pad for x in texts[c]])
                if c == VERDICT_COLUMN:
                    widths[c] = max(minimum[c], header)
            else:
                widths[c] = max([header] + [self._text_width(x, bold) + pad for x in texts[c]])
        bar = t.verticalScrollBar()
        room = t.viewport().width() - (0 if bar.isVisible() else bar.sizeHint().width())
        free = room - sum(widths.values())
        text_cols = [c for c in TEXT_COLUMNS if c != VERDICT_COLUMN]
        spacing = self.fontMetrics().lineSpacing()

        def lines(c: int, width: int) -> tuple[int, int]:
            metrics = QFontMetrics(self._bold if c in (0, 1) else self.table.font())
            wrap = Qt.TextFlag.TextWordWrap
            n = [metrics.boundingRect(QRect(0, 0, width - pad, 100_000), wrap, x).height() // spacing
                 for x in texts[c]] or [1]
            return max(n), sum(n)
        text_key = (free, tuple(tuple(texts[c]) for c in text_cols))
        if text_key != self._text_key:  # the texts and the room as before: the widths as before
            self._text_key = text_key
            self._text_widths = _share(free, {c: natural[c] for c in text_cols},
                                       {c: minimum[c] for c in text_cols}, lines)
        widths.update(self._text_widths)
        key = tuple(widths[c] for c in range(t.columnCount()))
        if key != self._widths:
            self._widths = key
            for c, w in enumerate(key):
                t.setColumnWidth(c, w)
        t.resizeRowsToContents()

    def eventFilter(self, obj, event) -> bool:
        # the table's viewport resized (the window, the splitter, a vertical scroll bar that
        # came or went): the columns fit its new width
        if event.type() == QEvent.Type.Resize and obj is self.table.viewport() and self.verdict is not None \
                and not self._dirty and self.table.rowCount():
            self._fit_columns()
        return False


class ResultsTabs(QTabWidget):
    """The results table and the verdict on two tabs; the verdict tab's title carries the overall
    verdict, so it shows on either tab."""

    def __init__(self, table, parent=None):
        super().__init__(parent)
        self.setObjectName("results.tabs")
        self.table = table
        self.verdict = VerdictPanel(self)
        self.addTab(table, "Results table")
        self.addTab(self.verdict, "Verdict")
        self.setTabToolTip(1, "Limits, margins and pass / fail / not assessable of every coupling case "
                              "(docs/method.md, \u201cLimits and verdict\u201d)")
        self.setDocumentMode(True)

    def set_result(self, result, verdict) -> None:
        self.table.set_result(result)
        self.verdict.set_result(result, verdict)
        self._tab_title()

    def set_stale(self, stale: bool) -> None:
        self.table.set_stale(stale)
        self.verdict.set_stale(stale)
        self._tab_title()

    def _tab_title(self) -> None:
        v = self.verdict.verdict
        if v is None:
            return
        text = f"Verdict: {verdict_word(v.verdict)}" + (" (stale)" if self.verdict.stale else "")
        if self.tabText(1) != text:
            self.setTabText(1, text)
            self.tabBar().setTabTextColor(1, QColor(STALE if self.verdict.stale else COLOURS[v.verdict][0]))
