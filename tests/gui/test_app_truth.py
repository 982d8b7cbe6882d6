"""What the window says is true: the name of a case opened under the paper's name, the status
bar's summary after a passing message, derived values of a refused input."""

from pathlib import Path

from PySide6.QtWidgets import QCheckBox, QLineEdit

import ykq_engine
from ykq_engine import problems
from ykq_engine.track import TABLE1_RADIUS_PROBLEM
from ykq_engine.validation import TABLE1_ADVICE
from ykq_gui import labels as L
from ykq_gui.fields import UNKNOWN

from .helpers import type_value, widget

PAPER = ykq_engine.paper_case()
MODIFIED = PAPER.name + " \u2014 modified"


def test_a_file_under_the_papers_name_with_other_inputs_opens_as_modified(window, tmp_path):
    path = tmp_path / "r120.toml"
    ykq_engine.save_case(PAPER.set("track.radius_m", 120.0), path)
    assert window.open_file(path)
    assert window.doc.case.name == MODIFIED and window.doc.case.track.radius_m == 120.0
    assert widget(window, "name", QLineEdit).text() == MODIFIED
    assert window.windowTitle() == f"{MODIFIED} \u2014 r120.toml[*] \u2014 ykq"
    assert not window.doc.modified and not window.isWindowModified()  # the file's inputs, unchanged
    # a file named "... — modified" that holds the paper's inputs is the paper case
    back = tmp_path / "paper.toml"
    ykq_engine.save_case(PAPER.set("name", MODIFIED), back)
    assert window.open_file(back)
    assert window.doc.case == PAPER and not window.doc.modified
    # the bundled example of the paper case is the paper case: its name unmarked
    example = Path(__file__).parents[2] / "examples" / "paper_ks_r150.toml"
    assert window.open_file(example)
    assert window.doc.case.name == PAPER.name and window.windowTitle().startswith(PAPER.name + " \u2014 paper_ks")


def test_the_summary_comes_back_after_export_excel(window, tmp_path, monkeypatch):
    from .test_files import _fake_report
    _fake_report(monkeypatch)
    summary = window.statusBar().currentMessage()
    assert summary.startswith("4 coupling cases, 22 speeds, V_max = 42.186 km/h") and "verdict: FAIL" in summary
    assert window.export_excel(tmp_path / "out.xlsx")
    assert window.statusBar().currentMessage() == f"Exported {tmp_path / 'out.xlsx'}"
    window.statusBar().clearMessage()  # what the 5 s timer of the passing message does
    assert window.statusBar().currentMessage() == summary


def test_a_refused_radius_shows_no_vmax(window, qtbot):
    vmax = widget(window, "derived.vmax_kmh")
    gcs = widget(window, "derived.suspended_mass_t")
    assert vmax.text() == "V_max = 42.186 km/h"
    gcs_text = gcs.text()
    type_value(qtbot, window, "track.radius_m", 90)  # refused: Table 1 starts at 100 m
    assert window.problems and window.problems[0][0] == "track.radius_m"
    assert vmax.text() == f"V_max = {UNKNOWN} km/h"
    assert "track.radius_m = 90" in vmax.toolTip()
    assert gcs.text() == gcs_text  # G_cs does not rest on the radius
    assert widget(window, "derived.clearance_mm").text().split(" = ")[1].startswith(UNKNOWN)  # sigma = 10 + S(R)
    assert window.forms.optionals["track.cant_mm"].spin.text() == UNKNOWN  # eq. (1) of a refused R: none
    type_value(qtbot, window, "track.radius_m", 150)
    assert vmax.text() == "V_max = 42.186 km/h"


def test_the_table_1_advice_at_90_m_comes_from_the_problems_code(window, qtbot):
    """R = 90 m with S from Table 1: the engine's problem has the code BEYOND_TABLE1, and the
    form says what to do (below the radius, at the over-widening, its "from Table 1" box marked,
    the list saying to untick it) from that code, not from the message's words."""
    type_value(qtbot, window, "track.radius_m", 90)
    (p,) = window.problems
    assert p.key == "track.radius_m" and p.value == 90.0 and p.code == problems.BEYOND_TABLE1
    assert widget(window, "track.radius_m.problem").text() == \
        "Below Table 1, which gives the over-widening S from 100 m: see Over-widening S below"
    assert widget(window, "track.overwidening_mm.problem").text() == L.TABLE1_HINT
    assert widget(window, "track.overwidening_mm.auto", QCheckBox).property("invalid") is True
    assert "untick \u201cfrom Table 1\u201d" in window.problems_label.text()
    assert TABLE1_ADVICE not in window.problems_label.text()  # worded as the user acts in the window
    # the code decides: the same words without it are another problem, the code without them is one
    assert not L.beyond_table1(tuple(p)) and L.beyond_table1(p)
    assert L.beyond_table1(problems.Problem("track.radius_m", 400.0, TABLE1_RADIUS_PROBLEM, problems.BEYOND_TABLE1))
    window.forms.mark_problems([tuple(p)])
    assert widget(window, "track.overwidening_mm.problem").text() == ""
    window.forms.mark_problems(window.problems)
    assert widget(window, "track.overwidening_mm.problem").text() == L.TABLE1_HINT
    type_value(qtbot, window, "track.radius_m", 150)
    assert not window.problems and widget(window, "track.radius_m.problem").text() == ""


def test_a_60_m_siding_once_the_over_widening_is_given(window, qtbot):
    """R = 60 m with S from Table 1: refused, the message says to untick "from Table 1"; with
    S = 30 mm entered the case is computed (V_max = sqrt(60/11.8 x 95) = 21.978 km/h)."""
    from PySide6.QtWidgets import QCheckBox
    radius = type_value(qtbot, window, "track.radius_m", 60)
    assert radius.value() == 60.0  # the widget goes down to 50 m
    assert window.problems and window.problems[0][0] == "track.radius_m"
    row = widget(window, "track.radius_m.problem")
    assert row.text() == "Below Table 1, which gives the over-widening S from 100 m: see Over-widening S below"
    assert "untick \u201cfrom Table 1\u201d" in window.problems_label.text()
    widget(window, "track.overwidening_mm.auto", QCheckBox).setChecked(False)
    assert window.wait_for_result()
    type_value(qtbot, window, "track.overwidening_mm", 30)
    assert not window.problems and window.result.case.track.radius_m == 60.0
    assert widget(window, "derived.vmax_kmh").text() == "V_max = 21.978 km/h"
    assert window.verdict.cases[3].verdict == "fail"
    type_value(qtbot, window, "track.radius_m", 49)  # below 50 m: refused with the range
    assert window.problems[0][2] == "must be between 50 and 3000 m"
