"""Buffing/draw-gear forces of the coupling cases: eq. (19), the ERRI B36 RP 32 presets, and the
forces a coupling case puts on the wagon at a curve radius (entered or from the coupling
geometry; one end or both ends).

M_TLC = BG F_TLC [kN m]: the draw-gear traction and the buffer compression of the coupled
vehicles, equal and opposite, act at the distance BG from each other.

The paper gives C_T and F for the three tightening cases; it does not print BG. The BG values
here are calibrated from Table 4 (with dY1 = BG F / a, a = 9 m, the offsets of cases 2-4 over
case 1 are 4.697, 9.394 and 14.091 kN, exactly 1:2:3). See docs/validation.md.

``loads(case, radius_m)`` gives, per coupling case, C_T, F, BG, the one-end couple M_TLC and
what enters the equilibrium (eqs. 20-22): the yaw moment and the lateral force at the body centre
(docs/method.md, "Coupling forces: entered or from the geometry; one end or both ends").
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING, overload

import numpy as np
import numpy.typing as npt

from ..arrays import BoolArray, FloatArray, FloatLike
from . import geometry as cg

if TYPE_CHECKING:
    from ..case import Case, CouplingCase


@dataclass(frozen=True)
class ScrewPreset:
    key: str
    label: str
    compression_mm: float  # C_T
    force_kN: float  # F_TLC
    bg_m: float
    tightening: str = "none"  # the screw tightening level (coupling.geometry.TIGHTENING_LEVELS)


#: case 1 of the paper: no buffing/draw-gear moment
WITHOUT_MOMENT = ScrewPreset("without", "without buffing/draw-gear moment", 0.0, 0.0, 0.0)

#: ERRI B36 RP 32 presets, in the paper's order of Table 4 (cases 2, 3, 4)
B36_PRESETS = (
    ScrewPreset("b36_none", "no initial screw tightening", 36.0, 80.0, 0.5284, "none"),
    ScrewPreset("b36_half", "screw initially half tightened", 48.0, 140.0, 0.6039, "half"),
    ScrewPreset("b36_full", "maximum initial screw tightening", 59.0, 200.0, 0.6341, "full"),
)

PRESETS = {p.key: p for p in (WITHOUT_MOMENT, *B36_PRESETS)}

#: where a coupling case's F_TLC (and C_T) come from
FORCE_SOURCES = ("entered", "geometry")
#: where the coupling forces act on the wagon (``method.coupling_model``; docs/method.md,
#: "Coupling end"): one end angled against its neighbour (front: a curve entry, the paper's
#: sign; rear: a curve exit, the couple reversed), both ends (a uniform curve), or worst: all
#: three computed, each assessed output the worse
FRONT_END, REAR_END, BOTH_ENDS, WORST = "front_end", "rear_end", "both_ends", "worst"
COUPLING_MODELS = (WORST, FRONT_END, REAR_END, BOTH_ENDS)
#: the ends computed for each model; the first gives Table 4's columns (the reported state)
ENDS = {WORST: (FRONT_END, REAR_END, BOTH_ENDS), FRONT_END: (FRONT_END,), REAR_END: (REAR_END,),
        BOTH_ENDS: (BOTH_ENDS,)}
#: names of older files: "one_end" was the only one-end model of version 0.1, written into every
#: file it saved, not a choice of the curve entry: such a file is read as the worst of the ends
LEGACY_MODELS = {"one_end": WORST}
END_TEXT = {FRONT_END: "front end angled (curve entry)", REAR_END: "rear end angled (curve exit)",
            BOTH_ENDS: "both ends (uniform curve)"}


@overload
def moment_kNm(bg_m: float, force_kN: float) -> float: ...
@overload
def moment_kNm(bg_m: FloatArray, force_kN: FloatArray) -> FloatArray: ...
@overload
def moment_kNm(bg_m: float | FloatArray, force_kN: float | FloatArray) -> float | FloatArray: ...
def moment_kNm(bg_m: float | FloatArray, force_kN: float | FloatArray) -> float | FloatArray:
    """M_TLC = BG F_TLC, eq. (19)."""
    return bg_m * force_kN


@dataclass(frozen=True)
class CouplingLoads:
    """The coupling forces of coupling cases at a radius: arrays of shape (n_cases, *radius
    shape). Forces in kN (positive as named; lateral: towards the exterior, on the wagon),
    moments in kN m (M_TLC positive as eq. (19); it enters eqs. (20)-(22) as -M)."""

    model: str  # method.coupling_model
    force_from: tuple[str, ...]  # per case: entered / geometry
    radius_m: FloatArray
    compression_mm: FloatArray  # C_T: entered, or the inner buffer compression (CG6)-(CG7)
    force_kN: FloatArray  # F: entered, or the inner buffer force F_char(C_T) (CG8)
    couple_force_kN: FloatArray  # F_TLC of eq. (19): F_inner - F_outer (= F while the outer buffers are apart)
    bg_m: FloatArray  # BG: entered, or the geometric lever M_TLC / F_TLC (CG10); NaN where F_TLC = 0
    moment_one_end_kNm: FloatArray  # M_TLC of one end: eq. (19), or the geometric couple (CG10)
    moment_kNm: FloatArray  # the yaw moment M in eqs. (20)-(22) of the first end of ENDS[model]
    #: at the body centre with both ends (models both_ends and worst): -2 Z sin(theta) (CG11); else 0
    lateral_force_kN: FloatArray
    coupling_angle_rad: FloatArray  # theta = psi/2 (CG1)
    admissible: BoolArray  # False where the geometry gives no result (solid buffers, heads miss)
    state: cg.CouplingState | None  # the geometry's solve (every case), None when no case needs it

    def quantity(self, key: str) -> FloatArray:
        """The array of an output quantity of ``columns.COUPLING`` (``"C_T_mm"`` ...)."""
        out: FloatArray = getattr(self, QUANTITY_FIELDS[key])
        return out

    def end_loads(self) -> list[tuple[str, FloatArray, FloatArray | None]]:
        """(end, M, F_c) for every end the model computes (``ENDS``), M the yaw moment that
        enters eqs. (20)-(22) as -M, F_c the lateral force at the body centre (None: none):

        * front end angled (curve entry): M = +M_TLC, eq. (19) with the paper's sign; the
          inner buffer pushes the front end back, the coupling pulls it forward: the nose
          turns towards the interior;
        * rear end angled (curve exit, or the other direction of travel): the same forces
          at the rear end point the other way along x, so M = -M_TLC: the nose turns outwards;
        * both ends (uniform curve): the couples cancel, F_c = -2 Z sin(theta) (CG11)."""
        out: list[tuple[str, FloatArray, FloatArray | None]] = []
        one = np.where(self.admissible, self.moment_one_end_kNm, np.nan)
        for end in ENDS[self.model]:
            if end == FRONT_END:
                out.append((end, one, None))
            elif end == REAR_END:
                out.append((end, 0.0 - one, None))  # 0.0 -: no -0.0 for M = 0
            else:
                out.append((end, np.where(self.admissible, 0.0, np.nan), self.lateral_force_kN))
        return out


#: the output quantities of columns.COUPLING (CaseResult's coupling arrays) and their fields here
QUANTITY_FIELDS = {"C_T_mm": "compression_mm", "F_buffer_kN": "force_kN", "BG_m": "bg_m",
                   "M_TLC_kNm": "moment_one_end_kNm", "F_c_kN": "lateral_force_kN"}


def geometry_of(case: Case) -> cg.CouplingGeometry:
    """The coupling geometry of a case: its [coupling_geometry] section with the wagon's pitch."""
    return case.coupling_geometry.geometry(case.wagon.pitch_m)


def loads(case: Case, radius_m: FloatLike | None = None, couplings: Iterable[CouplingCase] | None = None
          ) -> CouplingLoads:
    """The coupling forces of ``couplings`` (default: every coupling case of ``case``) at
    ``radius_m`` (default the case's; a float or an array of radii), vectorised: one solve of
    the coupling geometry for all cases and radii (docs/method.md, "Coupling forces").

    * ``force_from = "entered"``: C_T, F_TLC and BG as entered, M_TLC = BG F_TLC (eq. 19).
    * ``force_from = "geometry"``: ``coupling.geometry.solve`` at the radius with the case's
      tightening and train force; M_TLC = BG (F_inner - F_outer) with the entered BG, or the
      geometric couple (CG10) where BG is None.
    * ``method.coupling_model = "front_end"`` (the paper): M_TLC enters the moment equation, no
      lateral force; ``"rear_end"``: -M_TLC. ``"both_ends"`` (uniform curve, CG11): the two
      ends' couples cancel, the lateral force -2 Z sin(theta) acts at the body centre (0
      without a train force). ``"worst"``: all three (``CouplingLoads.end_loads``)."""
    cs = tuple(case.couplings if couplings is None else couplings)
    r = np.asarray(case.track.radius_m if radius_m is None else radius_m, dtype=float)
    model = case.method.coupling_model
    n = len(cs)

    def per_case(values: npt.ArrayLike) -> FloatArray:  # (n,) -> (n, *r.shape)
        out: FloatArray = np.asarray(values, dtype=float).reshape((n,) + (1,) * r.ndim) + np.zeros(r.shape)
        return out

    source = tuple(c.force_from for c in cs)
    geo = np.array([s == "geometry" for s in source], dtype=bool).reshape((n,) + (1,) * r.ndim)
    entered_ct = per_case([c.compression_mm for c in cs])
    entered_f = per_case([c.force_kN for c in cs])
    entered_bg = per_case([np.nan if c.bg_m is None else c.bg_m for c in cs])
    z = per_case([c.train_force_kN for c in cs])
    g = geometry_of(case)
    need_state = bool(np.any(geo))
    theta = None
    state = None
    if need_state:
        t = per_case([cg.tightening_mm(c.tightening, g, c.tightening_mm) for c in cs])
        state = cg.solve(g, r, t, z)  # (CG1)-(CG10), one vectorised solve
        theta = state.coupling_angle_rad
        bg_given = np.isfinite(entered_bg)
        m_geo = np.where(bg_given, cg.one_end_moment_kNm(state, np.where(bg_given, entered_bg, 0.0)),
                         state.moment_one_end_kNm)  # eq. (19) with BG, else (CG10)
        with np.errstate(invalid="ignore", divide="ignore"):
            bg_geo = np.where(bg_given, entered_bg, m_geo / state.couple_force_kN)
        compression = np.where(geo, state.inner_compression_mm, entered_ct)
        force = np.where(geo, state.inner_force_kN, entered_f)
        couple = np.where(geo, state.couple_force_kN, entered_f)
        bg = np.where(geo, bg_geo, entered_bg)
        m_one = np.where(geo, m_geo, moment_kNm(entered_bg, entered_f))  # eq. (19)
        ok = np.where(geo, state.admissible, True)
    else:
        compression, force, couple, bg = entered_ct, entered_f, entered_f, entered_bg
        m_one = moment_kNm(entered_bg, entered_f)  # eq. (19)
        ok = np.ones(compression.shape, dtype=bool)
    if theta is None:
        theta = per_case([0.0] * n) + 0.5 * cg.relative_yaw_rad(r, g.length_over_buffers_m, g.pitch_m)  # (CG1)
    if BOTH_ENDS in ENDS.get(model, ()):
        # (CG11): at each end the coupling and the buffers pull along n, their sum is Z n; the
        # mirrored ends' couples cancel, the lateral components add up to -2 Z sin(theta)
        with np.errstate(invalid="ignore"):  # no angle (L < a) matters only with a train force
            lateral = np.where(ok, np.where(z == 0.0, 0.0, 0.0 - 2.0 * z * np.sin(theta)), np.nan)  # 0.0 -: no -0.0
    else:
        lateral = np.zeros_like(m_one)
    first = ENDS.get(model, (FRONT_END,))[0]
    moment = {FRONT_END: m_one, REAR_END: 0.0 - m_one}.get(first, np.zeros_like(m_one))
    return CouplingLoads(model, source, r, compression, force, couple, bg, m_one,
                         np.where(ok, moment, np.nan), lateral, theta, ok, state)
