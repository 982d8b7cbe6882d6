"""``ykq-engine contact`` (``cli``): the rigid contact geometry of a wheel and a rail profile
(``profiles.contact_geometry``) per lateral displacement, with the flange angle and the equivalent conicity; as
text or CSV.
"""

from __future__ import annotations

import argparse
import io
from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np

from ..case import CaseError
from ..io.safe_text import csv_document, single_line
from ..problems import RANGE, SIZE, Problem
from .common import _out, _write_text_file, check_outputs

if TYPE_CHECKING:
    from ..arrays import FloatArray
    from ..profiles.contact_geometry import ContactPair, ContactSummary


#: the contact table's text columns: TABLE_COLUMNS name -> (header, unit, format)
CONTACT_TEXT = {
    "lateral_mm": ("y", "mm", "{:8.2f}"), "roll_mrad": ("roll", "mrad", "{:8.3f}"),
    "rolling_radius_right_mm": ("r_R", "mm", "{:9.3f}"), "rolling_radius_left_mm": ("r_L", "mm", "{:9.3f}"),
    "delta_r_right_mm": ("dr_R", "mm", "{:8.3f}"), "delta_r_left_mm": ("dr_L", "mm", "{:8.3f}"),
    "contact_angle_right_deg": ("gamma_R", "deg", "{:8.2f}"), "contact_angle_left_deg": ("gamma_L", "deg", "{:8.2f}"),
    "two_point_right": ("2pt_R", "", "{:6.0f}"), "two_point_left": ("2pt_L", "", "{:6.0f}"),
    "flange_contact_right": ("fl_R", "", "{:5.0f}"), "flange_contact_left": ("fl_L", "", "{:5.0f}"),
}
#: option -> ContactSetup field, for the messages
_CONTACT_OPTIONS = {"rail_inclination": "--inclination", "gauge_mm": "--gauge-mm",
                    "flange_back_mm": "--flange-back-mm", "nominal_radius_mm": "--radius-mm",
                    "measuring_plane_mm": "--measuring-plane-mm"}
MAX_CONTACT_ROWS = 4001


def contact_csv_text(table: Mapping[str, FloatArray]) -> str:
    """The contact table as CSV: the TABLE_COLUMNS names, full precision, 'nan' where there is no
    contact (a wheel riding on its flange)."""
    from ..profiles.contact_geometry import TABLE_COLUMNS
    records: list[list[str]] = [[name for name, _ in TABLE_COLUMNS]]
    records += [[repr(float(table[name][k])) for name, _ in TABLE_COLUMNS] for k in range(len(table["lateral_mm"]))]
    return csv_document(records)


def contact_text(pair: ContactPair, table: Mapping[str, FloatArray], s: ContactSummary) -> str:
    """The contact table as text, with the pair's set-up before it and the flange angle, flange
    contact and equivalent conicity (``profiles.contact_geometry.summary`` ``s``) after it."""

    from ..profiles.contact_geometry import TABLE_COLUMNS
    st = pair.setup
    out = io.StringIO()
    for kind, prof in (("wheel", pair.wheel), ("rail", pair.rail)):
        out.write(f"{kind}: {single_line(prof.name)} ({len(prof.y_mm)} points, {single_line(prof.source)})\n")
    out.write(f"gauge {st.gauge_mm:g} mm, flange back {st.flange_back_mm:g} mm, rail inclination "
              f"{st.rail_inclination}, r0 {st.nominal_radius_mm:g} mm at {st.measuring_plane_mm:g} mm from the "
              "flange back; rigid contact, wheelset roll solved, no yaw\n")
    for note in pair.notes:
        out.write(f"note: {note}\n")
    for warning in pair.warnings:
        out.write(f"warning: {warning}\n")
    out.write("y: wheelset displacement, + towards the right rail; dr: growth of the rolling radius from the "
              "centred position; gamma: contact angle, + leaning towards the track centre (flange side)\n\n")
    widths = {name: len(CONTACT_TEXT[name][2].format(0.0)) for name, _ in TABLE_COLUMNS}
    out.write("".join(f"{CONTACT_TEXT[n][0]:>{widths[n]}}" for n, _ in TABLE_COLUMNS).rstrip() + "\n")
    out.write("".join(f"{('[' + CONTACT_TEXT[n][1] + ']') if CONTACT_TEXT[n][1] else '':>{widths[n]}}"
                      for n, _ in TABLE_COLUMNS).rstrip() + "\n")
    for k in range(len(table["lateral_mm"])):
        cells = []
        for n, _ in TABLE_COLUMNS:
            v = float(table[n][k])
            cells.append(CONTACT_TEXT[n][2].format(v) if v == v else f"{'-':>{widths[n]}}")
        out.write("".join(cells).rstrip() + "\n")
    if np.isnan(table["delta_r_right_mm"]).any() or np.isnan(table["delta_r_left_mm"]).any():
        out.write("-: no contact geometry (a wheel rides on its flange: derailed)\n")
    out.write("2pt: two-point contact (1); fl: the wheel touches with its flange (1)\n\n")
    out.write(f"rolling radius in the centred position r_ref = {s.reference_radius_mm:.3f} mm\n")
    if s.flange_contact_lateral_mm == s.flange_contact_lateral_mm:
        out.write(f"flange contact from y = {s.flange_contact_lateral_mm:.2f} mm (right wheel, 0.01 mm steps)\n")
        out.write(f"flange angle {s.flange_angle_deg:.2f} deg (the largest contact angle on the flange over "
                  f"0..15 mm; the flank's steepest slope {s.flank_angle_deg:.2f} deg)\n")
    else:
        out.write("no flange contact within 0..15 mm: no flange angle\n")
    out.write(f"equivalent conicity at {s.conicity_amplitude_mm:g} mm: {s.conicity_harmonic:.4f} (harmonic "
              f"linearisation), {s.conicity_secant:.4f} (secant)\n")
    return out.getvalue()


def _cmd_contact(args: argparse.Namespace) -> int:

    from ..profiles import contact_geometry, pair as profile_pair
    from ..profiles.files import RAIL, WHEEL
    inputs = [(f"{kind} profile file", spec) for kind, spec in (("wheel", args.wheel), ("rail", args.rail))
              if not profile_pair.is_bundled_name(spec)]
    check_outputs([("--csv", args.csv)], inputs)
    setup = contact_geometry.ContactSetup(gauge_mm=args.gauge_mm, flange_back_mm=args.flange_back_mm,
                                   nominal_radius_mm=args.radius_mm, measuring_plane_mm=args.measuring_plane_mm,
                                   rail_inclination=args.inclination)
    bad = [p.replace(key=_CONTACT_OPTIONS.get(p.key.rsplit(".", 1)[-1], p.key)) for p in setup.problems()]
    if not 0.0 < args.max_mm <= 40.0:  # NaN fails too
        bad.append(Problem("--max-mm", args.max_mm, "must be above 0 and at most 40 mm", RANGE))
    if not 0.01 <= args.step_mm <= 5.0:
        bad.append(Problem("--step-mm", args.step_mm, "must be between 0.01 and 5 mm", RANGE))
    elif not bad and 2 * args.max_mm / args.step_mm + 1 > MAX_CONTACT_ROWS:
        bad.append(Problem("--step-mm", args.step_mm, f"gives more than {MAX_CONTACT_ROWS} displacements up to "
                           "--max-mm; use a larger step", SIZE))
    if bad:
        raise CaseError(bad)
    wheel = profile_pair.load_ref(args.wheel, WHEEL).points
    rail = profile_pair.load_ref(args.rail, RAIL).points
    pair = contact_geometry.prepare(wheel, rail, setup)
    n = int(round(2 * args.max_mm / args.step_mm))
    y = np.round(-args.max_mm + args.step_mm * np.arange(n + 1), 10)
    table = contact_geometry.table(contact_geometry.solve(pair, y))
    if args.csv == "-":
        _out(contact_csv_text(table), escape=False)
        return 0
    _out(contact_text(pair, table, contact_geometry.summary(pair)))
    if args.csv is not None:
        _write_text_file(args.csv, [contact_csv_text(table)], "CSV")
    return 0
