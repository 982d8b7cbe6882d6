"""limits: the EN 14363 radius rule of the Y/Q limit, said once in the engine (the verdict's
limits line, the diagrams' limit label and the report's notes read it)."""

import pytest

import ykq_engine
from ykq_engine import limits


@pytest.mark.parametrize("radius, within", [(100.0, False), (249.99, False), (250.0, True), (3000.0, True)])
def test_the_rule_covers_curves_from_250_m(radius, within):
    assert limits.within_radius_rule(radius) is within
    assert (limits.within_radius_note(radius) is None) is not within


def test_the_rule_as_the_limits_line_says_it():
    assert limits.yq_limit_rule(150.0) == "EN 14363: R \u2265 250 m; applied as given at R = 150 m"
    assert limits.yq_limit_rule(145.5) == "EN 14363: R \u2265 250 m; applied as given at R = 145.5 m"
    assert limits.yq_limit_rule(300.0) == "EN 14363: R \u2265 250 m"
    assert limits.within_radius_note(300.0) == ("R = 300 m is within the EN 14363 range of the Y/Q limit "
                                                "(R \u2265 250 m)")


def test_the_verdict_carries_the_rule_of_its_radius():
    paper = ykq_engine.paper_case()
    v = ykq_engine.assess(ykq_engine.sweep(paper))
    assert v.radius_m == 150.0 and not v.within_radius_rule
    assert v.yq_limit_rule == limits.yq_limit_rule(150.0)
    assert any(n.startswith("EN 14363 gives the Y/Q limit 0.8 for curves of R >= 250 m only") for n in v.notes)
    wide = ykq_engine.assess(ykq_engine.sweep(paper.set("track.radius_m", 300.0)))
    assert wide.within_radius_rule and wide.yq_limit_rule == "EN 14363: R \u2265 250 m"
    assert not any(n.startswith("EN 14363 gives") for n in wide.notes)
