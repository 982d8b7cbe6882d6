"""Propelling through an S-curve: three wagons on a reverse curve under a longitudinal force.

The layout (docs/method.md, "Propelling through an S-curve"): a curve of radius R1 turning
left, an intermediate straight of length l, a curve of radius R2 turning right. The assessed
wagon lies between two neighbours (the same wagon by default) at a station ``s`` of its centre
along the track centre line (s = 0: the middle of the straight; the train moves towards +s).
Every wagon body is the chord between its two pivots (wheelset centres on the track centre
line), as in the coupling geometry's (CG1); neighbouring wagons' ends face each other along
the bisector of their axes; what they do not share is a lateral offset e of the buffer pairs.

A force Z is passed through the train (positive: compressive, through the buffers; negative:
tensile, through the draw gear). At each end the buffer and draw-gear forces are those of
``coupling.geometry.solve`` at the end's angle, their lines of action tilted by the buffer
pair's offset; the lateral force and the yaw moment they put on the wagon enter the
equilibrium of both axles as the coupling forces do (``equilibrium.solve``: F_c at the body
centre, -M_TLC in the moment equation), in every contact state and wind direction.

Plan view. Layout frame: X along the straight (the direction of travel), Y to the left.
Wagon frame: x forward along the wagon's axis, y to the right (the exterior of curve 1: the
sign of the uniform-curve model, ``coupling.geometry.both_ends``). Lengths in m unless the name
says mm, forces in kN, angles in rad. Everything is vectorised over positions and forces.

Public API
----------
``Layout``, ``Wagon`` (inputs), ``centre_line()``, ``place()``, ``train()`` -> ``Train``,
``end_forces()`` -> ``PropelForces``, ``evaluate()`` -> ``PropelMap``, ``force_limit()``,
``propel()`` -> ``PropelResult``.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, replace

import numpy as np

from .. import creep, equilibrium, forces, sweeping, wheel_forces, wind
from ..arrays import BoolArray, FloatArray, FloatLike, IntArray, StrArray
from ..case import Case, CaseError
from ..coupling import geometry as cg
from ..derived import LOADED, Derived, curve, derive, load_states
from ..limits import limit_values
from ..problems import CROSS_FIELD, Problem
from ..units import m_to_mm, mm_to_m
from ..validation import check_and_derive

#: Newton / fixed-point steps of the placement: with 8 the chord and gap residuals are below
#: 1e-13 m (checked over R 100-3000 m, l 0-20 m, L 8-30 m with a 4-19 m)
_PLACEMENT_STEPS = 8
#: the largest equivalent radius handed to the coupling solve for an end without angle
_STRAIGHT_RADIUS_M = 1.0e9
#: rounds of the k-section of the force limit: each divides the bracket (one step of the force
#: grid) by 17, seven by 4e8 (the loop stops at 1e-6 of the force before)
_FORCE_SECTION_ROUNDS = 7
#: the curves the wagon can be assessed in: curve 1 (left hand, +1) and curve 2 (mirrored, -1),
#: times ``Layout.hand``
HANDS = (1.0, -1.0)
#: the limits in the order they are named (``PropelMap.governing``)
LIMIT_NAMES = ("Y/Q", "sum Y", "buffer overlap", "buffers solid", "not assessable")


@dataclass(frozen=True)
class Layout:
    """Two opposite-hand curves joined by a straight (``hand`` +1: R1 turns left and R2 right;
    -1: the mirror image, R1 turns right). The radii may be arrays aligned with the positions
    evaluated (one layout per position: the radius scan, ``radius_for_force``)."""

    radius_1_m: float | FloatArray = 150.0
    radius_2_m: float | FloatArray = 150.0
    straight_m: float = 0.0
    hand: float = 1.0

    def mirrored(self) -> Layout:
        """The mirror image (left and right exchanged)."""
        return replace(self, hand=-self.hand)


@dataclass(frozen=True)
class Wagon:
    """A wagon body in plan: length over buffers L and pivot distance (wheelbase) a."""

    length_over_buffers_m: float
    pitch_m: float


# --------------------------------------------------------------------------------------------
# the track centre line (S1)
# --------------------------------------------------------------------------------------------

def centre_line(layout: Layout, u: FloatLike) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """(X, Y, heading, curvature) of the track centre line at arc length ``u`` from the middle
    of the straight (S1): curve 1 for u < -l/2 (centre (-l/2, R1), heading (u + l/2)/R1),
    the straight, curve 2 for u > l/2 (centre (l/2, -R2), heading -(u - l/2)/R2); Y, the
    heading and the curvature times ``hand``."""
    u = np.asarray(u, dtype=float)
    h = 0.5 * layout.straight_m
    r1, r2 = layout.radius_1_m, layout.radius_2_m
    p1 = np.minimum(u + h, 0.0) / r1                       # turned angle in curve 1 (<= 0)
    p2 = np.maximum(u - h, 0.0) / r2                       # turned angle in curve 2 (>= 0)
    x = np.where(u < -h, -h + r1 * np.sin(p1), np.where(u > h, h + r2 * np.sin(p2), u))
    y = np.where(u < -h, r1 * (1.0 - np.cos(p1)), np.where(u > h, -r2 * (1.0 - np.cos(p2)), 0.0))
    heading = p1 - p2
    kappa = np.where(u < -h, 1.0 / r1, np.where(u > h, -1.0 / r2, 0.0))
    m = layout.hand  # the mirror image: Y, the heading and the curvature change sign
    return x, m * y, m * heading, m * kappa


def _point(layout: Layout, u: FloatLike) -> tuple[FloatArray, FloatArray]:
    x, y, heading, _ = centre_line(layout, u)
    return np.stack((x, y), axis=-1), heading


@dataclass(frozen=True)
class Body:
    """A wagon body placed on the layout: arrays over positions."""

    station_m: FloatArray    # arc length of its centre (the midpoint of the pivots' stations)
    rear_pivot_m: FloatArray  # arc length of each pivot
    front_pivot_m: FloatArray
    centre: FloatArray       # (..., 2) midpoint of the pivots, layout frame
    heading_rad: FloatArray  # direction of its axis (the chord), from X towards Y
    length_over_buffers_m: float
    pitch_m: float

    @property
    def axis(self) -> FloatArray:
        return np.stack((np.cos(self.heading_rad), np.sin(self.heading_rad)), axis=-1)

    def end(self, sign: float) -> FloatArray:
        """The centre of its front (+1) or rear (-1) headstock, buffers uncompressed (S2)."""
        return self.centre + sign * 0.5 * self.length_over_buffers_m * self.axis[..., :]


def place(layout: Layout, station_m: FloatLike, wagon: Wagon) -> Body:
    """The body whose pivots lie on the centre line at stations s - d and s + d, a chord a apart
    (S2): |P(s + d) - P(s - d)| = a solved for d by Newton's method (d = R asin(a/2R) in a
    curve)."""
    s = np.asarray(station_m, dtype=float)
    a = wagon.pitch_m
    d = np.full(s.shape, 0.5 * a)
    for _ in range(_PLACEMENT_STEPS):
        p_f, h_f = _point(layout, s + d)
        p_r, h_r = _point(layout, s - d)
        chord = p_f - p_r
        length = np.hypot(chord[..., 0], chord[..., 1])
        unit = chord / length[..., None]
        slope = (unit[..., 0] * (np.cos(h_f) + np.cos(h_r)) + unit[..., 1] * (np.sin(h_f) + np.sin(h_r)))
        d = d - (length - a) / slope
    p_f, _ = _point(layout, s + d)
    p_r, _ = _point(layout, s - d)
    chord = p_f - p_r
    return Body(s, s - d, s + d, 0.5 * (p_f + p_r), np.arctan2(chord[..., 1], chord[..., 0]),
                wagon.length_over_buffers_m, wagon.pitch_m)


def _bisector(a: Body, b: Body) -> FloatArray:
    n = a.axis + b.axis
    return n / np.hypot(n[..., 0], n[..., 1])[..., None]


def _neighbour(layout: Layout, body: Body, wagon: Wagon, sign: float) -> Body:
    """The neighbour ahead (sign +1) or behind (-1): its facing headstock lies in the plane
    through ``body``'s, normal to the bisector of the two axes (S3); found by a fixed-point
    iteration on its station (the distance along the bisector changes by ~1 m per m)."""
    s = body.station_m + sign * 0.5 * (body.length_over_buffers_m + wagon.length_over_buffers_m)
    mine = body.end(sign)
    for _ in range(_PLACEMENT_STEPS):
        other = place(layout, s, wagon)
        gap = np.sum((other.end(-sign) - mine) * _bisector(body, other), axis=-1)
        s = s - gap
    return place(layout, s, wagon)


@dataclass(frozen=True)
class Interface:
    """One end of the assessed wagon against its neighbour, arrays over positions."""

    angle_rad: FloatArray      # theta = psi/2, signed: positive where the interface bends to the left (S4)
    relative_yaw_rad: FloatArray   # psi between the two axes
    offset_mm: FloatArray      # e: lateral offset of the buffer pairs, normal to the bisector,
    #                            positive where the neighbour's lies to the right (the wagon's +y) (S5)


@dataclass(frozen=True)
class Train:
    """The three wagons at each position and the two interfaces of the assessed one."""

    layout: Layout
    wagon: Body
    ahead: Body
    behind: Body
    front: Interface
    rear: Interface

    @property
    def axle_curvature(self) -> FloatArray:
        """Track curvature at the rear and front pivots, (2, positions) [1/m] (+: left hand)."""
        return np.stack([centre_line(self.layout, self.wagon.rear_pivot_m)[3],
                         centre_line(self.layout, self.wagon.front_pivot_m)[3]])


def _interface(body: Body, other: Body, sign: float) -> Interface:
    """(S4), (S5): at the front (sign +1) psi = heading(ahead) - heading(wagon), at the rear
    psi = heading(wagon) - heading(behind); e is the offset of the other headstock from this
    one along the normal to the bisector that points to the wagon's right."""
    psi = sign * (other.heading_rad - body.heading_rad)
    n = _bisector(body, other)
    right = np.stack((n[..., 1], -n[..., 0]), axis=-1)
    e = np.sum((other.end(-sign) - body.end(sign)) * right, axis=-1)
    return Interface(0.5 * psi, psi, m_to_mm(e))


def train(layout: Layout, station_m: FloatLike, wagon: Wagon, ahead: Wagon | None = None,
          behind: Wagon | None = None) -> Train:
    """The assessed wagon at ``station_m`` (array) with its neighbours (default: the same
    wagon) and the angle and buffer offset at each of its ends."""
    ahead = wagon if ahead is None else ahead
    behind = wagon if behind is None else behind
    body = place(layout, station_m, wagon)
    front = _neighbour(layout, body, ahead, 1.0)
    rear = _neighbour(layout, body, behind, -1.0)
    return Train(layout, body, front, rear, _interface(body, front, 1.0), _interface(body, rear, -1.0))


# --------------------------------------------------------------------------------------------
# forces at the ends (S6)-(S9)
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class PropelForces:
    """Forces of both neighbours on the assessed wagon, arrays broadcast over (positions x
    forces). Wagon frame (x forward, y to the right); moments M = x F_y - y F_x about the
    body centre (positive turns the front end to the right)."""

    force_kN: FloatArray           # (..., 2 ends, 3 elements, 2 components) as cg.EndForces
    point_m: FloatArray
    head_offset_mm: FloatArray     # (..., 2 ends, 2 heads): contact point off the axis of this
    #                                wagon's head and of the neighbour's (S8), signed
    overlap_mm: FloatArray         # (..., 2 ends): buffer head width minus |e| (S9)
    head_margin_mm: FloatArray     # (..., 2 ends): half head width minus the larger |head offset|
    blocked: BoolArray             # (..., 2 ends): a buffer beyond its stroke
    states: tuple[cg.CouplingState, cg.CouplingState]  # the coupling solve at the front, rear

    @property
    def end_lateral_kN(self) -> FloatArray:
        out: FloatArray = self.force_kN[..., 1].sum(axis=-1)
        return out

    @property
    def end_longitudinal_kN(self) -> FloatArray:
        out: FloatArray = self.force_kN[..., 0].sum(axis=-1)
        return out

    @property
    def lateral_kN(self) -> FloatArray:
        """F_c: the resultant lateral force on the wagon (positive: to the right)."""
        out: FloatArray = self.end_lateral_kN.sum(axis=-1)
        return out

    @property
    def moment_kNm(self) -> FloatArray:
        """The resultant yaw moment about the body centre."""
        p, f = self.point_m, self.force_kN
        out: FloatArray = (p[..., 0] * f[..., 1] - p[..., 1] * f[..., 0]).sum(axis=(-1, -2))
        return out

    @property
    def margin_mm(self) -> FloatArray:
        """The buffer overlap margin of the wagon: the smaller of the two ends' head margins."""
        out: FloatArray = np.min(self.head_margin_mm, axis=-1)
        return out


def equivalent_radius_m(angle_rad: FloatLike, geometry: cg.CouplingGeometry) -> FloatArray:
    """The radius at which (CG1) gives the end angle |theta|: sqrt(((L/2)/tan|theta|)^2 + a^2/4),
    so that ``coupling.geometry.solve`` takes the interface at that angle (its G, (CG6), and the
    buffer and draw-gear balance, (CG7)-(CG8), depend on theta only)."""
    t = np.abs(np.asarray(angle_rad, dtype=float))
    with np.errstate(divide="ignore"):
        d = np.where(t > 0.0, 0.5 * geometry.length_over_buffers_m / np.tan(t), np.inf)
    out: FloatArray = np.minimum(np.sqrt(d * d + 0.25 * geometry.pitch_m ** 2), _STRAIGHT_RADIUS_M)
    return out


def end_forces(t: Train, geometry: cg.CouplingGeometry, force_kN: FloatLike, tightening_mm: float = 0.0
               ) -> PropelForces:
    """The forces at both ends for the compressive force ``force_kN`` (array; negative:
    tensile) broadcast against the positions of ``t`` (positions on axis 0 of the result when
    ``force_kN`` has shape (1, n)). (S6)-(S9)."""
    g = geometry
    z = np.asarray(force_kN, dtype=float)
    half_l = 0.5 * g.length_over_buffers_m
    half_b = mm_to_m(0.5 * g.buffer_spacing_mm)
    rho = mm_to_m(g.buffer_head_radius_mm)
    ends = []
    for sx, inter in ((1.0, t.front), (-1.0, t.rear)):
        theta = inter.angle_rad.reshape(inter.angle_rad.shape + (1,) * (z.ndim - 1))
        e_m = mm_to_m(inter.offset_mm).reshape(theta.shape)
        with np.errstate(invalid="ignore"):  # end_throw_mm of an end without angle (R = 1e9 m)
            st = cg.solve(g, equivalent_radius_m(theta, g), tightening_mm, -z)  # (CG1)-(CG10), Z = -train force
        # (S6): the buffers' contact normal tilted from the bisector by phi = asin(e / 2 rho)
        # (two spheres of radius rho whose centres lie e apart across it); the coupling line by
        # asin(e / hook distance); front: the bisector at -theta from x, rear: at +theta
        phi = np.arcsin(np.clip(e_m / (2.0 * rho), -1.0, 1.0))
        hook = np.maximum(mm_to_m(st.hook_distance_mm), 1e-3)
        chi = np.arcsin(np.clip(e_m / hook, -1.0, 1.0))
        if sx > 0:
            buffer_dir, coupling_dir = -theta + phi, -theta + chi   # from the wagon to the neighbour ahead
        else:
            buffer_dir, coupling_dir = theta - phi, theta - chi     # forward, from the neighbour behind
        cos_t = np.cos(theta)
        # NaN where the coupling solve has no result (solid buffers, or heads that miss
        # even without an offset, (CG13))
        f_in, f_out, tension = st.inner_force_kN, st.outer_force_kN, st.tension_kN
        n_in, n_out = f_in / cos_t, f_out / cos_t                  # (CG10): F_n = F / cos(theta)
        # the inner buffer is on the side the interface closes: the left (y = -b) for theta > 0
        y_in = np.where(theta >= 0.0, -half_b, half_b)
        x_hook = half_l - mm_to_m(g.half_coupling_length_mm - st.draw_gear_compression_mm)
        x_in = half_l - mm_to_m(st.inner_compression_mm) - rho     # the sphere centres
        x_out = half_l - mm_to_m(st.outer_compression_mm) - rho
        # (S7): coupling: +T along the line towards the neighbour ahead (front), -T (rear);
        # buffers: -F_n along the normal (front), +F_n along the forward normal (rear)
        mags = (sx * tension, -sx * n_in, -sx * n_out)
        dirs = (coupling_dir, buffer_dir, buffer_dir)
        xs = (x_hook, x_in, x_out)
        ys = (np.zeros_like(y_in), y_in, -y_in)
        shape = np.broadcast_shapes(*(np.shape(m) for m in mags), np.shape(buffer_dir), np.shape(x_in))
        force = np.zeros(shape + (3, 2))
        point = np.zeros(shape + (3, 2))
        for j in range(3):
            force[..., j, 0] = mags[j] * np.cos(dirs[j])
            force[..., j, 1] = mags[j] * np.sin(dirs[j])
            point[..., j, 0] = sx * xs[j]
            point[..., j, 1] = ys[j]
        # (S8): the contact point lies rho sin(angle between the normal and the head's axis)
        # off each head's axis: this wagon's axis is at 0, the neighbour's at -2 theta (front)
        # or +2 theta (rear) from x
        own = m_to_mm(rho * np.sin(buffer_dir)) * np.ones(shape)
        other = m_to_mm(rho * np.sin(buffer_dir + sx * 2.0 * theta)) * np.ones(shape)
        in_contact = (st.inner_compression_mm > 0.0) * np.ones(shape, dtype=bool)
        worst = np.maximum(np.abs(own), np.abs(other))
        margin = np.where(in_contact, 0.5 * g.buffer_head_width_mm - worst, 0.5 * g.buffer_head_width_mm)
        overlap = (g.buffer_head_width_mm - np.abs(m_to_mm(e_m))) * np.ones(shape)   # (S9)
        ends.append((force, point, np.stack((own, other), axis=-1), overlap, margin,
                     st.blocked * np.ones(shape, dtype=bool), st))
    (f1, p1, h1, o1, m1, b1, s1), (f2, p2, h2, o2, m2, b2, s2) = ends
    return PropelForces(np.stack((f1, f2), axis=-3), np.stack((p1, p2), axis=-3), np.stack((h1, h2), axis=-2),
                        np.stack((o1, o2), axis=-1), np.stack((m1, m2), axis=-1), np.stack((b1, b2), axis=-1),
                        (s1, s2))



# --------------------------------------------------------------------------------------------
# the wagon's equilibrium along the layout (S10) and the limits (S11)
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class PropelMap:
    """Results of one load state on one layout: arrays over (positions, forces)."""

    layout: Layout
    load_state: str
    station_m: FloatArray      # (P,) the wagon centre's station
    force_kN: FloatArray       # (N,) compressive force (negative: tensile)
    yq_flange: FloatArray      # (P, N) largest flanging-wheel Y/Q over both axles, states, winds, curves
    yq_wheel: StrArray         # (P, N) which wheel ('axle 1 exterior' ...), exterior of the curve assessed
    yq_axle: FloatArray        # (2, P, N) the flanging wheel's Y/Q of axles 1 and 2 (0: no flange contact)
    sum_y_abs_kN: FloatArray   # (2, P, N) |sum Y| of axles 1 and 2
    margin_mm: FloatArray      # (P, N) buffer overlap margin: half head width - |contact offset|
    overlap_mm: FloatArray     # (P, N) the smaller remaining overlap of the buffer heads, w - |e|
    lateral_kN: FloatArray     # (P, N) resultant lateral force of the ends (wagon frame, + right)
    moment_kNm: FloatArray     # (P, N) resultant yaw moment about the body centre
    front_angle_rad: FloatArray  # (P,)
    rear_angle_rad: FloatArray
    front_offset_mm: FloatArray  # (P,) e at each end
    rear_offset_mm: FloatArray
    admissible: BoolArray      # (P, N) an admissible contact state in every curve and wind, buffers not solid
    blocked: BoolArray         # (P, N) a buffer beyond the end of its stroke (solid) at either end
    yq_limit: float            # the smaller of Nadal's and the Y/Q limit
    sum_y_limit_kN: float      # Prud'homme's limit
    half_head_width_mm: float  # w/2: the buffer margin where the heads touch on their axes

    @property
    def sum_y_max_kN(self) -> FloatArray:
        out: FloatArray = np.maximum(self.sum_y_abs_kN[0], self.sum_y_abs_kN[1])
        return out

    @property
    def governing(self) -> IntArray:
        """(P, N) index into LIMIT_NAMES of the first limit exceeded, -1 where all hold."""
        out = np.full(self.yq_flange.shape, -1)
        for k, bad in reversed(list(enumerate((self.yq_flange > self.yq_limit,
                                               self.sum_y_max_kN > self.sum_y_limit_kN,
                                               self.margin_mm < 0.0, self.blocked,
                                               ~self.admissible)))):
            out = np.where(bad, k, out)
        return out

    @property
    def passes(self) -> BoolArray:
        return self.governing < 0

    def worst_position(self, k: int) -> int:
        """Index of the station with the least reserve at force index ``k``: the largest of
        Y/Q over its limit, |sum Y| over its limit and the contact offset on the buffer heads
        over the half head width (1 - margin / (w/2)); a station not assessable first."""
        use = np.stack((self.yq_flange[:, k] / self.yq_limit, self.sum_y_max_kN[:, k] / self.sum_y_limit_kN,
                        1.0 - self.margin_mm[:, k] / self.half_head_width_mm))
        use = np.where(np.isnan(use) | ~self.admissible[:, k], np.inf, use)
        return int(np.argmax(np.max(use, axis=0)))


def _axle_quotients(eq: equilibrium.Equilibrium, wheels: wheel_forces.WheelForces, q_e: FloatLike, q_i: FloatLike
                    ) -> FloatArray:
    """(2, ...) the flange-climb quotient of the wheel in flange contact on axles 1 and 2 (0
    where the axle has none; NaN where no state is admissible), the larger over the reported
    state and every other admissible state (as ``wheel_forces.state_envelope`` for the wagon's
    largest): exterior wheel -Y_e/Q_e, interior wheel +Y_i/Q_i."""
    out = []
    for j in (0, 2):
        yq, on = wheels.YQ, wheels.in_contact
        out.append(np.where(on[j], yq[j], np.where(on[j + 1], yq[j + 1], 0.0)))
    best = np.stack(out)
    q_e, q_i = np.broadcast_to(q_e, best.shape[1:]), np.broadcast_to(q_i, best.shape[1:])
    for alt in eq.alternatives:
        sel = alt.where
        for k, (side, p, t_e, t_i) in enumerate(((equilibrium.CONFIGURATIONS[alt.configuration][0], alt.P1_kN,
                                                  alt.t_ey1_kN, alt.t_iy1_kN),
                                                 (equilibrium.CONFIGURATIONS[alt.configuration][1], alt.P2_kN,
                                                  alt.t_ey2_kN, alt.t_iy2_kN))):
            if side == equilibrium.EXTERIOR:
                v = -(t_e + p) / q_e[sel]
            elif side == equilibrium.INTERIOR:
                v = (t_i + p) / q_i[sel]
            else:
                v = np.zeros(p.shape)
            best[k][sel] = np.maximum(best[k][sel], v)
    finite = np.isfinite(eq.P1_kN) & np.isfinite(eq.P2_kN)
    return np.where(finite, best, np.nan)


def _applicable_hands(t: Train) -> BoolArray:
    """(2, P) whether the wagon is assessed in curve 1 / curve 2 at each position (S10): in each
    curve that holds one of its axles; with both axles on the straight, in both."""
    k = t.axle_curvature * t.layout.hand
    first, second = np.any(k > 0.0, axis=0), np.any(k < 0.0, axis=0)
    neither = ~first & ~second
    return np.stack((first | neither, second | neither))


def neighbours_of(case: Case) -> tuple[Wagon, Wagon, Wagon]:
    """The assessed wagon (length over buffers, pitch) and its neighbours ([propel]: 0 = the same)."""
    g, p = case.coupling_geometry, case.propel
    own = Wagon(g.length_over_buffers_m, case.wagon.pitch_m)
    other = Wagon(p.neighbour_length_over_buffers_m or own.length_over_buffers_m,
                  p.neighbour_pitch_m or own.pitch_m)
    return own, other, other


def evaluate(case: Case, layout: Layout, station_m: FloatLike, force_kN: FloatLike, d: Derived | None = None,
             tightening_mm: float = 0.0) -> PropelMap:
    """Every position x every force on ``layout`` for the load state of ``d`` (default: the
    empty wagon), vectorised: one coupling solve per end, one equilibrium solve."""
    d = check_and_derive(case) if d is None else d
    s = np.asarray(station_m, dtype=float).ravel()
    z = np.asarray(force_kN, dtype=float).ravel()
    own, ahead, behind = neighbours_of(case)
    t = train(layout, s, own, ahead, behind)
    geo = case.coupling_geometry.geometry(case.wagon.pitch_m)
    pf = end_forces(t, geo, z[None, :], tightening_mm)                   # (P, N)
    hands = layout.hand * np.array(HANDS).reshape(2, 1, 1)
    radii = np.stack([np.broadcast_to(np.asarray(r, dtype=float), s.shape)
                      for r in (layout.radius_1_m, layout.radius_2_m)])[:, :, None]   # (2, P, 1)
    at = curve(case, radii)                                              # h, S, p_s per curve
    tr, w = case.track, case.wagon
    f_cn = forces.uncompensated_centrifugal_kN(case.propel.speed_kmh, at.radius_m, mm_to_m(at.cant_mm),
                                               tr.half_gauge_m, d.suspended_mass_t, w.flexibility)  # eq. (23)
    f_cn = np.broadcast_to(f_cn, radii.shape)
    signs = wind.signs(case, f_cn)
    n_dir = signs.shape[0]
    f_cn_d = f_cn[None] if n_dir > 1 else f_cn
    signs = signs if n_dir > 1 else signs[0]
    f_v_shown, f_v_eq, dq, q_e, q_i = sweeping.loads(case, d, f_cn_d, signs)
    eta = creep.load_offset_m(dq, d.wheel_load_kN, tr.half_gauge_m)  # eq. (7)
    # (S10): in curve 2 the wagon frame is mirrored (its exterior is the wagon's left): the
    # lateral force and the moment change sign; the moment enters eqs. (20)-(22) as -M_TLC
    f_c = hands * pf.lateral_kN[None]
    m_tlc = -hands * pf.moment_kNm[None]
    with np.errstate(invalid="ignore", divide="ignore"):
        eq = equilibrium.solve(sweeping.model(case, d, at), f_cn_d + f_v_eq, m_tlc, q_e, q_i, eta, f_c)
        sol = sweeping._Solution(f_cn, f_v_shown, f_v_eq, q_e, q_i, eq, n_dir, ("s_curve",))
        use = _applicable_hands(t)[:, :, None] & np.ones((1, 1, z.size), dtype=bool)
        yq_h = np.where(use, sol.yq_flange, -np.inf)
        pick = np.argmax(yq_h, axis=0)
        yq = np.take_along_axis(yq_h, pick[None], axis=0)[0]
        nan = np.any(use & np.isnan(sol.yq_flange), axis=0)
        wheel = np.take_along_axis(np.broadcast_to(sol.yq_flange_wheel, use.shape), pick[None], axis=0)[0]
        sum_y = np.max(np.where(use[None], sol.sum_y_abs, -np.inf), axis=1)
        per_axle = _axle_quotients(eq, sol.wheels_all, q_e, q_i)       # (2, [n_dir,] 2, P, N)
        if n_dir > 1:
            per_axle = np.max(per_axle, axis=1)
        yq_axle = np.max(np.where(use[None], per_axle, -np.inf), axis=1)
        ok = np.all(~use | sol.admissible, axis=0) & ~np.any(pf.blocked, axis=-1) \
            & np.isfinite(pf.lateral_kN) & ~nan
    nadal, yq_limit, prudhomme_kN = limit_values(case, d)
    return PropelMap(layout, d.load_state, s, z, np.where(nan, np.nan, yq), wheel_forces.WHEEL_NAMES[wheel],
                     np.where(nan, np.nan, yq_axle), sum_y, pf.margin_mm, np.min(pf.overlap_mm, axis=-1),
                     pf.lateral_kN, pf.moment_kNm,
                     t.front.angle_rad, t.rear.angle_rad, t.front.offset_mm, t.rear.offset_mm, ok,
                     np.any(pf.blocked, axis=-1),
                     min(nadal, yq_limit), prudhomme_kN, 0.5 * geo.buffer_head_width_mm)


# --------------------------------------------------------------------------------------------
# the largest force (S12) and the whole answer
# --------------------------------------------------------------------------------------------

def stations_m(case: Case, layout: Layout, count: int = 101) -> FloatArray:
    """Stations of the wagon centre from the train wholly in curve 1 to wholly in curve 2: the
    straight and 1.5 lengths over buffers (of the neighbours' too) plus one pitch either side."""
    own, other, _ = neighbours_of(case)
    reach = 0.5 * layout.straight_m + 0.5 * own.length_over_buffers_m + other.length_over_buffers_m \
        + max(own.pitch_m, other.pitch_m)
    return np.linspace(-reach, reach, count)


def _fails(case: Case, layout: Layout, s: FloatArray, z: FloatArray, d: Derived) -> tuple[BoolArray, PropelMap]:
    """(whether a limit fails at any station, per force of ``z``; the map)."""
    m = evaluate(case, layout, s, z, d)
    return np.any(m.governing >= 0, axis=0), m


def force_limit(case: Case, layout: Layout, s: FloatArray, d: Derived, grid: PropelMap) -> tuple[float, int, int, bool]:
    """Z_max (S12): the largest compressive force for which every limit holds at every station
    for every force from 0 up to it. The map's forces bracket the first failure; inside that
    step it is found by k-section (16 forces per solve, vectorised), assuming one change from
    pass to fail inside one step of the map. Returns (Z_max, index of the station and of the
    limit where it is reached, whether a limit is reached below force_max_kN at all)."""
    gov = grid.governing
    bad = np.any(gov >= 0, axis=0)
    z = grid.force_kN
    if not np.any(bad):
        return float(z[-1]), -1, -1, False
    k = int(np.argmax(bad))
    if k == 0:
        i = int(np.argmax(gov[:, 0] >= 0))
        return float(z[0]), i, int(gov[i, 0]), True
    lo, hi = float(z[k - 1]), float(z[k])
    m_hi = None
    for _ in range(_FORCE_SECTION_ROUNDS):
        trial = np.linspace(lo, hi, 18)[1:-1]
        fails, m = _fails(case, layout, s, trial, d)
        if np.any(fails):
            j = int(np.argmax(fails))
            hi = float(trial[j])
            lo = float(trial[j - 1]) if j > 0 else lo
            m_hi = (m, j)
        else:
            lo = float(trial[-1])
        if hi - lo <= 1e-6 * max(hi, 1.0):
            break
    if m_hi is None:
        m_hi = (grid, k)
    m, j = m_hi
    col = m.governing[:, j]
    i = int(np.argmax(col >= 0))
    return lo, i, int(col[i]), True


@dataclass(frozen=True)
class LayoutResult:
    map: PropelMap
    z_max_kN: float
    z_max_station_m: float   # NaN where no limit is reached up to force_max_kN
    z_max_limit: str         # LIMIT_NAMES entry, '' where none is reached
    reached: bool
    at_z_max: PropelMap      # the stations at Z_max itself (one force)
    worst_index: int         # the worst station at Z_max (index into map.station_m)


@dataclass(frozen=True)
class PropelResult:
    """Per load state (empty, loaded where the case has a payload) and layout (two straights)."""

    case: Case
    results: dict[tuple[str, float], LayoutResult]

    @property
    def holds_at_rest(self) -> bool:
        """Every limit holds without a longitudinal force (Z = 0) in every load state and layout."""
        return all(bool(np.all(r.map.passes[:, 0])) for r in self.results.values())


def propel(case: Case, count: int = 101, forces: int = 50) -> PropelResult:
    """The map and Z_max for both layouts of ``case.propel``, the empty and the loaded wagon."""
    d0 = check_and_derive(case)
    p = case.propel
    problems = [Problem(f"propel.{k}", getattr(p, k), f"must be at most V_max = {curve(case, r).vmax_kmh:.3f} km/h "
                        f"of the curve of radius {r:g} m", CROSS_FIELD)
                for k, r in (("speed_kmh", p.radius_1_m), ("speed_kmh", p.radius_2_m))
                if p.speed_kmh > float(curve(case, r).vmax_kmh)][:1]
    if problems:
        raise CaseError(problems)
    z = np.linspace(0.0, p.force_max_kN, forces)
    out: dict[tuple[str, float], LayoutResult] = {}
    states = [d0] + ([replace(derive(case, LOADED), coupling=d0.coupling)] if LOADED in load_states(case) else [])
    for d in states:
        for straight in (p.straight_1_m, p.straight_2_m):
            lay = Layout(p.radius_1_m, p.radius_2_m, straight)
            s = stations_m(case, lay, count)
            grid = evaluate(case, lay, s, z, d)
            z_max, i, lim, reached = force_limit(case, lay, s, d, grid)
            at = evaluate(case, lay, s, [z_max], d)
            out[(d.load_state, straight)] = LayoutResult(
                grid, z_max, float(s[i]) if reached else float("nan"),
                LIMIT_NAMES[lim] if reached else "", reached, at, at.worst_position(0))
    return PropelResult(case, out)


# --------------------------------------------------------------------------------------------
# what ``ykq-engine propel`` prints
# --------------------------------------------------------------------------------------------

#: the CSV of the whole map: one row per load state, layout, station and force
CSV_COLUMNS = ("load_state", "straight_m", "station_m", "force_kN", "theta_front_mrad", "theta_rear_mrad",
               "offset_front_mm", "offset_rear_mm", "F_c_kN", "M_kNm", "YQ_flange", "YQ_flange_wheel",
               "YQ_axle1", "YQ_axle2",
               "SumY1_abs_kN", "SumY2_abs_kN", "buffer_margin_mm", "buffer_overlap_mm", "admissible", "limit")


def _fmt(x: float, spec: str) -> str:
    """``x`` formatted, '-' for NaN, no '-0.0' for a value that rounds to zero."""
    if not np.isfinite(x):
        return "-"
    text = format(x, spec)
    return text.replace("-", " ") if float(text) == 0.0 else text


def table_text(result: PropelResult) -> str:
    """Per load state and layout: the stations with the end angles, the buffer offsets, the
    ends' lateral force and moment, Y/Q, |sum Y| and the buffer margin at Z_max (the largest
    force that holds), '*' where a limit is exceeded; then Z_max of every layout."""
    p = result.case.propel
    lines = [f"Propelling through an S-curve: R1 = {p.radius_1_m:g} m (left), R2 = {p.radius_2_m:g} m (right), "
             f"V = {p.speed_kmh:g} km/h, compressive force Z from 0 to {p.force_max_kN:g} kN"]
    first = next(iter(result.results.values())).map
    lines.append(f"limits: flanging-wheel Y/Q <= {first.yq_limit:.3f} (the smaller of Nadal's and the Y/Q limit), "
                 f"|sum Y| <= {first.sum_y_limit_kN:.2f} kN (Prud'homme), buffer contact inside the heads "
                 f"(margin >= 0 mm)")
    head = (f"{'station':>8} {'th_f':>7} {'th_r':>7} {'e_f':>7} {'e_r':>7} {'F_c':>8} {'M':>8} "
            f"{'Y/Q':>7} {'sumY':>7} {'margin':>7}  limit")
    units = f"{'m':>8} {'mrad':>7} {'mrad':>7} {'mm':>7} {'mm':>7} {'kN':>8} {'kNm':>8} {'-':>7} {'kN':>7} {'mm':>7}"
    for (state, straight), r in result.results.items():
        m, k, at = r.at_z_max, 0, r.z_max_kN
        lines += ["", f"{state} wagon, intermediate straight {straight:g} m, at Z = Z_max = {at:.2f} kN "
                  "('*': a limit exceeded)", head, units]
        gov = m.governing[:, k]
        for i, s in enumerate(m.station_m):
            yq, sy, mg = m.yq_flange[i, k], m.sum_y_max_kN[i, k], m.margin_mm[i, k]
            lines.append(
                f"{_fmt(s, '8.2f')} {_fmt(1e3 * m.front_angle_rad[i], '7.2f')} "
                f"{_fmt(1e3 * m.rear_angle_rad[i], '7.2f')} {_fmt(m.front_offset_mm[i], '7.1f')} "
                f"{_fmt(m.rear_offset_mm[i], '7.1f')} {_fmt(m.lateral_kN[i, k], '8.2f')} "
                f"{_fmt(m.moment_kNm[i, k], '8.2f')} {_fmt(yq, '6.3f')}{'*' if yq > m.yq_limit else ' '} "
                f"{_fmt(sy, '6.2f')}{'*' if sy > m.sum_y_limit_kN else ' '} {_fmt(mg, '6.1f')}{'*' if mg < 0 else ' '}"
                f"  {LIMIT_NAMES[gov[i]] if gov[i] >= 0 else ''}")
        w = r.worst_index
        lines.append(f"worst station at Z_max: {m.station_m[w]:.2f} m (Y/Q {_fmt(m.yq_flange[w, k], '.3f')} "
                     f"on {m.yq_wheel[w, k]}, |sum Y| {_fmt(m.sum_y_max_kN[w, k], '.2f')} kN, "
                     f"buffer margin {_fmt(m.margin_mm[w, k], '.1f')} mm)")
    lines += ["", "Z_max: the largest compressive force for which every limit holds at every station, for every "
              "force from 0 up to it"]
    for (state, straight), r in result.results.items():
        where = (f"reached at station {r.z_max_station_m:.2f} m by {r.z_max_limit}" if r.reached else
                 f"no limit reached up to propel.force_max_kN = {p.force_max_kN:g} kN")
        lines.append(f"  {state} wagon, straight {straight:g} m: Z_max = "
                     f"{'>= ' if not r.reached else ''}{r.z_max_kN:.2f} kN, {where}")
    return "\n".join(lines) + "\n"


def csv_records(result: PropelResult) -> Iterator[tuple[str, ...]]:
    """The rows of ``CSV_COLUMNS``, full precision."""
    yield CSV_COLUMNS
    for (state, straight), r in result.results.items():
        m = r.map
        gov = m.governing
        for i, s in enumerate(m.station_m):
            for k, z in enumerate(m.force_kN):
                yield (state, repr(float(straight)), repr(float(s)), repr(float(z)),
                       repr(1e3 * float(m.front_angle_rad[i])), repr(1e3 * float(m.rear_angle_rad[i])),
                       repr(float(m.front_offset_mm[i])), repr(float(m.rear_offset_mm[i])),
                       repr(float(m.lateral_kN[i, k])), repr(float(m.moment_kNm[i, k])),
                       repr(float(m.yq_flange[i, k])), str(m.yq_wheel[i, k]),
                       repr(float(m.yq_axle[0, i, k])), repr(float(m.yq_axle[1, i, k])),
                       repr(float(m.sum_y_abs_kN[0, i, k])), repr(float(m.sum_y_abs_kN[1, i, k])),
                       repr(float(m.margin_mm[i, k])), repr(float(m.overlap_mm[i, k])),
                       str(bool(m.admissible[i, k])).lower(), LIMIT_NAMES[gov[i, k]] if gov[i, k] >= 0 else "")


def exit_code(result: PropelResult) -> int:
    """0: every limit holds up to propel.force_max_kN in every load state and layout; 1: a
    limit is reached below it (Z_max < force_max_kN) or a point is not assessable."""
    return 0 if all(not r.reached for r in result.results.values()) else 1
