"""The geometry of an analytic profile definition (the .toml files of ``profiles.files``, as the
bundled S1002 and 60E1; docs/contact-geometry.md, "Bundled standard profiles"): its
``coordinates`` table (sampling step, axis signs, lateral offset, symmetry) and its
``[[segment]]`` tables -- piecewise polynomials, circular arcs and lines in the definition's
(s, F) coordinates -- checked (``DefinitionFault`` says where and what is wrong) and sampled
into the profile's points (``sample_definition``). ``profiles.files`` reads the TOML, checks the
definition's kind and name and makes the ``ProfilePoints``.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

from ..arrays import FloatArray
from .checks import MAX_COORDINATE_MM, MAX_POINTS, quote


class DefinitionFault(Exception):
    """A fault of a profile definition: ``str`` says where and what."""


def _defnum(value: object, where: str, lo: float | None = None, hi: float | None = None) -> float:
    """A number of a profile definition: int or float (not a boolean), finite, within [lo, hi]."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise DefinitionFault(f"{where} = {quote(str(value))}: must be a number")
    v = float(value)
    if not math.isfinite(v):
        raise DefinitionFault(f"{where} = {value}: must be a finite number")
    if (lo is not None and v < lo) or (hi is not None and v > hi):
        raise DefinitionFault(f"{where} = {value:g}: must be between {lo:g} and {hi:g}")
    return v


def _defpair(value: object, where: str, box: float = 1e6) -> tuple[float, float]:
    if not isinstance(value, list) or len(value) != 2:
        raise DefinitionFault(f"{where}: must be two numbers [s, F]")
    return _defnum(value[0], f"{where}[0]", -box, box), _defnum(value[1], f"{where}[1]", -box, box)


def sample_definition(d: dict[str, Any]) -> tuple[FloatArray, FloatArray, tuple[str, ...]]:
    """The points (y, z) of a parsed profile definition, sorted by y, and the note saying how
    they were sampled: its ``coordinates`` table and its ``[[segment]]`` tables, each checked
    (a fault is a ``DefinitionFault`` saying where and what) and sampled every
    ``coordinates.step_mm``."""
    box = MAX_COORDINATE_MM
    coords = d.get("coordinates", {})
    if not isinstance(coords, dict):
        raise DefinitionFault("coordinates: must be a table")
    step = _defnum(coords.get("step_mm", 0.1), "coordinates.step_mm", 0.001, 10.0)
    y_sign = _defnum(coords.get("y_sign", 1.0), "coordinates.y_sign")
    z_sign = _defnum(coords.get("z_sign", 1.0), "coordinates.z_sign")
    for key, sign in (("y_sign", y_sign), ("z_sign", z_sign)):
        if sign not in (1.0, -1.0):
            raise DefinitionFault(f"coordinates.{key} = {sign:g}: must be 1 or -1")
    y_offset = _defnum(coords.get("y_offset_mm", 0.0), "coordinates.y_offset_mm", -box, box)
    symmetric = coords.get("symmetric", False)
    if not isinstance(symmetric, bool):
        raise DefinitionFault("coordinates.symmetric: must be true or false")
    segments = d["segment"]
    if not isinstance(segments, list) or not segments or not all(isinstance(g, dict) for g in segments):
        raise DefinitionFault("segment: must be one or more [[segment]] tables")
    ranges = []
    total = 0
    for k, seg in enumerate(segments):
        label = f"segment {k + 1} ({quote(str(seg.get('name', '?')), 40)})"
        for key in ("from", "to", "type"):
            if key not in seg:
                raise DefinitionFault(f"{label}: no '{key}'")
        s0 = _defnum(seg["from"], f"{label}: from", -box, box)
        s1 = _defnum(seg["to"], f"{label}: to", -box, box)
        n = max(2, int(math.ceil(abs(s1 - s0) / step)) + 1)
        total += n
        if total > MAX_POINTS:
            raise DefinitionFault(f"{label}: sampled every {step:g} mm the definition has more than {MAX_POINTS} "
                                  "points")
        _check_segment(seg, label)
        ranges.append((s0, s1, n))
    ss: list[Any] = []
    fs: list[Any] = []
    for (s0, s1, n), seg in zip(ranges, segments, strict=True):
        s = np.linspace(s0, s1, n)
        with np.errstate(over="ignore", invalid="ignore"):
            f = _segment_values(seg, s)
        if not np.all(np.isfinite(f)) or np.max(np.abs(f)) > box:
            label = f"segment {len(ss) + 1} ({quote(str(seg.get('name', '?')), 40)})"
            if not np.all(np.isfinite(f)):
                raise DefinitionFault(f"{label}: not defined over [{s0:g}, {s1:g}]")
            raise DefinitionFault(f"{label}: reaches F = {float(f[np.argmax(np.abs(f))]):.6g} mm, outside +-{box:g} mm")
        if ss:
            s, f = s[1:], f[1:]  # shared end point
        ss.append(s)
        fs.append(f)
    s = np.concatenate(ss)
    f = np.concatenate(fs)
    if symmetric:  # the file gives the half s >= 0 from s = 0; mirrored about s = 0
        if s[0] != 0.0:
            raise DefinitionFault("a symmetric definition must start at s = 0")
        s = np.concatenate([-s[:0:-1], s])
        f = np.concatenate([f[:0:-1], f])
    y = y_sign * s + y_offset
    z = z_sign * f
    if np.max(np.abs(y)) > box:
        raise DefinitionFault(f"the profile reaches y = {float(y[np.argmax(np.abs(y))]):.6g} mm, outside +-{box:g} mm")
    notes = (f"defined by {len(segments)} segments, sampled every {step:g} mm",)
    order = np.argsort(y, kind="stable")
    return y[order], z[order], notes


def _check_segment(seg: dict[str, Any], label: str) -> None:
    """The parameters of a segment of ``_segment_values``: numbers, finite, of the right count."""
    kind = seg["type"]
    if kind == "polynomial":
        c = seg.get("coefficients")
        if not isinstance(c, list) or not 1 <= len(c) <= 20:
            raise DefinitionFault(f"{label}: coefficients must be a list of 1 to 20 numbers")
        for i, v in enumerate(c):
            _defnum(v, f"{label}: coefficients[{i}]")
    elif kind == "arc":
        for key in ("centre", "radius", "branch"):
            if key not in seg:
                raise DefinitionFault(f"{label}: an arc needs '{key}'")
        _defpair(seg["centre"], f"{label}: centre")
        _defnum(seg["radius"], f"{label}: radius", 1e-3, 1e6)
        if _defnum(seg["branch"], f"{label}: branch") not in (1.0, -1.0):
            raise DefinitionFault(f"{label}: branch must be 1 or -1")
    elif kind == "line":
        pts = seg.get("points")
        if not isinstance(pts, list) or len(pts) != 2:
            raise DefinitionFault(f"{label}: a line needs points = [[s, F], [s, F]]")
        (sa, _), (sb, _) = _defpair(pts[0], f"{label}: points[0]"), _defpair(pts[1], f"{label}: points[1]")
        if sa == sb:
            raise DefinitionFault(f"{label}: the line's two points have the same s")
    else:
        raise DefinitionFault(f"{label}: unknown segment type {quote(str(kind), 40)} (polynomial, arc or line)")


def _segment_values(seg: dict[str, Any], s: FloatArray) -> npt.NDArray[np.floating[Any]]:
    kind = seg["type"]
    if kind == "polynomial":  # F = c0 + c1 s + c2 s^2 + ...
        c = [float(v) for v in seg["coefficients"]]
        return np.polynomial.polynomial.polyval(s, c)
    if kind == "arc":  # F = Fc + branch * sqrt(R^2 - (s - sc)^2)
        sc, fc = (float(v) for v in seg["centre"])
        r = float(seg["radius"])
        branch = float(seg["branch"])
        with np.errstate(invalid="ignore"):
            root = np.sqrt(r * r - (s - sc) ** 2)
        root = np.where((r * r - (s - sc) ** 2 > -1e-9) & np.isnan(root), 0.0, root)
        return fc + branch * root
    if kind == "line":  # through two points (s, F)
        (sa, fa), (sb, fb) = ((float(a), float(b)) for a, b in seg["points"])
        return fa + (fb - fa) * (s - sa) / (sb - sa)
    raise ValueError(f"unknown segment type '{kind}' (polynomial, arc or line)")
