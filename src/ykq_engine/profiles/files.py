"""Wheel and rail profile files: readers for MiniProf (.whl/.ban), SIMPACK (.prw/.prr), plain CSV
and ykq's analytic profile definitions (.toml, the bundled standard profiles S1002 and 60E1).
Every reader returns a :class:`ProfilePoints` in one coordinate convention
(docs/contact-geometry.md, "Profiles and their files").

ykq profile convention -- one wheel or one rail, in its own cross-section:

* ``y_mm`` lateral, positive towards the **field side** (away from the track centre);
* ``z_mm`` vertical, positive **upwards**;
* wheel: ``y = 0`` at the **flange back** (inner face of the rim), so the flange is at small y and
  the measuring plane at y = 70 mm (S1002); z keeps the file's origin (``profiles.contact_geometry`` puts z = 0
  on the measuring circle);
* rail: y and z keep the file's origin (``profiles.contact_geometry`` inclines the rail and puts y = 0 at the
  gauge point, z = 0 at the top of rail).

What each format stores and how it is converted:

=====================  ==============================  ===============  =====================
format                 y in the file                   z in the file    conversion
=====================  ==============================  ===============  =====================
MiniProf wheel .whl    X from the flange back,         Y, up or down    y = X; z = +Y or -Y,
                       + towards the field side        (files differ)   the flange tip found
                                                                        as the lowest point
MiniProf rail .ban     X + towards the gauge side      Y, up or down    y = -X; z = +Y or -Y,
                                                                        the rail top found as
                                                                        the highest point
SIMPACK .prw / .prr    after the file's own spline     + downwards      y = y (+70 mm for a
                       operations (shift, rotate,                       wheel: origin at the
                       mirror, unit): + towards the                     measuring circle,
                       field side                                       flange back at -70);
                                                                        z = -z
CSV                    ykq convention                  + up             none (``mirror_y``,
                                                                        ``z_up`` to convert)
TOML definition        declared in the file            declared         as declared
=====================  ==============================  ===============  =====================

A bad file raises :class:`~ykq_engine.profiles.checks.ProfileFileError` (a ``ValueError``) whose
message names the file, the line (when there is one) and what is wrong. What is read is bounded
(docs/files.md, "Wheel and rail profile files"; the limits and the checks are
``profiles.checks``'): regular files only, refused by kind before they are opened
(``regular_file``), at most MAX_FILE_BYTES, MAX_LINES and MAX_POINTS; every point finite and
within MAX_COORDINATE_MM of the origin, the points in order along the profile
(``check_points``); a SIMPACK file complete and its switches at values the reader knows. The
geometry of a TOML definition (its coordinates and segments) is ``profiles.definition``'s.
"""

from __future__ import annotations

import functools
import itertools
import math
import os
import re
from collections.abc import Iterable
from dataclasses import dataclass, replace
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from ..arrays import FloatArray
from .checks import (
    MAX_POINTS,
    ProfileFileError,
    check_points,
    is_number,
    number,
    quote,
    read_bytes,
    read_lines,
    regular_file,
)
from .definition import DefinitionFault, sample_definition

try:
    import tomllib
except ModuleNotFoundError:  # pragma: no cover - Python < 3.11
    import tomli as tomllib  # type: ignore[no-redef]

WHEEL = "wheel"
RAIL = "rail"
KINDS = (WHEEL, RAIL)

#: file extension -> (format, kind it holds; None: the caller says)
EXTENSIONS = {
    ".whl": ("miniprof", WHEEL), ".ban": ("miniprof", RAIL),
    ".prw": ("simpack", WHEEL), ".prr": ("simpack", RAIL),
    ".csv": ("csv", None), ".txt": ("csv", None),
    ".toml": ("definition", None),
}

#: Bundled standard profiles: name -> definition file in ``ykq_engine/data/profiles``.
BUNDLED = {"S1002": "S1002.toml", "60E1": "60E1.toml"}
BUNDLED_ALIASES = {"UIC60": "60E1", "UIC 60": "60E1"}

#: SIMPACK wheel files put the origin on the measuring circle; the flange back is taken at
#: y = -70 mm (S1002, the Manchester Contact Benchmark) unless the caller says otherwise.
SIMPACK_FLANGE_BACK_MM = 70.0

MIN_POINTS = 10


@dataclass(frozen=True)
class ProfilePoints:
    """A wheel or rail profile as points in the ykq profile convention (module docstring)."""

    name: str
    kind: str  # "wheel" or "rail"
    y_mm: tuple[float, ...]
    z_mm: tuple[float, ...]
    source: str = ""
    notes: tuple[str, ...] = ()
    header: tuple[tuple[str, str], ...] = ()
    #: a rail file's own statement that the profile is already inclined (its words, e.g.
    #: "comment = '... already canted ...'"); "" when it says nothing of the kind
    inclination_statement: str = ""

    @property
    def y(self) -> FloatArray:
        return np.asarray(self.y_mm, dtype=float)

    @property
    def z(self) -> FloatArray:
        return np.asarray(self.z_mm, dtype=float)

    def header_value(self, key: str, default: str | None = None) -> str | None:
        for k, v in self.header:
            if k.lower() == key.lower():
                return v
        return default

    def mirrored(self) -> ProfilePoints:
        """The same profile with y -> -y (points kept in increasing y)."""
        return replace(self, y_mm=tuple(-self.y[::-1]), z_mm=tuple(self.z[::-1]),
                       notes=self.notes + ("y mirrored",))


# --------------------------------------------------------------------------- dispatch

def read_profile(path: str | os.PathLike[str], kind: str | None = None, *, z_up: bool | None = None,
                 mirror_y: bool = False, flange_back_offset_mm: float = SIMPACK_FLANGE_BACK_MM
                 ) -> ProfilePoints:
    """Read a profile file, choosing the reader by the extension (``EXTENSIONS``).

    ``kind`` ("wheel"/"rail") is needed for CSV and checked against the extension otherwise.
    ``z_up`` forces the vertical direction of a MiniProf or CSV file (default: detected for
    MiniProf, up for CSV); ``mirror_y`` mirrors the lateral axis after the format's own
    conversion; ``flange_back_offset_mm`` is the distance of a SIMPACK wheel's flange back from
    its origin (the measuring circle)."""
    p = Path(path)
    regular_file(p, missing_ok=True)  # a folder, FIFO, device or socket: refused by name at once
    fmt, file_kind = EXTENSIONS.get(p.suffix.lower(), (None, None))
    if fmt is None:
        raise ProfileFileError(p, f"unknown profile file type '{p.suffix}': expected one of "
                               + ", ".join(sorted(EXTENSIONS)))
    try:
        return _read_profile(p, fmt, file_kind, kind, z_up, mirror_y, flange_back_offset_mm)
    except MemoryError:
        raise ProfileFileError(p, "not enough memory to read the profile") from None


def _read_profile(p: Path, fmt: str, file_kind: str | None, kind: str | None, z_up: bool | None,
                  mirror_y: bool, flange_back_offset_mm: float) -> ProfilePoints:
    if kind is not None:
        _check_kind(p, kind)
    if file_kind is not None and kind is not None and kind != file_kind:
        raise ProfileFileError(p, f"a {p.suffix} file holds a {file_kind} profile, not a {kind}")
    kind = kind or file_kind
    if fmt == "miniprof":
        assert kind is not None  # .whl and .ban name their kind
        return read_miniprof(p, kind, z_up=z_up, mirror_y=mirror_y)
    if fmt == "simpack":
        return read_simpack(p, kind, mirror_y=mirror_y, flange_back_offset_mm=flange_back_offset_mm)
    if fmt == "definition":
        prof = read_definition(p)
        if kind is not None and prof.kind != kind:
            raise ProfileFileError(p, f"defines a {prof.kind} profile, not a {kind}")
        return prof.mirrored() if mirror_y else prof
    if kind is None:
        raise ProfileFileError(p, "a CSV profile needs to be declared 'wheel' or 'rail'")
    return read_csv(p, kind, z_up=True if z_up is None else z_up, mirror_y=mirror_y)


def bundled_profile(name: str) -> ProfilePoints:
    """A bundled standard profile: "S1002" (wheel) or "60E1" (rail, also "UIC60")."""
    key = BUNDLED_ALIASES.get(name, name)
    if key not in BUNDLED:
        raise ValueError(f"unknown bundled profile '{name}': choose one of "
                         + ", ".join(list(BUNDLED) + list(BUNDLED_ALIASES)))
    return _bundled(key)


@functools.cache
def _bundled(key: str) -> ProfilePoints:
    """The bundled profile ``key`` of BUNDLED, parsed once per process (ProfilePoints is frozen:
    every reader shares it; the GUI's forms ask for the bundled pair on every refresh)."""
    res = resources.files("ykq_engine").joinpath(f"data/profiles/{BUNDLED[key]}")
    return _parse_definition(res.read_text("utf-8"), f"bundled:{BUNDLED[key]}")


def load_profile(spec: str, kind: str, base_dir: str | os.PathLike[str] | None = None, **options: Any) -> ProfilePoints:
    """A profile named in a case: a bundled name (``bundled_profile``) or a file path, relative to
    ``base_dir`` (the case file's folder) when not absolute."""
    _check_kind("<profile>", kind)
    key = BUNDLED_ALIASES.get(spec, spec)
    if key in BUNDLED:
        prof = bundled_profile(key)
        if prof.kind != kind:
            raise ValueError(f"bundled profile '{spec}' is a {prof.kind} profile, not a {kind}")
        return prof
    p = Path(spec)
    if not p.is_absolute() and base_dir is not None:
        p = Path(base_dir) / p
    return read_profile(p, kind, **options)


# --------------------------------------------------------------------------- MiniProf

def read_miniprof(path: str | os.PathLike[str], kind: str, *, z_up: bool | None = None, mirror_y: bool = False
                  ) -> ProfilePoints:
    """MiniProf wheel (.whl) or rail (.ban) file.

    ``Key=Value`` lines are the header; the points follow the first empty line, one per line,
    in the columns of ``ColumnDef`` (default ``X,Y``; X lateral, Y vertical), separated by
    blanks or commas. A double quote starts a comment: MiniProf marks points it leaves out
    with a leading ``"``. Text after a point's numbers (``12.345 -3.210 add point to extend
    gauge face``, as users annotate points they added) is kept as a note naming the line; a
    field that is not a number among the columns X and Y need is refused. The quoted values of
    the old ``MINIPROF`` wheel format's header with their names (``(Sd/Sh/qR)``) are kept in
    the header."""
    p = Path(path)
    _check_kind(p, kind)
    lines = read_lines(p)
    header: list[tuple[str, str]] = []
    data: list[tuple[int, str]] = []
    seen_blank = False
    previous = ""
    for lineno, raw in enumerate(lines, 1):
        text = raw.split('"', 1)[0].strip()
        stripped = raw.strip()
        if not stripped:
            seen_blank = True
            continue
        if stripped.startswith("(") and stripped.endswith(")") and "/" in stripped:
            # old wheel format: a quoted line of values followed by their names, "(Sd/Sh/qR)"
            header.append((stripped.strip("()"), previous.strip().strip('"').strip()))
        previous = stripped
        if not text:
            continue
        if "=" in text and not (seen_blank and _is_float(_first_field(text))):
            if data:
                raise ProfileFileError(p, f"a header line {quote(text)} among the profile points", lineno)
            key, value = text.split("=", 1)
            header.append((key.strip(), value.strip()))
            continue
        if seen_blank:
            data.append((lineno, text))
    if not data:
        raise ProfileFileError(p, "no profile points (MiniProf points follow the first empty line)")
    if len(data) > MAX_POINTS:
        raise ProfileFileError(p, f"has {len(data)} point lines; a profile may have at most {MAX_POINTS} points")
    columns = [c.strip().upper() for c in dict(header).get("ColumnDef", "X,Y").split(",")]
    if "X" not in columns or "Y" not in columns:
        raise ProfileFileError(p, f"ColumnDef={','.join(columns)} names no X and Y columns")
    ix, iy = columns.index("X"), columns.index("Y")
    need = max(ix, iy) + 1
    xs, ys = [], []
    texts: list[tuple[int, str]] = []  # (line, text after a point's numbers)
    for lineno, text in data:
        fields = list(itertools.islice(_FIELD.finditer(text), len(columns) + 1))  # what is needed
        vals: list[float] = []
        for f in fields[:len(columns)]:  # the columns' numbers, up to the first text
            if not _is_float(f.group()):
                break
            vals.append(number(p, lineno, f.group(), "a MiniProf point"))
        if len(vals) < need:
            if len(vals) < len(fields):
                number(p, lineno, fields[len(vals)].group(), "a MiniProf point")  # names the field
            raise ProfileFileError(p, f"{len(vals)} numbers where ColumnDef={','.join(columns)} "
                                   f"needs {need}", lineno)
        if len(vals) < len(fields):
            texts.append((lineno, text[fields[len(vals)].start():].strip()))
        xs.append(vals[ix])
        ys.append(vals[iy])
    x = np.asarray(xs)
    yv = np.asarray(ys)
    notes = _text_notes(texts)
    if kind == WHEEL:
        y = x  # X is measured from the flange back towards the field side
    else:
        y = -x  # MiniProf rails: X positive towards the gauge side
        notes.append("y = -X (MiniProf rail: X towards the gauge side)")
    check_points(p, y, yv, [lineno for lineno, _ in data], raw=(x, yv))
    if z_up is None:
        z_up = _detect_z_up(p, kind, y, yv)
        notes.append("Y read as upwards" if z_up else "Y read as downwards (z = -Y)")
    z = yv if z_up else -yv
    if mirror_y:
        y = -y
        notes.append("y mirrored on request")
    name = dict(header).get("Filename", "") or p.stem
    return _finish(p, kind, Path(name).stem or p.stem, y, z, notes, header)


# --------------------------------------------------------------------------- SIMPACK

_SIMPACK_REAL = ("approx.smooth", "point.dist.min", "shift.y", "shift.z", "rotate", "bound.y.min",
                 "bound.y.max", "bound.z.min", "bound.z.max", "units.len.f", "units.ang.f",
                 "split.dist", "meas_pos_e", "meas_pos_qr")
_SIMPACK_INT = ("version", "type", "mirror.y", "mirror.z", "inversion", "file.mtime")
#: the values the reader knows for SIMPACK's switches, by (section, key) -> meaning; any other
#: value is refused by name (the spline's own "type", the original data file's type, and
#: "file.mtime" do not change the points and take any integer)
_SIMPACK_FLAGS = {
    ("header", "version"): {1: "version 1 of the format"},
    ("header", "type"): {0: "rail profile", 1: "wheel profile"},
    ("spline", "mirror.y"): {0: "no mirroring", 1: "mirrored"},
    ("spline", "mirror.z"): {0: "no mirroring", 1: "mirrored"},
    ("spline", "inversion"): {0: "no inversion", 1: "inversion of the data order"},
}


def read_simpack(path: str | os.PathLike[str], kind: str | None = None, *, mirror_y: bool = False,
                 flange_back_offset_mm: float = SIMPACK_FLANGE_BACK_MM) -> ProfilePoints:
    """SIMPACK rail-wheel profile (.prw wheel, .prr rail).

    The file's own spline operations are applied in SIMPACK's order (minimum point distance,
    shift, rotation, bounds, mirroring, inversion, length unit), giving SIMPACK profile
    coordinates (y towards the field side, z downwards, mm); then z = -z and, for a wheel,
    y = y + ``flange_back_offset_mm`` (origin moved from the measuring circle to the flange
    back). The points must end with ``point.end`` (a file cut short does not); the switches
    take only the values of ``_SIMPACK_FLAGS``; ``split.dist`` (splitting the profile into
    sections) is not supported; ``approx.smooth`` (SIMPACK's smoothing spline) is noted: ykq
    takes the points as they are, linear between them."""
    p = Path(path)
    if kind is not None:
        _check_kind(p, kind)
    section = None
    header_values: dict[str, Any] = {}
    values: dict[str, Any] = {}  # the spline section
    key_line: dict[tuple[str, str], int] = {}
    pts: list[tuple[float, float]] = []
    pt_lines: list[int] = []
    point_begin = None  # line of point.begin
    point_end = None
    for lineno, raw in enumerate(read_lines(p), 1):
        text = raw.split("!", 1)[0].strip()
        if not text:
            continue
        if text.endswith(".begin"):
            name = text[:-len(".begin")].strip()
            if point_begin is not None and point_end is None:
                raise ProfileFileError(p, f"{quote(text)} inside the point block of line {point_begin} (no point.end "
                                       "before it)", lineno)
            if name == "point":
                if point_begin is not None:
                    raise ProfileFileError(p, f"a second point block (the first began on line {point_begin})", lineno)
                point_begin = lineno
            elif name in ("header", "spline"):
                section = name
            else:
                raise ProfileFileError(p, f"unknown section {quote(name + '.begin')}", lineno)
            continue
        if text.endswith(".end"):
            name = text[:-len(".end")].strip()
            if name == "point" and point_begin is not None and point_end is None:
                point_end = lineno
            elif point_begin is not None and point_end is None:
                raise ProfileFileError(p, f"{quote(text)} inside the point block of line {point_begin} (no point.end "
                                       "before it)", lineno)
            elif name in ("header", "spline") and name == section:
                section = None
            else:
                raise ProfileFileError(p, f"{quote(text)} ends no open section", lineno)
            continue
        if point_begin is not None and point_end is None:
            fields = text.split(None, 5)
            if len(fields) > 5:
                raise ProfileFileError(p, "more than 5 numbers on a point line (y, z and a weight)", lineno)
            vals = [number(p, lineno, f, "a SIMPACK point") for f in fields]
            if len(vals) < 2:
                raise ProfileFileError(p, "a point needs y and z", lineno)
            if len(pts) == MAX_POINTS:
                raise ProfileFileError(p, f"more than {MAX_POINTS} points; a profile may have at most {MAX_POINTS}",
                                       lineno)
            pts.append((vals[0], vals[1]))
            pt_lines.append(lineno)
            continue
        if "=" in text:
            if section is None:
                raise ProfileFileError(p, f"{quote(text)} outside a header or spline section", lineno)
            key, text_value = (s.strip() for s in text.split("=", 1))
            text_value = text_value.strip("'\"")
            value: Any = text_value
            if key in _SIMPACK_REAL or key in _SIMPACK_INT:
                num = number(p, lineno, text_value, f"'{key}'")
                if key in _SIMPACK_INT and num != int(num):
                    raise ProfileFileError(p, f"{key} = {text_value}: must be a whole number", lineno)
                value = int(num) if key in _SIMPACK_INT else num
                allowed = _SIMPACK_FLAGS.get((section, key))
                if allowed is not None and value not in allowed:
                    known = ", ".join(f"{v} ({m})" for v, m in allowed.items())
                    raise ProfileFileError(p, f"{section} {key} = {value}: the reader knows only {known}", lineno)
            (header_values if section == "header" else values)[key] = value
            key_line[(section, key)] = lineno
            continue
        raise ProfileFileError(p, f"cannot read {quote(text)}", lineno)
    if point_begin is None or not pts:
        raise ProfileFileError(p, "no profile points (expected a point.begin ... point.end block)")
    if point_end is None:
        raise ProfileFileError(p, f"the point block of line {point_begin} has no point.end: the file is cut short "
                               f"after its {len(pts)} points")
    file_type = header_values.get("type")
    file_kind = {0: RAIL, 1: WHEEL}.get(file_type) if isinstance(file_type, int) else None
    if kind is None:
        kind = file_kind or EXTENSIONS.get(p.suffix.lower(), (None, None))[1]
        if kind is None:
            raise ProfileFileError(p, "the header gives no type (0 rail, 1 wheel) and the file name does not end in "
                                   ".prw or .prr: give the kind, 'wheel' or 'rail'")
    elif file_kind is not None and file_kind != kind:
        raise ProfileFileError(p, f"header says type = {file_type} ({file_kind}), not a {kind} profile")

    def positive(key: str, default: float) -> float:
        v = float(values.get(key, default))
        if not v > 0.0:
            raise ProfileFileError(p, f"{key} = {v:g}: must be positive", key_line.get(("spline", key)))
        return v

    if float(values.get("split.dist", 0.0)) >= 1e-12:
        raise ProfileFileError(p, f"split.dist = {values['split.dist']:g}: splitting the profile into sections is not "
                               "supported", key_line.get(("spline", "split.dist")))
    unit = positive("units.len.f", 1000.0)  # l[user] / l[m]
    ang_unit = positive("units.ang.f", 1.0)  # a[user] / a[rad]
    a = np.asarray(pts, dtype=float)
    y, z = a[:, 0], a[:, 1]
    lines = np.asarray(pt_lines)
    index = np.arange(y.size)  # which of the file's points each one is
    # SIMPACK's spline operations, in its order
    dmin = float(values.get("point.dist.min", 0.0))
    if dmin > 0:
        keep = [0]
        for i in range(1, len(y)):
            if abs(y[i] - y[keep[-1]]) > dmin:
                keep.append(i)
        y, z, lines, index = y[keep], z[keep], lines[keep], index[keep]
    with np.errstate(over="ignore", invalid="ignore"):  # checked below: finite and within reach
        y = y + float(values.get("shift.y", 0.0))
        z = z + float(values.get("shift.z", 0.0))
        ang = float(values.get("rotate", 0.0)) / ang_unit
        if ang:
            y, z = y * math.cos(ang) - z * math.sin(ang), y * math.sin(ang) + z * math.cos(ang)
        lo, hi = float(values.get("bound.y.min", 1.0)), float(values.get("bound.y.max", 0.0))
        if lo < hi:
            inside = (y >= lo) & (y <= hi)
            y, z, lines, index = y[inside], z[inside], lines[inside], index[inside]
        lo, hi = float(values.get("bound.z.min", 1.0)), float(values.get("bound.z.max", 0.0))
        if lo < hi:
            z = np.clip(z, lo, hi)
        if values.get("mirror.y", 0) == 1:
            y = -y
        if values.get("mirror.z", 0) == 1:
            z = -z
        if values.get("inversion", 0) == 1:
            y, z, lines, index = y[::-1], z[::-1], lines[::-1], index[::-1]
        y, z = y * 1000.0 / unit, z * 1000.0 / unit
    notes = ["SIMPACK coordinates: z = -z (SIMPACK z is downwards)"]
    if float(values.get("approx.smooth", 0.0)) != 0.0:
        notes.append(f"approx.smooth = {values['approx.smooth']:g}: SIMPACK smooths its spline through the points; "
                     "ykq takes the points as they are, linear between them")
    z = -z
    ops = [f"{k} = {values[k]:g}" for k in ("shift.y", "shift.z", "rotate") if values.get(k, 0.0)]
    ops.append(f"units.len.f = {unit:g}: mm = value * 1000 / units.len.f, z = -z")
    if kind == WHEEL:
        y = y + flange_back_offset_mm
        notes.append(f"y + {flange_back_offset_mm:g} mm: flange back at {-flange_back_offset_mm:g} mm "
                     "from the SIMPACK origin (measuring circle)")
        ops.append(f"y + {flange_back_offset_mm:g} mm from the flange back")
    check_points(p, y, z, lines, ", ".join(ops), (a[index, 0], a[index, 1]))
    if not _detect_z_up(p, kind, y, z):
        raise ProfileFileError(p, f"the {kind} profile is upside down after the SIMPACK conversion "
                               "(SIMPACK z is downwards); check the file's mirror.z")
    if mirror_y:
        y = -y
        notes.append("y mirrored on request")
    header = tuple((f"header.{k}", str(v)) for k, v in header_values.items()) + \
        tuple((f"spline.{k}", str(v)) for k, v in values.items())
    comment = str(values.get("comment", ""))
    statement = f"comment = {quote(comment, 200)}" if kind == RAIL and says_inclined(comment) else ""
    if statement:
        notes.append(f"the file says the rail is already inclined: {statement}")
    return replace(_finish(p, kind, p.stem, y, z, notes, header), inclination_statement=statement)


# --------------------------------------------------------------------------- CSV

def read_csv(path: str | os.PathLike[str], kind: str, *, z_up: bool = True, mirror_y: bool = False) -> ProfilePoints:
    """Plain CSV of ``y_mm, z_mm`` in the ykq convention (module docstring).

    Separators: comma, or semicolon with a decimal comma (as European spreadsheets write it),
    or blanks/tabs. Lines starting with ``#`` are comments; a first line that is not two
    numbers is a header. ``z_up=False`` reads a file whose z is downwards; ``mirror_y`` one
    whose y is positive towards the track centre."""
    p = Path(path)
    _check_kind(p, kind)
    ys: list[float] = []
    zs: list[float] = []
    pt_lines: list[int] = []
    sep = None
    first = True
    statement = ""
    for lineno, raw in enumerate(read_lines(p), 1):
        text = raw.strip()
        if text.startswith("#") and not statement and kind == RAIL and says_inclined(text[1:]):
            statement = f"line {lineno}: {quote(text, 200)}"
        if not text or text.startswith("#"):
            continue
        if sep is None:
            sep = ";" if ";" in text else ("," if "," in text else "blank")
        fields = _split_csv(text, sep)
        if first:
            first = False
            if len(fields) < 2 or not (is_number(fields[0]) and is_number(fields[1])):
                continue  # header
        if len(fields) < 2:
            raise ProfileFileError(p, f"expected two numbers 'y_mm{sep if sep != 'blank' else ' '}z_mm', "
                                   f"got {quote(text)}", lineno)
        if len(ys) == MAX_POINTS:
            raise ProfileFileError(p, f"more than {MAX_POINTS} points; a profile may have at most {MAX_POINTS}",
                                   lineno)
        ys.append(number(p, lineno, fields[0], "y_mm"))
        zs.append(number(p, lineno, fields[1], "z_mm"))
        pt_lines.append(lineno)
    if not ys:
        raise ProfileFileError(p, "no profile points")
    y = np.asarray(ys)
    z = np.asarray(zs) if z_up else -np.asarray(zs)
    check_points(p, y, z, pt_lines)
    notes = [] if z_up else ["z = -z (file z downwards)"]
    if mirror_y:
        y = -y
        notes.append("y mirrored on request")
    if statement:
        notes.append(f"the file says the rail is already inclined: {statement}")
    return replace(_finish(p, kind, p.stem, y, z, notes, ()), inclination_statement=statement)


def _split_csv(text: str, sep: str) -> list[str]:
    """The first two fields of a CSV line (and the rest of it as a third, unread)."""
    if sep == ";":
        return [f.strip().replace(",", ".") for f in text.split(";", 2)]  # decimal comma
    if sep == ",":
        return [f.strip() for f in text.split(",", 2)]
    return text.split(None, 2)


# --------------------------------------------------------------------------- TOML definitions

def read_definition(path: str | os.PathLike[str]) -> ProfilePoints:
    """An analytic profile definition (.toml): piecewise polynomials, circular arcs and lines,
    as the bundled S1002 and 60E1 (their files say what each field means)."""
    p = Path(path)
    raw = read_bytes(p)
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise ProfileFileError(p, "is not UTF-8 text (a TOML file must be)") from None
    return _parse_definition(text, str(p))


def _parse_definition(text: str, source: str) -> ProfilePoints:
    try:
        d = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ProfileFileError(source, f"is not valid TOML: {exc}") from None
    try:
        return _definition(d, source)
    except DefinitionFault as exc:
        raise ProfileFileError(source, str(exc)) from None


def _definition(d: dict[str, Any], source: str) -> ProfilePoints:
    for key in ("kind", "name", "segment"):
        if key not in d:
            raise DefinitionFault(f"incomplete profile definition: no '{key}'")
    kind, name = d["kind"], d["name"]
    _check_kind(source, kind)
    if not isinstance(name, str) or not name.strip() or len(name) > 80:
        raise DefinitionFault("name: must be a text of 1 to 80 characters")
    y, z, notes = sample_definition(d)
    header = tuple((k, str(v)) for k, v in d.items() if isinstance(v, (str, int, float)))
    return ProfilePoints(name, kind, tuple(y), tuple(z), source, notes, header)


# --------------------------------------------------------------------------- helpers

#: words by which a rail file says that its profile is already inclined ("already canted",
#: "inclined 1:40", "tilted"); not after "not"/"non-" ("not inclined", "non-inclined")
_INCLINED_WORDS = re.compile(r"(?<!not )(?<!non-)(?<!non )\b(canted|inclined|tilted)\b", re.IGNORECASE)


def says_inclined(text: str) -> bool:
    """True when a file's free text (a SIMPACK comment, a CSV comment line) says that the rail
    profile is already inclined: "already canted", "inclined 1:40", "tilted" (``profiles.contact_geometry``
    checks it against the head's tilt)."""
    return bool(_INCLINED_WORDS.search(text))


def _check_kind(source: str | os.PathLike[str], kind: object) -> None:
    if kind not in KINDS:
        raise ProfileFileError(source, f"profile kind must be 'wheel' or 'rail', not {kind!r}")


#: a field of a MiniProf point line: separated by blanks or commas
_FIELD = re.compile(r"[^\s,]+")
#: notes listing point lines with text after their numbers: at most this many lines named
MAX_TEXT_NOTES = 5
MAX_NOTE_CHARS = 80


def _first_field(text: str) -> str:
    m = _FIELD.search(text)
    return m.group() if m else ""


def _is_float(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _text_notes(texts: list[tuple[int, str]]) -> list[str]:
    """Notes for the point lines that carry text after their numbers (MiniProf users write what
    they did to a point there): the numbers are the point, the text is kept here."""
    def short(t: str) -> str:
        return t if len(t) <= MAX_NOTE_CHARS else t[:MAX_NOTE_CHARS - 3] + "..."
    out = [f"line {n}: text after the point's numbers: '{short(t)}'" for n, t in texts[:MAX_TEXT_NOTES]]
    if len(texts) > MAX_TEXT_NOTES:
        out.append(f"... and {len(texts) - MAX_TEXT_NOTES} more point lines with text after their numbers")
    return out



def _detect_z_up(p: str | os.PathLike[str], kind: str | None, y: FloatArray, z: FloatArray) -> bool:
    """True if z is upwards. A wheel's flange tip is its lowest point, inside the profile and
    5-45 % of the profile's width from its inner end (the flange back); a rail's top is its
    highest point, inside the profile, with the profile's ends below it."""
    if len(y) < MIN_POINTS:
        raise ProfileFileError(p, f"only {len(y)} points; a profile needs at least {MIN_POINTS}")
    width = float(np.ptp(y))
    n = len(y)

    def interior(i: int) -> bool:
        return 0.02 * n <= i <= 0.98 * n and 0.01 * width < y[i] - y.min() < 0.99 * width

    if kind == WHEEL:
        def tip(i: int) -> bool:
            return interior(i) and 0.05 * width <= y[i] - y.min() <= 0.45 * width
        med = float(np.median(z))
        up = tip(int(np.argmin(z))) and med - z.min() > 10.0
        down = tip(int(np.argmax(z))) and z.max() - med > 10.0
        what = "no flange (a tip 10 mm beyond the tread, near the flange back) found"
    else:
        ends = 0.5 * (z[0] + z[-1])
        up = interior(int(np.argmax(z))) and z.max() - ends > 1.0
        down = interior(int(np.argmin(z))) and ends - z.min() > 1.0
        what = "no rail top (a highest point with the sides below it) found"
    if up == down:
        raise ProfileFileError(p, f"cannot tell which way is up: {what}; give z_up explicitly")
    return up


def _finish(p: str | os.PathLike[str], kind: str, name: str, y: npt.ArrayLike, z: npt.ArrayLike, notes: Iterable[str],
            header: Iterable[tuple[str, str]]) -> ProfilePoints:
    y = np.asarray(y, dtype=float)
    z = np.asarray(z, dtype=float)
    if len(y) < MIN_POINTS:
        raise ProfileFileError(p, f"only {len(y)} points; a profile needs at least {MIN_POINTS}")
    if y[0] > y[-1]:  # keep the points running from the inner (small y) to the outer end
        y, z = y[::-1], z[::-1]
    if kind == WHEEL and not (5.0 <= y[int(np.argmin(z))] - y.min() <= 60.0):
        raise ProfileFileError(p, "the flange tip is not near the flange back: is the lateral "
                               "axis mirrored? (mirror_y)")
    return ProfilePoints(name, kind, tuple(y.tolist()), tuple(z.tolist()), str(p), tuple(notes),
                         tuple(header))
