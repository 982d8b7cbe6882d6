"""The PDF report (``ykq_gui.pdf_report``): read back with pypdf (its pages, their size, the text
a reader finds in them), from the command line ``ykq-engine report`` (exit codes, refusals, a
run without a display) and from File > Export PDF report."""

import os
import re
import signal
import subprocess
import sys
import unicodedata
from pathlib import Path

import pypdf  # a test dependency (pyproject [test])
import pytest
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QFileDialog, QMessageBox

import ykq_engine
from ykq_engine import cli
from ykq_gui import pdf_report

ROOT = Path(__file__).parents[2]
EXAMPLE = ROOT / "examples" / "paper_ks_r150.toml"
A4_PT = (595.276, 841.890)  # 210 x 297 mm in PDF points (Qt rounds them to whole points)


def report(args) -> int:
    """``ykq-engine ARGS`` in this process with the console script's PDF writer. The launcher
    installs its Ctrl-C handling when imported (and the command line then ignores Ctrl-C at its
    end, which child processes would inherit): the test process's handler is put back. The
    subprocess tests run the console script itself."""
    before = signal.getsignal(signal.SIGINT)
    try:
        import ykq_launch
        return cli.main([str(a) for a in args], pdf_writer=ykq_launch._write_pdf)
    finally:
        signal.signal(signal.SIGINT, before)


def pdf_text(path) -> tuple[int, list[str]]:
    """(page count, each page's text with its whitespace as single spaces and ligatures undone)."""
    reader = pypdf.PdfReader(str(path))
    pages = []
    for page in reader.pages:
        text = unicodedata.normalize("NFKC", page.extract_text())
        pages.append(re.sub(r"\s+", " ", text))
    return len(reader.pages), pages


def expected_lines(case):
    """'(n) label VERDICT' of every coupling case: the summary table of the first page."""
    v = ykq_engine.assess(ykq_engine.sweep(case))
    word = {"pass": "PASS", "fail": "FAIL", "not assessable": "not assessable"}
    return v, [f"({c.number}) {c.label} {word[c.verdict]}" for c in v.cases]


def test_the_paper_case_report_holds_the_case_and_every_verdict(tmp_path, capsys):
    out = tmp_path / "out.pdf"
    code = report(["report", str(EXAMPLE), "--pdf", str(out)])
    err = capsys.readouterr().err
    assert code == 0, err
    assert err.strip() == f"ykq-engine: PDF report written to {out}"
    n, pages = pdf_text(out)
    case = ykq_engine.load_case(EXAMPLE)
    assert n >= 4  # title, verdict, diagrams, inputs (6 pages for the paper case)
    reader = pypdf.PdfReader(str(out))
    for page in reader.pages:  # A4 portrait, to 0.5 pt (0.18 mm)
        box = page.mediabox
        assert float(box.width) == pytest.approx(A4_PT[0], abs=0.5)
        assert float(box.height) == pytest.approx(A4_PT[1], abs=0.5)
    every = " ".join(pages)
    assert case.name in pages[0]
    verdict, lines = expected_lines(case)
    for line in lines:
        assert line in pages[0], line
    assert "Verdict: FAIL — 3 of 4 coupling cases pass" in pages[0]
    assert "Prepared" in pages[0] and "Checked" in pages[0] and "Approved" in pages[0]
    assert "limiting twist" not in every and "twist.enabled" in every  # no twist: its inputs only
    # case (4): Y/Q 0.876 at V_max 42.19 km/h, rear end angled, margin 0.8 - 0.876 = -0.076 exceeded
    assert "(4) maximum initial screw tightening: FAIL" in every
    assert re.search(r"Y/Q limit Y/Q flange 0\.876 42\.19 axle 2 interior wheel secant paper's rule rear end "
                     r"angled empty 0\.800 -0\.076 EXCEEDED", every), every[:4000]
    # the notes: the EN 14363 radius rule and the masses
    assert "EN 14363 gives the Y/Q limit 0.8 for curves of R >= 250 m only" in every
    assert "masses disagree" in every
    # the inputs with their units and where they come from
    assert "Curve radius R track.radius_m 150 m case file" in every
    assert "Cant h track.cant_mm 50.0 mm derived: eq. (1)" in every
    # the diagrams' texts are the plots' own
    assert "Nadal 1.200" in every and "Y/Q limit 0.800" in every
    for k, page in enumerate(pages, 1):
        assert f"page {k} of {n}" in page


def test_a_file_that_leaves_inputs_out_says_which_are_defaults(tmp_path, capsys):
    case_file = tmp_path / "short.toml"
    case_file.write_text('name = "short case"\n[track]\nradius_m = 250.0\n', encoding="utf-8")
    out = tmp_path / "short.pdf"
    assert report(["report", str(case_file), "--pdf", str(out)]) == 0, capsys.readouterr().err
    _, pages = pdf_text(out)
    every = " ".join(pages)
    assert "Curve radius R track.radius_m 250 m case file" in every
    assert "Tare wagon.tare_t 13.2 t default (not in the file)" in every
    assert "R = 250 m is within the EN 14363 range of the Y/Q limit" in every


def test_a_loaded_wagon_has_the_diagrams_of_both_load_states(tmp_path):
    case = ykq_engine.paper_case().set("wagon.payload_t", 20.0)
    result = ykq_engine.sweep(case)
    out = pdf_report.write_pdf(result, tmp_path / "loaded.pdf")
    _, pages = pdf_text(out)
    every = " ".join(pages)
    assert "load states empty wagon and loaded wagon (payload 20 t)" in every
    assert "Guiding force Y1 on axle 1 against V — empty wagon" in every
    assert "Guiding force Y1 on axle 1 against V — loaded wagon" in every
    verdict, lines = expected_lines(case)
    for line in lines:
        assert line in pages[0], line


def test_a_bad_case_file_exits_2_with_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(EXAMPLE.read_text(encoding="utf-8").replace("radius_m = 150.0", "radius_m = -150.0"),
                   encoding="utf-8")
    out = tmp_path / "out.pdf"
    assert report(["report", str(bad), "--pdf", str(out)]) == 2
    err = capsys.readouterr().err.splitlines()
    assert err == [f"ykq-engine: {bad}: track.radius_m = -150: must be between 100 and 350 m"]
    assert not out.exists()


def test_an_output_that_is_the_input_is_refused(tmp_path, capsys):
    case_file = tmp_path / "case.toml"
    case_file.write_bytes(EXAMPLE.read_bytes())
    assert report(["report", str(case_file), "--pdf", str(case_file)]) == 2
    err = capsys.readouterr().err
    assert "it is the case file this run reads" in err and len(err.splitlines()) == 1
    assert case_file.read_bytes() == EXAMPLE.read_bytes()


@pytest.mark.parametrize("args, words", [
    (["report", str(EXAMPLE)], "the following arguments are required: --pdf"),
    (["report", str(EXAMPLE), "--pdf", "-"], "--pdf needs a file name"),
])
def test_a_missing_or_unusable_pdf_option_exits_2(args, words, capsys):
    with pytest.raises(SystemExit) as exc:
        code = report(args)
        raise SystemExit(code)
    assert exc.value.code == 2
    assert words in capsys.readouterr().err


def test_the_engine_alone_refuses_report_with_a_message(tmp_path, capsys):
    """``python -m ykq_engine.cli report``: the engine has no PDF writer (it imports no Qt)."""
    assert cli.main(["report", str(EXAMPLE), "--pdf", str(tmp_path / "x.pdf")]) == 2
    assert "application's PDF writer" in capsys.readouterr().err
    assert not (tmp_path / "x.pdf").exists()


@pytest.mark.parametrize("args, start", [(["--help"], "report write a PDF report of a case file"),
                                         (["report", "--help"], "write a PDF report of a case file")])
def test_help_lists_report_and_its_exit_codes(args, start):
    env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
    p = subprocess.run([sys.executable, "-c", "import sys, ykq_launch; sys.exit(ykq_launch.engine())", *args],
                       capture_output=True, text=True, env=env, timeout=60)
    assert p.returncode == 0
    text = re.sub(r"\s+", " ", p.stdout)
    assert start in text
    assert "exit 0 written, 2 bad input or the file cannot be written" in text


def test_the_console_script_writes_the_report_without_a_display(tmp_path):
    """No DISPLAY, no WAYLAND_DISPLAY, no QT_QPA_PLATFORM: Qt runs offscreen by itself."""
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM")}
    env["PYTHONPATH"] = str(ROOT / "src")
    out = tmp_path / "report.pdf"
    p = subprocess.run([sys.executable, "-c", "import sys, ykq_launch; sys.exit(ykq_launch.engine())",
                        "report", str(EXAMPLE), "--pdf", str(out)], capture_output=True, text=True, env=env,
                       timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stderr == f"ykq-engine: PDF report written to {out}\n"  # no Qt warning
    assert out.read_bytes().startswith(b"%PDF-")


def test_a_read_only_target_is_refused_and_kept(tmp_path, capsys):
    out = tmp_path / "old.pdf"
    out.write_bytes(b"old")
    out.chmod(0o444)
    assert report(["report", str(EXAMPLE), "--pdf", str(out)]) == 2
    assert "read-only" in capsys.readouterr().err
    assert out.read_bytes() == b"old"


# --- the application's File menu -------------------------------------------------------------

def test_file_menu_export_pdf_writes_the_report(window, tmp_path, monkeypatch):
    action = window.findChild(QAction, "action.export_pdf")
    file_menu = window.menuBar().actions()[0].menu()
    names = [a.objectName() for a in file_menu.actions()]
    assert names.index("action.export_pdf") == names.index("action.export_excel") + 1
    target = tmp_path / "from-menu"  # no suffix typed: .pdf added
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *a, **k: (str(target), "PDF document (*.pdf)"))
    action.trigger()
    written = tmp_path / "from-menu.pdf"
    assert written.is_file()
    assert window.statusBar().currentMessage() == f"Exported {written}"
    n, pages = pdf_text(written)
    assert n > 1 and window.doc.case.name in pages[0]
    _, lines = expected_lines(window.doc.case)
    for line in lines:
        assert line in pages[0], line
    assert "(unsaved case)" in pages[0]


def test_export_pdf_of_an_edited_file_says_so(window, tmp_path, qtbot):
    from .helpers import type_value
    path = tmp_path / "r180.toml"
    ykq_engine.save_case(ykq_engine.paper_case().set("track.radius_m", 180.0), path)
    assert window.open_file(path)
    type_value(qtbot, window, "track.radius_m", 200)
    assert window.export_pdf(tmp_path / "r200.pdf")
    _, pages = pdf_text(tmp_path / "r200.pdf")
    every = " ".join(pages)
    assert "edited since it was saved" in pages[0]
    assert "Curve radius R track.radius_m 200 m entered" in every


def test_export_pdf_refuses_a_stale_result(window, tmp_path, qtbot, monkeypatch):
    from .helpers import type_value
    warnings = []
    monkeypatch.setattr(QMessageBox, "warning", lambda *a, **k: warnings.append(a[2]))
    type_value(qtbot, window, "wagon.tare_t", 2)  # invalid: the plots keep the last valid result
    assert window.export_pdf(tmp_path / "x.pdf") is False
    assert not (tmp_path / "x.pdf").exists() and len(warnings) == 1


def test_export_pdf_to_a_read_only_file_says_why_and_keeps_it(window, tmp_path, monkeypatch):
    errors = []
    monkeypatch.setattr(QMessageBox, "critical", lambda *a, **k: errors.append(a[2]))
    target = tmp_path / "old.pdf"
    target.write_bytes(b"old")
    target.chmod(0o444)
    assert window.export_pdf(target) is False
    assert errors == [f"cannot write {target}: the file is read-only (make it writable first)"]
    assert target.read_bytes() == b"old"


def test_the_twisted_track_report(tmp_path, capsys):
    # the paper wagon at R = 150 m on EN 14363's test twist of its 9 m wheelbase (4.222 per mille,
    # k_t = 2.25 kN/per mille: dQ_t = 9.5 kN): case (4)'s twisted-track Y/Q 1.249 exceeds Nadal's
    # 1.200 (margin -0.049), its limiting twist 3.80 per mille
    case_file = tmp_path / "twist.toml"
    case_file.write_text(EXAMPLE.read_text(encoding="utf-8") + "\n[twist]\nenabled = true\n", encoding="utf-8")
    out = tmp_path / "twist.pdf"
    assert report(["report", str(case_file), "--pdf", str(out)]) == 0, capsys.readouterr().err
    case = ykq_engine.load_case(case_file)
    v = ykq_engine.assess(ykq_engine.sweep(case))
    c4 = v.cases[3]
    yq_t = next(k for k in c4.checks if k.name == "Y/Q twist")
    assert yq_t.value == pytest.approx(1.249, abs=5e-4)
    assert c4.limiting_twist.yq_per_mille == pytest.approx(3.80, abs=0.005)
    _, pages = pdf_text(out)
    every = " ".join(pages)
    # the first page: the twisted track beside each case's worst Y/Q
    assert f"Y/Q flange {yq_t.value:.3f}; limiting twist {c4.limiting_twist.per_mille:.3f} ‰" in pages[0]
    # 3.7997 ‰ (3.800; the search's tolerance, 0.005 kN of dQ_t, is 0.002 ‰)
    assert "Y/Q flange 1.249; limiting twist 3.800 ‰" in pages[0]
    assert "twist 4.222 ‰, ΔQ_t = 9.500 kN on axle 1 exterior and axle 2 interior" in pages[0]
    # its own page: what it rests on, per case Y/Q, dQ/Q0, limits, margins, limiting twists
    page = next(p for p in pages if p.startswith("Twisted track Twisted track: twist 4.222 ‰ (EN 14363's test twist"))
    assert "k_t = 2.250 kN/ ‰ (twist.stiffness_kN_per_mille = 2.25 kN/‰); dQ_t = 9.500 kN" in page
    assert "Y/Q 1.200 (Nadal with the flange angle in use (twist.yq_limit empty))" in page
    un = next(k for k in c4.checks if k.name == "dQ/Q0 twist")
    lt = c4.limiting_twist
    row = (f"(4) maximum initial screw tightening {yq_t.value:.3f} {yq_t.speed_kmh:.2f} axle 2 interior wheel, "
           f"rear end angled {yq_t.limit:.3f} {yq_t.margin:.3f} {un.value:.3f} {un.limit:.3f} +{un.margin:.3f} "
           f"{lt.yq_per_mille:.3f} {lt.unloading_per_mille:.3f} EXCEEDED")
    assert row in page
    assert ("(4) maximum initial screw tightening 1.249 42.19 axle 2 interior wheel, rear end angled 1.200 -0.049 "
            "0.300 0.600 +0.300 3.800 9.957 EXCEEDED") in page
    assert "verdict: FAIL (3 of 4 coupling cases pass); the twisted track exceeds its limits in (4)" in page
    assert "Dotted: the flanging wheel's Y/Q on twisted track" in every
    # the verdict table holds the twisted-track checks too
    assert re.search(r"Y/Q twist Y/Q flange 1\.249 42\.19 axle 2 interior wheel twisted track paper's rule rear end "
                     r"angled empty 1\.200 -0\.049 EXCEEDED", every)
    # the inputs: every twisted-track input, an empty one with what it stands for
    for key in ykq_engine.FIELDS:
        if key.startswith("twist."):
            assert key in every, key
    assert re.search(r"twist\.twist_per_mille 4\.222 ‰ derived: EN 14363 g_lim \(T1\)", every)
    # twist 8 per mille: the twisted track governs every case ((1) 1.129 / 1.2 beats 0.70 / 0.8)
    case_file.write_text(EXAMPLE.read_text(encoding="utf-8") + "\n[twist]\nenabled = true\ntwist_per_mille = 8.0\n",
                         encoding="utf-8")
    assert report(["report", str(case_file), "--pdf", str(out)]) == 0
    every = " ".join(pdf_text(out)[1])
    assert "verdict: FAIL (1 of 4 coupling cases pass); the twisted track governs; the twisted track exceeds its " \
           "limits in (2), (3), (4)" in every
    assert re.search(r"\(1\) without buffing/draw- gear moment 1\.129 .* 8\.426 9\.957 pass governs", every)
