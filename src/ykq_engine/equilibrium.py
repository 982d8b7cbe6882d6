"""Force and moment equilibrium of the two-axle vehicle, eqs. (20)-(22), in every contact
configuration of the two axles; guiding forces P1, P2; Y1, the wheel forces and Y/Q.

Sign convention (one for all forces and moments, docs/method.md): x forward, y towards the
exterior of the curve; every force is a force *on the vehicle*; moments about the pole (the
vertical axis through Omega) are M = x F_y - y F_x, with x measured forward from the pole, so
axle 1 is at x = p, axle 2 at x = p - a, the body centre at x = p - a/2.

* P1, P2: lateral flange forces of the rails on axles 1 and 2 (signed; P1 < 0 is the exterior
  rail pushing axle 1 inwards). The paper writes -P1 and +P2 (secant) / -P2 (rope).
* T: creep forces of the rail on the wheels, eq. (18).
* F = F_cn + F_v at the body centre; M_TLC enters as -M_TLC (eqs. 20-22); the lateral force
  F_c of the couplings (both-ends model, docs/coupling-geometry.md (CG11)) at the body centre,
  x = p - a/2 (whatever A1 does to the lever of F).
* Y1 = P1 + T_ey1 + T_iy1: the total lateral force of the track on axle 1 (the paper's
  Y = P1 - T_ey1 - T_iy1 with its P1 and T taken on the rail). Y1 < 0: guided by the exterior
  rail, Y/Q = |Y1|/Q_e; Y1 > 0: by the interior rail, Y/Q = Y1/Q_i (section 2.2).

Force:  P1 + P2 + sum T_y + F + F_c = 0
Moment: P1 p + P2 (p - a) + sum T_y,i p_i + F x_F + F_c (p - a/2) + M_x - M_TLC = 0,
        M_x = sum_i [ -l_e T_ex,i + l_i T_ix,i ]   (longitudinal creep forces, levers l_e, l_i)

Contact configurations (docs/method.md, "Contact states"): each axle has its flange on the
exterior rail (y_c = +c/2), on the interior rail (y_c = -(c/2 + S)) or no flange contact
(inside its play); y_c1 - y_c2 = (a/R)(p - a/2), eq. (3). A state is admissible when every
flange force pushes its wheel away from the rail (exterior rail: P < 0, interior: P > 0) and
every axle without flange contact lies inside its play. The paper's free / secant / rope
positions are the three with axle 1 on the exterior rail; ``solve`` searches all nine.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields, replace
from typing import Any, TypeAlias, overload

import numpy as np

from . import curving_geometry
from .arrays import BoolArray, FloatArray, FloatLike, IntArray
from .axle import AXLE_FIELDS, AxleState, LoadTerms, Model, axle_state, wheel_load_terms
from .axle_views import SelectedAxle, first_node, scatter, select
from .bisection import bisect
from .units import m_to_mm, mm_to_m

#: position codes. FREE, SECANT, ROPE: the paper's positions (axle 1 on the exterior rail; axle 2
#: free, on the interior rail, on the exterior rail). NONE: no admissible contact state was found
#: (or none could be evaluated: a wheel unloaded, only in radius-speed grids beyond V_max).
#: SEVERAL: more than one admissible state. The others: axle 1 not on the exterior rail.
FREE, SECANT, ROPE, NONE, SEVERAL = 0, 1, 2, 3, 4
ROPE_INTERIOR, SECANT_REVERSED, FREE_INTERIOR = 5, 6, 7
TRAILING_EXTERIOR, TRAILING_INTERIOR, NO_FLANGE = 8, 9, 10
POSITION_NAMES = np.array(["free", "secant", "rope", "none", "several", "rope-interior",
                           "secant-reversed", "free-interior", "trailing-exterior",
                           "trailing-interior", "no-flange"])

#: flange contact of one axle; CONTACT_NAMES[code + 1]
EXTERIOR, NO_CONTACT, INTERIOR = 1, 0, -1
CONTACT_NAMES = np.array(["interior", "none", "exterior"])

#: configuration -> (flange contact of axle 1, of axle 2)
CONFIGURATIONS = {
    SECANT: (EXTERIOR, INTERIOR), ROPE: (EXTERIOR, EXTERIOR), FREE: (EXTERIOR, NO_CONTACT),
    ROPE_INTERIOR: (INTERIOR, INTERIOR), SECANT_REVERSED: (INTERIOR, EXTERIOR),
    FREE_INTERIOR: (INTERIOR, NO_CONTACT), TRAILING_EXTERIOR: (NO_CONTACT, EXTERIOR),
    TRAILING_INTERIOR: (NO_CONTACT, INTERIOR), NO_FLANGE: (NO_CONTACT, NO_CONTACT),
}
#: flange contacts of axles 1 and 2 by configuration code (NO_CONTACT for NONE, SEVERAL)
_CONTACTS = np.full((2, len(POSITION_NAMES)), NO_CONTACT)
for _c, _k in CONFIGURATIONS.items():
    _CONTACTS[:, _c] = _k
#: the state whose numbers are returned where several are admissible (the paper's first)
PRIORITY = (SECANT, ROPE, FREE, ROPE_INTERIOR, SECANT_REVERSED, FREE_INTERIOR,
            TRAILING_EXTERIOR, TRAILING_INTERIOR, NO_FLANGE)

#: the paper's effective wind in the load transfer while F_cn < 0 (switch A5), kN
A5_LOAD_TRANSFER_WIND_KN = 0.043

BISECTION_TOL_M = 1e-10
#: tolerance of the outer bisection on axle 1's lateral position (no flange on axle 1), mm
BISECTION_TOL_Y_MM = 1e-9
#: largest residual flange force of a free axle at a root found by bisection, kN: more means the
#: bisection closed in on a jump of the residual (a fold), not on a root
ROOT_TOL_KN = 1e-6


#: (N_e, N_i, eta) of axle 2 where they differ from axle 1's (a twisted track)
Axle2Loads: TypeAlias = tuple[float | FloatArray, ...]


@dataclass(frozen=True)
class Equilibrium:
    polar_distance_m: FloatArray
    position: IntArray  # position codes (FREE ... NO_FLANGE, NONE, SEVERAL)
    P1_kN: FloatArray
    P2_kN: FloatArray
    Y1_kN: FloatArray
    axle1: AxleState
    axle2: AxleState
    #: the configuration whose numbers these are: = position where one state is admissible;
    #: where several are, the first admissible one in PRIORITY; where none is, the paper's
    #: (free / secant / rope, flagged by ``admissible``); NONE where nothing could be evaluated
    configuration: IntArray
    contact1: IntArray  # EXTERIOR / INTERIOR / NO_CONTACT of the returned configuration
    contact2: IntArray
    y_c1_mm: FloatArray  # lateral positions of the axles, + towards the exterior
    y_c2_mm: FloatArray
    #: at least one admissible state was found (the one returned is admissible)
    admissible: BoolArray
    #: bit ``1 << c`` set for every configuration c found admissible
    admissible_mask: IntArray
    #: where several states are admissible, the numbers of each one not returned
    alternatives: tuple[StateNumbers, ...] = ()


@dataclass(frozen=True)
class StateNumbers:
    """The numbers of one admissible configuration at the points ``where`` (a full-shape mask)
    where it is admissible beside the configuration returned: arrays over those points."""

    configuration: int
    where: BoolArray
    P1_kN: FloatArray
    P2_kN: FloatArray
    t_ey1_kN: FloatArray
    t_iy1_kN: FloatArray
    t_ey2_kN: FloatArray
    t_iy2_kN: FloatArray
    y_c1_mm: FloatArray
    y_c2_mm: FloatArray

    @property
    def Y1_kN(self) -> FloatArray:
        return self.P1_kN + self.t_ey1_kN + self.t_iy1_kN


class _Evaluator:
    """Axle states and the equilibrium residuals at a polar distance p (arrays)."""

    def __init__(self, m: Model, f_kN: float | FloatArray, m_tlc_kNm: float | FloatArray,
                 n_e_kN: float | FloatArray, n_i_kN: float | FloatArray, eta_m: float | FloatArray,
                 f_c_kN: float | FloatArray | None = None, axle2: Axle2Loads | None = None) -> None:
        self.m, self.f, self.m_tlc = m, f_kN, m_tlc_kNm
        self.n_e, self.n_i, self.eta = n_e_kN, n_i_kN, eta_m
        self.f_c = f_c_kN  # lateral force of the couplings at the body centre; None: none
        #: (N_e, N_i, eta) of axle 2 where they differ from axle 1's (a twisted track); None: the same
        self.axle2 = axle2
        self._load_terms: LoadTerms | None = None
        self._load_terms2: LoadTerms | None = None

    @property
    def load_terms(self) -> LoadTerms:
        """``wheel_load_terms`` of the evaluator's wheel loads, computed once."""
        if self._load_terms is None:
            self._load_terms = wheel_load_terms(self.n_e, self.n_i, self.m.friction)
        return self._load_terms

    @property
    def load_terms2(self) -> LoadTerms:
        """``wheel_load_terms`` of axle 2's wheel loads (a twisted track), computed once."""
        if self._load_terms2 is None:
            assert self.axle2 is not None
            self._load_terms2 = wheel_load_terms(self.axle2[0], self.axle2[1], self.m.friction)
        return self._load_terms2

    def subset(self, shape: tuple[int, ...], sel: BoolArray) -> _Evaluator:
        """The evaluator restricted to the points ``sel`` (a boolean mask of ``shape``)."""
        def take(x: FloatLike) -> FloatArray:
            return np.broadcast_to(x, shape)[sel]
        m = replace(self.m, radius_m=take(self.m.radius_m), overwidening_mm=take(self.m.overwidening_mm),
                    p_rope_m=take(self.m.p_rope_m), p_secant_m=take(self.m.p_secant_m))
        return _Evaluator(m, take(self.f), take(self.m_tlc), take(self.n_e), take(self.n_i), take(self.eta),
                          None if self.f_c is None else take(self.f_c),
                          None if self.axle2 is None else tuple(take(x) for x in self.axle2))

    def load_shapes(self) -> list[tuple[int, ...]]:
        """The shapes of the wheel loads (both axles): an axle state has their shape and the nodes'."""
        loads = (self.n_e, self.n_i, self.eta) + (() if self.axle2 is None else tuple(self.axle2))
        return [np.shape(x) for x in loads]

    @property
    def interior_contact_mm(self) -> FloatArray:
        """y_c of an axle in flange contact with the interior rail: -(c/2 + S)."""
        return -(self.m.flange_contact_mm + self.m.overwidening_mm)

    @overload
    def positions_mm(self, p: FloatArray, y1_mm: FloatArray | None = None,
                     y2_mm: float | FloatArray | None = None) -> tuple[FloatArray, FloatArray]: ...
    @overload  # axle 1 held at a float y_c1 (an edge scanned): y_c1 comes back as given
    def positions_mm(self, p: FloatArray, y1_mm: float | FloatArray | None = None,
                     y2_mm: float | FloatArray | None = None) -> tuple[float | FloatArray, FloatArray]: ...
    def positions_mm(self, p: FloatArray, y1_mm: float | FloatArray | None = None,
                     y2_mm: float | FloatArray | None = None) -> tuple[float | FloatArray, FloatArray]:
        """(y_c1, y_c2) at polar distance p with axle 1 (default: at the exterior rail) or axle 2
        held: y_c1 - y_c2 = q_A2 = (a/R)(p - a/2), eq. (3)."""
        m = self.m
        q = m_to_mm(curving_geometry.approach_m(p, m.pitch_m, m.radius_m))  # eq. (3)
        if y2_mm is not None:
            return y2_mm + q, np.broadcast_to(y2_mm, np.shape(q))
        y1 = np.full(np.shape(p), m.flange_contact_mm) if y1_mm is None else y1_mm
        return y1, y1 - q

    def states(self, p: FloatArray, y1_mm: float | FloatArray | None = None,
               y2_mm: float | FloatArray | None = None) -> tuple[AxleState, AxleState]:
        y1, y2 = self.positions_mm(p, y1_mm, y2_mm)
        return self.states_at(p, y1, y2)

    def states_at(self, p: FloatArray, y1: float | FloatArray, y2: float | FloatArray
                  ) -> tuple[AxleState, AxleState]:
        """The axle states at polar distance p (axle 1's) with the axles at y1 and y2 [mm]."""
        ax1 = axle_state(self.m, p, y1, self.n_e, self.n_i, self.eta, self.load_terms)
        if self.axle2 is not None:  # a twisted track: axle 2's own wheel loads (docs/method.md (T3))
            n_e2, n_i2, eta2 = self.axle2
            return ax1, axle_state(self.m, p - self.m.pitch_m, y2, n_e2, n_i2, eta2, self.load_terms2)
        ax2 = axle_state(self.m, p - self.m.pitch_m, y2, self.n_e, self.n_i, self.eta, self.load_terms)
        return ax1, ax2

    def linear_terms(self, p: FloatArray, ax1: AxleState, ax2: AxleState) -> tuple[FloatArray, FloatArray]:
        """(A, B) with P1 + P2 = A and P1 p + P2 (p - a) = B (eqs. 20-22)."""
        a = self.m.pitch_m
        lever = p + a / 2.0 if self.m.lever_p_plus_half_pitch else p - a / 2.0  # A1
        t_y1, t_y2 = ax1.t_y_kN, ax2.t_y_kN
        big_a = -(t_y1 + t_y2 + self.f)
        big_b = -(t_y1 * p + t_y2 * (p - a) + self.f * lever
                  + ax1.moment_x_kNm + ax2.moment_x_kNm - self.m_tlc)
        if self.f_c is not None:  # the couplings' lateral force at the body centre (CG11)
            big_a = big_a - self.f_c
            big_b = big_b - self.f_c * (p - a / 2.0)
        return big_a, big_b

    def free_residual(self, p: FloatArray, states: tuple[AxleState, AxleState] | None = None) -> FloatArray:
        """g(p) = A p - B: zero when the free position (P2 = 0) is in equilibrium."""
        big_a, big_b = self.linear_terms(p, *(states or self.states(p)))
        return big_a * p - big_b

    def flange_forces(self, p: FloatArray, states: tuple[AxleState, AxleState]) -> tuple[FloatArray, FloatArray]:
        """(P1, P2) that hold both axles where ``states`` puts them (eqs. 20-22 solved for them)."""
        big_a, big_b = self.linear_terms(p, *states)
        p2 = (big_a * p - big_b) / self.m.pitch_m
        return big_a - p2, p2

    def scan_terms(self, p: FloatArray, y1_mm: float | FloatArray | None = None,
                   y2_mm: float | FloatArray | None = None, states: tuple[AxleState, AxleState] | None = None
                   ) -> tuple[FloatArray, float | FloatArray]:
        """(alpha, w): the free axle's needed force, oriented as an edge is bisected (+P2 with
        axle 1 held, -P1 with axle 2 held), split as alpha + w: alpha from the creep forces
        and F (no coupling axis), w = -M/a -+ F_c/2 from the couplings (no speed axis). From
        the two equations: a P2 = -a T_y2 - F (p - x_F) + M_x - M - F_c a/2 and
        P1 = -(T_y + F + F_c) - P2. The same value as ``held_force`` up to rounding: for
        scanning an edge, with the work on the full shape left to the points that need it.
        ``states``: the axle states at p (``_node_states``), computed here when not given."""
        ax1, ax2 = self.states(p, y1_mm, y2_mm) if states is None else states
        a = self.m.pitch_m
        lever = p + a / 2.0 if self.m.lever_p_plus_half_pitch else p - a / 2.0  # A1
        core = (-a * ax2.t_y_kN - self.f * (p - lever) + ax1.moment_x_kNm + ax2.moment_x_kNm) / a
        f_c = 0.0 if self.f_c is None else self.f_c
        if y2_mm is None:  # +P2
            return core, -self.m_tlc / a - 0.5 * f_c
        return core + ax1.t_y_kN + ax2.t_y_kN + self.f, -self.m_tlc / a + 0.5 * f_c  # -P1

    def held_force(self, p: FloatArray, y1_mm: float | FloatArray | None = None,
                   y2_mm: float | FloatArray | None = None) -> FloatArray:
        """The flange force the free axle would need: P2 with axle 1 held at y1_mm (default the
        exterior rail), or P1 with axle 2 held at y2_mm."""
        p1, p2 = self.flange_forces(p, self.states(p, y1_mm, y2_mm))
        return p1 if y2_mm is not None else p2


@dataclass
class _Solved:
    """One configuration solved at the points ``where`` (full-shape mask): the values are either
    broadcastable to the full shape (``dense``) or compact over ``where``."""

    where: BoolArray
    dense: bool
    p: FloatArray
    y1: FloatArray
    y2: FloatArray
    p1: FloatArray
    p2: FloatArray
    ax1: AxleState | None
    ax2: AxleState | None
    ok: Any = None  # full-shape admissibility (a boolean array, set once solved)
    g: Any = None  # corners: the residual g = a P2 (full shape)

    def take(self, x: FloatLike, sel: BoolArray, shape: tuple[int, ...]) -> FloatArray:
        if self.dense:
            return np.broadcast_to(x, shape)[sel]
        return np.asarray(x)[sel[self.where]]


def _admissible(contact: int, force: FloatArray) -> BoolArray:
    """The flange force pushes the wheel away from the rail it touches (docs/method.md):
    exterior rail P < 0, interior rail P > 0; no contact: P = 0 (the axle is inside its play)."""
    if contact == EXTERIOR:
        return force < 0.0
    if contact == INTERIOR:
        return force > 0.0
    return np.isfinite(force)


def _corner(ev: _Evaluator, shape: tuple[int, ...], p: FloatArray, y1_mm: FloatArray | None, c1: int, c2: int,
            st: tuple[AxleState, AxleState] | None = None) -> _Solved:
    """Both axles in flange contact at polar distance p: P1, P2 from the two linear equations
    (``ev.flange_forces``; the residual g = a P2 is kept as ``g``)."""
    st = ev.states(p, y1_mm) if st is None else st
    big_a, big_b = ev.linear_terms(p, *st)
    g = big_a * p - big_b  # eqs. (20)-(22): a P2
    p2 = g / ev.m.pitch_m
    p1 = big_a - p2
    p1, p2 = np.broadcast_to(p1, shape), np.broadcast_to(p2, shape)
    y1, y2 = ev.positions_mm(p, y1_mm)
    ok = _admissible(c1, p1) & _admissible(c2, p2)
    return _Solved(np.ones(shape, bool), True, p, y1, y2, p1, p2, *st, ok=ok, g=np.broadcast_to(g, shape))


def _edge(ev: _Evaluator, shape: tuple[int, ...], sel: BoolArray, lo: FloatArray, hi: FloatArray, fixed_axle: int,
          y_fixed_mm: float | FloatArray, sign: float) -> tuple[_Solved, BoolArray]:
    """One axle held on a rail (``fixed_axle`` at ``y_fixed_mm``), the other free: the root of
    its needed flange force on [lo, hi] (bracketed at the points ``sel``; ``sign`` orients it so
    that sign * force > 0 at lo). The free axle's flange force is 0, the held one's balances
    the lateral forces (force equation)."""
    sub = ev.subset(shape, sel)
    lo, hi = np.broadcast_to(lo, shape)[sel], np.broadcast_to(hi, shape)[sel]
    y_fixed = np.broadcast_to(y_fixed_mm, shape)[sel]
    kw = "y1_mm" if fixed_axle == 1 else "y2_mm"
    p = bisect(lambda x: sign * sub.held_force(x, **{kw: y_fixed}), lo, hi, BISECTION_TOL_M)
    st = sub.states(p, **{kw: y_fixed})
    big_a, _ = sub.linear_terms(p, *st)
    f1, f2 = sub.flange_forces(p, st)
    converged = np.abs(f2 if fixed_axle == 1 else f1) <= ROOT_TOL_KN  # not a jump of the residual
    zero = np.zeros_like(big_a)
    p1, p2 = (big_a, zero) if fixed_axle == 1 else (zero, big_a)
    y1, y2 = sub.positions_mm(p, **{kw: y_fixed})
    return _Solved(sel, False, p, y1, y2, p1, p2, *st), converged


#: where each edge is scanned for roots beside the one the bracket of its ends gives, as
#: fractions of the edge (docs/method.md, "Contact states": two roots between ends of equal
#: sign): dense at both ends, where the free axle nears a flange and the needed force can fold
#: (the steep flange part of the profile), every 0.2 of the edge in the middle
#: at most this many array elements in one evaluation of several scan nodes (a leading axis)
SCAN_BATCH_ELEMENTS = 2_000_000
SCAN_FRACTIONS = (0.0, 0.005, 0.02, 0.05, 0.1, 0.2, 0.5, 0.8, 0.9, 0.95, 0.98, 0.995, 1.0)
#: at most this many values per array in one evaluation of the axle states at several nodes
#: (``_node_states``, a solve's corners and scan nodes): larger arrays outgrow the caches and
#: the allocator's reuse of freed memory, and an element then costs two to three times as much
NODE_BATCH_ELEMENTS = 8192
#: one edge to scan (``_extra_roots``): (configuration, held axle, its y_c, lo, hi, oriented
#: force at lo and hi, p of the main root or NaN)
_Scan: TypeAlias = tuple[int, int, float | FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]


def _inner_nodes(lo: float | FloatArray, hi: float | FloatArray, shape: tuple[int, ...], start: int = 0,
                 stop: int | None = None) -> FloatArray:
    """The polar distances of the inner scan nodes ``start:stop`` of the edge [lo, hi]
    (SCAN_FRACTIONS without its ends), on a leading axis of nodes."""
    t = np.asarray(SCAN_FRACTIONS[1:-1])[start:stop].reshape((-1,) + (1,) * len(shape))
    out: FloatArray = lo + (hi - lo) * t
    return out


#: a group of nodes whose axle states ``_node_states`` evaluates together: (polar distances
#: with a leading axis of nodes, the held axle 1 or 2, its y_c)
_NodeGroup: TypeAlias = tuple[FloatArray, int, float | FloatArray]


def _node_states(ev: _Evaluator, shape: tuple[int, ...], groups: Sequence[_NodeGroup]
                 ) -> list[tuple[AxleState, AxleState]] | None:
    """The axle states of every group of nodes (``_NodeGroup``), each with its leading axis of
    nodes, from few evaluations of each axle: consecutive groups are evaluated together up to
    NODE_BATCH_ELEMENTS values per axle-state array. The same numbers as ``ev.states`` node by
    node (the formulas are elementwise), with the fixed cost of an axle state paid once per
    batch instead of once per group. None where all the nodes together would exceed
    SCAN_BATCH_ELEMENTS on the full shape (the groups are then evaluated where needed)."""
    sizes = [int(np.shape(p)[0]) for p, _, _ in groups]
    if sum(sizes) * max(1, int(np.prod(shape))) > SCAN_BATCH_ELEMENTS:
        return None
    parts = [(p, *ev.positions_mm(p, **{"y1_mm" if held == 1 else "y2_mm": y})) for p, held, y in groups]

    def per_node(x: float | FloatArray) -> tuple[int, ...]:  # the shape of one node's values
        return np.shape(x)[1:] if np.ndim(x) == len(shape) + 1 else np.shape(x)
    grid = np.broadcast_shapes(*(per_node(x) for part in parts for x in part))
    per_state = max(1, int(np.prod(np.broadcast_shapes(grid, *ev.load_shapes()))))
    out: list[tuple[AxleState, AxleState]] = []
    j = 0
    while j < len(groups):  # consecutive groups up to NODE_BATCH_ELEMENTS (a group at least)
        k = j + 1
        while k < len(groups) and sum(sizes[j:k + 1]) * per_state <= NODE_BATCH_ELEMENTS:
            k += 1
        stacked = np.empty((3, sum(sizes[j:k])) + grid)  # p, y_c1, y_c2 of the batch's nodes
        start = 0
        for part, n in zip(parts[j:k], sizes[j:k], strict=True):
            for i in range(3):
                stacked[i, start:start + n] = part[i]
            start += n
        both = ev.states_at(stacked[0], stacked[1], stacked[2])
        start = 0
        for n in sizes[j:k]:
            at = slice(start, start + n)
            ax1, ax2 = (AxleState(*(getattr(ax, name)[at] for name in AXLE_FIELDS)) for ax in both)
            out.append((ax1, ax2))
            start += n
        j = k
    return out


def _extra_roots(ev: _Evaluator, shape: tuple[int, ...], finite: BoolArray, scans: list[_Scan],
                 scan_states: Sequence[tuple[AxleState, AxleState]] | None = None) -> list[StateNumbers]:
    """The stable roots of each edge's needed flange force besides its main root: the edge
    [lo, hi] is cut at SCAN_FRACTIONS (each node one polar distance for every point, so the
    profile geometry is computed once per node); every interval whose
    oriented force goes from > 0 to <= 0 (a stable equilibrium: pushed back towards it from
    both sides) and does not hold the main root is bisected to BISECTION_TOL_M. Kept where the
    root is converged (|force| <= ROOT_TOL_KN) and the held axle's flange force has its sign.
    ``scans``: (configuration, held axle, its y_c, lo, hi, oriented force at lo and hi, p of
    the main root or NaN); ``scan_states``: per scan the axle states at its inner nodes
    (``_node_states``), computed here when not given."""
    out: list[StateNumbers] = []
    for i, (config, held, y_held, lo, hi, f_lo, f_hi, main_p) in enumerate(scans):
        kw = "y1_mm" if held == 1 else "y2_mm"
        sign = 1.0 if held == 1 else -1.0  # the free axle's force: P2 (axle 1 held) or P1, oriented
        inner = np.asarray(SCAN_FRACTIONS[1:-1])
        size = max(1, int(np.prod(shape)))
        batch = inner.size if scan_states is not None else max(1, SCAN_BATCH_ELEMENTS // size)
        positive = [np.broadcast_to(f_lo > 0.0, shape)]  # > 0 at each node (NaN: no)
        nan_at = [np.broadcast_to(np.isnan(f_lo), shape)]
        for k in range(0, inner.size, batch):  # several nodes in one evaluation: a leading axis
            p_t = _inner_nodes(lo, hi, shape, k, k + batch)
            alpha, w = ev.scan_terms(p_t, **{kw: y_held}, states=None if scan_states is None else scan_states[i])
            v = alpha + w
            positive.extend(np.broadcast_to(v > 0.0, p_t.shape[:1] + shape))
            nan_at.extend(np.broadcast_to(np.isnan(v), p_t.shape[:1] + shape))
        positive.append(np.broadcast_to(f_hi > 0.0, shape))
        nan_at.append(np.broadcast_to(np.isnan(f_hi), shape))
        # > 0 to <= 0 between two nodes: a stable root between; on a small grid (the nodes
        # evaluated at once) found for every interval in one operation, else interval by interval
        crossing: BoolArray | None = None
        intervals: Sequence[int] = range(len(positive) - 1)
        if scan_states is not None:
            pos, nan = np.stack(positive), np.stack(nan_at)
            crossing = pos[:-1] & ~pos[1:] & ~nan[1:]
            intervals = np.flatnonzero(crossing.reshape(len(positive) - 1, -1).any(axis=1)).tolist()
        for j in intervals:
            cross = positive[j] & ~positive[j + 1] & ~nan_at[j + 1] if crossing is None else crossing[j]
            if not cross.any():
                continue
            cross = cross & finite
            a, b = (np.broadcast_to(lo + (hi - lo) * SCAN_FRACTIONS[i], shape) for i in (j, j + 1))
            cross &= ~((main_p >= a) & (main_p <= b))  # not the main root's interval (NaN: none)
            if not np.any(cross):
                continue
            sub = ev.subset(shape, cross)
            y_fix = np.broadcast_to(y_held, shape)[cross]

            # the loop values bound: used in this pass only
            def oriented_force(x: FloatArray, sign: float = sign, sub: _Evaluator = sub, kw: str = kw,
                               y_fix: FloatArray = y_fix) -> FloatArray:
                return sign * sub.held_force(x, **{kw: y_fix})

            p_root = bisect(oriented_force, a[cross], b[cross], BISECTION_TOL_M)
            st = sub.states(p_root, **{kw: y_fix})
            f1, f2 = sub.flange_forces(p_root, st)
            big_a, _ = sub.linear_terms(p_root, *st)
            free_force, held_force = (f2, big_a) if held == 1 else (f1, big_a)
            ok = (np.abs(free_force) <= ROOT_TOL_KN) & _admissible(CONFIGURATIONS[config][held - 1], held_force)
            if not np.any(ok):
                continue
            where = np.zeros(shape, bool)
            idx = np.flatnonzero(cross)[ok]
            where.flat[idx] = True
            y1, y2 = sub.positions_mm(p_root, **{kw: y_fix})
            zero = np.zeros_like(big_a)
            p1, p2 = (big_a, zero) if held == 1 else (zero, big_a)
            ax1, ax2 = st
            out.append(StateNumbers(config, where, *(np.broadcast_to(x, p_root.shape)[ok] for x in (
                p1, p2, ax1.t_ey_kN, ax1.t_iy_kN, ax2.t_ey_kN, ax2.t_iy_kN, y1, y2))))
    return out


def _axle1_held(ev: _Evaluator, y1_mm: FloatArray
                ) -> tuple[FloatArray, IntArray, FloatArray, FloatArray, AxleState, AxleState]:
    """Axle 1 held at y1_mm (arrays, one per point of ev), axle 2 where it is in equilibrium:
    on the interior rail if it needs P2 > 0 there, else on the exterior rail if it needs P2 < 0
    there, else free (bisection), as the paper's rule for axle 1 on the exterior rail.
    Returns (p, contact of axle 2, P1, P2, axle states)."""
    m = ev.m
    a, radius = m.pitch_m, m.radius_m
    p_ext = curving_geometry.polar_distance_for_approach_m(mm_to_m(y1_mm - m.flange_contact_mm), a, radius)  # eq. (4)
    p_int = curving_geometry.polar_distance_for_approach_m(mm_to_m(y1_mm - ev.interior_contact_mm), a, radius)
    st_ext, st_int = ev.states(p_ext, y1_mm), ev.states(p_int, y1_mm)
    g_ext, g_int = ev.free_residual(p_ext, st_ext), ev.free_residual(p_int, st_int)
    c2 = np.where(g_int > 0.0, INTERIOR, np.where(g_ext < 0.0, EXTERIOR, NO_CONTACT))
    p = np.where(c2 == INTERIOR, p_int, p_ext)
    ax1, ax2 = (select(c2 == INTERIOR, i_, e_, p.shape) for i_, e_ in zip(st_int, st_ext, strict=True))
    free = c2 == NO_CONTACT
    if np.any(free):
        sub = ev.subset(p.shape, free)
        y_sub = np.broadcast_to(y1_mm, p.shape)[free]
        p[free] = bisect(lambda x: sub.free_residual(x, sub.states(x, y_sub)), p_ext[free], p_int[free],
                          BISECTION_TOL_M)
        f1, f2 = sub.states(p[free], y_sub)
        ax1, ax2 = scatter(ax1, free, f1), scatter(ax2, free, f2)
    p1, p2 = ev.flange_forces(p, (ax1, ax2))
    p2 = np.where(free, 0.0, p2)
    big_a, _ = ev.linear_terms(p, ax1, ax2)
    return p, c2, big_a - p2, p2, ax1, ax2


def _no_flange_on_axle1(ev: _Evaluator, shape: tuple[int, ...], sel: BoolArray, lo_mm: FloatArray | None = None,
                        hi_mm: FloatArray | None = None) -> tuple[_Solved, IntArray, BoolArray]:
    """Axle 1 inside its play (P1 = 0): outer bisection on y_c1 between the interior and the
    exterior rail (or ``lo_mm`` and ``hi_mm``, full-shape arrays) on P1(y_c1) of
    ``_axle1_held``, bracketed where neither rail can hold axle 1 (P1 <= 0 at the interior
    rail, P1 >= 0 at the exterior rail). Axle 2 comes out free (no flange contact at all) or on
    a rail."""
    sub = ev.subset(shape, sel)
    hi = np.full(int(np.count_nonzero(sel)), sub.m.flange_contact_mm) if hi_mm is None else hi_mm[sel]
    lo = np.broadcast_to(sub.interior_contact_mm, hi.shape).astype(float) if lo_mm is None else lo_mm[sel]
    y1 = bisect(lambda y: -_axle1_held(sub, y)[2], lo, hi, BISECTION_TOL_Y_MM)
    p, c2, p1, p2, ax1, ax2 = _axle1_held(sub, y1)
    # a root, not a jump of P1(y_c1) (where axle 2's equilibrium jumps between two branches)
    f1, f2 = sub.flange_forces(p, (ax1, ax2))
    converged = (np.abs(p1) <= ROOT_TOL_KN) & ((c2 != NO_CONTACT) | (np.abs(f2) <= ROOT_TOL_KN))
    big_a, _ = sub.linear_terms(p, ax1, ax2)
    p2 = np.where(c2 == NO_CONTACT, 0.0, big_a)  # P1 = 0: the force equation gives P2
    _, y2 = sub.positions_mm(p, y1)
    return _Solved(sel, False, p, y1, y2, np.zeros_like(p2), p2, ax1, ax2), c2, converged


def solve(m: Model, f_kN: float | FloatArray, m_tlc_kNm: float | FloatArray, n_e_kN: float | FloatArray,
          n_i_kN: float | FloatArray, eta_m: float | FloatArray, f_c_kN: float | FloatArray | None = None,
          axle2: Axle2Loads | None = None) -> Equilibrium:
    """Contact state, polar distance and guiding forces for arrays of F, M_TLC and wheel loads
    (and ``f_c_kN``, the lateral force of the couplings at the body centre: the both-ends model).

    The paper's positions first (axle 1 on the exterior rail): g(p) = a P2(p) is the flange
    force axle 2 would need at p with P1 balancing the lateral forces. The secant position
    (interior rail on axle 2, P2 > 0) is in equilibrium when g(p_s) > 0, the rope position
    (exterior rail, P2 < 0) when g(p_c) < 0, a free position at a root of g. Usually g
    decreases with p (the rear axle's lateral creep force grows with p) and exactly one holds;
    where it does not (g can rise just after p_c, where the rear axle leaves the steep flange
    part of the profile) several may hold and the engine takes, in this order, secant, rope,
    then the free root found by bisection on [p_c, p_s] to BISECTION_TOL_M.

    Then every other configuration of the two axles (docs/method.md, "Contact states"): the
    three other corners (both axles on a rail, linear in P1 and P2), the three other edges (one
    axle on a rail, the other free: a bisection on p where the free axle's needed force changes
    sign between the rails) and, where none of these eight is admissible, no flange on axle 1
    (nested bisection on y_c1 and p). A state is admissible when its flange forces push the
    wheels away from the rails. ``position`` is the admissible configuration where exactly
    one is, SEVERAL or NONE otherwise; the paper's position keeps its numbers wherever it is
    admissible. Points where the residual is not finite (a wheel unloaded) get NONE and NaN.

    ``n_e_kN``, ``n_i_kN``, ``eta_m`` are both axles' unless ``axle2`` = (N_e, N_i, eta) gives
    axle 2's own (a twisted track, docs/method.md "Twisted track": they are then axle 1's).
    """
    shape = np.broadcast_shapes(np.shape(f_kN), np.shape(m_tlc_kNm), np.shape(n_e_kN),
                                np.shape(m.radius_m), np.shape(0.0 if f_c_kN is None else f_c_kN),
                                *(() if axle2 is None else (np.shape(x) for x in axle2)))
    ev = _Evaluator(m, f_kN, m_tlc_kNm, n_e_kN, n_i_kN, eta_m, f_c_kN, axle2)
    a = m.pitch_m
    hi_mm, lo_mm = m.flange_contact_mm, ev.interior_contact_mm
    p_c, p_s = m.p_rope_m, m.p_secant_m
    p_r = a - p_s  # axle 1 on the interior rail, axle 2 on the exterior rail: a/2 - R sigma/a
    # the four edges scanned for roots (``_extra_roots``), in the order of ``scans`` below:
    # (held axle, its y_c, lo, hi)
    edges_scanned: tuple[tuple[int, float | FloatArray, FloatArray, FloatArray], ...] = (
        (1, hi_mm, p_c, p_s), (1, lo_mm, p_r, p_c), (2, hi_mm, p_r, p_c), (2, lo_mm, p_c, p_s))
    # the axle states at the four corners (axle 1 held) and at the edges' scan nodes, at once
    # where the grid is small enough (None: each where it is needed)
    at_corners: list[tuple[FloatArray, float | FloatArray]] = [(p_c, hi_mm), (p_s, hi_mm), (p_c, lo_mm), (p_r, lo_mm)]
    nodes = _node_states(ev, shape, [(_leading(p_, shape), 1, y_) for p_, y_ in at_corners]
                         + [(_inner_nodes(lo_, hi_, shape), held_, y_) for held_, y_, lo_, hi_ in edges_scanned])
    corner_states: list[tuple[AxleState, AxleState] | None] = [None] * 4
    scan_states = None
    if nodes is not None:
        corner_states = [(first_node(ax1_), first_node(ax2_)) for ax1_, ax2_ in nodes[:4]]
        scan_states = nodes[4:]
    # --- the paper's positions (axle 1 on the exterior rail), as before -------------------
    # the axle states at p_c and p_s keep the (small) shape of the geometry where they can
    at_c = ev.states(m.p_rope_m) if corner_states[0] is None else corner_states[0]
    at_s = ev.states(m.p_secant_m) if corner_states[1] is None else corner_states[1]
    # the secant and rope corners give g(p_s), g(p_c) and the paper's positions' P1, P2
    sec = _corner(ev, shape, p_s, None, EXTERIOR, INTERIOR, at_s)
    rope = _corner(ev, shape, p_c, None, EXTERIOR, EXTERIOR, at_c)
    g_c, g_s = rope.g, sec.g
    position = np.where(g_s > 0.0, SECANT, np.where(g_c < 0.0, ROPE, FREE))
    finite = np.isfinite(g_c) & np.isfinite(g_s)
    position = np.where(finite, position, NONE)
    secant = position == SECANT
    p = np.where(secant, np.broadcast_to(m.p_secant_m, shape), np.broadcast_to(m.p_rope_m, shape))
    # at secant / rope (and NONE: rope) points the numbers are the corner's (eqs. 20-22)
    ax1, ax2 = (SelectedAxle(secant, s_, c_) for s_, c_ in zip(at_s, at_c, strict=True))
    p1, p2 = np.where(secant, sec.p1, rope.p1), np.where(secant, sec.p2, rope.p2)
    y_c1, y_c2 = np.full(shape, m.flange_contact_mm), np.where(secant, sec.y2, rope.y2)
    free = position == FREE
    if np.any(free):
        sub = ev.subset(shape, free)
        lo, hi = p[free], np.broadcast_to(m.p_secant_m, shape)[free]
        p_free = bisect(sub.free_residual, lo, hi, BISECTION_TOL_M)  # root of g (eqs. 20-22)
        p[free] = p_free
        f1, f2 = sub.states(p_free)
        ax1.patch(free, f1)
        ax2.patch(free, f2)
        big_a, _ = sub.linear_terms(p_free, f1, f2)
        p1[free], p2[free] = big_a, 0.0  # free: P2 = 0, P1 = A (eqs. 20-22)
        y_c2[free] = sub.positions_mm(p_free)[1]

    # --- every configuration's admissibility ---------------------------------------------
    solved: dict[int, _Solved] = {
        SECANT: sec,
        ROPE: rope,
        ROPE_INTERIOR: _corner(ev, shape, p_c, lo_mm, INTERIOR, INTERIOR, corner_states[2]),
        SECANT_REVERSED: _corner(ev, shape, p_r, lo_mm, INTERIOR, EXTERIOR, corner_states[3]),
    }
    solved[FREE] = _Solved(free, True, p, y_c1, y_c2, p1, p2, ax1, ax2, ok=free & (p1 < 0.0))
    sec, rope = solved[SECANT], solved[ROPE]
    rint, srev = solved[ROPE_INTERIOR], solved[SECANT_REVERSED]
    # edges: the free axle needs a force >= 0 at its exterior-rail end, <= 0 at its interior end
    edges = (  # (configuration, held axle, its y_c, p at the free axle's exterior/interior end)
        (FREE_INTERIOR, 1, lo_mm, (p_r, srev.p2), (p_c, rint.p2), +1.0),
        (TRAILING_EXTERIOR, 2, hi_mm, (p_c, rope.p1), (p_r, srev.p1), -1.0),
        (TRAILING_INTERIOR, 2, lo_mm, (p_s, sec.p1), (p_c, rint.p1), -1.0),
    )
    # the paper's free edge: its root where the paper's rule gives the free position
    scans: list[_Scan] = [(FREE, 1, hi_mm, p_c, p_s, rope.p2, sec.p2, np.where(free, p, np.nan))]
    for config, held, y_held, (p_ext, f_ext), (p_int, f_int), sign in edges:
        bracket = (f_ext >= 0.0) & (f_int <= 0.0)
        lo_p, hi_p = (p_ext, p_int) if sign > 0 else (p_int, p_ext)
        main_p = np.full(shape, np.nan)
        if np.any(bracket):
            s, converged = _edge(ev, shape, bracket, lo_p, hi_p, held, y_held, sign)
            ok_edge = np.zeros(shape, bool)
            ok_edge[bracket] = converged & _admissible(CONFIGURATIONS[config][held - 1], s.p1 if held == 1 else s.p2)
            s.ok = ok_edge
            main_p[bracket] = s.p
        else:
            none = np.empty(0)
            s = _Solved(bracket, False, none, none, none, none, none, None, None, ok=np.zeros(shape, bool))
        solved[config] = s
        f_lo, f_hi = (f_ext, f_int) if sign > 0 else (-f_int, -f_ext)
        scans.append((config, held, y_held, lo_p, hi_p, f_lo, f_hi, main_p))
    for s in solved.values():
        s.ok = s.ok & finite
    # every other stable root on the four edges (found by scanning each edge)
    extras = _extra_roots(ev, shape, finite, scans, scan_states)
    # no flange on axle 1 with axle 2 free (or on a rail): only where no boundary state is
    nested = finite & ~np.logical_or.reduce([s.ok for s in solved.values()])
    nested_config = np.full(shape, NONE)
    if np.any(nested):
        s, c2, converged = _no_flange_on_axle1(ev, shape, nested)
        cfg = np.select([c2 == EXTERIOR, c2 == INTERIOR], [TRAILING_EXTERIOR, TRAILING_INTERIOR], NO_FLANGE)
        ok_sub = (converged & np.isfinite(s.p) & np.isfinite(s.p2)
                  & ((c2 == NO_CONTACT) | ((c2 == EXTERIOR) & (s.p2 < 0.0)) | ((c2 == INTERIOR) & (s.p2 > 0.0))))
        nested_config[nested] = np.where(ok_sub, cfg, NONE)
        s.ok = np.zeros(shape, bool)
        s.ok[nested] = ok_sub
        solved_nested = s
    else:
        solved_nested = None

    # --- selection -------------------------------------------------------------------------
    if solved_nested is None:  # nested_config is NONE everywhere
        ok = {c: solved[c].ok for c in PRIORITY if c != NO_FLANGE}
        ok[NO_FLANGE] = np.zeros(shape, bool)
    else:
        ok = {c: solved[c].ok | (nested_config == c) for c in PRIORITY if c != NO_FLANGE}
        ok[NO_FLANGE] = nested_config == NO_FLANGE
    bits = np.zeros(shape, np.uint16)  # bit 1 << c for every admissible configuration c
    n_ok = np.zeros(shape, np.uint8)
    for c, v in ok.items():
        bits |= np.left_shift(v, c, dtype=np.uint16)
        n_ok += v
    # the edges' other roots count where a main state is admissible (docs/method.md, "Contact states")
    assessable = n_ok >= 1
    n_states = n_ok.astype(np.int64)
    kept_extras = []
    for e in extras:
        keep = assessable[e.where]
        if not np.any(keep):
            continue
        where = e.where & assessable
        kept_extras.append(StateNumbers(e.configuration, where, *(getattr(e, f.name)[keep] for f in fields(StateNumbers)
                                                                   if f.name not in ("configuration", "where"))))
        n_states += where
        bits |= np.left_shift(where, e.configuration, dtype=np.uint16)
    mask = bits.astype(np.int64)
    classical_ok = np.select([position == c for c in (FREE, SECANT, ROPE)], [ok[FREE], ok[SECANT], ok[ROPE]], False)
    configuration = position.copy()
    chosen = ~classical_ok & (n_ok > 0)
    any_chosen = bool(np.any(chosen))
    if any_chosen:
        cfg = configuration[chosen]
        for c in reversed(PRIORITY):  # the first admissible one in PRIORITY wins
            cfg = np.where(ok[c][chosen], c, cfg)
        configuration[chosen] = cfg
    contact1, contact2 = _CONTACTS[:, configuration]
    # the admissible states beside the one returned (before its numbers are written in place)
    alternatives: list[StateNumbers] = []
    several = n_ok > 1  # several configurations (the edges' other roots: kept_extras)
    alternatives.extend(kept_extras)
    for c in PRIORITY if np.any(several) else ():
        beside = several & ok[c] & (configuration != c)
        nested_c = nested_config == c
        for src, sel in ((solved.get(c), beside & ~nested_c), (solved_nested, beside & nested_c)):
            if src is None or src.ax1 is None or src.ax2 is None or not np.any(sel):
                continue
            alternatives.append(StateNumbers(c, sel, *(src.take(x, sel, shape) for x in (
                src.p1, src.p2, src.ax1.t_ey_kN, src.ax1.t_iy_kN, src.ax2.t_ey_kN, src.ax2.t_iy_kN,
                src.y1, src.y2))))
    arrays = {"p": p, "y1": y_c1, "y2": y_c2, "p1": p1, "p2": p2}
    for c in PRIORITY if any_chosen else ():
        at = chosen & (configuration == c)
        sources = [(solved.get(c), at & ~(nested_config == c)), (solved_nested, at & (nested_config == c))]
        for src, sel in sources:
            if src is None or not np.any(sel):
                continue
            for name, arr in arrays.items():
                arr[sel] = src.take(getattr(src, name), sel, shape)
            for full, part in ((ax1, src.ax1), (ax2, src.ax2)):
                full.patch(sel, {n: src.take(getattr(part, n), sel, shape) for n in AXLE_FIELDS})
    out_position = np.where(n_states == 1, configuration, np.where(n_states > 1, SEVERAL, NONE))
    y1 = p1 + ax1.t_y_kN
    return Equilibrium(p, out_position, p1, p2, y1, ax1, ax2, configuration, contact1, contact2,
                       y_c1, y_c2, n_ok >= 1, mask, tuple(alternatives))


def _leading(x: FloatLike, shape: tuple[int, ...]) -> FloatArray:
    """``x`` (broadcastable to ``shape``) on a leading axis of one node."""
    x = np.asarray(x, dtype=float)
    return x.reshape((1,) * (len(shape) + 1 - x.ndim) + x.shape)
