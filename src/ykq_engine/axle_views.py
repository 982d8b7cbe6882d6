"""Views of axle states (``axle.AxleState``) over the points of a solve: one node of several,
field by field the one or the other state (built when first read, patched in place), a state
scattered into another, and a state whose fields are a function of another's (built when first
read): the equilibrium's and the sweep's bookkeeping, no physics."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from .arrays import BoolArray, FloatArray
from .axle import AXLE_FIELDS, AxleState


def first_node(ax: AxleState) -> AxleState:
    """The axle state of the first node of ``ax`` (a leading axis of nodes)."""
    return AxleState(*(getattr(ax, name)[0] for name in AXLE_FIELDS))


def select(mask: BoolArray, a: AxleState, b: AxleState, shape: tuple[int, ...]) -> AxleState:
    """Field by field: ``a`` where mask, else ``b`` (new arrays of the full shape: ``mask`` has
    it, np.where broadcasts the fields to it)."""
    return AxleState(*(np.where(mask, getattr(a, name), getattr(b, name)) for name in AXLE_FIELDS))


class SelectedAxle(AxleState):
    """The AxleState ``np.where(mask, a, b)`` field by field (full shape: ``mask``'s), with the
    points of later ``patch`` calls replaced; each field is built when first read (a study reads
    only the lateral creep forces). Not for ``dataclasses.replace``."""

    def __init__(self, mask: BoolArray, a: AxleState, b: AxleState) -> None:  # noqa: D107 - no dataclass __init__
        object.__setattr__(self, "_source", (mask, a, b))
        object.__setattr__(self, "_patches", [])

    def __getattr__(self, name: str) -> FloatArray:  # a field not built yet
        if name not in AXLE_FIELDS:
            raise AttributeError(name)
        mask, a, b = self.__dict__["_source"]
        x: FloatArray = np.where(mask, getattr(a, name), getattr(b, name))
        for sel, values in self.__dict__["_patches"]:
            x[sel] = values[name]
        object.__setattr__(self, name, x)
        return x

    def patch(self, mask: BoolArray, part: AxleState | dict[str, FloatArray]) -> None:
        """The points of ``mask`` take the values of ``part`` (an AxleState or a dict of fields)."""
        values = {n: (part[n] if isinstance(part, dict) else getattr(part, n)) for n in AXLE_FIELDS}
        built = self.__dict__
        for name in AXLE_FIELDS:
            if name in built:
                built[name][mask] = values[name]
        self.__dict__["_patches"].append((mask, {n: v for n, v in values.items() if n not in built}))


def scatter(full: AxleState, mask: BoolArray, part: AxleState) -> AxleState:
    """``full`` with the points of ``mask`` replaced by ``part`` (in place on full's arrays)."""
    for name in AXLE_FIELDS:
        getattr(full, name)[mask] = getattr(part, name)
    return full


class MappedAxle(AxleState):
    """The AxleState whose fields are ``fn`` of another one's, each built when first read. Not
    for ``dataclasses.replace``."""

    def __init__(self, source: AxleState, fn: Callable[[npt.ArrayLike], FloatArray]) -> None:  # noqa: D107
        object.__setattr__(self, "_mapped", (source, fn))

    def __getattr__(self, name: str) -> FloatArray:  # a field not built yet
        if name not in AXLE_FIELDS:
            raise AttributeError(name)
        source, fn = self.__dict__["_mapped"]
        x: FloatArray = fn(getattr(source, name))
        object.__setattr__(self, name, x)
        return x
