"""The radius x speed heat map of a study (docs/study.md, "Radius x speed map"): Y/Q flange
of every coupling case over (radius, speed), ``sweep_grid`` in steps of radii (the step
protocol of ``studies.run``), and the grid of a study's map.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np
import numpy.typing as npt

from .. import track
from ..arrays import BoolArray, FloatArray
from ..case import Case, CaseError
from ..derived import VMAX_MATCH_KMH, curve
from ..problems import BEYOND_TABLE1, Problem
from ..sweeping import GridResult, sweep_grid
from .run import CHUNK_POINTS, Steps, drain
from .study import RADIUS_KEY, Axis, Study, check_study


def radius_speed_map(case: Case, radii_m: npt.ArrayLike, speeds_kmh: npt.ArrayLike) -> GridResult:
    """Y/Q flange of every coupling case over (radius, speed) for the heat map: ``sweep_grid``
    over chunks of radii of about ``CHUNK_POINTS`` (coupling case, radius, speed) points (cant
    and over-widening follow the radius; a point's numbers do not depend on its chunk, and
    chunks keep the temporaries small: a 1000 x 1000 map in 0.8 s instead of 1.7 s in one
    call). Points beyond V_max(R) or without a single admissible contact state are False in
    ``admissible``; radii are checked as a study's (CaseError naming track.radius_m)."""
    per_radius = max(1, np.asarray(speeds_kmh).size * sum(c.enabled for c in case.couplings))
    return drain(radius_speed_map_steps(case, radii_m, speeds_kmh, chunk_radii=max(1, CHUNK_POINTS // per_radius)))


#: radii per step of ``radius_speed_map_steps`` (200 speeds x 4 cases: about 10 ms a step)
MAP_CHUNK_RADII = 20
#: GridResult fields along the radius: axis 0 (per radius), axis 1 (per case and radius)
_GRID_PER_RADIUS = ("radius_m", "vmax_kmh", "admissible")
_GRID_PER_CASE_RADIUS = ("Y1_kN", "Y_over_Q", "position", "YQ_flange", "state_admissible", "configuration",
                         "C_T_mm", "F_buffer_kN", "M_TLC_kNm", "F_c_kN")


def radius_speed_map_steps(case: Case, radii_m: npt.ArrayLike, speeds_kmh: npt.ArrayLike,
                           chunk_radii: int = MAP_CHUNK_RADII) -> Steps[GridResult]:
    """``radius_speed_map`` as a generator (``study_steps``' protocol): ``sweep_grid`` over
    ``chunk_radii`` radii a step, the parts joined along the radius; returns the GridResult."""
    r = np.asarray(radii_m, dtype=float).ravel()
    check_study(Study(case, (Axis(RADIUS_KEY, float(r.min()), float(r.max()), 1),)))
    if np.any(~np.isfinite(track.overwidening_mm(r))) and case.track.overwidening_mm is None:
        raise CaseError([Problem(RADIUS_KEY, float(r.max()), track.TABLE1_RADIUS_PROBLEM, BEYOND_TABLE1)])
    n = max(1, int(chunk_radii))
    parts: list[GridResult] = []
    total = -(-r.size // n)
    for k in range(total):
        parts.append(sweep_grid(case, r[k * n:(k + 1) * n], speeds_kmh))
        yield k + 1, total
    if len(parts) == 1:
        return parts[0]
    def join(name: str, axis: int) -> npt.NDArray[Any]:
        return np.concatenate([getattr(p, name) for p in parts], axis=axis)
    joined: dict[str, Any] = {name: join(name, 0) for name in _GRID_PER_RADIUS}
    joined.update({name: join(name, 1) for name in _GRID_PER_CASE_RADIUS})
    return replace(parts[0], **joined)


def case_admissible(grid: GridResult, k: int) -> BoolArray:
    """(radii, speeds) mask of the points where coupling case ``k`` (its row in the grid) has a
    result the model stands behind: V <= V_max(R) and an admissible contact state of
    that case (``GridResult.admissible`` asks it of every case at once)."""
    within = grid.speed_kmh[None, :] <= grid.vmax_kmh[:, None] + VMAX_MATCH_KMH
    out: BoolArray = grid.state_admissible[k] & within
    return out


#: the heat map's grid (``heat_map_axes``)
MAP_RADII = MAP_SPEEDS = 200
MAP_RADIUS_RANGE_M = (100.0, 350.0)  # Table 1's radii


def heat_map_axes(study: Study) -> tuple[FloatArray, FloatArray]:
    """The radii and speeds of a study's heat map: the study's radius range when it sweeps the
    radius (over more than one radius), else Table 1's (within Table 1 unless the case gives
    S), ``MAP_RADII`` of them; ``MAP_SPEEDS`` speeds from 0 to the largest V_max over them."""
    case = study.case
    r_axis = next((a for a in study.axes if a.key == RADIUS_KEY and a.count > 1 and a.start != a.stop), None)
    lo, hi = (min(r_axis.start, r_axis.stop), max(r_axis.start, r_axis.stop)) if r_axis else MAP_RADIUS_RANGE_M
    if case.track.overwidening_mm is None:
        lo, hi = max(lo, MAP_RADIUS_RANGE_M[0]), min(hi, MAP_RADIUS_RANGE_M[1])
    radii = np.linspace(lo, hi, MAP_RADII)
    vmax = float(np.max(curve(case, radii).vmax_kmh))
    return radii, np.linspace(0.0, vmax, MAP_SPEEDS)
