"""Profile file readers (ykq_engine.profiles.files): every format into the ykq convention
(y towards the field side, z up, wheel y from the flange back), and clear errors.

The profile files in tests/data/profiles are from the CONTACT package (github.com/eve70a/CONTACT,
Apache License 2.0): see tests/data/profiles/README.md and LICENSE-CONTACT.md.
"""

import re

import numpy as np
import pytest

from ykq_engine.profiles import checks as pc, files as pf

D = pf.Path(__file__).parent / "data" / "profiles"


# --------------------------------------------------------------------------- the real files

def test_simpack_wheel_s1002_in_ykq_convention():
    w = pf.read_profile(D / "MBench_S1002_v3.prw")
    assert (w.kind, len(w.y_mm)) == ("wheel", 399)
    y, z = w.y, w.z
    # S1002: flange tip 28 mm below the measuring circle, 55 mm inside it (y = 70 - 55)
    tip = np.argmin(z)
    assert z[tip] == pytest.approx(-28.0, abs=1e-3)
    assert y[tip] == pytest.approx(15.0, abs=0.3)
    # SIMPACK origin: the measuring circle (linear between points 0.39 mm apart: 5e-5 mm sag)
    assert np.interp(70.0, y, z) == pytest.approx(0.0, abs=1e-4)
    # the file's first point (0.387 mm from the flange back, its flange-back point at 70 is commented out)
    assert y.min() == pytest.approx(70.0 - 69.612628, abs=1e-6)
    assert y.max() == pytest.approx(130.0)
    # field side of the tread: 1:15 line, z(130) = -(1.364323640 - 0.066666667 * 60)
    assert z[np.argmax(y)] == pytest.approx(-(1.364323640 - 0.066666667 * 60.0), abs=1e-6)


def test_simpack_rail_is_already_inclined_and_says_so():
    r = pf.read_profile(D / "MBench_UIC60_v3.prr")
    assert (r.kind, len(r.y_mm)) == ("rail", 495)
    assert r.z.max() == pytest.approx(0.0, abs=1e-4)  # origin at the top of the inclined rail
    # gauge side is y < 0 (the head leans towards it): it reaches 38.5 mm below the top there
    assert r.z[np.argmin(r.y)] == pytest.approx(-38.510726, abs=1e-6)
    assert any("already canted" in n for n in r.notes)


def test_miniprof_rail_is_the_simpack_rail_mirrored():
    """The .ban copy of the benchmark rail: X positive towards the gauge side, Y downwards (found
    from the shape); 19 points commented out with a leading '"'."""
    ban = pf.read_profile(D / "MBench_UIC60_v3.ban")
    prr = pf.read_profile(D / "MBench_UIC60_v3.prr")
    assert len(ban.y_mm) == 495 - 19
    assert "Y read as downwards (z = -Y)" in ban.notes
    # every MiniProf point is one of the SIMPACK points, in the same convention
    d = np.min(np.hypot(ban.y[:, None] - prr.y[None, :], ban.z[:, None] - prr.z[None, :]), axis=1)
    assert d.max() < 1e-6


def test_miniprof_measured_wheel():
    w = pf.read_profile(D / "Car7216_0001r.whl")
    assert (w.kind, len(w.y_mm)) == ("wheel", 645)
    assert "Y read as downwards (z = -Y)" in w.notes
    tip = np.argmin(w.z)
    assert (w.y[tip], w.z[tip]) == pytest.approx((15.895, -27.8119))
    assert w.y.min() == pytest.approx(-0.157, abs=1e-3)  # X = 0 at the flange back
    assert w.header_value("Sd/Sh/qR") == "32.58 37.11 14.71"


def test_miniprof_measured_rail_upwards():
    r = pf.read_profile(D / "avg_HR.BAN")
    assert (r.kind, len(r.y_mm)) == ("rail", 147)
    assert "Y read as upwards" in r.notes
    # the gauge face was measured down to 25.42 mm: after y = -X it is on the y < 0 side
    assert r.z[np.argmin(r.y)] == pytest.approx(-25.42)
    assert r.y.min() == pytest.approx(-46.59)
    assert r.header_value("ColumnDef") == "X,Y,A,C"


def test_forced_vertical_direction_and_mirror():
    r = pf.read_profile(D / "avg_HR.BAN", z_up=False, mirror_y=True)
    assert r.z.min() == pytest.approx(0.21)  # read downwards: the top becomes the lowest point
    assert r.y.max() == pytest.approx(46.59)


# --------------------------------------------------------------------------- CSV

# a coned tread with a flange 25 mm deep 15 mm from the flange back
WHEEL_ROWS = [(y, -0.05 * (y - 70.0) - 28.0 * np.exp(-((y - 15.0) / 8.0) ** 2))
              for y in np.arange(0.0, 131.0, 1.0)]


def _write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_csv_comma_with_header_and_comments(tmp_path):
    text = "# my wheel\ny_mm,z_mm\n" + "".join(f"{y:.3f},{z:.4f}\n" for y, z in WHEEL_ROWS)
    w = pf.read_profile(_write(tmp_path, "w.csv", text), "wheel")
    assert w.kind == "wheel" and len(w.y_mm) == len(WHEEL_ROWS)
    assert w.z[list(w.y).index(100.0)] == pytest.approx(-1.5)


def test_csv_semicolon_with_decimal_comma(tmp_path):
    text = "y;z\n" + "".join(f"{y:.3f};{z:.4f}\n".replace(".", ",") for y, z in WHEEL_ROWS)
    w = pf.read_profile(_write(tmp_path, "w.csv", text), "wheel")
    assert w.y[1] == pytest.approx(1.0) and w.z[100] == pytest.approx(-1.5)


def test_csv_blanks_and_downward_z(tmp_path):
    text = "".join(f"{y:.3f}\t{-z:.4f}\n" for y, z in WHEEL_ROWS)
    w = pf.read_profile(_write(tmp_path, "w.txt", text), "wheel", z_up=False)
    assert w.z[100] == pytest.approx(-1.5)
    assert "z = -z (file z downwards)" in w.notes


@pytest.mark.parametrize("text, line, what", [
    ("y,z\n1,2\n3,x\n", 3, "'x' is not a number (z_mm)"),
    ("1;2\n3\n", 2, "expected two numbers"),
    ("1,2\n3,inf\n", 2, "'inf' is not a finite number"),
])
def test_csv_errors_name_file_and_line(tmp_path, text, line, what):
    p = _write(tmp_path, "bad.csv", text)
    with pytest.raises(pc.ProfileFileError) as e:
        pf.read_profile(p, "rail")
    assert str(p) in str(e.value) and f"line {line}" in str(e.value) and what in str(e.value)
    assert isinstance(e.value, ValueError) and e.value.line == line


def test_csv_too_few_points_and_no_kind(tmp_path):
    p = _write(tmp_path, "few.csv", "1,2\n2,3\n")
    with pytest.raises(ValueError, match="only 2 points"):
        pf.read_profile(p, "rail")
    with pytest.raises(ValueError, match="declared 'wheel' or 'rail'"):
        pf.read_profile(p)


# --------------------------------------------------------------------------- errors

def test_miniprof_bad_point_names_the_line(tmp_path):
    lines = (D / "Car7216_0001r.whl").read_text().splitlines()
    lines[20] = "0.0024000    -19.27x76"
    p = _write(tmp_path, "bad.whl", "\n".join(lines))
    with pytest.raises(pc.ProfileFileError, match=r"bad\.whl: line 21: '-19\.27x76' is not a number"):
        pf.read_profile(p)


def test_simpack_errors(tmp_path):
    text = (D / "MBench_UIC60_v3.prr").read_text()
    with pytest.raises(pc.ProfileFileError, match="header says type = 0 \\(rail\\), not a wheel"):
        pf.read_simpack(_write(tmp_path, "r.prr", text), "wheel")
    bad = text.replace("-4.3704896E+01", "-4.37o4896E+01", 1)
    with pytest.raises(pc.ProfileFileError, match=r"r2\.prr: line 44: '-4\.37o4896E\+01' is not a number"):
        pf.read_profile(_write(tmp_path, "r2.prr", bad))
    with pytest.raises(pc.ProfileFileError, match="no profile points"):
        pf.read_profile(_write(tmp_path, "r3.prr", "header.begin\n type = 0\nheader.end\n"))
    # a header without a type and a name that does not say the kind: refused (it gave kind None, or a KeyError)
    untyped = (D / "MBench_S1002_v3.prw").read_text().replace("type          =  1", "")
    for name in ("w.txt", "w.dat"):
        with pytest.raises(pc.ProfileFileError, match=r"gives no type .*give the kind, 'wheel' or 'rail'"):
            pf.read_simpack(_write(tmp_path, name, untyped))
    assert pf.read_simpack(_write(tmp_path, "w2.dat", untyped), "wheel").kind == pf.WHEEL


def test_kind_and_extension_errors(tmp_path):
    with pytest.raises(pc.ProfileFileError, match="a .whl file holds a wheel profile, not a rail"):
        pf.read_profile(D / "Car7216_0001r.whl", "rail")
    with pytest.raises(pc.ProfileFileError, match="unknown profile file type '.xyz'"):
        pf.read_profile(tmp_path / "a.xyz")
    with pytest.raises(pc.ProfileFileError, match="no such file"):
        pf.read_profile(tmp_path / "missing.whl")


def test_upside_down_cannot_be_guessed_for_a_flat_profile(tmp_path):
    text = "".join(f"{y:.1f},0.0\n" for y in range(0, 130))
    with pytest.raises(pc.ProfileFileError, match="cannot tell which way is up"):
        pf.read_miniprof(_write(tmp_path, "flat.whl", "\n" + text), "wheel")


def test_mirrored_wheel_is_refused(tmp_path):
    text = "y,z\n" + "".join(f"{-y:.3f},{z:.4f}\n" for y, z in WHEEL_ROWS)
    with pytest.raises(pc.ProfileFileError, match="flange tip is not near the flange back"):
        pf.read_profile(_write(tmp_path, "m.csv", text), "wheel")


# --------------------------------------------------------------------------- bundled and case references

def test_bundled_profiles_and_aliases():
    s = pf.bundled_profile("S1002")
    r = pf.bundled_profile("UIC60")
    assert (s.kind, r.kind, r.name) == ("wheel", "rail", "60E1")
    assert s.source == "bundled:S1002.toml"
    with pytest.raises(ValueError, match="unknown bundled profile 'S78'"):
        pf.bundled_profile("S78")


def test_load_profile_resolves_case_relative_paths(tmp_path):
    (tmp_path / "profiles").mkdir()
    target = tmp_path / "profiles" / "w.whl"
    target.write_bytes((D / "Car7216_0001r.whl").read_bytes())
    w = pf.load_profile("profiles/w.whl", "wheel", base_dir=tmp_path)
    assert w.source == str(target) and len(w.y_mm) == 645
    assert pf.load_profile("60E1", "rail").name == "60E1"
    with pytest.raises(ValueError, match="is a rail profile, not a wheel"):
        pf.load_profile("60E1", "wheel")


# --------------------------------------------------------------------------- text on point lines

def test_miniprof_text_after_a_points_numbers_is_a_note(tmp_path):
    """MiniProf users annotate the points they edit: the numbers are read, the text is kept as
    a note naming the line; the profile is the one without the text."""
    lines = (D / "Car7216_0001r.whl").read_text().splitlines()
    lines[10] = lines[10] + "  moved 0.01 mm: flange back"
    p = _write(tmp_path, "noted.whl", "\n".join(lines))
    w = pf.read_profile(p)
    plain = pf.read_profile(D / "Car7216_0001r.whl")
    assert (w.y_mm, w.z_mm) == (plain.y_mm, plain.z_mm)
    assert "line 11: text after the point's numbers: 'moved 0.01 mm: flange back'" in w.notes


def test_miniprof_point_added_to_extend_the_gauge_face(tmp_path):
    """A point appended to avg_HR.BAN (X towards the gauge side, Y up) with its reason: the
    gauge face now reaches 26.0 mm down, at y = -X = -46.70 mm."""
    text = (D / "avg_HR.BAN").read_text().rstrip("\n") + "\n  46.70  -26.00  add point to extend gauge face\n"
    r = pf.read_profile(_write(tmp_path, "extended.BAN", text))
    assert len(r.y_mm) == 148
    assert (r.y[0], r.z[0]) == (-46.70, -26.0)  # the points run from the gauge side
    n = len(text.splitlines())
    assert f"line {n}: text after the point's numbers: 'add point to extend gauge face'" in r.notes


def test_miniprof_many_noted_lines_give_a_bounded_note(tmp_path):
    lines = (D / "Car7216_0001r.whl").read_text().splitlines()
    for k in range(10, 40):
        lines[k] += f" note {k}"
    w = pf.read_profile(_write(tmp_path, "many.whl", "\n".join(lines)))
    listed = [n for n in w.notes if "text after their numbers" in n or "text after the point's numbers" in n]
    assert len(listed) == pf.MAX_TEXT_NOTES + 1
    assert listed[-1] == "... and 25 more point lines with text after their numbers"


@pytest.mark.parametrize("line, message", [
    ("0.0024000    -19.27x76  note", "'-19.27x76' is not a number (a MiniProf point)"),
    ("0.0024000  note", "'note' is not a number (a MiniProf point)"),
    ("0.0024000    nan  note", "'nan' is not a finite number"),
])
def test_miniprof_text_in_place_of_a_needed_number_is_refused(tmp_path, line, message):
    lines = (D / "Car7216_0001r.whl").read_text().splitlines()
    lines[20] = line
    with pytest.raises(pc.ProfileFileError, match=re.escape(f"line 21: {message}")):
        pf.read_profile(_write(tmp_path, "bad.whl", "\n".join(lines)))
