"""Profile files that are wrong, damaged or hostile (ykq_engine.profiles.files, and the bounds of
profiles.contact_geometry.prepare): refused at once, by name, with the file, the line and what is wrong, in
bounded time and memory; the real files still read.

The damaged files are made from those of tests/data/profiles (CONTACT package,
github.com/eve70a/CONTACT, Apache License 2.0; attribution in tests/data/profiles/README.md)."""

import math
import os
import re
import socket
import threading
import time
import tracemalloc

import numpy as np
import pytest

from ykq_engine.profiles import checks as pc, contact_geometry as wr, files as pf
from ykq_engine.profiles.files import ProfilePoints

D = pf.Path(__file__).parent / "data" / "profiles"
PRW = (D / "MBench_S1002_v3.prw").read_text()
PRR = (D / "MBench_UIC60_v3.prr").read_text()


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def _refusal(path, *args, **kw) -> str:
    with pytest.raises(pc.ProfileFileError) as err:
        pf.read_profile(path, *args, **kw)
    return str(err.value)


def _within(seconds, fn):
    """fn() in a thread that must end within ``seconds`` (a reader blocked on a FIFO or a device
    would not); returns what it returned or raised."""
    out = {}

    def run():
        try:
            out["value"] = fn()
        except BaseException as exc:  # noqa: BLE001 - handed to the test
            out["error"] = exc

    t = threading.Thread(target=run, daemon=True)
    t.start()
    t.join(seconds)
    assert not t.is_alive(), f"still reading after {seconds} s"
    return out.get("error", out.get("value"))


def _peak_bytes(fn):
    tracemalloc.start()
    try:
        fn()
    except pc.ProfileFileError:
        pass
    finally:
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
    return peak


# --------------------------------------------------------------------------- only regular files

def test_a_folder_is_refused_by_name(tmp_path):
    (tmp_path / "profiles.whl").mkdir()
    assert _refusal(tmp_path / "profiles.whl") == f"{tmp_path / 'profiles.whl'}: is a folder, not a profile file"


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
def test_a_fifo_is_refused_at_once(tmp_path):
    fifo = tmp_path / "wheel.whl"
    os.mkfifo(fifo)
    err = _within(5.0, lambda: pf.read_profile(fifo))
    assert isinstance(err, pc.ProfileFileError)
    assert str(err) == f"{fifo}: is a FIFO (named pipe), not a profile file"


@pytest.mark.skipif(not os.path.exists("/dev/zero"), reason="no /dev/zero here")
def test_a_device_is_refused_at_once(tmp_path):
    link = tmp_path / "zero.whl"
    link.symlink_to("/dev/zero")  # endless, and its st_size is 0
    err = _within(5.0, lambda: pf.read_profile(link))
    assert isinstance(err, pc.ProfileFileError) and str(err).endswith("is a character device, not a profile file")


@pytest.mark.skipif(not hasattr(socket, "AF_UNIX"), reason="no Unix sockets here")
def test_a_socket_is_refused_by_name(tmp_path):
    path = tmp_path / "s.prr"
    with socket.socket(socket.AF_UNIX) as s:
        s.bind(str(path))
        assert _refusal(path).endswith("is a socket, not a profile file")


# --------------------------------------------------------------------------- size

def test_a_1_gb_sparse_file_is_refused_before_it_is_read(tmp_path):
    big = tmp_path / "sparse.whl"
    with open(big, "wb") as f:
        f.truncate(1 << 30)
    t = time.perf_counter()
    assert _refusal(big) == f"{big}: is 1073.7 MB; a profile file may be at most 20 MB"
    assert time.perf_counter() - t < 1.0  # it was 6 s, 2 GB of memory, then "no profile points"
    assert _peak_bytes(lambda: pf.read_profile(big)) < 1_000_000


def test_a_million_points_are_refused_at_once(tmp_path):
    """4 MB of points: under the size limit, over the points' (it took 2.7 s to read, 15 s with
    the contact computation)."""
    p = tmp_path / "million.whl"
    p.write_text("Filename=m\n\n" + "1 2\n" * 1_000_000)
    t = time.perf_counter()
    assert _refusal(p) == f"{p}: has 1000003 lines; a profile file may have at most 250000 (200000 points)"
    assert time.perf_counter() - t < 1.0


def test_more_points_than_a_profile_has_are_refused(tmp_path):
    p = tmp_path / "many.csv"
    p.write_text("".join(f"{k * 1e-4:.4f},0\n" for k in range(pc.MAX_POINTS + 1)))
    assert _refusal(p, "rail") == f"{p}: line 200001: more than 200000 points; a profile may have at most 200000"


def test_some_hundred_thousand_points_are_read_and_used(tmp_path):
    """The bundled S1002 and 60E1 resampled to 200 000 points each (the limit): read as MiniProf
    and CSV files, checked and prepared in a few seconds, with the same conicity within 1e-3."""
    def dense(prof, n):
        s = np.r_[0.0, np.cumsum(np.hypot(np.diff(prof.y), np.diff(prof.z)))]
        t = np.linspace(0.0, s[-1], n)
        return np.interp(t, s, prof.y), np.interp(t, s, prof.z)
    wy, wz = dense(pf.bundled_profile("S1002"), pc.MAX_POINTS)
    ry, rz = dense(pf.bundled_profile("60E1"), pc.MAX_POINTS)
    w = _write(tmp_path, "w.whl", "Filename=w\n\n" + "".join(f"{a:.5f} {b:.5f}\n" for a, b in zip(wy, wz, strict=True)))
    r = _write(tmp_path, "r.csv", "".join(f"{a:.5f},{b:.5f}\n" for a, b in zip(ry, rz, strict=True)))
    t = time.perf_counter()
    pair = wr.prepare(pf.read_profile(w), pf.read_profile(r, "rail"))
    assert time.perf_counter() - t < 10.0  # 2.5 s here
    bundled = wr.prepare(pf.bundled_profile("S1002"), pf.bundled_profile("60E1"))
    assert wr.equivalent_conicity(pair, 3.0) == pytest.approx(wr.equivalent_conicity(bundled, 3.0), abs=1e-3)


# --------------------------------------------------------------------------- coordinates

def test_the_benchmark_rail_with_a_point_at_1e8_is_refused_by_its_line(tmp_path):
    """One point line '3.159591e+01 1.000000e+08' added to the .prr: it made the contact
    computation (inclined 1:40, so the point moved 2.5 km sideways) allocate 11.7 GB over 46 s
    and end in a traceback."""
    lines = PRR.splitlines()
    end = lines.index("    point.end")
    bomb = _write(tmp_path, "bomb.prr", "\n".join(lines[:end] + ["3.159591e+01 1.000000e+08"] + lines[end:]))
    t = time.perf_counter()
    msg = _refusal(bomb)
    assert time.perf_counter() - t < 1.0
    assert msg.startswith(f"{bomb}: line {end + 1}: the point (31.59591, 100000000) lies at (y, z) = "
                          "(31.5959, -1e+08) mm after the conversion (units.len.f = 1000")
    assert msg.endswith("outside +-200 mm of the profile's origin: not a point of a wheel or rail profile")


def test_a_coordinate_that_overflows_is_refused(tmp_path):
    """z = 1e308 in the file overflows to infinity in mm (value * 1000 / units.len.f)."""
    bad = _write(tmp_path, "z.prr", PRR.replace("-4.3704896E+01\t3.8510675E+01", "-4.3704896E+01\t1e308", 1))
    assert re.fullmatch(re.escape(f"{bad}: line 44: the point (-43.704896, 1e+308) has no finite z in mm after the "
                                  "conversion (units.len.f = 1000") + ".*", _refusal(bad))


def test_prepare_bounds_its_grids_whatever_the_points():
    """A ProfilePoints made in code, not read from a file: prepare refuses before allocating."""
    r = pf.bundled_profile("60E1")
    far = ProfilePoints("far", "rail", r.y_mm[:-1] + (1e8,), r.z_mm)
    with pytest.raises(pc.ProfileFileError, match=r"far: points lie outside \+-200 mm of the profile's origin"):
        wr.prepare(pf.bundled_profile("S1002"), far)
    nan = ProfilePoints("nan", "rail", r.y_mm[:-1] + (float("nan"),), r.z_mm)
    with pytest.raises(pc.ProfileFileError, match="nan: a point's coordinates are not finite numbers"):
        wr.prepare(pf.bundled_profile("S1002"), nan)
    # points running back and forth across the whole head, 400 times over
    y = np.tile([-37.0, 37.0], 400)
    zigzag = ProfilePoints("zigzag", "rail", tuple(y), tuple(-np.linspace(0.0, 30.0, y.size)))
    with pytest.raises(pc.ProfileFileError, match="its points run back and forth across the profile"):
        wr.prepare(pf.bundled_profile("S1002"), zigzag)


def test_a_memory_error_is_one_line(tmp_path, monkeypatch):
    def no_memory(*args, **kw):
        raise MemoryError()
    monkeypatch.setattr(pf, "check_points", no_memory)
    assert _refusal(D / "MBench_UIC60_v3.prr") == f"{D / 'MBench_UIC60_v3.prr'}: not enough memory to read the profile"
    monkeypatch.undo()
    w, r = pf.bundled_profile("S1002"), pf.bundled_profile("60E1")
    monkeypatch.setattr(wr, "envelope", no_memory)
    with pytest.raises(pc.ProfileFileError) as err:
        wr.prepare(w, r)
    assert str(err.value) == "S1002 on 60E1: not enough memory for the contact geometry"


# --------------------------------------------------------------------------- order along the profile

def test_two_points_of_the_s1002_wheel_swapped_are_refused(tmp_path):
    """Lines 177 and 276 of MBench_S1002_v3.prw swapped (a flank and a tread point): accepted
    before, with r_ref 464.865 mm instead of 459.906 and the conicity 0.308 instead of 0.185."""
    lines = PRW.split("\n")
    lines[176], lines[275] = lines[275], lines[176]
    bad = _write(tmp_path, "swapped.prw", "\n".join(lines))
    # the flank point among the tread's: the way out and back run within 0.05 mm of each other
    # for 10.21 mm of the 33 mm
    assert _refusal(bad) == (f"{bad}: line 276: the profile turns back by 180 deg here and runs 10.21 mm back along "
                             "itself (lines 275, 276, 277): its points are not in order along the profile")


def test_neighbours_swapped_on_a_curve_cross(tmp_path):
    lines = PRW.split("\n")
    lines[113], lines[114] = lines[114], lines[113]  # file lines 114 and 115
    bad = _write(tmp_path, "crossed.prw", "\n".join(lines))
    assert _refusal(bad) == (f"{bad}: line 113: the profile crosses itself: its segment between lines 113 and 114 "
                             "crosses the one between lines 115 and 116; its points are not in order along the profile")


def _rail_csv(tmp_path, gauge_side):
    """A rail (the 60E1 head from its gauge point up) whose gauge side is ``gauge_side`` (y, z),
    listed from the bottom up."""
    r = pf.bundled_profile("60E1")
    head = [(a, b) for a, b in zip(r.y_mm, r.z_mm, strict=True) if a > -36.0]
    pts = list(gauge_side) + head
    return _write(tmp_path, "rail.csv", "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in pts))


def test_a_loop_is_refused_and_a_noise_loop_is_not(tmp_path):
    """A gauge face that curls round (-36.5, -18): up to B, back down-left to C, right across
    its own way up to D, then on up. d = 1 mm is refused naming the crossing segments; d = 0.02
    mm (the loop 0.04 mm across: measurement noise, under 0.05 mm) is read."""
    def face(d):
        return [(-36.5, -30.0), (-36.5, -20.0), (-36.5, -18.0 + d), (-36.5 - d, -18.0), (-36.5 + d, -18.0 - d / 2),
                (-36.4, -16.0)]
    assert _refusal(_rail_csv(tmp_path, face(1.0)), "rail").endswith(
        "line 2: the profile crosses itself: its segment between lines 2 and 3 crosses the one between lines 4 and "
        "5; its points are not in order along the profile")
    assert len(pf.read_profile(_rail_csv(tmp_path, face(0.02)), "rail").y_mm) > 100


def test_a_point_out_of_place_runs_back(tmp_path):
    """A point listed after its neighbour above it (line 3, 3 mm lower than line 2): the profile
    runs down there and up again, 3 mm back along itself, turning at line 2."""
    face = [(-36.5, -30.0), (-36.5, -20.0), (-36.5, -23.0), (-36.5, -19.0), (-36.4, -16.0)]
    assert _refusal(_rail_csv(tmp_path, face), "rail").endswith(
        "line 2: the profile turns back by 180 deg here and runs 3.00 mm back along itself (lines 1, 2, 3): its "
        "points are not in order along the profile")


def test_the_measured_flange_tip_fold_is_read():
    """Car7216_0001r.whl folds back by 0.6 mm at its flange tip, its two segments 18 deg apart:
    within the noise for 0.15 mm of it, under the 0.2 mm a profile may run back along itself."""
    w = pf.read_profile(D / "Car7216_0001r.whl")
    assert len(w.y_mm) == 645
    assert w.y[211] - w.y[212] == pytest.approx(0.5966, abs=1e-4)


# --------------------------------------------------------------------------- SIMPACK damage

def test_a_simpack_file_cut_short_is_refused(tmp_path):
    lines = PRR.splitlines()
    kept = lines[:int(0.9 * len(lines))]
    cut = _write(tmp_path, "cut.prr", "\n".join(kept))
    n_points = len(kept) - lines.index("    point.begin") - 4  # the block's three comment lines
    assert _refusal(cut) == (f"{cut}: the point block of line 39 has no point.end: the file is cut short after its "
                             f"{n_points} points")


@pytest.mark.parametrize("old, new, line, message", [
    ("type          =  0", "type          =  7", 12,
     "header type = 7: the reader knows only 0 (rail profile), 1 (wheel profile)"),
    ("version       =  1", "version       =  2", 11,
     "header version = 2: the reader knows only 1 (version 1 of the format)"),
    ("mirror.y       =  0", "mirror.y       =  2", 32,
     "spline mirror.y = 2: the reader knows only 0 (no mirroring), 1 (mirrored)"),
    ("mirror.z       =  0", "mirror.z       =  -1", 33,
     "spline mirror.z = -1: the reader knows only 0 (no mirroring), 1 (mirrored)"),
    ("inversion      =  0", "inversion      =  0.5", 34, "inversion = 0.5: must be a whole number"),
    ("units.len.f    = +1.000000000000000e+03", "units.len.f    = 0", 37, "units.len.f = 0: must be positive"),
    ("units.ang.f    = +1.000000000000000e+00", "units.ang.f    = -1", 38, "units.ang.f = -1: must be positive"),
    ("    point.end", "    spline.end", 538, "'spline.end' inside the point block of line 39 (no point.end before it)"),
])
def test_simpack_switches_take_only_their_values(tmp_path, old, new, line, message):
    assert old in PRR
    bad = _write(tmp_path, "bad.prr", PRR.replace(old, new, 1))
    assert _refusal(bad) == f"{bad}: line {line}: {message}"


def test_simpack_split_sections_are_not_supported_and_smoothing_is_noted(tmp_path):
    split = PRR.replace("  spline.begin\n", "  spline.begin\n    split.dist = 2.0\n", 1)
    assert _refusal(_write(tmp_path, "s.prr", split)).endswith(
        "line 19: split.dist = 2: splitting the profile into sections is not supported")
    smooth = PRR.replace("approx.smooth  = +0.000000000000000e+00", "approx.smooth  = 0.5", 1)
    r = pf.read_profile(_write(tmp_path, "m.prr", smooth))
    assert any(n.startswith("approx.smooth = 0.5: SIMPACK smooths its spline") for n in r.notes)


def test_a_second_point_block_is_refused(tmp_path):
    lines = PRR.splitlines()
    twice = lines[:539] + ["    point.begin", "1 2", "    point.end"] + lines[539:]
    assert _refusal(_write(tmp_path, "two.prr", "\n".join(twice))).endswith(
        "line 540: a second point block (the first began on line 39)")


# --------------------------------------------------------------------------- messages, not tracebacks

@pytest.mark.parametrize("change, message", [
    ({"step_mm": "nan"}, "coordinates.step_mm = nan: must be a finite number"),
    ({"step_mm": "1e-12"}, "coordinates.step_mm = 1e-12: must be between 0.001 and 10"),
    ({"y_offset_mm": "inf"}, "coordinates.y_offset_mm = inf: must be a finite number"),
    ({"y_sign": "2"}, "coordinates.y_sign = 2: must be 1 or -1"),
    ({"step_mm": "'fine'"}, "coordinates.step_mm = 'fine': must be a number"),
])
def test_a_definitions_faults_are_named_not_numpys(tmp_path, change, message):
    text = "kind = 'rail'\nname = 'r'\n[coordinates]\n" + "".join(f"{k} = {v}\n" for k, v in change.items()) + \
        "[[segment]]\nname = 'top'\ntype = 'line'\nfrom = -30.0\nto = 30.0\npoints = [[-30.0, 0.0], [30.0, 0.0]]\n"
    msg = _refusal(_write(tmp_path, "r.toml", text))
    assert msg == f"{tmp_path / 'r.toml'}: {message}"


@pytest.mark.parametrize("segment, message", [
    ("type = 'arc'\nfrom = -10.0\nto = 10.0\ncentre = [0.0, -300.0]\nradius = nan\nbranch = 1",
     "segment 1 ('top'): radius = nan: must be a finite number"),
    ("type = 'polynomial'\nfrom = -10.0\nto = 10.0\ncoefficients = [0.0, 'x']",
     "segment 1 ('top'): coefficients[1] = 'x': must be a number"),
    ("type = 'line'\nfrom = -10.0\nto = 10.0\npoints = [[1.0, 0.0], [1.0, 2.0]]",
     "segment 1 ('top'): the line's two points have the same s"),
    ("type = 'spline'\nfrom = -10.0\nto = 10.0",
     "segment 1 ('top'): unknown segment type 'spline' (polynomial, arc or line)"),
    ("type = 'line'\nfrom = -1e9\nto = 10.0\npoints = [[0.0, 0.0], [1.0, 0.0]]",
     "segment 1 ('top'): from = -1e+09: must be between -200 and 200"),
    ("type = 'polynomial'\nfrom = -10.0\nto = 10.0\ncoefficients = [0.0, 0.0, 1e300]",
     "segment 1 ('top'): reaches F = 1e+302 mm, outside +-200 mm"),
    ("type = 'line'\nto = 10.0\npoints = [[0.0, 0.0], [1.0, 0.0]]", "segment 1 ('top'): no 'from'"),
])
def test_a_definitions_segment_faults(tmp_path, segment, message):
    text = f"kind = 'rail'\nname = 'r'\n[[segment]]\nname = 'top'\n{segment}\n"
    assert _refusal(_write(tmp_path, "r.toml", text)) == f"{tmp_path / 'r.toml'}: {message}"


def test_a_definition_sampled_too_finely_is_refused_before_it_is_sampled(tmp_path):
    text = ("kind = 'rail'\nname = 'r'\n[coordinates]\nstep_mm = 0.001\n[[segment]]\nname = 'top'\ntype = 'line'\n"
            "from = -200.0\nto = 200.0\npoints = [[0.0, 0.0], [1.0, 0.0]]\n")
    assert _refusal(_write(tmp_path, "r.toml", text)).endswith(
        "segment 1 ('top'): sampled every 0.001 mm the definition has more than 200000 points")


def test_text_files_in_other_encodings(tmp_path):
    """UTF-16 with its byte-order mark (as Windows editors save) is read; NUL bytes otherwise
    are not text."""
    text = (D / "avg_HR.BAN").read_text()
    p = tmp_path / "utf16.BAN"
    p.write_bytes(text.encode("utf-16"))
    assert pf.read_profile(p).y_mm == pf.read_profile(D / "avg_HR.BAN").y_mm
    p.write_bytes(b"\x00" * 1000)
    assert _refusal(p) == f"{p}: contains NUL bytes: not a text file"


def test_messages_stay_short_whatever_the_file(tmp_path):
    p = tmp_path / "long.csv"
    p.write_text("1,2\n" + "9" * 5_000_000 + "x,1\n")
    msg = _refusal(p, "rail")
    assert len(msg) < len(str(p)) + 120 and msg.endswith("...' is not a number (y_mm)")
    q = tmp_path / "wide.prr"
    q.write_text(PRR.replace("-4.3704896E+01\t3.8510675E+01", " ".join(["1.0"] * 1_000_000), 1))
    assert _refusal(q) == f"{q}: line 44: more than 5 numbers on a point line (y, z and a weight)"


def test_the_real_files_pass_every_check():
    for name in ("MBench_S1002_v3.prw", "MBench_UIC60_v3.prr", "MBench_UIC60_v3.ban", "Car7216_0001r.whl",
                 "avg_HR.BAN"):
        prof = pf.read_profile(D / name)
        assert math.isfinite(sum(prof.y_mm))
