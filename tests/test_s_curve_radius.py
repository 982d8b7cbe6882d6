"""The smallest radius of the S-curve that holds a given compressive force
(``propelling.smallest_radius.radius_for_force``, ``ykq-engine propel CASE --radius-for Z``), on the paper's wagon."""

import csv
import io
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import ykq_engine
from ykq_engine import cli
from ykq_engine.propelling import s_curve, smallest_radius as s_curve_radius

EXAMPLE = Path(__file__).parents[1] / "examples" / "paper_ks_r150.toml"


@pytest.fixture(scope="module")
def case():
    return ykq_engine.load_case(EXAMPLE)


@pytest.fixture(scope="module")
def scan_100(case):
    # the paper wagon holds 100 kN at R = 150 m (Z_max 116.85 kN with no straight, 118.63 kN with 6 m)
    return s_curve_radius.radius_for_force(case, 100.0)


def z_max_kN(case, radius_m):
    """The smaller Z_max of the two layouts with both curves of ``radius_m`` (propelling.s_curve.propel)."""
    c = replace(case, propel=replace(case.propel, radius_1_m=radius_m, radius_2_m=radius_m))
    return min(r.z_max_kN for r in s_curve.propel(c).results.values())


def test_radii_as_arrays_give_each_radius_its_own_layout(case):
    # radius x station flattened into the positions of one evaluation: the same numbers as one
    # layout per radius
    s = s_curve.stations_m(case, s_curve.Layout(150.0, 150.0, 0.0), 21)
    radii = np.array([120.0, 300.0])
    rr, ss = np.repeat(radii, s.size), np.tile(s, radii.size)
    flat = s_curve.evaluate(case, s_curve.Layout(rr, rr, 0.0), ss, [0.0, 100.0])
    for k, r in enumerate(radii):
        one = s_curve.evaluate(case, s_curve.Layout(r, r, 0.0), s, [0.0, 100.0])
        part = slice(k * s.size, (k + 1) * s.size)
        np.testing.assert_allclose(flat.yq_flange[part], one.yq_flange, rtol=0, atol=1e-12)
        np.testing.assert_allclose(flat.sum_y_max_kN[part], one.sum_y_max_kN, rtol=0, atol=1e-12)
        np.testing.assert_array_equal(flat.governing[part], one.governing)


def test_a_force_that_holds_at_150_m_gives_a_smaller_radius(scan_100):
    assert scan_100.found
    assert scan_100.smallest_m <= 150.0
    assert scan_100.smallest_m == pytest.approx(139.03, abs=0.02)   # by the Y/Q limit 0.8
    assert 0.0 < scan_100.tolerance_m <= s_curve_radius.RADIUS_TOLERANCE_M
    assert scan_100.below_limit == "Y/Q"
    # one interval, from the smallest radius to the range's end (propel.radius_1_m: 100 ... 350 m)
    assert scan_100.intervals == ((scan_100.smallest_m, 350.0),)
    assert scan_100.radius_m[0] == 100.0 and scan_100.radius_m[-1] == 350.0
    assert not scan_100.holds[scan_100.radius_m < 139.0].any() and scan_100.holds[scan_100.radius_m >= 140.0].all()


def test_the_smallest_radius_holds_and_one_just_below_does_not(case, scan_100):
    # checked by the other search: Z_max (k-section over the force, to 1e-6 relative) at R and just below
    r, tol = scan_100.smallest_m, scan_100.tolerance_m
    assert z_max_kN(case, r) >= 100.0 - 1e-3
    assert z_max_kN(case, r - tol) < 100.0
    assert z_max_kN(case, r - 0.5) < 99.5   # about 1.8 kN per m of radius here


def test_no_radius_holds_150_kN_and_the_answer_says_so(case):
    scan = s_curve_radius.radius_for_force(case, 150.0)
    assert not scan.found and np.isnan(scan.smallest_m) and scan.intervals == ()
    assert s_curve_radius.radius_exit_code(scan) == 1
    # not monotone in R: tight radii fail by Y/Q, wide ones by |sum Y| (the cant of eq. (1) grows with R)
    assert scan.limit[0] == "Y/Q" and scan.limit[-1] == "sum Y"
    text = s_curve_radius.radius_text(scan)
    assert "no radius from 100 to 350 m holds Z = 150 kN" in text
    assert "100 ... 200 m Y/Q; 202 ... 350 m sum Y" in text


def test_cli_radius_for_prints_the_answer_and_exits_as_propel(capsys, tmp_path):
    path = tmp_path / "radii.csv"
    code = cli.main(["propel", str(EXAMPLE), "--radius-for", "100", "--csv", str(path)])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert "smallest radius that holds: R = 139.03 m" in out
    assert "below it Y/Q is exceeded: empty wagon, straight 0 m" in out
    rows = list(csv.DictReader(io.StringIO(path.read_text())))
    assert len(rows) == 126 and rows[0]["radius_m"] == "100.0" and rows[0]["holds"] == "false"
    assert rows[0]["limit"] == "Y/Q" and rows[-1]["holds"] == "true"
    code = cli.main(["propel", str(EXAMPLE), "--radius-for", "-5"])
    out, err = capsys.readouterr()
    assert code == 2 and "--radius-for = -5: must be between 0 and 2000 kN" in err


def test_pass_fail_is_not_monotone_in_the_radius(case):
    # 115 kN holds in a band: tight radii fail by Y/Q, wide ones by |sum Y| (cant 150 mm at 350 m)
    scan = s_curve_radius.radius_for_force(case, 115.0)
    assert len(scan.intervals) == 1
    low, high = scan.intervals[0]
    assert low == scan.smallest_m == pytest.approx(146.48, abs=0.02) and high == 312.0
    assert scan.below_limit == "Y/Q"
    assert scan.limit[scan.radius_m == 314.0][0] == "sum Y" and scan.limit[-1] == "sum Y"
    assert z_max_kN(case, 320.0) < 115.0 < z_max_kN(case, 200.0)
