"""The smallest S-curve radius for a compressive force (docs/method.md, "Propelling through an
S-curve", S13): both curves of one radius R, scanned over the range of ``propel.radius_1_m`` on
both layouts and in every load state; the radius intervals that hold Z at every station, and the
smallest such radius refined to RADIUS_TOLERANCE_M with the limit exceeded just below it."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from ..arrays import BoolArray, FloatArray, FloatLike, IntArray
from ..case import FIELDS, Case, CaseError
from ..derived import LOADED, Derived, curve, derive, load_states
from ..problems import RANGE, Problem
from ..validation import check_and_derive
from .s_curve import LIMIT_NAMES, Layout, evaluate, stations_m

#: step of the radius scan's grid [m]; the first holding interval's lower edge is refined
RADIUS_STEP_M = 2.0
#: forces checked at each radius: 0 ... Z in this many steps (the force rising to Z, as Z_max)
RADIUS_FORCES = 3
#: the refined smallest radius is within this of the edge [m]
RADIUS_TOLERANCE_M = 0.01
#: radii per vectorised solve of the scan (bounds the memory of one equilibrium solve)
_RADII_PER_SOLVE = 32
#: trial radii per round of the k-section of the smallest radius
_RADIUS_SECTION = 8
#: the limit named where the propelling speed exceeds V_max of the radius
SPEED_LIMIT_NAME = "speed above V_max"


@dataclass(frozen=True)
class RadiusScan:
    """(S13) For one compressive force: which radii R of the S-curve (both curves R, opposite
    hands) hold every limit at every station, for every force 0 ... Z, in every layout and load
    state of the case; the radius grid over ``propel.radius_1_m``'s range."""

    case: Case
    force_kN: float
    radius_m: FloatArray      # (K,) the grid
    holds: BoolArray          # (K,) every layout and load state holds
    limit: npt.NDArray[np.object_]  # (K,) the limit first exceeded ('' where it holds)
    where: npt.NDArray[np.object_]  # (K,) '<state> wagon, straight <l> m, station <s> m, Z = <z> kN' of it
    intervals: tuple[tuple[float, float], ...]  # (first, last) grid radius of each run that holds; the
    #                                            first one's lower edge is smallest_m
    smallest_m: float         # the smallest radius that holds (refined), NaN: none in the range
    tolerance_m: float        # the smallest radius is within this above the edge (0: the range's end)
    below_limit: str          # the limit exceeded just below smallest_m ('' at the range's end)
    below_where: str

    @property
    def found(self) -> bool:
        return bool(np.isfinite(self.smallest_m))


def _radii_fail(case: Case, states: Sequence[Derived], straights: Sequence[float], radii: FloatLike, z: FloatArray,
                count: int) -> tuple[IntArray, npt.NDArray[np.object_]]:
    """(K,) the limit index first exceeded (-1: holds; len(LIMIT_NAMES): the speed above V_max)
    and (K,) where, for both curves of radius ``radii``: per load state and layout, the radii
    still holding (radius x station flattened as the positions of one evaluation, at most
    _RADII_PER_SOLVE radii per solve, every force of ``z`` at once)."""
    radii = np.asarray(radii, dtype=float)
    gov_all = np.full(radii.size, -1)
    where = np.full(radii.size, "", dtype=object)
    vmax = np.asarray(curve(case, radii).vmax_kmh, dtype=float) * np.ones(radii.size)
    fast = case.propel.speed_kmh > vmax
    gov_all[fast] = len(LIMIT_NAMES)
    where[fast] = f"V = {case.propel.speed_kmh:g} km/h"
    for d in states:
        for straight in straights:
            s = stations_m(case, Layout(150.0, 150.0, straight), count)   # the stations do not depend on R
            active = np.flatnonzero(gov_all < 0)
            for lo in range(0, active.size, _RADII_PER_SOLVE):
                idx = active[lo:lo + _RADII_PER_SOLVE]
                rr, ss = np.repeat(radii[idx], s.size), np.tile(s, idx.size)
                gov = evaluate(case, Layout(rr, rr, straight), ss, z, d).governing.reshape(idx.size, s.size, z.size)
                for j, k in enumerate(idx):
                    bad = gov[j] >= 0
                    if not np.any(bad):
                        continue
                    n = int(np.argmax(np.any(bad, axis=0)))   # the first force that fails
                    i = int(np.argmax(bad[:, n]))
                    gov_all[k] = int(gov[j, i, n])
                    where[k] = f"{d.load_state} wagon, straight {straight:g} m, station {s[i]:.2f} m, Z = {z[n]:.1f} kN"
    return gov_all, where


def _limit_name(index: int) -> str:
    return "" if index < 0 else SPEED_LIMIT_NAME if index == len(LIMIT_NAMES) else LIMIT_NAMES[index]


def radius_for_force(case: Case, force_kN: float, step_m: float = RADIUS_STEP_M, count: int = 101,
                     forces: int = RADIUS_FORCES, tolerance_m: float = RADIUS_TOLERANCE_M) -> RadiusScan:
    """(S13) The radii of the S-curve that hold the compressive force ``force_kN``: both curves
    of radius R (opposite hands), every layout (``propel.straight_1_m``, ``straight_2_m``) and
    load state, every station (``count``) and the forces 0 ... Z (``forces`` of them); R on a
    grid of ``step_m`` over ``propel.radius_1_m``'s range (pass / fail is not monotone in R:
    the cant of eq. (1) grows with R at the low propelling speed, so |sum Y| rises again).
    The first holding interval's lower edge is refined by k-section to ``tolerance_m``,
    assuming one change from fail to hold inside one step of the grid."""
    spec = FIELDS["propel.radius_1_m"]
    lo_m, hi_m = float(spec.minimum or 0.0), float(spec.maximum or 0.0)
    if not 0.0 <= force_kN <= 2000.0:
        raise CaseError([Problem("force_kN", force_kN, "must be between 0 and 2000 kN (the compressive force of the "
                                 "radius search)", RANGE)])
    d0 = check_and_derive(case)
    p = case.propel
    states = [d0] + ([replace(derive(case, LOADED), coupling=d0.coupling)] if LOADED in load_states(case) else [])
    straights = (p.straight_1_m, p.straight_2_m)
    z = np.linspace(0.0, force_kN, max(int(forces), 1)) if force_kN > 0.0 else np.zeros(1)
    radii = np.linspace(lo_m, hi_m, int(round((hi_m - lo_m) / step_m)) + 1)
    gov, where = _radii_fail(case, states, straights, radii, z, count)
    holds = gov < 0
    intervals: list[tuple[float, float]] = []
    k = 0
    while k < radii.size:
        if holds[k]:
            j = k
            while j + 1 < radii.size and holds[j + 1]:
                j += 1
            intervals.append((float(radii[k]), float(radii[j])))
            k = j + 1
        else:
            k += 1
    names = np.array([_limit_name(int(g)) for g in gov], dtype=object)
    if not intervals:
        return RadiusScan(case, float(force_kN), radii, holds, names, where, (), float("nan"), 0.0, "", "")
    first = int(np.argmax(holds))
    if first == 0:
        return RadiusScan(case, float(force_kN), radii, holds, names, where, tuple(intervals), float(radii[0]),
                          0.0, "", "")
    a, b = float(radii[first - 1]), float(radii[first])
    below, below_where = int(gov[first - 1]), str(where[first - 1])
    while b - a > tolerance_m:   # k-section of the edge: _RADIUS_SECTION radii per solve
        trial = np.linspace(a, b, _RADIUS_SECTION + 2)[1:-1]
        g, w = _radii_fail(case, states, straights, trial, z, count)
        ok = g < 0
        if np.any(ok):
            j = int(np.argmax(ok))
            b = float(trial[j])
            if j > 0:
                a, below, below_where = float(trial[j - 1]), int(g[j - 1]), str(w[j - 1])
        else:
            a, below, below_where = float(trial[-1]), int(g[-1]), str(w[-1])
    intervals[0] = (b, intervals[0][1])
    return RadiusScan(case, float(force_kN), radii, holds, names, where, tuple(intervals), b, b - a,
                      _limit_name(below), below_where)


def radius_text(scan: RadiusScan) -> str:
    """What ``ykq-engine propel CASE --radius-for Z`` prints."""
    r = scan.radius_m
    step = float(r[1] - r[0]) if r.size > 1 else 0.0
    lines = [f"Smallest radius of the S-curve for the compressive force Z = {scan.force_kN:g} kN: both curves of "
             f"radius R (opposite hands), R = {r[0]:g} ... {r[-1]:g} m in steps of {step:g} m; every limit at "
             f"every station for the forces 0 ... Z, on both layouts (straight {scan.case.propel.straight_1_m:g} m "
             f"and {scan.case.propel.straight_2_m:g} m) and every load state"]
    if scan.intervals:
        lines.append("radii that hold (each edge within one step of the grid, the smallest refined): "
                     + ", ".join(f"{a:.2f} ... {b:.2f} m" for a, b in scan.intervals))
        if scan.tolerance_m > 0.0:
            lines.append(f"smallest radius that holds: R = {scan.smallest_m:.2f} m (within {scan.tolerance_m:.3f} m; "
                         f"below it {scan.below_limit} is exceeded: {scan.below_where})")
        else:
            lines.append(f"smallest radius that holds: R = {scan.smallest_m:g} m, the smallest of the range "
                         "(propel.radius_1_m)")
    else:
        lines.append(f"no radius from {r[0]:g} to {r[-1]:g} m holds Z = {scan.force_kN:g} kN")
    lines.append("limit first exceeded per radius: " + runs_text(scan))
    return "\n".join(lines) + "\n"


def runs_text(scan: RadiusScan) -> str:
    """Runs of the grid with the same outcome: '100 ... 127 m Y/Q; 128 ... 350 m holds'."""
    out, r, names = [], scan.radius_m, scan.limit
    k = 0
    while k < r.size:
        j = k
        while j + 1 < r.size and names[j + 1] == names[k]:
            j += 1
        out.append(f"{r[k]:g} ... {r[j]:g} m {names[k] or 'holds'}")
        k = j + 1
    return "; ".join(out)


#: the CSV of the radius scan: one row per grid radius
RADIUS_CSV_COLUMNS = ("radius_m", "force_kN", "holds", "limit", "where")


def radius_csv_records(scan: RadiusScan) -> Iterator[tuple[str, ...]]:
    """The rows of ``RADIUS_CSV_COLUMNS``, full precision."""
    yield RADIUS_CSV_COLUMNS
    for r, ok, name, where in zip(scan.radius_m, scan.holds, scan.limit, scan.where, strict=True):
        yield repr(float(r)), repr(scan.force_kN), str(bool(ok)).lower(), str(name), str(where)


def radius_exit_code(scan: RadiusScan) -> int:
    """0: a radius in the range holds Z; 1: none does."""
    return 0 if scan.found else 1


