"""The main window against the engine: curves, table, edits, presets, undo, files, problems."""


import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QGuiApplication
from PySide6.QtWidgets import QAbstractSpinBox, QCheckBox, QComboBox, QLineEdit, QMessageBox

import ykq_engine
from ykq_engine import FIELDS, columns
from ykq_engine.case import RADIUS_MAX_WITH_EXPLICIT_S_M, RADIUS_MIN_WITH_EXPLICIT_S_M, format_problem

from .helpers import assert_plots_equal, assert_table_equal, engine, type_label, type_value, widget


def test_opens_on_paper_case_with_the_engines_curves(shown_window):
    window = shown_window
    assert window.doc.case == ykq_engine.paper_case()
    expected = engine(ykq_engine.paper_case())
    assert [cr.number for cr in expected.cases] == [1, 2, 3, 4]
    assert_plots_equal(window, expected)
    assert_table_equal(window, expected)
    # Table 4 values at 2 km/h, case (1): Y1 = 4.720 kN, Y/Q = 0.102
    assert window.table.model.text(0, 3) == "4.720"
    assert window.table.model.text(0, 6) == "0.102"
    # legend: paper numbering and the axle position
    labels = [label.text for _, label in window.plots.y1.legend.items]
    assert labels == ["(1) secant", "(2) secant", "(3) secant", "(4) secant"]
    assert window.plots.y1.vmax.value() == pytest.approx(42.186028693741164)
    assert "without buffing/draw-gear moment" in window.plots.caption.text()
    assert not window.plots.stale


def test_radius_250_through_its_widget_redraws_plots_and_table(window, qtbot):
    spin = type_value(qtbot, window, "track.radius_m", 250)
    assert spin.value() == 250.0
    case = ykq_engine.paper_case().set("track.radius_m", 250.0)
    case = case.set("name", case.name + " \u2014 modified")  # issue 11 point 2: the first edit renames
    assert window.doc.case == case
    expected = engine(case)
    assert expected.speed_kmh.size != 22  # V_max changed with R: a different grid
    assert_plots_equal(window, expected)
    assert_table_equal(window, expected)
    assert widget(window, "derived.vmax_kmh").text() == f"V_max = {expected.derived.vmax_kmh:.3f} km/h"  # as the table
    assert window.plots.y1.vmax.value() == pytest.approx(expected.derived.vmax_kmh)


def test_every_field_widget_carries_its_spec(shown_window):
    window = shown_window
    for key, spec in FIELDS.items():
        if key.split(".")[0] not in ("wagon", "track", "contact", "speed") or spec.kind is not float:
            continue
        spin = widget(window, key, QAbstractSpinBox)
        # R may go below FIELDS' minimum and above its maximum when S is given explicitly (the
        # engine allows it then)
        assert spin.minimum() == (RADIUS_MIN_WITH_EXPLICIT_S_M if key == "track.radius_m" else spec.minimum)
        assert spin.maximum() == (RADIUS_MAX_WITH_EXPLICIT_S_M if key == "track.radius_m" else spec.maximum)
        assert spec.meaning[1:40] in spin.toolTip()
        if spec.unit not in ("", "-"):
            assert spin.suffix().strip() == spec.unit.replace("m2", "m\u00b2").replace("t2", "t\u00b2")
        assert spin.value() == pytest.approx(ykq_engine.derive(window.doc.case).cant_mm
                                             if key == "track.cant_mm" else
                                             ykq_engine.derive(window.doc.case).overwidening_mm
                                             if key == "track.overwidening_mm" else window.doc.case.get(key))
    for n in range(1, len(window.doc.case.couplings) + 1):
        for name in ("compression_mm", "force_kN", "bg_m"):
            spec = FIELDS[f"coupling.{name}"]
            spin = widget(window, f"coupling[{n}].{name}", QAbstractSpinBox)
            assert (spin.minimum(), spin.maximum()) == (spec.minimum, spec.maximum)
            assert spin.value() == getattr(window.doc.case.couplings[n - 1], name)
    for key in ("method.a1_lateral_lever_p_plus_half_pitch", "method.a6_half_wind", "speed.include_vmax"):
        assert widget(window, key, QCheckBox).isChecked() is True
    assert widget(window, "coupling[4].force_kN", QAbstractSpinBox).value() == 200.0


def test_preset_fills_compression_force_and_bg(window, qtbot):
    combo = widget(window, "coupling[1].preset", QComboBox)
    i = combo.findData("b36_half")
    combo.setCurrentIndex(i)
    combo.activated.emit(i)
    assert window.wait_for_result()
    c1 = window.doc.case.couplings[0]
    assert (c1.preset, c1.compression_mm, c1.force_kN, c1.bg_m) == ("b36_half", 48.0, 140.0, 0.6039)
    assert c1.label == "screw initially half tightened"
    assert widget(window, "coupling[1].compression_mm", QAbstractSpinBox).value() == 48.0
    assert widget(window, "coupling[1].force_kN", QAbstractSpinBox).value() == 140.0
    assert widget(window, "coupling[1].bg_m", QAbstractSpinBox).value() == 0.6039
    expected = engine(window.doc.case)
    assert_plots_equal(window, expected)
    # curve (1) now equals the paper's case (3)
    np.testing.assert_allclose(window.plots.curves_y1[0].getData()[1],
                               engine(ykq_engine.paper_case()).cases[2].Y1_kN, atol=1e-12)
    # editing one of the values leaves the preset
    type_value(qtbot, window, "coupling[1].force_kN", 150)
    assert window.doc.case.couplings[0].preset == "custom"
    assert widget(window, "coupling[1].preset", QComboBox).currentData() == "custom"


def test_undo_and_redo_restore_values(window, qtbot):
    type_value(qtbot, window, "track.radius_m", 250)
    type_value(qtbot, window, "wagon.tare_t", 15)
    assert window.doc.case.wagon.tare_t == 15.0
    window.undo_action.trigger()
    assert window.wait_for_result()
    assert window.doc.case.wagon.tare_t == 13.2
    assert widget(window, "wagon.tare_t", QAbstractSpinBox).value() == 13.2
    assert window.doc.case.track.radius_m == 250.0
    window.undo_action.trigger()
    assert window.wait_for_result()
    assert window.doc.case == ykq_engine.paper_case()
    assert widget(window, "track.radius_m", QAbstractSpinBox).value() == 150.0
    assert_plots_equal(window, engine(ykq_engine.paper_case()))
    assert not window.isWindowModified()
    window.redo_action.trigger()
    assert window.wait_for_result()
    assert widget(window, "track.radius_m", QAbstractSpinBox).value() == 250.0
    assert_plots_equal(window, engine(ykq_engine.paper_case().set("track.radius_m", 250.0)))
    assert window.isWindowModified()


def test_spin_steps_of_one_field_merge_into_one_command(window):
    spin = widget(window, "track.radius_m", QAbstractSpinBox)
    for _ in range(3):
        spin.stepBy(1)
    assert window.doc.case.track.radius_m == 180.0
    assert window.doc.undo_stack.count() == 1
    window.undo_action.trigger()
    assert window.doc.case.track.radius_m == 150.0


def test_save_then_open_round_trips(window, qtbot, tmp_path):
    type_value(qtbot, window, "track.radius_m", 200)
    type_value(qtbot, window, "coupling[2].bg_m", 0.55)
    type_label(qtbot, window, "coupling[3].label", "my case")
    edited = window.doc.case
    path = tmp_path / "case.toml"
    assert window.save_as(path)
    assert not window.isWindowModified()
    assert ykq_engine.load_case(path) == edited
    assert window.new_case()  # not modified: no prompt
    assert window.doc.case == ykq_engine.Case()
    assert window.doc.undo_stack.count() == 0  # a new document has no history
    assert window.wait_for_result()
    type_value(qtbot, window, "wagon.tare_t", 14)
    window.doc.undo_stack.setClean()
    assert window.open_file(path)
    assert window.wait_for_result()
    assert window.doc.case == edited
    assert window.doc.undo_stack.count() == 0 and not window.undo_action.isEnabled()
    assert window.doc.path == path
    assert_plots_equal(window, engine(edited))
    # case (3)'s first column (3 + 4 * 2) is headed by its new name
    assert window.table.model.headerData(11, Qt.Horizontal, Qt.ToolTipRole).splitlines()[0] == "(3) my case"
    assert window.table.model.as_tsv().splitlines()[0].split("\t")[11] == "(3) my case"
    assert str(path.resolve()) in window.recent_files()
    assert path.name in window.windowTitle()


def test_invalid_value_is_marked_and_the_app_stays_usable(window, qtbot):
    before = [c.getData()[1].copy() for c in window.plots.curves_y1]
    type_value(qtbot, window, "wagon.tare_t", 2)  # two wheelsets of 1.1 t weigh more than that
    problems = ykq_engine.validate(window.doc.case)
    assert problems and problems[0][0] == "wagon.axle_mass_t"
    assert window.problems == problems
    assert format_problem(*problems[0]) in window.problems_label.text()
    assert window.problems_label.isVisible()
    assert widget(window, "wagon.axle_mass_t").property("invalid") is True
    assert not widget(window, "wagon.tare_t").property("invalid")
    # the last valid result stays, marked stale
    assert window.plots.stale and "stale" in window.plots.y1.getPlotItem().titleLabel.text
    assert window.plots.y1.stale_text.isVisible()
    for old, item in zip(before, window.plots.curves_y1, strict=True):
        np.testing.assert_array_equal(item.getData()[1], old)
    assert window.table.model.stale
    # a second kind of problem: R above Table 1 without an explicit over-widening
    type_value(qtbot, window, "wagon.tare_t", 13.2)
    assert not window.plots.stale and not window.problems
    assert not widget(window, "wagon.axle_mass_t").property("invalid")
    type_value(qtbot, window, "track.radius_m", 500)
    assert window.problems[0][0] == "track.radius_m"
    assert "Table 1" in window.problems_label.text()
    assert widget(window, "track.radius_m").property("invalid") is True
    # still usable: give S explicitly and R = 500 m becomes valid
    widget(window, "track.overwidening_mm.auto", QCheckBox).setChecked(False)
    assert window.wait_for_result()
    assert window.problems == [] and window.doc.case.track.overwidening_mm is not None
    assert_plots_equal(window, engine(window.doc.case))


def test_overwidening_override_and_back_to_table_1(window, qtbot):
    auto = widget(window, "track.overwidening_mm.auto", QCheckBox)
    assert auto.isChecked() and window.doc.case.track.overwidening_mm is None
    assert widget(window, "track.overwidening_mm", QAbstractSpinBox).value() == 25.0  # Table 1, R = 150
    auto.setChecked(False)
    assert window.doc.case.track.overwidening_mm == 25.0
    type_value(qtbot, window, "track.overwidening_mm", 30)
    case = ykq_engine.paper_case().set("track.overwidening_mm", 30.0)
    case = case.set("name", case.name + " \u2014 modified")  # issue 11 point 2: the first edit renames
    assert window.doc.case == case
    assert_plots_equal(window, engine(case))
    assert widget(window, "derived.clearance_mm").text() == "\u03c3 = 40.0 mm"  # mm: 1 decimal, as the inputs
    auto.setChecked(True)
    assert window.wait_for_result()
    assert window.doc.case == ykq_engine.paper_case()


def test_add_disable_rename_remove_coupling_cases(window, qtbot):
    forms = window.forms.coupling
    forms.add_preset.setCurrentIndex(forms.add_preset.findData("b36_full"))
    forms.add_button.click()
    assert window.wait_for_result()
    assert len(window.plots.curves_y1) == 5
    widget(window, "coupling[3].enabled", QCheckBox).setChecked(False)
    assert window.wait_for_result()
    assert [c.case_number for c in window.plots.curves_y1] == [1, 2, 4, 5]
    assert_plots_equal(window, engine(window.doc.case))
    np.testing.assert_allclose(window.plots.curves_y1[3].getData()[1], window.plots.curves_y1[2].getData()[1])
    type_label(qtbot, window, "coupling[5].label", "copy of (4)")
    assert "copy of (4)" in window.plots.caption.text()
    widget(window, "coupling[5].remove").click()
    assert window.wait_for_result()
    assert len(window.doc.case.couplings) == 4
    assert window.findChild(QLineEdit, "coupling[5].label") is None


def test_close_with_unsaved_changes_prompts(window, qtbot, monkeypatch, tmp_path):
    asked = []

    def answer(value):
        def question(*args, **kwargs):
            asked.append(args[2] if len(args) > 2 else "")
            return value
        return question

    other = tmp_path / "x.toml"
    ykq_engine.save_case(ykq_engine.Case(), other)
    type_value(qtbot, window, "track.radius_m", 260)
    monkeypatch.setattr(QMessageBox, "question", staticmethod(answer(QMessageBox.Cancel)))
    assert window.close() is False
    assert window.isVisible() and len(asked) == 1 and "unsaved" in asked[0]
    assert window.new_case() is False and window.open_file(other) is False
    assert window.doc.case.track.radius_m == 260.0 and len(asked) == 3
    monkeypatch.setattr(QMessageBox, "question", staticmethod(answer(QMessageBox.Discard)))
    assert window.close() is True
    assert len(asked) == 4


def test_save_from_the_close_prompt(window, qtbot, monkeypatch, tmp_path):
    path = tmp_path / "saved.toml"
    assert window.save_as(path)
    type_value(qtbot, window, "wagon.pitch_m", 8)
    monkeypatch.setattr(QMessageBox, "question", staticmethod(lambda *a, **k: QMessageBox.Save))
    assert window.close() is True
    assert ykq_engine.load_case(path).wagon.pitch_m == 8.0


def test_results_copy_as_tab_separated_text(shown_window):
    window = shown_window
    text = window.table.copy()
    assert QGuiApplication.clipboard().text() == text
    lines = text.splitlines()
    assert lines[0].split("\t")[3] == "(1) without buffing/draw-gear moment"
    assert lines[1].split("\t")[:7] == ["V [km/h]", "F_cn [kN]", "F_v [kN]", "Y\u2081 [kN]", "Q_e [kN]",
                                        "Q_i [kN]", "Y/Q (T4) = |Y\u2081|/Q [\u2013]"]
    r = engine(ykq_engine.paper_case())
    row = lines[2].split("\t")
    assert len(row) == 19
    assert row[:7] == [columns.format_number(x, 3) for x in (2.0, r.cases[0].F_cn_kN[0], r.cases[0].F_v_kN[0],
                                                             r.cases[0].Y1_kN[0], r.cases[0].Q_e_kN[0],
                                                             r.cases[0].Q_i_kN[0], r.cases[0].Y_over_Q[0])]
    assert row[2] == "-1.043"  # F_v = -1.0425 as Table 4 prints it and the workbook shows it
    assert row[18] == f"{r.cases[3].Y_over_Q[0]:.3f}"
    assert len(lines) == 2 + 22


def test_readout_names_the_values_under_the_cursor(shown_window):
    window = shown_window
    text = window.plots.readout_text(20.3)
    r = engine(ykq_engine.paper_case())
    assert "V = 20.000 km/h" in text
    assert f"Y\u2081 = {r.cases[1].Y1_kN[9]:.3f} kN" in text and "secant" in text
    # the flanging wheel's quotient under its own name, never plain "Y/Q"
    assert f"Y/Q flange = {r.cases[1].YQ_flange[9]:.3f}" in text and "Y/Q = " not in text


def test_slow_computations_run_in_the_thread_pool_and_stale_results_are_dropped(window, qtbot):
    window.computer.last_duration_s = 1.0  # as if the last sweep had been slow
    window.computer.threshold_s = 0.0
    spin = widget(window, "track.radius_m", QAbstractSpinBox)
    spin.setValue(200.0)
    assert window.wait_for_result()
    spin.setValue(210.0)
    window.computer._run()  # a request still in flight when the next edit comes
    spin.setValue(220.0)
    assert window.wait_for_result()
    window.computer.pool.waitForDone(5000)
    qtbot.wait(20)
    assert window.computer.threaded_runs >= 3
    assert_plots_equal(window, engine(ykq_engine.paper_case().set("track.radius_m", 220.0)))


def test_method_variant_and_switches(window):
    combo = widget(window, "method.variant", QComboBox)
    i = combo.findData("consistent")
    combo.setCurrentIndex(i)
    combo.activated.emit(i)
    assert window.wait_for_result()
    assert window.doc.case.method == ykq_engine.Method.consistent()
    assert widget(window, "method.a6_half_wind", QCheckBox).isChecked() is False
    assert_plots_equal(window, engine(window.doc.case))
    widget(window, "method.a6_half_wind", QCheckBox).setChecked(True)
    assert window.wait_for_result()
    assert window.doc.case.method.variant == "custom"
    assert combo.currentData() == "custom"
    assert_plots_equal(window, engine(window.doc.case))


def test_profile_from_csv_and_back(window, tmp_path, monkeypatch):
    p = ykq_engine.s78()
    csv = tmp_path / "worn.csv"
    csv.write_text("lateral_mm,delta_r_mm\n"
                   + "".join(f"{y},{d * 1.1}\n" for y, d in zip(p.lateral_mm, p.delta_r_mm, strict=True)))
    window.forms.load_profile(str(csv))
    assert window.wait_for_result()
    assert window.doc.case.contact.profile.name == "worn"
    assert_plots_equal(window, engine(window.doc.case))
    np.testing.assert_allclose(window.forms.contact.points.getData()[1], np.array(p.delta_r_mm) * 1.1)
    shown = []
    monkeypatch.setattr(QMessageBox, "warning", staticmethod(lambda *a, **k: shown.append(a[2])))
    bad = tmp_path / "bad.csv"
    bad.write_text("y,dr\n1,x\n")
    window.forms.load_profile(str(bad))
    assert shown and "bad.csv" in shown[0] and "expected two numbers" in shown[0]
    widget(window, "contact.profile.builtin").click()
    assert window.wait_for_result()
    assert window.doc.case.contact.profile == ykq_engine.s78()


def test_export_plots_png_and_svg(window, tmp_path):
    png, svg = tmp_path / "y1.png", tmp_path / "yq.svg"
    assert window.export_plot("Y1", png)
    assert window.export_plot("YQ", svg)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    text = svg.read_text()
    assert "<svg" in text and "Derailment quotient" in text


def test_export_excel_calls_the_engine_and_shows_its_errors(window, tmp_path, monkeypatch):
    import sys
    import types

    from ykq_engine.io.atomic import WriteError
    calls = []

    def write_workbook(result, path, case_file=None):
        calls.append((result, path, case_file))
        if "fail" in str(path):
            raise WriteError(f"cannot write {path}: permission denied")
        return path

    fake = types.ModuleType("ykq_engine.io.workbook")
    fake.write_workbook = write_workbook
    monkeypatch.setitem(sys.modules, "ykq_engine.io.workbook", fake)
    monkeypatch.setattr(ykq_engine, "report", fake, raising=False)
    errors = []
    monkeypatch.setattr(QMessageBox, "critical", staticmethod(lambda *a, **k: errors.append(a[2])))
    assert window.export_excel(tmp_path / "ok.xlsx")
    assert calls[0][0] is window.result and calls[0][0].case == ykq_engine.paper_case()
    assert not window.export_excel(tmp_path / "fail.xlsx")
    assert errors == [f"cannot write {tmp_path / 'fail.xlsx'}: permission denied"]


def test_window_layout_and_recent_files_persist(window, isolated_settings, tmp_path):
    import ykq_gui
    path = tmp_path / "r.toml"
    assert window.save_as(path)
    window.main_split.setSizes([300, 1066])
    sizes = window.main_split.sizes()
    assert window.close()
    ini = list(isolated_settings.rglob("*.ini")) + list(isolated_settings.rglob("*.conf"))
    assert ini, "settings were not written to the test folder"
    again = ykq_gui.create_window()
    try:
        assert str(path.resolve()) in again.recent_files()
        assert [a.text() for a in again.recent_menu.actions()] == [str(path.resolve())]
        again.resize(window.size())
        again.show()
        assert again.main_split.sizes()[0] == sizes[0]
    finally:
        again.doc.undo_stack.setClean()
        again.close()


def test_window_icon_is_the_bundled_svg(qapp):
    from importlib import resources

    from PySide6.QtGui import QIcon

    from ykq_gui.window import application, window_icon
    svg = resources.files("ykq_gui.resources").joinpath("ykq.svg")
    assert svg.is_file() and svg.read_text(encoding="utf-8").lstrip().startswith(("<svg", "<?xml"))
    icon = window_icon()
    assert icon is not None and not icon.isNull()
    with resources.as_file(svg) as path:
        expected = QIcon(str(path)).pixmap(48, 48).toImage()
    assert icon.pixmap(48, 48).toImage() == expected
    assert application().windowIcon().pixmap(48, 48).toImage() == expected


def test_bad_case_file_on_the_command_line_names_the_problem_then_opens_the_paper_case(
        tmp_path, monkeypatch, capsys, qapp):
    from PySide6.QtWidgets import QApplication

    from ykq_gui import app
    bad = tmp_path / "bad.toml"
    bad.write_text(ykq_engine.dumps_case(ykq_engine.paper_case()).replace("radius_m = 150.0", "radius_m = -150.0"))
    shown = []
    monkeypatch.setattr(QMessageBox, "warning",
                        staticmethod(lambda parent, title, text, *a: shown.append((parent, text))))
    monkeypatch.setattr(QApplication, "exec", lambda self: 0)
    assert app.main([str(bad)]) == 0
    err = capsys.readouterr().err
    assert "track.radius_m = -150: must be between 100 and" in err and "bad.toml" in err
    win, text = shown[0]
    assert "track.radius_m = -150" in text
    assert win.doc.case == ykq_engine.paper_case() and win.doc.path is None
    win.close()


def test_case_file_on_the_command_line_is_opened(tmp_path, monkeypatch, qapp):
    from PySide6.QtWidgets import QApplication, QMainWindow

    from ykq_gui import app
    from ykq_gui.forms import CaseForms
    case = ykq_engine.paper_case().set("track.radius_m", 180.0)
    path = tmp_path / "c.toml"
    ykq_engine.save_case(case, path)
    refreshed = []
    real_refresh = CaseForms.refresh
    monkeypatch.setattr(CaseForms, "refresh", lambda self, c, d: refreshed.append(c) or real_refresh(self, c, d))
    opened = []
    monkeypatch.setattr(QApplication, "exec", lambda self: opened.extend(
        w for w in QApplication.topLevelWidgets() if isinstance(w, QMainWindow) and w.isVisible()) or 0)
    assert app.main([str(path)]) == 0
    win = [w for w in opened if w.doc.path == path][0]
    case = case.set("name", case.name + " \u2014 modified")  # the paper's name, R = 180 m: named so at once
    assert win.doc.case == case and not win.doc.modified
    assert refreshed == [case]  # the window is built on the file's case once, not reset again
    assert win.doc.undo_stack.count() == 0 and path.name in win.windowTitle()
    assert win.recent_files() == [str(path.resolve())]
    assert win.wait_for_result() and win.result.case == case
    win.close()


def test_self_test_is_dispatched_lazily(monkeypatch):
    import ykq_gui.selftest
    from ykq_gui import app
    seen = []
    monkeypatch.setattr(ykq_gui.selftest, "main", lambda argv=None: seen.append(argv) or 3)
    assert app.main(["--self-test"]) == 3
    assert app.main(["--self-test", "--self-test-dir", "/tmp/x"]) == 3
    assert seen == [["--self-test"], ["--self-test", "--self-test-dir", "/tmp/x"]]


def test_vmax_row_and_axis_are_labelled(shown_window):
    """Table 4 labels its last row '42.186 = V_max'; the copy keeps V a number; the V axes name
    V_max (the dashed line)."""
    window = shown_window
    model = window.table.model
    last = model.rowCount() - 1
    assert model.data(model.index(last, 0)) == "42.186 = V_max"
    assert model.data(model.index(last - 1, 0)) == "42.000"
    assert model.as_tsv().splitlines()[-1].split("\t")[0] == "42.186"
    for plot in (window.plots.y1, window.plots.yq):
        assert plot.vmax.value() == ykq_engine.derive(ykq_engine.paper_case()).vmax_kmh
        assert "V_max = 42.19 km/h" in plot.getPlotItem().getAxis("bottom").labelText


def test_an_edit_updates_the_table_in_place(window, qtbot):
    """Same rows and columns: the cells change, the user's selection stays."""
    view, model = window.table.view, window.table.model
    view.setCurrentIndex(model.index(21, 3))
    type_value(qtbot, window, "wagon.tare_t", 14.0)
    assert view.currentIndex().row() == 21 and view.currentIndex().column() == 3
    expected = ykq_engine.sweep(window.doc.case).cases[0].Y1_kN[21]
    assert model.data(model.index(21, 3)) == f"{expected:.3f}"
    assert model.data(model.index(21, 3)) != f"{engine(ykq_engine.paper_case()).cases[0].Y1_kN[21]:.3f}"


def test_an_added_b36_case_takes_its_force_source_from_the_other_b36_cases(window):
    # the paper case: entered forces, so the added case (4)'s copy computes as case (4)
    window.doc.add_coupling("b36_full")
    added = window.doc.case.couplings[-1]
    assert added.force_from == "entered" and added.force_kN == window.doc.case.couplings[3].force_kN
    # a new case: its B36 cases take F from the geometry, and so does the one added
    window.doc.reset(ykq_engine.Case())
    window.doc.add_coupling("b36_half")
    added = window.doc.case.couplings[-1]
    assert added.force_from == "geometry"
    r = ykq_engine.sweep(window.doc.case)
    np.testing.assert_array_equal(r.cases[-1].Y1_kN, r.cases[2].Y1_kN)  # the same as the case's own (3)
