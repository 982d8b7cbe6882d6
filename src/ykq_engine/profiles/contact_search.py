"""The vectorised contact search of a prepared wheel/rail pair (docs/contact-geometry.md,
"Placing the wheelset", "Contact search", "Solving the roll", and the contact angle of
"Outputs"): for given displacements y and roll each wheel's surface is placed in the track
frame by the rigid motion of the wheelset and its vertical gap above the rail evaluated at wheel
nodes (``_Geometry``); a full search on every ``SCAN_STRIDE``-th node finds the smallest gap and
the smallest gap in another basin (``_two_minima``), and the contact point is refined on a grid
``FINE_PER_NODE`` times finer by a parabola (``_local``). The roll is the root of F(roll) =
gap_right - gap_left: safeguarded Newton/secant steps on windows around the candidates
(``_newton_roll``), a full search where another place of the wheel could have taken over,
regula falsi on the full search for the few rows left (``_roll_global``), and a polish on the
fine grid (``_polish_roll``). Every stage works on all rows that still need it at once.
``search`` is the entry; ``profiles.contact_geometry`` prepares the pair it reads (``SearchPair``: the wheel's
and the rail's envelopes on the grids of ``WHEEL_STEP_MM``, ``FINE_STEP_MM`` and
``RAIL_STEP_MM``) and turns its arrays into results.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any, Protocol

import numpy as np
import numpy.typing as npt

from ..arrays import BoolArray, FloatArray, IntArray

WHEEL_STEP_MM = 0.2       # wheel nodes (contact search)
FINE_PER_NODE = 8         # the local refinement works on 8 fine nodes per wheel node
FINE_STEP_MM = WHEEL_STEP_MM / FINE_PER_NODE
FINE_HALF = 12            # half width of the fine windows (1.5 wheel nodes)
RAIL_STEP_MM = 0.01       # rail interpolation grid
SCAN_STRIDE = 4           # full search on every 4th wheel node (0.8 mm), refined around minima
WINDOW_NODES = 6          # half width of the Newton windows around a candidate (in wheel nodes)
ROLL_TOL_MM = 1e-6        # |gap_right - gap_left| at convergence
ROLL_BRACKET_RAD = 1e-9   # ... or the roll bracketed this tightly
MAX_ROLL_RAD = 0.1
BASIN_LIMIT_MM = 5.0      # second basins searched up to this far above the contact
NO_RAIL = np.inf          # gap where there is no rail under a wheel node


class SearchSetup(Protocol):
    """What the search reads of a pair's set-up (``profiles.contact_geometry.ContactSetup``)."""

    @property
    def gauge_mm(self) -> float: ...
    @property
    def flange_back_mm(self) -> float: ...
    @property
    def nominal_radius_mm(self) -> float: ...
    @property
    def two_point_tolerance_mm(self) -> float: ...
    @property
    def flange_contact_angle_deg(self) -> float: ...
    @property
    def roll(self) -> bool: ...


class SearchPair(Protocol):
    """What the search reads of a prepared pair (``profiles.contact_geometry.ContactPair``): the wheel nodes
    (every WHEEL_STEP_MM from the flange back, z from the measuring circle) with their slopes,
    the wheel on the fine grid (every FINE_STEP_MM), the rail (every RAIL_STEP_MM from the gauge
    point, z from the top) with its slopes, and the wheel's flank."""

    @property
    def setup(self) -> SearchSetup: ...
    @property
    def wheel_y_mm(self) -> FloatArray: ...
    @property
    def wheel_z_mm(self) -> FloatArray: ...
    @property
    def wheel_slope(self) -> FloatArray: ...
    @property
    def wheel_fine_y_mm(self) -> FloatArray: ...
    @property
    def wheel_fine_z_mm(self) -> FloatArray: ...
    @property
    def wheel_fine_slope(self) -> FloatArray: ...
    @property
    def rail_y_mm(self) -> FloatArray: ...
    @property
    def rail_z_mm(self) -> FloatArray: ...
    @property
    def rail_slope(self) -> FloatArray: ...
    @property
    def flank_y_mm(self) -> float: ...
    @property
    def has_flange(self) -> bool: ...


class _Geometry:
    """Arrays of a pair and a row set: per row r, side q (+1 right, -1 left): u = q y,
    roll_q = q roll, rail offset G_q ("Placing the wheelset")."""

    def __init__(self, pair: SearchPair, overwidening_mm: float):
        s = pair.setup
        self.pair = pair
        self.wy = pair.wheel_y_mm
        self.wz = pair.wheel_z_mm
        self.wyf = pair.wheel_fine_y_mm
        self.wzf = pair.wheel_fine_z_mm
        self.wsf = pair.wheel_fine_slope
        self.ry0 = float(pair.rail_y_mm[0])
        self.ry = pair.rail_y_mm
        self.rz = pair.rail_z_mm
        self.rs = pair.rail_slope
        self.drz = np.diff(self.rz)
        self.half_b = 0.5 * s.flange_back_mm
        self.r0 = s.nominal_radius_mm
        self.g_right = 0.5 * s.gauge_mm
        self.g_left = 0.5 * s.gauge_mm + overwidening_mm
        # bound on how fast the gaps at two contact candidates (local minima of the gap, where the
        # wheel's and the rail's slopes agree) change against each other with the roll:
        # |d(gap_1 - gap_2)/d roll| <= width + (r0 + 50) (s_max - s_min), the wheel's slopes
        # between its flank (s_max) and a hollow tread (s_min >= -0.2)
        tip = int(np.argmin(self.wz))  # the flank side of the flange to 10 mm from the outer end
        reach = (self.wy >= self.wy[tip]) & (self.wy <= self.wy[-1] - 10.0)
        s_max = min(float(np.max(pair.wheel_slope[reach])), math.tan(math.radians(85.0)))
        self.dgap_max = float(np.ptp(self.wy)) + (self.r0 + 50.0) * (s_max + 0.2)
        # the steepest point of the flank (-inf: no flange, nothing to derail on)
        self.flank_y = pair.flank_y_mm if pair.has_flange else -np.inf

    def rail(self, yr: FloatArray) -> FloatArray:
        """Rail height at yr (linear on the uniform rail grid; -inf where there is no rail)."""
        t = (yr - self.ry0) * (1.0 / RAIL_STEP_MM)
        i = t.astype(np.intp)
        outside = (t < 0.0) | (i >= self.ry.size - 1)
        np.clip(i, 0, self.ry.size - 2, out=i)
        z = self.rz[i] + (t - i) * self.drz[i]
        z[outside] = -NO_RAIL
        return z

    def gaps(self, u: FloatArray, roll: FloatArray, g: FloatArray, k: IntArray, fine: bool = False
             ) -> tuple[FloatArray, FloatArray]:
        """Vertical gaps [mm] of wheel nodes k (array broadcastable against rows; fine: nodes of
        the fine grid) above the rail, the wheelset axle at height 0: (gap, rail y of the
        nodes). Rows: u, roll, g (R, 1)."""
        wy, wz = (self.wyf[k], self.wzf[k]) if fine else (self.wy[k], self.wz[k])
        if not np.any(roll):  # level wheelset (the first search)
            yr = (u + self.half_b - g) + wy
            return (wz - self.r0) - self.rail(yr), yr
        # node at a = b/2 + wy from the wheelset centre, w = wz - r0 below the axle, rolled:
        c, s = np.cos(roll), np.sin(roll)
        yr = (u + c * self.half_b + s * self.r0 - g) + (c * wy - s * wz)  # rail point under it
        zz = (s * self.half_b - c * self.r0) + (s * wy + c * wz)          # its height
        return zz - self.rail(yr), yr

    def slope_at(self, yr: FloatArray) -> FloatArray:
        """Rail slope dz/dy at yr (0 where there is no rail)."""
        t = (yr - self.ry0) * (1.0 / RAIL_STEP_MM)
        i = t.astype(np.intp)
        outside = (t < 0.0) | (i >= self.ry.size - 1)
        np.clip(i, 0, self.ry.size - 2, out=i)
        sl = self.rs[i] + (t - i) * (self.rs[i + 1] - self.rs[i])
        sl[outside] = 0.0
        return sl

    def d_gap_d_roll_at(self, roll: FloatArray, wy: FloatArray, wz: FloatArray, yr: FloatArray) -> FloatArray:
        """d gap / d roll at the wheel point (wy, wz) over the rail point yr (envelope theorem,
        "Solving the roll")."""
        a = self.half_b + wy
        w = wz - self.r0
        c, s = np.cos(roll), np.sin(roll)
        return (c * a - s * w) + self.slope_at(yr) * (s * a + c * w)


def search(pair: SearchPair, y: FloatArray, overwidening_mm: float, level: bool = False) -> dict[str, Any]:
    """The search for the displacements y; ``level``: keep the wheelset level (each wheel lowered
    onto its rail alone) whatever the setup says. Rows without a rail under a wheel carry
    infinite gaps through the arithmetic and come out invalid (NaN), hence no warnings.
    Returns a dict: ``roll_rad``, ``height`` (of the axle), ``valid``, ``derailed`` (arrays over
    y) and ``right``/``left``, each a dict of the fields of ``profiles.contact_geometry.WheelContact`` but
    ``delta_r_mm``."""
    with np.errstate(invalid="ignore"):
        return _search(pair, y, overwidening_mm, level)


def _search(pair: SearchPair, y: FloatArray, overwidening_mm: float, level: bool) -> dict[str, Any]:
    geo = _Geometry(pair, overwidening_mm)
    with_roll = pair.setup.roll and not level
    n = y.size
    nk = geo.wy.size
    # rows: right side (q = +1) then left side (q = -1)
    u = np.concatenate([y, -y])[:, None]
    g = np.concatenate([np.full(n, geo.g_right), np.full(n, geo.g_left)])[:, None]
    roll = np.zeros(n)
    scan = np.arange(0, nk, SCAN_STRIDE)

    def rolls(phi: FloatArray) -> FloatArray:
        return np.concatenate([phi, -phi])[:, None]

    def candidates(phi: FloatArray, rows: IntArray) -> tuple[IntArray, IntArray, FloatArray, FloatArray]:
        """Full search on the scan nodes: primary and secondary candidate node per side-row."""
        rr = np.concatenate([rows, rows + n])
        gap, _ = geo.gaps(u[rr], rolls(phi[rows]), g[rr], scan)
        prim, sec, sec_gap = _two_minima(gap)
        return scan[prim], scan[sec], sec_gap, gap[np.arange(len(rr)), prim]

    rows_all = np.arange(n)
    prim, sec, gap2, gmin = candidates(roll, rows_all)
    found = np.isfinite(gmin)  # per side-row: the wheel has a rail under it
    valid = found[:n] & found[n:]
    if with_roll:
        # how far the next-best basin lies above the contact: a roll change d can bring it down
        # by at most geo.dgap_max * |d| ("Solving the roll")
        margin = np.minimum(gap2 - gmin, BASIN_LIMIT_MM)
        roll_scanned = roll.copy()
        pending = rows_all[valid]
        for _ in range(2):  # rounds: Newton on windows, a full search where needed to confirm
            if pending.size == 0:
                break
            roll[pending], win, (pc, sc) = _newton_roll(geo, u, g, roll, pending, n, prim, sec)
            m = pending.size
            rr = np.concatenate([pending, pending + n])
            prim[rr], sec[rr] = pc, sc
            reach = geo.dgap_max * np.abs(roll[pending] - roll_scanned[pending]) \
                + pair.setup.two_point_tolerance_mm + 0.05
            need = (margin[rr][:m] <= reach) | (margin[rr][m:] <= reach)
            moved = np.zeros(m, dtype=bool)
            if need.any():
                cr = pending[need]
                crr = np.concatenate([cr, cr + n])
                p2, s2, g2b, g1b = candidates(roll, cr)
                wsel = np.concatenate([np.nonzero(need)[0], np.nonzero(need)[0] + m])
                moved[need] = _outside(p2, (win[0][wsel], win[1][wsel]), cr.size)
                prim[crr], sec[crr] = p2, s2
                margin[crr] = np.minimum(g2b - g1b, BASIN_LIMIT_MM)
                roll_scanned[cr] = roll[cr]
            # gross failures (a window that lost its minimum) go round again
            ph = rolls(roll[pending])
            off = np.arange(-6, 7)
            gp = _window_min(geo, u[rr], ph, g[rr], np.clip(prim[rr][:, None] + off, 0, nk - 1))[0]
            gs = _window_min(geo, u[rr], ph, g[rr], np.clip(sec[rr][:, None] + off, 0, nk - 1))[0]
            gbest = np.minimum(gp, gs)
            unbalanced = np.abs(gbest[:m] - gbest[m:]) > 1e-3
            pending = pending[moved | unbalanced]
        if pending.size:  # the few rows left: bracketing on the full search
            roll[pending] = _roll_global(geo, u, g, roll, pending, n)
            p2, s2, _, _ = candidates(roll, pending)
            rr = np.concatenate([pending, pending + n])
            prim[rr], sec[rr] = p2, s2
        rows = rows_all[valid]
        if rows.size:  # the balance on the fine wheel grid
            roll[rows], pn, sn = _polish_roll(geo, u, g, roll, rows, n, prim, sec)
            rr = np.concatenate([rows, rows + n])
            prim[rr], sec[rr] = pn, sn
    # final contact points (on the fine wheel grid) and second points
    phi = rolls(roll)
    p_pt = _local(geo, u, phi, g, prim)
    s_pt = _local(geo, u, phi, g, sec)
    swap = s_pt["gap"] < p_pt["gap"]  # the coarse search may rank two near-equal basins the other way
    p_pt, s_pt = _best_local(p_pt, s_pt), _worst_local(p_pt, s_pt)
    prim, sec = np.where(swap, sec, prim), np.where(swap, prim, sec)
    p_gap, s_gap = p_pt["gap"], s_pt["gap"]
    if with_roll:  # both wheels must touch: the roll balance closed
        gn = np.minimum(p_pt["gap_node"], s_pt["gap_node"])
        valid &= np.abs(gn[:n] - gn[n:]) < 1e-4
    # a wheel touching beyond its flank's steepest point (towards the tip) at a contact angle
    # below the flange-contact angle rides on its flange: derailed, no geometry given
    gamma = 0.5 * (np.degrees(np.arctan(geo.slope_at(p_pt["yr"])))
                   + np.degrees(np.arctan(np.interp(p_pt["wy"], geo.wyf, geo.wsf)) + phi[:, 0]))
    on_tip = (p_pt["wy"] < geo.flank_y) & (gamma < pair.setup.flange_contact_angle_deg)
    wheel_ok = found & ~on_tip  # per side-row
    derailed = valid & (on_tip[:n] | on_tip[n:])
    valid &= ~derailed
    out: dict[str, Any] = {"roll_rad": np.where(valid, roll, np.nan),
                           "height": np.where(valid, -p_gap[:n], np.nan),  # the axle drops until the gap closes
                           "valid": valid, "derailed": derailed}
    tol = pair.setup.two_point_tolerance_mm
    flange_deg = pair.setup.flange_contact_angle_deg
    for q, name in ((0, "right"), (1, "left")):
        sl = slice(q * n, (q + 1) * n)
        prim_pt = _point(geo, phi[sl], {k: v[sl] for k, v in p_pt.items()})
        sec_pt = _point(geo, phi[sl], {k: v[sl] for k, v in s_pt.items()})
        sep = s_gap[sl] - p_gap[sl]
        distinct = (np.abs(s_pt["wy"][sl] - p_pt["wy"][sl]) > 2.0 * WHEEL_STEP_MM) & np.isfinite(sep)
        two = distinct & (sep <= tol) & valid
        d = {
            "wheel_y_mm": prim_pt["wy"], "wheel_z_mm": prim_pt["wz"],
            "rail_y_mm": prim_pt["ry"], "rail_z_mm": prim_pt["rz"],
            "track_y_mm": (prim_pt["ry"] + g[sl, 0]) * (1 if q == 0 else -1),
            "rolling_radius_mm": geo.r0 - prim_pt["wz"],
            "contact_angle_deg": prim_pt["gamma"],
            "two_point": two,
            "second_gap_mm": np.where(distinct, sep, np.nan),
            "second_wheel_y_mm": np.where(two, sec_pt["wy"], np.nan),
            "second_rail_y_mm": np.where(two, sec_pt["ry"], np.nan),
            "second_rolling_radius_mm": np.where(two, geo.r0 - sec_pt["wz"], np.nan),
            "second_contact_angle_deg": np.where(two, sec_pt["gamma"], np.nan),
        }
        on_prim = prim_pt["gamma"] >= flange_deg
        on_sec = two & (sec_pt["gamma"] >= flange_deg) & ~on_prim
        d["flange_contact"] = (on_prim | on_sec) & valid
        d["flange_wheel_y_mm"] = np.where(on_prim, prim_pt["wy"], np.where(on_sec, sec_pt["wy"], np.nan))
        d["flange_rail_y_mm"] = np.where(on_prim, prim_pt["ry"], np.where(on_sec, sec_pt["ry"], np.nan))
        d["flange_contact_angle_deg"] = np.where(on_prim, prim_pt["gamma"],
                                                 np.where(on_sec, sec_pt["gamma"], np.nan))
        ok = valid if with_roll else wheel_ok[sl]  # level: each wheel stands alone
        for key, v in d.items():
            d[key] = np.where(ok, v, np.nan) if v.dtype != bool else v & ok
        d["valid"] = ok
        out[name] = d
    return out


def _two_minima(gap: FloatArray, limit_mm: float = BASIN_LIMIT_MM) -> tuple[IntArray, IntArray, FloatArray]:
    """Per row: index of the smallest gap, and of the smallest gap in another basin (a local
    minimum separated from the first by a rise of the gap) no more than ``limit_mm`` above the
    first, with that gap (inf: none)."""
    g = np.where(np.isfinite(gap), gap, np.inf)
    k1 = np.argmin(g, axis=1)
    g1 = g[np.arange(g.shape[0]), k1]
    k2 = k1.copy()
    gap2 = np.full(g.shape[0], np.inf)
    # rows with another local minimum within the limit: only those can have a second basin
    mid = g[:, 1:-1]
    local = (mid < g[:, :-2]) & (mid <= g[:, 2:]) & (mid <= (g1 + limit_mm)[:, None])
    rows = np.nonzero(local.sum(axis=1) >= 2 - (k1 == 0) - (k1 == g.shape[1] - 1))[0]
    if rows.size == 0:
        return k1, k2, gap2
    gr, kr = g[rows], k1[rows]
    idx = np.arange(g.shape[1])[None, :]
    left = np.where(idx <= kr[:, None], gr, -np.inf)
    right = np.where(idx >= kr[:, None], gr, -np.inf)
    # highest gap between a node and the first minimum, walking towards it
    m_left = np.maximum.accumulate(left[:, ::-1], axis=1)[:, ::-1]
    m_right = np.maximum.accumulate(right, axis=1)
    between = np.where(idx < kr[:, None], m_left, m_right)
    rise = 1e-3  # mm: what separates two basins
    with np.errstate(invalid="ignore"):
        other = (between - gr > rise) & np.isfinite(gr)
    g2 = np.where(other, gr, np.inf)
    j2 = np.argmin(g2, axis=1)
    v2 = g2[np.arange(rows.size), j2]
    k2[rows] = np.where(np.isfinite(v2), j2, kr)
    gap2[rows] = v2
    return k1, k2, gap2


def _windows(geo: _Geometry, centres: IntArray, roll_from: FloatArray, roll_to: FloatArray, half: int = WINDOW_NODES
             ) -> IntArray:
    """Wheel-node windows (R, 2 half + 1) around ``centres`` (nodes found at roll_from), moved
    with the roll: rolling the wheelset by d roll slides its wheels over the rails by about
    r0 sin(d roll), so the window follows the rail point, not the wheel point."""
    nk = geo.wy.size
    off = np.arange(-half, half + 1)
    return np.clip((centres - _shift(geo, roll_from, roll_to))[:, None] + off, 0, nk - 1)


def _shift(geo: _Geometry, roll_from: FloatArray, roll_to: FloatArray) -> IntArray:
    """Wheel nodes by which the wheel slides over the rail when the roll changes."""
    out: IntArray = np.rint((np.sin(roll_to) - np.sin(roll_from)) * geo.r0 / WHEEL_STEP_MM).astype(np.intp)
    return out


def _outside(p2: IntArray, wins: Iterable[IntArray], r: int) -> BoolArray:
    """Rows whose new primary candidate (2r,) lies in none of the windows, at least half a scan
    stride plus 2 nodes from a window's ends (the candidate is on the scan nodes, the refined
    minimum up to half a stride away, and its parabola needs both neighbours), on either side."""
    m = SCAN_STRIDE // 2 + 2
    inside = np.zeros(p2.shape, dtype=bool)
    for w in wins:
        inside |= np.any(w[:, m:-m] == p2[:, None], axis=1)
    return ~(inside[:r] & inside[r:])


def _parabola_vertex(gap: FloatArray, j: IntArray, ar: IntArray) -> tuple[IntArray, FloatArray, FloatArray]:
    """The parabola through the smallest gap of each row (node j) and its two neighbours
    ("Contact search"): (the middle node jc of the three, the vertex's offset t from j in nodes,
    clipped to +-0.5, the gap at the vertex). At a row's end, or where the three do not bend
    upwards, the node itself (t = 0)."""
    jc = np.clip(j, 1, gap.shape[1] - 2)
    gm, g0, gp = gap[ar, jc - 1], gap[ar, jc], gap[ar, jc + 1]
    den = gm - 2.0 * g0 + gp
    interior = (j == jc) & np.isfinite(den) & (den > 1e-15)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(interior, 0.5 * (gm - gp) / np.where(interior, den, 1.0), 0.0)
    t = np.clip(t, -0.5, 0.5)
    return jc, t, np.where(interior, g0 - 0.25 * (gm - gp) * t, gap[ar, j])


def _window_min(geo: _Geometry, u: FloatArray, ph: FloatArray, g: FloatArray, k: IntArray
                ) -> tuple[FloatArray, IntArray, FloatArray, FloatArray]:
    """Smallest gap over the window nodes k (R, W), refined by the parabola through the best
    node and its neighbours ("Contact search"): (gap at the vertex, best node, offset t in
    nodes, d gap / d roll at the best node)."""
    gap, yr = geo.gaps(u, ph, g, k)
    ar = np.arange(k.shape[0])
    j = np.argmin(gap, axis=1)
    jc, t, gv = _parabola_vertex(gap, j, ar)
    kb = k[ar, j]
    # d gap / d roll at the vertex (the node's value is too coarse where the rail bends fast)
    yv = yr[ar, j] + t * 0.5 * (yr[ar, jc + 1] - yr[ar, jc - 1])
    wyv = geo.wy[kb] + t * WHEEL_STEP_MM
    d = geo.d_gap_d_roll_at(ph[:, 0], wyv, np.interp(wyv, geo.wy, geo.wz), yv)
    return gv, kb, t, d


def _best_of(a: Sequence[npt.NDArray[Any]], b: Sequence[npt.NDArray[Any]]) -> tuple[npt.NDArray[Any], ...]:
    """Element-wise the better (smaller gap) of two _window_min results."""
    pick = b[0] < a[0]
    return tuple(np.where(pick, y, x) for x, y in zip(a, b, strict=True))


def _newton_roll(geo: _Geometry, u: FloatArray, g: FloatArray, roll: FloatArray, rows: IntArray, n: int, prim: IntArray,
                 sec: IntArray) -> tuple[FloatArray, tuple[IntArray, IntArray], tuple[IntArray, IntArray]]:
    """Roll so that both wheels touch (F = gap_right - gap_left = 0): safeguarded Newton, then
    secant steps, on node windows around the two candidates of each wheel; each window follows
    its minimum as the roll changes ("Solving the roll"). Returns the roll of the rows and their
    final windows (primary, secondary)."""
    r = rows.size
    rr = np.concatenate([rows, rows + n])
    uu, gg = u[rr], g[rr]
    pc, sc = prim[rr].copy(), sec[rr].copy()
    phi0 = np.concatenate([roll[rows], -roll[rows]])
    phi = roll[rows].copy()
    lo = np.full(r, -MAX_ROLL_RAD)
    hi = np.full(r, MAX_ROLL_RAD)
    prev_phi = np.full(r, np.nan)
    prev_f = np.full(r, np.nan)
    active = np.ones(r, dtype=bool)
    for _ in range(60):
        a = np.nonzero(active)[0]
        if a.size == 0:
            break
        sel = np.concatenate([a, a + r])
        ph = np.concatenate([phi[a], -phi[a]])
        wp = _windows(geo, pc[sel], phi0[sel], ph)
        ws = _windows(geo, sc[sel], phi0[sel], ph)
        rp = _window_min(geo, uu[sel], ph[:, None], gg[sel], wp)
        rs = _window_min_where(geo, uu[sel], ph[:, None], gg[sel], ws, np.abs(sc[sel] - pc[sel]) > 1, rp)
        pc[sel], sc[sel], phi0[sel] = rp[1], rs[1], ph  # the windows follow their minima
        gv, _, _, d = _best_of(rp, rs)
        m = a.size
        f = gv[:m] - gv[m:]
        fp = d[:m] + d[m:]
        pos = f > 0
        hi[a] = np.where(pos, np.minimum(hi[a], phi[a]), hi[a])
        lo[a] = np.where(~pos, np.maximum(lo[a], phi[a]), lo[a])
        done = (np.abs(f) < ROLL_TOL_MM) | (hi[a] - lo[a] < ROLL_BRACKET_RAD)
        active[a[done]] = False
        with np.errstate(divide="ignore", invalid="ignore"):
            secant = (phi[a] - prev_phi[a]) / (f - prev_f[a])
            slope = np.where(np.isfinite(secant) & (secant > 0), secant, 1.0 / fp)
            step = phi[a] - f * slope
        bad = ~(step > lo[a]) | ~(step < hi[a])
        new = np.where(bad, 0.5 * (lo[a] + hi[a]), step)
        prev_phi[a], prev_f[a] = phi[a], f
        phi[a] = np.where(done, phi[a], new)
    ph = np.concatenate([phi, -phi])
    return phi, (_windows(geo, pc, phi0, ph), _windows(geo, sc, phi0, ph)), \
        (np.clip(pc - _shift(geo, phi0, ph), 0, geo.wy.size - 1),
         np.clip(sc - _shift(geo, phi0, ph), 0, geo.wy.size - 1))


def _roll_global(geo: _Geometry, u: FloatArray, g: FloatArray, roll: FloatArray, rows: IntArray, n: int) -> FloatArray:
    """Roll of the rows where the windowed Newton did not settle (contact jumping between
    places): the balance F evaluated with the full search over every wheel node, solved by the
    Illinois variant of regula falsi on a bracket grown from the current roll."""
    rr = np.concatenate([rows, rows + n])
    uu, gg = u[rr], g[rr]
    nodes = np.arange(geo.wy.size)
    m = rows.size

    def balance(phi: FloatArray) -> FloatArray:
        ph = np.concatenate([phi, -phi])[:, None]
        gap, _ = geo.gaps(uu, ph, gg, nodes)
        gv: FloatArray = _local(geo, uu, ph, gg, np.argmin(gap, axis=1))["gap"]
        return gv[:m] - gv[m:]

    x0 = roll[rows].copy()
    f0 = balance(x0)
    step = np.full(m, 1e-3)
    x1 = x0 - np.sign(f0) * step
    f1 = balance(x1)
    for _ in range(12):  # grow until the bracket holds a sign change
        same = np.sign(f1) == np.sign(f0)
        if not same.any():
            break
        step = np.where(same, 2.0 * step, step)
        x1 = np.where(same, np.clip(x0 - np.sign(f0) * step, -MAX_ROLL_RAD, MAX_ROLL_RAD), x1)
        f1 = np.where(same, balance(x1), f1)
    a, fa, b, fb = x0, f0, x1, f1
    side = np.zeros(m)
    for _ in range(60):
        c: FloatArray = np.where(fb != fa, b - fb * (b - a) / (fb - fa), 0.5 * (a + b))
        fc = balance(c)
        if np.all((np.abs(fc) < ROLL_TOL_MM) | (np.abs(b - a) < ROLL_BRACKET_RAD)):
            return c
        left = np.sign(fc) == np.sign(fa)  # root between c and b
        # Illinois: halve the weight of an end point kept twice
        fb = np.where(left & (side == -1), 0.5 * fb, fb)
        fa = np.where(~left & (side == 1), 0.5 * fa, fa)
        a, fa = np.where(left, c, a), np.where(left, fc, fa)
        b, fb = np.where(left, b, c), np.where(left, fb, fc)
        side = np.where(left, -1, 1)
    return c


def _local(geo: _Geometry, u: FloatArray, ph: FloatArray, g: FloatArray, node: IntArray) -> dict[str, npt.NDArray[Any]]:
    """The contact near the wheel node ``node`` on the fine wheel grid: the smallest gap of the
    fine nodes within 1.5 wheel nodes (the window moved while the minimum sits at its edge),
    refined by the parabola through it and its neighbours ("Contact search"). Returns a dict of
    arrays: gap (at the vertex), wy, wz, yr (wheel and rail points), d (d gap / d roll), node
    (the wheel node nearest to the point)."""
    nkf = geo.wyf.size
    off = np.arange(-FINE_HALF, FINE_HALF + 1)
    centre = np.asarray(node) * FINE_PER_NODE
    ar = np.arange(centre.size)
    k = np.clip(centre[:, None] + off, 0, nkf - 1)
    gap, yr = geo.gaps(u, ph, g, k, fine=True)
    j = np.argmin(gap, axis=1)
    for _ in range(4):
        edge = np.nonzero(((j == 0) & (k[:, 0] > 0)) | ((j == off.size - 1) & (k[:, -1] < nkf - 1)))[0]
        if edge.size == 0:
            break
        k[edge] = np.clip(k[edge, j[edge]][:, None] + off, 0, nkf - 1)
        gap[edge], yr[edge] = geo.gaps(u[edge], ph[edge], g[edge], k[edge], fine=True)
        j[edge] = np.argmin(gap[edge], axis=1)
    jc, t, gv = _parabola_vertex(gap, j, ar)
    kb = k[ar, j]
    wy = geo.wyf[kb] + t * FINE_STEP_MM
    wz = np.interp(wy, geo.wyf, geo.wzf)
    yv = yr[ar, j] + t * 0.5 * (yr[ar, jc + 1] - yr[ar, jc - 1])
    d = geo.d_gap_d_roll_at(ph[:, 0], wy, wz, yv)
    return {"gap": gv, "gap_node": gap[ar, j], "wy": wy, "wz": wz, "yr": yv, "d": d,
            "node": np.clip(np.rint(kb / FINE_PER_NODE).astype(np.intp), 0, geo.wy.size - 1)}


def _local_where(geo: _Geometry, u: FloatArray, ph: FloatArray, g: FloatArray, node: IntArray, where: BoolArray,
                 default: dict[str, npt.NDArray[Any]]) -> dict[str, npt.NDArray[Any]]:
    """``_local`` for the rows ``where``; ``default``'s values for the others (the secondary
    candidate is most often the primary itself)."""
    out = {k: v.copy() for k, v in default.items()}
    rows = np.nonzero(where)[0]
    if rows.size:
        part = _local(geo, u[rows], ph[rows], g[rows], node[rows])
        for k in out:
            out[k][rows] = part[k]
    return out


def _window_min_where(geo: _Geometry, u: FloatArray, ph: FloatArray, g: FloatArray, k: IntArray, where: BoolArray,
                      default: Sequence[npt.NDArray[Any]]) -> tuple[npt.NDArray[Any], ...]:
    """``_window_min`` for the rows ``where``; ``default``'s values for the others."""
    out = tuple(v.copy() for v in default)
    rows = np.nonzero(where)[0]
    if rows.size:
        part = _window_min(geo, u[rows], ph[rows], g[rows], k[rows])
        for o, v in zip(out, part, strict=True):
            o[rows] = v
    return out


def _best_local(a: dict[str, npt.NDArray[Any]], b: dict[str, npt.NDArray[Any]]) -> dict[str, npt.NDArray[Any]]:
    pick = b["gap"] < a["gap"]
    return {k: np.where(pick, b[k], a[k]) for k in a}


def _worst_local(a: dict[str, npt.NDArray[Any]], b: dict[str, npt.NDArray[Any]]) -> dict[str, npt.NDArray[Any]]:
    pick = b["gap"] < a["gap"]
    return {k: np.where(pick, a[k], b[k]) for k in a}


def _polish_roll(geo: _Geometry, u: FloatArray, g: FloatArray, roll: FloatArray, rows: IntArray, n: int, prim: IntArray,
                 sec: IntArray) -> tuple[FloatArray, IntArray, IntArray]:
    """The roll balance on the fine wheel grid, from the roll of the coarse search: F = the
    smallest fine-node gap right minus left, which is continuous in the roll (the parabola's
    vertex is not: it jumps by ~1e-4 mm where a measured polyline has a kink), by safeguarded
    secant steps in a bracket around the start. Returns the roll of the rows and the wheel
    nodes of their primary and secondary points."""
    r = rows.size
    rr = np.concatenate([rows, rows + n])
    uu, gg = u[rr], g[rr]
    pc, sc = prim[rr].copy(), sec[rr].copy()
    phi = roll[rows].copy()
    lo = phi - 1e-3
    hi = phi + 1e-3
    prev_phi = np.full(r, np.nan)
    prev_f = np.full(r, np.nan)
    active = np.ones(r, dtype=bool)
    for _ in range(30):
        a = np.nonzero(active)[0]
        if a.size == 0:
            break
        sel = np.concatenate([a, a + r])
        ph = np.concatenate([phi[a], -phi[a]])[:, None]
        lp = _local(geo, uu[sel], ph, gg[sel], pc[sel])
        ls = _local_where(geo, uu[sel], ph, gg[sel], sc[sel], np.abs(sc[sel] - pc[sel]) > 1, lp)
        pc[sel], sc[sel] = lp["node"], ls["node"]
        m = a.size
        gn = np.minimum(lp["gap_node"], ls["gap_node"])
        dd = np.where(ls["gap_node"] < lp["gap_node"], ls["d"], lp["d"])
        f = gn[:m] - gn[m:]
        fp = dd[:m] + dd[m:]
        pos = f > 0
        hi[a] = np.where(pos, np.minimum(hi[a], phi[a]), hi[a])
        lo[a] = np.where(~pos, np.maximum(lo[a], phi[a]), lo[a])
        done = (np.abs(f) < ROLL_TOL_MM) | (hi[a] - lo[a] < ROLL_BRACKET_RAD)
        with np.errstate(divide="ignore", invalid="ignore"):
            secant = (phi[a] - prev_phi[a]) / (f - prev_f[a])
            slope = np.where(np.isfinite(secant) & (secant > 0), secant, 1.0 / fp)
            step = phi[a] - f * slope
        bad = ~(step > lo[a]) | ~(step < hi[a])
        new = np.where(bad, 0.5 * (lo[a] + hi[a]), step)
        prev_phi[a], prev_f[a] = phi[a], f
        phi[a] = np.where(done, phi[a], new)
        active[a[done]] = False
    return phi, pc, sc


def _point(geo: _Geometry, phi: FloatArray, pt: dict[str, npt.NDArray[Any]]) -> dict[str, npt.NDArray[Any]]:
    """Contact point: wheel and rail coordinates and gamma (mean of the rail's and the rolled
    wheel's slope angle at the point, "Contact angle")."""
    ry = pt["yr"]
    rz = np.interp(ry, geo.ry, geo.rz)
    rail_deg = np.degrees(np.arctan(geo.slope_at(ry)))
    wheel_deg = np.degrees(np.arctan(np.interp(pt["wy"], geo.wyf, geo.wsf)) + phi[:, 0])
    return {"wy": pt["wy"], "wz": pt["wz"], "ry": ry, "rz": rz, "gamma": 0.5 * (rail_deg + wheel_deg)}
