"""The bisection of the equilibrium's roots (docs/method.md, "Contact states"): elementwise
over arrays, each element on its own bracket, so that a point's root never depends on the other
points solved with it (a chunk, a grid, a one-point study)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt

from .arrays import FloatArray, FloatLike


def halvings(width: FloatArray, tol: float) -> npt.NDArray[np.integer[Any]]:
    """Per element, the number of halvings that bring a bracket of ``width`` to ``tol`` or less:
    ceil(log2(width / tol)), at least 1 (also for a non-finite width). Exact: from np.frexp
    (x = m 2^e, 0.5 <= m < 1), not from a rounded log2."""
    m, e = np.frexp(np.maximum(width, tol) / tol)
    n = np.maximum(1, e - (m == 0.5))
    return np.where(np.isfinite(width), n, 1)


def bisect(fn: Callable[[FloatArray], FloatArray], lo: FloatLike, hi: FloatLike, tol: float) -> FloatArray:
    """x in [lo, hi] (arrays) where fn changes sign from > 0 (at lo) to <= 0 (at hi), to tol.
    Each element halves its own bracket ``halvings(hi - lo, tol)`` times and is then frozen
    while the wider brackets go on, so its result depends on its own bracket only, never on the
    other points solved with it (a chunk, a grid, a one-point study)."""
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    n = halvings(hi - lo, tol)
    n_min, n_max = (int(np.min(n)), int(np.max(n))) if n.size else (0, 0)
    for k in range(n_max):
        mid = 0.5 * (lo + hi)
        right = fn(mid) > 0.0  # root beyond mid
        if k < n_min:  # every element has halvings left
            lo = np.where(right, mid, lo)
            hi = np.where(right, hi, mid)
        else:  # the elements done keep their bracket
            going = k < n
            lo = np.where(going & right, mid, lo)
            hi = np.where(going & ~right, mid, hi)
    root: FloatArray = 0.5 * (lo + hi)
    return root
