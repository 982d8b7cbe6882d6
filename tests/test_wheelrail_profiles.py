"""The bundled standard profiles (src/ykq_engine/data/profiles): S1002 (EN 13715 / UIC 510-2
sections) and 60E1 (EN 13674-1 arcs), checked for internal consistency and against the
Manchester Contact Benchmark files of the CONTACT package (tests/data/profiles, Apache 2.0)."""

import math
from importlib import resources

import numpy as np
import pytest

from ykq_engine.profiles import contact_geometry as wr, definition as pdef, files as pf

try:
    import tomllib
except ModuleNotFoundError:  # pragma: no cover
    import tomli as tomllib

D = pf.Path(__file__).parent / "data" / "profiles"


def _definition(name):
    text = resources.files("ykq_engine").joinpath(f"data/profiles/{name}.toml").read_text("utf-8")
    return tomllib.loads(text)


def _evaluate(defn, s):
    """F(s) of a definition, exactly (no sampling)."""
    f = np.full(np.shape(s), np.nan)
    for seg in defn["segment"]:
        m = (s >= seg["from"]) & (s <= seg["to"])
        f[m] = pdef._segment_values(seg, s[m])
    return f


def _joints(defn):
    """Value and slope jumps at the ends shared by consecutive segments."""
    out = []
    segs = defn["segment"]
    for a, b in zip(segs, segs[1:], strict=False):
        s0 = a["to"]
        h = 1e-6
        fa = pdef._segment_values(a, np.array([s0 - h, s0]))
        fb = pdef._segment_values(b, np.array([s0, s0 + h]))
        out.append((a["name"], b["name"], abs(fa[1] - fb[0]),  # step, kink (slope angle, rad)
                    abs(math.atan((fa[1] - fa[0]) / h) - math.atan((fb[1] - fb[0]) / h))))
    return out


def test_s1002_sections_join_smoothly():
    """A mistyped coefficient would show as a step or a kink where two sections meet."""
    for a, b, dz, dslope in _joints(_definition("S1002")):
        assert dz < 2e-4, (a, b, dz)
        assert dslope < 1e-4, (a, b, dslope)


def test_s1002_landmarks():
    d = _definition("S1002")
    # flange tip (section G, arc R 12 centred 55 mm inside the measuring circle): 28 mm deep
    assert _evaluate(d, np.array([-55.0]))[0] == pytest.approx(28.0, abs=1e-12)
    # flange flank (section E) is the 70 degree line; the flange back point 70 mm inside
    flank = next(s for s in d["segment"] if s["name"] == "E")
    assert math.degrees(math.atan(-flank["coefficients"][1])) == pytest.approx(70.0, abs=1e-4)
    assert _evaluate(d, np.array([0.0, -70.0])) == pytest.approx([0.0, 9.519259302], abs=1e-9)


def test_s1002_matches_the_manchester_benchmark_file():
    """MBench_S1002_v3.prw (CONTACT) lists S1002 points to 7 or 8 digits: the bundled definition
    reproduces every one of them to 2e-6 mm."""
    w = pf.read_profile(D / "MBench_S1002_v3.prw")
    s = w.y - 70.0  # back to the definition's coordinates (from the measuring circle)
    f = _evaluate(_definition("S1002"), s)
    assert np.all(np.isfinite(f))
    assert np.max(np.abs(-f - w.z)) < 2e-6


def test_bundled_s1002_points():
    w = pf.bundled_profile("S1002")
    assert w.y.min() == 0.0 and w.y.max() == 130.0
    assert w.z.min() == pytest.approx(-28.0, abs=1e-4)
    assert np.all(np.diff(w.y) > 0)


def test_60e1_arcs_are_tangent():
    for a, b, dz, dslope in _joints(_definition("60E1")):
        assert dz < 1e-8, (a, b, dz)
        assert dslope < 1e-5, (a, b, dslope)  # the one-sided differences' own error is 1e-6


def test_60e1_head_width_is_72_mm():
    """EN 13674-1 gives the head width 72 mm: where R 13 meets the 1:20 side, 14.3 mm below the
    top, our construction from the chord widths 20.456 and 52.053 mm gives 72.000 mm."""
    d = _definition("60E1")
    side = next(s for s in d["segment"] if s["name"] == "side 1:20")
    (s1, f1), (s2, f2) = side["points"]
    assert 2.0 * s1 == pytest.approx(72.0, abs=1e-3)
    assert f1 == pytest.approx(-14.3, abs=1e-3)
    assert (s2 - s1) / (f1 - f2) == pytest.approx(1.0 / 20.0, rel=1e-8)
    r = pf.bundled_profile("60E1")
    assert np.allclose(r.z, r.z[::-1]) and np.allclose(r.y, -r.y[::-1])  # symmetric head


def test_60e1_inclined_1_40_matches_the_benchmark_rail():
    """The MBench UIC60 rail is inclined 1:40 in the file; the bundled 60E1 inclined 1:40 by
    ``profiles.contact_geometry.prepare`` and both re-referenced to the gauge point and the top: largest normal
    distance of the benchmark's points from our head over the top 15 mm."""
    setup_file = wr.ContactSetup(rail_inclination="inclined")
    w = pf.bundled_profile("S1002")
    ours = wr.prepare(w, pf.bundled_profile("60E1"), wr.ContactSetup(rail_inclination="1:40"))
    theirs = wr.prepare(w, pf.read_profile(D / "MBench_UIC60_v3.prr"), setup_file)
    a = np.stack([ours.rail_outline_y_mm[:-1], ours.rail_outline_z_mm[:-1]], axis=1)
    ab = np.stack([np.diff(ours.rail_outline_y_mm), np.diff(ours.rail_outline_z_mm)], axis=1)
    sel = theirs.rail_outline_z_mm > -15.0
    q = np.stack([theirs.rail_outline_y_mm[sel], theirs.rail_outline_z_mm[sel]], axis=1)
    t = np.clip(np.einsum("qsk,sk->qs", q[:, None, :] - a[None], ab) / np.einsum("sk,sk->s", ab, ab), 0, 1)
    dist = np.linalg.norm(a[None] + t[..., None] * ab[None] - q[:, None, :], axis=2).min(axis=1)
    assert dist.max() < 0.05
    # the gauge point, 14 mm below the top: CONTACT's script for the benchmark finds it at
    # y = -43.031 mm in the file's coordinates (doc/ of CONTACT, "Determine contact points ...")
    gauge_in_file = pf.read_profile(D / "MBench_UIC60_v3.prr").y[0] - theirs.rail_outline_y_mm[0]
    assert gauge_in_file == pytest.approx(-43.031, abs=1e-3)
