"""Studies (ykq_engine.studies.study, docs/study.md): the worst values over the speeds against swept
inputs, checked against plain sweeps."""

from pathlib import Path

import numpy as np
import pytest
from case_helpers import paper_masses

import ykq_engine
from ykq_engine import CaseError, equilibrium
from ykq_engine.assessment import assess
from ykq_engine.studies.maps import case_admissible, heat_map_axes, radius_speed_map, radius_speed_map_steps
from ykq_engine.studies.run import StudyCancelled, _speed_rows, run_study, study_steps
from ykq_engine.studies.study import (
    Axis,
    Study,
    default_range,
    inert_reason,
    limit_lines,
    numeric_keys,
    parse_axis,
    settings_study,
    study_problems,
)


def _sweep_worst(case):
    """The study's quantities from a plain sweep: per coupling case (YQ, speed, |sum Y|, Y1, all ok)."""
    out = {}
    for c in ykq_engine.sweep(case).cases:
        ok = c.admissible
        yq = np.where(ok, c.YQ_flange, -np.inf)
        k = int(np.argmax(yq))
        s = np.where(ok, np.maximum(c.SumY1_abs_kN, c.SumY2_abs_kN), -np.inf)
        j = int(np.argmax(np.where(ok, np.abs(c.Y1_kN), -np.inf)))
        out[c.number] = (c.YQ_flange[k], c.speed_kmh[k], float(s.max()), c.Y1_kN[j], c.speed_kmh[j], bool(ok.all()))
    return out


def _study_at(result, number, i):
    sc = result.by_number(number)
    return (sc.YQ_flange[i], sc.YQ_flange_speed_kmh[i], sc.SumY_abs_kN[i], sc.Y1_kN[i], sc.Y1_speed_kmh[i],
            bool(sc.all_admissible[i]))


def _assert_same(study_values, sweep_values):
    *nums_a, ok_a = study_values
    *nums_b, ok_b = sweep_values
    np.testing.assert_array_equal(nums_a, nums_b)
    assert ok_a == ok_b


@pytest.mark.parametrize("key, value", [
    ("track.radius_m", 150.0), ("track.radius_m", 237.5), ("coupling[4].force_kN", 250.0),
    ("coupling[2].bg_m", 0.2), ("wagon.pitch_m", 7.0), ("limits.yq_limit", 0.4),
])
def test_a_study_of_one_point_equals_the_plain_sweep(key, value):
    case = ykq_engine.paper_case()
    result = run_study(Study(case, (Axis(key, value, value, 1),)))
    at = case.set(key, value)
    direct = _sweep_worst(at)
    verdict = assess(ykq_engine.sweep(at))
    assert [c.number for c in result.cases] == [1, 2, 3, 4]
    for cv in verdict.cases:
        _assert_same(_study_at(result, cv.number, 0), direct[cv.number])
        sc = result.by_number(cv.number)
        nadal, yq_limit, prud = cv.checks
        assert sc.margin_nadal[0] == nadal.margin
        assert sc.margin_yq_limit[0] == yq_limit.margin
        assert sc.margin_prudhomme_kN[0] == prud.margin
        assert sc.verdict[0] == cv.verdict
        assert yq_limit.limit == result.yq_limit[0]


def test_the_paper_case_at_150_m():
    """The assessment's documented numbers (docs/method.md, "Limits and verdict")."""
    r = run_study(Study(ykq_engine.paper_case(), (Axis("track.radius_m", 150.0, 150.0, 1),)))
    c1 = r.by_number(1)
    assert c1.YQ_flange[0] == pytest.approx(0.496, abs=5e-4)
    assert c1.margin_nadal[0] == pytest.approx(0.704, abs=5e-4)
    assert c1.margin_yq_limit[0] == pytest.approx(0.304, abs=5e-4)
    assert c1.SumY_abs_kN[0] == pytest.approx(14.87, abs=5e-3)
    assert c1.YQ_flange_speed_kmh[0] == pytest.approx(ykq_engine.derive(r.study.case).vmax_kmh)
    assert c1.YQ_flange_wheel[0] == "axle 1 exterior"
    assert c1.Y1_kN[0] < 0  # guided by the exterior rail


@pytest.mark.parametrize("key, lo, hi, n", [
    ("track.radius_m", 100.0, 350.0, 11),  # across both Table 1 steps (150, 250 m)
    ("coupling[3].force_kN", 0.0, 400.0, 5),
    ("track.cant_deficiency_mm", 60.0, 130.0, 3),
])
def test_every_study_point_equals_the_sweep_there(key, lo, hi, n):
    case = ykq_engine.paper_case()
    result = run_study(Study(case, (Axis(key, lo, hi, n),)))
    for i, v in enumerate(np.linspace(lo, hi, n)):
        direct = _sweep_worst(case.set(key, float(v)))
        for number in direct:
            _assert_same(_study_at(result, number, i), direct[number])


def test_two_swept_inputs_in_either_order_give_the_one_input_studies():
    case = ykq_engine.paper_case()
    radius, force = Axis("track.radius_m", 120.0, 330.0, 4), Axis("coupling[4].force_kN", 0.0, 400.0, 3)
    rf = run_study(Study(case, (radius, force)))
    fr = run_study(Study(case, (force, radius)))
    assert rf.cases[3].YQ_flange.shape == (4, 3)
    np.testing.assert_array_equal(rf.cases[3].YQ_flange, fr.cases[3].YQ_flange.T)
    for j, f in enumerate(force.values):
        one = run_study(Study(case.set(force.key, float(f)), (radius,)))
        for a, b in zip(rf.cases, one.cases, strict=True):
            np.testing.assert_array_equal(a.YQ_flange[:, j], b.YQ_flange)
            np.testing.assert_array_equal(a.Y1_kN[:, j], b.Y1_kN)
    # a looped key (pitch) with the radius
    pr = run_study(Study(case, (Axis("wagon.pitch_m", 5.0, 9.0, 2), radius)))
    one = run_study(Study(case.set("wagon.pitch_m", 5.0), (radius,)))
    np.testing.assert_array_equal(pr.cases[0].SumY_abs_kN[0], one.cases[0].SumY_abs_kN)


def test_a_crossing_agrees_with_direct_sweeps_on_both_sides():
    """Paper case with a = 4 m, the front end's coupling moment: case (4)'s flanging-wheel Y/Q
    exceeds 0.8 above R ~ 313 m."""
    case = ykq_engine.paper_case().set("wagon.pitch_m", 4.0).set("method.coupling_model", "front_end")
    result = run_study(Study(case, (Axis("track.radius_m", 100.0, 350.0, 26),)))
    found = [c for c in result.crossings if c.number == 4 and c.limit_name == "Y/Q limit"]
    assert len(found) == 1
    x = found[0]
    assert not x.exceeds_below and 310.0 < x.value < 320.0
    assert x.text == "(4) maximum initial screw tightening: Y/Q flange exceeds 0.8 (Y/Q limit) above R = 313 m"
    below = assess(ykq_engine.sweep(case.set("track.radius_m", x.value - 1.0))).cases[3].checks[1]
    above = assess(ykq_engine.sweep(case.set("track.radius_m", x.value + 1.0))).cases[3].checks[1]
    assert below.value < 0.8 < above.value
    # a finer study puts the crossing within 0.1 m of the coarse one
    fine = run_study(Study(case, (Axis("track.radius_m", 300.0, 330.0, 301),)))
    (xf,) = [c for c in fine.crossings if c.number == 4 and c.limit_name == "Y/Q limit"]
    assert xf.value == pytest.approx(x.value, abs=0.1)


def test_a_crossing_below_a_value():
    case = ykq_engine.paper_case()
    result = run_study(Study(case, (Axis("wagon.wheel_load_t", 2.0, 6.0, 5),)))
    (x,) = [c for c in result.crossings if c.number == 1 and c.limit_name == "Y/Q limit"]
    assert x.exceeds_below and 2.0 < x.value < 3.0
    assert "exceeds 0.8 (Y/Q limit) below wagon.wheel_load_t = " in x.text and x.text.endswith(" t")
    # the reversed range gives the same crossing
    rev = run_study(Study(case, (Axis("wagon.wheel_load_t", 6.0, 2.0, 5),)))
    (y,) = [c for c in rev.crossings if c.number == 1 and c.limit_name == "Y/Q limit"]
    assert y.value == pytest.approx(x.value) and y.exceeds_below


@pytest.mark.parametrize("axis, key, words", [
    (Axis("track.radiuss_m", 100, 350, 5), "track.radiuss_m", "did you mean track.radius_m"),
    (Axis("track.radius_m", 50, 350, 5), "track.radius_m", "between 100 and 350 m"),
    (Axis("track.radius_m", 100, 400, 5), "track.radius_m", "track.overwidening_mm"),
    (Axis("coupling[9].force_kN", 0, 100, 5), "coupling[9].force_kN", "4 coupling cases"),
    (Axis("coupling[2].force_kN", 0, 2500, 5), "coupling[2].force_kN", "between 0 and 2000 kN"),
    (Axis("speed.include_vmax", 0, 1, 2), "speed.include_vmax", "not a numeric input"),
    (Axis("method.variant", 0, 1, 2), "method.variant", "not a numeric input"),
    (Axis("track.radius_m", 100, 350, 0), "track.radius_m", "COUNT"),
    (Axis("wagon.pitch_m", float("nan"), 5, 3), "wagon.pitch_m", "finite"),
])
def test_a_bad_key_or_range_is_refused_naming_it(axis, key, words):
    case = ykq_engine.paper_case()
    with pytest.raises(CaseError) as exc:
        run_study(Study(case, (axis,)))
    assert exc.value.problems[0][0] == key
    assert words in str(exc.value)
    assert study_problems(Study(case, (axis,)))


def test_a_cross_field_problem_at_a_range_end_names_the_value():
    case = ykq_engine.paper_case()
    problems = study_problems(Study(case, (Axis("speed.first_kmh", 0.0, 60.0, 4),)))
    assert problems and problems[0][0] == "speed.first_kmh" and "with speed.first_kmh = 60" in problems[0][2]


def test_parse_axis():
    assert parse_axis("track.radius_m=100:350:51") == Axis("track.radius_m", 100.0, 350.0, 51)
    for bad in ("track.radius_m=100:350", "track.radius_m", "track.radius_m=a:350:5", "track.radius_m=1:2:3.5"):
        with pytest.raises(CaseError) as exc:
            parse_axis(bad)
        assert exc.value.problems[0][0] == "track.radius_m"


def test_numeric_keys():
    keys = numeric_keys(ykq_engine.paper_case())
    assert "track.radius_m" in keys and "coupling[4].force_kN" in keys and "limits.yq_limit" in keys
    assert "speed.include_vmax" not in keys and "coupling.force_kN" not in keys
    assert not any(k.startswith("propel.") for k in keys)  # the S-curve's inputs, not the sweep's


def test_speed_rows_are_the_case_speed_grid_at_each_vmax():
    case = ykq_engine.paper_case()
    radii = np.array([100.0, 150.0, 212.0, 350.0])
    from ykq_engine.derived import curve
    vmax = curve(case, radii).vmax_kmh
    rows, real = _speed_rows(case, vmax)
    for k, v in enumerate(vmax):
        expected = ykq_engine.speeds_kmh(case, float(v))
        np.testing.assert_array_equal(rows[k][real[k]], expected)
        assert np.all(rows[k][~real[k]] == expected[-1])  # padding repeats the last speed


def test_progress_and_cancel():
    case = ykq_engine.paper_case()
    study = Study(case, (Axis("wagon.pitch_m", 4.0, 9.0, 6),))
    calls = []
    run_study(study, lambda done, total: calls.append((done, total)) or True)
    assert calls[-1] == (6, 6) and len(calls) == 6
    with pytest.raises(StudyCancelled):
        run_study(study, lambda done, total: done < 2)


def test_large_radius_studies_run_in_chunks_with_the_same_numbers():
    case = ykq_engine.paper_case()
    study = Study(case, (Axis("track.radius_m", 100.0, 350.0, 40),))
    whole = run_study(study)
    calls = []
    chunked = run_study(study, lambda d, t: calls.append(t) or True, chunk_points=600)
    # V_max(350 m) = 84.4 km/h: (84.4 - 2)/2 + 2 = 43 speeds x 4 cases = 172 points a radius,
    # so 600 points are 3 radii a chunk: 14 chunks for the 40 radii
    assert calls[0] == len(calls) == 14
    for a, b in zip(whole.cases, chunked.cases, strict=True):
        np.testing.assert_array_equal(a.YQ_flange, b.YQ_flange)


def test_a_point_gives_the_same_numbers_in_any_batch():
    """Each bisection stops on its own bracket (bisection.bisect), so a (case, radius, speed)
    point gives bit-identical numbers whichever other points are solved with it. With a = 6 m,
    a cant deficiency of 130 mm, the consistent variant and the worst wind there are free
    positions below V_max, and their brackets [p_c, p_s] take 32 halvings to 1e-10 m at
    R = 100 m (0.39 m wide) and 33 at 150 and 350 m (0.58 and 0.78 m): the widest bracket of
    the batch, as the count was taken before, changes the points at 100 m in the last digits."""
    case = (paper_masses(ykq_engine.paper_case()).set("track.wind_direction", "worst")
            .set("method.coupling_model", "front_end")
            .set("wagon.pitch_m", 6.0).set("track.cant_deficiency_mm", 130.0))
    # a radius-and-speed grid of one radius against the same radius among others
    speeds = np.linspace(0.0, 40.0, 21)
    three = ykq_engine.sweep_grid(case, [100.0, 150.0, 350.0], speeds)
    for k, radius in enumerate([100.0, 150.0]):
        one = ykq_engine.sweep_grid(case, [radius], speeds)
        assert np.count_nonzero(one.position == equilibrium.FREE) >= 3
        for name in ("Y1_kN", "YQ_flange", "position", "configuration", "state_admissible"):
            np.testing.assert_array_equal(getattr(one, name)[:, 0], getattr(three, name)[:, k], err_msg=name)
    # a radius study in chunks of 600 points (3 radii) against one solve of all 40 radii
    study = Study(case, (Axis("track.radius_m", 100.0, 350.0, 40),))
    whole, chunked = run_study(study), run_study(study, chunk_points=600)
    names = ("YQ_flange", "YQ_flange_speed_kmh", "SumY_abs_kN", "Y1_kN", "margin_nadal", "margin_yq_limit",
             "margin_prudhomme_kN")
    for a, b in zip(whole.cases, chunked.cases, strict=True):
        for name in names:
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    # the study's largest Y/Q of case (3) sits on free positions (at V_max) from R = 250 m on
    at_free = 0
    for i, radius in enumerate(study.axes[0].values):
        cr = ykq_engine.sweep(case.set("track.radius_m", float(radius))).by_number(3)
        k = int(np.flatnonzero(cr.speed_kmh == whole.by_number(3).YQ_flange_speed_kmh[i])[0])
        at_free += cr.position[k] == "free"
    assert at_free >= 10
    # a one-point study at 350 m gives the plain sweep and the 40-radius study's last radius
    single = run_study(Study(case.set("track.radius_m", 350.0), (Axis("track.radius_m", 350.0, 350.0, 1),)))
    direct = _sweep_worst(case.set("track.radius_m", 350.0))
    for a, b in zip(single.cases, whole.cases, strict=True):
        _assert_same(_study_at(single, a.number, 0), direct[a.number])
        for name in names:
            np.testing.assert_array_equal(getattr(a, name)[0], getattr(b, name)[-1], err_msg=name)


def test_radius_speed_map_is_sweep_grid():
    case = ykq_engine.paper_case()
    radii, speeds = np.linspace(100, 350, 7), np.linspace(0, 60, 9)
    m = radius_speed_map(case, radii, speeds)
    g = ykq_engine.sweep_grid(case, radii, speeds)
    np.testing.assert_array_equal(m.YQ_flange, g.YQ_flange)
    assert m.YQ_flange.shape == (4, 7, 9)
    with pytest.raises(CaseError) as exc:
        radius_speed_map(case, np.array([90.0, 200.0]), speeds)
    assert exc.value.problems[0][0] == "track.radius_m"


def test_study_steps_is_run_study_one_chunk_at_a_time():
    case = ykq_engine.paper_case()
    study = Study(case, (Axis("track.radius_m", 100.0, 350.0, 40),))
    steps = study_steps(study, chunk_points=600)
    seen = []
    while True:
        try:
            seen.append(next(steps))
        except StopIteration as stop:
            result = stop.value
            break
    assert seen == [(k, 14) for k in range(1, 15)]
    np.testing.assert_array_equal(result.cases[3].YQ_flange, run_study(study).cases[3].YQ_flange)
    # closing the generator part-way is a cancel: nothing is left running, no result
    steps = study_steps(study, chunk_points=600)
    assert next(steps) == (1, 14)
    steps.close()
    with pytest.raises(StopIteration):
        next(steps)


def test_radius_speed_map_in_steps_is_the_map_in_one_call():
    case = ykq_engine.paper_case()
    radii, speeds = np.linspace(100, 350, 45), np.linspace(0, 60, 9)
    steps = radius_speed_map_steps(case, radii, speeds, chunk_radii=20)
    assert [next(steps), next(steps), next(steps)] == [(1, 3), (2, 3), (3, 3)]
    with pytest.raises(StopIteration) as stop:
        next(steps)
    joined, whole = stop.value.value, ykq_engine.sweep_grid(case, radii, speeds)
    for name in ("radius_m", "vmax_kmh", "admissible", "YQ_flange", "Y1_kN", "configuration", "F_buffer_kN"):
        np.testing.assert_array_equal(getattr(joined, name), getattr(whole, name), err_msg=name)
    assert joined.labels == whole.labels and joined.YQ_flange.shape == (4, 45, 9)


def test_heat_map_axes_follow_a_radius_study_else_table1():
    case = ykq_engine.paper_case()
    r, v = heat_map_axes(Study(case, (Axis("track.radius_m", 120.0, 300.0, 10),)))
    assert (r[0], r[-1], r.size, v[0], v.size) == (120.0, 300.0, 200, 0.0, 200)
    # the largest V_max over the radii is that of the widest curve, eq. (V_max)
    assert v[-1] == pytest.approx(float(ykq_engine.derive(case.set("track.radius_m", 300.0)).vmax_kmh))
    r, _ = heat_map_axes(Study(case, (Axis("wagon.pitch_m", 4.0, 8.0, 5),)))
    assert (r[0], r[-1]) == (100.0, 350.0)


def test_the_case_keeps_its_study_settings_in_the_file(tmp_path):
    case = ykq_engine.paper_case()
    assert case.study == ykq_engine.StudySettings("track.radius_m", 100.0, 350.0, 51)
    edited = case.set("study.key", "coupling[4].force_kN").set("study.start", 0.0).set("study.stop", 400.0) \
        .set("study.count", 9)
    path = ykq_engine.save_case(edited, tmp_path / "s.toml")
    assert '[study]\nkey = "coupling[4].force_kN"\nstart = 0.0\nstop = 400.0\ncount = 9\n' in path.read_text()
    back = ykq_engine.load_case(path)
    assert back.study == edited.study and back == edited
    study = settings_study(back)
    assert study.axes == (Axis("coupling[4].force_kN", 0.0, 400.0, 9),)
    # the settings do not change the sweep
    np.testing.assert_array_equal(ykq_engine.sweep(edited).cases[3].Y1_kN, ykq_engine.sweep(case).cases[3].Y1_kN)


@pytest.mark.parametrize("section, key, words", [
    ('key = "track.radius"', "study.key", "did you mean track.radius_m?"),
    ('key = "method.variant"', "study.key", "is not a numeric input"),
    ('key = "coupling[5].force_kN"', "study.key", "the case has 4 coupling cases"),
    ("key = 3", "study.key", "must be a text"),
    ("count = 0", "study.count", "from 1 to 100000"),
    ("count = 5.0", "study.count", "must be a whole number"),
    ('start = "a"', "study.start", "must be a number"),
    ("stop = nan", "study.stop", "must be a finite number"),
    ("steps = 4", "study.steps", "unknown key"),
])
def test_bad_study_settings_in_a_file_name_the_key(section, key, words):
    text = ykq_engine.dumps_case(ykq_engine.paper_case()) + f"\n[study]\n{section}\n"
    text = text.replace('[study]\nkey = "track.radius_m"\nstart = 100.0\nstop = 350.0\ncount = 51\n', "", 1)
    with pytest.raises(CaseError) as exc:
        ykq_engine.loads_case(text)
    assert [p[0] for p in exc.value.problems] == [key]
    assert words in str(exc.value)


def test_a_range_outside_the_key_is_kept_in_the_file_and_refused_when_run():
    # S given: R up to 3000 m; S back from Table 1: the file still loads, the study says why
    case = ykq_engine.paper_case().set("study.stop", 600.0)
    back = ykq_engine.loads_case(ykq_engine.dumps_case(case))
    assert back.study.stop == 600.0
    with pytest.raises(CaseError) as exc:
        run_study(settings_study(back))
    assert "track.radius_m = 600: stop: must be between 100 and 350 m" in str(exc.value)


def test_removing_a_coupling_case_renumbers_or_resets_the_study_key():
    case = ykq_engine.paper_case().set("study.key", "coupling[4].force_kN").set("study.stop", 400.0)
    assert case.remove_coupling(1).study.key == "coupling[3].force_kN"
    assert case.remove_coupling(1).study.stop == 400.0
    assert case.remove_coupling(3).study == ykq_engine.StudySettings()
    assert case.set("study.count", 7).remove_coupling(3).study == ykq_engine.StudySettings(count=7)
    assert case.remove_coupling(3).couplings == case.couplings[:3]


def test_default_range_is_the_value_plus_minus_half_inside_the_key_range():
    case = ykq_engine.paper_case()
    assert default_range(case, "track.radius_m") == (100.0, 350.0)
    assert default_range(case, "wagon.pitch_m") == (4.5, 13.5)  # a = 9 m +- 50 %
    assert default_range(case, "coupling[1].force_kN") == (0.0, 2000.0)  # F = 0: the key's range
    lo, hi = default_range(case, "contact.friction_c1")
    assert (lo, hi) == pytest.approx((-0.036375, -0.012125))


def test_a_coupling_study_runs_in_slices_of_its_values():
    # one radius (150 m: 22 speeds) x 4 cases: 88 points a coupling value; 600 points a chunk are
    # 6 values, so 1000 values are 167 chunks, with the numbers of one whole solve
    case = ykq_engine.paper_case()
    study = Study(case, (Axis("coupling[4].force_kN", 0.0, 400.0, 1000),))
    steps = []
    sliced = run_study(study, lambda d, t: steps.append(t) or True, chunk_points=600)
    assert steps[0] == len(steps) == 167
    whole = run_study(study)
    for a, b in zip(sliced.cases, whole.cases, strict=True):
        np.testing.assert_array_equal(a.YQ_flange, b.YQ_flange)
        np.testing.assert_array_equal(a.SumY_abs_kN, b.SumY_abs_kN)
    # with the radius as well: the coupling values in slices for every radius, same numbers
    two = Study(case, (Axis("coupling[4].force_kN", 0.0, 400.0, 30), Axis("track.radius_m", 150.0, 250.0, 3)))
    steps = []
    a = run_study(two, lambda d, t: steps.append(t) or True, chunk_points=1000)
    assert steps[0] > 3
    np.testing.assert_array_equal(a.cases[3].YQ_flange, run_study(two).cases[3].YQ_flange)
    assert a.cases[3].YQ_flange.shape == (30, 3)


def test_limit_lines_say_when_the_whole_range_exceeds_a_limit():
    case = ykq_engine.paper_case().set("wagon.pitch_m", 4.0).set("method.coupling_model", "front_end")
    result = run_study(Study(case, (Axis("track.radius_m", 320.0, 350.0, 4),)))
    yq = result.cases[3].YQ_flange
    assert np.all(yq > 0.8) and not [c for c in result.crossings if c.limit_name == "Y/Q limit"]
    lines = limit_lines(result)
    assert (f"(4) maximum initial screw tightening: Y/Q flange exceeds 0.8 (Y/Q limit) over the whole range "
            f"R = 320 \u2026 350 m (by up to {float(np.max(yq)) - 0.8:.3g})") in lines
    assert not any(line.startswith("no limit") for line in lines)
    one = run_study(Study(case, (Axis("track.radius_m", 340.0, 340.0, 1),)))
    assert any(line.endswith(" (Y/Q limit) at R = 340 m (by up to "
                             f"{float(one.cases[3].YQ_flange[0]) - 0.8:.3g})") for line in limit_lines(one))
    front = ykq_engine.paper_case().set("method.coupling_model", "front_end")
    paper = run_study(Study(front, (Axis("track.radius_m", 100.0, 350.0, 6),)))
    assert limit_lines(paper) == ["no limit is exceeded over R = 100 \u2026 350 m"]
    # the worst of the coupling ends: with the rear end angled case (4) is above 0.8 everywhere
    worst = run_study(Study(ykq_engine.paper_case(), (Axis("track.radius_m", 100.0, 350.0, 6),)))
    assert any(line.startswith("(4) maximum initial screw tightening: Y/Q flange exceeds 0.8 (Y/Q limit) over the "
                               "whole range") for line in limit_lines(worst))
    # a crossing: its text, and no whole-range line for that case and limit
    crossing = run_study(Study(case, (Axis("track.radius_m", 100.0, 350.0, 26),)))
    lines = limit_lines(crossing)
    assert "(4) maximum initial screw tightening: Y/Q flange exceeds 0.8 (Y/Q limit) above R = 313 m" in lines
    assert not any("(Y/Q limit) over the whole range" in line and line.startswith("(4)") for line in lines)
    cr = next(c for c in crossing.crossings if c.number == 4 and c.limit_name == "Y/Q limit")
    assert cr.phrase == "exceeds 0.8 above R = 313 m"


def test_a_study_without_an_enabled_coupling_case_is_refused():
    case = ykq_engine.paper_case()
    for i in range(4):
        case = case.set(f"coupling[{i + 1}].enabled", False)
    with pytest.raises(CaseError) as exc:
        run_study(Study(case, (Axis("track.radius_m", 100.0, 350.0, 6),)))
    assert str(exc.value).endswith("no coupling case is enabled: a study needs one")


_EXAMPLES = Path(__file__).parents[1] / "examples"


@pytest.mark.parametrize("make", [
    ykq_engine.paper_case, ykq_engine.Case, lambda: ykq_engine.load_case(_EXAMPLES / "car7216_uic60_r150.toml"),
    lambda: ykq_engine.paper_case().set("method.coupling_model", "both_ends").set("coupling[4].train_force_kN", 80.0),
    lambda: ykq_engine.Case().set("method.coupling_model", "both_ends"),
    lambda: ykq_engine.Case().set("coupling[3].tightening", "entered").set("coupling[3].tightening_mm", 20.0),
], ids=["paper", "new", "pair", "paper-both-ends", "new-both-ends", "tightening-entered"])
def test_every_input_called_inert_changes_nothing(make):
    case = make()
    inert = [k for k in numeric_keys(case) if inert_reason(case, k)]
    assert len(inert) >= 9
    checked = 0
    for key in inert:
        lo, hi = default_range(case, key)
        try:
            a, b = ykq_engine.sweep(case.set(key, lo)), ykq_engine.sweep(case.set(key, hi))
        except CaseError:
            continue  # an end the case refuses (a buffer stroke shorter than its characteristic)
        checked += 1
        for x, y in zip(a.cases, b.cases, strict=True):
            for name in ("Y1_kN", "YQ_flange", "SumY1_abs_kN", "SumY2_abs_kN"):
                np.testing.assert_array_equal(getattr(x, name), getattr(y, name), err_msg=f"{key}: {name}")
    assert checked >= len(inert) - 1
    # and inputs that do act are not called inert
    acting = ["track.radius_m", "wagon.pitch_m", "contact.friction_c0"]
    if case.method.coupling_model != "both_ends":
        acting.append("coupling[4].force_kN")
    for key in acting:
        assert inert_reason(case, key) is None


def test_inert_reasons_name_the_rule():
    case = ykq_engine.paper_case()
    assert inert_reason(case, "coupling[1].force_kN") == \
        "coupling case (1) has BG = 0: M_TLC = BG F_TLC = 0 whatever F_TLC (eq. 19)"
    assert "only F_TLC and BG enter" in inert_reason(case, "coupling[4].compression_mm")
    assert inert_reason(case, "coupling_geometry.buffer_spacing_mm").startswith("no enabled coupling case")
    assert inert_reason(case.set("coupling[2].enabled", False), "coupling[2].bg_m") == \
        "coupling case (2) is not enabled"
    assert inert_reason(ykq_engine.Case(), "coupling_geometry.buffer_spacing_mm") is None  # forces from geometry


def test_the_heat_map_blanks_a_case_only_where_it_is_not_assessable_itself():
    """Paper variant, a = 4 m, front end, case (2) at F = 150 kN, BG 0.634 m: no admissible
    state at R = 139.8-140 m, 20 km/h (docs/method.md, "Contact states"); case (4) has one."""
    case = ykq_engine.paper_case().set("wagon.pitch_m", 4.0).set("method.coupling_model", "front_end") \
        .set("coupling[2].force_kN", 150.0).set("coupling[2].bg_m", 0.634)
    radii, speeds = np.linspace(139.8, 140.2, 5), np.linspace(0, 40, 3)
    g = radius_speed_map(case, radii, speeds)
    own = case_admissible(g, 3)
    within = speeds[None, :] <= g.vmax_kmh[:, None] + 1e-9
    np.testing.assert_array_equal(own, g.state_admissible[3] & within)
    # the all-cases mask blanks points where only another case has no admissible state
    assert np.sum(own & ~g.admissible) == 3 and not np.any(g.admissible & ~own)
    assert not np.any(g.state_admissible[1][:3, 1])


def test_a_study_section_with_a_key_and_no_ends_takes_the_key_default_range():
    text = ykq_engine.dumps_case(ykq_engine.paper_case())
    text = text.replace('[study]\nkey = "track.radius_m"\nstart = 100.0\nstop = 350.0\ncount = 51\n',
                        '[study]\nkey = "wagon.pitch_m"\n')
    assert ykq_engine.loads_case(text).study == ykq_engine.StudySettings("wagon.pitch_m", 4.5, 13.5, 51)
    one_end = text.replace('key = "wagon.pitch_m"\n', 'key = "wagon.pitch_m"\nstop = 10.0\n')
    assert ykq_engine.loads_case(one_end).study == ykq_engine.StudySettings("wagon.pitch_m", 4.5, 10.0, 51)


def test_a_file_with_a_bad_field_and_a_bad_study_key_names_both():
    text = ykq_engine.dumps_case(ykq_engine.paper_case()).replace("pitch_m = 9.0", 'pitch_m = "x"')
    text = text.replace('key = "track.radius_m"', 'key = "track.radius"')
    with pytest.raises(CaseError) as exc:
        ykq_engine.loads_case(text)
    assert [p[0] for p in exc.value.problems] == ["wagon.pitch_m", "study.key"]


def test_a_coupling_force_study_of_a_geometry_case_uses_the_forces_it_sweeps():
    # Case(): the B36 cases take F from the geometry; a swept F_TLC is the one used, as Case.set
    case = ykq_engine.Case()
    values = (100.0, 200.0, 300.0)
    result = run_study(Study(case, (Axis("coupling[4].force_kN", 100.0, 300.0, 3),)))
    for i, v in enumerate(values):
        sweep = ykq_engine.sweep(case.set("coupling[4].force_kN", v)).cases[3]
        assert result.cases[3].YQ_flange[i] == float(np.max(np.where(sweep.admissible, sweep.YQ_flange, -np.inf)))
    assert np.ptp(result.cases[3].YQ_flange) > 0.1
    # the two orders of a 2-D coupling study are the same numbers
    a = run_study(Study(case, (Axis("coupling[4].force_kN", 100.0, 300.0, 3), Axis("coupling[4].bg_m", 0.3, 0.9, 2))))
    b = run_study(Study(case, (Axis("coupling[4].bg_m", 0.3, 0.9, 2), Axis("coupling[4].force_kN", 100.0, 300.0, 3))))
    np.testing.assert_array_equal(a.cases[3].YQ_flange, b.cases[3].YQ_flange.T)


def test_a_flange_angle_study_on_a_profile_pair_takes_every_angle_given():
    case = ykq_engine.load_case(_EXAMPLES / "car7216_uic60_r150.toml")
    result = run_study(Study(case, (Axis("limits.flange_angle_deg", 60.0, 80.0, 5),)))
    # Nadal's limit (tan g - mu) / (1 + mu tan g), mu = 0.36, at 60, 65, 70, 75, 80 degrees: rising, 1.20 at 70
    t = np.tan(np.radians(np.linspace(60.0, 80.0, 5)))
    np.testing.assert_allclose(result.nadal, (t - 0.36) / (1 + 0.36 * t), rtol=1e-12)
    assert result.nadal[2] == pytest.approx(1.20, abs=0.005)


def test_limit_lines_for_points_without_a_value_and_limits_that_vary():
    # paper variant, a = 4 m, front end, F = 150 kN at BG 0.634 m: no admissible state at
    # R = 139.8-140 m, 20 km/h (the one speed studied)
    case = ykq_engine.paper_case().set("wagon.pitch_m", 4.0).set("method.coupling_model", "front_end") \
        .set("coupling[4].force_kN", 150.0).set("coupling[4].bg_m", 0.634) \
        .set("speed.first_kmh", 20.0).set("speed.step_kmh", 50.0).set("speed.include_vmax", False)
    result = run_study(Study(case, (Axis("track.radius_m", 139.8, 140.0, 3),)))
    assert np.all(np.isnan(result.cases[3].YQ_flange))
    lines = limit_lines(result)
    assert ("(4) maximum initial screw tightening: not assessable at every point (3) (no speed with an "
            "admissible contact state)") in lines
    assert lines[-1] == "no limit is exceeded at the assessable points over R = 139.8 \u2026 140 m"
    # Prud'homme's limit follows the wheel load: given as its range
    varying = run_study(Study(ykq_engine.paper_case(), (Axis("wagon.wheel_load_t", 1.0, 1.6, 4),)))
    assert any("|sum Y| exceeds its limit (14.17 kN \u2026 17.57 kN) (Prud'homme) over the whole range" in line
               for line in limit_lines(varying))
    # a range with equal ends is one radius
    same = run_study(Study(ykq_engine.paper_case().set("method.coupling_model", "front_end"),
                           (Axis("track.radius_m", 340.0, 340.0, 3),)))
    assert limit_lines(same)[-1] == "no limit is exceeded at R = 340 m"
    r, _ = heat_map_axes(same.study)
    assert (r[0], r[-1]) == (100.0, 350.0)


def test_the_radius_speed_map_in_chunks_is_sweep_grid_in_one_call():
    # 60 radii x 2000 speeds x 4 cases: chunks of 12 radii (CHUNK_POINTS / 8000), free positions
    case = (paper_masses(ykq_engine.paper_case()).set("track.wind_direction", "worst")
            .set("method.coupling_model", "front_end")
            .set("wagon.pitch_m", 6.0).set("track.cant_deficiency_mm", 130.0))
    radii, speeds = np.linspace(100.0, 350.0, 60), np.linspace(0.0, 60.0, 2000)
    m, g = radius_speed_map(case, radii, speeds), ykq_engine.sweep_grid(case, radii, speeds)
    assert np.sum(g.position == equilibrium.FREE) > 100
    for name in ("Y1_kN", "YQ_flange", "position", "configuration", "state_admissible", "admissible"):
        np.testing.assert_array_equal(getattr(m, name), getattr(g, name), err_msg=name)
