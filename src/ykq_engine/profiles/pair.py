"""A case's wheel profile given as a wheel and a rail profile (docs/method.md, "Wheel profile";
docs/contact-geometry.md, "In a case").

``[contact.profile]`` of a case names either a table of points (``profiles.delta_r.Profile``, the paper's
way, the bundled S78 among them) or a **wheel/rail pair**: a wheel and a rail profile, each a
bundled standard profile ("S1002", "60E1") or a file (MiniProf, SIMPACK, CSV, TOML definition;
``profiles.files``) whose path is relative to the case file's folder. The pair's set-up (rail
inclination, gauge, flange-back distance, measuring plane, gauge height) is ``case.ProfileSetup``
(keys ``contact.profile.<name>``); its nominal rolling radius is ``wagon.wheel_radius_m``.

From a pair the equilibrium takes, on the nominal gauge (the equilibrium adds the over-widening
S itself, eq. (5)-(6) and docs/method.md "Wheel profile"):

* the paper's single-wheel table Δr(y) (``profiles.contact_geometry.delta_r_profile``) every 0.1 mm from
  -50 mm up to the **flange-contact displacement** y_f, which is its last point;
* y_f itself, the smallest displacement at which the wheel touches its rail with the flange
  (``profiles.contact_geometry.flange_contact_lateral_mm``, 0.01 mm steps): it replaces the paper's c/2 (the
  axle in flange contact sits at y_c = +y_f or -(y_f + S), and sigma = 2 y_f + S);
* the **flange angle** (the largest contact angle on the flange, ``profiles.contact_geometry.flange_angle_deg``)
  for Nadal's limit, unless ``limits.flange_angle_from_profile`` is off;
* for the reports: the equivalent conicity at 3 mm, the flank angle and the two-wheel contact
  table over -15..15 mm;
* the pair's notes (the rail's inclination and why) and warnings (a geometry implausible for a
  wheel on its rail, a set-up that disagrees with the profiles: ``profiles.contact_geometry.ContactPair``).

Preparing and solving a pair takes about 0.1 s, so ``geometry`` is cached per (wheel points,
rail points, set-up): a sweep, the GUI's redraw after every edit and the workbook share one
computation; the speed grid never enters it.
"""

from __future__ import annotations

import functools
import math
import os
from dataclasses import dataclass, fields
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeGuard, cast

import numpy as np

from ..arrays import FloatArray
from ..problems import CROSS_FIELD, Problem
from ..units import m_to_mm
from . import contact_geometry
from .delta_r import Profile
from .files import BUNDLED, BUNDLED_ALIASES, RAIL, WHEEL, ProfilePoints, load_profile, read_profile

if TYPE_CHECKING:
    from ..case import Case

PREFIX = "contact.profile"
WHEEL_KEY = f"{PREFIX}.wheel"
RAIL_KEY = f"{PREFIX}.rail"

#: the single-wheel table the equilibrium reads: every TABLE_STEP_MM from TABLE_FROM_MM to y_f
#: (the interior wheel is read at -(y_c + S), down to -(y_f + 40 mm) for the largest S)
TABLE_STEP_MM = 0.1
TABLE_FROM_MM = -50.0
#: the last regular point of the table is at least this far below y_f (then y_f itself)
TABLE_END_GAP_MM = 0.05
#: the flange is searched on 0..FLANGE_RANGE_MM every FLANGE_STEP_MM (as profiles.contact_geometry.summary)
FLANGE_RANGE_MM = 15.0
FLANGE_STEP_MM = 0.01
CONICITY_AMPLITUDE_MM = 3.0
#: the two-wheel contact table of the reports and plots: -CONTACT_SPAN_MM..+CONTACT_SPAN_MM
CONTACT_SPAN_MM = 15.0
CONTACT_STEP_MM = 0.1


# --------------------------------------------------------------------------- the inputs

@dataclass(frozen=True)
class ProfileRef:
    """One profile of a pair as the case names it: ``spec`` is what the case file says (a
    bundled name, or a path relative to the case file's folder, or absolute), ``points`` the
    profile read from it, ``path`` the file as resolved (None: bundled)."""

    spec: str
    points: ProfilePoints
    path: str | None = None

    @property
    def name(self) -> str:
        return self.points.name

    @property
    def bundled(self) -> bool:
        return self.path is None


def is_bundled_name(spec: str) -> bool:
    return BUNDLED_ALIASES.get(spec, spec) in BUNDLED


def load_ref(spec: object, kind: str, base_dir: str | os.PathLike[str] | None = None) -> ProfileRef:
    """Read the profile a case names: a bundled name, or a file, relative to ``base_dir`` (the
    case file's folder; default: the working folder) unless absolute. Raises ``ValueError``
    (``profiles.checks.ProfileFileError`` for a file: its message names the file as resolved, the
    line and what is wrong)."""
    if not isinstance(spec, str) or not spec.strip():
        raise ValueError(f"must be a bundled {kind} profile ({_bundled_names(kind)}) or a file name")
    if is_bundled_name(spec):
        return ProfileRef(spec, load_profile(spec, kind))
    given = Path(spec).expanduser()
    p = given if given.is_absolute() else Path(base_dir if base_dir is not None else ".") / given
    p = Path(os.path.abspath(p))  # read_profile refuses a folder, a FIFO, a device by name
    return ProfileRef(spec, read_profile(p, kind), str(p))


#: the bundled profiles by kind (profiles.files.BUNDLED)
BUNDLED_BY_KIND = {WHEEL: ("S1002",), RAIL: ("60E1",)}


def _bundled_names(kind: str) -> str:
    return ", ".join(f"'{n}'" for n in BUNDLED_BY_KIND.get(kind, ()))


def spec_for(ref: ProfileRef, base_dir: str | os.PathLike[str] | None = None) -> str:
    """What a case file in ``base_dir`` writes for ``ref``: the bundled name, or the file's path
    relative to ``base_dir`` with '/' separators (absolute when there is no relative path, as
    across Windows drives); ``base_dir`` None: the spec as given."""
    if ref.path is None or base_dir is None:
        return ref.spec
    try:
        rel = os.path.relpath(ref.path, os.path.abspath(base_dir))
    except ValueError:
        return Path(ref.path).as_posix()
    return Path(rel).as_posix()


@dataclass(frozen=True)
class WheelRailPair:
    """The case's wheel profile as a wheel and a rail profile (``case.Contact.profile``)."""

    wheel: ProfileRef
    rail: ProfileRef

    @property
    def name(self) -> str:
        return f"{self.wheel.name} on {self.rail.name}"

    @property
    def is_builtin(self) -> bool:
        return False

    def ref(self, kind: str) -> ProfileRef:
        return self.wheel if kind == WHEEL else self.rail


def bundled_pair() -> WheelRailPair:
    """S1002 on 60E1: the bundled standard profiles."""
    return WheelRailPair(load_ref("S1002", WHEEL), load_ref("60E1", RAIL))


def is_pair(profile: object) -> TypeGuard[WheelRailPair]:
    return isinstance(profile, WheelRailPair)


def contact_setup(case: Case) -> contact_geometry.ContactSetup:
    """The contact set-up of a case's pair: ``contact.profile.*``, r0 = ``wagon.wheel_radius_m``,
    on the nominal gauge (S = 0: the equilibrium adds the over-widening itself)."""
    s = case.contact.profile_setup
    return contact_geometry.ContactSetup(**{f.name: getattr(s, f.name) for f in fields(s)},
                                  nominal_radius_mm=float(m_to_mm(case.wagon.wheel_radius_m)))


# --------------------------------------------------------------------------- the geometry

@dataclass(frozen=True, eq=False)
class PairGeometry:
    """What a case takes from a wheel/rail pair (module docstring), on the nominal gauge."""

    pair: contact_geometry.ContactPair
    reference_radius_mm: float      # rolling radius in the centred position
    flange_contact_mm: float        # y_f: the smallest displacement with flange contact
    flange_angle_deg: float         # the largest contact angle on the flange (Nadal)
    flank_angle_deg: float          # the steepest slope of the flank (geometric check)
    conicity_harmonic: float        # equivalent conicity at CONICITY_AMPLITUDE_MM
    conicity_secant: float
    delta_r: Profile                # the equilibrium's single-wheel table, up to y_f
    flange_point_delta_r_mm: float  # Δr of the flange's own point at y_f (the table ends on the tread's)
    contact: contact_geometry.WheelsetContact  # both wheels over -CONTACT_SPAN_MM..+CONTACT_SPAN_MM
    notes: tuple[str, ...] = ()     # what was done with the profiles (profiles.contact_geometry.ContactPair.notes)
    warnings: tuple[str, ...] = ()  # implausible geometry, set-up against profiles (ContactPair.warnings)

    @property
    def conicity_amplitude_mm(self) -> float:
        return CONICITY_AMPLITUDE_MM


def _grid(start: float, stop: float, step: float) -> FloatArray:
    n = int(math.floor((stop - start) / step + 1e-9)) + 1
    # numpy's stubs take np.round of an array of unknown dtype for float16; here it is float64
    return np.round(start + step * np.arange(n), 10)  # type: ignore[return-value]


@functools.lru_cache(maxsize=16)
def geometry(wheel: ProfilePoints, rail: ProfilePoints, setup: contact_geometry.ContactSetup) -> PairGeometry:
    """Prepare and solve a pair (cached; about 0.1 s). Raises ``ValueError`` naming the profile
    when the pair gives no usable geometry."""
    pair = contact_geometry.prepare(wheel, rail, setup)
    label = f"{wheel.name} on {rail.name}"
    # flange contact and flange angle (docs/contact-geometry.md, "Derived numbers")
    flange = contact_geometry.solve(pair, _grid(0.0, FLANGE_RANGE_MM, FLANGE_STEP_MM))
    y_f = contact_geometry.flange_contact_lateral_mm(flange)
    if not math.isfinite(y_f):
        raise ValueError(f"{label}: the flange does not touch the rail within 0..{FLANGE_RANGE_MM:g} mm "
                         "(no flange-contact position; check the gauge and the flange-back distance)")
    k = int(np.nonzero(flange.lateral_mm == y_f)[0][0])
    r = flange.right
    on_flange = r.contact_angle_deg[k] >= setup.flange_contact_angle_deg
    flange_r = r.second_rolling_radius_mm[k] if (r.two_point[k] and not on_flange) else r.rolling_radius_mm[k]
    # the single-wheel table up to y_f, y_f its last point (docs/method.md, "Wheel profile")
    ys = np.append(_grid(TABLE_FROM_MM, y_f - TABLE_END_GAP_MM, TABLE_STEP_MM), y_f)
    table = contact_geometry.delta_r_profile(pair, ys, name=label)
    if table.lateral_mm[-1] != y_f:
        raise ValueError(f"{label}: the wheel has no contact from {table.lateral_mm[-1]:g} mm to the "
                         f"flange contact at {y_f:g} mm")
    return PairGeometry(
        pair=pair, reference_radius_mm=pair.reference_radius_mm, flange_contact_mm=float(y_f),
        flange_angle_deg=contact_geometry.flange_angle_deg(flange),
        flank_angle_deg=contact_geometry.flank_angle_deg(pair),
        conicity_harmonic=contact_geometry.equivalent_conicity(pair, CONICITY_AMPLITUDE_MM),
        conicity_secant=contact_geometry.equivalent_conicity(pair, CONICITY_AMPLITUDE_MM, "secant"),
        delta_r=table, flange_point_delta_r_mm=float(flange_r - pair.reference_radius_mm),
        contact=contact_geometry.solve(pair, _grid(-CONTACT_SPAN_MM, CONTACT_SPAN_MM, CONTACT_STEP_MM)),
        notes=pair.notes, warnings=pair.warnings)


def case_geometry(case: Case) -> PairGeometry | None:
    """The geometry of a case's pair (cached), None when its profile is a table of points.
    Raises ``ValueError`` as ``geometry``."""
    p = case.contact.profile
    if not is_pair(p):
        return None
    return geometry(p.wheel.points, p.rail.points, contact_setup(case))


def delta_r_table(case: Case) -> Profile:
    """The Δr table the equilibrium reads: the case's points, or its pair's single-wheel table."""
    g = case_geometry(case)
    # g is None exactly when the profile is not a pair, i.e. a table of points (case.Contact.profile)
    return cast(Profile, case.contact.profile) if g is None else g.delta_r


def problems(case: Case) -> list[Problem]:
    """Problems of a pair that prevent its geometry (the single fields of the case valid):
    keyed contact.profile.wheel / .rail when one profile is to blame, else contact.profile."""
    p = case.contact.profile
    if not is_pair(p):
        return []
    try:
        case_geometry(case)
    except ValueError as exc:
        msg = str(exc)
        for kind, key in ((WHEEL, WHEEL_KEY), (RAIL, RAIL_KEY)):
            ref = p.ref(kind)
            if msg.startswith(f"{ref.points.source}:") or msg.startswith(f"{ref.points.name}:"):
                return [Problem(key, ref.spec, msg, CROSS_FIELD)]
        return [Problem(PREFIX, p.name, msg, CROSS_FIELD)]
    return []


def curve_check(case: Case, overwidening_mm: float) -> contact_geometry.WheelsetContact:
    """The rigid two-wheel solution of a case's pair on the widened track at the flange contact
    (y = y_f, the interior rail set out by S): what the single-wheel table reads there as
    Δr(y_f) and Δr(-(y_f + S)) computed for both wheels at once (docs/contact-geometry.md,
    "Validation": the table cannot know the roll of the wheelset on the widened track)."""
    g = case_geometry(case)
    if g is None:
        raise ValueError("the case's profile is a table of points, not a wheel/rail pair")
    widened = contact_geometry.ContactSetup(**{**_setup_dict(g.pair.setup), "overwidening_mm": float(overwidening_mm)})
    pair = contact_geometry.prepare(g.pair.wheel, g.pair.rail, widened)
    return contact_geometry.solve(pair, [g.flange_contact_mm])


def _setup_dict(setup: contact_geometry.ContactSetup) -> dict[str, Any]:
    return {f.name: getattr(setup, f.name) for f in fields(setup)}


def single_wheel_rows(g: PairGeometry, lo_mm: float, step_mm: float = 0.5) -> list[tuple[float, float]]:
    """(y, Δr) of the equilibrium's table from ``lo_mm`` up every ``step_mm`` and at y_f: a
    bounded listing for reports (the table itself has a point every 0.1 mm)."""
    y = np.asarray(g.delta_r.lateral_mm)
    keep = (y >= lo_mm - 1e-9) & ((np.abs(np.round(y / step_mm) * step_mm - y) < 1e-9) | (y == y[-1]))
    d = np.asarray(g.delta_r.delta_r_mm)
    return [(float(a), float(b)) for a, b in zip(y[keep], d[keep], strict=True)]
