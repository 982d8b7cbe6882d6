"""The PDF report of a case: a document an engineer checks and signs, written with Qt's own PDF
writer (``QPdfWriter``; no other library).

A4 portrait, every page with the case name and the date in its header and "page n of N" in its
footer. Its sections:

1. the title block: case name, case file, date, program version, the method variant with its
   switches A1-A8, and the load cases assessed (coupling cases, wind directions, coupling
   ends, load states, the speeds, the twisted track where enabled); the overall verdict; the
   prepared / checked / approved block;
2. the verdict: per coupling case and limit the worst value, where it occurs (speed, wheel or
   axle, contact state, wind, coupling end, load state), the limit, the margin and pass /
   fail; where twist.enabled a "Twisted track" page (``twist_html``); the speeds that are not
   assessable; the verdict's notes in full;
3. the diagrams: Y1 and the flanging wheel's Y/Q against V with Nadal's limit and the Y/Q limit
   (``plots.ResultPlots.export_plot``, as File > Export plot draws them), per load state;
   where the case's ``[propel]`` differs from the defaults, then the S-curve (``pdf_s_curve``):
   the layouts, Z_max per load state and layout with the station and the limit that sets it,
   and the largest Y/Q over the stations against the compressive force Z;
4. the inputs: every input with its value, unit, where the value comes from (the case file, a
   default, derived), its meaning and equation (``ykq_engine.FIELDS``), the coupling cases and
   their forces at the case's radius, the method switches and the derived values.

The text is laid out by a ``QTextDocument`` (HTML tables, paged to the body of an A4 page) and
painted page by page with the header and footer; the diagrams are pictures
``PICTURE_WIDTH_PX`` wide (about 200 dpi on the page). ``write_pdf`` writes the file
atomically (``ykq_engine.io.atomic``). The command line's ``ykq-engine report CASE.toml --pdf
OUT.pdf`` calls ``write_pdf`` through ``ykq_launch``, which runs Qt offscreen on Linux unless
a platform is chosen."""

from __future__ import annotations

import datetime as _dt
import math
from pathlib import Path

import numpy as np
from PySide6.QtCore import QBuffer, QByteArray, QIODevice, QMarginsF, QRectF, QSizeF, Qt, QUrl
from PySide6.QtGui import (
    QAbstractTextDocumentLayout,
    QColor,
    QFont,
    QImage,
    QPageLayout,
    QPageSize,
    QPainter,
    QPdfWriter,
    QPen,
    QTextDocument,
)
from PySide6.QtWidgets import QApplication

from ykq_engine import FIELDS, __version__, columns
from ykq_engine.assessment import NOT_ASSESSABLE, PASS, TWIST_CHECKS, TWIST_UNLOADING, TWIST_YQ, assess
from ykq_engine.io.atomic import check_target, write_atomic
from ykq_engine.limits import within_radius_note
from ykq_engine.sweeping import VERDICT_STEP_KMH

from .pdf_html import (
    CSS,
    FONT_PT,
    KEY_STYLE,
    PICTURE_WIDTH_PX,
    TABLE_PT,
    VERDICT_COLOURS,
    esc,
    html_table,
    input_label,
    number_text,
    value_text,
)
from .pdf_s_curve import S_CURVE_ASKED, s_curve_html
from .plot_parts import SYMBOLS, WIND_TEXT
from .verdict import limits_text, margin_text, verdict_word

#: the page: A4 portrait, margins [mm] (header and footer inside the top and bottom margins)
MARGIN_MM = 16.0
HEADER_MM = 8.0  # the header's and the footer's distance from the body
RESOLUTION_DPI = 300  # of the PDF's coordinates (text and lines are vectors at any resolution)
TITLE = "Guiding force Y and derailment quotient Y/Q"

_END_TEXT = {"front_end": "front end angled", "rear_end": "rear end angled", "both_ends": "both ends",
             "worst": "worst of front end, rear end, both ends"}
_SECTIONS = (("wagon", "Wagon"), ("track", "Track"), ("contact", "Wheel-rail contact"), ("speed", "Speed grid"),
             ("limits", "Limits"), ("twist", "Twisted track (assessed where twist.enabled)"),
             ("coupling_geometry", "Coupling geometry"))
#: the coupling-case inputs of the coupling table, in this order
_COUPLING_INPUTS = ("enabled", "preset", "force_from", "compression_mm", "force_kN", "bg_m", "tightening",
                    "tightening_mm", "train_force_kN")
_VARIANT_MEANING = {"paper": "reproduces the paper's Table 4", "consistent": "the printed equations in one sign "
                    "convention", "custom": "switches set one by one"}
_WIND_SHORT = {"worst": "worse of both", "exterior": "exterior", "interior": "interior", "none": "none",
               "with_F_cn": "with F_cn"}
_DERIVED_VALUE = {"track.cant_mm": "cant_mm", "track.overwidening_mm": "overwidening_mm"}
_DERIVED_SOURCE = {"track.cant_mm": "derived: eq. (1)", "track.overwidening_mm": "derived: Table 1"}


#: the twisted track's inputs that may be empty, and what they then stand for (``_twist_empty``)
_TWIST_EMPTY = ("twist.twist_per_mille", "twist.yq_limit")


def _twist_empty(key, case, derived) -> tuple[str, str]:
    """(value shown, from) of an empty twisted-track input (docs/method.md (T1), (T2), (T5))."""
    from ykq_engine import twist
    if key == "twist.twist_per_mille":
        return columns.format_number(twist.twist_per_mille(case), 3), "derived: EN 14363 g_lim (T1)"
    return columns.format_number(twist.yq_limit(case, derived), 3), "derived: Nadal's limit"


def _verdict_html(verdict: str) -> str:
    return (f"<b><span style='color:{VERDICT_COLOURS.get(verdict, '#000')}'>{esc(verdict_word(verdict))}"
            "</span></b>")


# --------------------------------------------------------------------------------------------
# where a value came from, and what a Check's "where" holds
# --------------------------------------------------------------------------------------------

def source_text(key: str, value, defaulted, case_file) -> str:
    """Where the value of ``key`` comes from: derived (cant, over-widening left empty), the
    default (``defaulted``: the keys and sections the case file leaves out), the case file, or
    entered in the application (``case_file`` None: unsaved, or edited since it was saved)."""
    if value is None and key in _DERIVED_SOURCE:
        return _DERIVED_SOURCE[key]
    section = key.split(".", 1)[0].split("[", 1)[0]
    if defaulted is not None and (key in defaulted or section in defaulted):
        return "default (not in the file)"
    return "case file" if case_file is not None else "entered"


def where_parts(check, case) -> dict[str, str]:
    """The parts of a check's "where" (``assessment.Check.where``: wheel or axle, then the wind,
    the coupling end and the contact state where the verdict names them): wheel, state, wind,
    end; a part the verdict does not name is the case's own setting (one wind direction, one
    coupling end) or "any" (no coupling force: every end alike)."""
    parts = [p.strip() for p in check.where.split(",")]
    out = {"wheel": parts[0] if parts else "", "state": check.state, "wind": "", "end": ""}
    for p in parts[1:]:
        if p.startswith("wind towards the "):
            out["wind"] = p[len("wind towards the "):]
        elif p in _END_TEXT.values():
            out["end"] = p
    if not out["wind"]:
        out["wind"] = _WIND_SHORT.get(case.track.wind_direction, case.track.wind_direction)
        if _inert(case):
            out["wind"] = "paper's rule"
    if not out["end"]:
        model = case.method.coupling_model
        out["end"] = "any" if model == "worst" else _END_TEXT.get(model, model)
    if check.name == "Prud'homme":
        out["state"] = ""
    return out


def _inert(case) -> bool:
    from ykq_engine import wind
    return wind.key_is_inert(case.method)


def _wind_setting(case) -> str:
    if _inert(case):
        return "the paper's rule (A2, A5)"
    return WIND_TEXT.get(case.track.wind_direction, case.track.wind_direction)


# --------------------------------------------------------------------------------------------
# the document's HTML
# --------------------------------------------------------------------------------------------

def load_cases_text(result, verdict) -> list[tuple[str, str]]:
    """(item, text) rows of what the verdict assessed."""
    case = result.case
    enabled = [c for c in case.couplings if c.enabled]
    couplings = "; ".join(f"({cr.number}) {cr.label}" for cr in result.cases) or "none"
    wind = _wind_setting(case)
    if case.track.wind_direction == "worst" and "A2" not in wind:
        wind = "both directions (towards the exterior and the interior), each output the worse"
    model = case.method.coupling_model
    ends = _END_TEXT.get(model, model) + (" (each output the worse)" if model == "worst" else "")
    loads = " and ".join(f"{s} wagon" for s in verdict.load_states)
    if case.wagon.payload_t > 0:
        loads += f" (payload {columns.format_compact(case.wagon.payload_t, 3)} t)"
    return [
        ("coupling cases", f"{len(result.cases)} of {len(case.couplings)} enabled: {couplings}"
         if len(enabled) != len(case.couplings) else couplings),
        ("wind", wind),
        ("coupling end", ends),
        ("load states", loads),
        ("speeds", f"0 to V_max = {columns.format_number(result.derived.vmax_kmh, 2)} km/h every "
         f"{VERDICT_STEP_KMH:g} km/h, the table's speeds, refined around each maximum; every admissible "
         "contact state (the worse where there are several)"),
    ]


def title_html(result, verdict, case_file, now, edited=False) -> str:
    case = result.case
    m = case.method
    switches = ", ".join(f"{name.split('_', 1)[0].upper()} {'on' if on else 'off'}" for name, on in m.switches.items())
    rows = [
        ("case name", esc(case.name)),
        ("case file", (esc(str(Path(case_file).resolve())) + (" (edited since it was saved: this report holds the "
                                                             "inputs as edited)" if edited else ""))
         if case_file is not None else "(unsaved case)"),
        ("date", esc(now.strftime("%Y-%m-%d %H:%M"))),
        ("program", f"ykq {esc(__version__)}"),
        ("method", f"variant <b>{esc(m.variant)}</b> ({esc(_VARIANT_MEANING.get(m.variant, ''))}); switches "
                   f"{esc(switches)} (docs/method.md; each switch on the page Inputs, Method)"),
        ("curve", f"R = {columns.format_compact(case.track.radius_m, 3)} m, cant "
                  f"{columns.format_number(result.derived.cant_mm, 1)} mm, V_max "
                  f"{columns.format_number(result.derived.vmax_kmh, 2)} km/h"),
    ]
    rows += [(k, esc(v)) for k, v in load_cases_text(result, verdict)]
    t = verdict.twist
    if t is not None:
        rows.append(("twisted track", esc(f"assessed beside the uniform curve: twist {number_text(t.twist_per_mille)} "
                                         f"\u2030, \u0394Q_t = {number_text(t.unloading_kN)} kN on axle 1 exterior and "
                                         "axle 2 interior (page Twisted track)")))
    n_pass = sum(c.verdict == PASS for c in verdict.cases)
    out = [f"<h1>{esc(TITLE)}</h1>",
           "<p>of a two-axle wagon in a curve, with the buffing and draw-gear moment (quasi-static method)</p>",
           f"<p style='font-size:12pt'><b>{esc(case.name)}</b></p>",
           html_table(("item", "value"), [[f"<b>{esc(k)}</b>", v] for k, v in rows], widths=(18, 82)),
           f"<h2>Verdict: {_verdict_html(verdict.verdict)} \u2014 {n_pass} of {len(verdict.cases)} "
           f"coupling case{'s' if len(verdict.cases) != 1 else ''} pass</h2>"]
    summary = []
    for c in verdict.cases:
        nadal = c.checks[0]  # the twisted track's checks follow the uniform curve's three (twist.enabled)
        worst = (f"Y/Q flange {number_text(nadal.value)} at {number_text(nadal.speed_kmh, 2)} km/h"
                 if not math.isnan(nadal.value) else "no admissible point")
        summary.append([esc(f"({c.number}) {c.label}"), _verdict_html(c.verdict), esc(worst)])
        if verdict.twist is not None:  # the twisted track's Y/Q and limiting twist beside it
            yq_t = next(k for k in c.checks if k.name == TWIST_YQ)
            lt = c.limiting_twist
            summary[-1].append(esc((f"Y/Q flange {number_text(yq_t.value)}" if not math.isnan(yq_t.value)
                                   else "no admissible point")
                                  + (f"; limiting twist {_per_mille(lt.per_mille)} \u2030"
                                     if lt is not None and not math.isnan(lt.per_mille) else "")))
    heads = ("coupling case", "verdict", "worst flanging-wheel Y/Q")
    if verdict.twist is not None:
        out.append(html_table(heads + ("twisted track",), summary, widths=(33, 11, 28, 28)))
    else:
        out.append(html_table(heads, summary, widths=(45, 18, 37)))
    out.append(f"<p class='small'>{esc(limits_text(verdict, case))}</p>")
    out.append(signature_html())
    return "".join(out)


def signature_html() -> str:
    # three empty lines of room in each row to write in
    room = "<br>" * 3
    rows = "".join(f"<tr><td width='16%'><b>{role}</b>{room}</td><td width='30%'></td><td width='20%'></td>"
                   "<td width='34%'></td></tr>" for role in ("Prepared", "Checked", "Approved"))
    return ("<h2>Sign-off</h2><table class='sign' border='1' width='100%' cellspacing='0' cellpadding='4'>"
            "<thead><tr><th align='left'></th><th align='left'>name</th><th align='left'>date</th>"
            f"<th align='left'>signature</th></tr></thead>{rows}</table>")


def verdict_html(result, verdict) -> str:
    case = result.case
    several = len(verdict.load_states) > 1
    rows: list = []
    for c in verdict.cases:
        rows.append(f"<b>({c.number}) {esc(c.label)}</b>: {_verdict_html(c.verdict)} \u2014 {c.n_points} speeds "
                    "assessed")
        for k in c.checks:
            unit = " kN" if "kN" in k.quantity else ""
            what = _TWIST_QUANTITY.get(k.name) or ('|&Sigma;Y| [kN]' if unit else 'Y/Q flange')
            name = f"{esc(k.name)}<br>{what}"
            if math.isnan(k.value):
                rows.append([name, "\u2013", "\u2013", "no admissible point", "", "", "", "",
                             number_text(k.limit) + unit, "\u2013", _verdict_html(NOT_ASSESSABLE)])
                continue
            w = where_parts(k, case)
            if k.name in TWIST_CHECKS:
                w["state"] = "twisted track"
            result_text = ("pass" if k.passed else "<b><span style='color:#b71c1c'>EXCEEDED</span></b>")
            rows.append([name, number_text(k.value), number_text(k.speed_kmh, 2), esc(w["wheel"]),
                         esc(w["state"]), esc(w["wind"]), esc(w["end"]), esc(k.load_state) if several else "empty",
                         number_text(k.limit) + unit, margin_text(k.margin), result_text])
        extra = []
        if c.n_not_assessable and c.first_not_assessable is not None:
            speed, msg = c.first_not_assessable
            extra.append(f"not assessable (no admissible contact state) at {c.n_not_assessable} of {c.n_points} "
                         f"speeds, first at {number_text(speed, 2)} km/h: {msg}")
        if c.n_several:
            extra.append(f"several admissible contact states at {c.n_several} of {c.n_points} speeds: the worse "
                         "is assessed")
        for text in extra:
            rows.append(f"<i>{esc(text)}</i>")
    headers = ("limit", "worst value", "at V [km/h]", "wheel / axle", "contact state", "wind", "coupling end",
               "load", "limit value", "margin", "result")
    out = ["<h2 style='page-break-before: always'>Verdict per coupling case</h2>",
           f"<p>{esc(limits_text(verdict, case))}</p><p style='font-size:4pt'>&nbsp;</p>",
           html_table(headers, rows, widths=(11, 7, 7, 12, 9, 8, 10, 6, 9, 9, 12), numeric=(1, 2, 8, 9)),
           "<p class='small'>worst value: the largest over the speeds with an admissible contact state; "
           "wheel: the flanging wheel of the largest Y/Q (exterior or interior wheel of axle 1 or 2); "
           f"wind: towards the exterior or the interior of the curve (the case's wind: {esc(_wind_setting(case))}); "
           "any: no coupling force, every end alike; coupling end: the end of the wagon angled "
           "against its neighbour (front end: a curve entry; rear end: a curve exit; both ends: a uniform "
           "curve); margin = limit \u2212 value (negative: exceeded).</p>"]
    if verdict.twist is not None:
        out.append(twist_html(verdict))
    out.append("<h3>Notes</h3>")
    notes = list(verdict.notes)
    within = within_radius_note(verdict.radius_m)
    if within:
        notes.append(within)
    if not any(c.n_several for c in verdict.cases):
        notes.append("one admissible contact state at every speed assessed")
    out.append("<ul>" + "".join(f"<li>{esc(n)}</li>" for n in notes) + "</ul>")
    return "".join(out)


_TWIST_QUANTITY = {TWIST_YQ: "Y/Q flange", TWIST_UNLOADING: "&Delta;Q/Q0"}


def _per_mille(x: float) -> str:
    return "not reached" if math.isnan(x) else number_text(x, 3)


def twist_html(verdict) -> str:
    """The twisted-track load case (``verdict.twist``, docs/method.md "Twisted track"): what it
    rests on (the twist and its source, k_t or the measured unloading, dQ_t, the limits and their
    sources), per coupling case the flanging wheel's Y/Q on twisted track and its unloading
    dQ/Q0 with their limits and margins and the limiting twist, and the verdict's line as
    ``ykq-engine check`` words it (the twisted track governs, exceeds its limits in ...)."""
    from ykq_engine.io.workbook import twist_summary_lines, twist_verdict_line
    t = verdict.twist
    rows: list = []
    for c in verdict.cases:
        checks = {k.name: k for k in c.checks}
        yq, un = checks[TWIST_YQ], checks[TWIST_UNLOADING]
        lt = c.limiting_twist
        have = not math.isnan(yq.value)
        failed = [k for k in (yq, un) if not k.passed and not math.isnan(k.value)]
        result_text = ("<b><span style='color:#b71c1c'>EXCEEDED</span></b>" if failed
                       else "pass" if have else _verdict_html(NOT_ASSESSABLE))
        if c.twist_governs and c.verdict != NOT_ASSESSABLE:  # as check prints it: "the twisted track governs"
            result_text += "<br><b>governs</b>"
        where = ", ".join(p for p in (yq.where.split(", twisted track")[0],
                                      f"{yq.load_state} wagon" if len(verdict.load_states) > 1 else "") if p)
        rows.append([esc(f"({c.number}) {c.label}"), number_text(yq.value) if have else "\u2013",
                     number_text(yq.speed_kmh, 2) if have else "\u2013", esc(where) if have else "no admissible point",
                     number_text(yq.limit), margin_text(yq.margin) if have else "\u2013", number_text(un.value),
                     number_text(un.limit), margin_text(un.margin),
                     _per_mille(lt.yq_per_mille) if lt is not None else "\u2013",
                     _per_mille(lt.unloading_per_mille) if lt is not None else "\u2013", result_text])
        if lt is not None and lt.yq_reason:
            rows.append(f"<i>({c.number}) limiting twist of the Y/Q: {esc(lt.yq_reason)}</i>")
    headers = ("coupling case", "Y/Q flange", "at V [km/h]", "wheel, coupling end", "limit", "margin",
               "&Delta;Q/Q0", "limit", "margin", "limiting twist Y/Q [\u2030]",
               "limiting twist &Delta;Q/Q0 [\u2030]", "result")
    lines = twist_summary_lines(verdict)
    note = twist_verdict_line(verdict)
    alone = ", ".join(columns.format_number(x, 3) for x in t.unloading_ratio)
    # on a page of its own (the verdict table above fills its pages), what the checks rest on in
    # the table's head: never apart from the table
    title = f"<span style='font-size:{TABLE_PT}pt; font-weight:normal'>{'<br>'.join(esc(x) for x in lines)}</span>"
    return "".join([
        "<h2 style='page-break-before: always'>Twisted track</h2>",
        html_table(headers, rows, widths=(13, 7, 7, 13, 6, 7, 7, 6, 7, 8, 8, 11), numeric=tuple(range(4, 11)) + (1, 2),
               title=title),
        f"<p><b>{esc(note)}</b></p>",
        "<p class='small'>Y/Q flange: the flanging wheel's Y/Q with the twist's unloading dQ_t on axle 1 "
        "exterior and axle 2 interior (the worse of every admissible state, wind and coupling end); "
        "&Delta;Q/Q0: the unloading of axle 1's exterior wheel, the twist's and the curve's, the largest over "
        f"the speeds (the twist's alone: dQ_t/Q0 = {esc(alone)}); "
        "limiting twist: the twist at which that quantity reaches its limit (the smaller over the load "
        "states); governs: a twisted-track check has the case's highest utilisation (value / limit).</p>"])


def diagrams_html(images) -> str:
    """``images``: (title, resource name, width in the document's pixels, caption) per diagram."""
    out = ["<h2 style='page-break-before: always'>Diagrams</h2>"]
    for k, (title, name, width, caption) in enumerate(images):
        brk = " style='page-break-before: always'" if k and k % 2 == 0 else ""
        out.append(f"<h3{brk}>{esc(title)}</h3><p align='center'><img src='{name}' width='{width}'></p>"
                   f"<p class='small'>{caption}</p>")
    return "".join(out)


def inputs_html(result, case_file, defaulted) -> str:
    from ykq_engine.profiles import pair as profile_pair
    case = result.case
    out = ["<h2 style='page-break-before: always'>Inputs</h2>",
           "<p class='small'>Every input of the case with its unit and where its value comes from; meaning and "
           "equation as the program defines them (the paper's equation numbers, docs/method.md).</p>"]
    headers = ("input", "value", "unit", "from", "meaning", "equation")
    widths = (25, 10, 6, 10, 35, 14)

    def row(key, value, spec, src=None):
        name = input_label(key)
        first = (f"{esc(name)}<br><span style='{KEY_STYLE}'>{esc(key)}</span>" if name else esc(key))
        return [first, esc(value_text(value)), esc(spec.unit),
                esc(src or source_text(key, value, defaulted, case_file)), esc(spec.meaning), esc(spec.equation)]

    geo = profile_pair.case_geometry(case)
    for section, title in _SECTIONS:
        rows = []
        for key, spec in FIELDS.items():
            if not key.startswith(section + "."):
                continue
            if key.startswith("contact.profile.") and geo is None:
                continue  # a table of points: no pair
            value = case.get(key)
            if value is None and key in _TWIST_EMPTY:  # what an empty twisted-track input stands for
                shown, src = _twist_empty(key, case, result.derived)
                row_ = row(key, value, spec, src)
                row_[1] = esc(shown)
                rows.append(row_)
                continue
            if value is None and key in _DERIVED_VALUE:
                row_ = row(key, value, spec)
                row_[1] = esc(columns.format_number(getattr(result.derived, _DERIVED_VALUE[key]), 1))
                rows.append(row_)
                continue
            rows.append(row(key, value, spec))
        if section == "contact":
            prof = case.contact.profile
            what = ("a wheel/rail pair: the equilibrium reads its rolling-radius difference" if geo is not None else
                    f"the rolling-radius difference \u0394r against y, a table of {len(prof.lateral_mm)} points")
            rows.append([esc("Wheel profile"), esc(prof.name), "",
                         esc(source_text("contact.profile", 0, defaulted, case_file)), esc(what), "eqs. (11)-(12)"])
        if section == "coupling_geometry":
            buf = case.coupling_geometry.buffer
            rows.append([esc("Buffer characteristic"), esc(f"{len(buf.stroke_mm)} points"), "",
                         esc(source_text("coupling_geometry.buffer", 0, defaulted, case_file)),
                         esc(f"buffer force against stroke: {buf.name}"), "coupling-geometry.md (CG8)"])
        out.append(html_table(headers, rows, widths, title=esc(title)))
    out.append(couplings_html(result, case_file, defaulted))
    out.append(method_html(result, case_file, defaulted))
    decimals = [q.decimals for q in columns.DERIVED.values()]
    rows = [[esc(sym), number_text(float(v), d if d is not None else 3), esc(unit), esc(meaning)]
            for (sym, v, unit, meaning), d in zip(result.derived.as_rows(), decimals, strict=True)]
    out.append(html_table(("symbol", "value", "unit", "meaning"), rows, (14, 10, 8, 68), numeric=(1,),
                      title="Derived values"))
    return "".join(out)


def couplings_html(result, case_file, defaulted) -> str:
    case = result.case
    loads = result.derived.coupling
    headers = ["input [unit]"] + [f"({i}) {esc(c.label)}" for i, c in enumerate(case.couplings, 1)]
    rows = []
    for name in _COUPLING_INPUTS:
        spec = FIELDS[f"coupling.{name}"]
        values = []
        for c in case.couplings:
            v = getattr(c, name)
            values.append(esc("geometric lever (CG10)" if name == "bg_m" and v is None else value_text(v)))
        unit = f" [{esc(spec.unit)}]" if spec.unit else ""
        rows.append([f"{esc(input_label('coupling.' + name) or name)}{unit}<br><span style='{KEY_STYLE}'>"
                     f"coupling.{esc(name)}</span>"] + values)
    if loads is not None:
        for q in columns.COUPLING:
            vals = loads.quantity(q.key)
            unit = f" [{esc(q.unit)}]" if q.unit and q.unit != "-" else ""
            rows.append([f"<i>{esc(q.symbol)}{unit} at R = {columns.format_compact(case.track.radius_m, 3)} m</i>"]
                        + [number_text(float(v), 3) for v in vals])
    n = len(case.couplings)
    widths = [24] + [max(8, 76 // max(n, 1))] * n
    src = source_text("coupling.label", 0, defaulted, case_file)
    title = (f"Coupling cases<br><span style='font-size:{TABLE_PT}pt; font-weight:normal'>from: {esc(src)}; the "
             "rows in italics are computed at the case's radius (entered, or from the coupling geometry)</span>")
    return html_table(headers, rows, widths, numeric=tuple(range(1, n + 1)), title=title)


def method_html(result, case_file, defaulted) -> str:
    case = result.case
    m = case.method
    headers = ("input", "value", "from", "meaning", "equation")
    widths = (22, 10, 10, 44, 14)
    rows = []
    for key in ["method.variant"] + [f"method.{n}" for n in m.switches] + ["method.coupling_model"]:
        spec = FIELDS[key]
        name = key.split(".", 1)[1]
        first = (f"{esc(name.split('_', 1)[0].upper())}<br><span style='{KEY_STYLE}'>{esc(key)}</span>"
                 if name in m.switches else esc(key))
        rows.append([first, esc(value_text(case.get(key))), esc(source_text(key, 0, defaulted, case_file)),
                     esc(spec.meaning), esc(spec.equation)])
    return html_table(headers, rows, widths, title="Method")


# --------------------------------------------------------------------------------------------
# the diagrams
# --------------------------------------------------------------------------------------------

def _caption(result) -> str:
    """The caption of a diagram (plain text): the markers of the contact states drawn."""
    states = {str(p) for cr in result.cases for p in cr.position[np.asarray(cr.admissible, dtype=bool)]}
    marks = ", ".join(f"{glyph} {name}" for name, (_, glyph) in SYMBOLS.items() if name in states)
    bad = any(not np.all(cr.admissible) for cr in result.cases)
    text = (f"Markers: the contact state ({marks})"
            + ("; \u2715 a point without an admissible contact state (not assessable)" if bad else "")
            + ". Dashed vertical line: V_max. Curves: one per coupling case, colour and line style by its number.")
    return text


def _limit_labels_clear_of_curves(plot) -> None:
    """Each limit line's label at the end of the line (left or right) where the curves are
    farther from the line, so that a curve crossing the label does not hide it (a picture of the
    report only; the window's diagrams are not changed)."""
    x_lo, x_hi = plot.x_range
    ends = {"left": (x_lo, x_lo + 0.3 * (x_hi - x_lo)), "right": (x_hi - 0.3 * (x_hi - x_lo), x_hi)}
    for line in plot.limits.values():
        gap = {}
        for side, (a, b) in ends.items():
            near = [np.abs(np.asarray(c.yData)[(c.xData >= a) & (c.xData <= b)] - line.value())
                    for c in plot.main_curves() if c.xData is not None]
            values = np.concatenate(near) if near else np.array([])
            values = values[np.isfinite(values)]
            gap[side] = float(values.min()) if values.size else math.inf
        if gap["left"] > gap["right"]:
            line.label.anchors = [(0, 1), (0, 1)]
            line.label.setPosition(0.015)


def diagram_images(result, verdict, width_px: int = PICTURE_WIDTH_PX) -> list[tuple[str, QImage, str]]:
    """(title, picture, caption) of Y1 and the flanging wheel's Y/Q per load state, drawn as File >
    Export plot draws them (``ResultPlots.export_plot``)."""
    import pyqtgraph.exporters as exporters

    from .plots import ResultPlots
    plots = ResultPlots()
    plots.setAttribute(Qt.WidgetAttribute.WA_DontShowOnScreen)
    out = []
    try:
        for state in verdict.load_states:
            if state == "loaded":
                plots.load_state.setCurrentIndex(plots.load_state.findData("loaded"))
            plots.show_result(result, verdict)
            plots.set_quotient("flange")
            shown = plots.result
            suffix = f" \u2014 {state} wagon" if len(verdict.load_states) > 1 else ""
            for which, title in (("Y1", "Guiding force Y1 on axle 1 against V"),
                                 ("YQ", "Y/Q of the flanging wheel against V, with Nadal's limit and the Y/Q limit")):
                plot = plots.export_plot(which, width_px)
                if which == "YQ":
                    _limit_labels_clear_of_curves(plot)
                try:
                    ex = exporters.ImageExporter(plot.getPlotItem())
                    ex.parameters()["width"] = width_px
                    image = ex.export(toBytes=True)
                finally:
                    plot.close()
                    plot.deleteLater()
                caption = _caption(shown)
                if which == "Y1":
                    caption = ("Y1: the force of the track on the leading axle, positive towards the exterior of "
                               "the curve. " + caption)
                else:
                    caption = ("Y/Q of the flanging wheel: its lateral force over its load, positive when it "
                               "presses the flange against its rail (the quantity the limits apply to). "
                               + caption)
                    if result.case.twist.enabled:
                        caption += (" Dotted: the flanging wheel's Y/Q on twisted track, in its case's colour "
                                    "(its limit and margins: page Twisted track).")
                out.append((title + suffix, image, caption))
    finally:
        plots.deleteLater()
    return out


# --------------------------------------------------------------------------------------------
# the pages
# --------------------------------------------------------------------------------------------

def _px(mm: float) -> float:
    return mm / 25.4 * RESOLUTION_DPI


def build_document(result, verdict, case_file=None, defaulted=None, now=None, device=None,
                   edited=False) -> QTextDocument:
    """The report's text laid out for ``device`` (the PDF writer: its resolution sets the
    fonts' size), paged to the body of an A4 page."""
    now = now or _dt.datetime.now().astimezone()
    doc = QTextDocument()
    if device is not None:
        doc.documentLayout().setPaintDevice(device)
    font = QFont(QApplication.font())
    font.setPointSizeF(FONT_PT)
    # no ligatures: a reader's search for "flange" finds the text as typed
    for tag in ("liga", "clig"):
        font.setFeature(QFont.Tag(tag), 0)
    doc.setDefaultFont(font)
    doc.setDefaultStyleSheet(CSS)
    doc.setDocumentMargin(0)
    body_w = _px(210.0 - 2 * MARGIN_MM)
    body_h = _px(297.0 - 2 * MARGIN_MM)
    doc.setPageSize(QSizeF(body_w, body_h))
    images = []
    # an image's width in the document is in pixels of 96 dpi (Qt scales it to the device)
    width_doc = round((210.0 - 2 * MARGIN_MM) / 25.4 * 96 * 0.97)
    for k, (title, image, caption) in enumerate(diagram_images(result, verdict)):
        name = f"ykq-diagram-{k}.png"
        doc.addResource(QTextDocument.ResourceType.ImageResource, QUrl(name), image)
        images.append((title, name, width_doc, esc(caption)))
    source_file = None if edited else case_file  # the inputs' "from": entered where edited
    text = (title_html(result, verdict, case_file, now, edited) + verdict_html(result, verdict)
            + diagrams_html(images) + s_curve_html(result, doc, width_doc)
            + inputs_html(result, source_file, defaulted))
    doc.setHtml(f"<html><body>{text}</body></html>")
    return doc


def paint_pages(doc: QTextDocument, writer: QPdfWriter, header: str, date_text: str) -> int:
    """Paint ``doc`` page by page on ``writer`` with the header and "page n of N"; returns N."""
    n_pages = doc.pageCount()
    body = QRectF(_px(MARGIN_MM), _px(MARGIN_MM), doc.pageSize().width(), doc.pageSize().height())
    small = QFont(doc.defaultFont())
    small.setPointSizeF(7.5)
    painter = QPainter(writer)
    try:
        for i in range(n_pages):
            if i:
                writer.newPage()
            painter.save()
            painter.setClipRect(body)
            painter.translate(body.left(), body.top() - i * body.height())
            ctx = QAbstractTextDocumentLayout.PaintContext()
            ctx.clip = QRectF(0, i * body.height(), body.width(), body.height())
            doc.documentLayout().draw(painter, ctx)
            painter.restore()
            painter.setFont(small)
            painter.setPen(QPen(QColor("#424242")))
            top = QRectF(body.left(), body.top() - _px(HEADER_MM), body.width(), _px(HEADER_MM * 0.8))
            painter.drawText(top, Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignBottom, header)
            painter.drawText(top, Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignBottom, date_text)
            painter.setPen(QPen(QColor("#9e9e9e"), _px(0.2)))
            painter.drawLine(top.bottomLeft(), top.bottomRight())
            bottom = QRectF(body.left(), body.bottom() + _px(HEADER_MM * 0.2), body.width(), _px(HEADER_MM * 0.8))
            painter.drawLine(bottom.topLeft(), bottom.topRight())
            painter.setPen(QPen(QColor("#424242")))
            painter.drawText(bottom, Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignTop, f"ykq {__version__}")
            painter.drawText(bottom, Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignTop,
                             f"page {i + 1} of {n_pages}")
    finally:
        painter.end()
    return n_pages


def pdf_bytes(result, verdict=None, case_file=None, defaulted=None, now=None, edited=False) -> bytes:
    """The report of ``result`` (``ykq_engine.sweep``) as the bytes of a PDF file: ``verdict``
    its ``assess`` (computed when None), ``case_file`` the file it was read from, ``defaulted``
    the inputs that file leaves out (``io.casefile.read_case``), ``edited`` True when the case was
    edited since it was read or saved."""
    if QApplication.instance() is None:
        raise RuntimeError("the PDF report needs a QApplication (ykq_gui.pdf_report.ensure_application)")
    verdict = verdict or assess(result)
    now = now or _dt.datetime.now().astimezone()
    data = QByteArray()
    buffer = QBuffer(data)
    buffer.open(QIODevice.OpenModeFlag.WriteOnly)
    writer = QPdfWriter(buffer)
    writer.setResolution(RESOLUTION_DPI)
    writer.setPageLayout(QPageLayout(QPageSize(QPageSize.PageSizeId.A4), QPageLayout.Orientation.Portrait,
                                     QMarginsF(0, 0, 0, 0), QPageLayout.Unit.Millimeter))
    case = result.case
    writer.setTitle(f"ykq report: {case.name}")
    writer.setCreator(f"ykq {__version__}")
    doc = build_document(result, verdict, case_file, defaulted, now, device=writer, edited=edited)
    header = f"{case.name} \u2014 R = {columns.format_compact(case.track.radius_m, 3)} m \u2014 verdict " \
             f"{verdict_word(verdict.verdict)}"
    paint_pages(doc, writer, header, now.strftime("%Y-%m-%d %H:%M"))  # its painter's end() ends the PDF
    del doc
    buffer.close()
    return bytes(data.data())


def ensure_application() -> QApplication:
    """The running QApplication, or a new one (the command line)."""
    app = QApplication.instance()
    if app is None:
        app = QApplication(["ykq-engine"])
    assert isinstance(app, QApplication)  # ykq creates no bare QCoreApplication
    return app


def write_pdf(result, path, verdict=None, case_file=None, defaulted=None, now=None, edited=False) -> Path:
    """Write the report of ``result`` to ``path`` atomically (``pdf_bytes``); returns the file
    written. The target is checked before the report is drawn."""
    ensure_application()
    check_target(path)
    return write_atomic(path, pdf_bytes(result, verdict, case_file, defaulted, now, edited))


def write_pdf_with_s_curve(result, path, propel_result=None, **options) -> Path:
    """``write_pdf`` with the S-curve section whatever the case's [propel] (also its defaults:
    ``ykq-engine report CASE --pdf OUT --propel``); ``propel_result``: ``propelling.s_curve.propel`` of the
    case where it is at hand (computed when None)."""
    if propel_result is None:
        from ykq_engine.propelling.s_curve import propel
        propel_result = propel(result.case)
    token = S_CURVE_ASKED.set(propel_result)
    try:
        return write_pdf(result, path, **options)
    finally:
        S_CURVE_ASKED.reset(token)
