"""Worn wheel profile given by points: rolling-radius difference against lateral displacement.

The paper enters the worn profile "S78" by points and interpolates the rolling-radius
difference with the three-point Lagrange polynomial (eqs. 11-12, see ``interpolation``).

Convention (section 2, "Sliding speeds"): a table point (y, dr) says that when the wheelset is
displaced by y [mm] towards the flange of a wheel, that wheel's rolling radius grows by dr [mm].
For the axle displaced by y_c (positive towards the exterior of the curve):

* exterior wheel:  dr_e = dr(y_c)
* interior wheel:  dr_i = dr(-(y_c + S))   (the over-widening S is added on the interior rail)

so that dr_i < 0 when y_c > 0, the paper's sign convention. In flange contact with the exterior
rail y_c = +c/2 (c = 10 mm play in straight track, so +5 mm), at the interior rail
y_c = -(c/2 + S) (-30 mm for S = 25 mm); a profile must cover [-(c/2 + S), c/2].
"""

from __future__ import annotations

import csv
import io
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from importlib import resources
from pathlib import Path

import numpy as np

from ..arrays import FloatArray, FloatLike
from ..interpolation import Lagrange3
from ..problems import POINTS, RANGE, SIZE, TYPE, Problem, text_problem
from .checks import is_number

BUILTIN_NAME = "S78"
PREFIX = "contact.profile"  # the case key of the profile

#: limits a profile table must keep for the three-point interpolation: nearer points make the
#: Lagrange windows ill-conditioned (divided differences of rounding noise gave NaN results).
#: Steep steps are allowed (a flange jump of a real profile rises 11 mm in 0.1 mm); what the
#: interpolated curve must satisfy between the points is checked by derived.problems
#: (INTERPOLATION_CHECK_STEP_MM, MAX_DELTA_R_MM).
MIN_SPACING_MM = 0.01
MAX_DELTA_R_MM = 50.0
MAX_POINTS = 5000
MAX_NAME_CHARS = 80


@dataclass(frozen=True)
class Profile:
    """A wheel profile by points. ``lateral_mm`` strictly increasing."""

    name: str
    lateral_mm: tuple[float, ...]
    delta_r_mm: tuple[float, ...]

    def delta_r_at_mm(self, y_mm: FloatLike) -> FloatArray:
        """Rolling-radius difference [mm] at displacement ``y_mm`` (array), eq. (12)."""
        return self._interpolant(y_mm)

    @cached_property
    def _interpolant(self) -> Lagrange3:
        # built on first use and kept with the (immutable) profile
        return Lagrange3(self.lateral_mm, self.delta_r_mm)

    @property
    def is_builtin(self) -> bool:
        return self == s78()

    def problems(self, prefix: str = PREFIX) -> list[Problem]:
        """Validation problems as ``Problem`` (key, value, message, with its code; found once
        per profile)."""
        return list(self._problems) if prefix == PREFIX else self._find_problems(prefix)

    @cached_property
    def _problems(self) -> tuple[Problem, ...]:
        return tuple(self._find_problems(PREFIX))

    def _find_problems(self, prefix: str) -> list[Problem]:
        out: list[Problem] = []
        y, d = self.lateral_mm, self.delta_r_mm
        named = text_problem(f"{prefix}.name", self.name, MAX_NAME_CHARS)
        if named is not None:
            out.append(named)
        if len(y) > MAX_POINTS:
            out.append(Problem(f"{prefix}.lateral_mm", len(y), f"has {len(y)} points; at most {MAX_POINTS}", SIZE))
            return out
        if len(y) != len(d):
            out.append(Problem(f"{prefix}.delta_r_mm", len(d),
                               f"must have as many points as {prefix}.lateral_mm ({len(y)})", POINTS))
            return out
        if len(y) < 3:
            out.append(Problem(f"{prefix}.lateral_mm", len(y),
                               "needs at least 3 points for the 3-point Lagrange interpolation", POINTS))
            return out
        for key, vals, lim in ((f"{prefix}.lateral_mm", y, 100.0), (f"{prefix}.delta_r_mm", d, MAX_DELTA_R_MM)):
            for v in vals:
                if not (isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)):
                    out.append(Problem(key, v, "every point must be a finite number", TYPE))
                    return out
                if abs(v) > lim:
                    out.append(Problem(key, v, f"must be between {-lim:g} and {lim:g} mm", RANGE))
                    return out
        if any(b <= a for a, b in zip(y, y[1:], strict=False)):
            out.append(Problem(f"{prefix}.lateral_mm", excerpt(y), "must be strictly increasing", POINTS))
            return out
        for k in range(len(y) - 1):
            gap = y[k + 1] - y[k]
            if gap < MIN_SPACING_MM:
                out.append(Problem(f"{prefix}.lateral_mm", f"{y[k]:g}, {y[k + 1]:g}",
                                   f"points {k + 1} and {k + 2} are {gap:.3g} mm apart; at least "
                                   f"{MIN_SPACING_MM:g} mm (merge or drop one)", POINTS))
                return out
        return out
        return out


def excerpt(values: Sequence[float], n: int = 6) -> list[float] | str:
    """A short list as it is; the first values of a long one, for a one-line message."""
    if len(values) <= n:
        return list(values)
    head = ", ".join(f"{v:g}" for v in values[:n])
    return f"[{head}{', ...' if len(values) > n else ''}] ({len(values)} points)"


def _separator(text: str) -> str:
    """';' when a line that is not a comment holds one (the CSV of spreadsheets in locales with
    a decimal comma: ``-12,5;0,731``), else ','."""
    for line in text.splitlines():
        if not line.lstrip().startswith("#") and ";" in line:
            return ";"
    return ","


def _parse_points(text: str, source: str) -> tuple[tuple[float, ...], tuple[float, ...]]:
    sep = _separator(text)
    rows = [[c.strip() for c in r] for r in csv.reader(io.StringIO(text), delimiter=sep)
            if r and not r[0].lstrip().startswith("#")]
    if sep == ";":  # a decimal comma goes with the semicolon separator
        rows = [[c.replace(",", ".") for c in r] for r in rows]
    if rows and not is_number(rows[0][0]):
        rows = rows[1:]  # header
    ys, ds = [], []
    for lineno, row in enumerate(rows, 1):
        if len(row) < 2 or not is_number(row[0]) or not is_number(row[1]):
            raise ValueError(f"{source}: data row {lineno} {row!r}: expected two numbers "
                             f"'lateral_mm{sep}delta_r_mm'")
        ys.append(float(row[0]))
        ds.append(float(row[1]))
    return tuple(ys), tuple(ds)



def load_profile_csv(path: str | os.PathLike[str], name: str | None = None) -> Profile:
    """Read a profile from a CSV file with columns ``lateral_mm,delta_r_mm`` (header optional,
    lines starting with # ignored), or separated by ';' with a decimal point or comma
    (``lateral_mm;delta_r_mm``, ``-12,5;0,731``: spreadsheets in European locales). Raises
    ``ValueError`` with a readable message."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"{p}: cannot read the profile file ({exc})") from exc
    ys, ds = _parse_points(text, str(p))
    prof = Profile(name or p.stem, ys, ds)
    problems = prof.problems()
    if problems:
        raise ValueError("; ".join(f"{p}: {k} = {v}: {m}" for k, v, m in problems))
    return prof


_S78_CACHE: Profile | None = None


def s78() -> Profile:
    """The bundled S78 table (``data/s78_profile.csv``); see docs/method.md for its status."""
    global _S78_CACHE
    if _S78_CACHE is None:
        text = resources.files("ykq_engine").joinpath("data/s78_profile.csv").read_text("utf-8")
        ys, ds = _parse_points(text, "s78_profile.csv")
        _S78_CACHE = Profile(BUILTIN_NAME, ys, ds)
    return _S78_CACHE


def wheel_delta_r_mm(profile: Profile, y_c_mm: FloatLike, overwidening_mm: float | FloatArray
                     ) -> tuple[FloatArray, FloatArray]:
    """(dr_e, dr_i) [mm] of an axle displaced by y_c [mm] (sign convention above)."""
    y = np.asarray(y_c_mm, dtype=float)
    return profile.delta_r_at_mm(y), profile.delta_r_at_mm(-(y + overwidening_mm))
