"""Coupling cases wired to the coupling geometry (issue 9): force_from entered / geometry, the
[coupling_geometry] section, method.coupling_model one_end / both_ends, files before issue 9.

Hand values: docs/coupling-geometry.md (the paper's Ks wagon, defaults) and docs/method.md,
"Coupling forces". In the secant position Y1 = -F/2 - F_c/2 - (M_x - M_TLC)/a (consistent
variant), so a coupling case moves Y1 by M_TLC/a (one end) or by -F_c/2 (both ends) over case (1).
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from case_helpers import paper_masses
from numeric_text import assert_csv_close

import ykq_engine
from ykq_engine import CaseError, equilibrium, sweeping
from ykq_engine.case import Method
from ykq_engine.cli.sweep import COUPLING_CSV_COLUMNS, coupling_csv_text, csv_text
from ykq_engine.coupling import geometry as cg, loads as coupling
from ykq_engine.io.workbook import build_workbook
from ykq_engine.validation import check_and_derive

DATA = Path(__file__).parent / "data"
EXAMPLES = Path(__file__).parents[1] / "examples"
PAPER = {2: (36.0, 80.0), 3: (48.0, 140.0), 4: (59.0, 200.0)}  # the paper's C_T [mm], F [kN] at 150 m


def geometry_case(radius_m=150.0, **method):
    case = ykq_engine.Case().set("track.radius_m", radius_m)
    for k, v in method.items():
        case = case.set(f"method.{k}", v)
    return case


# ------------------------------------------------------------------ the presets through the case API

def test_new_cases_compute_the_three_presets_and_reproduce_the_paper_at_150_m():
    case = ykq_engine.Case()
    assert [c.force_from for c in case.couplings] == ["entered", "geometry", "geometry", "geometry"]
    assert [c.tightening for c in case.couplings] == ["none", "none", "half", "full"]
    res = ykq_engine.sweep(case)
    for n, (ct, f) in PAPER.items():
        cr = res.by_number(n)
        assert abs(cr.C_T_mm[0] - ct) <= 1.0 and abs(cr.F_buffer_kN[0] - f) <= 3.0
        assert np.all(cr.C_T_mm == cr.C_T_mm[0])  # the same at every speed
    # the solver's numbers (docs/coupling-geometry.md, section 6): 36.12/80.39, 47.79/138.92, 59.10/200.53
    got = [(round(float(res.by_number(n).C_T_mm[0]), 2), round(float(res.by_number(n).F_buffer_kN[0]), 2))
           for n in (2, 3, 4)]
    assert got == [(36.12, 80.39), (47.79, 138.92), (59.10, 200.53)]
    # BG is the preset's (calibrated on Table 4): M = BG F
    for n, bg in ((2, 0.5284), (3, 0.6039), (4, 0.6341)):
        cr = res.by_number(n)
        assert cr.BG_m[0] == bg and cr.M_TLC_kNm[0] == pytest.approx(bg * cr.F_buffer_kN[0], rel=1e-15)


def test_the_paper_case_keeps_its_entered_forces_and_table_4():
    case = ykq_engine.paper_case()
    assert all(c.force_from == "entered" for c in case.couplings) and case.method.coupling_model == "worst"
    res = ykq_engine.sweep(case)
    assert [float(cr.M_TLC_kNm[0]) for cr in res.cases] == [0.0, 0.5284 * 80.0, 0.6039 * 140.0, 0.6341 * 200.0]
    from ykq_engine.table4 import compare_table4
    assert compare_table4(res).ok


def test_at_300_m_the_moment_and_the_y1_offset_are_smaller_than_at_150_m():
    at = {r: ykq_engine.sweep(geometry_case(r)) for r in (150.0, 300.0)}
    for n in (2, 3, 4):
        m150, m300 = (abs(float(at[r].by_number(n).M_TLC_kNm[0])) for r in (150.0, 300.0))
        off150, off300 = (float(at[r].by_number(n).Y1_kN[0] - at[r].by_number(1).Y1_kN[0]) for r in (150.0, 300.0))
        assert m300 < 0.7 * m150 and 0.0 < off300 < 0.7 * off150
        # secant position at the first speed: the offset is M_TLC / a exactly
        assert at[300.0].by_number(n).position[0] == "secant"
        assert off300 == pytest.approx(m300 / 9.0, abs=1e-9)
    # no tightening: F 80.4 -> 31.9 kN, M 42.5 -> 16.8 kN m (docs/coupling-geometry.md, section 7)
    assert float(at[300.0].by_number(2).F_buffer_kN[0]) == pytest.approx(31.88, abs=0.01)
    assert float(at[300.0].by_number(2).M_TLC_kNm[0]) == pytest.approx(0.5284 * 31.878, abs=0.01)


def test_full_tightening_at_300_m_closes_the_outer_buffers_and_eq_19_takes_the_difference():
    loads = check_and_derive(geometry_case(300.0)).coupling
    st = loads.state
    assert st.outer_contact[3] and not st.outer_contact[1]
    f_i, f_o = float(st.inner_force_kN[3]), float(st.outer_force_kN[3])
    assert f_o == pytest.approx(3.7, abs=0.1)  # touch: 5.9 mm, 3.7 kN
    assert float(loads.moment_kNm[3]) == pytest.approx(0.6341 * (f_i - f_o), rel=1e-14)


def test_geometric_lever_when_bg_is_empty():
    case = ykq_engine.Case().set("coupling[2].bg_m", None)
    assert case.couplings[1].preset == "custom" and not ykq_engine.validate(case)
    loads = check_and_derive(case).coupling
    # (CG10): M = F_n BG_inner = F BG_inner / cos(theta) = 72.4 kN m at 150 m, no tightening
    st = loads.state
    m = float(st.inner_force_kN[1] * st.inner_lever_arm_m[1] / math.cos(float(st.coupling_angle_rad[1])))
    assert float(loads.moment_kNm[1]) == pytest.approx(m, rel=1e-14) == pytest.approx(72.4, abs=0.05)
    assert float(loads.bg_m[1]) == pytest.approx(m / float(st.inner_force_kN[1]), rel=1e-14)
    assert float(loads.bg_m[1]) == pytest.approx(0.900, abs=0.001)
    # an entered case needs a BG
    bad = ykq_engine.paper_case().set_coupling(1, bg_m=None)
    assert [p[0] for p in ykq_engine.validate(bad)] == ["coupling[2].bg_m"]


def test_the_radius_study_follows_the_geometry_per_radius():
    case = geometry_case()
    radii = [150.0, 250.0, 350.0]
    grid = ykq_engine.sweep_grid(case, radii, [10.0])
    loads = coupling.loads(case, np.array(radii))
    np.testing.assert_array_equal(grid.M_TLC_kNm, loads.moment_one_end_kNm)
    np.testing.assert_array_equal(grid.F_buffer_kN, loads.force_kN)
    assert np.all(np.diff(grid.M_TLC_kNm[1:], axis=1) < 0.0)  # smaller with the radius
    for k, r in enumerate(radii):  # the grid at R equals the sweep of the case at R
        cr = ykq_engine.sweep(geometry_case(r).set("speed.first_kmh", 10.0).set("speed.include_vmax", False))
        for n in range(4):
            assert grid.Y1_kN[n, k, 0] == float(cr.cases[n].Y1_kN[0])


# ------------------------------------------------------------------ both ends, uniform curve

def test_both_ends_without_train_force_equals_case_1_and_balances():
    case = geometry_case(coupling_model="both_ends")
    res = ykq_engine.sweep(case)
    one = ykq_engine.sweep(geometry_case()).by_number(1)
    for cr in res.cases:
        np.testing.assert_array_equal(cr.Y1_kN, res.by_number(1).Y1_kN)
        np.testing.assert_array_equal(cr.Y_over_Q, res.by_number(1).Y_over_Q)
        np.testing.assert_allclose(cr.Y1_kN, one.Y1_kN, rtol=0, atol=1e-12)
        assert np.all(cr.F_c_kN == 0.0)
    # the couples are still there (shown), they cancel between the two ends
    assert float(res.by_number(4).M_TLC_kNm[0]) == pytest.approx(127.155, abs=1e-3)


@pytest.mark.parametrize("variant", ["consistent", "paper"])
def test_both_ends_with_a_train_force_shifts_y1_by_z_sin_theta_in_balance(variant):
    z = 100.0
    case = geometry_case(coupling_model="both_ends").set("method.variant", variant)
    assert case.method.coupling_model == "both_ends"  # the variant keeps the model
    case = case.set("coupling[3].train_force_kN", z)
    res = ykq_engine.sweep(case)
    theta = 0.5 * float(cg.relative_yaw_rad(150.0, 13.86, 9.0))
    f_c = float(res.by_number(3).F_c_kN[0])
    assert f_c == pytest.approx(-2.0 * z * math.sin(theta), rel=1e-14) == pytest.approx(-9.23, abs=0.005)
    cr, base = res.by_number(3), res.by_number(1)
    secant = (cr.position == "secant") & (base.position == "secant")
    assert secant.sum() > 10
    # Y1 = -F/2 - F_c/2 - (M_x - M)/a: the lateral force at the body centre moves Y1 by -F_c/2
    np.testing.assert_allclose((cr.Y1_kN - base.Y1_kN)[secant], -f_c / 2.0, rtol=0, atol=1e-9)
    # force balance of the body: P1 + P2 + T_y + F_cn + F_v + F_c = 0
    d = ykq_engine.derive(case)
    _, f_v_eq, *_ = sweeping.loads(case, d, cr.F_cn_kN)
    total = cr.P1_kN + cr.P2_kN + cr.T_y1_kN + cr.T_y2_kN + cr.F_cn_kN + f_v_eq + f_c
    assert np.max(np.abs(total)) <= 1e-9


def test_both_ends_moment_balance_through_the_equilibrium():
    """Moment about the pole with the couplings' lateral force at the body centre (x = p - a/2)."""
    case = geometry_case(230.0, coupling_model="both_ends").set("coupling[2].train_force_kN", -300.0)
    d = check_and_derive(case)
    loads = d.coupling
    v = np.array([5.0, 30.0, 55.0])
    f_cn = ykq_engine.sweep(case.set("speed.first_kmh", 5.0).set("speed.step_kmh", 25.0)
                            .set("speed.include_vmax", False)).cases[0].F_cn_kN
    _, f_v_eq, dq, q_e, q_i = sweeping.loads(case, d, f_cn)
    eta = dq / d.wheel_load_kN * case.track.half_gauge_m
    f_c = loads.lateral_force_kN[:, None]
    assert float(f_c[1, 0]) > 0.0  # compression pushes the body to the exterior
    eq = equilibrium.solve(sweeping.model(case, d), f_cn + f_v_eq, loads.moment_kNm[:, None], q_e, q_i, eta, f_c)
    a, p = 9.0, eq.polar_distance_m
    t1, t2 = eq.axle1.t_y_kN, eq.axle2.t_y_kN
    force = eq.P1_kN + eq.P2_kN + t1 + t2 + f_cn + f_v_eq + f_c
    moment = (eq.P1_kN * p + eq.P2_kN * (p - a) + t1 * p + t2 * (p - a) + (f_cn + f_v_eq) * (p - a / 2.0)
              + f_c * (p - a / 2.0) + eq.axle1.moment_x_kNm + eq.axle2.moment_x_kNm - loads.moment_kNm[:, None])
    assert v.size == f_cn.size
    assert np.max(np.abs(force)) <= 1e-9 and np.max(np.abs(moment)) <= 1e-8
    assert np.all(loads.moment_kNm == 0.0)


def test_the_closed_form_is_the_sum_of_the_six_end_forces():
    case = geometry_case(200.0, coupling_model="both_ends").set("coupling[4].train_force_kN", 250.0)
    loads = check_and_derive(case).coupling
    ends = cg.both_ends(coupling.geometry_of(case), loads.state)
    np.testing.assert_allclose(loads.lateral_force_kN[1:], ends.lateral_force_kN[1:], rtol=0, atol=1e-9)
    np.testing.assert_allclose(ends.moment_about_centre_kNm[1:], 0.0, atol=1e-9)
    np.testing.assert_allclose(ends.longitudinal_force_kN[1:], 0.0, atol=1e-9)


def test_entered_forces_with_both_ends_keep_only_the_train_force():
    case = ykq_engine.paper_case().set("method.coupling_model", "both_ends")
    assert case.method.variant == "paper" and case.method.matching_variant() == "paper"
    res = ykq_engine.sweep(case)
    for cr in res.cases:
        np.testing.assert_array_equal(cr.Y1_kN, res.by_number(1).Y1_kN)
    np.testing.assert_array_equal(res.by_number(1).Y1_kN, ykq_engine.sweep(ykq_engine.paper_case()).by_number(1).Y1_kN)


# ------------------------------------------------------------------ the method switch and the variant

def test_coupling_model_is_not_a_switch_of_the_variant():
    m = Method.paper()
    assert m.coupling_model == "worst" and "coupling_model" not in m.switches
    # a file of version 0.1: "one_end", written into every file it saved, is read as the worst
    # of the ends (not the front end only, the best case for axle 1)
    old = ykq_engine.loads_case('[method]\nvariant = "paper"\ncoupling_model = "one_end"\n')
    assert old.method.coupling_model == "worst"
    v = ykq_engine.assess(ykq_engine.sweep(old))
    assert v.verdict == "fail" and not any(n.startswith("only the front end") for n in v.notes)
    front = ykq_engine.assess(ykq_engine.sweep(old.set("method.coupling_model", "front_end")))
    assert front.verdict == "pass" and any(n.startswith("only the front end angled is assessed") for n in front.notes)
    case = ykq_engine.paper_case().set("method.coupling_model", "both_ends")
    assert case.set("method.variant", "consistent").method == replace(Method.consistent(), coupling_model="both_ends")
    assert case.set("method.a3_eta_zero", False).method.variant == "custom"
    text = ykq_engine.dumps_case(case)
    assert 'coupling_model = "both_ends"' in text and ykq_engine.loads_case(text) == case
    bad = ykq_engine.validate(case.set("method.coupling_model", "middle"))
    assert [p[0] for p in bad] == ["method.coupling_model"]


# ------------------------------------------------------------------ presets and edits

def test_choosing_a_preset_keeps_the_force_source():
    paper = ykq_engine.paper_case()
    # the paper case: a case without moment turned into a B36 preset takes the others' source
    c = paper.set("coupling[1].preset", "b36_half").couplings[0]
    assert (c.force_from, c.tightening, c.force_kN) == ("entered", "half", 140.0)
    new = ykq_engine.Case()
    c = new.set("coupling[1].preset", "b36_half").couplings[0]
    assert (c.force_from, c.tightening, c.preset) == ("geometry", "half", "b36_half")
    assert new.coupling_from_preset("b36_full").force_from == "geometry"
    assert paper.coupling_from_preset("b36_full").force_from == "entered"
    # the case without moment is always entered
    c = new.set("coupling[3].preset", "without").couplings[2]
    assert (c.force_from, c.force_kN, c.bg_m) == ("entered", 0.0, 0.0)
    assert new.set("coupling[1].force_from", "geometry").couplings[0].preset == "custom"
    # a tightening that is not the preset's, or a typed F, leaves the preset; a typed F is entered
    assert new.set("coupling[2].tightening", "half").couplings[1].preset == "custom"
    c = new.set("coupling[2].force_kN", 95.0).couplings[1]
    assert (c.force_from, c.force_kN, c.preset) == ("entered", 95.0, "custom")


# ------------------------------------------------------------------ files before issue 9

@pytest.mark.parametrize("name", ["paper_ks_r150_before_issue9", "consistent_before_issue9"])
def test_a_file_from_before_issue_9_loads_and_gives_identical_results(name):
    """The files were written, and their CSV computed, by the code of main before the coupling
    geometry. Read as then (the front end's moment; the consistent variant with the paper's
    masses and eq. (25) as printed: switches A7, A8), they give the same numbers; with today's
    defaults the Table 4 columns of the paper variant are unchanged."""
    case = ykq_engine.load_case(DATA / f"{name}.toml")
    assert all(c.force_from == "entered" and c.train_force_kN == 0.0 for c in case.couplings)
    assert case.method.coupling_model == "worst"  # absent: the default
    then = case.set("method.coupling_model", "front_end")
    if then.method.variant == "consistent":
        then = paper_masses(then)
    expected = (DATA / f"{name}.csv").read_text()
    # number by number (rtol 1e-12): the last digit of a float depends on the CPU and numpy
    assert_csv_close(csv_text(ykq_engine.sweep(then)), expected)
    if case.method.variant == "paper":
        table4 = "case,label,speed_kmh,F_cn_kN,F_v_kN,Q_e_kN,Q_i_kN,Y1_kN,Y_over_Q,position"
        only = "\n".join(",".join(r.split(",")[:10]) for r in expected.splitlines()[1:])
        assert_csv_close(csv_text(ykq_engine.sweep(case)), table4 + "\n" + only + "\n")


def test_the_old_example_is_the_paper_case_and_the_new_example_says_so():
    old = ykq_engine.load_case(DATA / "paper_ks_r150_before_issue9.toml")
    assert old == ykq_engine.paper_case() == ykq_engine.load_case(EXAMPLES / "paper_ks_r150.toml")
    assert [c.tightening for c in old.couplings] == ["none", "none", "half", "full"]  # from the presets
    consistent = ykq_engine.load_case(DATA / "consistent_before_issue9.toml")
    c3 = consistent.couplings[2]  # written with preset b36_half and F = 150 kN, BG = 0.9 m (set_coupling)
    assert (c3.preset, c3.tightening, c3.force_kN, c3.bg_m) == ("b36_half", "half", 150.0, 0.9)
    assert consistent.couplings[4].tightening == "none"  # a custom case
    geo = ykq_engine.load_case(EXAMPLES / "b36_geometry_r300.toml")
    assert geo.track.radius_m == 300.0 and [c.force_from for c in geo.couplings][1:] == ["geometry"] * 3


def test_a_file_without_coupling_cases_gets_the_papers_entered_ones(tmp_path):
    case = ykq_engine.loads_case("[track]\nradius_m = 200.0\n")
    assert case.couplings == ykq_engine.paper_case().couplings
    # the same numbers main's code gave (written with it: 80 kN, BG 0.5284 m at 200 m, consistent)
    res = ykq_engine.sweep(case)
    off = res.by_number(2).Y1_kN - res.by_number(1).Y1_kN
    secant = (res.by_number(2).position == "secant") & (res.by_number(1).position == "secant")
    np.testing.assert_allclose(off[secant], 0.5284 * 80.0 / 9.0, rtol=0, atol=1e-9)


def test_an_entered_case_ignores_a_geometry_it_does_not_use():
    # a 15 m wheelbase is longer than the default length over buffers: only a problem where used
    case = ykq_engine.paper_case().set("wagon.pitch_m", 15.0)
    assert ykq_engine.validate(case) == []
    probs = ykq_engine.validate(case.set("coupling[2].force_from", "geometry"))
    assert [p[0] for p in probs] == ["coupling_geometry.length_over_buffers_m"]


def test_round_trip_of_a_geometry_case(tmp_path):
    ch = cg.BufferCharacteristic("measured", (0.0, 20.0, 50.0, 100.0), (0.0, 40.0, 130.0, 420.0))
    case = (ykq_engine.Case().set("coupling[2].bg_m", None).set("coupling[3].tightening", "entered")
            .set("coupling[3].tightening_mm", 50.0).set("coupling[4].train_force_kN", -120.5)
            .set("coupling_geometry.buffer", ch).set("coupling_geometry.buffer_head_radius_mm", 2750.0)
            .set("method.coupling_model", "both_ends"))
    path = ykq_engine.save_case(case, tmp_path / "g.toml")
    text = path.read_text()
    assert "[coupling_geometry.buffer]" in text and "stroke_mm = [" in text
    back = ykq_engine.load_case(path)
    assert back == case and back.couplings[1].bg_m is None
    default = ykq_engine.dumps_case(ykq_engine.Case())
    assert 'name = "paper B36 points + assumed tail (105 mm, 450 kN)"\n\n' in default  # no points


# ------------------------------------------------------------------ bad geometry, named

@pytest.mark.parametrize("change, key, words", [
    # 2b = 1500 mm, head 200 mm, rho = 5000 mm: at 150 m the heads touch 231 mm off their axes
    ({"coupling_geometry.buffer_spacing_mm": 1500.0, "coupling_geometry.buffer_head_width_mm": 200.0,
      "coupling_geometry.buffer_head_radius_mm": 5000.0}, "coupling_geometry.buffer_head_radius_mm",
     "cannot touch"),
    ({"coupling[3].tightening": "entered", "coupling[3].tightening_mm": 80.0}, "coupling[3].tightening_mm",
     "between 0 and 75 mm"),
    ({"coupling[3].tightening": "entered", "coupling_geometry.screw_tightening_range_mm": 30.0,
      "coupling[3].tightening_mm": 37.5}, "coupling[3].tightening_mm", "between 0 and 30 mm"),
    ({"coupling[2].tightening": "quarter"}, "coupling[2].tightening", "must be one of"),
    ({"coupling[2].force_from": "measured"}, "coupling[2].force_from", "must be one of"),
    ({"coupling_geometry.half_coupling_length_mm": 250.0}, "coupling_geometry.half_coupling_length_mm",
     "between 300 and 2000 mm"),
    ({"coupling[4].train_force_kN": 5000.0}, "coupling[4].train_force_kN", "between -1000 and 1000 kN"),
])
def test_bad_geometry_is_refused_naming_the_key(change, key, words):
    case = ykq_engine.Case()
    for k, v in change.items():
        case = case.set(k, v)
    with pytest.raises(CaseError) as exc:
        ykq_engine.sweep(case)
    assert [p[0] for p in exc.value.problems] == [key]
    assert words in str(exc.value)


def test_a_characteristic_that_is_not_increasing_is_refused_in_a_file(tmp_path):
    text = ykq_engine.dumps_case(ykq_engine.Case()).replace(
        'name = "paper B36 points + assumed tail (105 mm, 450 kN)"',
        'name = "worn"\nstroke_mm = [0.0, 30.0, 60.0, 90.0]\nforce_kN = [0.0, 80.0, 70.0, 300.0]')
    with pytest.raises(CaseError) as exc:
        ykq_engine.loads_case(text)
    assert [p[0] for p in exc.value.problems] == ["coupling_geometry.buffer.force_kN"]
    assert "strictly increasing" in str(exc.value)
    with pytest.raises(CaseError, match=r"coupling_geometry.buffer.name = 'other': only the bundled"):
        ykq_engine.loads_case(ykq_engine.dumps_case(ykq_engine.Case()).replace(
            'name = "paper B36 points + assumed tail (105 mm, 450 kN)"', 'name = "other"'))
    with pytest.raises(CaseError, match=r"coupling_geometry.buffer_spacing_m: unknown key \(did you mean "
                                        r"coupling_geometry.buffer_spacing_mm\?\)"):
        ykq_engine.loads_case("[coupling_geometry]\nbuffer_spacing_m = 1.75\n")


def test_buffers_that_go_solid_are_refused_naming_the_tightening():
    short = cg.BufferCharacteristic("short", (0.0, 20.0, 40.0), (0.0, 60.0, 150.0))
    case = ykq_engine.Case().set("coupling_geometry.buffer", short).set("coupling_geometry.buffer_stroke_mm", 50.0)
    probs = ykq_engine.validate(case)
    # no tightening: C_T 36 mm < 40 mm; half and full go beyond the characteristic's end
    assert [p[0] for p in probs] == ["coupling[3].tightening", "coupling[4].tightening"]
    assert "beyond the end of the buffer characteristic (40 mm" in probs[0][2]
    assert not ykq_engine.validate(case.set("coupling[3].enabled", False).set("coupling[4].enabled", False))


# ------------------------------------------------------------------ CSV and workbook

def test_the_coupling_csv_and_the_inputs_sheet_carry_the_computed_forces():
    case = ykq_engine.Case().set("coupling[3].train_force_kN", 50.0).set("coupling[2].bg_m", None)
    res = ykq_engine.sweep(case)
    loads = res.derived.coupling
    rows = [line.split(",") for line in coupling_csv_text(res).splitlines()]
    assert tuple(rows[0]) == COUPLING_CSV_COLUMNS
    head = rows[0]
    for i, row in enumerate(rows[1:]):
        assert row[head.index("input_force_from")] == case.couplings[i].force_from
        for key in coupling.QUANTITY_FIELDS:
            value = float(loads.quantity(key)[i])
            cell = row[head.index(key)]
            assert (cell == "" and not math.isfinite(value)) or float(cell) == value
    assert rows[2][head.index("input_bg_m")] == ""  # the geometric lever
    assert float(rows[3][head.index("input_train_force_kN")]) == 50.0
    ws = build_workbook(res)["Inputs"]
    cells = {r[0]: r[1:] for r in ws.iter_rows(values_only=True) if r[0] is not None}
    assert cells["coupling[2].bg_m"][0] == "geometric lever (CG10)"
    assert cells["coupling[3].force_from"][0] == "geometry"
    assert cells["coupling[3].C_T"][0] == float(loads.compression_mm[2])
    assert cells["coupling[3].F"][0] == float(loads.force_kN[2])
    assert cells["coupling[3].M_TLC"][0] == float(loads.moment_one_end_kNm[2])
    assert cells["coupling[4].BG"][0] == 0.6341
    assert cells["coupling_geometry.length_over_buffers_m"][0] == 13.86
    assert cells["method.coupling_model"][0] == "worst"
    assert cells["coupling_geometry.buffer.points"][0] == 5
