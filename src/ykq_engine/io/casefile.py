"""Case files in TOML: one file holds a whole case. Save and load round-trip exactly.

Layout (``examples/paper_ks_r150.toml``)::

    name = "..."
    [wagon]    tare_t, axle_mass_t, wheel_load_t, pitch_m, wheel_radius_m, lateral_surface_m2,
               cg_height_m, wind_height_m, flexibility
    [track]    radius_m, half_gauge_m, cant_deficiency_mm, [cant_mm], [overwidening_mm],
               base_clearance_mm, wind_pressure_daN_m2, [wind_direction]
    [contact]  rail_head_radius_m, shear_modulus_tf_cm2, poisson_ratio, friction_c0..c2
    [contact.profile]  name (= "S78" for the bundled table) [, lateral_mm, delta_r_mm]
                       or a wheel/rail pair: wheel, rail (a bundled name or a file, relative
                       to the case file's folder), rail_inclination, gauge_mm, flange_back_mm,
                       measuring_plane_mm, gauge_height_mm
    [speed]    first_kmh, step_kmh, include_vmax
    [method]   variant, a1_... a6_..., [coupling_model]
    [limits]   flange_angle_deg, flange_friction, yq_limit, prudhomme_alpha   (assessment)
    [coupling_geometry]  length_over_buffers_m, buffer_spacing_mm, buffer_head_radius_mm,
               buffer_head_width_mm, buffer_stroke_mm, half_coupling_length_mm,
               screw_tightening_range_mm, draw_gear_preload_kN, draw_gear_stiffness_kN_per_mm
    [coupling_geometry.buffer]  name (the bundled characteristic: its name only) [, stroke_mm, force_kN]
    [study]    key, start, stop, count   (the study the Study window runs; not an input)
    [twist]    enabled, [twist_per_mille], stiffness_kN_per_mille, [measured_unloading],
               unloading_limit, [yq_limit]   (the twisted-track load case; absent: off, and written
               only where it is not the default, so a file without the twist reads as before)
    [[coupling]] label, enabled, preset, compression_mm, force_kN, [bg_m], [force_from],
               [tightening], [tightening_mm], [train_force_kN]   (one per case)

A missing key takes the paper's value; cant_mm and overwidening_mm absent mean "from eq. (1)
and Table 1"; wind_direction absent means "worst" (files written before the key existed load
with it; give "with_F_cn" to reproduce their earlier results in the consistent variant); a
missing [limits] section takes the documented limits. The coupling keys absent (every file of
version 0.1 written before they existed) give the results as before: force_from "entered", coupling_model
"one_end", the tightening level of the case's preset, train force 0, [coupling_geometry] the
defaults (unused by entered forces); bg_m absent means 0 with entered forces (as before) and the
geometric lever with force_from = "geometry"; no [[coupling]] at all gives the paper's four
cases with their entered forces (as before; ``Case()`` computes the B36 presets instead). A
missing [study] is a radius study 100-350 m in 51 values; its key must be a numeric input of
the case (``studies.study.settings_problems``), its range is checked when the study runs.
``format_version`` (top level) is the file format: ``save_case`` writes ``FORMAT_VERSION``; a
file without it is version 1 (ykq 0.1, read as described above); a file of a later version
than this program reads is refused with a message saying so (its keys may mean something else).
Unknown keys, wrong types, NaN and values out of range are errors, all reported at once
(``CaseError``). A wheel/rail pair's files are read
when the case is (a bad file is a problem of contact.profile.wheel / .rail naming the file, the
line and the fault); ``save_case`` writes their paths relative to the new file's folder. A file
that gives a pair and limits.flange_angle_deg but not limits.flange_angle_from_profile takes the
angle it gives.
"""

from __future__ import annotations

import math
import os
from dataclasses import fields, replace
from pathlib import Path
from typing import TYPE_CHECKING, Any, Protocol, TypeAlias, TypeVar

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib  # type: ignore[no-redef]
import tomli_w

from ..case import (
    _MISSING,
    FIELDS,
    Case,
    CaseError,
    Contact,
    CouplingCase,
    CouplingGeometryInputs,
    Limits,
    Method,
    ProfileSetup,
    Propel,
    SpeedGrid,
    StudySettings,
    Track,
    Twist,
    Wagon,
    default_couplings,
    unknown_key_text,
)
from ..coupling.geometry import BufferCharacteristic, default_buffer_characteristic
from ..coupling.loads import LEGACY_MODELS, PRESETS
from ..problems import CROSS_FIELD, FILE, FORMAT, POINTS, RANGE, REQUIRED, TYPE, UNKNOWN_KEY, Problem
from ..profiles import pair as profile_pair
from ..profiles.delta_r import BUILTIN_NAME, Profile, s78
from ..profiles.pair import RAIL_KEY, WHEEL_KEY, WheelRailPair, is_pair, load_ref, spec_for
from ..studies.study import default_range, settings_problems
from ..validation import validate
from .atomic import ReadError, StrPath, read_regular, shown_path, write_atomic
from .safe_text import line_problem, shorten

if TYPE_CHECKING:
    from _typeshed import DataclassInstance

#: the problems of a case, (key, value, message) each with its code, as CaseError holds them
_Problems: TypeAlias = list[Problem]

#: the case-file format this program writes and reads at most (1: ykq 0.1, no format_version;
#: 2: coupling ends, payload, rail inclination "auto")
FORMAT_VERSION = 2

_SECTIONS = {"wagon": Wagon, "track": Track, "contact": Contact, "speed": SpeedGrid, "method": Method,
             "limits": Limits, "coupling_geometry": CouplingGeometryInputs, "twist": Twist, "propel": Propel}
#: the sub-table of a section that holds points (a wheel profile, a buffer characteristic)
_POINTS_TABLE = {Contact: "profile", CouplingGeometryInputs: "buffer"}


_TABLE_KEYS = ("name", "lateral_mm", "delta_r_mm")
_PAIR_KEYS = ("wheel", "rail")
_SETUP_NAMES = tuple(f.name for f in fields(ProfileSetup))


def _profile_dict(contact: Contact, base_dir: StrPath | None) -> dict[str, Any]:
    """[contact.profile]: the points (only the name for S78) or the pair's profiles (paths
    relative to ``base_dir`` when given); the set-up with a pair, else where it differs from the
    defaults (so that a case round-trips exactly)."""
    v, setup = contact.profile, contact.profile_setup
    prof: dict[str, Any]
    if isinstance(v, WheelRailPair):
        prof = {"wheel": spec_for(v.wheel, base_dir), "rail": spec_for(v.rail, base_dir)}
    else:
        prof = {"name": v.name}
        if not v.is_builtin:
            prof["lateral_mm"] = [float(x) for x in v.lateral_mm]
            prof["delta_r_mm"] = [float(x) for x in v.delta_r_mm]
    default = ProfileSetup()
    for name in _SETUP_NAMES:
        if is_pair(v) or getattr(setup, name) != getattr(default, name):
            prof[name] = getattr(setup, name)
    return prof


def case_to_dict(case: Case, base_dir: StrPath | None = None) -> dict[str, Any]:
    """The case as TOML data; ``base_dir``: the folder of the file it goes to (a wheel/rail
    pair's file paths are written relative to it; default: as the case names them)."""
    out: dict[str, Any] = {"format_version": FORMAT_VERSION, "name": case.name}
    for section in ("wagon", "track", "contact", "speed", "method", "limits", "coupling_geometry", "twist"):
        obj = getattr(case, section)
        if section == "twist" and obj == Twist():
            continue  # [twist] only where it is not the default (off): such a file reads as before it existed
        sec: dict[str, Any] = {}
        for f in fields(obj):
            v = getattr(obj, f.name)
            if f.name == "profile":
                sec["profile"] = _profile_dict(obj, base_dir)
            elif f.name == "buffer":
                buf: dict[str, Any] = {"name": v.name}
                if v != default_buffer_characteristic():
                    buf["stroke_mm"] = [float(x) for x in v.stroke_mm]
                    buf["force_kN"] = [float(x) for x in v.force_kN]
                sec["buffer"] = buf
            elif f.name == "profile_setup":
                continue  # in [contact.profile]
            elif v is not None:
                sec[f.name] = v
        out[section] = sec
    out["study"] = {f.name: getattr(case.study, f.name) for f in fields(case.study)}
    if case.propel != Propel():  # [propel] only where it differs (a file without it reads as before)
        out["propel"] = {f.name: getattr(case.propel, f.name) for f in fields(case.propel)}
    # bg_m None (the geometric lever) is written as no bg_m
    out["coupling"] = [{f.name: getattr(c, f.name) for f in fields(c) if getattr(c, f.name) is not None}
                       for c in case.couplings]
    return out


def dumps_case(case: Case, base_dir: StrPath | None = None) -> str:
    return tomli_w.dumps(case_to_dict(case, base_dir))


def save_case(case: Case, path: StrPath) -> Path:
    """Validate and write the case as TOML, atomically; a wheel/rail pair's files are named
    relative to the file's folder."""
    problems = text_problems(case) + validate(case) + settings_problems(case)  # a file it writes must load again
    if problems:
        raise CaseError(problems)
    base = Path(os.path.abspath(path)).parent
    return write_atomic(path, dumps_case(case, base).encode("utf-8"))


def _typed(key: str, value: object, kind: type, problems: _Problems) -> object:
    """Convert a TOML value to the field's type, or record a problem and return _MISSING."""
    if kind is bool:
        if isinstance(value, bool):
            return value
        problems.append(Problem(key, value, "must be true or false", TYPE))
    elif kind is str:
        if isinstance(value, str):
            return value
        problems.append(Problem(key, value, "must be a text", TYPE))
    else:
        number = _as_float(value)
        if number is None:
            problems.append(Problem(key, value, "must be a number", TYPE))
        elif not math.isfinite(number):
            problems.append(Problem(key, _short(value), "must be a finite number", TYPE))
        else:
            return number
    return _MISSING


def _as_float(value: object) -> float | None:
    """A TOML number as a float (an integer too large for a float becomes inf); None if the
    value is not a number."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    try:
        return float(value)
    except OverflowError:
        return math.inf if value > 0 else -math.inf


class _Shortened:
    """Shown in a message in place of a value too long for one line (a 400-digit integer)."""

    def __init__(self, text: str):
        self.text = text

    def __str__(self) -> str:
        return self.text


def _short(value: object) -> object:
    text = str(value)
    return value if len(text) <= 24 else _Shortened(f"{text[:12]}...({len(text)} digits)")


def _section(name: str, cls: type[DataclassInstance], data: object, problems: _Problems, prefix: str | None = None,
             base_dir: StrPath | None = None) -> dict[str, Any]:
    prefix = prefix or name
    if not isinstance(data, dict):
        problems.append(Problem(prefix, data, "must be a table", TYPE))
        return {}
    known = {f.name for f in fields(cls)} - {"profile_setup"}
    points = _POINTS_TABLE.get(cls)
    values: dict[str, Any] = {}
    for k, v in data.items():
        key = f"{prefix}.{k}"
        if k not in known:
            problems.append(Problem(key, _MISSING, unknown_key_text(key, [f"{prefix}.{n}" for n in known]),
                                    UNKNOWN_KEY))
            continue
        if k == points:
            if k == "profile":
                prof, setup = _profile(v, problems, base_dir)
                if prof is not None:
                    values[k] = prof
                values["profile_setup"] = setup
            else:
                parsed = _buffer(v, problems)
                if parsed is not None:
                    values[k] = parsed
            continue
        spec = FIELDS[f"{name}.{k}"]
        t = _typed(key, v, spec.kind, problems)
        if t is not _MISSING:
            values[k] = t
    return values


def _profile(data: object, problems: _Problems,
             base_dir: StrPath | None = None) -> tuple[Profile | WheelRailPair | None, ProfileSetup]:
    """[contact.profile]: (the profile, its set-up); the profile None after a problem."""
    key = "contact.profile"
    if not isinstance(data, dict):
        problems.append(Problem(key, data, "must be a table with name [, lateral_mm, delta_r_mm], or wheel and rail",
                                TYPE))
        return None, ProfileSetup()
    known = (*_TABLE_KEYS, *_PAIR_KEYS, *_SETUP_NAMES)
    for k in data:
        if k not in known:
            known_keys = [f"{key}.{n}" for n in known]
            problems.append(Problem(f"{key}.{k}", _MISSING, unknown_key_text(f"{key}.{k}", known_keys), UNKNOWN_KEY))
    given: dict[str, Any] = {}
    for name in _SETUP_NAMES:
        if name in data:
            t = _typed(f"{key}.{name}", data[name], FIELDS[f"{key}.{name}"].kind, problems)
            if t is not _MISSING:
                given[name] = t
    setup = replace(ProfileSetup(), **given)
    if any(k in data for k in _PAIR_KEYS):
        return _pair(data, problems, base_dir), setup
    return _table(data, problems), setup


def _pair(data: dict[str, Any], problems: _Problems, base_dir: StrPath | None) -> WheelRailPair | None:
    key = "contact.profile"
    mixed = [k for k in _TABLE_KEYS if k in data]
    if mixed:
        problems.append(Problem(f"{key}.{mixed[0]}", _MISSING, "belongs to a table of points; a wheel/rail pair "
                                "(wheel, rail) takes no name, lateral_mm or delta_r_mm", CROSS_FIELD))
    refs = {}
    for kind, k in (("wheel", WHEEL_KEY), ("rail", RAIL_KEY)):
        spec = data.get(kind)
        if spec is None:
            problems.append(Problem(k, _MISSING, f"a wheel/rail pair needs both wheel and rail: give the {kind} "
                                    f"('{profile_pair.BUNDLED_BY_KIND[kind][0]}' or a file)", REQUIRED))
            continue
        if not isinstance(spec, str):
            problems.append(Problem(k, _short(spec), "must be a text: a bundled profile's name or a file name", TYPE))
            continue
        try:
            refs[kind] = load_ref(spec, kind, base_dir)
        except (ValueError, OSError) as exc:  # ProfileFileError names the file and the line
            problems.append(Problem(k, spec, str(exc), FILE))
    if mixed or len(refs) < 2:
        return None
    return WheelRailPair(refs["wheel"], refs["rail"])


def _table(data: dict[str, Any], problems: _Problems) -> Profile | None:
    key = "contact.profile"
    name = data.get("name", BUILTIN_NAME)
    if not isinstance(name, str):
        problems.append(Problem(f"{key}.name", name, "must be a text", TYPE))
        return None
    pts = _named_points(data, key, name, ("lateral_mm", "delta_r_mm"), s78(), problems)
    return Profile(name, *pts) if isinstance(pts, tuple) else pts


_BUFFER_KEYS = ("name", "stroke_mm", "force_kN")


def _buffer(data: object, problems: _Problems) -> BufferCharacteristic | None:
    """[coupling_geometry.buffer]: the bundled characteristic by its name, or points."""
    key = "coupling_geometry.buffer"
    if not isinstance(data, dict):
        problems.append(Problem(key, data, "must be a table with name [, stroke_mm, force_kN]", TYPE))
        return None
    for k in data:
        if k not in _BUFFER_KEYS:
            problems.append(Problem(f"{key}.{k}", _MISSING,
                                    unknown_key_text(f"{key}.{k}", [f"{key}.{n}" for n in _BUFFER_KEYS]), UNKNOWN_KEY))
    builtin = default_buffer_characteristic()
    name = data.get("name", builtin.name)
    if not isinstance(name, str):
        problems.append(Problem(f"{key}.name", name, "must be a text", TYPE))
        return None
    pts = _named_points(data, key, name, ("stroke_mm", "force_kN"), builtin, problems)
    return BufferCharacteristic(name, *pts) if isinstance(pts, tuple) else pts


class _Named(Protocol):
    """A bundled table (a profile, a buffer characteristic): it has a name."""

    @property
    def name(self) -> str: ...


_Table = TypeVar("_Table", bound=_Named)


def _named_points(data: dict[str, Any], key: str, name: str, columns: tuple[str, str], builtin: _Table,
                  problems: _Problems) -> _Table | tuple[tuple[float, ...], tuple[float, ...]] | None:
    """A table given by points: the two lists ``columns`` of ``data`` as tuples of floats; with
    neither list, ``builtin`` if ``name`` is its name; None (and a problem) otherwise."""
    has = tuple(c in data for c in columns)
    if not any(has):
        if name != builtin.name:
            problems.append(Problem(f"{key}.name", name, f"only the bundled '{builtin.name}' may be given "
                                    f"without points; add {columns[0]} and {columns[1]}", REQUIRED))
            return None
        return builtin
    if not all(has):
        problems.append(Problem(key, _MISSING, f"needs both {columns[0]} and {columns[1]}", POINTS))
        return None
    pts: list[tuple[float, ...]] = []
    for k in columns:
        v = data[k]
        numbers = [_as_float(x) for x in v] if isinstance(v, list) else None
        if numbers is None or any(x is None for x in numbers):
            problems.append(Problem(f"{key}.{k}", _short(v), "must be a list of numbers", TYPE))
            return None
        pts.append(tuple(x for x in numbers if x is not None))
    return pts[0], pts[1]


def _coupling_defaults(values: dict[str, Any]) -> dict[str, Any]:
    """The coupling keys a [[coupling]] table leaves out (files written before they existed): the
    tightening level of its preset, and bg_m 0 with entered forces (the old default) or the
    geometric lever (None) with force_from = geometry."""
    out = dict(values)
    key = out.get("preset")
    preset = PRESETS.get(key) if isinstance(key, str) else None
    if "tightening" not in out and preset is not None:
        out["tightening"] = preset.tightening
    if "bg_m" not in out:
        out["bg_m"] = None if out.get("force_from") == "geometry" else 0.0
    return out


def case_from_dict(data: dict[str, Any], base_dir: StrPath | None = None) -> Case:
    """Build and validate a case from a TOML-like dict; CaseError lists every problem.
    ``base_dir``: the folder relative profile file paths are taken from (the case file's;
    default: the working folder)."""
    problems: _Problems = []
    if not isinstance(data, dict):
        raise CaseError([Problem("case", _MISSING, "must be a TOML table", TYPE)])
    known = {"format_version", "name", "coupling", "study", *_SECTIONS}
    for k in data:
        if k not in known:
            problems.append(Problem(k, _MISSING, unknown_key_text(k, sorted(known)), UNKNOWN_KEY))
    version = data.get("format_version", 1)
    if isinstance(version, bool) or not isinstance(version, int) or version < 1:
        problems.append(Problem("format_version", version, f"must be a whole number 1 to {FORMAT_VERSION}",
                                TYPE if isinstance(version, bool) or not isinstance(version, int) else RANGE))
    elif version > FORMAT_VERSION:
        raise CaseError([Problem("format_version", version,
                                 f"this file is of format version {version}, written by a later ykq; this one reads "
                                 f"versions 1 to {FORMAT_VERSION}: open it with the later version", FILE)])
    name = data.get("name", Case().name)
    if not isinstance(name, str):
        problems.append(Problem("name", name, "must be a text", TYPE))
        name = Case().name
    parts: dict[str, Any] = {}
    for section, cls in _SECTIONS.items():
        values = _section(section, cls, data.get(section, {}), problems, base_dir=base_dir)
        if section == "method":
            parts[section] = _method(values, problems)
        else:
            parts[section] = replace(cls(), **values)
    _angle_given_with_a_pair(data, parts)
    couplings: list[CouplingCase] = []
    raw = data.get("coupling")
    if raw is None:
        couplings = list(default_couplings("entered"))  # the paper's four cases, as in the first case files
    elif not isinstance(raw, list):
        problems.append(Problem("coupling", raw, "must be an array of tables [[coupling]]", TYPE))
    else:
        for i, item in enumerate(raw, 1):
            values = _section("coupling", CouplingCase, item, problems, prefix=f"coupling[{i}]")
            if "label" not in values:
                if isinstance(item, dict) and "label" not in item:
                    problems.append(Problem(f"coupling[{i}].label", _MISSING, "is required", REQUIRED))
                values["label"] = "?"
            couplings.append(CouplingCase(**_coupling_defaults(values)))
    study_given = _study(data.get("study", {}), problems)
    case = Case(name=name, couplings=tuple(couplings), study=study_given, **parts)
    problems += text_problems(case)
    if problems:  # also report the range problems of the fields that did parse
        seen = {p[0] for p in problems}
        problems += [p for p in validate(case) + settings_problems(case) if p[0] not in seen]
        raise CaseError(problems)
    case = _study_ends(case, data.get("study"))
    problems = validate(case) + settings_problems(case)
    if problems:
        raise CaseError(problems)
    return case


def _study_ends(case: Case, given: object) -> Case:
    """A [study] that names its key but not both ends takes the key's default range for the ends
    it leaves out (``studies.study.default_range``), not the radius's."""
    if not isinstance(given, dict) or "key" not in given or ("start" in given and "stop" in given) \
            or settings_problems(case):
        return case
    lo, hi = default_range(case, case.study.key)
    st = case.study
    return replace(case, study=replace(st, start=st.start if "start" in given else lo,
                                       stop=st.stop if "stop" in given else hi))


def _study(data: object, problems: _Problems) -> StudySettings:
    """[study] (the study the case keeps; ``studies.study.settings_problems`` checks the key against
    the case once it is built): key a text, start and stop numbers, count a whole number."""
    if not isinstance(data, dict):
        problems.append(Problem("study", data, "must be a table", TYPE))
        return StudySettings()
    values: dict[str, Any] = {}
    names = [f.name for f in fields(StudySettings)]
    for k, v in data.items():
        key = f"study.{k}"
        if k not in names:
            problems.append(Problem(key, _MISSING, unknown_key_text(key, [f"study.{n}" for n in names]), UNKNOWN_KEY))
        elif k == "key":
            t = _typed(key, v, str, problems)
            if t is not _MISSING:
                values[k] = t
        elif k == "count":
            if isinstance(v, bool) or not isinstance(v, int):
                problems.append(Problem(key, _short(v), "must be a whole number (the number of values)", TYPE))
            else:
                values[k] = v
        else:
            t = _typed(key, v, float, problems)
            if t is not _MISSING:
                values[k] = t
    return StudySettings(**values)


def _angle_given_with_a_pair(data: dict[str, Any], parts: dict[str, Any]) -> None:
    """A file that gives a wheel/rail pair and limits.flange_angle_deg, but not
    limits.flange_angle_from_profile, means the angle it gives (as Case.set does)."""
    given = data.get("limits")
    if (isinstance(given, dict) and "flange_angle_deg" in given and "flange_angle_from_profile" not in given
            and is_pair(parts["contact"].profile)):
        parts["limits"] = replace(parts["limits"], flange_angle_from_profile=False)


def _method(values: dict[str, Any], problems: _Problems) -> Method:
    variant = values.pop("variant", None)
    model = values.pop("coupling_model", Method().coupling_model)  # not a switch of the variant
    # "one_end" (version 0.1): the worst of the ends
    model = LEGACY_MODELS.get(model, model) if isinstance(model, str) else model
    if variant is None:
        variant = "custom" if values else Method().variant
    if variant in ("paper", "consistent"):
        base = replace(Method.for_variant(variant), coupling_model=model)
        for k, v in values.items():
            if getattr(base, k) != v:
                problems.append(Problem(f"method.{k}", v, f"contradicts method.variant = '{variant}' "
                                        f"(which sets it {str(getattr(base, k)).lower()}); "
                                        "use variant = 'custom' to mix switches", CROSS_FIELD))
        return base
    return replace(Method(), variant=variant, coupling_model=model, **values)


#: a case file larger than this is not a case file (the largest real one, a 2 000-point
#: profile, is about 60 kB)
MAX_CASE_FILE_BYTES = 5_000_000
_TOO_DEEP = "nests tables or arrays too deeply to be a case file"


def _parse(text: str, source: str) -> dict[str, Any]:
    """The TOML data of a case text (a leading UTF-8 byte-order mark accepted); CaseError for
    text that is not TOML, nests too deeply or holds no key at all."""
    if text.startswith("\ufeff"):
        text = text[1:]
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError([Problem(source, _MISSING, f"is not valid TOML: {exc}", FILE)]) from exc
    except RecursionError as exc:
        raise CaseError([Problem(source, _MISSING, _TOO_DEEP, FILE)]) from exc
    if not data:
        raise CaseError([Problem(source, _MISSING, "holds no case (the file is empty or has only comments); "
                                 "start from File > New or examples/paper_ks_r150.toml", FILE)])
    return data


def _from_data(data: dict[str, Any], source: str, base_dir: StrPath | None = None) -> Case:
    try:
        return case_from_dict(data, base_dir)
    except RecursionError as exc:
        raise CaseError([Problem(source, _MISSING, _TOO_DEEP, FILE)]) from exc


def loads_case(text: str, source: str = "<text>", base_dir: StrPath | None = None) -> Case:
    """Parse and validate case text. A text with no key at all (empty, blank or comments only)
    is refused: it is almost always a mistake. ``base_dir``: where relative profile file paths
    start (default: the working folder)."""
    return _from_data(_parse(text, source), source, base_dir)


#: inputs added with the assessment, absent from every file written before it: their
#: defaults (wind "worst", the documented limits) are not listed as "taken" (the lead decides;
#: ``ykq-engine check`` prints both)
_NOT_ANNOUNCED = {"track.wind_direction", "limits", "coupling_geometry", "method.coupling_model", "wagon.payload_t",
                  "twist", "propel"}


def defaulted_keys(data: dict[str, Any]) -> list[str]:
    """The inputs a case file leaves out, which take the paper's values: a whole section as
    "wagon" (every key of it), else single keys; optional keys (cant, over-widening: derived
    when absent) are not listed. ``method`` counts as given when its variant is."""
    out: list[str] = []
    for section, cls in _SECTIONS.items():
        if section in _NOT_ANNOUNCED:
            continue
        given = data.get(section)
        if not isinstance(given, dict) or not given:
            out.append(section)
            continue
        if section == "method" and "variant" in given:
            continue
        if section == "contact":
            out.extend(_defaulted_setup(given.get("profile")))
        for f in fields(cls):
            key = f"{section}.{f.name}"
            if f.name == "profile_setup":
                continue  # in [contact.profile]: named by _defaulted_setup
            if f.name in given or (key in FIELDS and FIELDS[key].optional) or key in _NOT_ANNOUNCED:
                continue
            if section == "method" and f.name != "variant":
                continue  # the switches follow the variant
            out.append(key)
    if "coupling" not in data:
        out.append("coupling")
    return out


def _defaulted_setup(profile: object) -> list[str]:
    """The set-up keys a wheel/rail pair's [contact.profile] leaves out (a table of points has no
    use for them)."""
    if not isinstance(profile, dict) or not any(k in profile for k in _PAIR_KEYS):
        return []
    return [f"contact.profile.{n}" for n in _SETUP_NAMES if n not in profile]


def read_case(path: StrPath | None) -> tuple[Case, list[str]]:
    """``load_case`` and the inputs the file left out (``defaulted_keys``). Relative profile
    file paths are taken from the file's folder."""
    if path is None or not str(path).strip():
        raise CaseError([Problem("case file", _MISSING, "no file name given (empty path)", FILE)])
    p = Path(path)
    data = _parse(_read_text(p), str(p))
    return _from_data(data, str(p), Path(os.path.abspath(p)).parent), defaulted_keys(data)


def load_case(path: StrPath | None) -> Case:
    """Read and validate a case file; CaseError (a ValueError) names every bad field."""
    return read_case(path)[0]


def _read_text(p: Path) -> str:
    """The text of the case file ``p``: a regular file only (a folder, a named pipe, a device or
    a socket is refused at once, never read), at most ``MAX_CASE_FILE_BYTES`` (checked before
    it is read), UTF-8; CaseError naming the file and the reason."""
    try:
        raw = read_regular(p, MAX_CASE_FILE_BYTES)
    except ReadError as exc:
        reason = str(exc)
        if reason.startswith("is a folder"):
            reason = "is a folder, not a case file"
        elif reason.startswith("is larger than"):
            reason += ": not a case file"
        raise CaseError([Problem(shown_path(p), _MISSING, reason, FILE)]) from exc
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise CaseError([Problem(shown_path(p), _MISSING, f"is not UTF-8 text (byte {exc.start + 1} is "
                                 f"0x{raw[exc.start]:02x}): not a case file", FILE)]) from exc


def text_problems(case: Case) -> list[Problem]:
    """The case name and the coupling case labels must be single lines without control
    characters (``io.safe_text.line_problem``): a line break in a name would forge a line of the
    command line's output, an ESC drive the terminal. Checked when a case file is read and
    before one is written."""
    out: list[Problem] = []
    named = [("name", case.name)] + [(f"coupling[{i}].label", c.label) for i, c in enumerate(case.couplings, 1)]
    for key, text in named:
        problem = line_problem(text) if isinstance(text, str) else None
        if problem:
            out.append(Problem(key, _Shortened(shorten(repr(text))), problem, FORMAT))
    return out
