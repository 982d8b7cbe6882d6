"""Coupling forces from the coupling geometry (ykq_engine.coupling.geometry, issue 9).

Hand values below are worked out in the comments from the formulas of
docs/coupling-geometry.md, (CG1)-(CG13), for the paper's Ks wagon (L = 13.86 m, a = 9 m,
2b = 1750 mm, rho = 1500 mm, L_D = 998.5 mm, 2S^M = 75 mm).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from ykq_engine.coupling import geometry as cg

GEOM = cg.CouplingGeometry()
SETTINGS = settings(max_examples=40, deadline=None)


# ------------------------------------------------------------------ geometry by hand

def test_relative_yaw_at_150_m_by_hand():
    # d = sqrt(150^2 - 4.5^2) = sqrt(22479.75) = 149.932486 m
    # L/2 / d = 6.93 / 149.932486 = 0.0462208
    # atan(0.0462208) = 0.0462208 - 0.0462208^3/3 + ... = 0.0461879 rad
    # psi = 2 * 0.0461879 = 0.0923759 rad = 5.2927 deg   (about L/R = 0.0924)
    psi = cg.relative_yaw_rad(150.0, 13.86, 9.0)
    assert psi == pytest.approx(0.0923759, abs=2e-7)
    assert math.degrees(psi) == pytest.approx(5.2927, abs=1e-4)


def test_end_throw_at_150_m_by_hand():
    # sqrt(150^2 - 4.5^2 + 6.93^2) - 150 = sqrt(22527.7749) - 150 = 0.0925544 m
    # (about (L^2 - a^2)/(8R) = (192.0996 - 81)/1200 = 0.0925830 m)
    assert cg.end_throw_mm(150.0, 13.86, 9.0) == pytest.approx(92.554, abs=1e-3)


def test_geometric_compression_at_150_m_by_hand():
    # theta = psi/2 = 0.0461879; tan(theta) = 0.0462208; sec(theta) - 1 = 0.00106761
    # G(t) = b tan + (rho - L_D + t/2)(sec - 1) + t/2     (CG6), b = 875 mm
    #   t = 0:    875 * 0.0462208 + 501.5 * 0.00106761          = 40.4432 + 0.5354 = 40.979 mm
    #   t = 37.5: 40.4432 + 520.25 * 0.00106761 + 18.75         = 59.749 mm
    #   t = 75:   40.4432 + 539.0 * 0.00106761 + 37.5           = 78.519 mm
    g = cg.geometric_compression_mm(GEOM, 150.0, np.array([0.0, 37.5, 75.0]))
    np.testing.assert_allclose(g, [40.979, 59.749, 78.519], atol=1e-3)


def test_tightening_levels():
    assert [cg.tightening_mm(lv, GEOM) for lv in ("none", "half", "full")] == [0.0, 37.5, 75.0]
    assert cg.tightening_mm("entered", GEOM, 20.0) == 20.0
    with pytest.raises(ValueError):
        cg.tightening_mm("entered", GEOM)


def test_the_heads_touch_and_the_coupling_closes_in_the_mirrored_neighbour():
    # independent of (CG4)-(CG5): place the neighbour's points by mirroring this wagon's points
    # through the interface plane and measure: the inner sphere centres are 2 rho apart (the
    # heads touch), the draw-gear pivots are 2 L_D - t apart (the coupling is at its length)
    for level in ("none", "half", "full"):
        t = cg.tightening_mm(level, GEOM)
        s = cg.solve(GEOM, 150.0, t)
        th = float(s.coupling_angle_rad)
        half_l = 6930.0
        plane_x = half_l + float(s.centre_gap_mm)          # interface plane on the axis
        n = np.array([math.cos(th), -math.sin(th)])

        def mirror(p, plane_x=plane_x, n=n):
            return p - 2.0 * np.dot(p - np.array([plane_x, 0.0]), n) * n

        centre = np.array([half_l - float(s.inner_compression_mm) - 1500.0, -875.0])
        hook = np.array([half_l - 998.5 + float(s.draw_gear_compression_mm), 0.0])
        assert np.linalg.norm(mirror(centre) - centre) == pytest.approx(3000.0, abs=1e-6)
        assert np.linalg.norm(mirror(hook) - hook) == pytest.approx(2 * 998.5 - t, abs=1e-6)
        assert float(s.hook_distance_mm) == pytest.approx(2 * 998.5 - t, abs=1e-6)


# ------------------------------------------------------------------ the paper's three cases

@pytest.mark.parametrize("level", ["none", "half", "full"])
def test_presets_at_150_m_reproduce_the_paper(level):
    c_t, force = cg.PAPER_TARGETS[level]
    s = cg.solve(GEOM, 150.0, cg.tightening_mm(level, GEOM))
    assert abs(float(s.inner_compression_mm) - c_t) <= 1.0
    assert abs(float(s.inner_force_kN) - force) <= 3.0
    # the outer buffers are apart at R = 150 m, so the tension is the inner buffer's force
    assert s.contact == "inner" and float(s.outer_force_kN) == 0.0
    assert float(s.tension_kN) * math.cos(float(s.coupling_angle_rad)) == pytest.approx(
        float(s.inner_force_kN), rel=1e-9)
    assert bool(s.admissible)


def test_default_draw_gear_is_the_calibration_rounded():
    p0, k = cg.calibrate_draw_gear(GEOM)
    assert p0 == pytest.approx(GEOM.draw_gear_preload_kN, abs=0.05)
    assert k == pytest.approx(GEOM.draw_gear_stiffness_kN_per_mm, abs=0.005)


def test_calibration_by_hand():
    # C_A needed = G - C_T: 40.979 - 36 = 4.979, 59.749 - 48 = 11.749, 78.519 - 59 = 19.519 mm
    # at T = 80, 140, 200 kN (mean C_A 12.082 mm). Least-squares line through them:
    # slope = (-60 * (4.979 - 12.082) + 60 * (19.519 - 12.082)) / (2 * 60^2) = 0.121170 mm/kN,
    # k = 1/slope = 8.2529 kN/mm, P0 = 140 - 12.082 * 8.2529 = 40.29 kN
    p0, k = cg.calibrate_draw_gear(GEOM)
    assert k == pytest.approx(8.2529, abs=2e-3)
    assert p0 == pytest.approx(40.29, abs=0.02)


def test_one_end_moment_entered_bg_and_geometric():
    s = cg.solve(GEOM, 150.0, 0.0)
    assert float(cg.one_end_moment_kNm(s, 0.5284)) == pytest.approx(0.5284 * float(s.inner_force_kN))
    # geometric lever arm: b cos(theta) - (L_D - C_A - C_T - rho) sin(theta)
    # = 875 * 0.998934 - (998.5 - 4.86 - 36.12 - 1500) * 0.0461715 = 874.07 + 25.03 = 899.1 mm
    assert float(s.bg_geometric_m) == pytest.approx(0.8991, abs=2e-4)
    assert float(cg.one_end_moment_kNm(s)) == pytest.approx(
        float(s.inner_force_kN) / math.cos(float(s.coupling_angle_rad)) * 0.89911, rel=2e-4)


# ------------------------------------------------------------------ forces at both ends

STATES = [(150.0, 0.0, 0.0), (150.0, 75.0, 0.0), (300.0, 75.0, 0.0), (150.0, 37.5, 120.0),
          (200.0, 75.0, -150.0), (350.0, 75.0, 40.0)]


@pytest.mark.parametrize("radius, t, z", STATES)
def test_forces_at_both_ends_balance(radius, t, z):
    s = cg.solve(GEOM, radius, t, z)
    ends = cg.both_ends(GEOM, s)
    th = float(s.coupling_angle_rad)
    # each end: coupling, inner and outer buffer forces add up to the train force Z along the
    # interface normal n (front n = (cos, -sin), rear (-cos, -sin))
    np.testing.assert_allclose(ends.end_force_kN[0], [z * math.cos(th), -z * math.sin(th)], atol=1e-9)
    np.testing.assert_allclose(ends.end_force_kN[1], [-z * math.cos(th), -z * math.sin(th)], atol=1e-9)
    # the front end's moment about its draw-gear pivot is -M_TLC (turns the front to the interior)
    hook = ends.point_m[0, 0]
    about_hook = ((ends.point_m[0, :, 0] - hook[0]) * ends.force_kN[0, :, 1]
                  - (ends.point_m[0, :, 1] - hook[1]) * ends.force_kN[0, :, 0]).sum()
    assert about_hook == pytest.approx(-float(s.moment_one_end_kNm), abs=1e-9)
    # both ends together: the couples cancel, what is left is -2 Z sin(theta) laterally
    assert float(ends.moment_about_centre_kNm) == pytest.approx(0.0, abs=1e-9)
    assert float(ends.longitudinal_force_kN) == pytest.approx(0.0, abs=1e-9)
    assert float(ends.lateral_force_kN) == pytest.approx(-2.0 * z * math.sin(th), abs=1e-9)


def test_both_ends_lateral_force_by_hand():
    # Z = 100 kN tension at R = 150 m: -2 * 100 * sin(0.0461879) = -9.2343 kN (to the interior)
    ends = cg.both_ends(GEOM, cg.solve(GEOM, 150.0, 75.0, 100.0))
    assert float(ends.lateral_force_kN) == pytest.approx(-9.2343, abs=1e-4)


def test_the_draw_gear_and_the_buffers_follow_their_characteristics():
    s = cg.solve(GEOM, np.array([120.0, 150.0, 280.0, 340.0]), 75.0)
    np.testing.assert_allclose(s.draw_gear_force_kN, 40.3 + 8.25 * s.draw_gear_compression_mm, rtol=1e-12)
    np.testing.assert_allclose(s.inner_force_kN, GEOM.buffer.force_at_kN(s.inner_compression_mm))
    np.testing.assert_allclose(s.draw_gear_force_kN, s.inner_force_kN + s.outer_force_kN, rtol=1e-9)
    # (CG6): c = G - C_A while the coupling is taut
    np.testing.assert_allclose(s.inner_compression_mm,
                               s.geometric_compression_mm - s.draw_gear_compression_mm, atol=1e-9)
    # the outer buffers touch at 340 m (spread 2 b tan(theta) = 35 mm < C_T) but not at 120 m
    assert list(s.contact) == ["inner", "inner", "both", "both"]


# ------------------------------------------------------------------ monotonicity (hypothesis)

@SETTINGS
@given(r1=st.floats(100.0, 350.0), r2=st.floats(100.0, 350.0), t=st.floats(0.0, 75.0))
def test_compression_decreases_with_the_radius(r1, r2, t):
    lo, hi = sorted((r1, r2))
    s = cg.solve(GEOM, np.array([lo, hi]), t)
    assert s.inner_compression_mm[0] >= s.inner_compression_mm[1] - 1e-9
    assert s.inner_force_kN[0] >= s.inner_force_kN[1] - 1e-9


@SETTINGS
@given(r=st.floats(100.0, 350.0), t1=st.floats(0.0, 75.0), t2=st.floats(0.0, 75.0))
def test_compression_increases_with_the_tightening(r, t1, t2):
    lo, hi = sorted((t1, t2))
    s = cg.solve(GEOM, r, np.array([lo, hi]))
    assert s.inner_compression_mm[0] <= s.inner_compression_mm[1] + 1e-9
    assert s.tension_kN[0] <= s.tension_kN[1] + 1e-9


def test_force_against_radius_is_one_solve_per_level():
    table = cg.force_against_radius(GEOM)
    f = np.array([table[lv].inner_force_kN for lv in ("none", "half", "full")])
    assert f.shape == (3, 6)
    assert np.all(np.diff(f, axis=1) < 0.0)          # falls with R
    assert np.all(np.diff(f, axis=0) > 0.0)          # rises with the tightening
    one = cg.solve(GEOM, 250.0, 37.5)
    assert table["half"].inner_force_kN[3] == pytest.approx(float(one.inner_force_kN), rel=1e-12)
    # at R = 300 m the no-tightening force is well below the paper's 80 kN at 150 m
    assert table["none"].inner_force_kN[4] < 0.5 * 80.0


# ------------------------------------------------------------------ states the geometry reports

def test_buffers_lift_off_under_a_large_train_tension():
    s = cg.solve(GEOM, 350.0, 0.0, 500.0)
    assert s.contact == "none" and float(s.inner_force_kN) == 0.0
    assert float(s.tension_kN) == pytest.approx(500.0)
    # C_A = (Z cos(theta) - P0)/k = (500 * 0.999804 - 40.3)/8.25 = 55.70 mm
    assert float(s.draw_gear_compression_mm) == pytest.approx(55.70, abs=0.01)


def test_a_compressive_train_force_slackens_the_coupling():
    s = cg.solve(GEOM, 150.0, 75.0, -400.0)
    assert bool(s.coupling_slack) and float(s.tension_kN) == 0.0
    th = float(s.coupling_angle_rad)
    assert float(s.inner_force_kN + s.outer_force_kN) == pytest.approx(400.0 * math.cos(th), rel=1e-9)


def test_solid_buffers_are_not_a_result():
    s = cg.solve(GEOM, 100.0, 75.0, -800.0)
    assert bool(s.blocked) and not bool(s.admissible)
    assert math.isnan(float(s.inner_force_kN)) and math.isnan(float(s.moment_one_end_kNm))


def test_heads_that_would_touch_off_the_head_are_not_a_result():
    g = cg.CouplingGeometry(buffer_head_radius_mm=4000.0)
    s = cg.solve(g, 100.0, 0.0)
    # rho sin(theta) at R = 100 m: theta = atan(6.93/99.8987) = 0.069259; 4000 * 0.069204 = 276.8 mm
    assert float(s.head_contact_offset_mm) == pytest.approx(276.8, abs=0.1)
    assert bool(s.heads_miss) and not bool(s.admissible)
    (key, value, msg), = cg.problems(g, radius_m=100.0)
    assert key == "coupling_geometry.buffer_head_radius_mm" and value == 4000.0
    assert "cannot touch" in msg and "at most 2673 mm" in msg


# ------------------------------------------------------------------ validation

def test_defaults_are_valid():
    assert cg.problems(GEOM, radius_m=100.0) == []
    assert cg.coupling_case_problems("full", None, GEOM) == []


@pytest.mark.parametrize("change, key, words", [
    ({"length_over_buffers_m": 8.0}, "coupling_geometry.length_over_buffers_m", "longer than the pitch"),
    ({"buffer_spacing_mm": 900.0}, "coupling_geometry.buffer_spacing_mm", "between 1500 and 2000 mm"),
    ({"screw_tightening_range_mm": float("nan")}, "coupling_geometry.screw_tightening_range_mm", "finite"),
    ({"draw_gear_stiffness_kN_per_mm": 0.0}, "coupling_geometry.draw_gear_stiffness_kN_per_mm", "between 0.5 and 200"),
    ({"buffer_stroke_mm": 55.0}, "coupling_geometry.buffer.stroke_mm", "beyond the buffer stroke"),
])
def test_bad_geometry_names_the_field(change, key, words):
    from dataclasses import replace
    found = cg.problems(replace(GEOM, **change))
    assert [k for k, _, _ in found] == [key]
    assert words in found[0][2]


def test_tightening_beyond_the_range_is_refused():
    (key, value, msg), = cg.coupling_case_problems("entered", 80.0, GEOM, prefix="coupling[3]")
    assert key == "coupling[3].tightening_mm" and value == 80.0
    assert "between 0 and 75 mm" in msg
    (key, _, msg), = cg.coupling_case_problems("tight", None, GEOM, prefix="coupling[2]")
    assert key == "coupling[2].tightening" and "'none', 'half', 'full', 'entered'" in msg
    (key, _, _), = cg.coupling_case_problems("none", None, GEOM, train_force_kN=2000.0)
    assert key == "coupling[1].train_force_kN"


@pytest.mark.parametrize("strokes, forces, key, words", [
    ((0, 36, 48, 59), (0, 80, 70, 200), "force_kN", "strictly increasing"),
    ((0, 36, 36, 59), (0, 80, 140, 200), "stroke_mm", "strictly increasing"),
    ((5, 36, 48, 59), (0, 80, 140, 200), "stroke_mm", "origin"),
    ((0, 36, 48, 120), (0, 80, 140, 200), "stroke_mm", "beyond the buffer stroke"),
    ((0, 36), (0, 80), "stroke_mm", "at least 3 points"),
    ((0, 36, 36.001, 59), (0, 80, 140, 200), "stroke_mm", "at least 0.01 mm"),
    (tuple(range(1001)), tuple(range(1001)), "stroke_mm", "at most 1000"),
])
def test_a_characteristic_that_is_not_a_characteristic(strokes, forces, key, words):
    ch = cg.BufferCharacteristic("x", tuple(map(float, strokes)), tuple(map(float, forces)))
    found = ch.problems(buffer_stroke_mm=105.0)
    assert found and found[0][0] == f"coupling_geometry.buffer.{key}" and words in found[0][2]


# ------------------------------------------------------------------ the characteristic and its CSV

def test_default_characteristic_passes_through_the_paper_points():
    ch = cg.default_buffer_characteristic()
    np.testing.assert_allclose(ch.force_at_kN([0.0, 36.0, 48.0, 59.0, 105.0]), [0, 80, 140, 200, 450])
    assert ch.force_at_kN(-3.0) == 0.0 and math.isnan(ch.force_at_kN(106.0))
    c = np.linspace(0.0, 105.0, 1001)
    assert np.all(np.diff(ch.force_at_kN(c)) > 0.0)   # monotone interpolation


def test_csv_loader_reads_a_file(tmp_path):
    p = tmp_path / "buffer.csv"
    p.write_text("# a test buffer\nstroke_mm,force_kN\n0,0\n30,100\n105,900\n", encoding="utf-8")
    ch = cg.load_buffer_characteristic_csv(p, buffer_stroke_mm=105.0)
    assert ch.name == "buffer" and ch.stroke_mm == (0.0, 30.0, 105.0) and ch.force_kN == (0.0, 100.0, 900.0)


@pytest.mark.parametrize("text, words", [
    ("stroke_mm,force_kN\n0,0\n30,abc\n105,900\n", "line 3: '30,abc': expected two numbers"),
    ("0,0\n30\n105,900\n", "line 2: '30': expected two numbers"),
    ("0,0\n30,100,7\n105,900\n", "line 2: '30,100,7': expected two columns"),
    ("# nothing\n", "no data rows"),
    ("0,0\n30,100\n60,90\n", "coupling_geometry.buffer.force_kN = [0.0, 100.0, 90.0]: must be strictly increasing"),
    ("0,0\n30,100\n160,900\n", "beyond the buffer stroke"),
])
def test_csv_loader_errors_name_the_file_and_line(tmp_path, text, words):
    p = tmp_path / "bad_buffer.csv"
    p.write_text(text, encoding="utf-8")
    with pytest.raises(ValueError) as err:
        cg.load_buffer_characteristic_csv(p, buffer_stroke_mm=105.0)
    assert str(p) in str(err.value) and words in str(err.value)


def test_csv_loader_refuses_a_huge_file(tmp_path):
    p = tmp_path / "huge.csv"
    p.write_text("0,0\n" + "#" * 1_100_000 + "\n", encoding="utf-8")
    with pytest.raises(ValueError, match="larger than 1000 kB"):
        cg.load_buffer_characteristic_csv(p)


def test_csv_loader_missing_file(tmp_path):
    with pytest.raises(ValueError, match="cannot read the buffer characteristic"):
        cg.load_buffer_characteristic_csv(tmp_path / "none.csv")


def test_solve_is_vectorised_over_the_radius():
    r = np.array([100.0, 175.0, 260.0, 333.0])
    together = cg.solve(GEOM, r, 37.5)
    for i, ri in enumerate(r):
        alone = cg.solve(GEOM, ri, 37.5)
        assert together.inner_compression_mm[i] == pytest.approx(float(alone.inner_compression_mm), abs=1e-9)


def test_the_figure_script_draws_the_three_panels(tmp_path):
    import runpy
    import xml.etree.ElementTree as ET
    from pathlib import Path

    tool = runpy.run_path(str(Path(__file__).parents[1] / "tools" / "draw_coupling_geometry.py"))
    out = tmp_path / "figure.svg"
    tool["main"]([str(out)])
    root = ET.parse(out).getroot()
    texts = " ".join(t.text or "" for t in root.iter("{http://www.w3.org/2000/svg}text"))
    assert "(a)" in texts and "(b)" in texts and "(c)" in texts
    assert "C_T = 59.1 mm" in texts and "psi = 2 atan" in texts
