"""Files through the GUI: broken and missing case files, failed saves, undo of structural edits."""

from PySide6.QtWidgets import QComboBox, QLineEdit, QMessageBox

import ykq_engine

from .helpers import assert_plots_equal, engine, type_value, widget


def _record(monkeypatch, kind, answer=None):
    shown = []

    def box(parent, title, text, *a, **k):
        shown.append((title, text))
        return answer
    monkeypatch.setattr(QMessageBox, kind, staticmethod(box))
    return shown


def test_broken_toml_is_reported_and_the_app_stays_usable(window, qtbot, tmp_path, monkeypatch):
    bad = tmp_path / "broken.toml"
    bad.write_text("[track]\nradius_m = [\n")
    warnings = _record(monkeypatch, "warning")
    asked = _record(monkeypatch, "question", QMessageBox.Discard)
    type_value(qtbot, window, "track.radius_m", 200)
    assert window.open_file(bad) is False
    assert len(warnings) == 1 and not asked  # nothing to save when nothing is opened
    title, text = warnings[0]
    assert "not valid TOML" in text and text.count(str(bad)) == 1
    assert window.doc.case.track.radius_m == 200.0 and window.doc.modified and window.doc.path is None
    type_value(qtbot, window, "track.radius_m", 220)
    assert_plots_equal(window, engine(window.doc.case))


def test_read_errors_that_are_not_case_errors_are_reported(window, tmp_path, monkeypatch):
    path = tmp_path / "c.toml"
    ykq_engine.save_case(ykq_engine.Case(), path)
    warnings = _record(monkeypatch, "warning")
    for exc in (ValueError("an engine complaint"), PermissionError(13, "Permission denied")):
        def fail(p, exc=exc):
            raise exc
        monkeypatch.setattr(ykq_engine, "load_case", fail)
        assert window.open_file(path) is False
    assert [t for _, t in warnings] == [f"{path}:\nan engine complaint", f"{path}:\n[Errno 13] Permission denied"]
    assert window.doc.case == ykq_engine.paper_case()


def test_bad_case_file_on_the_command_line_with_a_value_error(tmp_path, monkeypatch, capsys, qapp):
    from PySide6.QtWidgets import QApplication

    from ykq_gui import app
    path = tmp_path / "c.toml"
    path.write_text("")

    def fail(p):
        raise ValueError("too large")
    monkeypatch.setattr(ykq_engine, "load_case", fail)
    shown = _record(monkeypatch, "warning")
    monkeypatch.setattr(QApplication, "exec", lambda self: 0)
    assert app.main([str(path)]) == 0
    assert f"cannot open {path}:\ntoo large" in capsys.readouterr().err
    assert "too large" in shown[0][1]
    for w in QApplication.topLevelWidgets():
        if hasattr(w, "doc"):
            w.close()


def test_open_of_a_deleted_recent_file(window, tmp_path, monkeypatch):
    path = tmp_path / "gone.toml"
    keep = tmp_path / "keep.toml"
    assert window.save_as(keep)
    assert window.save_as(path)
    type_value_case = window.doc.case
    path.unlink()
    window.doc.edit("track.radius_m", 210.0)  # unsaved changes: must not be asked about first
    asked = _record(monkeypatch, "question", QMessageBox.Discard)
    warnings = _record(monkeypatch, "warning")
    action = [a for a in window.recent_menu.actions() if a.text() == str(path.resolve())][0]
    action.trigger()
    assert not asked
    assert warnings == [("Cannot open the case", f"{path}: no such file")]
    assert str(path.resolve()) not in window.recent_files()
    assert [a.text() for a in window.recent_menu.actions()] == [str(keep.resolve())]
    edited = type_value_case.set("track.radius_m", 210.0)
    edited = edited.set("name", edited.name + " \u2014 modified")  # issue 11 point 2: the first edit renames
    assert window.doc.case == edited and window.doc.modified


def test_failed_save_is_reported_and_the_document_stays_modified(window, qtbot, tmp_path, monkeypatch):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    target = blocker / "case.toml"  # its folder is a file: cannot be written, not even by root
    type_value(qtbot, window, "track.radius_m", 200)
    errors = _record(monkeypatch, "critical")
    assert window.save_as(target) is False
    assert len(errors) == 1 and errors[0][0] == "Cannot save the case" and str(target) in errors[0][1]
    assert not target.exists()
    assert window.doc.modified and window.isWindowModified() and window.doc.path is None
    assert str(target.resolve()) not in window.recent_files()


def test_undo_of_a_preset_change_restores_values_label_and_combo(window, qtbot):
    type_value(qtbot, window, "coupling[2].force_kN", 95)
    before = window.doc.case
    c2 = before.couplings[1]
    assert c2.preset == "custom"
    combo = widget(window, "coupling[2].preset", QComboBox)
    i = combo.findData("b36_full")
    combo.setCurrentIndex(i)
    combo.activated.emit(i)
    assert window.wait_for_result()
    assert window.doc.case.couplings[1].label == "maximum initial screw tightening"
    window.undo_action.trigger()
    assert window.wait_for_result()
    assert window.doc.case == before
    assert combo.currentData() == "custom"
    assert widget(window, "coupling[2].label", QLineEdit).text() == c2.label == "no initial screw tightening"
    for name in ("compression_mm", "force_kN", "bg_m"):
        assert widget(window, f"coupling[2].{name}").value() == getattr(c2, name)
    assert (c2.compression_mm, c2.force_kN, c2.bg_m) == (36.0, 95.0, 0.5284)
    assert_plots_equal(window, engine(before))


def test_undo_of_remove_coupling_brings_the_row_back(window):
    widget(window, "coupling[2].remove").click()
    assert window.wait_for_result()
    assert len(window.doc.case.couplings) == 3
    assert window.findChild(QLineEdit, "coupling[4].label") is None
    window.undo_action.trigger()
    assert window.wait_for_result()
    assert window.doc.case == ykq_engine.paper_case()
    assert widget(window, "coupling[2].label", QLineEdit).text() == "no initial screw tightening"
    assert widget(window, "coupling[4].force_kN").value() == 200.0
    assert_plots_equal(window, engine(ykq_engine.paper_case()))
    assert not window.doc.modified


def _fake_report(monkeypatch):
    import sys
    import types
    calls = []
    fake = types.ModuleType("ykq_engine.io.workbook")
    fake.write_workbook = lambda result, path, case_file=None: calls.append((result, path, case_file)) or path
    monkeypatch.setitem(sys.modules, "ykq_engine.io.workbook", fake)
    monkeypatch.setattr(ykq_engine, "report", fake, raising=False)
    return calls


def test_excel_export_right_after_new_and_open_writes_the_new_cases_results(window, tmp_path, monkeypatch):
    calls = _fake_report(monkeypatch)
    assert window.new_case()  # its sweep is still pending
    assert window.export_excel(tmp_path / "new.xlsx")
    assert calls[-1][0].case == ykq_engine.Case() == window.doc.case
    path = tmp_path / "r180.toml"
    ykq_engine.save_case(ykq_engine.paper_case().set("track.radius_m", 180.0), path)
    assert window.open_file(path)
    assert window.export_excel(tmp_path / "r180.xlsx")
    result, _, case_file = calls[-1]
    opened = ykq_engine.load_case(path)  # the paper's name with R = 180 m: "... — modified" when opened
    assert result.case == opened.set("name", opened.name + " \u2014 modified") and case_file == path


def test_exports_refuse_a_stale_result(window, qtbot, tmp_path, monkeypatch):
    calls = _fake_report(monkeypatch)
    warnings = _record(monkeypatch, "warning")
    type_value(qtbot, window, "wagon.tare_t", 2)  # invalid: the plots keep the last valid result
    assert window.export_excel(tmp_path / "x.xlsx") is False
    assert window.export_plot("Y1", tmp_path / "y1.png") is False
    assert not calls and not (tmp_path / "y1.png").exists() and len(warnings) == 2


def test_plot_export_that_fails_over_an_old_file_is_reported(window, tmp_path, monkeypatch):
    import pyqtgraph.exporters as exporters
    png = tmp_path / "y1.png"
    png.write_bytes(b"old")
    errors = _record(monkeypatch, "critical")
    monkeypatch.setattr(exporters.ImageExporter, "export", lambda self, fileName=None, **k: False)
    assert window.export_plot("Y1", png) is False
    assert len(errors) == 1 and str(png) in errors[0][1]
    assert png.read_bytes() == b"old"
