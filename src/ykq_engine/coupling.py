"""Buffing/draw-gear yaw moment, eq. (19), and the ERRI B36 RP 32 screw-coupling presets.

M_TLC = BG F_TLC [kN m]: the draw-gear traction and the buffer compression of the coupled
vehicles, equal and opposite, act at the distance BG from each other.

The paper gives C_T and F for the three tightening cases; it does not print BG. The BG values
here are calibrated from Table 4 (with dY1 = BG F / a, a = 9 m, the offsets of cases 2-4 over
case 1 are 4.697, 9.394 and 14.091 kN, exactly 1:2:3). See docs/validation.md.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ScrewPreset:
    key: str
    label: str
    compression_mm: float  # C_T
    force_kN: float  # F_TLC
    bg_m: float


#: case 1 of the paper: no buffing/draw-gear moment
WITHOUT_MOMENT = ScrewPreset("without", "without buffing/draw-gear moment", 0.0, 0.0, 0.0)

#: ERRI B36 RP 32 presets, in the paper's order of Table 4 (cases 2, 3, 4)
B36_PRESETS = (
    ScrewPreset("b36_none", "no initial screw tightening", 36.0, 80.0, 0.5284),
    ScrewPreset("b36_half", "screw initially half tightened", 48.0, 140.0, 0.6039),
    ScrewPreset("b36_full", "maximum initial screw tightening", 59.0, 200.0, 0.6341),
)

PRESETS = {p.key: p for p in (WITHOUT_MOMENT, *B36_PRESETS)}


def moment_kNm(bg_m, force_kN):
    """M_TLC = BG F_TLC, eq. (19)."""
    return bg_m * force_kN
