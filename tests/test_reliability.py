"""Issue 14: write targets (io/atomic.py's rules), case files that are not cases (empty, BOM,
nested too deeply) — no traceback, a message naming the file."""

import os
import signal
import subprocess
import sys
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import ykq_engine
from ykq_engine.io.atomic import WriteError, remove_stale_parts, write_atomic
from ykq_engine.io.casefile import loads_case

EXAMPLE = Path(__file__).parents[1] / "examples" / "paper_ks_r150.toml"


def run_cli(*args, **kw):
    return subprocess.run([sys.executable, "-m", "ykq_engine.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=120, **kw)


# --- write targets ---------------------------------------------------------------------------

def test_a_symlink_is_written_through_to_its_target(tmp_path):
    real = tmp_path / "real.toml"
    real.write_text("old")
    link = tmp_path / "link.toml"
    link.symlink_to(real)
    assert write_atomic(link, b"new") == real
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert real.read_text() == "new"


def test_a_fifo_is_refused_and_left_alone(tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    with pytest.raises(WriteError, match="not a regular file"):
        write_atomic(fifo, b"x")
    assert fifo.is_fifo()


def test_a_folder_is_refused(tmp_path):
    with pytest.raises(WriteError, match="it is a folder"):
        write_atomic(tmp_path, b"x")


def test_a_read_only_file_is_refused_unless_forced(tmp_path):
    f = tmp_path / "ro.csv"
    f.write_text("keep")
    f.chmod(0o444)
    with pytest.raises(WriteError, match="read-only"):
        write_atomic(f, b"new")
    assert f.read_text() == "keep"
    write_atomic(f, b"new", force=True)
    assert f.read_text() == "new"
    assert f.stat().st_mode & 0o777 == 0o444  # the mode is kept


@pytest.mark.parametrize("path", ["", "   "])
def test_an_empty_path_is_refused(path):
    with pytest.raises(WriteError, match="no file name"):
        write_atomic(path, b"x")


def test_part_files_of_dead_writers_are_removed_on_the_next_write(tmp_path):
    target = tmp_path / "c.toml"
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True).stdout.strip()
    stale = tmp_path / f".c.toml.{dead}.abcd.part"
    alive = tmp_path / f".c.toml.{os.getppid()}.efgh.part"  # a running process: maybe writing
    other = tmp_path / f".d.toml.{dead}.ijkl.part"  # another target's part file
    for p in (stale, alive, other):
        p.write_bytes(b"half")
    write_atomic(target, b"x")
    assert not stale.exists()
    assert alive.exists() and other.exists()
    assert remove_stale_parts(target) == []


def test_kill_9_during_a_save_leaves_the_old_file_and_the_next_save_cleans_up(tmp_path):
    target = tmp_path / "c.toml"
    target.write_text("old")
    code = ("import sys, time; from ykq_engine.io.atomic import write_atomic\n"
            "def slow(fh):\n    fh.write(b'half'); fh.flush(); print('writing', flush=True); time.sleep(60)\n"
            f"write_atomic({str(target)!r}, writer=slow)\n")
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "writing"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=10)
    parts = list(tmp_path.glob(".c.toml.*.part"))
    assert len(parts) == 1 and target.read_text() == "old"
    ykq_engine.save_case(ykq_engine.paper_case(), target)
    assert list(tmp_path.glob(".c.toml.*.part")) == []
    assert ykq_engine.load_case(target) == ykq_engine.paper_case()


# --- case files that are not cases -------------------------------------------------------------

@pytest.mark.parametrize("text", ["", "\n\n", "   # only a comment\n# another\n"])
def test_an_empty_or_blank_case_text_is_refused(text):
    with pytest.raises(ykq_engine.CaseError) as err:
        loads_case(text, "c.toml")
    assert str(err.value).startswith("c.toml: holds no case")


def test_a_utf8_bom_is_accepted(tmp_path):
    f = tmp_path / "bom.toml"
    f.write_bytes(b"\xef\xbb\xbf" + EXAMPLE.read_bytes())
    assert ykq_engine.load_case(f) == ykq_engine.load_case(EXAMPLE)


@pytest.mark.parametrize("text", ["x = " + "[" * 5000 + "]" * 5000,
                                  "x = " + "{a = " * 3000 + "1" + "}" * 3000])
def test_deep_nesting_is_a_message_not_a_recursion_error(tmp_path, text):
    f = tmp_path / "deep.toml"
    f.write_text(text)
    with pytest.raises(ykq_engine.CaseError) as err:
        ykq_engine.load_case(f)
    assert str(err.value) == f"{f}: nests tables or arrays too deeply to be a case file"
    p = run_cli("sweep", f)
    assert p.returncode == 2
    assert p.stderr == f"ykq-engine: {f}: nests tables or arrays too deeply to be a case file\n"


def test_an_empty_case_file_exits_2_from_the_cli(tmp_path):
    f = tmp_path / "empty.toml"
    f.write_text("")
    p = run_cli("sweep", f)
    assert p.returncode == 2 and p.stdout == ""
    assert p.stderr.startswith(f"ykq-engine: {f}: holds no case")


# --- profiles and cross-field messages ---------------------------------------------------------

def _with_profile(lateral, delta_r):
    return ykq_engine.paper_case().set("contact.profile", ykq_engine.Profile("p", tuple(lateral), tuple(delta_r)))


def test_near_coincident_profile_points_are_refused_naming_them():
    problems = ykq_engine.validate(_with_profile((-40, 0, 5e-324, 10), (0, 0, 0, 1)))
    assert problems == [("contact.profile.lateral_mm", "0, 4.94066e-324",
                         "points 2 and 3 are 4.94e-324 mm apart; at least 0.01 mm (merge or drop one)")]


def test_a_profile_whose_interpolation_overshoots_is_refused():
    """A 30 mm step beside a 9 mm gap: the three-point polynomial through it swings to -293 mm
    between the points (NaN results before); the message names the lateral position."""
    problems = ykq_engine.validate(_with_profile((-40, 0, 1, 10), (0, 0, 30, 31)))
    assert problems == [("contact.profile.delta_r_mm", "-292.7 at -20.00 mm",
                         "the three-point interpolation between the points reaches -292.7 mm at lateral "
                         "-20.00 mm; it must stay within +-50 mm over -30..5 mm (add points where the curve "
                         "bends, or smooth the step)")]


def test_a_real_flange_jump_is_accepted():
    """A measured wheel's table jumps 11 mm in 0.1 mm at the flange (two-point contact): valid."""
    lateral = [-35.0, -30.0, -20.0, -10.0, 0.0, 3.0, 5.0, 5.1, 5.2, 6.0, 8.0]
    delta_r = [-2.0, -1.6, -1.2, -0.5, 0.0, 0.05, 0.33, 0.34, 11.7, 14.9, 20.4]
    case = _with_profile(lateral, delta_r)
    assert ykq_engine.validate(case) == []
    assert all(np.all(np.isfinite(c.Y1_kN)) for c in ykq_engine.sweep(case).cases)


def test_profile_size_and_name_are_bounded():
    n = 5001
    big = _with_profile([0.1 * k - 250 for k in range(n)], [0.0] * n)
    assert ykq_engine.validate(big)[0][:1] == ("contact.profile.lateral_mm",)
    assert "at most 5000" in ykq_engine.validate(big)[0][2]
    long_name = ykq_engine.paper_case().set("contact.profile", ykq_engine.Profile("x" * 100_000, *_s78_points()))
    assert ykq_engine.validate(long_name) == [("contact.profile.name", "x" * 20 + "...",
                                               "must be at most 80 characters")]


def _s78_points():
    s = ykq_engine.s78()
    return s.lateral_mm, s.delta_r_mm


@pytest.mark.parametrize("key, value", [("contact.friction_c1", 0.5), ("contact.friction_c2", -0.09)])
def test_a_friction_law_out_of_range_names_the_coefficient_that_was_changed(key, value):
    problems = ykq_engine.validate(ykq_engine.paper_case().set(key, value))
    assert [p[:2] for p in problems] == [(key, value)]
    assert "must stay between 0.01 and 1.5" in problems[0][2]


# --- every accepted case computes finite numbers -----------------------------------------------

from hypothesis import (  # noqa: E402
    HealthCheck,
    given,
    settings,
    strategies as st,  # noqa: E402
)


@st.composite
def _random_profiles(draw):
    n = draw(st.integers(3, 10))
    lateral = sorted(draw(st.lists(st.floats(-45, 15), min_size=n, max_size=n, unique=True)))
    lateral[0], lateral[-1] = min(lateral[0], -31.0), max(lateral[-1], 6.0)
    if draw(st.booleans()):  # a near-coincident pair somewhere
        k = draw(st.integers(0, len(lateral) - 2))
        lateral.insert(k + 1, lateral[k] + draw(st.floats(1e-12, 0.1)))
    scale = draw(st.sampled_from([0.1, 1.0, 10.0, 40.0]))
    delta_r = [draw(st.floats(-1, 1)) * scale for _ in lateral]
    return lateral, delta_r


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(profile=_random_profiles(), radius=st.floats(100, 350), variant=st.sampled_from(["paper", "consistent"]))
def test_an_accepted_case_gives_finite_numbers_or_a_case_error(profile, radius, variant):
    lateral, delta_r = profile
    if any(b <= a for a, b in zip(lateral, lateral[1:], strict=False)):
        return
    case = _with_profile(lateral, delta_r).set("track.radius_m", radius).set("method.variant", variant)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no RuntimeWarning may reach a user
        try:
            result = ykq_engine.sweep(case)
        except ykq_engine.CaseError as exc:
            assert all(p[0].startswith(("contact.", "track.", "wagon.")) for p in exc.problems)
            return
    for c in result.cases:
        for name in ("Y1_kN", "Y_over_Q", "Q_e_kN", "Q_i_kN", "P1_kN", "P2_kN", "polar_distance_m"):
            assert np.all(np.isfinite(getattr(c, name))), (name, c.number)


# --- the command line at the edges of Unix ------------------------------------------------------

CLI = [sys.executable, "-m", "ykq_engine.cli"]


def test_a_reader_that_goes_away_is_a_quiet_exit():
    for args in (["sweep", EXAMPLE], ["sweep", EXAMPLE, "--csv", "-"], ["validate"]):
        proc = subprocess.Popen(CLI + list(map(str, args)), stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        proc.stdout.close()  # like `| true`: nobody reads
        err = proc.stderr.read()
        assert proc.wait(timeout=60) == 141, args
        assert err == b"", args


def test_closed_or_full_standard_output_is_one_line_and_exit_2():
    closed = subprocess.run(CLI + ["sweep", str(EXAMPLE)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True, timeout=60, preexec_fn=lambda: os.close(1))
    assert closed.returncode == 2
    assert closed.stderr == "ykq-engine: cannot write to standard output: standard output is closed\n"
    with open("/dev/full", "w") as full:
        p = subprocess.run(CLI + ["sweep", str(EXAMPLE)], stdout=full, stderr=subprocess.PIPE, text=True, timeout=60)
    assert p.returncode == 2
    assert p.stderr == "ykq-engine: cannot write to standard output: No space left on device\n"


def test_ctrl_c_during_a_sweep_is_one_line_and_exit_130():
    code = ("import sys, time\nimport ykq_engine.cli as cli, ykq_engine.cli.sweep as cli_sweep\n"
            "def slow(case):\n    print('sweeping', file=sys.stderr, flush=True); time.sleep(60)\n"
            f"cli_sweep.sweep = slow\nsys.exit(cli.main(['sweep', {str(EXAMPLE)!r}]))\n")
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert proc.stderr.readline() == "sweeping\n"
    proc.send_signal(signal.SIGINT)
    assert proc.wait(timeout=30) == 130
    assert proc.stderr.read() == "ykq-engine: interrupted\n"


def test_unknown_options_and_a_missing_command_are_named():
    p = run_cli("--bogus")
    assert (p.returncode, p.stderr) == (2, "ykq-engine: unrecognized arguments: --bogus\n")
    p = run_cli("sweep", EXAMPLE, "--bogus")
    assert (p.returncode, p.stderr) == (2, "ykq-engine: unrecognized arguments: --bogus\n")
    p = run_cli()
    assert p.returncode == 2 and p.stderr.startswith("ykq-engine: a command is needed: sweep, validate")


@pytest.mark.parametrize("option, value, message", [
    ("--xlsx", "", "cannot write: no file name given (empty path)"),
    ("--csv", "", "cannot write: no file name given (empty path)"),
    ("--xlsx", "-", "cannot write the workbook to standard output: --xlsx needs a file name"),
])
def test_output_paths_that_name_no_file_are_refused(tmp_path, option, value, message):
    p = run_cli("sweep", EXAMPLE, option, value, cwd=tmp_path)
    assert p.returncode == 2
    assert p.stderr == f"ykq-engine: {message}\n"
    assert list(tmp_path.iterdir()) == []


def test_written_files_are_confirmed_on_stderr(tmp_path):
    p = run_cli("sweep", EXAMPLE, "--csv", tmp_path / "r.csv", "--xlsx", tmp_path / "r.xlsx")
    assert p.returncode == 0
    assert p.stderr.splitlines() == [f"ykq-engine: CSV written to {tmp_path / 'r.csv'}",
                                     f"ykq-engine: workbook written to {tmp_path / 'r.xlsx'}"]


def test_user_text_cannot_drive_the_terminal_or_a_spreadsheet(tmp_path):
    f = tmp_path / "evil.toml"
    f.write_text(EXAMPLE.read_text().replace('name = "Ks flat wagon, R = 150 m (paper, Table 4)"',
                                             'name = "x\\u001b]0;pwned\\u0007y"', 1))
    p = run_cli("sweep", f)  # a name with control characters is refused when the file is read
    assert p.returncode == 2 and p.stdout == ""
    assert p.stderr == (f"ykq-engine: {f}: name = 'x\\x1b]0;pwned\\x07y': must be a single line without control "
                        "characters: character 2 is the control character \\x1b\n")
    f.write_text(EXAMPLE.read_text().replace('label = "without buffing/draw-gear moment"',
                                             'label = "=cmd|\' /C calc\'!A0"', 1))
    p = run_cli("sweep", f, "--csv", tmp_path / "r.csv")
    assert p.returncode == 0, p.stderr
    rows = (tmp_path / "r.csv").read_text().splitlines()
    assert rows[1].startswith("1,'=cmd|' /C calc'!A0,")
    # a case made in Python may hold them: the terminal text shows them escaped
    from ykq_engine.cli.sweep import table_text
    text = table_text(ykq_engine.sweep(replace(ykq_engine.paper_case(), name="x\x1b]0;pwned\x07y")))
    assert "\x1b" not in text and "\x07" not in text
    assert text.splitlines()[0] == "x\\x1b]0;pwned\\x07y"
    bad = tmp_path / "bad.toml"
    bad.write_text('"\\u001b[2J" = 1\n')
    p = run_cli("sweep", bad)
    assert p.returncode == 2 and "\x1b" not in p.stderr and "\\x1b[2J: unknown key" in p.stderr


def test_an_unknown_key_names_the_file_and_the_key_probably_meant(tmp_path):
    f = tmp_path / "typo.toml"
    f.write_text("[track]\nradiuss_m = 200\n[[coupling]]\nlabel = 'x'\nforce_kn = 3\n")
    p = run_cli("sweep", f)
    assert p.returncode == 2
    assert p.stderr.splitlines() == [
        f"ykq-engine: {f}: track.radiuss_m: unknown key (did you mean track.radius_m?)",
        f"ykq-engine: {f}: coupling[1].force_kn: unknown key (did you mean coupling[1].force_kN?)"]


def test_keys_left_out_of_a_case_file_are_named(tmp_path):
    f = tmp_path / "short.toml"
    f.write_text("name = 'short'\n[track]\nradius_m = 200\n")
    p = run_cli("sweep", f)
    assert p.returncode == 0
    assert p.stderr.splitlines() == [
        f"ykq-engine: {f}: not in the file, defaults taken for: wagon, track.half_gauge_m, "
        "track.cant_deficiency_mm, track.base_clearance_mm, track.wind_pressure_daN_m2, contact, speed, "
        "method, coupling"]
    assert run_cli("sweep", EXAMPLE).stderr == ""


@pytest.mark.parametrize("key, message", [
    ("track.radiuss_m", "unknown key (did you mean track.radius_m?)"),
    ("coupling[1].forc_kN", "unknown key (did you mean coupling[1].force_kN?)"),
    ("nonsense", "unknown key"),
])
def test_case_get_and_set_of_an_unknown_key_raise_a_case_error(key, message):
    case = ykq_engine.paper_case()
    for call in (lambda: case.set(key, 1.0), lambda: case.get(key)):
        with pytest.raises(ykq_engine.CaseError) as err:
            call()
        assert err.value.problems[0][0] == key and err.value.problems[0][2] == message
