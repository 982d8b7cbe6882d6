"""Geometric placing of a two-axle vehicle in the curve, eqs. (2)-(4).

Lengths in metres. ``p`` is the polar distance of axle 1 (the distance from the leading axle
back to the pole), ``a`` the pitch.
"""

from __future__ import annotations

from typing import overload

from .arrays import FloatArray


def pole_offset_m(p: float | FloatArray, radius_m: float | FloatArray) -> float | FloatArray:
    """Distance y between the pole and the exterior rail, eq. (2): y = p^2 / (2R)."""
    return p * p / (2.0 * radius_m)


@overload
def approach_m(p: float, a_1i: float, radius_m: float) -> float: ...
@overload
def approach_m(p: FloatArray, a_1i: float | FloatArray, radius_m: float | FloatArray) -> FloatArray: ...
@overload
def approach_m(p: float | FloatArray, a_1i: float | FloatArray, radius_m: float | FloatArray) -> float | FloatArray: ...
def approach_m(p: float | FloatArray, a_1i: float | FloatArray, radius_m: float | FloatArray) -> float | FloatArray:
    """Approach q_Ai of axle i to the exterior rail, eq. (3): (a_1i/R)(p - a_1i/2)."""
    return a_1i / radius_m * (p - a_1i / 2.0)


@overload
def polar_distance_for_approach_m(q_ai: float, a_1i: float, radius_m: float) -> float: ...
@overload
def polar_distance_for_approach_m(q_ai: FloatArray, a_1i: float | FloatArray, radius_m: float | FloatArray
                                  ) -> FloatArray: ...
@overload
def polar_distance_for_approach_m(q_ai: float | FloatArray, a_1i: float | FloatArray, radius_m: float | FloatArray
                                  ) -> float | FloatArray: ...
def polar_distance_for_approach_m(q_ai: float | FloatArray, a_1i: float | FloatArray, radius_m: float | FloatArray
                                  ) -> float | FloatArray:
    """Polar distance for a given approach q_Ai, eq. (4): p = a_1i/2 + R q_Ai / a_1i."""
    return a_1i / 2.0 + radius_m * q_ai / a_1i


@overload
def rope_polar_distance_m(pitch_m: float) -> float: ...
@overload
def rope_polar_distance_m(pitch_m: FloatArray) -> FloatArray: ...
def rope_polar_distance_m(pitch_m: float | FloatArray) -> float | FloatArray:
    """p_c = a/2: both axles at the exterior rail (rope position)."""
    return pitch_m / 2.0


def secant_polar_distance_m(pitch_m: float | FloatArray, radius_m: float | FloatArray, clearance_m: float | FloatArray
                            ) -> float | FloatArray:
    """p_s = a/2 + R sigma / a: the rear axle at the interior rail (secant position), eq. (4)."""
    return polar_distance_for_approach_m(clearance_m, pitch_m, radius_m)
