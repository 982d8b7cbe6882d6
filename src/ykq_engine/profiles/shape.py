"""The shape of a single wheel or rail profile as the contact geometry measures it
(docs/contact-geometry.md, "Profiles in the track"): the lower (wheel) or upper (rail)
**envelope** of its polyline on a uniform grid, the surface the other body meets, bridging the
folds and vertical faces of measured profiles (``envelope``, its work bounded by
``MAX_ENVELOPE_LAYERS``); the walk along the profile from the top of a rail down to a level
(``walk_down``), which ``profiles.contact_geometry.rail_head_tilt_deg`` measures the head's tilt with
("Rails that are already inclined"); and the rail's **gauge point** as EN 13848-1 measures the
gauge (``gauge_point``). Plain arrays in, numbers out: ``profiles.contact_geometry.prepare`` applies them to a
pair.
"""

from __future__ import annotations

import numpy as np

from ..arrays import FloatArray, IntArray
from .checks import ProfileFileError

#: the envelope visits each grid node about once per layer of the profile above it (a rail's
#: head and foot, a wheel's folded flange tip: 1-3); far more means points running back and
#: forth across the profile, and a bound on the work
MAX_ENVELOPE_LAYERS = 20


def envelope(y: FloatArray, z: FloatArray, grid: FloatArray, lower: bool, name: str = "") -> FloatArray:
    """The lowest (wheel) or highest (rail) point of the polyline (y, z) above each grid y: the
    surface the other body meets; it bridges folds and vertical faces of measured profiles."""
    y0, y1, z0, z1 = y[:-1], y[1:], z[:-1], z[1:]
    lo, hi = np.minimum(y0, y1), np.maximum(y0, y1)
    i0 = np.searchsorted(grid, lo, "left")
    i1 = np.searchsorted(grid, hi, "right")
    counts = np.maximum(i1 - i0, 0)
    if int(counts.sum()) > MAX_ENVELOPE_LAYERS * grid.size + 100_000:
        raise ProfileFileError(name, f"the profile lies {counts.sum() / grid.size:.0f} times over itself on "
                               "average: its points run back and forth across the profile")
    seg = np.repeat(np.arange(len(lo)), counts)
    start = np.repeat(np.cumsum(counts) - counts, counts)
    idx = np.arange(counts.sum()) - start + i0[seg]
    gy = grid[idx]
    dy = y1[seg] - y0[seg]
    flat = np.abs(dy) < 1e-12
    t = np.where(flat, 0.0, (gy - y0[seg]) / np.where(flat, 1.0, dy))
    gz = z0[seg] + t * (z1[seg] - z0[seg])
    gz = np.where(flat, (np.minimum if lower else np.maximum)(z0[seg], z1[seg]), gz)
    out: FloatArray = np.full(grid.shape, np.inf if lower else -np.inf)
    (np.minimum if lower else np.maximum).at(out, idx, gz)
    if not np.all(np.isfinite(out)):  # a gap in y between points: interpolate across it
        ok = np.isfinite(out)
        out = np.interp(grid, grid[ok], out[ok])
    return out


def walk_down(y: FloatArray, z: FloatArray, itop: int, z_level: float, step: int
               ) -> tuple[float, IntArray] | None:
    """Walk along the profile from the top (point ``itop``) in the direction ``step`` (-1:
    decreasing point numbers) to where it first reaches z = z_level: (y there, interpolated on
    its segment; the points walked above z_level), None when it never does."""
    walk = np.arange(itop, -1, -1) if step < 0 else np.arange(itop, y.size)
    below = np.nonzero(z[walk] <= z_level)[0]
    if below.size == 0:
        return None
    k, j = int(walk[below[0]]), int(walk[below[0] - 1])  # j: the last point above z_level
    za, zb, ya, yb = z[k], z[j], y[k], y[j]
    return float(ya + (z_level - za) * (yb - ya) / (zb - za)), walk[:below[0]]


def gauge_point(y: FloatArray, z: FloatArray, itop: int, z_gauge: float) -> float | None:
    """Lateral position of the gauge point (EN 13848-1, track gauge): walking along the profile
    (in the order of its points) from the top of rail towards the gauge side, the innermost
    point -- the smallest y -- of the stretch from the top down to where the walk first
    reaches z = z_gauge (the gauge height below the top), that end point interpolated on its
    segment. For a gauge face that runs straight down, the innermost point is that end point;
    for a face that recedes below the head (overhanging or undercut, y not monotonic along the
    profile) it is the head's overhang above the gauge height. The gauge side is the walk whose
    end lies at y below the top's (towards decreasing point numbers first: the readers keep the
    points running from the gauge side); None when no walk reaches z_gauge there."""
    for step in (-1, 1):
        end = walk_down(y, z, itop, z_gauge, step)
        if end is None or end[0] >= y[itop]:
            continue  # no end, or this walk went down the field side
        y_end, above = end
        y_in = float(np.min(y[above]))
        return y_end if y_end <= y_in else y_in
    return None
