"""The limits of the assessment (docs/method.md, "Limits and verdict"), each with its input in
the case's ``[limits]`` section (``ykq_engine.case.Limits``):

* Nadal: a flanging wheel climbs when its Y/Q exceeds (tan g - mu)/(1 + mu tan g), g the flange
  angle, mu the friction at the flange contact; 70 deg and 0.36 give 1.20.
* a limit of the flanging wheel's Y/Q: EN 14363 uses 0.8 for curves with R >= 250 m (its
  on-track acceptance covers those curves only; below 250 m, test zone 5, it sets no Y/Q limit):
  0.8 is applied as given at every radius, editable; ``radius_note`` says so below 250 m.
* Prud'homme (track shift): |sum Y| of each axle <= alpha (10 + 2 Q0/3) kN, Q0 the static wheel
  load in kN (2 Q0/3 = P0/3 with P0 the axle load); alpha = 0.85 for wagons.

Formulas only: the sweep (``sweeping``), the S-curve and the verdict (``assessment``) read them.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from .columns import format_compact
from .problems import CROSS_FIELD, Problem

if TYPE_CHECKING:
    from .case import Case, Limits
    from .derived import Derived

#: Nadal's limit of the paper's defaults (70 deg, mu = 0.36)
NADAL_DEFAULT = 1.20
#: EN 14363's on-track acceptance (and its Y/Q limit 0.8) covers curves of this radius and up
EN14363_MIN_RADIUS_M = 250.0
#: the rule in a few words, for labels (the verdict's note says it in full: ``radius_note``)
EN14363_RULE = f"EN 14363: R \u2265 {EN14363_MIN_RADIUS_M:g} m"


def nadal_limit(flange_angle_deg: float, flange_friction: float) -> float:
    """(tan g - mu) / (1 + mu tan g): the Y/Q at which a flanging wheel starts to climb
    (docs/method.md, "Limits and verdict")."""
    t = math.tan(math.radians(flange_angle_deg))
    return (t - flange_friction) / (1.0 + flange_friction * t)


def prudhomme_limit_kN(alpha: float, wheel_load_kN: float) -> float:
    """alpha (10 + 2 Q0/3) [kN], Q0 the static wheel load in kN (Prud'homme)."""
    return alpha * (10.0 + 2.0 * wheel_load_kN / 3.0)


def limit_problems(limits: Limits, flange_angle_deg: float | None = None) -> list[Problem]:
    """Cross-field problems of a [limits] section whose fields are in range; ``flange_angle_deg``:
    the angle Nadal's limit takes (``derived.Derived.flange_angle_deg``; default the section's)."""
    angle = limits.flange_angle_deg if flange_angle_deg is None else flange_angle_deg
    nadal = nadal_limit(angle, limits.flange_friction)
    if nadal <= 0.0:
        return [Problem("limits.flange_friction", limits.flange_friction,
                        f"must be below tan(flange angle) = {math.tan(math.radians(angle)):.3f}: "
                        "Nadal's limit would not be positive", CROSS_FIELD)]
    return []


def limit_values(case: Case, derived: Derived) -> tuple[float, float, float]:
    """(Nadal's limit, the Y/Q limit, Prud'homme's limit in kN) of a case."""
    lim = case.limits
    # the flange angle in use: limits.flange_angle_deg or the wheel/rail pair's (derived.flange_angle)
    return (nadal_limit(derived.flange_angle_deg, lim.flange_friction), lim.yq_limit,
            prudhomme_limit_kN(lim.prudhomme_alpha, derived.wheel_load_kN))


def within_radius_rule(radius_m: float) -> bool:
    """The radius is in the range EN 14363 gives its Y/Q limit for (R >= EN14363_MIN_RADIUS_M)."""
    return radius_m >= EN14363_MIN_RADIUS_M


def yq_limit_rule(radius_m: float) -> str:
    """The Y/Q limit's radius rule as the limits line beside its value says it: the rule, and
    below its radius that the limit is applied as given."""
    if within_radius_rule(radius_m):
        return EN14363_RULE
    return f"{EN14363_RULE}; applied as given at R = {format_compact(radius_m, 3)} m"


def within_radius_note(radius_m: float) -> str | None:
    """The note of a radius within the rule (a report lists it beside the verdict's notes, which
    say the rule only where the radius is below it: ``radius_note``)."""
    if not within_radius_rule(radius_m):
        return None
    return (f"R = {format_compact(radius_m, 3)} m is within the EN 14363 range of the Y/Q limit "
            f"(R \u2265 {EN14363_MIN_RADIUS_M:g} m)")


def radius_note(case: Case) -> str | None:
    """The EN 14363 radius rule of the Y/Q limit, where the case's radius is below it."""
    if not within_radius_rule(case.track.radius_m):
        return (f"EN 14363 gives the Y/Q limit 0.8 for curves of R >= {EN14363_MIN_RADIUS_M:g} m only; at "
                f"R = {case.track.radius_m:g} m limits.yq_limit = {case.limits.yq_limit:g} is applied as given "
                "(Nadal's limit is the physical one here)")
    return None
