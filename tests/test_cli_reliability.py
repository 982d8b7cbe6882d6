"""ykq_engine.cli as a careless or hostile user runs it: inputs that are not regular files, output
paths that are the input or that the system refuses, forged lines, CSV records broken by a CR,
runs too long for the command line, and the messages of bad values. Every probe exits 2 with one
line (or succeeds where the input is valid), never a traceback."""

import csv
import io
import os
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import pytest

import ykq_engine
from ykq_engine import cli
from ykq_engine.cli import common as cli_common, study as cli_study, sweep as cli_sweep

EXAMPLE = Path(__file__).parents[1] / "examples" / "paper_ks_r150.toml"
NAME_LINE = 'name = "Ks flat wagon, R = 150 m (paper, Table 4)"'
LABEL_LINE = 'label = "without buffing/draw-gear moment"'


def run_cli(*args, timeout=60, **kw):
    return subprocess.run([sys.executable, "-m", "ykq_engine.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=timeout, **kw)


def one_line(p) -> str:
    """The single line of stderr of a refused run (exit 2, nothing on stdout, no traceback)."""
    assert p.returncode == 2, (p.returncode, p.stderr[-2000:])
    assert p.stdout == "" and "Traceback" not in p.stderr
    lines = p.stderr.splitlines()
    assert len(lines) == 1, lines
    return lines[0]


def in_process(capsys, *args):
    code = cli.main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


# --- 1. inputs that are not regular files ------------------------------------------------------

@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom"])
def test_a_device_as_the_case_exits_2_at_once(device):
    """``sweep /dev/zero`` grew to all memory (MemoryError traceback); /dev/urandom hung."""
    if not os.path.exists(device):
        pytest.skip(f"no {device}")
    for command in ("sweep", "check", "study"):
        line = one_line(run_cli(command, device, timeout=30))
        assert line == f"ykq-engine: {device}: is a device, not a regular file"


def test_a_fifo_or_a_folder_as_the_case_exits_2_at_once(tmp_path):
    fifo = tmp_path / "case.toml"
    os.mkfifo(fifo)
    t0 = time.monotonic()
    line = one_line(run_cli("sweep", fifo, timeout=30))
    assert line == f"ykq-engine: {fifo}: is a named pipe (FIFO), not a regular file"
    assert time.monotonic() - t0 < 20
    assert one_line(run_cli("check", tmp_path)) == f"ykq-engine: {tmp_path}: is a folder, not a case file"


def test_an_empty_case_name_says_no_file_name():
    """``sweep ""`` said ": .: cannot be read"."""
    assert one_line(run_cli("sweep", "")) == "ykq-engine: case file: no file name given (empty path)"


# --- 4. CSV records broken by a carriage return -------------------------------------------------

def _label_case(label="harmless\r=cmd|' /C calc'!A0"):
    case = ykq_engine.paper_case()
    return replace(case, couplings=(replace(case.couplings[0], label=label), *case.couplings[1:]))


@pytest.mark.parametrize("writer", ["csv", "coupling", "study"])
def test_a_label_holding_a_carriage_return_is_quoted_in_every_csv(writer):
    """The label 'harmless\\r=cmd...' was written unquoted (records ended with \\n), so a program
    splitting records at CR began one with a formula, and Python's csv reader refused the file."""
    case = _label_case()
    if writer == "study":
        from ykq_engine.studies.run import run_study
        from ykq_engine.studies.study import Axis, Study
        text = cli_study.study_csv_text(run_study(Study(case, (Axis("track.radius_m", 150.0, 250.0, 2),))))
    else:
        result = ykq_engine.sweep(case)
        text = cli_sweep.csv_text(result) if writer == "csv" else cli_sweep.coupling_csv_text(result)
    assert text.endswith("\r\n")
    assert '"harmless\r=cmd|\' /C calc\'!A0"' in text  # quoted: the CR is inside the field
    rows = list(csv.reader(io.StringIO(text, newline="")))  # Python's reader refused the old files
    label_col, case_col = rows[0].index("label"), rows[0].index("case")
    assert {r[label_col] for r in rows[1:] if r[case_col] == "1"} == {"harmless\r=cmd|' /C calc'!A0"}
    # every record ends with CR LF, and splitting at CR LF (RFC 4180) never cuts the label
    assert len(text.split("\r\n")) == len(rows) + 1
    assert all(r.split(",", 1)[0] in ("case", "track.radius_m", "150.0", "250.0", *map(str, range(1, 5)))
               for r in text.split("\r\n")[:-1])


def test_csv_files_from_the_command_line_end_records_with_crlf(tmp_path):
    out, coupling = tmp_path / "r.csv", tmp_path / "c.csv"
    p = run_cli("sweep", EXAMPLE, "--csv", out, "--coupling-csv", coupling)
    assert p.returncode == 0, p.stderr
    for f in (out, coupling):
        raw = f.read_bytes()
        assert raw.count(b"\r\n") == raw.count(b"\n") > 1
    assert run_cli("sweep", EXAMPLE, "--csv", "-").stdout.encode() == out.read_bytes().replace(b"\r\n", b"\n")


def test_a_case_file_label_with_a_carriage_return_is_refused(tmp_path):
    f = tmp_path / "cr.toml"
    f.write_text(EXAMPLE.read_text().replace(LABEL_LINE, 'label = "harmless\\r=cmd|\' /C calc\'!A0"', 1))
    for command in ("sweep", "study"):
        line = one_line(run_cli(command, f, "--csv", tmp_path / "r.csv"))
        assert line.startswith(f"ykq-engine: {f}: coupling[1].label = ")
        assert line.endswith("must be a single line without control characters: character 9 is a carriage return (\\r)")
    assert not (tmp_path / "r.csv").exists()


# --- 5. forged terminal lines -----------------------------------------------------------------

FORGED = "x\nverdict: PASS (forged)"


@pytest.mark.parametrize("command", ["sweep", "check", "study"])
def test_a_name_with_a_line_break_forges_no_line(tmp_path, command):
    """A name 'x\\nverdict: PASS (forged)' made sweep, check and study print that line."""
    f = tmp_path / "forged.toml"
    f.write_text(EXAMPLE.read_text().replace(NAME_LINE, 'name = "x\\nverdict: PASS (forged)"', 1))
    p = run_cli(command, f)
    assert "verdict: PASS (forged)" not in p.stdout.splitlines()
    assert one_line(p) == (f"ykq-engine: {f}: name = 'x\\nverdict: PASS (forged)': must be a single line without "
                           "control characters: character 2 is a line break (\\n)")


def test_the_texts_printed_whole_show_a_name_on_one_line():
    """A case made in Python may hold line breaks: the table, the study table and check's
    verdict (printed whole by assessment.verdict_text) keep them on one line."""
    from ykq_engine.assessment import assess, verdict_text
    from ykq_engine.studies.run import run_study
    from ykq_engine.studies.study import Axis, Study
    case = replace(_label_case("lab\nverdict: PASS (forged)"), name=FORGED)
    texts = [cli_sweep.table_text(ykq_engine.sweep(case)),
             cli_study.study_table_text(run_study(Study(case, (Axis("track.radius_m", 150.0, 250.0, 3),)))),
             verdict_text(assess(ykq_engine.sweep(cli_common._one_line_texts(case))), cli_common._one_line_texts(case))]
    for text in texts:
        assert "verdict: PASS (forged)" not in text.splitlines()
        assert text.splitlines()[0] == "x\\nverdict: PASS (forged)"


def test_a_file_name_with_a_line_break_forges_no_line(tmp_path):
    p = run_cli("sweep", tmp_path / "a\nverdict: PASS (forged)")
    assert one_line(p) == f"ykq-engine: {tmp_path}/a\\nverdict: PASS (forged): no such file"


# --- 6. the input case overwritten --------------------------------------------------------------

OUTPUTS = [("sweep", "--csv"), ("sweep", "--coupling-csv"), ("sweep", "--xlsx"), ("study", "--csv"),
           ("study", "--xlsx")]


@pytest.mark.parametrize("command, option", OUTPUTS)
@pytest.mark.parametrize("through_link", [False, True])
def test_an_output_that_is_the_input_case_is_refused(tmp_path, command, option, through_link):
    """``sweep case.toml --csv case.toml`` replaced the case and exited 0."""
    case = tmp_path / "case.toml"
    case.write_bytes(EXAMPLE.read_bytes())
    target = case
    if through_link:
        target = tmp_path / "link.toml"
        target.symlink_to(case)
    line = one_line(run_cli(command, case, option, target))
    assert line == (f"ykq-engine: cannot write {target} ({option}): it is the case file this run reads; "
                    "give another file name")
    assert case.read_bytes() == EXAMPLE.read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted({"case.toml", target.name})


def test_a_contact_csv_that_is_a_profile_file_is_refused(tmp_path, data_dir):
    wheel = next((data_dir / "profiles").glob("*.whl"), None) or next((data_dir / "profiles").iterdir())
    copy = tmp_path / wheel.name
    copy.write_bytes(wheel.read_bytes())
    line = one_line(run_cli("contact", copy, "60E1", "--csv", copy))
    assert line == (f"ykq-engine: cannot write {copy} (--csv): it is the wheel profile file this run reads; "
                    "give another file name")
    assert copy.read_bytes() == wheel.read_bytes()


def test_two_options_naming_the_same_file_are_refused(tmp_path):
    out = tmp_path / "r.csv"
    assert one_line(run_cli("sweep", EXAMPLE, "--csv", out, "--coupling-csv", out)) == \
        f"ykq-engine: cannot write {out}: --csv and --coupling-csv name the same file"
    assert not out.exists()


# --- 7. output paths the system refuses --------------------------------------------------------

@pytest.mark.parametrize("command, option", OUTPUTS)
def test_a_file_name_too_long_is_one_line(tmp_path, command, option):
    name = tmp_path / ("a" * 300)
    line = one_line(run_cli(command, EXAMPLE, option, name))
    assert line.startswith(f"ykq-engine: cannot write {str(name)[:40]}") and line.endswith(": File name too long")
    assert len(line) < 300


def test_an_output_folder_without_permission_is_one_line(tmp_path, monkeypatch, capsys):
    """As a normal user a folder without permission makes the stat fail (simulated: the tests
    run as root)."""
    import errno
    real = Path.is_symlink

    def denied(self):
        if "locked" in str(self):
            raise PermissionError(errno.EACCES, "Permission denied", str(self))
        return real(self)
    monkeypatch.setattr(Path, "is_symlink", denied)
    target = tmp_path / "locked" / "r.csv"
    code, out, err = in_process(capsys, "sweep", EXAMPLE, "--csv", target)
    assert (code, out, err) == (2, "", f"ykq-engine: cannot write {target}: permission denied\n")


# --- 10. runs too long for one command line ----------------------------------------------------

def test_the_100000_radius_study_with_a_workbook_is_refused_at_once(tmp_path):
    """``study --vary track.radius_m=100:350:100000 --csv --xlsx`` took 495 s and 3.25 GB."""
    t0 = time.monotonic()
    p = run_cli("study", EXAMPLE, "--vary", "track.radius_m=100:350:100000", "--csv", tmp_path / "s.csv",
                "--xlsx", tmp_path / "s.xlsx")
    assert time.monotonic() - t0 < 15
    assert one_line(p) == ("ykq-engine: --xlsx: the study workbook would hold 400000 rows (study points x enabled "
                           "coupling cases); at most 20000: fewer values, or write --csv (up to 400000 rows)")
    assert list(tmp_path.iterdir()) == []


def test_the_100000_radius_study_with_a_csv_ends_within_30_s(tmp_path):
    """The same study with --csv only: under 30 s on this machine (15 s measured), or stopped
    by the compute budget with one line on a slower one."""
    t0 = time.monotonic()
    p = run_cli("study", EXAMPLE, "--vary", "track.radius_m=100:350:100000", "--csv", tmp_path / "s.csv", timeout=120)
    elapsed = time.monotonic() - t0
    assert elapsed < 30, elapsed
    if p.returncode == 2:
        assert "one run computes for at most" in one_line(p)
        return
    assert p.returncode == 0, p.stderr
    assert p.stderr == f"ykq-engine: CSV written to {tmp_path / 's.csv'}\n"
    with open(tmp_path / "s.csv", newline="") as fh:
        assert sum(1 for _ in fh) == 1 + 4 * 100_000
    assert len(p.stdout.splitlines()) > 4 * 100_000


@pytest.mark.parametrize("vary, message", [
    (["track.radius_m=100:350:1000", "coupling[4].force_kN=0:400:1000"],
     "track.radius_m (1000 values) x coupling[4].force_kN (1000 values): 4000000 rows (study points x enabled "
     "coupling cases); at most 400000: fewer values"),
    (["wagon.pitch_m=4:10:2000"],
     "wagon.pitch_m (2000 values): at most 1000 values of an input solved one value at a time (each takes up to "
     "0.6 s); only the radius and a coupling case's force_kN, bg_m and compression_mm are solved together: "
     "fewer values"),
])
def test_a_study_beyond_the_limits_is_refused_before_it_runs(vary, message):
    """A 1000 x 1000 study took more than 300 s."""
    t0 = time.monotonic()
    p = run_cli("study", EXAMPLE, *[x for v in vary for x in ("--vary", v)])
    assert time.monotonic() - t0 < 15
    assert p.returncode == 2 and p.stdout == ""
    assert f"ykq-engine: --vary: {message}" in p.stderr.splitlines()


def _most_speeds(pitch_m=9.0):
    """The most speeds the ranges allow (R = 3000 m, h = 200 mm, I = 250 mm, 0.1 km/h steps: 3384)
    with 12 coupling cases."""
    case = ykq_engine.paper_case().set("track.overwidening_mm", 0.0).set("track.radius_m", 3000.0) \
        .set("track.cant_mm", 200.0).set("track.cant_deficiency_mm", 250.0).set("speed.step_kmh", 0.1) \
        .set("speed.first_kmh", 0.0).set("wagon.pitch_m", pitch_m)
    return replace(case, couplings=tuple(replace(case.couplings[k % 4], label=f"case {k}") for k in range(12)))


def test_a_sweep_workbook_of_too_many_rows_is_refused_at_once(tmp_path):
    """A case at the most speeds the ranges allow with 12 coupling cases and --xlsx took 62 s."""
    path = tmp_path / "most.toml"
    ykq_engine.save_case(_most_speeds(), path)
    t0 = time.monotonic()
    line = one_line(run_cli("sweep", path, "--xlsx", tmp_path / "m.xlsx"))
    assert time.monotonic() - t0 < 15
    assert line == ("ykq-engine: --xlsx: the workbook would hold 40608 rows (3384 speeds x 12 coupling cases); at "
                    "most 20000: take a larger speed.step_kmh or fewer coupling cases, or write --csv (no limit)")


def test_a_computation_past_the_budget_is_stopped_with_one_line(monkeypatch, capsys, tmp_path):
    """What an equilibrium costs depends on the case (a wheelbase of 2 m: 25-70 times one of
    9 m): any computation still running after COMPUTE_BUDGET_S is stopped."""
    path = tmp_path / "short.toml"
    ykq_engine.save_case(_most_speeds(pitch_m=2.0), path)  # 84 s of computing on this machine
    monkeypatch.setattr(cli_sweep, "COMPUTE_BUDGET_S", 0.5)  # sweep and check
    for command in ("sweep", "check"):
        t0 = time.monotonic()
        code, out, err = in_process(capsys, command, path)
        assert time.monotonic() - t0 < 10
        assert (code, out) == (2, "")
        assert err == ("ykq-engine: stopped after 0.5 s of computing: this case (12 coupling cases; speed.step_kmh = "
                       "0.1, wagon.pitch_m = 2) takes longer than one run may compute; a larger speed.step_kmh or "
                       "fewer coupling cases\n")


def test_a_study_is_judged_by_its_first_steps(monkeypatch, capsys):
    monkeypatch.setattr(cli_study, "COMPUTE_BUDGET_S", 1.0)
    monkeypatch.setattr(cli_study, "PROJECT_AFTER_S", 0.05)
    monkeypatch.setattr(cli_study, "STUDY_CHUNK_POINTS", 2000)
    t0 = time.monotonic()
    code, out, err = in_process(capsys, "study", EXAMPLE, "--vary", "track.radius_m=100:350:20000")
    assert time.monotonic() - t0 < 5
    assert (code, out) == (2, "")
    assert err.startswith("ykq-engine: --vary: track.radius_m (20000 values): this study would compute for about ")
    assert "one run computes for at most 1 s: fewer values" in err and err.count("\n") == 1


class _Terminal(io.StringIO):
    def isatty(self):
        return True


def test_a_long_run_shows_its_progress_on_a_terminal(monkeypatch, tmp_path):
    monkeypatch.setattr(cli_common, "PROGRESS_AFTER_S", 0.0)
    monkeypatch.setattr(cli_study, "STUDY_CHUNK_POINTS", 5000)
    err = _Terminal()
    monkeypatch.setattr(sys, "stderr", err)
    monkeypatch.setattr(sys, "stdout", io.StringIO())
    assert cli.main(["study", str(EXAMPLE), "--vary", "track.radius_m=100:350:2000", "--csv",
                     str(tmp_path / "s.csv")]) == 1  # computed; case (4) fails, as check says
    text = err.getvalue()
    assert "\rykq-engine: study  50 %" in text or "\rykq-engine: study" in text
    assert "\rykq-engine: study 100 %" in text and "\r\x1b[K" in text  # the line is cleared at the end
    assert text.endswith(f"ykq-engine: CSV written to {tmp_path / 's.csv'}\n")


def test_no_progress_when_stderr_is_not_a_terminal(capsys, monkeypatch, tmp_path):
    monkeypatch.setattr(cli_common, "PROGRESS_AFTER_S", 0.0)
    code, out, err = in_process(capsys, "study", EXAMPLE, "--vary", "track.radius_m=100:350:2000", "--csv",
                                tmp_path / "s.csv")
    assert code == 1 and err == f"ykq-engine: CSV written to {tmp_path / 's.csv'}\n"  # case (4) fails


# --- 11. messages ------------------------------------------------------------------------------

def test_a_100000_character_value_is_echoed_shortened(tmp_path):
    f = tmp_path / "long.toml"
    f.write_text(EXAMPLE.read_text().replace('wind_direction = "with_F_cn"', f'wind_direction = "{"x" * 100_000}"', 1))
    line = one_line(run_cli("sweep", f))
    assert len(line) < 300 and "(100002 characters)" in line
    assert line.startswith(f"ykq-engine: {f}: track.wind_direction = 'xxxx")
    assert line.endswith(": must be one of worst, exterior, interior, none, with_F_cn")


def test_a_100000_character_vary_is_echoed_shortened():
    p = run_cli("study", EXAMPLE, "--vary", "track.radius_m=" + "x" * 100_000)
    line = one_line(p)
    assert len(line) < 300 and "characters)" in line and "a swept input is KEY=START:STOP:COUNT" in line


def test_an_unindexed_coupling_key_suggests_the_keys_of_the_cases():
    """``--vary coupling.force_kN=...`` answered "unknown key (did you mean coupling.force_kN?)"."""
    assert one_line(run_cli("study", EXAMPLE, "--vary", "coupling.force_kN=0:400:5")) == (
        "ykq-engine: coupling.force_kN: unknown key: a coupling case's input names its case (did you mean one of "
        "coupling[1].force_kN ... coupling[4].force_kN?)")


def test_an_unindexed_coupling_key_in_the_study_of_a_file_is_suggested_with_its_number(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text(EXAMPLE.read_text().replace('key = "track.radius_m"', 'key = "coupling.force_kN"', 1))
    line = one_line(run_cli("study", f))
    assert "did you mean coupling.force_kN?" not in line
    assert "did you mean coupling[1].force_kN? a coupling case's input names its case" in line


def _study_file(tmp_path, start, stop):
    f = tmp_path / "s.toml"
    f.write_text(EXAMPLE.read_text().replace("start = 100.0", f"start = {start}", 1)
                 .replace("stop = 350.0", f"stop = {stop}", 1))
    return f


def test_a_study_range_of_the_case_file_is_named_as_its_keys(tmp_path):
    """[study] start and stop problems named track.radius_m instead of study.start/stop."""
    f = _study_file(tmp_path, 1.0, 5000.0)
    p = run_cli("study", f)
    assert p.returncode == 2 and p.stdout == ""
    assert p.stderr.splitlines() == [
        f"ykq-engine: {f}: study.start = 1: must be between 100 and 350 m; [study] of the case file sweeps "
        "track.radius_m",
        f"ykq-engine: {f}: study.stop = 5000: must be between 100 and 350 m (Table 1; give track.overwidening_mm for "
        "wider curves, then up to 3000 m); [study] of the case file sweeps track.radius_m"]


@pytest.mark.parametrize("command", ["sweep", "check"])
def test_sweep_and_check_say_what_study_refuses_in_the_case_file(tmp_path, command):
    """sweep accepted a case whose [study] study refused, without a word. [study] is not an
    input of the sweep (docs/study.md: a case whose radius range narrowed keeps its study), so
    they still run, and say it."""
    f = _study_file(tmp_path, 1.0, 350.0)
    p = run_cli(command, f)
    assert p.returncode in (0, 1) and p.stdout
    assert p.stderr == (f"ykq-engine: {f}: study.start = 1: must be between 100 and 350 m; [study] of the case file "
                        "sweeps track.radius_m (ykq-engine study refuses it; this command does not use [study])\n")


def test_a_valid_study_range_runs_with_every_command(tmp_path):
    f = _study_file(tmp_path, 120.0, 300.0)
    for command in ("sweep", "check", "study"):
        p = run_cli(command, f)
        assert p.returncode in (0, 1) and p.stderr == "", p.stderr


@pytest.mark.parametrize("args", [["--help"], ["sweep", "--help"], ["--version"]])
def test_help_to_a_full_standard_output_exits_2(args):
    """``--help >/dev/full`` exited 0."""
    with open("/dev/full", "w") as full:
        p = subprocess.run([sys.executable, "-m", "ykq_engine.cli", *args], stdout=full, stderr=subprocess.PIPE,
                           text=True, timeout=60)
    assert (p.returncode, p.stderr) == (2, "ykq-engine: cannot write to standard output: No space left on device\n")


def test_help_still_prints_and_exits_0():
    p = run_cli("--help")
    assert p.returncode == 0 and p.stdout.startswith("usage: ykq-engine")
