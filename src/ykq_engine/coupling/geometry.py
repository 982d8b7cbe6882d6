"""Buffer and screw-coupling forces from the coupling geometry at any curve radius.

The paper (section 2.2) takes the buffer compression C_T and the buffer force F "according to
ERRI B36 RP 32" for R = 150 m only. This module computes them from the geometry of the wagon and
two identical neighbours on a curve of radius R, for a screw coupling tightened by t (none / half /
full of 2S^M, or entered), and gives the forces at the wagon's ends for the two models of where
they act: "one end (paper)", eq. (19), and "both ends, uniform curve".

Every step is derived in docs/coupling-geometry.md; the comments name its equations (CG1)...(CG13).
Plan view, wagon frame: x forward (towards the neighbour ahead), y towards the exterior of the
curve, lengths in the names' units, forces in kN. The ERRI report is not available: the model is
a plain, documented geometry (assumptions in the doc), calibrated on the paper's three cases.

Public API
----------
``CouplingGeometry``, ``BufferCharacteristic`` (inputs), ``default_buffer_characteristic()``,
``load_buffer_characteristic_csv()``, ``tightening_mm()``, ``solve()`` -> ``CouplingState``,
``one_end_moment_kNm()``, ``both_ends()`` -> ``EndForces``, ``force_against_radius()``,
``calibrate_draw_gear()``, ``problems()``, ``coupling_case_problems()``.
"""

from __future__ import annotations

import csv
import io
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field, fields
from functools import cached_property
from importlib import resources
from pathlib import Path

import numpy as np

from ..arrays import BoolArray, FloatArray, FloatLike, StrArray
from ..interpolation import pchip, pchip_slopes
from ..problems import CHOICE, CROSS_FIELD, POINTS, RANGE, SIZE, TYPE, Problem, text_problem
from ..profiles.checks import is_number
from ..profiles.delta_r import excerpt
from ..units import MM_PER_M, m_to_mm, mm_to_m

#: tightening levels of a coupling case; "entered" takes ``tightening_mm`` as given
TIGHTENING_LEVELS = ("none", "half", "full", "entered")
#: share of the tightening range 2S^M for the three presets
TIGHTENING_SHARE = {"none": 0.0, "half": 0.5, "full": 1.0}

#: the paper's B36 RP 32 results at R = 150 m (section 2.2): level -> (C_T [mm], F [kN])
PAPER_RADIUS_M = 150.0
PAPER_TARGETS = {"none": (36.0, 80.0), "half": (48.0, 140.0), "full": (59.0, 200.0)}

#: radii of the F-against-R study and of the table in docs/coupling-geometry.md
STUDY_RADII_M = (100.0, 150.0, 200.0, 250.0, 300.0, 350.0)

#: stiffness of the solid stop beyond the last point of the buffer characteristic (only keeps the
#: solver's residual monotonic; a state that reaches it is flagged ``blocked``, not a result)
_SOLID_STOP_KN_PER_MM = 1.0e6
#: halves a bracket of < 1e4 mm to below 1e-20 mm: float64 stalls (lo, hi adjacent) before, so more
#: steps change no bit (checked over R 100-3000 m, t 0-75 mm, Z -1000...1000 kN against 200 steps)
_BISECTION_STEPS = 80

BUILTIN_BUFFER_NAME = "paper B36 points + assumed tail (105 mm, 450 kN)"

#: limits of a buffer characteristic (as docs/files.md's input limits for profiles): points
#: nearer than MIN_STROKE_SPACING_MM are a typing error and make the cubic's slopes meaningless
MAX_BUFFER_POINTS = 1000
MIN_STROKE_SPACING_MM = 0.01
MAX_NAME_CHARS = 80
MAX_CSV_BYTES = 1_000_000


# --------------------------------------------------------------------------------------------
# inputs
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class BufferCharacteristic:
    """Axial force of one buffer against its stroke, by points (monotone cubic, PCHIP).

    ``stroke_mm`` starts at 0 and increases strictly; ``force_kN`` starts at 0 and increases
    strictly (docs/coupling-geometry.md, (CG8)). The last point is the end of the usable stroke:
    a compression beyond it is a solid buffer (``CouplingState.blocked``)."""

    name: str
    stroke_mm: tuple[float, ...]
    force_kN: tuple[float, ...]

    def __str__(self) -> str:
        return self.name  # what an undo text or a message shows

    @cached_property
    def _nodes(self) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The points as arrays and the cubic's slopes, made once (the solver evaluates the
        characteristic some 60 times per solve)."""
        x, y = np.asarray(self.stroke_mm, dtype=float), np.asarray(self.force_kN, dtype=float)
        return x, y, pchip_slopes(x, y)

    @property
    def _slopes(self) -> FloatArray:
        return self._nodes[2]

    def _pchip(self, stroke_mm: FloatLike) -> FloatArray:
        x, y, d = self._nodes
        return pchip(x, y, stroke_mm, d)

    @property
    def max_stroke_mm(self) -> float:
        return float(self.stroke_mm[-1])

    def force_at_kN(self, stroke_mm: FloatLike) -> FloatArray:
        """Axial force [kN] at ``stroke_mm`` (array): 0 for no contact (stroke <= 0), the
        monotone cubic through the points up to the last one, NaN beyond it (solid), (CG8)."""
        c = np.asarray(stroke_mm, dtype=float)
        inside = self._pchip(np.clip(c, 0.0, self.max_stroke_mm))
        return np.where(c <= 0.0, 0.0, np.where(c > self.max_stroke_mm, np.nan, inside))

    def _force_with_stop_kN(self, stroke_mm: FloatLike) -> FloatArray:
        """As ``force_at_kN`` but continued beyond the last point by a stiff solid stop, so that
        the solver's residual stays finite and increasing."""
        c = np.asarray(stroke_mm, dtype=float)
        top = self.max_stroke_mm
        inside = self._pchip(np.clip(c, 0.0, top))
        return np.where(c <= 0.0, 0.0, inside + _SOLID_STOP_KN_PER_MM * np.maximum(c - top, 0.0))

    def problems(self, prefix: str = "coupling_geometry.buffer",
                 buffer_stroke_mm: float | None = None) -> list[Problem]:
        """Validation problems as ``Problem`` (key, value, message, with its code; empty when
        valid)."""
        out: list[Problem] = []
        s, f = self.stroke_mm, self.force_kN
        ks, kf = f"{prefix}.stroke_mm", f"{prefix}.force_kN"
        named = text_problem(f"{prefix}.name", self.name, MAX_NAME_CHARS)
        if named is not None:
            out.append(named)
        if len(s) > MAX_BUFFER_POINTS:
            out.append(Problem(ks, len(s), f"has {len(s)} points; at most {MAX_BUFFER_POINTS}", SIZE))
            return out
        if len(s) != len(f):
            out.append(Problem(kf, len(f), f"must have as many points as {ks} ({len(s)})", POINTS))
            return out
        if len(s) < 3:
            out.append(Problem(ks, len(s), "needs at least 3 points: the origin (0 mm, 0 kN) and two more", POINTS))
            return out
        for key, vals, hi, unit in ((ks, s, 500.0, "mm"), (kf, f, 5000.0, "kN")):
            for v in vals:
                if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                    out.append(Problem(key, v, "every point must be a finite number", TYPE))
                    return out
                if v < 0.0 or v > hi:
                    out.append(Problem(key, v, f"every point must be between 0 and {hi:g} {unit}", RANGE))
                    return out
        if s[0] != 0.0 or f[0] != 0.0:
            out.append(Problem(ks, (s[0], f[0]), "must start at the origin (0 mm, 0 kN); a preloaded "
                               "buffer is entered as a steep first segment, e.g. (0, 0) then (1, F0)", POINTS))
        if any(b <= a for a, b in zip(s, s[1:], strict=False)):
            out.append(Problem(ks, excerpt(s), "must be strictly increasing", POINTS))
        else:
            for k in range(len(s) - 1):
                if s[k + 1] - s[k] < MIN_STROKE_SPACING_MM:
                    out.append(Problem(ks, f"{s[k]:g}, {s[k + 1]:g}", f"points {k + 1} and {k + 2} are "
                                       f"{s[k + 1] - s[k]:.3g} mm apart; at least {MIN_STROKE_SPACING_MM:g} mm",
                                       POINTS))
                    break
        if any(b <= a for a, b in zip(f, f[1:], strict=False)):
            out.append(Problem(kf, excerpt(f), "must be strictly increasing (a buffer characteristic "
                               "that is not increasing has no unique equilibrium)", POINTS))
        if buffer_stroke_mm is not None and s[-1] > buffer_stroke_mm:
            out.append(Problem(ks, s[-1], f"the last point lies beyond the buffer stroke "
                               f"coupling_geometry.buffer_stroke_mm = {buffer_stroke_mm:g} mm; every "
                               f"point must be between 0 and {buffer_stroke_mm:g} mm", CROSS_FIELD))
        return out



def _parse_characteristic(text: str, source: str) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Rows ``stroke_mm,force_kN``; '#' comment lines and one header line are skipped. Errors
    name the file and its line number."""
    strokes: list[float] = []
    forces: list[float] = []
    header_seen = False
    for lineno, row in enumerate(csv.reader(io.StringIO(text)), 1):
        cells = [c.strip() for c in row]
        if not any(cells) or cells[0].startswith("#"):
            continue
        if not strokes and not header_seen and not is_number(cells[0]):
            header_seen = True  # e.g. "stroke_mm,force_kN"
            continue
        if len(cells) < 2 or not is_number(cells[0]) or not is_number(cells[1]):
            raise ValueError(f"{source}, line {lineno}: {','.join(row)!r}: expected two numbers "
                             "'stroke_mm,force_kN'")
        if len(cells) > 2 and any(cells[2:]):
            raise ValueError(f"{source}, line {lineno}: {','.join(row)!r}: expected two columns "
                             "'stroke_mm,force_kN', found more")
        strokes.append(float(cells[0]))
        forces.append(float(cells[1]))
    if not strokes:
        raise ValueError(f"{source}: no data rows 'stroke_mm,force_kN'")
    return tuple(strokes), tuple(forces)


def load_buffer_characteristic_csv(path: str | os.PathLike[str], name: str | None = None,
                                   buffer_stroke_mm: float | None = None) -> BufferCharacteristic:
    """Read a buffer characteristic from a CSV file with columns ``stroke_mm,force_kN`` (header
    optional, lines starting with # ignored). Raises ``ValueError`` naming the file (and the line
    or the field) when the file cannot be read or the points are not a valid characteristic."""
    p = Path(path)
    try:
        if p.stat().st_size > MAX_CSV_BYTES:
            raise ValueError(f"{p}: the buffer characteristic is larger than {MAX_CSV_BYTES // 1000} kB; "
                             "it should hold a few points 'stroke_mm,force_kN'")
        text = p.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f"{p}: cannot read the buffer characteristic ({exc})") from exc
    strokes, forces = _parse_characteristic(text, str(p))
    ch = BufferCharacteristic(name or p.stem, strokes, forces)
    found = ch.problems(buffer_stroke_mm=buffer_stroke_mm)
    if found:
        raise ValueError("; ".join(f"{p}: {k} = {v}: {m}" for k, v, m in found))
    return ch


_DEFAULT_BUFFER: BufferCharacteristic | None = None


def default_buffer_characteristic() -> BufferCharacteristic:
    """The bundled ``data/buffer_characteristic.csv``: the paper's three points, the origin and
    an assumed end point (105 mm, 450 kN); see that file and docs/coupling-geometry.md."""
    global _DEFAULT_BUFFER
    if _DEFAULT_BUFFER is None:
        text = resources.files("ykq_engine").joinpath("data/buffer_characteristic.csv").read_text("utf-8")
        strokes, forces = _parse_characteristic(text, "buffer_characteristic.csv")
        _DEFAULT_BUFFER = BufferCharacteristic(BUILTIN_BUFFER_NAME, strokes, forces)
    return _DEFAULT_BUFFER


@dataclass(frozen=True)
class CouplingGeometry:
    """The wagon ends, buffers, screw coupling and draw gear (identical on every wagon).

    Defaults: the paper's Ks wagon (L, pitch, L_D, 2S^M), UIC buffer spacing and wagon buffer
    head radius, and the draw-gear line calibrated on the paper's three cases at R = 150 m
    (``calibrate_draw_gear``); docs/coupling-geometry.md gives the source of each value.
    ``pitch_m`` is the wagon's (``wagon.pitch_m``), not a separate input."""

    length_over_buffers_m: float = 13.86
    pitch_m: float = 9.0
    buffer_spacing_mm: float = 1750.0
    buffer_head_radius_mm: float = 1500.0
    buffer_head_width_mm: float = 370.0
    buffer_stroke_mm: float = 105.0
    half_coupling_length_mm: float = 998.5
    screw_tightening_range_mm: float = 75.0
    draw_gear_preload_kN: float = 40.3
    draw_gear_stiffness_kN_per_mm: float = 8.25
    buffer: BufferCharacteristic = field(default_factory=default_buffer_characteristic)


#: key, unit, minimum, maximum, meaning (proposed entries of ``case.FIELDS``)
GEOMETRY_FIELDS: dict[str, tuple[str, float, float, str]] = {
    "length_over_buffers_m": ("m", 5.0, 40.0, "length over buffers L (buffers uncompressed)"),
    "pitch_m": ("m", 2.0, 20.0, "wheelbase a (= wagon.pitch_m)"),
    "buffer_spacing_mm": ("mm", 1500.0, 2000.0, "distance 2b between the buffer axes (UIC: 1750 mm)"),
    "buffer_head_radius_mm": ("mm", 500.0, 10000.0, "radius rho of the convex (spherical) buffer heads"),
    "buffer_head_width_mm": ("mm", 200.0, 800.0, "width of the buffer head (round heads: diameter)"),
    "buffer_stroke_mm": ("mm", 50.0, 200.0, "buffer stroke (UIC wagon buffers: 105 mm)"),
    "half_coupling_length_mm": ("mm", 300.0, 2000.0, "half-coupling length L_D in alignment, buffers just in contact"),
    "screw_tightening_range_mm": ("mm", 0.0, 300.0,
                                  "screw tightening range 2S^M (buffers in contact to fully tightened)"),
    "draw_gear_preload_kN": ("kN", 0.0, 500.0, "draw-gear preload P0 (no compression below it)"),
    "draw_gear_stiffness_kN_per_mm": ("kN/mm", 0.5, 200.0, "draw-gear stiffness k above the preload"),
}


def tightening_mm(level: str, geometry: CouplingGeometry, entered_mm: float | None = None) -> float:
    """Screw tightening t [mm] of a coupling case: none 0, half S^M, full 2S^M, or entered."""
    if level == "entered":
        if entered_mm is None:
            raise ValueError("tightening 'entered' needs tightening_mm")
        return float(entered_mm)
    return TIGHTENING_SHARE[level] * geometry.screw_tightening_range_mm


# --------------------------------------------------------------------------------------------
# geometry (CG1)-(CG6)
# --------------------------------------------------------------------------------------------

def relative_yaw_rad(radius_m: FloatLike, length_over_buffers_m: float, pitch_m: float) -> FloatArray:
    """psi = 2 atan((L/2) / sqrt(R^2 - a^2/4)), (CG1): the angle between two coupled wagon
    axes, each the chord between its wheelset centres on the track centreline."""
    r = np.asarray(radius_m, dtype=float)
    chord_distance_m = np.sqrt(r * r - 0.25 * pitch_m * pitch_m)
    out: FloatArray = 2.0 * np.arctan(0.5 * length_over_buffers_m / chord_distance_m)
    return out


def end_throw_mm(radius_m: FloatLike, length_over_buffers_m: float, pitch_m: float) -> FloatArray:
    """Lateral offset of the coupling point (centre of the headstock, buffers uncompressed)
    outwards from the track centreline: sqrt(R^2 - a^2/4 + L^2/4) - R, (CG2)."""
    r = np.asarray(radius_m, dtype=float)
    out: FloatArray = m_to_mm(np.sqrt(r * r - 0.25 * pitch_m ** 2 + 0.25 * length_over_buffers_m ** 2) - r)
    return out


def geometric_compression_mm(geometry: CouplingGeometry, radius_m: FloatLike, tightening: FloatLike) -> FloatArray:
    """G = b tan(theta) + (rho - L_D + t/2)(sec(theta) - 1) + t/2 [mm], theta = psi/2, (CG6):
    the inner buffer compression with the coupling at its length and no draw-gear compression."""
    theta = 0.5 * relative_yaw_rad(radius_m, geometry.length_over_buffers_m, geometry.pitch_m)
    t = np.asarray(tightening, dtype=float)
    half_b = 0.5 * geometry.buffer_spacing_mm
    sec_minus_1 = 1.0 / np.cos(theta) - 1.0
    out: FloatArray = (half_b * np.tan(theta)
                       + (geometry.buffer_head_radius_mm - geometry.half_coupling_length_mm + 0.5 * t) * sec_minus_1
                       + 0.5 * t)
    return out


# --------------------------------------------------------------------------------------------
# the interface in equilibrium (CG7)-(CG10)
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class CouplingState:
    """The coupling between the wagon and its identical neighbour, arrays broadcast over the
    radius, tightening and train force given to ``solve``. Compressions in mm (negative: gap),
    forces in kN, positive as named. ``admissible`` is False where the buffers go solid or their
    heads would touch outside the head; there the forces and moments are NaN."""

    radius_m: FloatArray
    tightening_mm: FloatArray
    train_force_kN: FloatArray
    relative_yaw_rad: FloatArray          # psi (CG1)
    coupling_angle_rad: FloatArray        # theta = psi/2, coupling line and contact normal to the wagon axis
    end_throw_mm: FloatArray              # (CG2)
    geometric_compression_mm: FloatArray  # G (CG6)
    inner_compression_mm: FloatArray      # C_T of each inner buffer
    outer_compression_mm: FloatArray      # of each outer buffer; negative: the gap between the outer heads, per buffer
    draw_gear_compression_mm: FloatArray  # C_A of each draw gear
    centre_gap_mm: FloatArray             # s: from the uncompressed buffer plane to the interface plane, on the axis
    hook_distance_mm: FloatArray          # between the two draw-gear pivots
    neighbour_hook_offset_mm: FloatArray  # lateral offset of the neighbour's pivot in this wagon's frame (inwards)
    head_contact_offset_mm: FloatArray    # rho sin(theta): contact point off the buffer axis (CG13)
    inner_force_kN: FloatArray            # F: axial force of each inner buffer
    outer_force_kN: FloatArray            # axial force of each outer buffer
    tension_kN: FloatArray                # T along the coupling line
    draw_gear_force_kN: FloatArray        # axial force in each draw gear, T cos(theta)
    inner_lever_arm_m: FloatArray         # distance between the coupling line and the inner contact force (CG9)
    outer_lever_arm_m: FloatArray
    moment_one_end_kNm: FloatArray        # M_TLC from the geometry (CG10), >= 0 as eq. (19)
    inner_contact: BoolArray              # bool
    outer_contact: BoolArray              # bool
    coupling_slack: BoolArray             # bool: the coupling carries no force
    blocked: BoolArray                    # bool: a buffer beyond the end of its characteristic
    heads_miss: BoolArray                 # bool: the inner heads would touch outside the head (CG13)
    admissible: BoolArray                 # bool

    @property
    def contact(self) -> StrArray:
        """'both', 'inner' (outer buffers apart) or 'none' (inner buffers lifted off too)."""
        return np.where(self.outer_contact & self.inner_contact, "both",
                        np.where(self.inner_contact, "inner", "none"))

    @property
    def couple_force_kN(self) -> FloatArray:
        """F_TLC of eq. (19) for an entered BG: F_inner - F_outer (= F when the outer buffers
        are apart, as in the paper's three cases)."""
        return self.inner_force_kN - self.outer_force_kN

    @property
    def bg_geometric_m(self) -> FloatArray:
        """The lever arm of the inner buffer force about the coupling line (CG9)."""
        return self.inner_lever_arm_m

    @property
    def outer_gap_mm(self) -> FloatArray:
        """Gap between the two outer buffer heads (0 when they touch)."""
        return np.maximum(-2.0 * self.outer_compression_mm, 0.0)


def solve(geometry: CouplingGeometry, radius_m: FloatLike, tightening: FloatLike, train_force_kN: FloatLike = 0.0
          ) -> CouplingState:
    """The coupling state at curve radius ``radius_m`` [m] with screw tightening ``tightening``
    [mm] (see ``tightening_mm``) and a train force ``train_force_kN`` across the coupling
    (positive: tension, the paper's stationary case is 0). Arrays broadcast; no Python loop.

    Unknown: the inner buffer compression c. With the coupling taut, c = G - C_A (CG6); the
    forces along the contact normal balance, T = F_n,inner + F_n,outer + Z (CG7), and the draw
    gear carries T cos(theta) = P0 + k C_A. The residual of that balance increases with c; it is
    solved by bisection, with the draw gear's preload (C_A = 0 for tensions up to P0), a slack
    coupling (c > G, compressive train force) and lifted-off buffers (c <= 0) in one bracket."""
    g = geometry
    r, t, z = np.broadcast_arrays(np.asarray(radius_m, float), np.asarray(tightening, float),
                                  np.asarray(train_force_kN, float))
    psi = relative_yaw_rad(r, g.length_over_buffers_m, g.pitch_m)
    theta = 0.5 * psi
    cos_t, sin_t, tan_t = np.cos(theta), np.sin(theta), np.tan(theta)
    half_b = 0.5 * g.buffer_spacing_mm
    rho = g.buffer_head_radius_mm
    big_g = geometric_compression_mm(g, r, t)                  # (CG6)
    spread = 2.0 * half_b * tan_t                              # c_i - c_o (CG5)
    p0, k = g.draw_gear_preload_kN, g.draw_gear_stiffness_kN_per_mm
    z_axial = z * cos_t
    buf = g.buffer

    def buffers_axial(c: FloatArray) -> FloatArray:
        return buf._force_with_stop_kN(c) + buf._force_with_stop_kN(c - spread)

    def residual(c: FloatArray) -> FloatArray:
        # axial balance (CG7): buffers + Z cos(theta) - draw gear; the draw gear pulls
        # P0 + k (G - c) while c < G and nothing once the coupling is slack (c >= G)
        draw = np.where(c < big_g, p0 + k * (big_g - c), 0.0)
        out: FloatArray = buffers_axial(c) + z_axial - draw
        return out

    lo = np.minimum(0.0, big_g - (z_axial - p0) / k) - 1.0
    hi = np.maximum(big_g, buf.max_stroke_mm) + np.abs(z_axial) / _SOLID_STOP_KN_PER_MM + 2.0
    for _ in range(_BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        if np.all((mid == lo) | (mid == hi)):
            break  # every bracket down to adjacent floats: further steps change no bit
        up = residual(mid) > 0.0
        hi = np.where(up, mid, hi)
        lo = np.where(up, lo, mid)
    c = 0.5 * (lo + hi)
    # the draw gear's preload: if the tension the buffers need at c = G lies in [0, P0], the
    # coupling stays at its length (C_A = 0) and c = G exactly
    need_at_g = buffers_axial(big_g) + z_axial
    at_preload = (need_at_g >= 0.0) & (need_at_g <= p0)
    c = np.where(at_preload, big_g, c)
    slack = ~at_preload & (c > big_g)
    c_a = np.where(slack | at_preload, 0.0, np.maximum(big_g - c, 0.0))
    c_o = c - spread
    blocked = c > buf.max_stroke_mm
    head_offset = rho * sin_t                                   # (CG13)
    heads_miss = (head_offset > 0.5 * g.buffer_head_width_mm) & (c > 0.0)  # only heads in contact
    admissible = ~blocked & ~heads_miss

    f_i = buf.force_at_kN(c)
    f_o = buf.force_at_kN(c_o)
    draw_force = np.where(slack, 0.0, f_i + f_o + z_axial)    # (CG7), axial
    draw_force = np.where(at_preload, need_at_g, draw_force)
    tension = draw_force / cos_t
    s = half_b * tan_t + rho * (1.0 / cos_t - 1.0) - c         # (CG5) solved for s
    l_d = g.half_coupling_length_mm
    hook_distance = 2.0 * (l_d + s - c_a) * cos_t              # (CG4)
    # lever arms about the coupling line (CG9), in m
    arm_i = mm_to_m(half_b * cos_t - (l_d - c_a - c - rho) * sin_t)
    arm_o = mm_to_m(half_b * cos_t + (l_d - c_a - c_o - rho) * sin_t)
    moment = (f_i * arm_i - f_o * arm_o) / cos_t               # (CG10): F_n = F/cos(theta)

    nan = np.nan
    return CouplingState(
        radius_m=r, tightening_mm=t, train_force_kN=z,
        relative_yaw_rad=psi, coupling_angle_rad=theta,
        end_throw_mm=end_throw_mm(r, g.length_over_buffers_m, g.pitch_m),
        geometric_compression_mm=big_g,
        inner_compression_mm=c, outer_compression_mm=c_o, draw_gear_compression_mm=c_a,
        centre_gap_mm=s, hook_distance_mm=hook_distance,
        neighbour_hook_offset_mm=hook_distance * sin_t,
        head_contact_offset_mm=head_offset,
        inner_force_kN=np.where(admissible, f_i, nan),
        outer_force_kN=np.where(admissible, f_o, nan),
        tension_kN=np.where(admissible, tension, nan),
        draw_gear_force_kN=np.where(admissible, draw_force, nan),
        inner_lever_arm_m=arm_i, outer_lever_arm_m=arm_o,
        moment_one_end_kNm=np.where(admissible, moment, nan),
        inner_contact=c > 0.0, outer_contact=c_o > 0.0, coupling_slack=slack,
        blocked=blocked, heads_miss=heads_miss, admissible=admissible,
    )


def one_end_moment_kNm(state: CouplingState, bg_m: FloatLike | None = None) -> FloatArray:
    """M_TLC, eq. (19), the "one end (paper)" model: with ``bg_m`` None the couple of the
    geometry (CG10); with an entered BG, M = BG (F_inner - F_outer). Positive as in eq. (19);
    it enters eqs. (20)-(22) as -M_TLC (the couple turns the leading end towards the interior)."""
    if bg_m is None:
        return state.moment_one_end_kNm
    out: FloatArray = np.asarray(bg_m, dtype=float) * state.couple_force_kN
    return out


# --------------------------------------------------------------------------------------------
# forces at both ends (CG11)
# --------------------------------------------------------------------------------------------

#: element order of ``EndForces``
ELEMENTS = ("coupling", "inner_buffer", "outer_buffer")
ENDS = ("front", "rear")


@dataclass(frozen=True)
class EndForces:
    """Forces of the coupled neighbours on the wagon, in its frame (x forward, y exterior, origin
    the wagon centre; forces on the wagon, kN; points in m). ``force_kN`` and ``point_m`` have
    the shape (..., 2 ends, 3 elements, 2 components) with ``ENDS`` = front, rear and
    ``ELEMENTS`` = coupling, inner buffer, outer buffer. Moments M = x F_y - y F_x [kN m]
    (docs/method.md's convention: positive turns the front end towards the exterior)."""

    force_kN: FloatArray
    point_m: FloatArray

    @property
    def moment_kNm(self) -> FloatArray:
        """Moment of each force about the wagon centre, shape (..., 2, 3)."""
        p, f = self.point_m, self.force_kN
        return p[..., 0] * f[..., 1] - p[..., 1] * f[..., 0]

    @property
    def end_force_kN(self) -> FloatArray:
        """Resultant force of each end, shape (..., 2, 2)."""
        out: FloatArray = self.force_kN.sum(axis=-2)
        return out

    @property
    def end_moment_kNm(self) -> FloatArray:
        """Resultant moment of each end about the wagon centre, shape (..., 2)."""
        out: FloatArray = self.moment_kNm.sum(axis=-1)
        return out

    @property
    def lateral_force_kN(self) -> FloatArray:
        """Resultant lateral force of both ends on the wagon (positive: to the exterior)."""
        out: FloatArray = self.force_kN[..., 1].sum(axis=(-1, -2))
        return out

    @property
    def longitudinal_force_kN(self) -> FloatArray:
        out: FloatArray = self.force_kN[..., 0].sum(axis=(-1, -2))
        return out

    @property
    def moment_about_centre_kNm(self) -> FloatArray:
        """Resultant yaw moment of both ends about the wagon centre (method.md's sign)."""
        out: FloatArray = self.moment_kNm.sum(axis=(-1, -2))
        return out


def both_ends(geometry: CouplingGeometry, state: CouplingState) -> EndForces:
    """The "both ends, uniform curve" model (CG11): the wagon between two identical coupled
    neighbours, each interface in the state ``state``. At the front the contact normal and the
    coupling line are n_f = (cos theta, -sin theta); the rear end is the mirror image (x -> -x).
    The coupling pulls with T n at the draw-gear pivot, each buffer pushes with -F_n n through
    its head's centre. Resultant: lateral -2 Z sin(theta) (Z the train force), moment 0."""
    g = geometry
    theta = state.coupling_angle_rad
    cos_t, sin_t = np.cos(theta), np.sin(theta)
    half_l = 0.5 * g.length_over_buffers_m
    half_b = mm_to_m(0.5 * g.buffer_spacing_mm)
    rho = mm_to_m(g.buffer_head_radius_mm)
    x_hook = half_l - mm_to_m(g.half_coupling_length_mm - state.draw_gear_compression_mm)
    x_inner = half_l - mm_to_m(state.inner_compression_mm) - rho   # sphere centres
    x_outer = half_l - mm_to_m(state.outer_compression_mm) - rho
    f_n_inner = state.inner_force_kN / cos_t
    f_n_outer = state.outer_force_kN / cos_t
    t_n = state.tension_kN
    shape = np.shape(theta)
    force = np.zeros(shape + (2, 3, 2))
    point = np.zeros(shape + (2, 3, 2))
    for e, sx in enumerate((1.0, -1.0)):              # front, rear (mirror x -> -x)
        nx, ny = sx * cos_t, -sin_t
        for j, (mag, px, py) in enumerate(((t_n, x_hook, 0.0),
                                           (-f_n_inner, x_inner, -half_b),
                                           (-f_n_outer, x_outer, half_b))):
            force[..., e, j, 0] = mag * nx
            force[..., e, j, 1] = mag * ny
            point[..., e, j, 0] = sx * px
            point[..., e, j, 1] = py
    return EndForces(force, point)


# --------------------------------------------------------------------------------------------
# studies and calibration
# --------------------------------------------------------------------------------------------

def force_against_radius(geometry: CouplingGeometry, radius_m: FloatLike = STUDY_RADII_M,
                         levels: Sequence[str] = ("none", "half", "full"), train_force_kN: FloatLike = 0.0
                         ) -> dict[str, CouplingState]:
    """The coupling state against the radius for each tightening level, one vectorised solve:
    ``{level: CouplingState}`` with arrays over ``radius_m``."""
    r = np.asarray(radius_m, dtype=float)
    t = np.array([tightening_mm(lv, geometry) for lv in levels])[:, None]
    st = solve(geometry, r[None, :], t, train_force_kN)
    return {lv: CouplingState(**{f.name: getattr(st, f.name)[i] for f in fields(CouplingState)})
            for i, lv in enumerate(levels)}


def calibrate_draw_gear(geometry: CouplingGeometry, radius_m: float = PAPER_RADIUS_M,
                        targets: dict[str, tuple[float, float]] = PAPER_TARGETS) -> tuple[float, float]:
    """Draw-gear preload P0 [kN] and stiffness k [kN/mm] that reproduce the target (C_T, F) of
    the tightening levels at ``radius_m`` (CG12): each target needs a draw-gear compression
    C_A = G(t) - C_T at the axial tension F_inner + F_outer (of the characteristic at C_T); the
    line C_A = (T - P0)/k is fitted to these points by least squares."""
    levels = list(targets)
    t = np.array([tightening_mm(lv, geometry) for lv in levels])
    c_t = np.array([targets[lv][0] for lv in levels])
    big_g = geometric_compression_mm(geometry, radius_m, t)
    theta = 0.5 * relative_yaw_rad(radius_m, geometry.length_over_buffers_m, geometry.pitch_m)
    spread = geometry.buffer_spacing_mm * np.tan(theta)
    tension = geometry.buffer.force_at_kN(c_t) + geometry.buffer.force_at_kN(c_t - spread)
    slope, intercept = np.polyfit(tension, big_g - c_t, 1)
    return float(-intercept / slope), float(1.0 / slope)


# --------------------------------------------------------------------------------------------
# validation
# --------------------------------------------------------------------------------------------

def problems(geometry: CouplingGeometry, prefix: str = "coupling_geometry",
             radius_m: float | None = None) -> list[Problem]:
    """Every problem of the geometry as ``Problem`` (key, value, message, with its code), empty
    when valid; with ``radius_m`` also whether the buffer heads can touch at that radius (CG13)."""
    out: list[Problem] = []
    for name, (unit, lo, hi, _meaning) in GEOMETRY_FIELDS.items():
        value = getattr(geometry, name)
        key = f"{prefix}.{name}"
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            out.append(Problem(key, value, f"must be a number ({unit})", TYPE))
        elif not math.isfinite(value):
            out.append(Problem(key, value, "must be a finite number", TYPE))
        elif value < lo or value > hi:
            out.append(Problem(key, value, f"must be between {lo:g} and {hi:g} {unit}", RANGE))
    if not isinstance(geometry.buffer, BufferCharacteristic):
        out.append(Problem(f"{prefix}.buffer", geometry.buffer, "must be a buffer characteristic by points", TYPE))
    else:
        stroke = geometry.buffer_stroke_mm
        ok = isinstance(stroke, (int, float)) and not isinstance(stroke, bool) and math.isfinite(stroke)
        out.extend(geometry.buffer.problems(f"{prefix}.buffer", stroke if ok else None))
    if out:
        return out
    # cross-field checks, on single fields that are valid
    g = geometry
    if g.length_over_buffers_m <= g.pitch_m:
        out.append(Problem(f"{prefix}.length_over_buffers_m", g.length_over_buffers_m,
                           f"must be longer than the pitch a = {g.pitch_m:g} m (the buffers lie beyond the axles)",
                           CROSS_FIELD))
    elif g.half_coupling_length_mm >= MM_PER_M * 0.5 * g.length_over_buffers_m:
        out.append(Problem(f"{prefix}.half_coupling_length_mm", g.half_coupling_length_mm,
                           f"must be shorter than half the length over buffers "
                           f"({MM_PER_M * 0.5 * g.length_over_buffers_m:g} mm)", CROSS_FIELD))
    if g.screw_tightening_range_mm >= g.half_coupling_length_mm:
        out.append(Problem(f"{prefix}.screw_tightening_range_mm", g.screw_tightening_range_mm,
                           f"must be shorter than the half-coupling length L_D = {g.half_coupling_length_mm:g} mm",
                           CROSS_FIELD))
    if g.buffer_head_width_mm >= g.buffer_spacing_mm:
        out.append(Problem(f"{prefix}.buffer_head_width_mm", g.buffer_head_width_mm,
                           f"must be smaller than the buffer spacing {g.buffer_spacing_mm:g} mm", CROSS_FIELD))
    if out or radius_m is None:
        return out
    if not (isinstance(radius_m, (int, float)) and math.isfinite(radius_m)) \
            or radius_m <= 0.5 * g.length_over_buffers_m:
        out.append(Problem("track.radius_m", radius_m,
                           f"must exceed half the length over buffers ({0.5 * g.length_over_buffers_m:g} m)",
                           CROSS_FIELD))
        return out
    theta = 0.5 * float(relative_yaw_rad(radius_m, g.length_over_buffers_m, g.pitch_m))
    offset = g.buffer_head_radius_mm * math.sin(theta)
    if offset > 0.5 * g.buffer_head_width_mm:
        out.append(Problem(f"{prefix}.buffer_head_radius_mm", g.buffer_head_radius_mm,
                           f"at R = {radius_m:g} m the buffer heads would touch {offset:.0f} mm off their axes, "
                           f"outside the head (half width {0.5 * g.buffer_head_width_mm:g} mm): the buffers "
                           f"cannot touch; the head radius must be at most "
                           f"{0.5 * g.buffer_head_width_mm / math.sin(theta):.0f} mm", CROSS_FIELD))
    return out


def coupling_case_problems(tightening: str, entered_mm: object, geometry: CouplingGeometry,
                           train_force_kN: object = 0.0, prefix: str = "coupling[1]") -> list[Problem]:
    """Problems of one coupling case's geometry inputs (``prefix`` e.g. ``coupling[2]``)."""
    out: list[Problem] = []
    if tightening not in TIGHTENING_LEVELS:
        out.append(Problem(f"{prefix}.tightening", tightening,
                           "must be one of " + ", ".join(repr(x) for x in TIGHTENING_LEVELS), CHOICE))
    elif tightening == "entered":
        top = geometry.screw_tightening_range_mm
        if isinstance(entered_mm, bool) or not isinstance(entered_mm, (int, float)) \
                or not math.isfinite(entered_mm):
            out.append(Problem(f"{prefix}.tightening_mm", entered_mm, "must be a number (mm)", TYPE))
        elif entered_mm < 0.0 or entered_mm > top:
            out.append(Problem(f"{prefix}.tightening_mm", entered_mm,
                               f"must be between 0 and {top:g} mm (the tightening range 2S^M, "
                               "coupling_geometry.screw_tightening_range_mm)", CROSS_FIELD))
    if isinstance(train_force_kN, bool) or not isinstance(train_force_kN, (int, float)) \
            or not math.isfinite(train_force_kN):
        out.append(Problem(f"{prefix}.train_force_kN", train_force_kN, "must be a number (kN)", TYPE))
    elif abs(train_force_kN) > 1000.0:
        out.append(Problem(f"{prefix}.train_force_kN", train_force_kN, "must be between -1000 and 1000 kN", RANGE))
    return out
