"""The case: frozen dataclasses for every input, their field specifications and validation.

Every input has a dotted key (``track.radius_m``; a coupling case's fields ``coupling[2].force_kN``,
numbered from 1 as the paper's cases), the key of the case file (TOML) and the ``objectName`` of
the GUI widget that edits it; ``Case.get`` and ``Case.set`` take every such key. ``FIELDS`` holds, per key, the unit, the allowed
range, the meaning and the paper's equation; validation, the GUI's tooltips and the Excel
Inputs sheet all read it.

Defaults are the paper's example (Ks flat wagon, section 2.2). The method default of a new case
is the ``consistent`` variant; ``paper_case()`` uses the ``paper`` variant.
"""

from __future__ import annotations

import difflib
import functools
import math
import re
from collections.abc import Callable, Iterable
from dataclasses import MISSING, dataclass, field, fields, replace
from typing import Any, TypeVar, cast

from . import problems as _problems
from .contact_mechanics import PAPER_FRICTION
from .coupling import geometry as _cg, loads as _coupling
from .coupling.loads import B36_PRESETS, PRESETS, WITHOUT_MOMENT
from .problems import RANGE, TYPE, UNKNOWN_KEY, Problem, as_problem
from .profiles import pair as profile_pair
from .profiles.delta_r import Profile, s78
from .profiles.pair import WheelRailPair, is_pair
from .track import TABLE1_MAX_RADIUS_M, TABLE1_MIN_RADIUS_M


@dataclass(frozen=True)
class FieldSpec:
    key: str
    unit: str
    minimum: float | None
    maximum: float | None
    meaning: str
    equation: str = ""
    kind: type = float
    optional: bool = False  # None allowed: the engine derives the value


def _f(key: str, unit: str, lo: float | None, hi: float | None, meaning: str, eq: str = "", kind: type = float,
       optional: bool = False) -> FieldSpec:
    return FieldSpec(key, unit, lo, hi, meaning, eq, kind, optional)


#: where each coupling-geometry input enters docs/coupling-geometry.md
_GEOMETRY_EQUATIONS = {
    "length_over_buffers_m": "(CG1)", "buffer_spacing_mm": "(CG5)", "buffer_head_radius_mm": "(CG5), (CG13)",
    "buffer_head_width_mm": "(CG13)", "buffer_stroke_mm": "(CG8)", "half_coupling_length_mm": "(CG4)",
    "screw_tightening_range_mm": "(CG4)", "draw_gear_preload_kN": "(CG7), (CG12)",
    "draw_gear_stiffness_kN_per_mm": "(CG7), (CG12)",
}

FIELDS: dict[str, FieldSpec] = {s.key: s for s in (
    _f("name", "", None, None, "name of the case (window title, report and export headers)", "", kind=str),
    _f("wagon.tare_t", "t", 1.0, 200.0, "wagon tare (empty mass)", "eq. (23): G_cs = tare - 2 M_axle"),
    _f("wagon.axle_mass_t", "t", 0.1, 5.0, "mass of one wheelset (unsprung)", "eq. (23)"),
    _f("wagon.wheel_load_t", "t", 0.5, 20.0, "static wheel load Q0 of the empty wagon (1 t = 10 kN, as in Table 4); "
       "used with switch A8 (the paper variant), else Q0 = (tare + payload) g / 4", "eqs. (13)-(15), (25); A8"),
    _f("wagon.payload_t", "t", 0.0, 200.0, "payload of the loaded wagon; 0: the empty wagon only, else the "
       "assessment covers the empty and the loaded wagon", "eq. (23), method.md: Masses"),
    _f("wagon.pitch_m", "m", 2.0, 20.0, "wheelbase a (distance between the axles)", "eqs. (3)-(4), (20)-(22)"),
    _f("wagon.wheel_radius_m", "m", 0.2, 0.7, "nominal rolling radius r", "eqs. (5)-(9)"),
    _f("wagon.lateral_surface_m2", "m2", 0.0, 200.0, "lateral surface S_c exposed to the wind", "eq. (24)"),
    _f("wagon.cg_height_m", "m", 0.2, 5.0, "height h_c of the centrifugal force above the rail", "eq. (25)"),
    _f("wagon.wind_height_m", "m", 0.2, 6.0, "height h_v of the wind force above the rail", "eq. (25)"),
    _f("wagon.flexibility", "-", 0.0, 1.0, "vehicle flexibility coefficient S", "eq. (23)"),
    _f("track.radius_m", "m", TABLE1_MIN_RADIUS_M, TABLE1_MAX_RADIUS_M, "curve radius R (above 350 m or below 100 m give track.overwidening_mm; then 50 to 3000 m)", "Table 1, eqs. (1)-(4)"),
    _f("track.half_gauge_m", "m", 0.5, 1.0, "half distance e between the contact points", "eqs. (5)-(7), (20)-(23), (25)"),
    _f("track.cant_deficiency_mm", "mm", 0.0, 250.0, "admissible cant deficiency I", "V_max"),
    _f("track.cant_mm", "mm", 0.0, 200.0, "cant h; empty: eq. (1) from R", "eq. (1)", optional=True),
    _f("track.overwidening_mm", "mm", 0.0, 40.0, "gauge over-widening S; empty: Table 1 from R", "Table 1", optional=True),
    _f("track.base_clearance_mm", "mm", 0.0, 30.0, "play of the wheelset in straight track (the 10 in sigma = 10 + S)", "sigma = 10 + S"),
    _f("track.wind_pressure_daN_m2", "daN/m2", 0.0, 300.0, "specific wind pressure W", "eq. (24)"),
    _f("track.wind_direction", "", None, None, "direction of the wind F_v: worst (both, the worse of each output), "
       "exterior, interior, none, or with_F_cn (F_cn's orientation, Table 4's header); A2/A5 override it", "eqs. (20)-(25)", kind=str),
    _f("contact.rail_head_radius_m", "m", 0.05, 2.0, "transverse radius rho_s of the rail head", "eq. (9)"),
    _f("contact.shear_modulus_tf_cm2", "tf/cm2", 100.0, 2000.0, "shear modulus G of wheel and rail", "eq. (13)"),
    _f("contact.poisson_ratio", "-", 0.0, 0.5, "Poisson's ratio", "eq. (13)"),
    _f("contact.friction_c0", "-", 0.0, 1.0, "friction law mu = c0 + c1 Q + c2 Q^2 (Q in t): c0", "eq. (15)"),
    _f("contact.friction_c1", "1/t", -1.0, 1.0, "friction law: c1", "eq. (15)"),
    _f("contact.friction_c2", "1/t2", -0.1, 0.1, "friction law: c2", "eq. (15)"),
    # a wheel/rail pair as the wheel profile ([contact.profile] wheel, rail and its set-up;
    # docs/contact-geometry.md, "In a case"); r0 is wagon.wheel_radius_m
    _f("contact.profile.wheel", "", None, None, "wheel profile of a wheel/rail pair: 'S1002' (bundled) or a "
       "file (.whl, .prw, .csv, .toml; a relative path is taken from the case file's folder); empty: the "
       "profile is a table of points", "method.md: Wheel profile", kind=str, optional=True),
    _f("contact.profile.rail", "", None, None, "rail profile of a wheel/rail pair: '60E1' (bundled) or a "
       "file (.ban, .prr, .csv, .toml); empty: the profile is a table of points", "method.md: Wheel profile",
       kind=str, optional=True),
    _f("contact.profile.rail_inclination", "", None, None, "inclination of the rails of a wheel/rail pair: "
       "auto (1:40, or as it is where the rail's file says it is inclined and its head is tilted), 1:20, 1:30, "
       "1:40, 1:n, none, or inclined (the rail profile is already inclined)",
       "contact-geometry.md: Inputs", kind=str),
    _f("contact.profile.gauge_mm", "mm", 900.0, 1700.0, "track gauge between the gauge points "
       "(wheel/rail pair; the curve's over-widening is added by the equilibrium)", "contact-geometry.md: Inputs"),
    _f("contact.profile.flange_back_mm", "mm", 850.0, 1650.0, "distance between the inner faces of the "
       "wheels (flange-back distance; wheel/rail pair)", "contact-geometry.md: Inputs"),
    _f("contact.profile.measuring_plane_mm", "mm", 30.0, 100.0, "distance of the measuring plane (where the "
       "rolling radius is wagon.wheel_radius_m) from the flange back (wheel/rail pair)", "contact-geometry.md: Inputs"),
    _f("contact.profile.gauge_height_mm", "mm", 5.0, 20.0, "the gauge is measured this far below the top "
       "of rail (wheel/rail pair)", "contact-geometry.md: Inputs"),
    _f("speed.first_kmh", "km/h", 0.0, 200.0, "first speed of the grid", ""),
    _f("speed.step_kmh", "km/h", 0.1, 50.0, "speed step of the grid", ""),
    _f("speed.include_vmax", "", None, None, "add V_max as the last speed", "", kind=bool),
    _f("coupling.label", "", None, None, "name of the coupling case", "", kind=str),
    _f("coupling.enabled", "", None, None, "compute this coupling case", "", kind=bool),
    _f("coupling.preset", "", None, None, "preset it was made from: without, b36_none, b36_half, b36_full or custom", "", kind=str),
    _f("coupling.compression_mm", "mm", 0.0, 200.0, "buffer compression C_T (ERRI B36 RP 32); entered, "
       "used with force_from = entered (the geometry computes it otherwise)", ""),
    _f("coupling.force_kN", "kN", 0.0, 2000.0, "buffing/draw-gear force F_TLC; entered, used with "
       "force_from = entered (the geometry computes it otherwise)", "eq. (19)"),
    _f("coupling.bg_m", "m", 0.0, 2.0, "distance BG between draw-gear and buffer axes; empty (force_from = "
       "geometry only): the geometric lever M_TLC/F_TLC of the coupling geometry", "eq. (19); coupling-geometry.md (CG10)",
       optional=True),
    _f("coupling.force_from", "", None, None, "where F_TLC and C_T come from: entered (F_TLC and BG as typed) "
       "or geometry (the coupling geometry at the case's radius, tightening and train force)",
       "eq. (19); coupling-geometry.md (CG1)-(CG10)", kind=str),
    _f("coupling.tightening", "", None, None, "initial screw tightening t: none (0), half (S^M), full (2S^M) "
       "or entered (tightening_mm); force_from = geometry", "coupling-geometry.md (CG4), (CG6)", kind=str),
    _f("coupling.tightening_mm", "mm", 0.0, 300.0, "screw tightening t for tightening = entered, at most the "
       "tightening range 2S^M (coupling_geometry.screw_tightening_range_mm)", "coupling-geometry.md (CG4)"),
    _f("coupling.train_force_kN", "kN", -1000.0, 1000.0, "train force Z across the coupling (+ tension, - "
       "compression; the paper: 0); enters the geometry's balance and the both-ends lateral force -2 Z sin(theta)",
       "coupling-geometry.md (CG7), (CG11)"),
    _f("limits.flange_angle_deg", "deg", 30.0, 89.0, "flange angle gamma of the wheel (Nadal's limit; with a "
       "wheel/rail pair only when limits.flange_angle_from_profile is off)", "method.md: Limits"),
    _f("limits.flange_angle_from_profile", "", None, None, "with a wheel/rail pair, Nadal's flange angle is the "
       "pair's largest contact angle on the flange (off: limits.flange_angle_deg)", "method.md: Limits", kind=bool),
    _f("limits.flange_friction", "-", 0.0, 1.0, "friction coefficient mu at the flange contact (Nadal's limit)", "method.md: Limits"),
    _f("limits.yq_limit", "-", 0.1, 3.0, "limit of the flanging wheel's Y/Q (EN 14363: 0.8 for R >= 250 m)", "method.md: Limits"),
    _f("limits.prudhomme_alpha", "-", 0.1, 2.0, "alpha of Prud'homme's limit sum Y <= alpha (10 + 2 Q0/3) kN (0.85 wagons)", "method.md: Limits"),
    # the twisted-track load case (docs/method.md, "Twisted track"; ykq_engine.twist)
    _f("twist.enabled", "", None, None, "assess the twisted-track load case beside the uniform curve: the leading "
       "axle's exterior (flanging) wheel and the diagonally opposite wheel unloaded by the track twist",
       "method.md: Twisted track", kind=bool),
    _f("twist.twist_per_mille", "\u2030", 0.0, 30.0, "track twist over the wheelbase; empty: the test twist "
       "g_lim of EN 14363 from the wheelbase 2a* = wagon.pitch_m (7 below 4 m, 20/2a* + 2 up to 20 m, 3 above; "
       "assumed from the standard's formula, see method.md)", "method.md: Twisted track (T1)", optional=True),
    _f("twist.stiffness_kN_per_mille", "kN/\u2030", 0.0, 50.0, "twist stiffness: wheel unloading per \u2030 of "
       "twist (a twist-rig test, or c_z a (b_s/e)^2 / 4 from the vertical spring stiffness c_z per wheel); not "
       "used when twist.measured_unloading is given", "method.md: Twisted track (T2)"),
    _f("twist.measured_unloading", "-", 0.0, 0.95, "wheel unloading dQ/Q0 of the empty wagon measured at "
       "twist.twist_per_mille (a twist-rig test); empty: from twist.stiffness_kN_per_mille",
       "method.md: Twisted track (T2)", optional=True),
    _f("twist.unloading_limit", "-", 0.1, 0.95, "limit of the flanging wheel's unloading dQ/Q0 on twisted track "
       "(UIC 530-2 / EN 14363: 0.6)", "method.md: Twisted track (T5)"),
    _f("twist.yq_limit", "-", 0.1, 3.0, "limit of the flanging wheel's Y/Q on twisted track; empty: Nadal's "
       "limit with the flange angle in use and limits.flange_friction (1.20 at 70 deg, mu 0.36)",
       "method.md: Twisted track (T5)", optional=True),
    *(_f(f"coupling_geometry.{name}", unit, lo, hi, meaning, "coupling-geometry.md " + _GEOMETRY_EQUATIONS[name])
      for name, (unit, lo, hi, meaning) in _cg.GEOMETRY_FIELDS.items() if name != "pitch_m"),
    _f("method.coupling_model", "", None, None, "where the coupling forces act: worst (front_end, rear_end and "
       "both_ends computed, each assessed output the worse; Table 4's columns are the front end's), front_end "
       "(the paper: the front end angled, a curve entry, M_TLC turns the nose inwards), rear_end (the rear end "
       "angled, a curve exit: the nose turns outwards) or both_ends (uniform curve: the couples cancel, the "
       "lateral force -2 Z sin(theta) remains); independent of method.variant",
       "eq. (19); coupling-geometry.md (CG11); method.md: Coupling end", kind=str),
    _f("propel.radius_1_m", "m", 100.0, 350.0, "radius of the first curve of the S-curve (turns left; "
       "EN 15839: 150 m)", "method.md: Propelling through an S-curve (S1)"),
    _f("propel.radius_2_m", "m", 100.0, 350.0, "radius of the second curve of the S-curve (opposite hand)",
       "method.md: Propelling through an S-curve (S1)"),
    _f("propel.straight_1_m", "m", 0.0, 50.0, "intermediate straight of the first layout (EN 15839: none)",
       "method.md: Propelling through an S-curve (S1)"),
    _f("propel.straight_2_m", "m", 0.0, 50.0, "intermediate straight of the second layout (EN 15839: a short one, 6 m)",
       "method.md: Propelling through an S-curve (S1)"),
    _f("propel.speed_kmh", "km/h", 0.0, 40.0, "speed of the propelled train (quasi-static; assumed 10 km/h)",
       "eq. (23); method.md: Propelling through an S-curve"),
    _f("propel.force_max_kN", "kN", 10.0, 2000.0, "the compressive force the wagon must endure: the map runs from 0 to it, Z_max is "
       "searched below it (ykq-engine propel exits 1 when a limit is reached below it)",
       "method.md: Propelling through an S-curve (S12)"),
    _f("propel.neighbour_length_over_buffers_m", "m", 0.0, 40.0, "length over buffers of both neighbours "
       "(0: the assessed wagon's)", "method.md: Propelling through an S-curve (S3)"),
    _f("propel.neighbour_pitch_m", "m", 0.0, 20.0, "pivot distance (wheelbase) of both neighbours (0: the assessed "
       "wagon's)", "method.md: Propelling through an S-curve (S3)"),
    _f("method.variant", "", None, None, "paper (reproduces Table 4), consistent (printed equations read consistently) or custom", "", kind=str),
    _f("method.a1_lateral_lever_p_plus_half_pitch", "", None, None, "A1: F_cn + F_v act with lever p + a/2 about the pole (paper's program) instead of p - a/2", "eqs. (20)-(22)", kind=bool),
    _f("method.a2_wind_always_exterior", "", None, None, "A2: the wind enters the equilibrium as +F_v at every speed instead of with F_cn's orientation", "eqs. (20)-(22), (24)", kind=bool),
    _f("method.a3_eta_zero", "", None, None, "A3: eta = 0 (K = 1, levers e) instead of eq. (7)", "eq. (7)", kind=bool),
    _f("method.a4_overwidening_contact", "", None, None, "A4: interior creepage -(e+S)/R, levers e - y_c and e + S + y_c", "eqs. (5)-(6), (20)-(22)", kind=bool),
    _f("method.a5_load_transfer_wind_slip", "", None, None, "A5: in dQ the wind counts +0.043 kN while F_cn < 0 (the paper program's slip)", "eq. (25)", kind=bool),
    _f("method.a6_half_wind", "", None, None, "A6: F_v = S_c W / 2 (Table 4's F_v column) instead of S_c W", "eq. (24)", kind=bool),
    _f("method.a7_load_transfer_each_axle", "", None, None, "A7: every axle's wheels carry the whole vehicle's overturning moment, dQ = (F_cn h_c + F_v h_v)/(2e) as eq. (25) prints, instead of dQ = (F_cn h_c + F_v h_v)/(4e) (the moment shared by the two axles)", "eq. (25)", kind=bool),
    _f("method.a8_wheel_load_as_entered", "", None, None, "A8: Q0 = wagon.wheel_load_t as entered, independent of the tare (the paper: 4.3 t beside a 13.2 t tare) instead of Q0 = (tare + payload) g / 4", "eqs. (13)-(15), (23), (25)", kind=bool),
)}


MAX_COUPLING_CASES = 12
MAX_LABEL_CHARS = 80
MAX_NAME_CHARS = 200
RADIUS_MAX_WITH_EXPLICIT_S_M = 3000.0
#: the smallest radius with an explicit over-widening (sidings and works tracks; Table 1 starts
#: at 100 m). 50 m: eq. (1)'s cant (R - 50)/2 is zero there; an assumption, docs/method.md
RADIUS_MIN_WITH_EXPLICIT_S_M = 50.0


@dataclass(frozen=True)
class Wagon:
    tare_t: float = 13.2
    axle_mass_t: float = 1.1
    wheel_load_t: float = 4.3
    payload_t: float = 0.0
    pitch_m: float = 9.0
    wheel_radius_m: float = 0.46
    lateral_surface_m2: float = 4.17
    cg_height_m: float = 1.1
    wind_height_m: float = 1.1
    flexibility: float = 0.3


@dataclass(frozen=True)
class Track:
    radius_m: float = 150.0
    half_gauge_m: float = 0.75
    cant_deficiency_mm: float = 90.0
    cant_mm: float | None = None
    overwidening_mm: float | None = None
    base_clearance_mm: float = 10.0
    wind_pressure_daN_m2: float = 50.0
    wind_direction: str = "worst"  # ykq_engine.wind.DIRECTIONS


@dataclass(frozen=True)
class ProfileSetup:
    """Set-up of a wheel/rail pair (keys ``contact.profile.<name>``; ykq_engine.profiles.pair):
    the Manchester Contact Benchmark's, r0 = wagon.wheel_radius_m. Kept (and unused) while the
    profile is a table of points."""

    rail_inclination: str = "auto"
    gauge_mm: float = 1435.0
    flange_back_mm: float = 1360.0
    measuring_plane_mm: float = 70.0
    gauge_height_mm: float = 14.0


#: the keys of the pair's set-up, contact.profile.<name>
PROFILE_SETUP_KEYS = tuple(f"{profile_pair.PREFIX}.{f.name}" for f in fields(ProfileSetup))
#: the keys naming the pair's profiles (a ProfileRef each)
PROFILE_REF_KEYS = {profile_pair.WHEEL_KEY: "wheel", profile_pair.RAIL_KEY: "rail"}


@dataclass(frozen=True)
class Contact:
    rail_head_radius_m: float = 0.3
    shear_modulus_tf_cm2: float = 840.0
    poisson_ratio: float = 0.3
    friction_c0: float = PAPER_FRICTION[0]
    friction_c1: float = PAPER_FRICTION[1]
    friction_c2: float = PAPER_FRICTION[2]
    #: a table of points (S78 or measured) or a wheel/rail pair (profiles.pair.WheelRailPair)
    profile: Profile | WheelRailPair = field(default_factory=s78)
    profile_setup: ProfileSetup = field(default_factory=ProfileSetup)

    @property
    def friction(self) -> tuple[float, float, float]:
        return (self.friction_c0, self.friction_c1, self.friction_c2)


@dataclass(frozen=True)
class CouplingCase:
    """One coupling case. ``force_from = "entered"`` (the paper's way, and every file written
    before the coupling geometry existed): C_T, F_TLC and BG as entered. ``"geometry"``: C_T and F from the coupling
    geometry ([coupling_geometry]) at the case's radius with the screw tightening and the train
    force; BG as entered, or None for the geometric lever (``coupling.loads.loads``)."""

    label: str
    enabled: bool = True
    preset: str = "custom"
    compression_mm: float = 0.0
    force_kN: float = 0.0
    bg_m: float | None = 0.0
    force_from: str = "entered"
    tightening: str = "none"
    tightening_mm: float = 0.0
    train_force_kN: float = 0.0

    @classmethod
    def from_preset(cls, key: str, label: str | None = None, enabled: bool = True,
                    force_from: str = "entered") -> CouplingCase:
        """A case from a preset, its F from ``force_from`` (the case without moment, F = 0 and
        BG = 0, is always entered). ``Case.coupling_from_preset`` chooses the source as the
        case's other B36 cases have it."""
        p = PRESETS[key]
        if p is WITHOUT_MOMENT:
            force_from = "entered"
        return cls(label or p.label, enabled, p.key, p.compression_mm, p.force_kN, p.bg_m,
                   force_from=force_from, tightening=p.tightening)

    def matches_preset(self, key: str) -> bool:
        """C_T, F_TLC, BG and the tightening level are the preset's (the case without moment
        also needs force_from = entered)."""
        p = PRESETS.get(key)
        if p is None:
            return False
        if p is WITHOUT_MOMENT and self.force_from != "entered":
            return False
        return (self.compression_mm, self.force_kN, self.bg_m, self.tightening) == (
            p.compression_mm, p.force_kN, p.bg_m, p.tightening)

    @property
    def moment_kNm(self) -> float:
        """M_TLC = BG F_TLC of the entered values, eq. (19) (the moment of force_from = entered;
        ``coupling.loads.loads`` gives the moment of either source at a radius). NaN without BG."""
        return _coupling.moment_kNm(math.nan if self.bg_m is None else self.bg_m, self.force_kN)  # eq. (19)


#: defaults of the coupling geometry (coupling.geometry.CouplingGeometry), one place
_GEOMETRY_DEFAULTS = {f.name: f.default for f in fields(_cg.CouplingGeometry) if f.default is not MISSING}


@dataclass(frozen=True)
class CouplingGeometryInputs:
    """Section [coupling_geometry]: the wagon ends, buffers, screw coupling and draw gear of the
    wagon and its identical neighbours (docs/coupling-geometry.md, section 2; the pitch is the
    wagon's). Used by coupling cases with force_from = geometry and by the both-ends model."""

    length_over_buffers_m: float = _GEOMETRY_DEFAULTS["length_over_buffers_m"]
    buffer_spacing_mm: float = _GEOMETRY_DEFAULTS["buffer_spacing_mm"]
    buffer_head_radius_mm: float = _GEOMETRY_DEFAULTS["buffer_head_radius_mm"]
    buffer_head_width_mm: float = _GEOMETRY_DEFAULTS["buffer_head_width_mm"]
    buffer_stroke_mm: float = _GEOMETRY_DEFAULTS["buffer_stroke_mm"]
    half_coupling_length_mm: float = _GEOMETRY_DEFAULTS["half_coupling_length_mm"]
    screw_tightening_range_mm: float = _GEOMETRY_DEFAULTS["screw_tightening_range_mm"]
    draw_gear_preload_kN: float = _GEOMETRY_DEFAULTS["draw_gear_preload_kN"]
    draw_gear_stiffness_kN_per_mm: float = _GEOMETRY_DEFAULTS["draw_gear_stiffness_kN_per_mm"]
    buffer: _cg.BufferCharacteristic = field(default_factory=_cg.default_buffer_characteristic)

    def geometry(self, pitch_m: float) -> _cg.CouplingGeometry:
        return _cg.CouplingGeometry(pitch_m=pitch_m, **{f.name: getattr(self, f.name) for f in fields(self)})


@dataclass(frozen=True)
class SpeedGrid:
    first_kmh: float = 2.0
    step_kmh: float = 2.0
    include_vmax: bool = True


@dataclass(frozen=True)
class Limits:
    """Limits of the assessment (docs/method.md, "Limits and verdict"; ykq_engine.assessment)."""

    flange_angle_deg: float = 70.0  # Nadal: (tan g - mu)/(1 + mu tan g) = 1.20 with mu = 0.36
    flange_angle_from_profile: bool = True  # with a wheel/rail pair: the pair's flange angle
    flange_friction: float = 0.36
    yq_limit: float = 0.8  # EN 14363, R >= 250 m
    prudhomme_alpha: float = 0.85  # wagons


@dataclass(frozen=True)
class Propel:
    """Propelling through an S-curve (``[propel]``; docs/method.md, "Propelling through an
    S-curve"; ``ykq_engine.propelling.s_curve``): two opposite-hand curves joined by a straight, two
    layouts (two straight lengths, EN 15839's short and no intermediate straight), the speed and
    the largest compressive force of the map; neighbours of 0 m are the assessed wagon."""

    radius_1_m: float = 150.0
    radius_2_m: float = 150.0
    straight_1_m: float = 0.0
    straight_2_m: float = 6.0
    speed_kmh: float = 10.0
    force_max_kN: float = 500.0
    neighbour_length_over_buffers_m: float = 0.0
    neighbour_pitch_m: float = 0.0


@dataclass(frozen=True)
class Twist:
    """The twisted-track load case (docs/method.md, "Twisted track"; ykq_engine.twist). Off by
    default: a case without it gives the uniform curve only."""

    enabled: bool = False
    twist_per_mille: float | None = None  # None: EN 14363's test twist g_lim from the wheelbase (T1)
    #: assumed example: c_z = 1 kN/mm per wheel over the wheel, a = 9 m: c_z a / 4 (T2)
    stiffness_kN_per_mille: float = 2.25
    measured_unloading: float | None = None  # dQ/Q0 of the empty wagon at twist_per_mille
    unloading_limit: float = 0.6  # UIC 530-2, EN 14363
    yq_limit: float | None = None  # None: Nadal with the flange angle in use


#: Method fields that are not switches of the variant (their own inputs)
_NOT_SWITCHES = ("variant", "coupling_model")


@dataclass(frozen=True)
class Method:
    """The method variant and its switches A1-A8, and where the coupling forces act.

    ``coupling_model`` is independent of the variant: it states the physical situation (the
    front end angled: a curve entry, the paper's eq. (19); the rear end: a curve exit; both
    ends: a uniform curve; worst: all three, each assessed output the worse), not a reading of
    the printed equations. ``for_variant`` gives "worst", ``Case.set`` of ``method.variant``
    keeps the model chosen, ``matching_variant`` ignores it. Table 4 is reproduced by the paper
    variant with "worst" or "front_end" (Table 4's columns are the front end's)."""

    variant: str = "consistent"
    a1_lateral_lever_p_plus_half_pitch: bool = False
    a2_wind_always_exterior: bool = False
    a3_eta_zero: bool = False
    a4_overwidening_contact: bool = False
    a5_load_transfer_wind_slip: bool = False
    a6_half_wind: bool = False
    a7_load_transfer_each_axle: bool = False
    a8_wheel_load_as_entered: bool = False
    coupling_model: str = "worst"

    @classmethod
    def paper(cls) -> Method:
        return cls("paper", True, True, True, True, True, True, True, True)

    @classmethod
    def consistent(cls) -> Method:
        return cls("consistent")

    @classmethod
    def for_variant(cls, variant: str) -> Method:
        return {"paper": cls.paper, "consistent": cls.consistent}[variant]()

    @property
    def switches(self) -> dict[str, bool]:
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name not in _NOT_SWITCHES}

    def with_switch(self, name: str, value: bool) -> Method:
        """Change one switch; the variant becomes the one the switches now match, else custom."""
        changes: dict[str, Any] = {name: value}
        m = replace(self, **changes)
        return replace(m, variant=m.matching_variant())

    def matching_variant(self) -> str:
        for v in ("paper", "consistent"):
            if self.switches == Method.for_variant(v).switches:
                return v
        return "custom"


@dataclass(frozen=True)
class StudySettings:
    """The study a case file keeps (``[study]``; docs/study.md): one swept input ``key`` (a
    numeric key, ``coupling[n].force_kN`` for a coupling case's), ``count`` values from
    ``start`` to ``stop``. Not an input of the sweep: it is what the Study window (and
    ``ykq-engine study`` without ``--vary``) runs. ``ykq_engine.studies.study.settings_problems``
    checks it."""

    key: str = "track.radius_m"
    start: float = 100.0  # Table 1's radii
    stop: float = 350.0
    count: int = 51


def default_couplings(force_from: str = "geometry") -> tuple[CouplingCase, ...]:
    """The paper's four cases (1)-(4): without moment, then the three B36 RP 32 presets with
    their F from ``force_from`` (new cases: the geometry; the paper case: entered)."""
    return (CouplingCase.from_preset(WITHOUT_MOMENT.key),) + tuple(
        CouplingCase.from_preset(p.key, force_from=force_from) for p in B36_PRESETS)


def unknown_key_text(key: str, known: Iterable[str]) -> str:
    """ "unknown key", with the closest known key when one is close (a typing error): the one
    message of an unknown key in a case file and in ``Case.get``/``Case.set``."""
    close = difflib.get_close_matches(str(key), list(known), n=1, cutoff=0.75)
    return f"unknown key (did you mean {close[0]}?)" if close else "unknown key"


_Method = TypeVar("_Method", bound=Callable[..., Any])


def _known_key(method: _Method) -> _Method:
    """``Case.get``/``Case.set`` raise CaseError for a key the case does not have (with the
    closest known key), never an AttributeError or TypeError from the dataclasses."""

    @functools.wraps(method)
    def checked(self: Case, key: str, *args: Any) -> Any:
        try:
            return method(self, key, *args)
        except (AttributeError, TypeError, ValueError) as exc:
            if isinstance(exc, CaseError):
                raise
            m = re.match(r"(coupling\[\d+\])\.", str(key))
            if m:  # coupling[n].x: suggest within the coupling case's keys, same n
                known = [f"{m.group(1)}.{k.split('.', 1)[1]}" for k in FIELDS if k.startswith("coupling.")]
            else:
                known = [*FIELDS, "contact.profile", *STUDY_KEYS]
            raise CaseError([Problem(str(key), _MISSING, unknown_key_text(key, known), UNKNOWN_KEY)]) from exc
    return cast(_Method, checked)


@dataclass(frozen=True)
class Case:
    name: str = "new case"
    wagon: Wagon = field(default_factory=Wagon)
    track: Track = field(default_factory=Track)
    contact: Contact = field(default_factory=Contact)
    couplings: tuple[CouplingCase, ...] = field(default_factory=default_couplings)
    speed: SpeedGrid = field(default_factory=SpeedGrid)
    method: Method = field(default_factory=Method)
    limits: Limits = field(default_factory=Limits)
    coupling_geometry: CouplingGeometryInputs = field(default_factory=CouplingGeometryInputs)
    study: StudySettings = field(default_factory=StudySettings)
    twist: Twist = field(default_factory=Twist)
    propel: Propel = field(default_factory=Propel)

    @_known_key
    def get(self, key: str) -> Any:
        """Value of a dotted key, e.g. ``case.get("track.radius_m")``, ``case.get("coupling[2].bg_m")``;
        ``name`` is the case's name."""
        if key == "name":
            return self.name
        ck = parse_coupling_key(key)
        if ck is not None:
            return getattr(self.couplings[self._coupling_index(key, ck[0])], ck[1])
        if key in PROFILE_SETUP_KEYS:
            return getattr(self.contact.profile_setup, key.rsplit(".", 1)[1])
        if key in PROFILE_REF_KEYS:  # the spec of the pair's profile; None for a table of points
            p = self.contact.profile
            return p.ref(PROFILE_REF_KEYS[key]).spec if is_pair(p) else None
        section, name = key.split(".", 1)
        return getattr(getattr(self, section), name)

    @_known_key
    def set(self, key: str, value: Any) -> Case:
        """A copy with one dotted key changed. ``method.variant`` resets the switches (not
        ``method.coupling_model``); ``coupling[n].preset`` takes C_T, F_TLC, BG and the tightening
        level of the preset (and its label, unless the case has a label of its own); a changed
        C_T, F_TLC, BG, tightening or force_from that no longer matches the coupling case's preset
        makes it "custom"; setting F_TLC of a case whose forces come from the geometry makes them
        entered (force_from = "entered": the F typed is the one used). A changed ``limits.flange_angle_deg`` on a case
        with a wheel/rail pair turns ``limits.flange_angle_from_profile`` off (the angle given
        is taken). ``contact.profile.wheel``/``.rail`` take a ``profiles.pair.ProfileRef``."""
        if key == "name":
            return replace(self, name=value)
        ck = parse_coupling_key(key)
        if ck is not None:
            return self._set_coupling_key(self._coupling_index(key, ck[0]), ck[1], value)
        if key in PROFILE_SETUP_KEYS:
            c = self.contact
            return replace(self, contact=replace(c, profile_setup=replace(c.profile_setup,
                                                                          **{key.rsplit(".", 1)[1]: value})))
        if key in PROFILE_REF_KEYS:
            p = self.contact.profile
            if not is_pair(p) or not isinstance(value, profile_pair.ProfileRef):
                raise CaseError([Problem(key, _MISSING, "takes a profiles.pair.ProfileRef of a wheel/rail pair (set "
                                         "contact.profile to a profiles.pair.WheelRailPair first)", TYPE)])
            pair = WheelRailPair(value, p.rail) if PROFILE_REF_KEYS[key] == "wheel" else WheelRailPair(p.wheel, value)
            return replace(self, contact=replace(self.contact, profile=pair))
        if key == "limits.flange_angle_deg" and is_pair(self.contact.profile) and value != self.limits.flange_angle_deg:
            # an angle given with a pair is the user's: Nadal takes it, not the pair's
            return replace(self, limits=replace(self.limits, flange_angle_deg=value, flange_angle_from_profile=False))
        section, name = key.split(".", 1)
        if section == "method":
            if name == "variant":
                m = replace(Method.for_variant(value), coupling_model=self.method.coupling_model) \
                    if value in ("paper", "consistent") else replace(self.method, variant=value)
                return replace(self, method=m)
            if name == "coupling_model":  # not a switch of the variant
                return replace(self, method=replace(self.method, coupling_model=value))
            return replace(self, method=self.method.with_switch(name, value))
        return replace(self, **{section: replace(getattr(self, section), **{name: value})})

    def set_coupling(self, index: int, **changes: Any) -> Case:
        cs = list(self.couplings)
        cs[index] = replace(cs[index], **changes)
        return replace(self, couplings=tuple(cs))

    def remove_coupling(self, index: int) -> Case:
        """A copy without coupling case ``index`` (0-based). A study over a field of a later
        coupling case follows its case's new number; one over the removed case's field sweeps
        the radius instead (Table 1's radii, the same number of values)."""
        cs = list(self.couplings)
        cs.pop(index)
        study = self.study
        ck = parse_coupling_key(study.key)
        if ck is not None and ck[0] == index:
            study = StudySettings(count=study.count)
        elif ck is not None and ck[0] > index:
            study = replace(study, key=f"coupling[{ck[0]}].{ck[1]}")
        return replace(self, couplings=tuple(cs), study=study)

    def _coupling_index(self, key: str, index: int) -> int:
        if not 0 <= index < len(self.couplings):
            raise KeyError(f"{key}: the case has {len(self.couplings)} coupling cases")
        return index

    def _set_coupling_key(self, index: int, name: str, value: Any) -> Case:
        old = self.couplings[index]
        if name == "preset" and value in PRESETS:
            # a label that was a preset's default label follows the preset
            default_labels = {p.label for p in PRESETS.values()}
            own = old.label if isinstance(old.label, str) and old.label.strip() and old.label not in default_labels \
                else None
            cs = list(self.couplings)
            cs[index] = replace(CouplingCase.from_preset(value, own, old.enabled, self._preset_source(index)),
                                train_force_kN=old.train_force_kN)
            return replace(self, couplings=tuple(cs))
        changes = {name: value}
        if name == "force_kN" and old.force_from == "geometry":
            changes["force_from"] = "entered"  # a typed F_TLC is the one used
        new = self.set_coupling(index, **changes)
        if name in COUPLING_PRESET_FIELDS:
            c = new.couplings[index]
            if not c.matches_preset(c.preset):
                new = new.set_coupling(index, preset="custom")
        return new

    def _preset_source(self, index: int | None) -> str:
        """force_from of a B36 preset chosen for coupling case ``index`` (None: a new case): a
        case keeps its own; a case without moment (always entered) or a new one takes that of
        the case's other B36 cases (the paper case: entered; a new case: geometry), or geometry
        when there is none."""
        if index is not None and self.couplings[index].preset != WITHOUT_MOMENT.key:
            return self.couplings[index].force_from
        others = [c.force_from for i, c in enumerate(self.couplings)
                  if i != index and c.preset in PRESETS and c.preset != WITHOUT_MOMENT.key]
        return others[0] if others else "geometry"

    def coupling_from_preset(self, key: str, label: str | None = None) -> CouplingCase:
        """A new coupling case for this case from a preset, its F from the source the case's
        other B36 cases use (``_preset_source``)."""
        return CouplingCase.from_preset(key, label, force_from=self._preset_source(None))


#: the keys of ``[study]`` (``Case.get("study.count")``)
STUDY_KEYS = tuple(f"study.{f.name}" for f in fields(StudySettings))

_COUPLING_KEY = re.compile(r"^coupling\[(\d+)\]\.(\w+)$")

#: the coupling fields a preset sets (C_T, F_TLC, BG, the tightening level) and force_from (which
#: the case without moment needs entered); a change that leaves the preset makes the case custom
COUPLING_PRESET_FIELDS = ("compression_mm", "force_kN", "bg_m", "tightening", "force_from")


def parse_coupling_key(key: str) -> tuple[int, str] | None:
    """``coupling[2].force_kN`` -> (1, "force_kN"): the 0-based index of coupling case (2) and
    the field name; None for a key that is not a coupling case's."""
    m = _COUPLING_KEY.match(key)
    return (int(m.group(1)) - 1, m.group(2)) if m else None


def spec_key(key: str) -> str:
    """The ``FIELDS`` key of a dotted key: ``coupling[2].force_kN`` -> ``coupling.force_kN``
    (one spec for every coupling case); other keys are their own."""
    ck = parse_coupling_key(key)
    return f"coupling.{ck[1]}" if ck is not None else key


def paper_case() -> Case:
    """The paper's example: Ks flat wagon on R = 150 m, speeds 2...42 km/h and V_max, the four
    coupling cases of Table 4, method variant ``paper``."""
    return Case(name="Ks flat wagon, R = 150 m (paper, Table 4)", method=Method.paper(),
                track=Track(wind_direction="with_F_cn"), couplings=default_couplings("entered"))


class CaseError(ValueError):
    """A case with invalid fields. ``problems`` lists ``problems.Problem``s, (key, value,
    message) tuples with a ``code``; ``str()`` gives one line per problem:
    ``track.radius_m = -150: must be between 100 and 350 m``. Plain (key, value, message)
    tuples (of a script) are taken too, with the code ``problems.OTHER``."""

    def __init__(self, problems: Iterable[Problem | tuple[str, object, str]]):
        self.problems: list[Problem] = [as_problem(p) for p in problems]
        super().__init__("\n".join(format_problem(*p) for p in self.problems))

    def __reduce__(self) -> tuple[Any, ...]:
        """Pickled with its problems (and the attributes of a subclass, e.g. a file's path):
        ``Exception``'s own pickling would call ``CaseError(text)`` with the joined lines."""
        return (_case_error, (type(self), self.problems), self.__dict__)


def _case_error(cls: type[CaseError], problems: list[Problem]) -> CaseError:
    """A CaseError (or subclass) rebuilt from its problems (``CaseError.__reduce__``)."""
    exc = cls.__new__(cls)
    CaseError.__init__(exc, problems)
    return exc


def format_problem(key: str, value: object, message: str) -> str:
    if not str(key).isprintable():  # a key read from a file may hold a newline: one line each
        key = ascii(str(key))[1:-1]
    if value is _MISSING:
        return f"{key}: {message}"
    return f"{key} = {show_value(value)}: {message}"


#: the value of a problem that has none (``problems.MISSING``: a copy or a pickle keeps it)
_MISSING = _problems.MISSING


def show_value(value: object) -> str:
    """A value as a problem message echoes it: 150, 'text', True (floats with ``:g``)."""
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, str):
        return repr(value)
    return str(value)


def range_text(spec: FieldSpec) -> str:
    unit = f" {spec.unit}" if spec.unit and spec.unit != "-" else ""
    return f"must be between {spec.minimum:g} and {spec.maximum:g}{unit}"


def number_problem(key: str, spec: FieldSpec, value: object, maximum: float | None = None,
                   minimum: float | None = None) -> Problem | None:
    """The problem with one numeric value of ``key``, or None (``maximum``, ``minimum``: other
    than the spec's): TYPE for no number or a non-finite one, RANGE outside the range."""
    if spec.optional and value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return Problem(key, value, f"must be a number ({spec.unit})" if spec.unit else "must be a number", TYPE)
    if not math.isfinite(value):
        return Problem(key, value, "must be a finite number", TYPE)
    hi = spec.maximum if maximum is None else maximum
    lo = spec.minimum if minimum is None else minimum
    assert lo is not None and hi is not None  # a number field has a range
    if value < lo or value > hi:
        return Problem(key, value, range_text(replace(spec, minimum=lo, maximum=hi)), RANGE)
    return None


def uses_coupling_geometry(case: Case) -> bool:
    """Whether an enabled coupling case needs the coupling geometry: force_from = geometry, the
    both-ends model (whose lateral force needs the coupling angle, CG1), or the worst of the
    ends with a train force (without one, both ends give no force whatever the angle)."""
    enabled = [c for c in case.couplings if c.enabled]
    model = case.method.coupling_model
    return bool(enabled) and (model == _coupling.BOTH_ENDS
                              or (model == _coupling.WORST and any(c.train_force_kN != 0.0 for c in enabled))
                              or any(c.force_from == "geometry" for c in enabled))
