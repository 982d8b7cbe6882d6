"""Every output quantity of the engine, in one place: what it is called, its unit, how it is
rounded for display, what it means (with its sign), and which tables show it.

The command line (text table and CSV), the Excel report, the GUI's results table and the
Table 4 check all read the quantities and column sets here. A new output is a new
``CaseResult`` field plus one ``Quantity`` below (and its place in the column sets that show
it); nothing else lists columns.

Rounding: every rounded number that ykq itself writes as text (CLI tables, the Table 4
comparison, the GUI's table, read-out and labels) goes through ``format_number`` (a column of
many through ``format_numbers``, the same rule): the stored double taken to 15 significant
digits, then rounded half away from zero to ``decimals`` places. That is the rule of the
spreadsheet programs (Excel, LibreOffice), which display the workbook's cells from 15
significant digits, and of the paper's Table 4: F_v = 1.0425 kN of the paper case, stored as
1.04249999999999998, shows as 1.043 in the CLI, the GUI, the printed workbook and Table 4 alike.
A value is rounded once, from its full precision, never from an already rounded text. The
derived values shown beside the inputs (``DERIVED``) carry their decimals too, the same as the
results column of the same quantity (F_v, V_max, Q0: 3) or the inputs of the same unit (mm: 1).
CSV files and workbook cells hold the full double (``repr``), never a rounded value; the workbook
cell carries the number format of the same decimals ("0.000").

Sign convention (docs/method.md, "Sign convention"): y points to the exterior of the curve;
forces are forces on the vehicle.

Pure Python and numpy (``format_numbers``): no Qt.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from decimal import ROUND_HALF_UP, Decimal
from typing import TYPE_CHECKING, SupportsFloat

if TYPE_CHECKING:
    from .arrays import FloatArray

#: a double this close (relative) to a half of the last place is decided as a spreadsheet does
_NEAR_TIE = 1e-9


def _spreadsheet_rounded(x: float, decimals: int) -> str:
    """``x`` at 15 significant digits, rounded half away from zero to ``decimals`` places."""
    d = Decimal(f"{x:.15g}").quantize(Decimal(1).scaleb(-decimals), rounding=ROUND_HALF_UP)
    return f"{d:f}"


def format_number(value: SupportsFloat | str, decimals: int) -> str:
    """The one rounding rule for display: the double at 15 significant digits, rounded half
    away from zero to ``decimals`` places (as Excel and LibreOffice display a cell, and as the
    paper rounds): 1.04249999999999998 -> "1.043", -0.0625 -> "-0.063" at 3 places. Python's
    fixed-point formatting where the value is not near a tie (the same result, faster)."""
    x = float(value)
    text = f"{x:.{decimals}f}"
    if math.isfinite(x) and abs(x) < 1e15:  # larger doubles have no fraction to round
        scaled = abs(x) * 10.0 ** decimals
        if math.isfinite(scaled) and abs(scaled - math.floor(scaled) - 0.5) <= _NEAR_TIE * max(1.0, scaled):
            return _spreadsheet_rounded(x, decimals)
    return text


def format_numbers(values: Sequence[SupportsFloat] | FloatArray, decimals: int) -> list[str]:
    """``format_number`` of every value of a sequence (a numpy array: vectorised but for the
    values near a tie)."""
    try:
        import numpy as np
    except ImportError:  # pragma: no cover - numpy is a dependency of the engine
        return [format_number(v, decimals) for v in values]
    x = np.asarray(values, dtype=float).ravel()
    out = [f"{v:.{decimals}f}" for v in x.tolist()]
    with np.errstate(all="ignore"):
        scaled = np.abs(x) * 10.0 ** decimals
        near = np.isfinite(scaled) & (np.abs(x) < 1e15) & \
            (np.abs(scaled - np.floor(scaled) - 0.5) <= _NEAR_TIE * np.maximum(1.0, scaled))
    for k in np.flatnonzero(near).tolist():
        out[k] = _spreadsheet_rounded(float(x[k]), decimals)
    return out


def format_compact(value: SupportsFloat | str, decimals: int) -> str:
    """``format_number`` without trailing zeros: 2.0 -> "2", 42.18603 -> "42.186" (speeds)."""
    text = format_number(value, decimals)
    return text.rstrip("0").rstrip(".") if "." in text else text


@dataclass(frozen=True)
class Quantity:
    """One output quantity: an array over the speeds of every ``CaseResult``."""

    key: str  # the CaseResult attribute, e.g. "Y1_kN"
    symbol: str  # plain text (CLI, CSV, workbook): "Y1"
    display: str  # Unicode, for the screen: "Y\u2081"
    unit: str  # "kN", "km/h", "m"; "-" dimensionless; "" a text quantity
    meaning: str  # what it is, with its sign convention
    decimals: int | None = 3  # places of the rounded display; None: a text quantity
    common: bool = False  # the same for every coupling case (shown once per speed)
    short: str = ""  # a shorter plain symbol for narrow text columns

    @property
    def is_text(self) -> bool:
        return self.decimals is None

    @property
    def places(self) -> int:
        """``decimals`` of a number quantity (a text quantity has none: AssertionError)."""
        assert self.decimals is not None, f"{self.key} is a text quantity: it has no decimals"
        return self.decimals

    @property
    def display_unit(self) -> str:
        """The unit on screen: an en dash for a dimensionless quantity."""
        return "\u2013" if self.unit == "-" else self.unit

    @property
    def header(self) -> str:
        """Plain header: "Y1 [kN]", "Y/Q [-]"; a text quantity has none: "position"."""
        return f"{self.symbol} [{self.unit}]" if self.unit else self.symbol

    @property
    def display_header(self) -> str:
        """Screen header: "Y\u2081 [kN]", "Y/Q [\u2013]"."""
        return f"{self.display} [{self.display_unit}]" if self.unit else self.display

    @property
    def number_format(self) -> str:
        """The spreadsheet number format of the same decimals: "0.000"."""
        return "0." + "0" * self.decimals if self.decimals else "0"

    def format(self, value: SupportsFloat | str) -> str:
        """The value as ykq shows it (``format_number``; text quantities as they are)."""
        return str(value) if self.decimals is None else format_number(value, self.decimals)


def _q(key: str, symbol: str, display: str, unit: str, meaning: str, decimals: int | None = 3, common: bool = False,
       short: str = "") -> Quantity:
    return Quantity(key, symbol, display, unit, meaning, decimals, common, short)


SPEED = _q("speed_kmh", "V", "V", "km/h", "running speed; the last row is V_max when the grid includes it",
           common=True)
F_CN = _q("F_cn_kN", "F_cn", "F_cn", "kN",
          "uncompensated centrifugal force on the body, eq. (23); > 0 towards the exterior of the curve",
          common=True)
F_V = _q("F_v_kN", "F_v", "F_v", "kN",
         "wind force, eq. (24): with A2 (paper) in F_cn's orientation as Table 4 prints it, else the wind "
         "of the reported state (track.wind_direction); > 0 towards the exterior", common=True)
Q_E = _q("Q_e_kN", "Q_e", "Q_e", "kN", "load of the exterior wheel Q0 + dQ, eq. (25)")
Q_I = _q("Q_i_kN", "Q_i", "Q_i", "kN", "load of the interior wheel Q0 - dQ, eq. (25)")
Y1 = _q("Y1_kN", "Y1", "Y\u2081", "kN",
        "guiding force of the track on axle 1, P1 + T_ey1 + T_iy1; < 0: guided by the exterior rail, "
        "> 0: by the interior rail")
#: the paper's Table 4 quotient, named so that it is never read as the flanging wheel's quotient
#: "Y/Q flange" (YQ_flange), which the verdict judges; "Y/Q(T4)" in narrow text columns
Y_OVER_Q = _q("Y_over_Q", "Y/Q (T4) = |Y1|/Q", "Y/Q (T4) = |Y\u2081|/Q", "-",
              "the paper's Table 4 derailment quotient |Y1|/Q_e when Y1 < 0, Y1/Q_i when Y1 > 0 (section 2.2); "
              "always >= 0; not the assessment quotient (Y/Q flange)", short="Y/Q(T4)")
POSITION = _q("position", "position", "position", "",
              "contact state found: secant, rope, free (section 2.1), another contact state, several or none",
              decimals=None, short="pos.")
POLAR_DISTANCE = _q("polar_distance_m", "p", "p", "m", "polar distance of axle 1 from the pole")
P1 = _q("P1_kN", "P1", "P\u2081", "kN",
        "lateral flange force of the rail on axle 1; < 0: the exterior rail pushes the axle inwards")
P2 = _q("P2_kN", "P2", "P\u2082", "kN",
        "lateral flange force of the rail on axle 2; > 0 interior rail (secant), < 0 exterior (rope), 0 free")
T_Y1 = _q("T_y1_kN", "T_y1", "T_y\u2081", "kN", "lateral creep forces of the rails on axle 1 (both wheels)")
T_Y2 = _q("T_y2_kN", "T_y2", "T_y\u2082", "kN", "lateral creep forces of the rails on axle 2 (both wheels)")

# the assessment (docs/method.md: "Contact states", "Wheel forces", "Wind direction"): y towards
# the exterior of the curve; forces of the track on the wheels
_WHEELS = {"e1": "exterior wheel of axle 1", "i1": "interior wheel of axle 1",
           "e2": "exterior wheel of axle 2", "i2": "interior wheel of axle 2"}
ASSESSMENT: tuple[Quantity, ...] = (
    _q("wind", "wind", "wind", "", "the wind in the reported state's equilibrium: exterior, interior or none",
       decimals=None),
    _q("configuration", "state", "state", "", "the contact state the numbers belong to", decimals=None),
    _q("contact_1", "contact 1", "contact 1", "", "flange contact of axle 1: exterior, interior or none",
       decimals=None),
    _q("contact_2", "contact 2", "contact 2", "", "flange contact of axle 2: exterior, interior or none",
       decimals=None),
    _q("y_c1_mm", "y_c1", "y_c\u2081", "mm", "lateral position of axle 1 in the track; > 0 towards the exterior"),
    _q("y_c2_mm", "y_c2", "y_c\u2082", "mm", "lateral position of axle 2 in the track; > 0 towards the exterior"),
    *(_q(f"Y_{w}_kN", f"Y_{w}", f"Y_{w}", "kN", f"lateral force of the track on the {name}: its creep force and "
         "its flange force; > 0 towards the exterior") for w, name in _WHEELS.items()),
    _q("SumY2_kN", "SumY2", "\u03a3Y\u2082", "kN", "Y_e2 + Y_i2, the lateral force on axle 2 (axle 1: Y1)"),
    *(_q(f"YQ_{w}", f"Y/Q_{w}", f"Y/Q_{w}", "-", f"flange-climb quotient of the {name}: "
         + ("-Y_e/Q_e" if w[0] == "e" else "+Y_i/Q_i")) for w, name in _WHEELS.items()),
    _q("YQ_flange", "Y/Q flange", "Y/Q flange", "-",
       "the assessment quotient: the largest flange-climb quotient of the wheels in flange contact (0 where no "
       "flange touches), the worse of every admissible contact state, wind direction and coupling end computed"),
    _q("YQ_flange_wheel", "Y/Q wheel", "Y/Q wheel", "", "the wheel of YQ_flange ('axle 1 exterior' ... or 'none')",
       decimals=None),
    _q("YQ_flange_wind", "Y/Q wind", "Y/Q wind", "", "the wind direction YQ_flange belongs to", decimals=None),
    _q("YQ_flange_state", "Y/Q state", "Y/Q state", "", "the contact state YQ_flange belongs to", decimals=None),
    _q("YQ_flange_end", "Y/Q end", "Y/Q end", "", "the coupling end YQ_flange belongs to: front_end (curve "
       "entry), rear_end (curve exit) or both_ends", decimals=None),
    _q("SumY1_abs_kN", "|SumY1|", "|\u03a3Y\u2081|", "kN",
       "|sum Y| of axle 1 (Prud'homme), the largest over the admissible states, wind directions and coupling ends"),
    _q("SumY2_abs_kN", "|SumY2|", "|\u03a3Y\u2082|", "kN",
       "|sum Y| of axle 2 (Prud'homme), the largest over the admissible states, wind directions and coupling ends"),
    _q("SumY_end", "|SumY| end", "|\u03a3Y| end", "", "the coupling end the larger |sum Y| of the two axles "
       "belongs to", decimals=None),
    _q("admissible", "admissible", "admissible", "", "an admissible contact state was found (in every wind "
       "direction and coupling end computed)", decimals=None),
    _q("message", "message", "message", "", "the contact state, or why the point is not assessable", decimals=None),
    _q("several_states", "several states", "several states", "", "several contact states are admissible in a "
       "wind direction or at a coupling end computed (hysteresis): the worse is assessed", decimals=None),
    _q("other_state", "other state", "other state", "", "where several contact states are admissible "
       "(hysteresis), the first one beside the state shown; empty where only one is", decimals=None),
    _q("Y1_other_kN", "Y1 other", "Y\u2081 other", "kN", "Y1 of the other admissible state (NaN: none)"),
    _q("YQ_flange_other", "Y/Q flange other", "Y/Q flange other", "-",
       "the flanging-wheel Y/Q of the other admissible state (NaN: none)"),
)

# the coupling forces of each case at the case's radius (ykq_engine.coupling.loads.loads; the same at
# every speed): entered (force_from = entered) or from the coupling geometry
COUPLING: tuple[Quantity, ...] = (
    _q("C_T_mm", "C_T", "C_T", "mm", "buffer compression of the inner buffers: entered, or from the coupling "
       "geometry at the case's radius (docs/coupling-geometry.md (CG6)-(CG7))"),
    _q("F_buffer_kN", "F", "F", "kN", "buffer force of each inner buffer (compression > 0): entered F_TLC, or "
       "F_char(C_T) of the buffer characteristic (CG8)"),
    _q("BG_m", "BG", "BG", "m", "lever of eq. (19): entered, or the geometric lever M_TLC/F_TLC (CG10)"),
    _q("M_TLC_kNm", "M_TLC", "M_TLC", "kN m", "couple of one coupled end, eq. (19) (> 0 turns the leading end "
       "towards the interior; enters eqs. (20)-(22) as -M_TLC with the front end angled, +M_TLC with the rear "
       "end, 0 with both ends)"),
    _q("F_c_kN", "F_c", "F_c", "kN", "lateral force of the couplings on the body at its centre with both ends "
       "(both_ends, worst): -2 Z sin(theta) (CG11), > 0 towards the exterior; front_end, rear_end 0"),
)

#: the margins to the case's limits (docs/method.md, "Limits and verdict"): limit - value
MARGINS: tuple[Quantity, ...] = (
    _q("margin_nadal", "margin Nadal", "margin Nadal", "-",
       "Nadal's limit - Y/Q flange; < 0: the flanging wheel may climb (only where admissible)"),
    _q("margin_yq_limit", "margin Y/Q", "margin Y/Q", "-",
       "the Y/Q limit (limits.yq_limit) - Y/Q flange; < 0: exceeded"),
    _q("margin_prudhomme_kN", "margin Prud'homme", "margin Prud'homme", "kN",
       "Prud'homme's limit - the larger |sum Y| of the two axles; < 0: exceeded"),
)

#: the twisted-track load case (docs/method.md, "Twisted track"): NaN where twist.enabled is off
TWIST: tuple[Quantity, ...] = (
    _q("Q_e1_twist_kN", "Q_e1 twist", "Q_e\u2081 twist", "kN", "load of the flanging wheel (axle 1 exterior) on "
       "twisted track, Q0 + dQ - dQ_t (T3): the smaller of the wind directions computed"),
    _q("dQ_Q0_twist", "dQ/Q0 twist", "\u0394Q/Q\u2080 twist", "-", "unloading of the flanging wheel on twisted "
       "track, (Q0 - Q_e1)/Q0: the twist's dQ_t and the curve's load transfer (T5)"),
    _q("YQ_flange_twist", "Y/Q twist", "Y/Q twist", "-", "the flanging-wheel Y/Q on twisted track (as Y/Q "
       "flange: the worse of every admissible state, wind direction and coupling end)"),
    _q("YQ_flange_twist_wheel", "Y/Q twist wheel", "Y/Q twist wheel", "", "the wheel of YQ_flange_twist "
       "('axle 1 exterior' ...; empty where twist.enabled is off)", decimals=None),
    _q("YQ_flange_twist_end", "Y/Q twist end", "Y/Q twist end", "", "the coupling end YQ_flange_twist belongs "
       "to (empty where twist.enabled is off)", decimals=None),
    _q("twist_admissible", "twist admissible", "twist admissible", "", "an admissible contact state was found "
       "on twisted track", decimals=None),
    _q("margin_yq_twist", "margin Y/Q twist", "margin Y/Q twist", "-",
       "the twisted-track Y/Q limit - Y/Q twist; < 0: exceeded"),
    _q("margin_unloading_twist", "margin dQ/Q0 twist", "margin \u0394Q/Q\u2080 twist", "-",
       "twist.unloading_limit - dQ/Q0 twist; < 0: exceeded"),
)

#: every output quantity by key
QUANTITIES: dict[str, Quantity] = {q.key: q for q in (
    SPEED, F_CN, F_V, Q_E, Q_I, Y1, Y_OVER_Q, POSITION, POLAR_DISTANCE, P1, P2, T_Y1, T_Y2, *ASSESSMENT, *MARGINS,
    *COUPLING, *TWIST)}

#: the paper's Table 4: V, F_cn and F_v, then Y1, Q_e, Q_i and Y/Q of every coupling case
#: (the GUI's results table; the Table 4 check compares all of them but V, its rows)
TABLE4: tuple[Quantity, ...] = (SPEED, F_CN, F_V, Y1, Q_E, Q_I, Y_OVER_Q)

#: the printed results (CLI text table, Excel Results sheet): Table 4 and the axle position
RESULTS: tuple[Quantity, ...] = (*TABLE4, POSITION)

#: the GUI's "Assessment / wheels" table: V, then per coupling case its contact state, the
#: lateral force of the track on each wheel with the sum of each axle (y towards the exterior
#: of the curve), each wheel's flange-climb quotient and the assessment quotient
WHEELS: tuple[Quantity, ...] = tuple(
    QUANTITIES[k] for k in ("speed_kmh", "position", "Y_e1_kN", "Y_i1_kN", "Y1_kN", "Y_e2_kN", "Y_i2_kN",
                            "SumY2_kN", "YQ_e1", "YQ_i1", "YQ_e2", "YQ_i2", "YQ_flange"))

#: the CSV of ``ykq-engine sweep --csv``: one row per coupling case and speed (after the
#: columns "case" and "label"), full precision: Table 4's quantities and the position, then the
#: assessment (contact state, wheel forces, quotients, margins)
CSV: tuple[Quantity, ...] = (SPEED, F_CN, F_V, Q_E, Q_I, Y1, Y_OVER_Q, POSITION,
                             *(QUANTITIES[k] for k in (
                                 "admissible", "message", "configuration", "wind", "contact_1", "contact_2",
                                 "y_c1_mm", "y_c2_mm", "Y_e1_kN", "Y_i1_kN", "Y_e2_kN", "Y_i2_kN", "SumY2_kN",
                                 "YQ_e1", "YQ_i1", "YQ_e2", "YQ_i2", "YQ_flange", "YQ_flange_wheel",
                                 "YQ_flange_wind", "YQ_flange_state", "YQ_flange_end", "SumY1_abs_kN",
                                 "SumY2_abs_kN")), *MARGINS,
                             *(QUANTITIES[k] for k in ("several_states", "other_state", "Y1_other_kN",
                                                       "YQ_flange_other")))

#: the workbook's Assessment sheet: per coupling case and speed
ASSESSMENT_SHEET: tuple[Quantity, ...] = tuple(QUANTITIES[k] for k in (
    "configuration", "Y_e1_kN", "Y_i1_kN", "Y_e2_kN", "Y_i2_kN", "YQ_flange", "YQ_flange_wheel",
    "YQ_flange_end", "SumY1_abs_kN", "SumY2_abs_kN", "other_state", "YQ_flange_other"))

#: the coupling CSV of ``ykq-engine sweep --coupling-csv``: one row per coupling case (after its
#: number, label and coupling inputs), the coupling forces at the case's radius, full precision
COUPLING_CSV: tuple[Quantity, ...] = COUPLING


def common(columns: Iterable[Quantity]) -> tuple[Quantity, ...]:
    """The quantities of ``columns`` shown once per speed (the same for every coupling case)."""
    return tuple(q for q in columns if q.common)


def per_case(columns: Iterable[Quantity]) -> tuple[Quantity, ...]:
    """The quantities of ``columns`` shown for every coupling case."""
    return tuple(q for q in columns if not q.common)


@dataclass(frozen=True)
class DerivedQuantity:
    """A value derived from the inputs (a field of ``derived.Derived``)."""

    name: str  # the Derived attribute, e.g. "clearance_mm"
    symbol: str  # plain text (workbook): "sigma"
    display: str  # Unicode (GUI): "\u03c3"
    unit: str
    meaning: str
    decimals: int = 3  # places of the rounded display (``format_number``), as the inputs or
    #                    results of the same unit show them

    def format(self, value: SupportsFloat | str) -> str:
        """The value as ykq shows it: ``format_number`` with ``decimals``."""
        return format_number(value, self.decimals)


def _d(name: str, symbol: str, display: str, unit: str, meaning: str, decimals: int = 3) -> DerivedQuantity:
    return DerivedQuantity(name, symbol, display, unit, meaning, decimals)


#: the values ``derive()`` gives, in the order reports list them
DERIVED: dict[str, DerivedQuantity] = {d.name: d for d in (
    _d("cant_mm", "h", "h", "mm", "cant h, eq. (1) unless given", 1),
    _d("overwidening_mm", "S", "S", "mm", "over-widening S, Table 1 unless given", 1),
    _d("clearance_mm", "sigma", "\u03c3", "mm", "clearance of the axle in the track, sigma = base clearance + S "
       "(2 y_f + S with a wheel/rail pair)", 1),
    _d("vmax_kmh", "V_max", "V_max", "km/h", "maximum speed sqrt(R/11.8 (h + I))", SPEED.places),
    _d("p_rope_m", "p_c", "p_c", "m", "polar distance in the rope position, a/2"),
    _d("p_secant_m", "p_s", "p_s", "m", "polar distance in the secant position, a/2 + R sigma/a"),
    _d("wheel_load_kN", "Q0", "Q0", "kN", "static wheel load", Q_E.places),
    _d("suspended_mass_t", "G_cs", "G_cs", "t", "suspended mass, tare - 2 wheelset masses, eq. (23)"),
    _d("wind_kN", "F_v", "F_v", "kN", "wind force, eq. (24)", F_V.places),
    _d("flange_contact_mm", "y_f", "y_f", "mm", "displacement of an axle in flange contact: c/2 (half the base "
       "clearance), or the flange contact of the wheel/rail pair (method.md: Wheel profile)", 2),
    _d("flange_angle_deg", "gamma_N", "\u03b3_N", "deg", "flange angle of Nadal's limit: limits.flange_angle_deg, "
       "or the wheel/rail pair's largest contact angle on the flange", 2),
)}
