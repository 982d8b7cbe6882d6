"""Studies over the twisted track (docs/study.md; docs/method.md, "Twisted track"): the
twisted-track Y/Q and dQ/Q0 per coupling case, their limits and crossings."""

from pathlib import Path

import numpy as np
import pytest

import ykq_engine
from ykq_engine import cli, twist
from ykq_engine.studies.run import run_study
from ykq_engine.studies.study import TWIST_COLUMNS, Axis, Study, inert_reason, study_columns

EXAMPLE = Path(__file__).parents[1] / "examples" / "paper_ks_r150.toml"
KEY = "twist.twist_per_mille"


@pytest.fixture(scope="module")
def twisted():
    """The paper's wagon (empty: the study is of the empty wagon) at R = 150 m, twist enabled
    (EN 14363's test twist of its 9 m wheelbase, 4.222 per mille; k_t = 2.25 kN/per mille)."""
    case = ykq_engine.paper_case().set("twist.enabled", True)
    return case, ykq_engine.assess(ykq_engine.sweep(case))


def _sweep_worst(case, number):
    """The sweep's largest YQ_flange_twist of coupling case ``number`` over its admissible speeds."""
    cr = ykq_engine.sweep(case).cases[number - 1]
    return float(np.max(np.where(cr.twist_admissible, cr.YQ_flange_twist, -np.inf)))


def test_the_study_at_the_cases_twist_is_the_sweeps_worst_twisted_yq(twisted):
    case, _ = twisted
    g = twist.twist_per_mille(case)
    assert g == pytest.approx(20.0 / 9.0 + 2.0, abs=1e-12)  # 4.2222
    r = run_study(Study(case, (Axis(KEY, 0.0, 2.0 * g, 3),)))
    assert r.values[0][1] == pytest.approx(g, abs=1e-12)
    for c in r.cases:
        assert c.YQ_flange_twist[1] == pytest.approx(_sweep_worst(case, c.number), abs=1e-12)
    # the hand-checkable ends: without twist the twisted track is the uniform curve, bit for bit
    for c in r.cases:
        assert c.YQ_flange_twist[0] == c.YQ_flange[0]
    # values (the sweep's, test_twist.py): 0.7185 ... 1.2489 at the test twist, as check
    assert [c.YQ_flange_twist[1] for c in r.cases] == pytest.approx([0.7185, 0.8953, 1.0721, 1.2489], abs=5e-4)
    # dQ/Q0 of the flanging wheel: the curve's unloading at 2 km/h plus dQ_t/Q0 = 2.25 g / 43 (T2), (T5)
    for c in r.cases:
        assert c.dQ_Q0_twist[1] - c.dQ_Q0_twist[0] == pytest.approx(2.25 * g / 43.0, abs=1e-9)
        assert c.margin_unloading_twist[1] == pytest.approx(0.6 - c.dQ_Q0_twist[1], abs=1e-12)
    assert r.yq_twist_limit == pytest.approx(1.2, abs=1e-3) and np.all(r.unloading_limit == 0.6)
    # case (4) exceeds 1.2 at the test twist: the verdict fails there, as check's
    assert r.cases[3].margin_yq_twist[1] < 0 and r.cases[3].verdict[1] == "fail"
    assert r.cases[0].verdict[1] == "pass"


def test_the_crossing_of_the_twisted_yq_limit_is_the_limiting_twist(twisted):
    case, v = twisted
    r = run_study(Study(case, (Axis(KEY, 0.0, 10.0, 51),)))
    limiting = {c.number: c.limiting_twist for c in v.cases}
    found = {cr.number: cr for cr in r.crossings if cr.limit_name == "Y/Q twist"}
    assert sorted(found) == [1, 2, 3, 4]
    for number, cr in found.items():
        # the assessment's search: to 0.005 kN of dQ_t (0.002 per mille) over the verdict's speeds (from
        # 0 km/h, refined around the peak); the study's: linear between points 0.2 per mille apart over
        # the table's speeds (from 2 km/h). Both agree to 0.01 per mille: 8.43, 6.88, 5.34, 3.80
        assert cr.value == pytest.approx(limiting[number].yq_per_mille, abs=0.01)
        assert not cr.exceeds_below and cr.limit == pytest.approx(1.2, abs=1e-3)
    assert [round(found[n].value, 2) for n in (1, 2, 3, 4)] == [8.43, 6.88, 5.34, 3.80]
    # dQ/Q0 reaches 0.6 at 9.957 per mille (check's, from the unloading at standstill); the study's
    # speeds start at 2 km/h, where the cant unloads the wheel a little less: 9.97
    u = [cr for cr in r.crossings if cr.limit_name == "dQ/Q0 twist"]
    assert len(u) == 4 and all(cr.value == pytest.approx(9.97, abs=0.01) for cr in u)
    assert all(cr.value - limiting[cr.number].unloading_per_mille == pytest.approx(0.0, abs=0.02) for cr in u)
    assert "(4) maximum initial screw tightening: Y/Q on twisted track exceeds 1.2 (Y/Q twist) above " \
           "twist.twist_per_mille = 3.80 \u2030" in [cr.text for cr in r.crossings]


def test_a_study_of_the_twist_stiffness_moves_the_twisted_yq_only(twisted):
    case, _ = twisted
    r = run_study(Study(case, (Axis("twist.stiffness_kN_per_mille", 0.0, 4.5, 3),)))
    c = r.cases[0]
    assert np.all(c.YQ_flange == c.YQ_flange[0])  # the uniform curve does not see the twist
    assert c.YQ_flange_twist[0] == c.YQ_flange[0]  # k_t = 0: no unloading
    assert c.YQ_flange_twist[1] == pytest.approx(_sweep_worst(case, 1), abs=1e-12)  # 2.25: the case's own
    assert c.YQ_flange_twist[0] < c.YQ_flange_twist[1] < c.YQ_flange_twist[2]


def test_without_twist_the_twisted_outputs_are_empty_and_the_twist_keys_inert():
    case = ykq_engine.paper_case()
    r = run_study(Study(case, (Axis("track.radius_m", 150.0, 200.0, 2),)))
    assert not r.twist_enabled and np.all(np.isnan(r.cases[0].YQ_flange_twist))
    assert not [cr for cr in r.crossings if cr.limit_name.endswith("twist")]
    assert study_columns(case)[-1].key == "verdict"
    assert "twist.enabled is off" in inert_reason(case, KEY)
    assert inert_reason(case.set("twist.enabled", True), KEY) is None
    m = case.set("twist.enabled", True).set("twist.measured_unloading", 0.3).set(KEY, 4.0)
    assert "measured_unloading" in inert_reason(m, KEY)


def test_ykq_engine_study_prints_the_twisted_track(capsys, tmp_path):
    path = tmp_path / "twist.toml"
    path.write_text(EXAMPLE.read_text() + "\n[twist]\nenabled = true\n")
    code = cli.main(["study", str(path), "--vary", f"{KEY}=0:10:51"])
    out, err = capsys.readouterr()
    assert code == 1, err
    assert "twisted track: Y/Q limit 1.200, dQ/Q0 limit 0.6" in out
    assert all(q.symbol in out for q in TWIST_COLUMNS)
    assert "(1) without buffing/draw-gear moment: Y/Q on twisted track exceeds 1.2 (Y/Q twist) above " \
           "twist.twist_per_mille = 8.43 \u2030" in out
    code = cli.main(["study", str(path), "--vary", f"{KEY}=0:10:3", "--csv", "-"])
    out, _ = capsys.readouterr()
    header, first = out.splitlines()[:2]
    assert header.endswith("YQ_flange_twist,YQ_flange_twist_speed_kmh,margin_yq_twist,dQ_Q0_twist,"
                           "margin_unloading_twist,n_not_admissible_twist")
    row = dict(zip(header.split(","), first.split(","), strict=True))
    assert float(row["YQ_flange_twist"]) == float(row["YQ_flange"])  # no twist: the uniform curve
