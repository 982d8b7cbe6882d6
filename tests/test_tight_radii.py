"""Radii under Table 1 (sidings, works tracks): from 50 m when the over-widening S is given,
refused with the way out when S is left to Table 1 (which starts at 100 m)."""

import math

import numpy as np
import pytest

import ykq_engine
from ykq_engine import FIELDS
from ykq_engine.case import RADIUS_MIN_WITH_EXPLICIT_S_M
from ykq_engine.validation import validate

PAPER = ykq_engine.paper_case()


def at(radius_m, overwidening_mm=None):
    return PAPER.set("track.radius_m", float(radius_m)).set("track.overwidening_mm", overwidening_mm)


def test_a_radius_under_100_m_needs_the_over_widening():
    assert RADIUS_MIN_WITH_EXPLICIT_S_M == 50.0 and FIELDS["track.radius_m"].minimum == 100.0  # Table 1's
    assert validate(at(90)) == [("track.radius_m", 90.0, (
        "must be between 100 and 350 m (Table 1 gives the over-widening from 100 m only; for a tighter curve "
        "give track.overwidening_mm, then from 50 m)"))]
    assert validate(at(90, 30.0)) == []
    assert validate(at(50, 30.0)) == []
    assert validate(at(49.9, 30.0)) == [("track.radius_m", 49.9, "must be between 50 and 3000 m")]
    # far below any radius: the plain range, no advice
    assert validate(at(-150)) == [("track.radius_m", -150.0, "must be between 100 and 350 m")]
    with pytest.raises(ykq_engine.CaseError, match="give track.overwidening_mm, then from 50 m"):
        ykq_engine.sweep(at(60))


def test_a_60_m_siding_with_30_mm_over_widening_is_computed():
    case = at(60, 30.0)
    d = ykq_engine.derive(case)
    assert d.cant_mm == pytest.approx((60.0 - 50.0) / 2, abs=1e-12)  # eq. (1): 5 mm
    assert d.clearance_mm == pytest.approx(10.0 + 30.0, abs=1e-12)  # sigma = 10 + S
    # V_max = sqrt(R / 11.8 (h + I)) = sqrt(60 / 11.8 x (5 + 90)) = 21.978 km/h
    assert d.vmax_kmh == pytest.approx(math.sqrt(60.0 / 11.8 * 95.0), abs=1e-9)
    assert d.vmax_kmh == pytest.approx(21.978, abs=5e-4)
    result = ykq_engine.sweep(case)
    assert result.speed_kmh[-1] == pytest.approx(d.vmax_kmh, abs=1e-9)
    for cr in result.cases:
        assert np.all(np.isfinite(cr.Y1_kN[cr.admissible]))
    verdict = ykq_engine.assess(result)
    # the engine's values at 60 m (a regression check, not a published figure): case (4) with
    # the maximum screw tightening exceeds the Y/Q limit 0.8 as at 150 m; case (1) holds it
    yq = [c.checks[0].value for c in verdict.cases]
    assert yq == pytest.approx([0.495, 0.622, 0.752, 0.883], abs=1e-3)
    assert verdict.verdict == "fail" and [c.verdict for c in verdict.cases] == ["pass", "pass", "pass", "fail"]


def test_a_radius_study_from_50_m_with_the_over_widening_given():
    from ykq_engine.studies.run import run_study
    from ykq_engine.studies.study import Axis, Study, study_problems
    refused = study_problems(Study(at(150), (Axis("track.radius_m", 50.0, 150.0, 5),)))
    assert refused == [("track.radius_m", 50.0, "start: must be between 100 and 350 m (Table 1; give "
                                                 "track.overwidening_mm for tighter curves, then from 50 m)")]
    assert refused[0].code == "beyond_table1"
    case = at(150, 30.0)
    study = Study(case, (Axis("track.radius_m", 50.0, 150.0, 5),))
    assert study_problems(study) == []
    result = run_study(study)
    np.testing.assert_allclose(result.values[0], [50.0, 75.0, 100.0, 125.0, 150.0], rtol=0, atol=1e-12)
    # the study's point at 75 m is the sweep at 75 m (S = 30 mm given)
    direct = ykq_engine.assess(ykq_engine.sweep(at(75, 30.0)))
    assert [cr.YQ_flange[1] for cr in result.cases] == pytest.approx([c.checks[0].value for c in direct.cases],
                                                                     abs=1e-9)
    assert study_problems(Study(case, (Axis("track.radius_m", 40.0, 150.0, 5),)))[0][2] == \
        "start: must be between 50 and 3000 m"
