"""The Inputs sheet of both workbooks (the sweep's, ``report``, and the study's, ``io.workbook_study``)
and, with a wheel/rail pair, the Contact sheet after it (``inputs_sheets``).

``Inputs``   report information (ykq version, date, case file), every input (key, value,
             unit, meaning, equation), the coupling cases, the method switches, the derived
             values and the profile points; with a wheel/rail pair also its profiles (names,
             files), r_ref, the flange contact, the flange angle and the conicity.
``Contact``  with a wheel/rail pair only: its contact table (Delta r and gamma of both wheels
             every PAIR_LISTING_STEP_MM, profiles.contact_geometry.TABLE_COLUMNS), a sheet of its own.

Pure numerics and openpyxl: no Qt.
"""

from __future__ import annotations

import datetime as _dt
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, SupportsFloat

import numpy as np
from openpyxl.styles import Alignment, Font
from openpyxl.utils import get_column_letter

from .. import columns
from ..case import FIELDS, Case
from ..profiles import pair as profile_pair
from ..profiles.contact_geometry import TABLE_COLUMNS, table
from ..profiles.delta_r import Profile
from ..version import __version__
from . import workbook_cells as wc
from .atomic import StrPath

if TYPE_CHECKING:
    from openpyxl import Workbook
    from openpyxl.worksheet.worksheet import Worksheet

    from ..derived import Derived
    from ..profiles.pair import PairGeometry
    from ..sweeping import SweepResult

__all__ = ["INPUTS_SHEET", "CONTACT_SHEET", "CONTACT_HEADER_ROW", "PAIR_LISTING_STEP_MM", "inputs_sheets"]

INPUTS_SHEET = "Inputs"

_SECTION_TITLES = {
    "wagon": "Wagon",
    "track": "Track",
    "contact": "Wheel-rail contact",
    "speed": "Speed grid",
    "limits": "Limits (assessment)",
    "twist": "Twisted track (docs/method.md, \"Twisted track\"; assessed where twist.enabled)",
    "method": "Method",
    "coupling_geometry": "Coupling geometry (docs/coupling-geometry.md)",
    "propel": "Propelling through an S-curve (ykq-engine propel)",
}

_OPTIONAL_TEXT = {
    "track.cant_mm": "from eq. (1)",
    "track.overwidening_mm": "from Table 1",
    "twist.twist_per_mille": "EN 14363's test twist g_lim (T1)",
    "twist.measured_unloading": "from twist.stiffness_kN_per_mille",
    "twist.yq_limit": "Nadal with the flange angle in use",
}


#: the inputs of a coupling case on the Inputs sheet, in this order
_COUPLING_INPUTS = ("label", "enabled", "preset", "force_from", "compression_mm", "force_kN", "bg_m",
                    "tightening", "tightening_mm", "train_force_kN")
#: where each computed coupling value comes from
_COUPLING_EQUATIONS = {"C_T_mm": "entered or (CG6)-(CG7)", "F_buffer_kN": "entered or (CG8)",
                       "BG_m": "entered or (CG10)", "M_TLC_kNm": "eq. (19), (CG10)", "F_c_kN": "(CG11)"}


def _inputs_sheet(ws: Worksheet, result: SweepResult, case_file: StrPath | None, now: _dt.datetime) -> None:
    case = result.case
    cols = ("key", "value", "unit", "meaning", "equation")
    widths = (42, 34, 8, 72, 24)
    for j, w in enumerate(widths, 1):
        ws.column_dimensions[get_column_letter(j)].width = w
    head = dict(font=wc.BOLD, fill=wc.HEADER_FILL, border=wc.BOX)
    row = 1

    def section(title: str) -> None:
        nonlocal row
        row += 1 if row > 1 else 0
        wc.text(ws, row, 1, title, font=Font(bold=True, size=12))
        row += 1

    def header(names: Sequence[str] = cols) -> None:
        nonlocal row
        for j, name in enumerate(names, 1):
            wc.text(ws, row, j, name, **head)
        row += 1

    def line(key: str, value: SupportsFloat | str | None, unit: str = "", meaning: str = "",
             equation: str = "") -> None:
        nonlocal row
        wc.text(ws, row, 1, key, border=wc.BOX, alignment=wc.TOP_WRAP)
        cell = wc.value(ws, row, 2, value, border=wc.BOX)
        cell.alignment = Alignment(horizontal="left", vertical="top", wrap_text=True)
        wc.text(ws, row, 3, unit, border=wc.BOX, alignment=wc.TOP_WRAP)
        wc.text(ws, row, 4, meaning, border=wc.BOX, alignment=wc.TOP_WRAP)
        wc.text(ws, row, 5, equation, border=wc.BOX, alignment=wc.TOP_WRAP)
        # every wrapped cell of the row, the equation too (LibreOffice does not grow the rows of an
        # xlsx by itself: a line more than the row holds prints over the next row)
        texts = [(key, widths[0]), (unit, widths[2]), (meaning, widths[3]), (equation, widths[4])]
        if isinstance(value, str):
            texts.append((value, widths[1]))
        if max(wc.text_lines(t, w) for t, w in texts) > 1:
            wc.fit_row(ws, row, texts)
        row += 1

    section("Report")
    header(("item", "value"))
    line("program", f"ykq {__version__}")
    line("date", now.isoformat(timespec="seconds"))
    if case_file is None:
        line("case file", "(unsaved case)")
    else:
        p = Path(case_file)
        line("case file", p.name)
        full = str(p.resolve())
        if full != p.name:
            line("case file path", full)
    line("case name", case.name)

    section("Case")
    header()
    line("name", case.name, FIELDS["name"].unit, FIELDS["name"].meaning)

    for sec in ("wagon", "track", "contact", "speed", "limits", "twist"):
        section(_SECTION_TITLES[sec])
        header()
        for key, spec in FIELDS.items():
            if not key.startswith(sec + "."):
                continue
            value = case.get(key)
            if value is None and key in _OPTIONAL_TEXT:
                value = _OPTIONAL_TEXT[key]
            line(key, value, spec.unit, spec.meaning, spec.equation)
        if sec == "contact":
            prof = case.contact.profile
            geo = profile_pair.case_geometry(case)
            if geo is None:
                assert isinstance(prof, Profile)  # no wheel/rail pair: a table of points
                line("contact.profile.name", prof.name, "", "wheel profile by points (S78: bundled table)",
                     "eqs. (11)-(12)")
                line("contact.profile.points", len(prof.lateral_mm), "",
                     "number of profile points (listed at the end of this sheet)")
            else:
                t = geo.delta_r
                line("contact.profile.name", prof.name, "", "wheel/rail pair: the equilibrium reads its "
                     "single-wheel table dr(y), computed from the profiles", "method.md: Wheel profile")
                line("contact.profile.points", len(t.lateral_mm), "",
                     f"points of that table, every {profile_pair.TABLE_STEP_MM:g} mm from {t.lateral_mm[0]:g} mm "
                     f"to the flange contact y_f (every {PAIR_LISTING_STEP_MM:g} mm of it listed at the end "
                     f"of this sheet); the contact table of both wheels: sheet {CONTACT_SHEET}")
                _pair_rows(case, result.derived, geo, section, header, line)

    section(_SECTION_TITLES["coupling_geometry"])
    header()
    for key, spec in FIELDS.items():
        if key.startswith("coupling_geometry."):
            line(key, case.get(key), spec.unit, spec.meaning, spec.equation)
    buf = case.coupling_geometry.buffer
    line("coupling_geometry.buffer.name", buf.name, "", "buffer characteristic by points, force against stroke "
         "(listed at the end of this sheet)", "coupling-geometry.md (CG8)")
    line("coupling_geometry.buffer.points", len(buf.stroke_mm), "", "number of points of the buffer characteristic")

    section(_SECTION_TITLES["propel"])
    header()
    for key, spec in FIELDS.items():
        if key.startswith("propel."):
            line(key, case.get(key), spec.unit, spec.meaning, spec.equation)

    loads = result.derived.coupling
    radius = case.track.radius_m
    section("Coupling cases")
    header()
    for i, c in enumerate(case.couplings, 1):
        for name in _COUPLING_INPUTS:
            spec = FIELDS[f"coupling.{name}"]
            value = getattr(c, name)
            if name == "bg_m" and value is None:
                value = "geometric lever (CG10)"
            line(f"coupling[{i}].{name}", value, spec.unit, spec.meaning, spec.equation)
        if loads is None:
            continue
        for q in columns.COUPLING:
            line(f"coupling[{i}].{q.symbol}", loads.quantity(q.key)[i - 1], q.unit,
                 f"computed at R = {radius:g} m: {q.meaning}", _COUPLING_EQUATIONS[q.key])

    section(_SECTION_TITLES["method"])
    header()
    spec = FIELDS["method.variant"]
    line("method.variant", case.method.variant, spec.unit, spec.meaning, spec.equation)
    for name, on in case.method.switches.items():
        spec = FIELDS[f"method.{name}"]
        line(f"method.{name}", bool(on), spec.unit, spec.meaning, spec.equation)
    spec = FIELDS["method.coupling_model"]
    line("method.coupling_model", case.method.coupling_model, spec.unit, spec.meaning, spec.equation)

    section("Derived values")
    header(("symbol", "value", "unit", "meaning"))
    for symbol, value, unit, meaning in result.derived.as_rows():
        line(symbol, float(value), unit, meaning)
        ws.cell(row=row - 1, column=2).number_format = "0.000###"
    line("speeds", int(np.asarray(result.speed_kmh).size), "", "number of speeds of the grid"
         + (" (the last one is V_max)" if case.speed.include_vmax else ""))

    section("Profile points: lateral displacement y and rolling-radius difference dr, both in mm")
    header(("point", "y [mm]", "dr [mm]"))  # the unit is in the headers: no unit column
    prof = _listed_points(case, result.derived)
    for i, (y, d) in enumerate(zip(prof.lateral_mm, prof.delta_r_mm, strict=True), 1):
        wc.number(ws, row, 1, i, number_format="0", border=wc.BOX, alignment=Alignment(horizontal="left"))
        wc.number(ws, row, 2, y, number_format=None, border=wc.BOX, alignment=Alignment(horizontal="left"))
        wc.number(ws, row, 3, d, number_format=None, border=wc.BOX, alignment=Alignment(horizontal="left"))
        row += 1

    section("Buffer characteristic points")
    header(("point", "stroke [mm]", "unit", "force [kN]"))
    for i, (stroke, f) in enumerate(zip(buf.stroke_mm, buf.force_kN, strict=True), 1):
        wc.number(ws, row, 1, i, number_format="0", border=wc.BOX, alignment=Alignment(horizontal="left"))
        wc.number(ws, row, 2, stroke, number_format=None, border=wc.BOX, alignment=Alignment(horizontal="left"))
        wc.text(ws, row, 3, "mm, kN", border=wc.BOX)
        wc.number(ws, row, 4, f, number_format=None, border=wc.BOX, alignment=Alignment(horizontal="left"))
        row += 1

    ws.freeze_panes = "A2"
    wc.print_setup(ws)


#: the listing of a wheel/rail pair's single-wheel table and contact table, mm
PAIR_LISTING_STEP_MM = 0.5


def _listed_points(case: Case, derived: Derived) -> Profile:
    """The profile points listed at the end of the Inputs sheet: a table's own points; for a
    wheel/rail pair its single-wheel table every PAIR_LISTING_STEP_MM over the displacements
    the equilibrium reads, -(y_f + S) .. y_f, and y_f (a bounded listing)."""
    geo = profile_pair.case_geometry(case)
    if geo is None:
        assert isinstance(case.contact.profile, Profile)  # no wheel/rail pair: a table of points
        return case.contact.profile
    y = np.asarray(geo.delta_r.lateral_mm)
    lo = -(derived.flange_contact_mm + derived.overwidening_mm)
    on_step = np.abs(np.round(y / PAIR_LISTING_STEP_MM) * PAIR_LISTING_STEP_MM - y) < 1e-9
    keep = (y >= lo - PAIR_LISTING_STEP_MM) & (on_step | (y == y[-1]))
    return Profile(geo.delta_r.name, tuple(y[keep]), tuple(np.asarray(geo.delta_r.delta_r_mm)[keep]))


def _pair_rows(case: Case, d: Derived, geo: PairGeometry, section: Callable[[str], None],
               header: Callable[[Sequence[str]], None],
               line: Callable[[str, SupportsFloat | str | None, str, str], None]) -> None:
    """The wheel/rail pair's rows of the Inputs sheet (docs/contact-geometry.md, "In a case"):
    its profiles and the numbers the equilibrium and the assessment take from it."""
    pair, setup = case.contact.profile, geo.pair.setup
    assert profile_pair.is_pair(pair)  # the rows of a case with a wheel/rail pair (its geometry: geo)
    section("Wheel and rail profiles (rigid contact geometry, nominal gauge; y + towards the exterior rail)")
    header(("item", "value", "unit", "meaning"))
    for kind in ("wheel", "rail"):
        ref = pair.ref(kind)
        line(f"{kind} profile", ref.name, "", f"as the case names it: {ref.spec}")
        line(f"{kind} file", ref.path or f"bundled ({ref.points.source})", "",
             "the file read (a relative path is taken from the case file's folder)")
        line(f"{kind} points", len(ref.points.y_mm), "", "; ".join(ref.points.notes) or "points of the profile")
    line("r0", setup.nominal_radius_mm, "mm", "nominal rolling radius at the measuring plane (wagon.wheel_radius_m)")
    line("r_ref", geo.reference_radius_mm, "mm", "rolling radius in the centred position (dr = 0 there)")
    line("y_f", geo.flange_contact_mm, "mm", "flange contact: the smallest displacement at which the wheel touches "
         "its rail with the flange (0.01 mm steps); the axles in flange contact sit at +y_f and -(y_f + S), "
         "sigma = 2 y_f + S (in place of track.base_clearance_mm)")
    line("dr(y_f)", geo.delta_r.delta_r_mm[-1], "mm", "the table's last point: the wheel's resting point at the "
         "onset of flange contact, read by the equilibrium")
    line("dr of the flange point at y_f", geo.flange_point_delta_r_mm, "mm",
         "the flange's own contact point at y_f (two-point contact: not read by the equilibrium)")
    used = "used by Nadal's limit" if case.limits.flange_angle_from_profile else \
        "not used: limits.flange_angle_from_profile is off"
    line("flange angle", geo.flange_angle_deg, "deg",
         f"the largest contact angle on the flange over 0..15 mm ({used}); "
         f"Nadal's limit takes {d.flange_angle_deg:.2f} deg: {d.flange_angle_source}")
    line("flank angle", geo.flank_angle_deg, "deg", "the steepest slope of the wheel's flank (geometric check)")
    a = geo.conicity_amplitude_mm
    line("conicity (harmonic)", geo.conicity_harmonic, "-", f"equivalent conicity at {a:g} mm, harmonic linearisation")
    line("conicity (secant)", geo.conicity_secant, "-", f"(dr(y) - dr(-y))/(4 y) at y = {a:g} mm")
    check = profile_pair.curve_check(case, d.overwidening_mm)
    table_e, table_i = geo.delta_r.delta_r_at_mm([d.flange_contact_mm, -(d.flange_contact_mm + d.overwidening_mm)])
    line("dr_e, dr_i at y_f, rigid on the widened track", f"{float(check.right.delta_r_mm[0]):.3f}, "
         f"{float(check.left.delta_r_mm[0]):.3f}", "mm",
         f"both wheels solved at once at y = y_f with S = {d.overwidening_mm:g} mm, against the table's "
         f"{float(table_e):.3f}, {float(table_i):.3f} mm: the single-wheel table cannot know the wheelset's roll "
         "on the widened track (contact-geometry.md, Validation)")


#: the contact table's headers (profiles.contact_geometry.TABLE_COLUMNS name -> symbol and unit), as the CLI's
#: ``ykq-engine contact`` heads them
_CONTACT_HEADERS = {
    "lateral_mm": "y [mm]", "roll_mrad": "roll [mrad]", "rolling_radius_right_mm": "r_R [mm]",
    "rolling_radius_left_mm": "r_L [mm]", "delta_r_right_mm": "dr_R [mm]", "delta_r_left_mm": "dr_L [mm]",
    "contact_angle_right_deg": "gamma_R [deg]", "contact_angle_left_deg": "gamma_L [deg]",
    "two_point_right": "2pt_R", "two_point_left": "2pt_L", "flange_contact_right": "fl_R",
    "flange_contact_left": "fl_L",
}
CONTACT_SHEET = "Contact"
CONTACT_HEADER_ROW = 4  # the headers (symbol and unit), data from row 5 (contact_geometry.TABLE_COLUMNS' order)


def _contact_sheet(ws: Worksheet, case: Case, geo: PairGeometry) -> None:
    """The contact table of both wheels of the pair on the nominal gauge (profiles.contact_geometry.TABLE_COLUMNS)
    every PAIR_LISTING_STEP_MM, on a sheet of its own: a header of symbols and units, the meaning
    of every column, printed portrait on A4 fitted to the width, the header rows on every page."""
    wc.text(ws, 1, 1, f"Contact geometry of the pair {case.contact.profile.name} on the nominal gauge, every "
            f"{PAIR_LISTING_STEP_MM:g} mm", font=Font(bold=True, size=12))
    legend = ("y: wheelset displacement, + towards the right (exterior) rail; r: rolling radius; dr: its growth "
              "from the centred position; gamma: contact angle, + leaning to the track centre; 2pt: two-point "
              "contact (1); fl: the wheel touches with its flange (1); n/a: no contact geometry (a wheel rides on "
              "its flange)")
    n = len(TABLE_COLUMNS)
    for j, (_name, _) in enumerate(TABLE_COLUMNS, 1):
        ws.column_dimensions[get_column_letter(j)].width = 10
    wc.merged_text(ws, 2, 1, n, legend, font=wc.GREY_FONT, alignment=wc.TOP_WRAP)
    wc.fit_row(ws, 2, [(legend, 10 * n)])
    head = dict(font=wc.BOLD, fill=wc.HEADER_FILL, border=wc.BOX, alignment=wc.CENTER_WRAP)
    for j, (name, _meaning) in enumerate(TABLE_COLUMNS, 1):
        wc.text(ws, CONTACT_HEADER_ROW, j, _CONTACT_HEADERS.get(name, name), **head)
    wc.fit_row(ws, CONTACT_HEADER_ROW, [(_CONTACT_HEADERS.get(name, name), 10) for name, _ in TABLE_COLUMNS])
    cols = table(geo.contact)
    y = cols["lateral_mm"]
    row = CONTACT_HEADER_ROW + 1
    flags = ("two_point", "flange_contact")
    for k in np.nonzero(np.abs(np.round(y / PAIR_LISTING_STEP_MM) * PAIR_LISTING_STEP_MM - y) < 1e-9)[0]:
        for j, (name, _) in enumerate(TABLE_COLUMNS, 1):
            fmt = "0.0" if j == 1 else "0" if name.startswith(flags) else "0.000"
            wc.number(ws, row, j, float(cols[name][k]), number_format=fmt, border=wc.BOX)
        row += 1
    ws.freeze_panes = ws.cell(row=CONTACT_HEADER_ROW + 1, column=1).coordinate
    wc.print_setup(ws, f"{CONTACT_HEADER_ROW}:{CONTACT_HEADER_ROW}", orientation="portrait")


def inputs_sheets(wb: Workbook, result: SweepResult, case_file: StrPath | None, now: _dt.datetime) -> list[Worksheet]:
    """The Inputs sheet and, with a wheel/rail pair, the Contact sheet after it."""
    inputs = wb.create_sheet(INPUTS_SHEET)
    _inputs_sheet(inputs, result, case_file, now)
    sheets = [inputs]
    geo = profile_pair.case_geometry(result.case)
    if geo is not None:
        contact = wb.create_sheet(CONTACT_SHEET)
        _contact_sheet(contact, result.case, geo)
        sheets.append(contact)
    return sheets
