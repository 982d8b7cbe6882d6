"""Three-point Lagrange interpolation, eqs. (11)-(12) of the paper.

The paper interpolates every table (the S78 profile, Table 2 for the Hertz coefficients m and
n, Table 3 for Kalker's c11 and c22) with the Lagrange polynomial through three neighbouring
points. We take the three table points centred on the node nearest to x (at the table's ends,
the first or last three), so the interpolant is exact on quadratics and passes through every
node. Vectorised over x.

Speed: the polynomial of eq. (12) through a window (x1, x2, x3) is written once per window in
the form y2 + b (x - x2) + c (x - x2)^2 (the same polynomial, expanded about the middle node),
so an evaluation is one search and two multiply-adds.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np


@lru_cache(maxsize=64)
def _windows(x_nodes: tuple, y_nodes: tuple):
    xn = np.asarray(x_nodes, dtype=float)
    yn = np.asarray(y_nodes, dtype=float)
    if xn.ndim != 1 or xn.shape != yn.shape or xn.size < 3:
        raise ValueError("lagrange3 needs two 1-D tables of the same length, at least 3 points")
    if xn[0] > xn[-1]:
        xn, yn = xn[::-1], yn[::-1]
    if np.any(np.diff(xn) <= 0):
        raise ValueError("lagrange3 needs strictly monotonic nodes")
    # window k uses nodes k-1, k, k+1 (k = 1 .. n-2)
    x1, x2, x3 = xn[:-2], xn[1:-1], xn[2:]
    y1, y2, y3 = yn[:-2], yn[1:-1], yn[2:]
    # eq. (12) expanded about x2: divided differences
    d12 = (y2 - y1) / (x2 - x1)
    d23 = (y3 - y2) / (x3 - x2)
    c = (d23 - d12) / (x3 - x1)
    b = d12 + c * (x2 - x1)
    mids = 0.5 * (xn[:-1] + xn[1:])  # nearest node of x: searchsorted over the midpoints
    return mids, x2.copy(), y2.copy(), b, c


def lagrange3(x_nodes, y_nodes, x):
    """Interpolate ``y(x)`` through three table points, eq. (12).

    ``x_nodes`` must be strictly monotonic (increasing or decreasing), with at least three
    points. ``x`` may be any array; the result has its shape. No extrapolation guard: callers
    validate the range (the case validation does it for the profile and for Tables 2 and 3).
    """
    mids, x2, y2, b, c = _windows(tuple(map(float, x_nodes)), tuple(map(float, y_nodes)))
    xq = np.asarray(x, dtype=float)
    nearest = np.searchsorted(mids, xq)  # index of the nearest node
    k = np.clip(nearest - 1, 0, x2.size - 1)  # window centred on it, clipped at the ends
    dx = xq - x2[k]
    return y2[k] + dx * (b[k] + dx * c[k])
