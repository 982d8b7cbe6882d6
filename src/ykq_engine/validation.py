"""The validation of a case (docs/files.md, "Limits"): every field in its range
(``case.FIELDS``), then the cross-field problems that need the derived values (the load
transfer, the twisted track's wheel loads, the limits with the flange angle in use, the coupling
forces at the case's radius), found once and handed on: ``check_and_derive`` gives the derived
values of a valid case or raises ``CaseError`` with every problem as a ``problems.Problem``
(key, value, message and its code)."""

from __future__ import annotations

import math
from dataclasses import fields, replace

from . import derived, twist as _twist
from .case import (
    _MISSING,
    FIELDS,
    MAX_COUPLING_CASES,
    MAX_LABEL_CHARS,
    MAX_NAME_CHARS,
    RADIUS_MAX_WITH_EXPLICIT_S_M,
    RADIUS_MIN_WITH_EXPLICIT_S_M,
    Case,
    CaseError,
    Contact,
    CouplingGeometryInputs,
    Limits,
    ProfileSetup,
    Propel,
    SpeedGrid,
    Track,
    Twist,
    Wagon,
    number_problem,
    uses_coupling_geometry,
)
from .coupling import geometry as _cg, loads as _coupling
from .coupling.loads import COUPLING_MODELS, FORCE_SOURCES, PRESETS
from .limits import limit_problems
from .problems import BEYOND_TABLE1, CHOICE, CROSS_FIELD, REQUIRED, SIZE, TYPE, Problem, text_problem
from .profiles import pair as profile_pair
from .profiles.contact_geometry import inclination_problem
from .profiles.delta_r import Profile
from .profiles.pair import is_pair
from .track import TABLE1_MAX_RADIUS_M, TABLE1_MIN_RADIUS_M
from .wind import DIRECTIONS

#: the advice in the message of a radius beyond Table 1 (code ``problems.BEYOND_TABLE1``; the GUI
#: words it as the user acts there)
TABLE1_ADVICE = "give track.overwidening_mm"

#: (section, name, key, spec) of every single field of wagon, track, contact (but the profile),
#: speed and limits, in file order
_SECTION_FIELDS = tuple((section, f.name, f"{section}.{f.name}", FIELDS[f"{section}.{f.name}"])
                        for section, cls in (("wagon", Wagon), ("track", Track), ("contact", Contact),
                                             ("speed", SpeedGrid), ("limits", Limits), ("twist", Twist),
                                             ("coupling_geometry", CouplingGeometryInputs),
                                             ("propel", Propel))
                        for f in fields(cls) if f.name not in ("profile", "buffer", "profile_setup"))
#: (name, key, spec) of the pair's set-up fields
_SETUP_FIELDS = tuple((f.name, f"{profile_pair.PREFIX}.{f.name}", FIELDS[f"{profile_pair.PREFIX}.{f.name}"])
                      for f in fields(ProfileSetup))
_PRESET_CHOICES = (*PRESETS, "custom")
_COUPLING_NUMBERS = tuple((name, FIELDS[f"coupling.{name}"])
                          for name in ("compression_mm", "force_kN", "bg_m", "tightening_mm", "train_force_kN"))


def validate(case: Case) -> list[Problem]:
    """Every problem of a case, as ``Problem`` (key, value, message, with its code); empty when
    the case is valid."""
    return _validate(case)[0]



def _radius_problem(p: Problem, limit: float | None, low: float | None) -> Problem:
    """The range problem of track.radius_m, with the advice where an over-widening given
    would allow the radius (BEYOND_TABLE1): from 50 m below Table 1, or above it."""
    value, spec = p.value, FIELDS["track.radius_m"]
    if p.code != TYPE and isinstance(value, (int, float)):
        if low is None and RADIUS_MIN_WITH_EXPLICIT_S_M <= value < TABLE1_MIN_RADIUS_M:
            return p.replace(code=BEYOND_TABLE1, message=p.message + (
                f" (Table 1 gives the over-widening from {TABLE1_MIN_RADIUS_M:g} m only; for a tighter "
                f"curve {TABLE1_ADVICE}, then from {RADIUS_MIN_WITH_EXPLICIT_S_M:g} m)"))
        if limit is None and math.isfinite(value) and spec.maximum is not None and value > spec.maximum:
            return p.replace(code=BEYOND_TABLE1, message=p.message + (
                f" (Table 1 gives the over-widening up to {TABLE1_MAX_RADIUS_M:g} m only; for a wider "
                f"curve {TABLE1_ADVICE}, then up to {RADIUS_MAX_WITH_EXPLICIT_S_M:g} m)"))
    return p


def _choice(key: str, value: object, choices: tuple[str, ...], shown: str | None = None) -> Problem | None:
    """CHOICE: ``value`` is not one of ``choices`` (``shown``: the message's list, default
    the choices joined)."""
    if value in choices:
        return None
    return Problem(key, value, "must be one of " + (", ".join(choices) if shown is None else shown), CHOICE)


def _validate(case: Case) -> tuple[list[Problem], derived.Derived | None]:
    """(problems, derived values): the cross-field checks need ``derive(case)``, which is done
    once here and handed on (None when a single field is invalid)."""
    out: list[Problem] = []
    found: Problem | None
    found = text_problem("name", case.name, MAX_NAME_CHARS)
    if found:
        out.append(found)
    for section, name, key, spec in _SECTION_FIELDS:
        value = getattr(getattr(case, section), name)
        if spec.kind is bool:
            if not isinstance(value, bool):
                out.append(Problem(key, value, "must be true or false", TYPE))
            continue
        if key == "track.wind_direction":
            found = _choice(key, value, DIRECTIONS)
            if found:
                out.append(found)
            continue
        limit = low = None
        if key == "track.radius_m" and isinstance(case.track.overwidening_mm, (int, float)):
            limit, low = RADIUS_MAX_WITH_EXPLICIT_S_M, RADIUS_MIN_WITH_EXPLICIT_S_M
        found = number_problem(key, spec, value, limit, low)
        if found:
            out.append(_radius_problem(found, limit, low) if key == "track.radius_m" else found)
    prof = case.contact.profile
    if is_pair(prof):
        out.extend(_setup_problems(case.contact.profile_setup))
    elif isinstance(prof, Profile):
        out.extend(prof.problems())
    else:
        out.append(Problem(profile_pair.PREFIX, type(prof).__name__, "must be a table of points or a wheel/rail pair",
                           TYPE))
    out.extend(_buffer_problems(case.coupling_geometry))
    m = case.method
    if m.variant not in ("paper", "consistent", "custom"):
        out.append(Problem("method.variant", m.variant, "must be 'paper', 'consistent' or 'custom'", CHOICE))
    for name, value in m.switches.items():
        if not isinstance(value, bool):
            out.append(Problem(f"method.{name}", value, "must be true or false", TYPE))
    found = _choice("method.coupling_model", m.coupling_model, COUPLING_MODELS,
                    ", ".join(repr(x) for x in COUPLING_MODELS))
    if found:
        out.append(found)
    if not isinstance(case.couplings, tuple) or not case.couplings:
        out.append(Problem("coupling", _MISSING, "needs at least one coupling case", REQUIRED))
    elif len(case.couplings) > MAX_COUPLING_CASES:
        out.append(Problem("coupling", len(case.couplings), f"at most {MAX_COUPLING_CASES} coupling cases", SIZE))
    else:
        for i, c in enumerate(case.couplings, 1):
            pre = f"coupling[{i}]"
            found = text_problem(f"{pre}.label", c.label, MAX_LABEL_CHARS)
            if found:
                out.append(found)
            if not isinstance(c.enabled, bool):
                out.append(Problem(f"{pre}.enabled", c.enabled, "must be true or false", TYPE))
            found = _choice(f"{pre}.preset", c.preset, _PRESET_CHOICES)
            if found:
                out.append(found)
            for name, spec in _COUPLING_NUMBERS:
                found = number_problem(f"{pre}.{name}", spec, getattr(c, name))
                if found:
                    out.append(found)
            if c.force_from not in FORCE_SOURCES:
                out.append(Problem(f"{pre}.force_from", c.force_from,
                                   "must be one of " + ", ".join(repr(x) for x in FORCE_SOURCES), CHOICE))
            elif c.force_from == "entered" and c.bg_m is None:
                out.append(Problem(f"{pre}.bg_m", _MISSING, "needs a value with force_from = 'entered' (the "
                                   "geometric lever needs force_from = 'geometry')", REQUIRED))
            found = _choice(f"{pre}.tightening", c.tightening, _cg.TIGHTENING_LEVELS,
                            ", ".join(repr(x) for x in _cg.TIGHTENING_LEVELS))
            if found:
                out.append(found)
    if not out:  # the pair's geometry, once its set-up and r0 are valid (cached)
        out.extend(profile_pair.problems(case))
    if out:
        return out, None
    # cross-field checks, only on a case whose single fields are valid
    w = case.wagon
    if 2 * w.axle_mass_t >= w.tare_t:
        out.append(Problem("wagon.axle_mass_t", w.axle_mass_t,
                           f"two wheelsets ({2 * w.axle_mass_t:g} t) must weigh less than the tare ({w.tare_t:g} t)",
                           CROSS_FIELD))
    out.extend(_coupling_problems(case))
    if out:
        return out, None
    d = derived.derive(case)
    out.extend(derived.problems(case, d))
    if not out and derived.LOADED in derived.load_states(case):  # the loaded wagon too
        out.extend(derived.problems(case, derived.derive(case, derived.LOADED)))
    if not out and case.twist.enabled:  # the twisted track's wheel loads, every load state
        out.extend(_twist.problems(case, d))
        if not out and derived.LOADED in derived.load_states(case):
            out.extend(_twist.problems(case, derived.derive(case, derived.LOADED)))
    out.extend(limit_problems(case.limits, d.flange_angle_deg))
    if not out:  # the coupling forces at the case's radius, found once (sweep, reports)
        loads = _coupling.loads(case)
        out.extend(_coupling_state_problems(case, loads))
        d = replace(d, coupling=loads)
    return out, d


def _buffer_problems(g: CouplingGeometryInputs) -> list[Problem]:
    """The buffer characteristic's own problems (its points against the buffer stroke)."""
    if not isinstance(g.buffer, _cg.BufferCharacteristic):
        return [Problem("coupling_geometry.buffer", g.buffer, "must be a buffer characteristic by points", TYPE)]
    stroke = g.buffer_stroke_mm
    ok = isinstance(stroke, (int, float)) and not isinstance(stroke, bool) and math.isfinite(stroke)
    return g.buffer.problems("coupling_geometry.buffer", stroke if ok else None)


def _coupling_problems(case: Case) -> list[Problem]:
    """Cross-field problems of the coupling geometry and the coupling cases' tightening (single
    fields valid): the geometry only where it is used (``uses_coupling_geometry``), so that a
    case with entered forces only loads as before whatever its [coupling_geometry] holds."""
    g = _coupling.geometry_of(case)
    out: list[Problem] = []
    for i, c in enumerate(case.couplings, 1):
        out.extend(p for p in _cg.coupling_case_problems(c.tightening, c.tightening_mm, g, c.train_force_kN,
                                                          prefix=f"coupling[{i}]")
                   if not p[0].endswith(".train_force_kN"))  # its range: FIELDS, checked above
    if uses_coupling_geometry(case):
        out.extend(_cg.problems(g, radius_m=case.track.radius_m))  # L > a, L_D < L/2, ..., (CG13)
    return out


def _coupling_state_problems(case: Case, loads: _coupling.CouplingLoads) -> list[Problem]:
    """Enabled geometry cases whose buffers would go solid at the case's radius (CG8)."""
    out: list[Problem] = []
    if loads.state is None:
        return out
    stroke = case.coupling_geometry.buffer.max_stroke_mm
    for i, c in enumerate(case.couplings):
        if c.enabled and c.force_from == "geometry" and bool(loads.state.blocked[i]):
            out.append(Problem(f"coupling[{i + 1}].tightening", c.tightening,
                               f"at R = {case.track.radius_m:g} m the inner buffers would be compressed by "
                               f"{float(loads.state.inner_compression_mm[i]):.1f} mm, beyond the end of the buffer "
                               f"characteristic ({stroke:g} mm, coupling_geometry.buffer): the buffers go solid, the "
                               "coupling geometry gives no force; tighten less or enter F_TLC (force_from = "
                               "'entered')", CROSS_FIELD))
    return out


def _setup_problems(setup: ProfileSetup) -> list[Problem]:
    """The set-up of a wheel/rail pair: the numbers in their ranges, the inclination one the
    contact geometry knows, the flange backs inside the gauge (profiles.contact_geometry.ContactSetup)."""
    out: list[Problem] = []
    for name, key, spec in _SETUP_FIELDS:
        value = getattr(setup, name)
        found = inclination_problem(key, value) if spec.kind is str else number_problem(key, spec, value)
        if found:
            out.append(found)
    if not out and setup.flange_back_mm >= setup.gauge_mm:
        out.append(Problem(f"{profile_pair.PREFIX}.flange_back_mm", setup.flange_back_mm,
                           f"must be less than the gauge contact.profile.gauge_mm = {setup.gauge_mm:g} mm",
                           CROSS_FIELD))
    return out


def check(case: Case) -> Case:
    """Return the case if valid, else raise CaseError with every problem."""
    check_and_derive(case)
    return case


def check_and_derive(case: Case) -> derived.Derived:
    """The derived values of a valid case, from its one validation; CaseError with every
    problem otherwise."""
    problems, d = _validate(case)
    if problems or d is None:
        raise CaseError(problems)
    return d
