"""The array layouts of the sweep's solves (``sweeping._solved``): a solve laid out with the
coupling ends on an axis of their own read as the end-major layout the results use (the ends
stacked on the coupling axis), and one index of an axis taken (one unloading of several, the
uniform curve beside the twisted track); applied to every array of an ``Equilibrium``."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import fields, replace
from typing import Any

import numpy as np
import numpy.typing as npt

from . import axle, equilibrium
from .axle_views import MappedAxle
from .equilibrium import StateNumbers


class EndMajor:
    """Arrays of the layout ([n_dir,] n_ends, n_couplings, *rest) as the end-major one
    ([n_dir,] n_ends * n_couplings, *rest) the solution reads (the ends stacked on the coupling
    axis); ``rest_ndim``: the number of the axes ``rest``. An array that does not reach the
    coupling axis stays as it is; one without the ends' axis gets it (the same for every end)."""

    def __init__(self, rest_ndim: int, n_ends: int) -> None:
        self.rest_ndim, self.n_ends = rest_ndim, n_ends

    def __call__(self, x: npt.ArrayLike) -> npt.NDArray[Any]:
        x = np.asarray(x)
        if x.ndim <= self.rest_ndim:  # no coupling axis
            return x
        if x.ndim == self.rest_ndim + 1:  # the coupling axis without the ends'
            x = x[None]
        k = x.ndim - self.rest_ndim - 2  # the ends' axis
        if x.shape[k] == 1 and x.shape[k + 1] == 1:
            return x.reshape(x.shape[:k] + (1,) + x.shape[k + 2:])
        if x.shape[k] != self.n_ends:
            x = np.broadcast_to(x, x.shape[:k] + (self.n_ends,) + x.shape[k + 1:])
        return x.reshape(x.shape[:k] + (-1,) + x.shape[k + 2:])

    def equilibrium(self, eq: equilibrium.Equilibrium) -> equilibrium.Equilibrium:
        """``eq`` with every array end-major (the axle states' fields when first read)."""
        return _mapped(eq, self, self._alternative)

    def _alternative(self, a: StateNumbers) -> StateNumbers | None:
        return replace(a, where=self(a.where))  # compact arrays over ``where`` in C order: unchanged


class Taken:
    """Arrays at index ``index`` of the axis ``axis`` (negative: from the last), the axis
    dropped; an array that does not reach it stays as it is, one of length 1 there gives its
    only entry."""

    def __init__(self, axis: int, index: int) -> None:
        self.axis, self.index = axis, index

    def __call__(self, x: npt.ArrayLike) -> npt.NDArray[Any]:
        x = np.asarray(x)
        if x.ndim < -self.axis:
            return x
        out: npt.NDArray[Any] = x.take(self.index if x.shape[self.axis] > 1 else 0, axis=self.axis)
        return out

    def equilibrium(self, eq: equilibrium.Equilibrium) -> equilibrium.Equilibrium:
        """``eq`` at the index (the axle states' fields when first read; an alternative state's
        numbers, compact over its points in C order, those of the points at the index)."""
        return _mapped(eq, self, self._alternative)

    def _alternative(self, a: StateNumbers) -> StateNumbers | None:
        at = np.nonzero(a.where)[a.where.ndim + self.axis] == self.index
        if not np.any(at):
            return None
        return replace(a, where=self(a.where), **{g.name: getattr(a, g.name)[at] for g in fields(a)
                                                  if g.name not in ("configuration", "where")})


def _mapped(eq: equilibrium.Equilibrium, fn: Callable[[npt.ArrayLike], npt.NDArray[Any]],
            alternative: Callable[[StateNumbers], StateNumbers | None]
            ) -> equilibrium.Equilibrium:
    """``eq`` with ``fn`` of every array (the axle states' fields when first read) and each
    alternative state as ``alternative`` gives it (None: not among the points kept)."""
    values: dict[str, Any] = {}
    for f in fields(equilibrium.Equilibrium):
        v = getattr(eq, f.name)
        if isinstance(v, axle.AxleState):
            values[f.name] = MappedAxle(v, fn)
        elif f.name == "alternatives":
            values[f.name] = tuple(m for m in map(alternative, v) if m is not None)
        else:
            values[f.name] = fn(v)
    return equilibrium.Equilibrium(**values)
