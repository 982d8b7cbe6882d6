"""Three-point Lagrange interpolation, eqs. (11)-(12) of the paper.

The paper interpolates every table (the S78 profile, Table 2 for the Hertz coefficients m and
n, Table 3 for Kalker's c11 and c22) with the Lagrange polynomial through three neighbouring
points. We take the three table points centred on the node nearest to x (at the table's ends,
the first or last three), so the interpolant is exact on quadratics and passes through every
node. Vectorised over x.
"""

from __future__ import annotations

import numpy as np


def lagrange3(x_nodes, y_nodes, x):
    """Interpolate ``y(x)`` through three table points, eq. (12).

    ``x_nodes`` must be strictly monotonic (increasing or decreasing), with at least three
    points. ``x`` may be any array; the result has its shape. No extrapolation guard: callers
    validate the range (the case validation does it for the profile, the contact module for
    Tables 2 and 3).
    """
    xn = np.asarray(x_nodes, dtype=float)
    yn = np.asarray(y_nodes, dtype=float)
    if xn.ndim != 1 or xn.shape != yn.shape or xn.size < 3:
        raise ValueError("lagrange3 needs two 1-D tables of the same length, at least 3 points")
    if xn[0] > xn[-1]:
        xn = xn[::-1]
        yn = yn[::-1]
    xq = np.asarray(x, dtype=float)
    # index of the nearest node, then the window [k-1, k, k+1] clipped to the table
    right = np.searchsorted(xn, xq)
    right = np.clip(right, 1, xn.size - 1)
    nearest = np.where(np.abs(xq - xn[right - 1]) <= np.abs(xn[right] - xq), right - 1, right)
    k = np.clip(nearest, 1, xn.size - 2)
    x1, x2, x3 = xn[k - 1], xn[k], xn[k + 1]
    y1, y2, y3 = yn[k - 1], yn[k], yn[k + 1]
    # eq. (12)
    return (
        (xq - x2) * (xq - x3) / ((x1 - x2) * (x1 - x3)) * y1
        + (xq - x1) * (xq - x3) / ((x2 - x1) * (x2 - x3)) * y2
        + (xq - x1) * (xq - x2) / ((x3 - x1) * (x3 - x2)) * y3
    )
