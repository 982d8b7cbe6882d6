"""The twisted-track load case (docs/method.md, "Twisted track"): the twist's wheel unloading,
its way through the equilibrium, the checks, the limiting twist and the case file."""

import csv
import io
import math
from dataclasses import fields

import numpy as np
import pytest

import ykq_engine
from ykq_engine import sweeping, twist
from ykq_engine.assessment import TWIST_UNLOADING, TWIST_YQ, verdict_text
from ykq_engine.case import CaseError
from ykq_engine.derived import masses
from ykq_engine.io import casefile

TWIST_ARRAYS = {"Q_e1_twist_kN", "dQ_Q0_twist", "YQ_flange_twist", "YQ_flange_twist_wheel", "YQ_flange_twist_end",
                "twist_admissible", "margin_yq_twist", "margin_unloading_twist"}


def _twisted(case, **changes):
    case = case.set("twist.enabled", True)
    for k, v in changes.items():
        case = case.set(f"twist.{k}", v)
    return case


def test_en14363_test_twist_of_the_wheelbase():
    # 7 per mille below 2a* = 4 m, 20/2a* + 2 up to 20 m (continuous at both ends), 3 above
    assert twist.en14363_test_twist_per_mille(3.0) == 7.0
    assert twist.en14363_test_twist_per_mille(4.0) == pytest.approx(7.0, abs=1e-12)
    assert twist.en14363_test_twist_per_mille(9.0) == pytest.approx(20.0 / 9.0 + 2.0, abs=1e-12)  # 4.222
    assert twist.en14363_test_twist_per_mille(20.0) == pytest.approx(3.0, abs=1e-12)
    assert twist.en14363_test_twist_per_mille(25.0) == 3.0
    # the paper wagon (a = 9 m) takes it when twist.twist_per_mille is empty
    assert twist.twist_per_mille(_twisted(ykq_engine.paper_case())) == pytest.approx(4.2222, abs=1e-4)


def _still_case():
    """The paper case at standstill without cant and wind: the curve transfers no load (dQ = 0)."""
    c = ykq_engine.paper_case()
    for key, value in (("track.cant_mm", 0.0), ("track.wind_pressure_daN_m2", 0.0), ("speed.first_kmh", 0.0)):
        c = c.set(key, value)
    return c


def test_a_given_twist_stiffness_and_twist_give_the_hand_computed_unloading():
    # k_t = 3 kN/permille, g = 5 permille: dQ_t = 15 kN; Q0 = 4.3 t = 43 kN (A8);
    # at V = 0 without cant and wind dQ = 0: Q_e1 = 43 - 15 = 28 kN, dQ/Q0 = 15/43 = 0.34884
    c = _twisted(_still_case(), stiffness_kN_per_mille=3.0, twist_per_mille=5.0)
    assert twist.unloading_kN(c) == pytest.approx(15.0, abs=1e-12)
    r = ykq_engine.sweep(c)
    cr = r.cases[0]
    assert cr.speed_kmh[0] == 0.0 and cr.F_cn_kN[0] == 0.0 and cr.Q_e_kN[0] == pytest.approx(43.0, abs=1e-12)
    assert cr.Q_e1_twist_kN[0] == pytest.approx(28.0, abs=1e-9)
    assert cr.dQ_Q0_twist[0] == pytest.approx(15.0 / 43.0, abs=1e-9)
    assert cr.margin_unloading_twist[0] == pytest.approx(0.6 - 15.0 / 43.0, abs=1e-9)
    # a measured dQ/Q0 = 0.3 at 5 permille: dQ_t = 0.3 * 43 = 12.9 kN, k_t = 2.58 kN/permille
    m = c.set("twist.measured_unloading", 0.3)
    assert twist.unloading_kN(m) == pytest.approx(12.9, abs=1e-9)
    assert twist.stiffness_kN_per_mille(m) == pytest.approx(2.58, abs=1e-9)
    assert ykq_engine.sweep(m).cases[0].Q_e1_twist_kN[0] == pytest.approx(43.0 - 12.9, abs=1e-9)


def test_the_twist_goes_through_the_equilibrium():
    """The twisted wheel loads change the creep forces (their saturation follows Q) and so the
    guiding force Y1 itself, not only the quotient; the balance still holds."""
    c = ykq_engine.paper_case()
    d = ykq_engine.validation.check_and_derive(c)
    r = ykq_engine.sweep(c)
    v = r.speed_kmh
    args = (c, d, list(c.couplings), v, sweeping._curve_of(c, d), d.coupling)
    plain = sweeping._solve_grid(*args)
    flat = sweeping._solve_grid(*args, twist_dq_kN=0.0)
    for name in ("Y1_kN", "P1_kN", "P2_kN", "polar_distance_m"):  # zero twist: the same numbers, bit for bit
        assert np.array_equal(getattr(plain.eq, name), getattr(flat.eq, name))
    twisted = sweeping._solve_grid(*args, twist_dq_kN=9.5)
    # the axle's guiding force stays (the creep forces move from the unloaded to the loaded
    # wheel of each axle, their sum hardly changes): |dY1| < 0.05 kN of about 18 kN ...
    assert float(np.max(np.abs(twisted.eq.Y1_kN - plain.eq.Y1_kN))) < 0.05
    # ... but the flanging wheel's own creep force falls with its load (eqs. 14-18), so its
    # lateral force Y_e1 = P1 + T_ey1 grows by 1.6 to 1.9 kN while its Q falls by 9.5 kN
    y_e1, y_e1_t = plain.wheels_all.Y_kN[0], twisted.wheels_all.Y_kN[0]
    grows = y_e1 - y_e1_t
    assert float(grows.min()) > 1.5 and float(grows.max()) < 2.0
    assert float(np.max(np.abs(twisted.eq.axle1.t_ey_kN - plain.eq.axle1.t_ey_kN))) > 1.5
    # hence the twisted quotient is above the uniform Y_e1 over the twisted Q
    yq_naive = -y_e1 / (plain.q_e - 9.5)
    assert float(np.min(-y_e1_t / twisted.q_e - yq_naive)) > 0.03
    # force balance of the twisted equilibrium, eq. (20): P1 + P2 + sum T_y + F = 0 (no F_c: front end first)
    e = twisted.eq
    f = twisted.f_cn + twisted._f_v_eq
    res = e.P1_kN + e.P2_kN + e.axle1.t_y_kN + e.axle2.t_y_kN + f
    front = res[: len(c.couplings)]
    assert float(np.max(np.abs(front))) < 1e-9


def test_zero_twist_and_twist_off_give_todays_results_exactly():
    base = ykq_engine.paper_case()
    r0 = ykq_engine.sweep(base)
    r1 = ykq_engine.sweep(_twisted(base, twist_per_mille=0.0))
    for a, b in zip(r0.cases, r1.cases, strict=True):
        for f in fields(a):
            if f.name in TWIST_ARRAYS:
                continue
            x, y = getattr(a, f.name), getattr(b, f.name)
            if isinstance(x, np.ndarray):
                assert np.array_equal(x, y, equal_nan=x.dtype.kind == "f"), f.name
        # zero twist: the twisted track is the uniform curve, bit for bit
        assert np.array_equal(b.YQ_flange_twist, b.YQ_flange)
        assert np.array_equal(b.Q_e1_twist_kN, b.Q_e_kN)
        assert np.all(np.isnan(a.YQ_flange_twist)) and not np.any(a.twist_admissible)
    v0, v1 = ykq_engine.assess(r0), ykq_engine.assess(r1)
    for c0, c1 in zip(v0.cases, v1.cases, strict=True):
        assert c0.checks == c1.checks[:3]
        yq_t = c1.checks[3]
        assert yq_t.name == TWIST_YQ and yq_t.value == pytest.approx(max(c0.checks[0].value, 0.0), abs=0.0)
    assert v0.twist is None and len(v0.cases[0].checks) == 3


def test_a_file_without_twist_is_the_uniform_curve_and_the_section_round_trips(tmp_path):
    text = casefile.dumps_case(ykq_engine.paper_case())
    assert "[twist]" not in text  # the default (off) is not written: the file reads as before
    old = casefile.loads_case(text)
    assert old == ykq_engine.paper_case() and not old.twist.enabled
    assert "[twist]\nenabled = true\n" in casefile.dumps_case(_twisted(ykq_engine.paper_case()))
    c = _twisted(ykq_engine.paper_case(), twist_per_mille=3.5, measured_unloading=0.2, yq_limit=1.1)
    path = casefile.save_case(c, tmp_path / "t.toml")
    assert casefile.load_case(path).twist == c.twist


def test_bad_twist_inputs_name_their_field():
    with pytest.raises(CaseError) as e:
        ykq_engine.sweep(_twisted(ykq_engine.paper_case(), twist_per_mille=40.0))
    assert "twist.twist_per_mille" in str(e.value) and "between 0 and 30" in str(e.value)
    # 20 permille * 2.25 kN/permille = 45 kN > 0.9 Q0 - |dQ|: the wheel would lift
    with pytest.raises(CaseError) as e:
        ykq_engine.sweep(_twisted(ykq_engine.paper_case(), twist_per_mille=20.0))
    assert e.value.problems[0][0] == "twist.twist_per_mille" and "wheel lifts" in str(e.value)
    with pytest.raises(CaseError) as e:
        ykq_engine.sweep(_twisted(ykq_engine.paper_case(), twist_per_mille=0.0, measured_unloading=0.3))
    assert e.value.problems[0][0] == "twist.twist_per_mille"


@pytest.fixture(scope="module")
def paper_twisted():
    """The paper's wagon at R = 150 m on the EN 14363 test twist of its 9 m wheelbase."""
    c = _twisted(ykq_engine.paper_case())
    r = ykq_engine.sweep(c)
    return c, r, ykq_engine.assess(r)


def test_the_paper_wagon_at_r150_on_twisted_track(paper_twisted):
    c, r, v = paper_twisted
    q0 = masses(c)[0]
    assert q0 == pytest.approx(43.0)
    # dQ_t = 2.25 kN/permille * 4.2222 permille = 9.5 kN; the twist alone 9.5/43 = 0.2209 of Q0
    assert v.twist.unloading_kN == pytest.approx(9.5, abs=1e-9)
    assert v.twist.unloading_ratio[0] == pytest.approx(0.22093, abs=1e-5)
    assert v.twist.yq_limit == pytest.approx(1.2, abs=1e-3)  # Nadal, 70 deg, mu 0.36
    # with the cant's unloading at standstill the flanging wheel loses 0.2994 of Q0
    u = v.cases[0].checks[4]
    assert u.name == TWIST_UNLOADING and u.value == pytest.approx(0.29994, abs=1e-4) and u.speed_kmh == 0.0
    cr = r.cases[0]
    assert cr.dQ_Q0_twist[0] == pytest.approx((q0 - cr.Q_e_kN[0] + 9.5) / q0, abs=1e-12)
    # the flanging-wheel Y/Q on twisted track: every case above its uniform value
    yq_t = [cv.checks[3].value for cv in v.cases]
    assert yq_t == pytest.approx([0.7185, 0.8953, 1.0721, 1.2489], abs=2e-3)
    assert all(cv.checks[3].value > cv.checks[0].value + 0.2 for cv in v.cases)
    # case (4) exceeds Nadal's 1.20 on twisted track; its limiting twist is below the test twist
    assert [cv.checks[3].passed for cv in v.cases] == [True, True, True, False]
    lim = [cv.limiting_twist.yq_per_mille for cv in v.cases]
    assert lim == pytest.approx([8.43, 6.88, 5.34, 3.80], abs=0.03)
    assert lim[3] < twist.twist_per_mille(c) < lim[2]
    # dQ/Q0 reaches 0.6 when dQ_t grows by (0.6 - 0.2994) Q0 = 12.92 kN: 4.222 + 12.92/2.25 = 9.96
    assert v.cases[0].limiting_twist.unloading_per_mille == pytest.approx(
        4.2222 + (0.6 - 0.29994) * 43.0 / 2.25, abs=5e-3)
    text = verdict_text(v, c)
    assert f"limiting twist: twisted Y/Q reaches its limit at {lim[3]:.3f} \u2030, dQ/Q0 at 9.957" in text
    assert "dQ_t = 9.500 kN on axle 1 exterior and axle 2 interior" in text
    assert "the twisted track exceeds its limits in (4)" in text


def test_at_the_limiting_twist_the_twisted_yq_is_its_limit(paper_twisted):
    c, _, v = paper_twisted
    g = v.cases[2].limiting_twist.yq_per_mille
    for dg, passed in ((-0.01, True), (0.01, False)):
        vv = ykq_engine.assess(ykq_engine.sweep(c.set("twist.twist_per_mille", g + dg)))
        check = vv.cases[2].checks[3]
        assert check.value == pytest.approx(1.2, abs=5e-3) and check.passed is passed


def test_a_large_twist_fails_the_verdict_on_the_twisted_track():
    c = ykq_engine.paper_case()
    c = c.set("coupling[2].enabled", False).set("coupling[3].enabled", False).set("coupling[4].enabled", False)
    ok = ykq_engine.assess(ykq_engine.sweep(_twisted(c, twist_per_mille=8.0)))
    assert ok.verdict == "pass" and ok.cases[0].checks[3].value < 1.2
    bad = ykq_engine.assess(ykq_engine.sweep(_twisted(c, twist_per_mille=9.0)))
    assert bad.verdict == "fail" and bad.twist_governs and bad.twist_exceeded == (1,)
    failed = [k.name for k in bad.cases[0].checks if not k.passed]
    assert failed == [TWIST_YQ]
    text = verdict_text(bad, c)
    assert "verdict: FAIL (0 of 1 coupling cases pass); the twisted track governs" in text
    assert "    the twisted track governs\n" in text


def test_the_loaded_wagon_is_assessed_on_twisted_track_too():
    c = _twisted(ykq_engine.paper_case().set("wagon.payload_t", 20.0))
    v = ykq_engine.assess(ykq_engine.sweep(c))
    assert v.load_states == ("empty", "loaded")
    # the same dQ_t = 9.5 kN; the loaded wagon's Q0 = 43 + 50 = 93 kN: 9.5/93
    assert v.twist.unloading_ratio == pytest.approx((9.5 / 43.0, 9.5 / 93.0), abs=1e-9)
    assert math.isfinite(v.cases[0].checks[3].value)


def test_the_csv_carries_the_twisted_track_where_it_is_enabled(paper_twisted):
    from ykq_engine.cli.sweep import CSV_COLUMNS, csv_text
    _, r, _ = paper_twisted
    rows = list(csv.reader(io.StringIO(csv_text(r))))
    header = rows[0]
    assert tuple(header[:len(CSV_COLUMNS)]) == CSV_COLUMNS  # today's columns first, unchanged
    assert header[len(CSV_COLUMNS):] == ["Q_e1_twist_kN", "dQ_Q0_twist", "YQ_flange_twist", "YQ_flange_twist_wheel",
                                         "YQ_flange_twist_end", "twist_admissible", "margin_yq_twist",
                                         "margin_unloading_twist"]
    last = rows[r.speed_kmh.size * 4]  # case (4) at V_max
    assert float(last[header.index("YQ_flange_twist")]) == r.cases[3].YQ_flange_twist[-1]
    assert last[header.index("YQ_flange_twist_end")] == "rear_end"
    off = next(csv.reader(io.StringIO(csv_text(ykq_engine.sweep(ykq_engine.paper_case())))))
    assert tuple(off) == CSV_COLUMNS
