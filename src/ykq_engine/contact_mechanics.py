"""Wheel-rail contact: Hertz (eq. 9, Table 2, eq. 10), Kalker (Table 3), profile constant
(eq. 13), reduced creep coefficient chi (eq. 14) and friction mu(Q) (eq. 15).

Readings of the garbled print (docs/method.md):

* eq. (9): (A+B) = (r + rho)/(r rho) and (A-B) = (rho - r)/(r rho), i.e. the sum and the
  difference of the principal curvatures of wheel (r, longitudinal) and rail head (rho,
  transverse); cos(beta) = |A-B|/(A+B) = |r - rho|/(r + rho).
* eq. (13): K = m n [3 sqrt(G) (1 - nu) / (2 (A+B))]^(2/3), so that G (a b) = K N^(2/3) is
  Hertz's contact area (sqrt(G) to the power 2/3 is G^(1/3)).
* eq. (14): chi = G (a b) / N * (c11 + c22)/2, dimensionless; N is the wheel load.

Units: radii m, G kN/m^2, loads kN, so G(ab)/N is dimensionless.
"""

from __future__ import annotations

from typing import overload

import numpy as np

from .arrays import FloatArray, FloatLike
from .interpolation import Lagrange3
from .units import kN_to_tf

#: Table 2: beta [deg] -> Hertz coefficients m, n (beta = 0, where m is infinite, is left out)
TABLE2_BETA_DEG = (90.0, 80.0, 70.0, 60.0, 50.0, 40.0, 30.0, 20.0, 10.0)
TABLE2_M = (1.0, 1.128, 1.284, 1.486, 1.754, 2.136, 2.731, 3.778, 6.612)
TABLE2_N = (1.0, 0.893, 0.802, 0.717, 0.641, 0.567, 0.493, 0.408, 0.319)

#: Table 3: g = a/b -> Kalker's coefficients c11, c22
TABLE3_G = (1.0, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1)
TABLE3_C11 = (4.3, 4.4, 4.54, 4.72, 4.96, 5.27, 5.74, 6.52, 7.97, 11.92)
TABLE3_C22 = (3.72, 3.87, 4.06, 4.29, 4.6, 5.02, 5.63, 6.59, 8.43, 13.35)

# the interpolants of Tables 2 and 3, eq. (12), built once (two columns over one search each)
_MN = Lagrange3(TABLE2_BETA_DEG, (TABLE2_M, TABLE2_N))
_C11_C22 = Lagrange3(TABLE3_G, (TABLE3_C11, TABLE3_C22))


def curvature_sum_per_m(wheel_radius_m: float | FloatArray, rail_head_radius_m: float | FloatArray
                        ) -> float | FloatArray:
    """(A+B) = (r + rho)/(r rho) [1/m], eq. (9)."""
    return (wheel_radius_m + rail_head_radius_m) / (wheel_radius_m * rail_head_radius_m)


def hertz_angle_deg(wheel_radius_m: float | FloatArray, rail_head_radius_m: float | FloatArray) -> FloatArray:
    """beta with cos(beta) = |A-B|/(A+B) = |r - rho|/(r + rho), eq. (9)."""
    cosb = np.abs(wheel_radius_m - rail_head_radius_m) / (wheel_radius_m + rail_head_radius_m)
    return np.degrees(np.arccos(cosb))


def hertz_mn(beta_deg: FloatLike) -> tuple[FloatArray, FloatArray]:
    """Hertz coefficients (m, n) from Table 2 by three-point Lagrange interpolation."""
    m, n = _MN(beta_deg)
    return m, n


@overload
def ellipse_ratio(m: float, n: float) -> float: ...
@overload
def ellipse_ratio(m: FloatArray, n: FloatArray) -> FloatArray: ...
@overload
def ellipse_ratio(m: float | FloatArray, n: float | FloatArray) -> float | FloatArray: ...
def ellipse_ratio(m: float | FloatArray, n: float | FloatArray) -> float | FloatArray:
    """g = a/b = n/m, eq. (10)."""
    return n / m


def kalker_c11_c22(g: FloatLike) -> tuple[FloatArray, FloatArray]:
    """Kalker's coefficients (c11, c22) from Table 3 by three-point Lagrange interpolation."""
    c11, c22 = _C11_C22(g)
    return c11, c22


def profile_constant(m: float | FloatArray, n: float | FloatArray, shear_modulus_kN_m2: float | FloatArray,
                     poisson_ratio: float | FloatArray, curvature_sum: float | FloatArray) -> FloatArray:
    """K = m n [3 sqrt(G)(1 - nu) / (2 (A+B))]^(2/3), eq. (13), in kN^(1/3)."""
    return m * n * (3.0 * np.sqrt(shear_modulus_kN_m2) * (1.0 - poisson_ratio) / (2.0 * curvature_sum)) ** (2.0 / 3.0)


def creep_coefficient_factor(wheel_radius_m: float | FloatArray, rail_head_radius_m: float | FloatArray,
                             shear_modulus_kN_m2: float | FloatArray, poisson_ratio: float | FloatArray) -> FloatArray:
    """K (c11 + c22)/2 [kN^(1/3)], the part of chi that depends on the radii only:
    chi = factor * N^(2/3) / N. Eqs. (9)-(13), Tables 2 and 3."""
    beta = hertz_angle_deg(wheel_radius_m, rail_head_radius_m)
    m, n = hertz_mn(beta)
    c11, c22 = kalker_c11_c22(ellipse_ratio(m, n))
    k = profile_constant(m, n, shear_modulus_kN_m2, poisson_ratio,
                         curvature_sum_per_m(wheel_radius_m, rail_head_radius_m))
    return k * (c11 + c22) / 2.0


def reduced_creep_coefficient(wheel_load_kN: FloatLike, wheel_radius_m: float | FloatArray,
                              rail_head_radius_m: float | FloatArray, shear_modulus_kN_m2: float | FloatArray,
                              poisson_ratio: float | FloatArray) -> FloatArray:
    """chi = G (ab)/N (c11 + c22)/2 with G (ab) = K N^(2/3), eqs. (9)-(14). Vectorised."""
    factor = creep_coefficient_factor(wheel_radius_m, rail_head_radius_m, shear_modulus_kN_m2, poisson_ratio)
    return factor * load_exponent(wheel_load_kN)  # eq. (14)


def load_exponent(wheel_load_kN: FloatLike) -> FloatArray:
    """N^(2/3) / N = N^(-1/3): G (ab)/N with G (ab) = K N^(2/3), eqs. (13)-(14)."""
    out: FloatArray = np.asarray(wheel_load_kN, dtype=float) ** (-1.0 / 3.0)
    return out


#: the coefficients (c0, c1, c2) of the friction law of eq. (15) as printed
PAPER_FRICTION = (0.35, -0.02425, 0.001)


def friction_coefficient(wheel_load_kN: FloatLike,
                         coefficients: tuple[float, float, float] = PAPER_FRICTION) -> FloatArray:
    """mu = 0.35 - 0.02425 Q + 0.001 Q^2 with Q in tonnes, eq. (15)."""
    q_t = kN_to_tf(np.asarray(wheel_load_kN, dtype=float))
    c0, c1, c2 = coefficients
    return c0 + c1 * q_t + c2 * q_t * q_t
