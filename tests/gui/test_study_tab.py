"""The Study tab (ykq_gui.study_tab, docs/study.md): the engine's study numbers on screen, the
settings edited through the document (undo, file), Cancel that keeps the window responsive and
the previous result, refusals with the engine's message, and the study workbook export."""

import time

import numpy as np
import openpyxl
import pytest
from PySide6.QtCore import QPointF, Qt, QTimer
from PySide6.QtWidgets import QMessageBox

import ykq_engine
from ykq_engine.studies.maps import MAP_RADII, MAP_SPEEDS, case_admissible
from ykq_engine.studies.run import run_study
from ykq_engine.studies.study import numeric_keys, settings_study
from ykq_gui import study_plots, study_tab

from .helpers import shown_study, widget


def _type(qtbot, spin, text):
    spin.setFocus()
    spin.lineEdit().selectAll()
    qtbot.keyClicks(spin.lineEdit(), text)
    qtbot.keyClick(spin.lineEdit(), Qt.Key_Return)


def test_a_radius_study_shows_the_engine_numbers_the_crossings_and_the_heat_map(window, qtbot, tmp_path):
    window.doc.edit("wagon.pitch_m", 4.0)
    window.doc.edit("method.coupling_model", "front_end")  # the paper's sign: docs/study.md's example
    window.doc.edit("study.count", 26)
    tab = shown_study(window, qtbot)
    direct = run_study(settings_study(window.doc.case))
    assert tab.result.study.case == window.doc.case
    for shown, engine in zip(tab.result.cases, direct.cases, strict=True):
        np.testing.assert_allclose(shown.YQ_flange, engine.YQ_flange, rtol=0, atol=1e-12)
    # the crossing of docs/study.md (a = 4 m, 26 radii), labelled in the status and on the plot
    text = "(4) maximum initial screw tightening: Y/Q flange exceeds 0.8 (Y/Q limit) above R = 313 m"
    assert text in [c.text for c in direct.crossings]
    assert text in tab.status.text()
    labels = [i.toPlainText() for i in tab.line_plot.getPlotItem().items if hasattr(i, "toPlainText")]
    assert "(4) exceeds 0.8 above R = 313 m" in labels
    lines = [i for i in tab.line_plot.getPlotItem().listDataItems() if i.name()]
    assert [i.name() for i in lines] == [f"({c.number}) {c.label}" for c in direct.cases]
    x, y = lines[3].getData()
    np.testing.assert_array_equal(x, direct.values[0])
    np.testing.assert_allclose(y, direct.cases[3].YQ_flange, rtol=0, atol=1e-12)
    # the other quantities: |sum Y| with Prud'homme's limit and its crossings, Y1 without a limit
    tab.quantity.setCurrentIndex(tab.quantity.findData("SumY_abs_kN"))
    lines = [i for i in tab.line_plot.getPlotItem().listDataItems() if i.name()]
    np.testing.assert_allclose(lines[2].getData()[1], direct.cases[2].SumY_abs_kN, rtol=0, atol=1e-12)
    labels = [i.toPlainText() for i in tab.line_plot.getPlotItem().items if hasattr(i, "toPlainText")]
    assert "Prud'homme 32.87 kN" in labels  # 0.85 (10 + 2 x 43/3) kN
    assert "(4) exceeds 32.87 kN above R = 148 m" in labels
    assert not any("Y/Q limit" in t for t in labels)
    tab.quantity.setCurrentIndex(tab.quantity.findData("Y1_kN"))
    lines = [i for i in tab.line_plot.getPlotItem().listDataItems() if i.name()]
    np.testing.assert_allclose(lines[0].getData()[1], direct.cases[0].Y1_kN, rtol=0, atol=1e-12)
    assert tab.line_plot.getPlotItem().getAxis("left").labelText.startswith("Y\u2081 [kN]")
    tab.quantity.setCurrentIndex(0)
    # heat map: R 100-350 m (the study's radii) x 0..V_max, case (4), the limit as contour
    assert tab.map.YQ_flange.shape == (4, MAP_RADII, MAP_SPEEDS)
    assert (tab.map.radius_m[0], tab.map.radius_m[-1]) == (100.0, 350.0)
    assert tab.map_case.currentText() == "(4) maximum initial screw tightening"
    assert tab.contour_level == 0.8
    grid = ykq_engine.sweep_grid(window.doc.case, tab.map.radius_m, tab.map.speed_kmh)
    shown = tab.image.image
    own = case_admissible(grid, 3)  # case (4)'s own points, not those of every case
    np.testing.assert_array_equal(np.isfinite(shown), own)
    # (a point blanked for case (4) only where case (4) itself has no state: tests/test_study.py)
    np.testing.assert_allclose(shown[own], grid.YQ_flange[3][own], rtol=0, atol=1e-12)
    # the limit contour: at R = 313 m and above, low speeds (docs/study.md), drawn from the grid
    cx, cy = tab.contour.getData()
    assert cx.size > 10 and 300.0 < float(np.min(cx)) < 320.0 and float(np.min(cy)) < 5.0
    # hover read-out: the value of the nearest grid point, or why there is none
    vb = tab.map_plot.getPlotItem().vb
    i, j = 80, 20
    r, v = tab.map.radius_m[i], tab.map.speed_kmh[j]
    tab.heat_map._hover(vb.mapViewToScene(QPointF(r, v)))
    assert tab.readout.text() == f"R = {r:.1f} m, V = {v:.1f} km/h: Y/Q flange {grid.YQ_flange[3, i, j]:.3f}"
    tab.heat_map._hover(vb.mapViewToScene(QPointF(120.0, tab.map.speed_kmh[-5])))
    assert "beyond V_max = " in tab.readout.text()
    window.grab().save(str(tmp_path / "study.png"))


def test_the_settings_are_inputs_of_the_document_undoable_and_saved(window, qtbot, tmp_path, monkeypatch):
    tab = shown_study(window, qtbot)
    combo = widget(window, "study.key")
    keys = [combo.itemData(i) for i in range(combo.count())]
    assert keys == numeric_keys(window.doc.case)
    assert combo.currentData() == "track.radius_m"
    i = combo.findData("coupling[4].force_kN")
    with qtbot.waitSignal(tab.finished, timeout=30000):
        combo.setCurrentIndex(i)
        combo.activated.emit(i)  # as a user's choice
    st = window.doc.case.study
    # the new key with its default range (F_TLC = 200 kN of the paper's case (4), +-50 %), one undo step
    assert (st.key, st.start, st.stop, st.count) == ("coupling[4].force_kN", 100.0, 300.0, 51)
    assert widget(window, "study.start").suffix() == " kN"
    assert tab.result.study.axes[0].key == "coupling[4].force_kN"
    assert window.doc.case.name.endswith("(paper, Table 4)")  # a study is not a change of inputs
    with qtbot.waitSignal(tab.finished, timeout=30000):
        _type(qtbot, widget(window, "study.stop"), "400")
    assert window.doc.case.study.stop == 400.0 and tab.result.study.axes[0].stop == 400.0
    path = tmp_path / "s.toml"
    assert window.save_as(path)
    assert ykq_engine.load_case(path).study == window.doc.case.study
    window.doc.undo_stack.undo()
    window.doc.undo_stack.undo()
    assert window.doc.case.study == ykq_engine.StudySettings()
    assert combo.currentData() == "track.radius_m" and widget(window, "study.start").value() == 100.0
    asked = []
    monkeypatch.setattr(QMessageBox, "question",
                        staticmethod(lambda *a, **k: asked.append(a[2]) or QMessageBox.Discard))
    assert window.open_file(path)
    assert len(asked) == 1  # the undone study edits are changes: save them?
    assert combo.currentData() == "coupling[4].force_kN" and widget(window, "study.stop").value() == 400.0


def test_cancel_keeps_the_window_responsive_and_the_previous_result(window, qtbot, monkeypatch):
    tab = shown_study(window, qtbot)
    previous = tab.result
    previous_yq = previous.cases[3].YQ_flange.copy()
    tab.live.setChecked(False)
    # a looped input: one vectorised solve per value, about 6 ms each: 30 s for 5000 values
    window.doc.push(window.doc.case.set("study.key", "wagon.pitch_m").set("study.start", 4.0)
                    .set("study.stop", 10.0).set("study.count", 5000), "long study")
    assert not tab.busy  # not live: the edit only marks the result stale
    assert "The case has changed since this study" in tab.status.text()
    t0 = time.perf_counter()
    tab.run()
    assert tab.busy
    qtbot.waitUntil(lambda: tab.progress.isVisible(), timeout=5000)
    assert time.perf_counter() - t0 >= 0.45  # shown only for a study still running after 0.5 s
    assert tab.cancel_button.isVisible()
    # the window goes on while the study runs: a 10 ms timer fires while the study is still
    # running (between its slices), and edits go through (how long a slice takes is measured by
    # benchmarks/bench_gui.py and bench_study.py, not here)
    fired = []
    QTimer.singleShot(10, lambda: fired.append(tab.busy))
    qtbot.waitUntil(lambda: bool(fired), timeout=5000)
    assert fired == [True]
    assert window.doc.edit("track.cant_deficiency_mm", 80.0)
    assert window.wait_for_result() and window.result.case == window.doc.case
    assert tab.busy  # not live: the running study goes on with the case it started from
    qtbot.waitUntil(lambda: tab.progress.value() > 0, timeout=5000)
    assert tab.progress.value() < tab.progress.maximum() == 5000 + 10  # the study's values, then 10 map steps
    with qtbot.waitSignal(tab.finished, timeout=2000):
        tab.cancel_button.click()
    assert not tab.busy and not tab.progress.isVisible() and not tab.cancel_button.isVisible()
    assert tab.result is previous
    np.testing.assert_array_equal(tab.result.cases[3].YQ_flange, previous_yq)
    assert tab.status.text() == "Study cancelled; the previous result is kept."
    # nothing runs on after the cancel
    ticks = tab.progress.value()
    qtbot.wait(200)
    assert tab.progress.value() == ticks and not tab.runner._timer.isActive()


def test_a_bad_study_is_refused_with_the_engine_message_and_the_sweep_goes_on(window, qtbot):
    tab = shown_study(window, qtbot)
    previous = tab.result
    ends = []
    tab.finished.connect(lambda: ends.append(1))
    with qtbot.waitSignal(tab.finished, timeout=30000):
        _type(qtbot, widget(window, "study.start"), "50")  # kept as typed; the engine judges it
    qtbot.wait(20)
    assert ends == [1]  # refused by the engine's study check: one end
    assert window.doc.case.study.start == 50.0
    assert tab.result is previous
    assert tab.status.text() == ("Study refused: track.radius_m = 50: start: must be between 100 and 350 m "
                                 "(Table 1; give track.overwidening_mm for tighter curves, then from 50 m); "
                                 "the previous result is kept.")
    start = widget(window, "study.start")
    assert start.property("invalid") is True and "must be between 100 and 350 m" in start.toolTip()
    assert not widget(window, "study.stop").property("invalid")
    with qtbot.waitSignal(tab.finished, timeout=30000):
        _type(qtbot, widget(window, "study.start"), "abc")
    qtbot.wait(20)
    assert ends == [1, 1]  # refused before it starts: one end
    assert "Study refused: study.start = 'abc': must be a number" in tab.status.text()
    assert widget(window, "study.start").property("invalid") is True
    # the case's sweep is not touched by its study settings
    assert window.wait_for_result() and not window.problems and window.result.case == window.doc.case
    with qtbot.waitSignal(tab.finished, timeout=30000):
        _type(qtbot, widget(window, "study.start"), "120")
    assert widget(window, "study.start").property("invalid") is False
    assert tab.result.study.axes[0].start == 120.0


def test_a_hidden_tab_runs_nothing_and_catches_up_when_shown(window, qtbot):
    tab = window.study
    assert window.views.currentIndex() == 0 and tab.result is None
    window.doc.edit("wagon.pitch_m", 5.0)
    qtbot.wait(50)
    assert not tab.busy and tab.result is None
    tab = shown_study(window, qtbot)
    assert tab.result.study.case == window.doc.case
    # shown and live: an edit runs it again on the new case
    with qtbot.waitSignal(tab.finished, timeout=30000):
        window.doc.edit("wagon.pitch_m", 6.0)
    assert tab.result.study.case.wagon.pitch_m == 6.0


def test_export_study_workbook(window, qtbot, tmp_path, monkeypatch):
    warned = []
    monkeypatch.setattr(QMessageBox, "warning", staticmethod(lambda *a: warned.append(a[2]) or QMessageBox.Ok))
    assert not window.exports.export_study(tmp_path / "none.xlsx")  # no study yet
    assert "no result of this case" in warned[0] and not (tmp_path / "none.xlsx").exists()
    tab = shown_study(window, qtbot)
    out = tmp_path / "study.xlsx"
    assert window.exports.export_study(out)
    wb = openpyxl.load_workbook(out)
    assert "Study" in wb.sheetnames and "Inputs" in wb.sheetnames
    ws = wb["Study"]
    found = [row for row in ws.iter_rows(values_only=True) if row and row[0] == 150.0]
    assert found, "the 150 m row of the chart table"
    r150 = list(tab.result.values[0]).index(150.0)
    assert found[0][1] == pytest.approx(float(tab.result.cases[0].YQ_flange[r150]), abs=1e-12)


def test_the_map_falls_back_when_the_case_cannot_take_its_radii(window, qtbot, monkeypatch):
    # a study over a non-radius input: the heat map over Table 1's radii at the base case
    window.doc.push(window.doc.case.set("study.key", "wagon.pitch_m").set("study.start", 6.0)
                    .set("study.stop", 10.0).set("study.count", 3), "pitch study")
    tab = shown_study(window, qtbot)
    assert tab.result.study.axes[0].key == "wagon.pitch_m"
    assert (tab.map.radius_m[0], tab.map.radius_m[-1]) == (100.0, 350.0)
    assert tab.line_plot.getPlotItem().getAxis("bottom").labelText.startswith("Wheelbase a")
    monkeypatch.setattr(study_tab, "heat_map_axes", lambda study: (np.array([50.0, 60.0]), np.array([0.0, 10.0])))
    with qtbot.waitSignal(tab.finished, timeout=30000):
        tab.run()
    assert tab.map is None and tab.result.study.axes[0].key == "wagon.pitch_m"
    assert "No heat map: track.radius_m = 50: start: must be between 100 and 350 m" in tab.status.text()


def test_the_limit_contour_follows_the_level_and_leaves_blanks_alone():
    radii, speeds = np.linspace(100.0, 190.0, 10), np.linspace(0.0, 9.0, 10)
    data = np.add.outer(np.arange(10.0), np.arange(10.0))  # i + j: the level 7.5 is a straight line
    data[0:3, 4:7] = np.nan  # a blank on the line
    x, y = study_plots.limit_contour(data, 7.5, radii, speeds)
    i, j = (x - 100.0) / 10.0, y  # back to grid indices
    np.testing.assert_allclose(i + j, 7.5, atol=1e-12)
    # no segment in a cell with a blank corner: none with i < 3 and 3 < j < 7
    assert x.size > 0 and not np.any((i < 3.0) & (j > 3.0) & (j < 7.0))
    full_x, _ = study_plots.limit_contour(np.add.outer(np.arange(10.0), np.arange(10.0)), 7.5, radii, speeds)
    assert full_x.size > x.size
    # nothing at all: no line
    assert study_plots.limit_contour(np.full((4, 4), np.nan), 0.8, radii[:4], speeds[:4])[0].size == 0


def test_a_range_above_the_limit_everywhere_says_so(window, qtbot):
    window.doc.push(window.doc.case.set("wagon.pitch_m", 4.0).set("study.start", 320.0).set("study.stop", 350.0)
                    .set("study.count", 4), "above the limit")
    tab = shown_study(window, qtbot)
    assert ("(4) maximum initial screw tightening: Y/Q flange exceeds 0.8 (Y/Q limit) over the whole range "
            "R = 320 \u2026 350 m") in tab.status.text()
    assert "No limit" not in tab.status.text()


def test_a_refusal_stops_a_running_study_and_an_old_result_says_so(window, qtbot, monkeypatch, tmp_path):
    tab = shown_study(window, qtbot)
    tab.live.setChecked(False)
    window.doc.push(window.doc.case.set("study.key", "wagon.pitch_m").set("study.start", 4.0)
                    .set("study.stop", 10.0).set("study.count", 5000), "long study")
    tab.run()
    assert tab.busy
    tab.live.setChecked(True)
    with qtbot.waitSignal(tab.finished, timeout=5000):
        _type(qtbot, widget(window, "study.start"), "abc")
    assert not tab.busy and not tab.progress.isVisible()
    qtbot.wait(300)  # nothing overwrites the refusal
    assert tab.status.text().startswith("Study refused: study.start = 'abc': must be a number")
    # a study that ends after the case changed: the result says it is older than the case
    tab.live.setChecked(False)
    window.doc.push(window.doc.case.set("study.start", 4.0).set("study.count", 120), "shorter")
    with qtbot.waitSignal(tab.finished, timeout=30000):
        tab.run()
        window.doc.edit("track.cant_deficiency_mm", 80.0)
    assert tab.result.study.case != window.doc.case
    assert tab.status.text().startswith("The case has changed since this study: Run to update it.")
    warned = []  # and it is not exported as the case's
    monkeypatch.setattr(QMessageBox, "warning", staticmethod(lambda *a: warned.append(a[2]) or QMessageBox.Ok))
    assert not window.exports.export_study(tmp_path / "old.xlsx")
    assert "no result of this case" in warned[0] and not (tmp_path / "old.xlsx").exists()


def test_inputs_without_effect_are_marked_and_the_note_says_why(window, qtbot):
    tab = shown_study(window, qtbot)
    combo = widget(window, "study.key")
    i = combo.findData("coupling[1].force_kN")
    assert combo.itemText(i).endswith("\u2014 no effect here")
    assert "BG = 0" in combo.itemData(i, Qt.ToolTipRole)
    assert not combo.itemText(combo.findData("coupling[4].force_kN")).endswith("no effect here")
    with qtbot.waitSignal(tab.finished, timeout=30000):
        combo.setCurrentIndex(i)
        combo.activated.emit(i)
    assert ("coupling[1].force_kN has no effect on this case: coupling case (1) has BG = 0: M_TLC = BG F_TLC = 0 "
            "whatever F_TLC (eq. 19).") in tab.status.text()
    assert float(np.ptp(tab.result.cases[0].YQ_flange)) == 0.0


def test_typed_study_values_are_committed_before_save_and_steps_merge(window, qtbot, tmp_path):
    tab = shown_study(window, qtbot)
    stop = widget(window, "study.stop")
    stop.setFocus()
    stop.lineEdit().selectAll()
    qtbot.keyClicks(stop.lineEdit(), "340")  # no Enter
    assert window.save_as(tmp_path / "typed.toml")
    assert ykq_engine.load_case(tmp_path / "typed.toml").study.stop == 340.0
    before = window.doc.undo_stack.count()
    tab.count.stepBy(1)
    tab.count.stepBy(1)
    tab.count.stepBy(1)
    assert window.doc.case.study.count == 54 and window.doc.undo_stack.count() == before + 1


def test_no_enabled_coupling_case_is_a_refusal_not_a_crash(window, qtbot):
    tab = shown_study(window, qtbot)
    case = window.doc.case
    for n in range(1, 5):
        case = case.set(f"coupling[{n}].enabled", False)
    with qtbot.waitSignal(tab.finished, timeout=30000):
        window.doc.push(case, "none enabled")
    assert tab.status.text().startswith("Study refused: coupling: no coupling case is enabled")
    assert len(tab.result.cases) == 4  # the previous result


def test_undo_back_to_the_shown_case_makes_the_result_current_again(window, qtbot):
    tab = shown_study(window, qtbot)
    summary = tab.status.text()
    with qtbot.waitSignal(tab.finished, timeout=30000):
        _type(qtbot, widget(window, "study.start"), "50")
    assert tab.status.text().startswith("Study refused")
    window.doc.undo_stack.undo()
    assert tab.status.text() == summary and not tab.status.styleSheet() and not tab._stale
    # a long study cancelled, then undone: the shown result is the case's again
    tab.live.setChecked(False)
    window.doc.push(window.doc.case.set("study.key", "wagon.pitch_m").set("study.start", 4.0)
                    .set("study.stop", 10.0).set("study.count", 5000), "long study")
    tab.run()
    with qtbot.waitSignal(tab.finished, timeout=5000):
        tab.cancel_button.click()
    assert tab.status.text().startswith("Study cancelled")
    window.doc.undo_stack.undo()
    assert tab.status.text() == summary and not tab.busy
    # and undone while it runs: the run for the other case stops
    window.doc.undo_stack.redo()
    tab.run()
    assert tab.busy
    window.doc.undo_stack.undo()
    assert not tab.busy and tab.status.text() == summary


def test_a_varying_limit_is_labelled_with_its_range(window, qtbot):
    window.doc.push(window.doc.case.set("study.key", "wagon.wheel_load_t").set("study.start", 1.0)
                    .set("study.stop", 1.6).set("study.count", 4), "wheel load study")
    tab = shown_study(window, qtbot)
    tab.quantity.setCurrentIndex(tab.quantity.findData("SumY_abs_kN"))
    labels = [i.toPlainText() for i in tab.line_plot.getPlotItem().items if hasattr(i, "toPlainText")]
    assert "Prud'homme 14.17 \u2026 17.57 kN" in labels
    assert "(1) exceeds 14.38 kN below 1.04 t" in labels  # the x axis names the input
    assert "exceeds its limit (14.17 kN \u2026 17.57 kN) (Prud'homme)" in tab.status.text()


def test_a_long_study_is_drawn_by_its_peaks(window, qtbot):
    """100 000 study points per line are drawn from about 4000 of their own points: the line on
    screen has the same highest and lowest value and the same first and last point."""
    window.doc.push(window.doc.case.set("study.key", "coupling[4].force_kN").set("study.start", 0.0)
                    .set("study.stop", 400.0).set("study.count", 100000), "long study")
    tab = shown_study(window, qtbot)
    line = [i for i in tab.line_plot.getPlotItem().listDataItems() if i.name()][3]
    x, y = line.getData()
    full = tab.result.cases[3].YQ_flange
    assert full.size == 100000 and 2000 <= x.size <= 4002
    assert (x[0], x[-1]) == (0.0, 400.0)  # the range's ends
    assert float(np.nanmax(y)) == float(np.nanmax(full)) and float(np.nanmin(y)) == float(np.nanmin(full))
    np.testing.assert_array_equal(np.interp(x, tab.result.values[0], full), y)  # the study's own points


def test_drawn_points_keep_peaks_ends_and_gaps():
    x = np.arange(10000.0)
    y = np.sin(x / 700.0)
    y[5003] = 7.0  # a spike inside a run
    y[8000:8010] = np.nan  # a gap
    dx, dy = study_plots.drawn_points(x, y, bins=100)  # runs of 100 points
    assert dx.size <= 2 * 100 + 6
    assert (dx[0], dx[-1]) == (0.0, 9999.0)
    assert np.nanmax(dy) == 7.0 and dx[np.nanargmax(dy)] == 5003.0
    assert np.nanmin(dy) == np.nanmin(y)
    # the gap stays a gap: its first and last NaN and the finite points beside it are drawn
    assert {7999.0, 8000.0, 8009.0, 8010.0} <= set(dx.tolist())
    assert np.isnan(dy[dx == 8000.0]).all() and np.isfinite(dy[dx == 8010.0]).all()
    assert np.all(np.diff(dx) > 0)  # in order
    short = np.arange(50.0)
    assert study_plots.drawn_points(short, short, bins=100)[0] is short  # short lines as they are


def test_the_heat_map_title_says_when_the_limit_is_not_reached(window, qtbot):
    """Case (4) of the paper case crosses 0.8 on the map: a red line, and the title names it; case
    (1) (no coupling moment) stays below 0.8 at every radius and speed: no red line, and the title
    says so with its largest value instead of promising a line."""
    tab = shown_study(window, qtbot)
    title = tab.map_plot.getPlotItem().titleLabel
    assert tab.map_case.currentText().startswith("(4)")
    assert tab.contour.getData()[0].size > 0
    assert "red line: Y/Q = 0.8" in title.text
    tab.map_case.setCurrentIndex(0)
    tab._draw_map()
    largest = float(np.nanmax(tab.image.image))
    assert largest < 0.8 and tab.contour.getData()[0].size == 0
    assert f"0.8 not reached (max {largest:.3f}): no red line" in title.text
    assert "red line: Y/Q" not in title.text


def test_map_title_for_a_map_above_the_limit_everywhere():
    yq = np.array([[0.9, 1.1], [np.nan, 1.0]])
    assert study_plots.map_title("(2)", yq, 0.8, np.zeros(0)) == (
        "Y/Q flange of case (2); above 0.8 everywhere (min 0.900): no red line")
    assert study_plots.map_title("(2)", yq, 0.8, np.ones(4)) == "Y/Q flange of case (2); red line: Y/Q = 0.8"
