"""Rigid contact geometry of a wheelset on a track, from a wheel and a rail profile
(docs/contact-geometry.md derives every formula; section names are given in the comments).

Inputs: a wheel profile and a rail profile (:class:`~ykq_engine.profiles.files.ProfilePoints`,
ykq profile convention: y towards the field side, z up, wheel y from the flange back), and a
:class:`ContactSetup` (track gauge and over-widening, rail inclination, flange-back distance,
nominal rolling radius and its measuring plane). The same wheel profile is used for both
wheels and the same rail profile for both rails, mirrored.

Track frame: Y lateral, positive towards the "+y rail" (the exterior rail in a curve, the
equilibrium's +y), Z up, Z = 0 at the top of the rails, Y = 0 at the track centre of the
nominal gauge. The wheelset is displaced by ``lateral_mm`` = y (positive towards the +y rail),
rolled by ``roll_rad`` (positive lifts the +y wheel) and lifted until both wheels touch their
rails (the roll is solved so that they do). "right" = the +y wheel and rail, "left" = the -y
ones; the over-widening sets the left (interior) rail out, so y is measured from the centred
position on the nominal gauge, as the paper's y_c.

Per wheel the results are: the contact point on the wheel (profile coordinates: from the flange
back, + towards the field side; z from the measuring circle) and on the rail (from the gauge
point, + towards the field side; z from the top of rail), its position in the track frame, the
rolling radius r = r0 - z_wheel, Delta r = r - r(centred), the contact angle gamma (angle of the
common tangent to the track plane, positive when the contact normal leans towards the track
centre, i.e. on the flange), a second contact point when there is one within the two-point
tolerance, and the flange contact point.

Method (docs/contact-geometry.md, "Method"): ``prepare`` puts the profiles in the track
("Profiles in the track": the wheel's lower and the rail's upper envelope on uniform grids, the
rail inclined and measured from its gauge point and top; the measurements of one profile are
``profiles.shape``'s) and finds the centred position's rolling radius; ``profiles.contact_search.search``
places the wheelset, finds the contacts and solves the roll ("Placing the wheelset", "Contact
search", "Solving the roll"), vectorised over the displacements; the functions here turn its
arrays into the results ("Outputs").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from ..arrays import BoolArray, FloatArray, FloatLike
from ..problems import CHOICE, CROSS_FIELD, RANGE, TYPE, Problem
from .checks import MAX_COORDINATE_MM, MAX_POINTS, ProfileFileError
from .contact_search import FINE_PER_NODE, FINE_STEP_MM, RAIL_STEP_MM, WHEEL_STEP_MM, search
from .delta_r import Profile
from .files import MIN_POINTS, RAIL, WHEEL, ProfilePoints
from .shape import envelope, gauge_point, walk_down

#: rail inclinations accepted by name; "1:n" with 5 <= n <= 200 is also accepted. "auto": 1:40
#: unless the rail profile is recognised as already inclined ("inclined" then)
INCLINATIONS = ("1:20", "1:30", "1:40", "none", "inclined", "auto")
AUTO = "auto"
DEFAULT_INCLINATION = "1:40"  # what "auto" inclines a rail profile not already inclined by
#: the head's tilt is measured on its sides this far below the top (below the corners' radii,
#: on the 1:20 side faces of EN 13674-1 heads, which end some 35 mm down)
TILT_DEPTHS_MM = (18.0, 28.0)
#: a head tilted at least this much is inclined (1:40 tilts it by 1.43 deg, 1:20 by 2.86 deg)
MIN_TILT_DEG = 0.5
#: a pair's geometry is implausible (a warning, ``ContactPair.warnings``) where the contact angle
#: in the centred position is below MIN_CENTRED_ANGLE_DEG or the equivalent conicity at
#: CHECK_AMPLITUDE_MM lies outside CONICITY_RANGE (new S1002 on 60E1 1:40: 1.4 deg and 0.18)
MIN_CENTRED_ANGLE_DEG = 0.5
CHECK_AMPLITUDE_MM = 3.0
CONICITY_RANGE = (0.02, 0.6)


# --------------------------------------------------------------------------- inputs

@dataclass(frozen=True)
class ContactSetup:
    """Wheelset and track for the contact geometry. Keys: ``contact.geometry.<name>``."""

    gauge_mm: float = 1435.0            # track gauge, between the gauge points
    overwidening_mm: float = 0.0        # curve over-widening S, added on the left (interior) rail
    flange_back_mm: float = 1360.0      # distance between the inner faces of the wheels
    nominal_radius_mm: float = 460.0    # rolling radius r0 at the measuring plane
    measuring_plane_mm: float = 70.0    # distance of the measuring plane from the flange back
    rail_inclination: str = AUTO        # "1:20", "1:30", "1:40", "1:n", "none", "inclined", "auto"
    gauge_height_mm: float = 14.0       # gauge measured this far below the top of rail
    two_point_tolerance_mm: float = 0.1  # a second contact within this gap is reported
    flange_contact_angle_deg: float = 30.0  # a contact this steep or steeper is on the flange
    roll: bool = True                   # False: wheelset kept level, each wheel lowered alone

    def problems(self, prefix: str = "contact.geometry") -> list[Problem]:
        """Validation problems as ``Problem`` (key, value, message, with its code)."""
        out: list[Problem] = []
        ranges = (("gauge_mm", 900.0, 1700.0), ("overwidening_mm", 0.0, 40.0),
                  ("flange_back_mm", 850.0, 1650.0), ("nominal_radius_mm", 150.0, 700.0),
                  ("measuring_plane_mm", 30.0, 100.0), ("gauge_height_mm", 5.0, 20.0),
                  ("two_point_tolerance_mm", 0.0, 1.0), ("flange_contact_angle_deg", 10.0, 80.0))
        for name, lo, hi in ranges:
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                out.append(Problem(f"{prefix}.{name}", v, "must be a number", TYPE))
            elif not lo <= v <= hi:
                out.append(Problem(f"{prefix}.{name}", v, f"must be between {lo:g} and {hi:g}", RANGE))
        found = inclination_problem(f"{prefix}.rail_inclination", self.rail_inclination)
        if found:
            out.append(found)
        if not isinstance(self.roll, bool):
            out.append(Problem(f"{prefix}.roll", self.roll, "must be true or false", TYPE))
        if not out and self.flange_back_mm >= self.gauge_mm:
            out.append(Problem(f"{prefix}.flange_back_mm", self.flange_back_mm,
                               f"must be less than the gauge ({self.gauge_mm:g} mm)", CROSS_FIELD))
        return out


def inclination_problem(key: str, text: object) -> Problem | None:
    """The problem of a rail inclination ``inclination_rad`` refuses (TYPE: no text; CHOICE: a
    text it does not know), or None."""
    try:
        inclination_rad(text)
    except ValueError as exc:
        return Problem(key, text, str(exc), CHOICE if isinstance(text, str) else TYPE)
    return None


def inclination_rad(text: object) -> float | None:
    """Rail inclination as an angle [rad]: "1:40" -> atan(1/40), "none" -> 0, "inclined" ->
    None (the profile is already inclined), "auto" -> atan(1/40), the angle a rail profile
    that is not recognised as already inclined gets (``rail_inclination``)."""
    if not isinstance(text, str):
        raise ValueError("must be a text such as '1:40', 'none', 'inclined' or 'auto'")
    t = text.strip().lower().replace(" ", "")
    if t == "none":
        return 0.0
    if t == "inclined":
        return None
    if t == AUTO:
        return inclination_rad(DEFAULT_INCLINATION)
    if t.startswith("1:"):
        try:
            n = float(t[2:])
        except ValueError:
            n = float("nan")
        if 5.0 <= n <= 200.0:
            return math.atan(1.0 / n)
    raise ValueError("must be '1:n' (5 <= n <= 200, e.g. 1:20, 1:30, 1:40), 'none', 'inclined' or 'auto'")


def rail_head_tilt_deg(rail: ProfilePoints) -> float | None:
    """The tilt of a rail profile's head as it lies in its file [deg], + when its top leans
    towards the gauge side (-y), as inclining it does; None where the profile does not reach
    ``TILT_DEPTHS_MM`` below its top on both sides.

    The head is symmetric about its axis, so the midpoints of its width at two depths d1 < d2
    below the top lie on the axis: tan(tilt) = (m(d2) - m(d1)) / (d2 - d1). (To first order in
    the tilt a, a horizontal chord's midpoint is -a (h + w dw/dh) at height h, w the half width:
    on the straight 1:20 side faces w dw/dh is nearly constant and the slope is a (1 + 1/400).)
    A head inclined 1:40 reads 1.436 deg (atan(1/40) = 1.432 deg). Side wear moves the
    midpoints too: the tilt confirms a file's statement, it does not make one."""
    y, z = rail.y, rail.z
    itop = int(np.argmax(z))
    mids = []
    for depth in TILT_DEPTHS_MM:
        ends = [walk_down(y, z, itop, float(z[itop]) - depth, step) for step in (-1, 1)]
        if ends[0] is None or ends[1] is None:
            return None
        mids.append(0.5 * (ends[0][0] + ends[1][0]))
    return math.degrees(math.atan((mids[1] - mids[0]) / (TILT_DEPTHS_MM[1] - TILT_DEPTHS_MM[0])))


def _nearest_ratio(tilt_deg: float) -> str:
    """The standard inclination nearest to a tilt: '1:20', '1:30' or '1:40'."""
    return min(("1:20", "1:30", "1:40"),
               key=lambda r: abs(math.degrees(inclination_rad(r) or 0.0) - tilt_deg))


def _rail_inclination(rail: ProfilePoints, setting: str) -> tuple[float, list[str], list[str]]:
    """The inclination prepare gives the rail profile [rad], with notes saying why and warnings
    where the setting and the profile disagree. "auto": a profile whose file says it is already
    inclined (``ProfilePoints.inclination_statement``) and whose head is tilted (at least
    ``MIN_TILT_DEG``, ``rail_head_tilt_deg``; a tilt that cannot be measured does not
    contradict the file) is taken as it is, any other is inclined 1:40. A setting other than
    "auto" is applied as given."""
    name = rail.name
    tilt = rail_head_tilt_deg(rail)
    tilted = tilt is not None and tilt >= MIN_TILT_DEG
    said = rail.inclination_statement
    tilt_text = ("its head's tilt cannot be measured (the profile does not reach "
                 f"{TILT_DEPTHS_MM[1]:g} mm below its top on both sides)" if tilt is None else
                 f"its head is tilted {tilt:.2f} deg" + (f" (inclined {_nearest_ratio(tilt)}: "
                 f"{math.degrees(inclination_rad(_nearest_ratio(tilt)) or 0.0):.2f} deg)" if tilted else ""))
    already = bool(said) and (tilt is None or tilted)
    notes: list[str] = []
    warnings: list[str] = []
    if setting.strip().lower() == AUTO:
        if already:
            notes.append(f"{name}: the rail profile is already inclined -- its file says so ({said}) and "
                         f"{tilt_text}; taken as it is, not inclined again (rail_inclination 'auto'; "
                         "'1:n' inclines it all the same)")
            return 0.0, notes, warnings
        if said:
            warnings.append(f"{name}: the file says the rail is already inclined ({said}), but {tilt_text}: "
                            f"inclined {DEFAULT_INCLINATION} as an upright rail (rail_inclination 'auto'; "
                            "'inclined' takes it as it is)")
        elif tilted:
            warnings.append(f"{name}: {tilt_text}, as an inclined rail's is, but its file does not say it is "
                            f"inclined: inclined {DEFAULT_INCLINATION} all the same (rail_inclination 'auto'); "
                            "if the profile is already inclined, give 'inclined'")
        notes.append(f"{name}: rail inclined {DEFAULT_INCLINATION} (rail_inclination 'auto': the profile is not "
                     "recognised as already inclined)")
        return inclination_rad(DEFAULT_INCLINATION) or 0.0, notes, warnings
    alpha = inclination_rad(setting)
    if alpha:
        notes.append(f"{name}: rail inclined {setting.strip()} as set")
        leans = "" if tilt is None else f": its head leans {tilt + math.degrees(alpha):.2f} deg in the track"
        if already:
            warnings.append(f"{name}: the rail profile is already inclined -- its file says so ({said}) and "
                            f"{tilt_text} -- and is inclined {setting.strip()} once more as set{leans}; 'auto' or "
                            "'inclined' take it as it is")
        elif tilted:
            warnings.append(f"{name}: {tilt_text}, as an inclined rail's is, and is inclined {setting.strip()} "
                            f"once more as set{leans}; if the profile is already inclined, give 'inclined'")
        return alpha, notes, warnings
    notes.append(f"{name}: rail profile taken as it is (rail_inclination '{setting.strip()}')")
    return 0.0, notes, warnings


# --------------------------------------------------------------------------- prepared pair

@dataclass(frozen=True, eq=False)
class ContactPair:
    """A wheel and a rail profile prepared for the contact search (``prepare``).

    ``wheel_y_mm``/``wheel_z_mm``: wheel nodes (from the flange back; z = 0 on the measuring
    circle, up), the lower envelope of the wheel's points. ``rail_y_mm``/``rail_z_mm``: the rail
    inclined and re-referenced (y = 0 at the gauge point, z = 0 at the top), the upper envelope,
    on a fine grid. ``*_outline_*``: the same profiles as polylines, for plots."""

    wheel: ProfilePoints
    rail: ProfilePoints
    setup: ContactSetup
    wheel_y_mm: FloatArray
    wheel_z_mm: FloatArray
    rail_y_mm: FloatArray
    rail_z_mm: FloatArray
    rail_slope: FloatArray
    wheel_slope: FloatArray
    wheel_outline_y_mm: FloatArray
    wheel_outline_z_mm: FloatArray
    rail_outline_y_mm: FloatArray
    rail_outline_z_mm: FloatArray
    rail_top_y_mm: float              # the top of rail, from the gauge point
    # the wheel on a 8x finer grid (np.ndarray; None until the setup fills them in)
    wheel_fine_y_mm: Any = field(repr=False, default=None)
    wheel_fine_z_mm: Any = field(repr=False, default=None)
    wheel_fine_slope: Any = field(repr=False, default=None)
    reference_radius_mm: float = field(default=float("nan"))  # r in the centred position
    # the gauge point in the rail profile's own coordinates after its inclination (before the
    # re-referencing that moves it to y = 0)
    gauge_point_y_mm: float = float("nan")
    rail_inclination_rad: float = 0.0  # the inclination given to the rail profile
    #: what was done with the profiles and why (the rail's inclination)
    notes: tuple[str, ...] = ()
    #: where the set-up and the profiles disagree (part of ``warnings``)
    setup_warnings: tuple[str, ...] = ()
    reference_contact_angle_deg: float = float("nan")  # gamma in the centred position
    #: equivalent_conicity's results by (amplitude, method, samples)
    _conicity: dict[tuple[float, str, int], float] = field(default_factory=dict, repr=False)

    @cached_property
    def warnings(self) -> tuple[str, ...]:
        """Where the pair's geometry is implausible or its set-up disagrees with its profiles
        (``setup_warnings``, then ``plausibility_warnings``): notes for the user, not refusals."""
        return self.setup_warnings + tuple(plausibility_warnings(self))

    @property
    def flank_y_mm(self) -> float:
        """Position (from the flange back) of the steepest point between the flange tip and the
        measuring plane."""
        wy, wz = self.wheel_y_mm, self.wheel_z_mm
        sel = (wy >= wy[int(np.argmin(wz))]) & (wy <= self.setup.measuring_plane_mm)
        return float(wy[sel][np.argmax(self.wheel_slope[sel])])

    @property
    def has_flange(self) -> bool:
        """A flange: a tip at least 10 mm below the measuring circle and a flank at least as steep
        as the flange-contact angle."""
        return bool(-self.wheel_z_mm.min() >= 10.0
                    and flank_angle_deg(self) >= self.setup.flange_contact_angle_deg)


def prepare(wheel: ProfilePoints, rail: ProfilePoints, setup: ContactSetup | None = None
            ) -> ContactPair:
    """Prepare a wheel/rail profile pair ("Profiles in the track" of the method). Raises
    ``ValueError`` naming the profile when it cannot be used."""
    setup = setup or ContactSetup()
    problems = setup.problems()
    if problems:
        raise ValueError("; ".join(f"{k} = {v!r}: {m}" for k, v, m in problems))
    if wheel.kind != WHEEL:
        raise ValueError(f"{wheel.source or wheel.name}: is a {wheel.kind} profile, not a wheel")
    if rail.kind != RAIL:
        raise ValueError(f"{rail.source or rail.name}: is a {rail.kind} profile, not a rail")
    for prof in (wheel, rail):
        _check_bounds(prof)
    try:
        return _prepare(wheel, rail, setup)
    except MemoryError:
        raise ProfileFileError(f"{wheel.name} on {rail.name}", "not enough memory for the contact geometry") from None


def _check_bounds(prof: ProfilePoints) -> None:
    """What bounds the grids of the contact search whatever the points: at most MAX_POINTS
    points, finite, within MAX_COORDINATE_MM of the origin (the readers refuse files beyond
    these; a ProfilePoints made otherwise is checked here)."""
    where = prof.source or prof.name
    n = len(prof.y_mm)
    if len(prof.z_mm) != n:
        raise ProfileFileError(where, f"{n} lateral and {len(prof.z_mm)} vertical coordinates")
    if not MIN_POINTS <= n <= MAX_POINTS:
        raise ProfileFileError(where, f"{n} points; a profile has {MIN_POINTS} to {MAX_POINTS}")
    y, z = prof.y, prof.z
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
        raise ProfileFileError(where, "a point's coordinates are not finite numbers")
    if max(float(np.max(np.abs(y))), float(np.max(np.abs(z)))) > MAX_COORDINATE_MM:
        raise ProfileFileError(where, f"points lie outside +-{MAX_COORDINATE_MM:g} mm of the profile's origin")


def _prepare(wheel: ProfilePoints, rail: ProfilePoints, setup: ContactSetup) -> ContactPair:
    # wheel: z = 0 on the measuring circle ("Wheel")
    wy, wz = wheel.y, wheel.z
    e = setup.measuring_plane_mm
    if not wy.min() <= e <= wy.max():
        raise ValueError(f"{wheel.source or wheel.name}: the wheel profile ({wy.min():.1f} to "
                         f"{wy.max():.1f} mm from the flange back) does not reach the measuring "
                         f"plane at {e:g} mm")
    start = math.ceil(wy.min() / WHEEL_STEP_MM) * WHEEL_STEP_MM
    nf = int(math.floor((wy.max() - start) / FINE_STEP_MM + 1e-9)) + 1
    nf = (nf - 1) // FINE_PER_NODE * FINE_PER_NODE + 1  # the fine grid ends on a wheel node
    grid_f = start + FINE_STEP_MM * np.arange(nf)
    env_f = envelope(wy, wz, grid_f, lower=True, name=wheel.source or wheel.name)
    z_e = float(np.interp(e, grid_f, env_f))
    env_f = env_f - z_e
    grid_w, env_w = grid_f[::FINE_PER_NODE], env_f[::FINE_PER_NODE]
    # rail: inclined towards the track centre, y from the gauge point, z from the top ("Rail")
    ry, rz = rail.y, rail.z
    alpha, notes, warnings = _rail_inclination(rail, setup.rail_inclination)
    if alpha:  # rotate by alpha: the top leans towards the track centre (-y)
        ca, sa = math.cos(alpha), math.sin(alpha)
        ry, rz = ry * ca - rz * sa, ry * sa + rz * ca
    itop = int(np.argmax(rz))
    z_top = float(rz[itop])
    y_gauge = gauge_point(ry, rz, itop, z_top - setup.gauge_height_mm)
    if y_gauge is None:
        raise ValueError(f"{rail.source or rail.name}: the rail profile does not reach "
                         f"{setup.gauge_height_mm:g} mm below its top on the gauge side "
                         "(the gauge point); is its lateral axis mirrored?")
    ry, rz = ry - y_gauge, rz - z_top
    grid_r = np.arange(math.ceil(ry.min() / RAIL_STEP_MM) * RAIL_STEP_MM, ry.max() + 1e-9,
                       RAIL_STEP_MM)
    env_r = envelope(ry, rz, grid_r, lower=False, name=rail.source or rail.name)
    pair = ContactPair(
        wheel=wheel, rail=rail, setup=setup,
        wheel_y_mm=grid_w, wheel_z_mm=env_w, rail_y_mm=grid_r, rail_z_mm=env_r,
        rail_slope=np.gradient(env_r, RAIL_STEP_MM), wheel_slope=np.gradient(env_w, WHEEL_STEP_MM),
        wheel_fine_y_mm=grid_f, wheel_fine_z_mm=env_f,
        wheel_fine_slope=np.gradient(env_f, FINE_STEP_MM),
        wheel_outline_y_mm=wy.copy(), wheel_outline_z_mm=wz - z_e,
        rail_outline_y_mm=ry, rail_outline_z_mm=rz, rail_top_y_mm=float(ry[itop]),
        gauge_point_y_mm=y_gauge, rail_inclination_rad=alpha, notes=tuple(notes),
        setup_warnings=tuple(warnings))
    # reference rolling radius: centred wheelset on the nominal (symmetric) gauge
    ref = search(pair, np.zeros(1), overwidening_mm=0.0)
    r_ref = float(ref["right"]["rolling_radius_mm"][0])
    if not math.isfinite(r_ref):
        raise ValueError(f"{wheel.name} on {rail.name}: no contact in the centred position; "
                         "check the gauge, the flange-back distance and the profiles' axes")
    object.__setattr__(pair, "reference_radius_mm", r_ref)
    object.__setattr__(pair, "reference_contact_angle_deg", float(min(ref["right"]["contact_angle_deg"][0],
                                                                      ref["left"]["contact_angle_deg"][0])))
    return pair


def plausibility_warnings(pair: ContactPair) -> list[str]:
    """Warnings where the pair's geometry is implausible for a wheel on its rail: a contact angle
    in the centred position below ``MIN_CENTRED_ANGLE_DEG`` (either wheel), or an equivalent
    conicity at ``CHECK_AMPLITUDE_MM`` (harmonic) outside ``CONICITY_RANGE``. Typical causes: a
    rail inclined twice or not at all, a mirrored profile, a wrong gauge or flange-back
    distance. The numbers are still given: the user decides."""
    label = f"{pair.wheel.name} on {pair.rail.name}"
    out = []
    g = pair.reference_contact_angle_deg
    if g < MIN_CENTRED_ANGLE_DEG:
        out.append(f"{label}: the contact angle in the centred position is {g:.2f} deg, under "
                   f"{MIN_CENTRED_ANGLE_DEG:g} deg: implausible for a wheel on its rail (check the rail "
                   "inclination and the profiles)")
    lo, hi = CONICITY_RANGE
    try:
        lam = equivalent_conicity(pair, CHECK_AMPLITUDE_MM)
    except ValueError:
        out.append(f"{label}: no contact within +-{CHECK_AMPLITUDE_MM:g} mm of the centred position, so no "
                   "equivalent conicity: implausible for a wheel on its rail")
        return out
    if not lo <= lam <= hi:
        out.append(f"{label}: the equivalent conicity at {CHECK_AMPLITUDE_MM:g} mm is {lam:.3f}, outside "
                   f"{lo:g}-{hi:g}: implausible for a wheel on its rail (check the rail inclination, the "
                   "gauge, the flange-back distance and the profiles)")
    return out


# --------------------------------------------------------------------------- results

@dataclass(frozen=True, eq=False)
class WheelContact:
    """Contact of one wheel over the displacements (arrays of shape (N,); NaN where no contact).

    Positions in mm: ``wheel_y_mm`` from the flange back (+ towards the field side),
    ``wheel_z_mm`` from the measuring circle (up), ``rail_y_mm`` from the gauge point (+
    towards the field side), ``rail_z_mm`` from the top of rail, ``track_y_mm`` lateral in the
    track frame (+ towards the +y rail). ``contact_angle_deg``: gamma, + when the normal leans
    towards the track centre (flange side). ``second_*``: the other contact point when
    ``two_point`` (a second, separate contact within the two-point tolerance;
    ``second_gap_mm`` is its separation). ``flange_*``: the contact point on the flange (the
    contact, or the second one, with gamma >= the setup's flange contact angle)."""

    wheel_y_mm: FloatArray
    wheel_z_mm: FloatArray
    rail_y_mm: FloatArray
    rail_z_mm: FloatArray
    track_y_mm: FloatArray
    rolling_radius_mm: FloatArray
    delta_r_mm: FloatArray
    contact_angle_deg: FloatArray
    two_point: BoolArray
    second_gap_mm: FloatArray
    second_wheel_y_mm: FloatArray
    second_rail_y_mm: FloatArray
    second_rolling_radius_mm: FloatArray
    second_contact_angle_deg: FloatArray
    flange_contact: BoolArray
    flange_wheel_y_mm: FloatArray
    flange_rail_y_mm: FloatArray
    flange_contact_angle_deg: FloatArray
    valid: BoolArray  # this wheel has a contact (with the roll: both have, balanced)


@dataclass(frozen=True, eq=False)
class WheelsetContact:
    """Contact geometry of a wheelset over the displacements ``lateral_mm`` (N,).

    ``roll_rad``: + lifts the right (+y) wheel; ``axle_height_mm``: height of the axle above the
    top of rail (with roll off: the right wheel's); ``right``/``left``: :class:`WheelContact`
    of the +y and the -y wheel; ``valid``: both wheels found their rail, the roll balanced and
    neither rides on its flange; ``derailed``: a wheel touches beyond the steepest point of its
    flank (towards the tip) at a contact angle below the setup's flange-contact angle, riding on
    its flange (no geometry is given there: NaN)."""

    lateral_mm: FloatArray
    roll_rad: FloatArray
    axle_height_mm: FloatArray
    right: WheelContact
    left: WheelContact
    valid: BoolArray
    derailed: BoolArray
    pair: ContactPair

    @property
    def rolling_radius_difference_mm(self) -> FloatArray:
        """r_right - r_left [mm] (the Delta r function of EN 15302)."""
        return self.right.rolling_radius_mm - self.left.rolling_radius_mm


def contact_geometry(wheel: ProfilePoints, rail: ProfilePoints, lateral_mm: FloatLike,
                     setup: ContactSetup | None = None) -> WheelsetContact:
    """Prepare the pair and solve it at the displacements ``lateral_mm`` (one call)."""
    return solve(prepare(wheel, rail, setup), lateral_mm)


def solve(pair: ContactPair, lateral_mm: FloatLike) -> WheelsetContact:
    """Contact geometry of the prepared pair at the wheelset displacements ``lateral_mm``
    [mm], + towards the right (+y) rail; vectorised."""
    return _wheelset(pair, lateral_mm, pair.setup.overwidening_mm)


def _wheelset(pair: ContactPair, lateral_mm: FloatLike, overwidening_mm: float) -> WheelsetContact:
    y = np.atleast_1d(np.asarray(lateral_mm, dtype=float))
    if y.ndim != 1 or not np.all(np.isfinite(y)):
        raise ValueError("lateral_mm must be finite numbers")
    res = search(pair, y, overwidening_mm=overwidening_mm)
    sides = {}
    for name in ("right", "left"):
        d = res[name]
        d["delta_r_mm"] = d["rolling_radius_mm"] - pair.reference_radius_mm
        sides[name] = WheelContact(**d)
    return WheelsetContact(lateral_mm=y, roll_rad=res["roll_rad"], axle_height_mm=res["height"],
                           right=sides["right"], left=sides["left"], valid=res["valid"],
                           derailed=res["derailed"], pair=pair)


# --------------------------------------------------------------------------- derived numbers

def delta_r_profile(pair: ContactPair, lateral_mm: FloatLike | None = None, name: str | None = None) -> Profile:
    """The paper's single-wheel table (``profiles.delta_r.Profile``): the growth of a wheel's rolling
    radius when the wheelset moves y towards that wheel's flange (docs/contact-geometry.md,
    "Outputs"). The equilibrium reads it for each wheel at its own displacement from its own
    rail (the exterior at y_c, the interior at -(y_c + S), docs/method.md "Wheel profile"), so
    it is computed for the right wheel on the nominal gauge
    * for y >= 0 with the rigid wheelset's roll (the other wheel on its tread, as in the curve;
      near the flange contact the roll slides the wheel over its rail by r0 roll, 1-5 mm),
    * for y < 0 with the wheelset level: on the nominal gauge the other wheel would be climbing
      its flange, which in the curve the over-widening keeps it from; on the tread the roll adds
      only lambda r0 roll, about 3 % of Delta r.
    Default displacements: -35 to +15 mm every 0.1 mm, cut where the wheel no longer finds its
    rail or rides on its flange. ``Delta r = 0`` in the centred position."""
    if lateral_mm is None:
        lateral_mm = np.round(np.arange(-35.0, 15.0 + 1e-9, 0.1), 10)
    y = np.asarray(lateral_mm, dtype=float)
    if y.ndim != 1 or y.size < 3 or np.any(np.diff(y) <= 0):
        raise ValueError("lateral_mm must be at least 3 strictly increasing displacements")
    neg = y < 0
    dr = np.full(y.shape, np.nan)
    if neg.any():
        r = search(pair, y[neg], overwidening_mm=0.0, level=True)["right"]["rolling_radius_mm"]
        dr[neg] = r - pair.reference_radius_mm
    if (~neg).any():
        r = search(pair, y[~neg], overwidening_mm=0.0)["right"]["rolling_radius_mm"]
        dr[~neg] = r - pair.reference_radius_mm
    ok = np.isfinite(dr) & (np.abs(dr) <= 50.0) & (np.abs(y) <= 100.0)
    if not ok.any():
        raise ValueError(f"{pair.wheel.name} on {pair.rail.name}: no contact at the displacements")
    first, last = np.nonzero(ok)[0][[0, -1]]
    keep = slice(first, last + 1)
    if not ok[keep].all():  # keep the contiguous run around the centred position
        i0 = int(np.argmin(np.abs(y)))
        bad = np.nonzero(~ok)[0]
        lo = bad[bad < i0].max() + 1 if np.any(bad < i0) else 0
        hi = bad[bad > i0].min() if np.any(bad > i0) else y.size
        keep = slice(lo, hi)
    label = name or f"{pair.wheel.name} on {pair.rail.name}"
    return Profile(label, tuple(float(v) for v in y[keep]), tuple(float(v) for v in dr[keep]))


def equivalent_conicity(pair: ContactPair, amplitude_mm: float = 3.0, method: str = "harmonic",
                        samples: int = 256) -> float:
    """Equivalent conicity at the amplitude ``amplitude_mm`` ("Equivalent conicity").

    ``harmonic``: harmonic linearisation of the rolling-radius difference Delta r(y) = r_right -
    r_left over a sinusoidal lateral motion y = A sin(theta): lambda = 1/(2 pi A) * integral over
    0..2 pi of Delta r(A sin theta) sin theta d theta (the first Fourier coefficient; the same
    as a least-squares fit of Delta r = 2 lambda y weighted with the time a sinusoid spends at
    each y). ``secant``: (Delta r(A) - Delta r(-A)) / (4 A), i.e. (r_right - r_left)/(2 A) at
    y = A for a symmetric pair. Computed on the nominal gauge without over-widening."""
    a = float(amplitude_mm)
    if not 0.0 < a <= 20.0:
        raise ValueError("amplitude_mm must be between 0 and 20 mm")
    key = (a, method, samples)
    if key not in pair._conicity:  # a pair's geometry never changes: computed once
        pair._conicity[key] = _equivalent_conicity(pair, a, method, samples)
    return pair._conicity[key]


def _equivalent_conicity(pair: ContactPair, a: float, method: str, samples: int) -> float:
    if method == "secant":
        res = search(pair, np.array([-a, a]), overwidening_mm=0.0)
        dr = res["right"]["rolling_radius_mm"] - res["left"]["rolling_radius_mm"]
        return float((dr[1] - dr[0]) / (4.0 * a))
    if method != "harmonic":
        raise ValueError("method must be 'harmonic' or 'secant'")
    theta = (np.arange(samples) + 0.5) * (2.0 * np.pi / samples)
    ys = a * np.sin(theta)
    res = search(pair, ys, overwidening_mm=0.0)
    dr = res["right"]["rolling_radius_mm"] - res["left"]["rolling_radius_mm"]
    if not np.all(np.isfinite(dr)):
        raise ValueError(f"{pair.wheel.name} on {pair.rail.name}: no contact within +-{a:g} mm")
    return float(np.mean(dr * np.sin(theta)) / a)


def flange_angle_deg(result: WheelsetContact) -> float:
    """Flange angle: the largest contact angle of a flange contact over the displacements
    (either wheel, the contact or the second point of a two-point contact); NaN when the
    displacements reach no flange contact."""
    vals = np.concatenate([result.right.flange_contact_angle_deg, result.left.flange_contact_angle_deg])
    vals = vals[np.isfinite(vals)]
    return float(vals.max()) if vals.size else float("nan")


def flank_angle_deg(pair: ContactPair) -> float:
    """Steepest slope of the wheel profile between its flange tip and the measuring plane [deg]:
    the largest contact angle the flange can offer (a geometric check of ``flange_angle_deg``)."""
    return float(np.degrees(np.arctan(np.interp(pair.flank_y_mm, pair.wheel_y_mm, pair.wheel_slope))))


def flange_contact_lateral_mm(result: WheelsetContact) -> float:
    """Smallest displacement y >= 0 of ``result`` at which the right wheel touches the rail with
    its flange (the flange-contact position, the geometric counterpart of the paper's c/2);
    NaN when none of the displacements reaches it."""
    y = result.lateral_mm
    sel = (y >= 0) & result.right.flange_contact
    return float(y[sel].min()) if sel.any() else float("nan")


#: Columns of a contact table (``table``): name (unit in the name), meaning. The CLI's CSV, the
#: workbook and the GUI share this layout.
TABLE_COLUMNS = (
    ("lateral_mm", "wheelset displacement y, + towards the right (+y, exterior) rail"),
    ("roll_mrad", "wheelset roll, + lifts the right wheel"),
    ("rolling_radius_right_mm", "rolling radius of the right wheel"),
    ("rolling_radius_left_mm", "rolling radius of the left wheel"),
    ("delta_r_right_mm", "growth of the right wheel's rolling radius from the centred position"),
    ("delta_r_left_mm", "growth of the left wheel's rolling radius from the centred position"),
    ("contact_angle_right_deg", "contact angle of the right wheel, + leaning to the track centre"),
    ("contact_angle_left_deg", "contact angle of the left wheel, + leaning to the track centre"),
    ("two_point_right", "right wheel in two-point contact (1) or not (0)"),
    ("two_point_left", "left wheel in two-point contact (1) or not (0)"),
    ("flange_contact_right", "right wheel touching with its flange (1) or not (0)"),
    ("flange_contact_left", "left wheel touching with its flange (1) or not (0)"),
)


def table(result: WheelsetContact) -> dict[str, FloatArray]:
    """The contact table of ``result`` as columns (``TABLE_COLUMNS``; NaN where no contact)."""
    r, left = result.right, result.left
    cols = {
        "lateral_mm": result.lateral_mm, "roll_mrad": 1e3 * result.roll_rad,
        "rolling_radius_right_mm": r.rolling_radius_mm, "rolling_radius_left_mm": left.rolling_radius_mm,
        "delta_r_right_mm": r.delta_r_mm, "delta_r_left_mm": left.delta_r_mm,
        "contact_angle_right_deg": r.contact_angle_deg, "contact_angle_left_deg": left.contact_angle_deg,
        "two_point_right": r.two_point.astype(float), "two_point_left": left.two_point.astype(float),
        "flange_contact_right": r.flange_contact.astype(float),
        "flange_contact_left": left.flange_contact.astype(float),
    }
    return {name: cols[name] for name, _ in TABLE_COLUMNS}


@dataclass(frozen=True, eq=False)
class ContactSummary:
    """The numbers of a profile pair that the rest of ykq uses (``summary``)."""

    wheel: str
    rail: str
    reference_radius_mm: float        # rolling radius in the centred position
    flange_angle_deg: float           # largest contact angle on the flange (Nadal's angle)
    flank_angle_deg: float            # steepest slope of the wheel's flank (geometric check)
    flange_contact_lateral_mm: float  # smallest y at which the flange touches
    conicity_harmonic: float          # equivalent conicity at the amplitude, harmonic linearisation
    conicity_secant: float            # (r_right - r_left)/(2 y) at y = amplitude
    conicity_amplitude_mm: float
    delta_r: Profile                  # the paper's single-wheel table
    notes: tuple[str, ...] = ()       # what was done with the profiles (ContactPair.notes)
    warnings: tuple[str, ...] = ()    # implausible geometry, set-up against profiles (ContactPair.warnings)


def summary(pair: ContactPair, amplitude_mm: float = 3.0, flange_range_mm: float = 15.0,
            step_mm: float = 0.01) -> ContactSummary:
    """Flange angle, flange contact, conicity and the single-wheel table of a pair, on the
    nominal gauge without over-widening; the flange is searched over 0..``flange_range_mm``
    every ``step_mm`` (docs/contact-geometry.md, "Outputs")."""
    y = np.round(np.arange(0.0, flange_range_mm + 1e-9, step_mm), 10)
    res = _wheelset(pair, y, 0.0)
    return ContactSummary(
        wheel=pair.wheel.name, rail=pair.rail.name, reference_radius_mm=pair.reference_radius_mm,
        flange_angle_deg=flange_angle_deg(res), flank_angle_deg=flank_angle_deg(pair),
        flange_contact_lateral_mm=flange_contact_lateral_mm(res),
        conicity_harmonic=equivalent_conicity(pair, amplitude_mm),
        conicity_secant=equivalent_conicity(pair, amplitude_mm, "secant"),
        conicity_amplitude_mm=float(amplitude_mm), delta_r=delta_r_profile(pair),
        notes=pair.notes, warnings=pair.warnings)


def placed_outlines(pair: ContactPair, lateral_mm: float) -> dict[str, tuple[FloatArray, FloatArray]]:
    """The wheel and rail outlines of both sides in the track frame (Y, Z) [mm] with the wheelset
    at ``lateral_mm``, rolled and lifted as ``solve`` finds it ("Placing the wheelset"): keys
    ``right_wheel``, ``right_rail``, ``left_wheel``, ``left_rail``; for plots of the profiles in
    contact. Raises ``ValueError`` where there is no valid contact."""
    res = solve(pair, [float(lateral_mm)])
    if not res.valid[0]:
        raise ValueError(f"no contact at y = {lateral_mm:g} mm"
                         + (" (a wheel rides on its flange)" if res.derailed[0] else ""))
    s = pair.setup
    y, phi, h = res.lateral_mm[0], res.roll_rad[0], res.axle_height_mm[0]
    out = {}
    for q, name, g in ((1.0, "right", 0.5 * s.gauge_mm),
                       (-1.0, "left", 0.5 * s.gauge_mm + s.overwidening_mm)):
        c, sn = math.cos(q * phi), math.sin(q * phi)
        a = 0.5 * s.flange_back_mm + pair.wheel_outline_y_mm
        w = pair.wheel_outline_z_mm - s.nominal_radius_mm
        yr = q * y + c * a - sn * w - g
        out[f"{name}_wheel"] = (q * (yr + g), h + sn * a + c * w)
        out[f"{name}_rail"] = (q * (pair.rail_outline_y_mm + g), pair.rail_outline_z_mm.copy())
    return out
