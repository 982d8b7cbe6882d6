"""A study's run (``studies.study.Study``, docs/study.md): the worst Y/Q, |sum Y| and Y1 over the
speeds at every study point, computed in steps.

How it is vectorised (no Python loop over speeds, and none over radii or coupling values):

* ``track.radius_m``: every radius at once. The speed grid differs per radius (V_max(R)), so
  the speeds are a (radii x speeds) array, padded with each radius's last speed (a repeated
  speed changes no maximum); cant, over-widening, clearance and p_s follow the radius as in
  ``sweep_grid`` (``derived.curve``).
* ``coupling[n].force_kN`` / ``bg_m`` / ``compression_mm``: a coupling case enters the
  equilibrium only through its moment (eq. 19), one row of the leading "coupling case" axis,
  so every value of the swept input is one more row in the same call.
* any other key changes derived values (Q0, V_max, the wind, the creep constants) that the
  equilibrium model holds as scalars: one vectorised solve (all coupling cases x speeds, and
  the radii or coupling values of a second swept input) per value, in a loop over the values.

Large studies run in chunks of about ``CHUNK_POINTS`` (coupling case, radius, speed) points;
``progress`` (``done, total -> bool``) is called after each, and returning False stops the
study (``StudyCancelled``). ``study_steps`` is the same as a generator of the chunks, which the
GUI runs one at a time between its events.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Generator
from dataclasses import replace
from typing import Any, TypeVar

import numpy as np
import numpy.typing as npt

from .. import twist, wheel_forces
from ..arrays import BoolArray, FloatArray, IntArray
from ..case import _MISSING, Case, CaseError, CouplingCase, parse_coupling_key
from ..coupling import loads as coupling
from ..derived import VMAX_MATCH_KMH, Curve, Derived, curve
from ..limits import limit_values
from ..problems import CROSS_FIELD, Problem
from ..sweeping import _solve_grid
from ..validation import check_and_derive
from .study import RADIUS_KEY, Study, StudyCase, StudyResult, at_value, check_study, crossings

#: the coupling-case fields a study can sweep in one call (they enter through eq. (19) only)
COUPLING_VECTOR_FIELDS = ("force_kN", "bg_m", "compression_mm")
#: (radius, speed) points solved per chunk (memory and the cancel / progress granularity)
CHUNK_POINTS = 100_000

Progress = Callable[[int, int], bool]
#: a study's steps (``study_steps``, ``studies.maps.radius_speed_map_steps``): (done, total)
#: after each, the result when they end
_Result = TypeVar("_Result")
Steps = Generator[tuple[int, int], None, _Result]


class StudyCancelled(Exception):
    """The progress callback asked the study to stop."""


def _speed_rows(case: Case, vmax: FloatArray) -> tuple[FloatArray, BoolArray]:
    """The case's speed grid at each V_max (``derived.speeds_kmh``), as rows of one array
    padded with each row's last speed, and the mask of the real (unpadded) entries."""
    sp = case.speed
    vmax = np.asarray(vmax, dtype=float).ravel()
    n = np.where(vmax >= sp.first_kmh, np.floor((vmax - sp.first_kmh) / sp.step_kmh + 1e-9).astype(int) + 1, 0)
    grid = sp.first_kmh + sp.step_kmh * np.arange(max(int(n.max()), 1))
    real = np.arange(grid.size)[None, :] < n[:, None]
    rows = np.where(real, grid[None, :], np.nan)
    if sp.include_vmax:
        last = np.where(n > 0, sp.first_kmh + sp.step_kmh * (n - 1), -np.inf)
        add = vmax - last > VMAX_MATCH_KMH
        rows = np.concatenate((rows, np.full((vmax.size, 1), np.nan)), axis=1)
        real = np.concatenate((real, np.zeros((vmax.size, 1), dtype=bool)), axis=1)
        rows[add, n[add]] = vmax[add]
        real[add, n[add]] = True
    last_real = np.nanmax(np.where(real, rows, -np.inf), axis=1)
    rows = np.where(real, rows, last_real[:, None])
    return rows, real


def _worst(x: FloatArray, ok: BoolArray, speeds: FloatArray,
           absolute: bool = False) -> tuple[FloatArray, FloatArray, IntArray]:
    """(value, speed, index) of the largest x (|x| with ``absolute``) over axis -1 where ok."""
    key = np.where(ok & np.isfinite(x), np.abs(x) if absolute else x, -np.inf)
    k = np.argmax(key, axis=-1)[..., None]
    found = np.take_along_axis(key, k, axis=-1)[..., 0] > -np.inf
    value = np.where(found, np.take_along_axis(x, k, axis=-1)[..., 0], np.nan)
    speed = np.where(found, np.take_along_axis(np.broadcast_to(speeds, x.shape), k, axis=-1)[..., 0], np.nan)
    return value, speed, k[..., 0]


def _block(case: Case, d: Derived, radii: FloatArray | None,
           cvar: tuple[int, str, FloatArray] | None) -> dict[str, npt.NDArray[Any]]:
    """The worst values of every enabled coupling case for one vectorised block: arrays of
    shape (n_enabled, n_radii, n_coupling_values) (1 where the block does not vary it).
    ``cvar`` = (0-based coupling index, field name, values) or None."""
    enabled = [i for i, c in enumerate(case.couplings) if c.enabled]
    r = np.array([case.track.radius_m]) if radii is None else np.asarray(radii, dtype=float)
    n_cv = 1
    couplings = [case.couplings[i] for i in enabled]
    vary_row = None
    if cvar is not None:
        index, name, values = cvar
        n_cv = len(values)
        if index in enabled:
            vary_row = enabled.index(index)
            # the swept coupling case as Case.set makes it (a typed F_TLC of a case whose forces
            # come from the geometry is the one used: force_from becomes "entered"), each value
            base = case.set(f"coupling[{index + 1}].{name}", float(values[0])).couplings[index]
            couplings = [c for i, c in zip(enabled, couplings, strict=True) if i != index] + \
                [replace(base, **{name: float(v)}) for v in values]  # type: ignore[arg-type]  # a numeric field
    at = curve(case, r.reshape(-1, 1))
    vmax = np.broadcast_to(at.vmax_kmh, (r.size, 1)).ravel()
    speeds, real = _speed_rows(case, vmax)
    with np.errstate(invalid="ignore", divide="ignore"):
        sol = _solve_grid(case, d, couplings, speeds, at, coupling.loads(case, r.reshape(-1, 1), couplings))
    shape = (len(couplings),) + speeds.shape
    ok = np.broadcast_to(sol.admissible, shape)
    out: dict[str, npt.NDArray[Any]] = {}
    yq = np.broadcast_to(sol.yq_flange, shape)
    out["YQ_flange"], out["YQ_flange_speed_kmh"], k = _worst(yq, ok, speeds)
    wheel = np.broadcast_to(sol.yq_flange_wheel, shape)
    out["YQ_flange_wheel"] = np.take_along_axis(wheel, k[..., None], axis=-1)[..., 0]
    s = np.broadcast_to(sol.sum_y_abs, (2,) + shape)
    axle2 = s[1] > s[0]
    s_max = np.where(axle2, s[1], s[0])
    out["SumY_abs_kN"], out["SumY_speed_kmh"], k = _worst(s_max, ok, speeds)
    out["SumY_axle"] = np.take_along_axis(np.where(axle2, 2, 1), k[..., None], axis=-1)[..., 0]
    out["Y1_kN"], out["Y1_speed_kmh"], _ = _worst(np.broadcast_to(sol.eq.Y1_kN, shape), ok, speeds, absolute=True)
    bad = ~ok & real
    out["n_not_admissible"] = bad.sum(axis=-1)
    out.update(_twist_block(case, d, couplings, speeds, real, at, r, shape))
    # (n_rows, n_radii) -> (n_enabled, n_radii, n_cv)
    for name, x in out.items():
        if cvar is None:
            out[name] = x[:, :, None]
        elif vary_row is None:  # the swept coupling case is not enabled: nothing varies
            out[name] = np.repeat(x[:, :, None], n_cv, axis=2)
        else:
            fixed = x[:len(enabled) - 1]
            swept = x[len(enabled) - 1:].T[None]  # (1, n_radii, n_cv)
            full = np.repeat(fixed[:, :, None], n_cv, axis=2)
            out[name] = np.concatenate((full[:vary_row], swept, full[vary_row:]), axis=0)
    return out


#: the twisted track's worst values of ``_block`` (NaN where twist.enabled is off)
_TWIST_NAMES = ("YQ_flange_twist", "YQ_flange_twist_speed_kmh", "dQ_Q0_twist", "n_not_admissible_twist")


def _twist_block(case: Case, d: Derived, couplings: list[CouplingCase], speeds: FloatArray, real: BoolArray, at: Curve,
                 r: FloatArray, shape: tuple[int, ...]) -> dict[str, npt.NDArray[Any]]:
    """The twisted track's worst values of one block (docs/method.md, "Twisted track"), as
    ``sweeping._twisted`` computes them per speed: a second equilibrium with the twist's wheel
    loads (T3), (T4); the flanging-wheel Y/Q over its admissible speeds, the unloading (T5) over
    every speed (as ``assessment.assess_case``)."""
    if not case.twist.enabled:
        nan = np.full(shape[:-1], np.nan)
        return {"YQ_flange_twist": nan, "YQ_flange_twist_speed_kmh": nan.copy(), "dQ_Q0_twist": nan.copy(),
                "n_not_admissible_twist": np.zeros(shape[:-1], int)}
    with np.errstate(invalid="ignore", divide="ignore"):
        sol = _solve_grid(case, d, couplings, speeds, at, coupling.loads(case, r.reshape(-1, 1), couplings),
                          twist.unloading_kN(case))
    ok = np.broadcast_to(sol.admissible, shape)
    out: dict[str, npt.NDArray[Any]] = {}
    out["YQ_flange_twist"], out["YQ_flange_twist_speed_kmh"], _ = _worst(np.broadcast_to(sol.yq_flange, shape),
                                                                         ok, speeds)
    q_e1 = np.asarray(sol._q_e)  # axle 1's exterior wheel in every wind direction computed (T3)
    if sol.n_dir > 1:  # the smaller load of the two wind directions (as sweeping._twisted)
        q_e1 = np.min(np.broadcast_to(q_e1, (sol.n_dir,) + np.shape(q_e1)[1:]), axis=0)
    q0 = d.wheel_load_kN
    unloading = np.broadcast_to((q0 - np.asarray(sol._first_end(q_e1))) / q0, shape)  # (T5)
    out["dQ_Q0_twist"] = np.max(np.where(real, unloading, -np.inf), axis=-1)
    out["n_not_admissible_twist"] = (~ok & real).sum(axis=-1)
    return out


def _kind(key: str) -> str:
    if key == RADIUS_KEY:
        return "radius"
    ck = parse_coupling_key(key)
    if ck is not None and ck[1] in COUPLING_VECTOR_FIELDS:
        return "coupling"
    return "case"


def run_study(study: Study, progress: Progress | None = None, chunk_points: int | None = None) -> StudyResult:
    """The study's worst values per coupling case and point (module docstring). CaseError
    naming the key for a bad key or range; StudyCancelled when ``progress`` returns False."""
    return drain(study_steps(study, chunk_points), progress)


def drain(steps: Steps[_Result], progress: Progress | None = None) -> _Result:
    """Run a step generator (``study_steps``, ``studies.maps.radius_speed_map_steps``) to its end
    and return its result; ``progress(done, total)`` after each step, False stops it
    (StudyCancelled)."""
    while True:
        try:
            done, total = next(steps)
        except StopIteration as stop:
            result: _Result = stop.value  # the generator's return value (StopIteration.value: Any)
            return result
        if progress is not None and progress(done, total) is False:
            steps.close()
            raise StudyCancelled()


def study_steps(study: Study, chunk_points: int | None = None) -> Steps[StudyResult]:
    """``run_study`` as a generator: yields (done, total) after each chunk of about
    ``chunk_points`` (default ``CHUNK_POINTS``) (coupling case, radius, speed) points or each value of a looped key, and
    returns the StudyResult (``drain``). The GUI runs one step at a time between its events, so
    a study never holds the window for longer than one step; closing the generator cancels it."""
    check_study(study)
    case = study.case
    axes = study.axes
    values = tuple(a.values for a in axes)
    kinds = [_kind(a.key) for a in axes]
    if len(axes) == 2 and kinds[0] == kinds[1] == "coupling":
        kinds[1] = "case"  # two coupling fields: one vectorised, the other looped
    if len(axes) == 2 and kinds[0] == kinds[1] == "radius":  # pragma: no cover - refused as swept twice
        raise CaseError([Problem(RADIUS_KEY, _MISSING, "is swept twice", CROSS_FIELD)])
    loop = [j for j, k in enumerate(kinds) if k == "case"]
    radius_axis = next((j for j, k in enumerate(kinds) if k == "radius"), None)
    coupling_axis = next((j for j, k in enumerate(kinds) if k == "coupling"), None)
    enabled = [(i + 1, c) for i, c in enumerate(case.couplings) if c.enabled]
    # outer loop: the study points of the looped keys (product), as index tuples
    loop_points = list(np.ndindex(*(axes[j].count for j in loop))) if loop else [()]
    radii = values[radius_axis] if radius_axis is not None else None
    n_r = radii.size if radii is not None else 1
    # chunks of about CHUNK_POINTS (coupling case, radius, speed) points, a coupling value being
    # one more coupling case: several radii a chunk, or, when one radius with all the coupling
    # values is more than a chunk, one radius and a slice of the coupling values
    n_cv = axes[coupling_axis].count if coupling_axis is not None else 1
    budget = int(CHUNK_POINTS if chunk_points is None else chunk_points)
    per_value = max(1, int(math.ceil(_n_speeds_estimate(case, radii) * len(enabled))))
    if coupling_axis is not None and per_value * n_cv > budget:
        r_step, cv_step = 1, max(1, budget // per_value)
    else:
        r_step, cv_step = max(1, budget // (per_value * n_cv)), n_cv
    chunks = [(slice(a, min(a + r_step, n_r)), slice(b, min(b + cv_step, n_cv)))
              for a in range(0, n_r, r_step) for b in range(0, n_cv, cv_step)]
    total, done = len(loop_points) * len(chunks), 0
    shape = study.shape
    names = ("YQ_flange", "YQ_flange_speed_kmh", "YQ_flange_wheel", "SumY_abs_kN", "SumY_speed_kmh",
             "SumY_axle", "Y1_kN", "Y1_speed_kmh", "n_not_admissible") + _TWIST_NAMES
    full = {n: np.zeros((len(enabled),) + shape, dtype=int if n in ("YQ_flange_wheel", "SumY_axle",
                                                                  "n_not_admissible", "n_not_admissible_twist")
                        else float)
            for n in names}
    lim = np.zeros((5,) + shape)  # Nadal, limits.yq_limit, Prud'homme, the twisted track's Y/Q and dQ/Q0
    for lp in loop_points:
        c = case
        for j, i in zip(loop, lp, strict=True):
            c = at_value(c, axes[j].key, values[j][i])
        d = check_and_derive(c)
        limits = tuple(limit_values(c, d)) + (
            (twist.yq_limit(c, d), c.twist.unloading_limit) if c.twist.enabled else (math.nan, math.nan))
        ck = parse_coupling_key(axes[coupling_axis].key) if coupling_axis is not None else None
        for ch, cv in chunks:
            cvar = (ck[0], ck[1], values[coupling_axis][cv]) if ck is not None and coupling_axis is not None else None
            block = _block(c, d, radii[ch] if radii is not None else None, cvar)
            # block axes (cases, radii, coupling values) -> the study's axes
            idx: list[Any] = [slice(None)] * (1 + len(axes))
            for j, i in zip(loop, lp, strict=True):
                idx[1 + j] = i
            if radius_axis is not None:
                idx[1 + radius_axis] = ch
            if coupling_axis is not None:
                idx[1 + coupling_axis] = cv
            for name, x in block.items():
                if coupling_axis is None:
                    x = x[:, :, 0]
                if radius_axis is None:
                    x = x[:, 0]
                if radius_axis is not None and coupling_axis is not None and coupling_axis < radius_axis:
                    x = x.transpose(0, 2, 1)
                full[name][tuple(idx)] = x
            target = lim[tuple(idx)]
            target[...] = np.reshape(limits, (5,) + (1,) * (target.ndim - 1))
            done += 1
            yield done, total
    nadal, yq_lim, prud, yq_twist_lim, unloading_lim = lim
    cases = []
    for k, (number, cc) in enumerate(enabled):
        f = {n: x[k] for n, x in full.items()}
        cases.append(StudyCase(
            number=number, label=cc.label, YQ_flange=f["YQ_flange"], YQ_flange_speed_kmh=f["YQ_flange_speed_kmh"],
            YQ_flange_wheel=wheel_forces.WHEEL_NAMES[f["YQ_flange_wheel"]], SumY_abs_kN=f["SumY_abs_kN"],
            SumY_speed_kmh=f["SumY_speed_kmh"], SumY_axle=f["SumY_axle"], Y1_kN=f["Y1_kN"],
            Y1_speed_kmh=f["Y1_speed_kmh"], all_admissible=f["n_not_admissible"] == 0,
            n_not_admissible=f["n_not_admissible"], margin_nadal=nadal - f["YQ_flange"],
            margin_yq_limit=yq_lim - f["YQ_flange"], margin_prudhomme_kN=prud - f["SumY_abs_kN"],
            YQ_flange_twist=f["YQ_flange_twist"], YQ_flange_twist_speed_kmh=f["YQ_flange_twist_speed_kmh"],
            dQ_Q0_twist=f["dQ_Q0_twist"], margin_yq_twist=yq_twist_lim - f["YQ_flange_twist"],
            margin_unloading_twist=unloading_lim - f["dQ_Q0_twist"],
            n_not_admissible_twist=f["n_not_admissible_twist"]))
    result = StudyResult(study, values, cases, nadal, yq_lim, prud, yq_twist_limit=yq_twist_lim,
                         unloading_limit=unloading_lim)
    if len(axes) == 1:
        result = replace(result, crossings=crossings(result))
    return result


def _n_speeds_estimate(case: Case, radii: FloatArray | None) -> float:
    """Speeds per radius of the largest V_max of the study (for the chunk size)."""
    r = np.array([case.track.radius_m]) if radii is None else np.asarray(radii)
    vmax = float(np.max(curve(case, r).vmax_kmh))
    return max(1.0, (vmax - case.speed.first_kmh) / case.speed.step_kmh + 2)
