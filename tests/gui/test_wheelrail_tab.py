"""The Wheel & rail tab (ykq_gui.panels.wheelrail): choosing S78, a table or a wheel/rail pair
(bundled or files), the pair's set-up, Nadal's angle source, and the three plots, every edit
undoable through the document.

The profile files are those of examples/profiles, taken from the open-source CONTACT package
(github.com/eve70a/CONTACT, commit d431cdb, Apache License 2.0; attribution in
examples/profiles/README.md)."""

import shutil
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtWidgets import QAbstractSpinBox, QCheckBox, QComboBox, QMessageBox

import ykq_engine
from ykq_engine.profiles import contact_geometry as wr, files as profile_files, pair as pp

from .helpers import assert_plots_equal, engine, type_value, widget

ROOT = Path(__file__).parents[2]
EXAMPLE = ROOT / "examples" / "car7216_uic60_r150.toml"
PROFILES = ROOT / "examples" / "profiles"


@pytest.fixture
def pair_window(qtbot):
    """The main window on the example case (the measured wheel on UIC60), first result drawn."""
    import ykq_gui
    win = ykq_gui.create_window(ykq_engine.load_case(EXAMPLE), EXAMPLE)
    qtbot.addWidget(win, before_close_func=lambda w: w.doc.undo_stack.setClean())
    win.resize(1366, 768)
    win.show()
    assert win.wait_for_result()
    return win


def panel(win):
    return win.forms.contact


def test_the_example_pair_is_shown_with_its_plots(pair_window):
    win = pair_window
    p = panel(win)
    case = win.doc.case
    g = pp.case_geometry(case)
    assert win.result is not None and not win.problems
    assert_plots_equal(win, engine(case))
    assert p.profile_name.text() == "<b>Car7216_0001r on MBench_UIC60</b> (wheel/rail pair)"
    wheel = widget(win, "contact.profile.wheel", QComboBox)
    rail = widget(win, "contact.profile.rail", QComboBox)
    assert (wheel.currentText(), wheel.currentData()) == ("Car7216_0001r.whl", "profiles/Car7216_0001r.whl")
    assert (rail.currentText(), rail.currentData()) == ("MBench_UIC60_v3.ban", "profiles/MBench_UIC60_v3.ban")
    assert [wheel.itemData(i) for i in range(wheel.count())][:2] == ["S1002", "profiles/Car7216_0001r.whl"]
    assert widget(win, "contact.profile.rail_inclination", QComboBox).currentText() == "inclined"
    assert widget(win, "contact.profile.gauge_mm", QAbstractSpinBox).value() == 1435.0
    assert widget(win, "contact.profile.gauge_mm", QAbstractSpinBox).isEnabled()
    text = p.figures.text()
    assert "<b>0.077</b> (harmonic; secant 0.087)" in text
    assert "Flange contact y_f = <b>5.15 mm</b>" in text and "<b>73.00\u00b0</b> (for Nadal)" in text
    assert widget(win, "limits.flange_angle_from_profile", QCheckBox).isChecked()
    # dr(y): the right wheel of the rigid wheelset and the table the equilibrium reads (up to y_f)
    t = wr.table(g.contact)
    x, y = p.dr_right.getData()
    np.testing.assert_array_equal(x, t["lateral_mm"])
    np.testing.assert_array_equal(y, t["delta_r_right_mm"])
    x, y = p.line.getData()
    assert x[-1] == g.flange_contact_mm and y[-1] == g.delta_r.delta_r_mm[-1]
    assert x[0] == pytest.approx(-(5.15 + 25.0) - 3.0, abs=0.1)
    # gamma(y) of both wheels and the flange angle
    np.testing.assert_array_equal(p.g_right.getData()[1], t["contact_angle_right_deg"])
    np.testing.assert_array_equal(p.g_left.getData()[1], t["contact_angle_left_deg"])
    assert p.g_angle.value() == g.flange_angle_deg
    # the flange-contact displacements marked: +y_f, -(y_f + S) on dr; +-y_f on gamma
    assert [m.value() for m in p.dr_marks] == [5.15, -(5.15 + 25.0)]
    assert [m.value() for m in p.g_marks] == [5.15, -5.15]
    assert all(m.isVisible() for m in (*p.dr_marks, *p.g_marks))


def test_the_contact_plot_follows_the_displacement(pair_window):
    win = pair_window
    p = panel(win)
    g = pp.case_geometry(win.doc.case)
    p.view_spin.setValue(5.5)
    assert p.view_slider.value() == 110
    out = wr.placed_outlines(g.pair, 5.5)
    for side in ("left", "right"):
        pi, wheel, rail, point = p.sides[side]
        res = wr.solve(g.pair, [5.5])
        c = getattr(res, side)
        x, y = point.getData()
        assert (x[0], y[0]) == (c.track_y_mm[0], c.rail_z_mm[0])
        wx, wz = wheel.getData()
        sel = np.abs(out[f"{side}_wheel"][0] - c.track_y_mm[0]) < 75.0
        np.testing.assert_array_equal(wx, out[f"{side}_wheel"][0][sel])
        np.testing.assert_array_equal(wz, out[f"{side}_wheel"][1][sel])
    assert "right: r = 474.70 mm, \u0394r = +14.27 mm, \u03b3 = 64.0\u00b0 flange" in p.contact_text.text()
    assert p.dr_view.value() == 5.5 and p.g_view.value() == 5.5
    p.view_slider.setValue(-300)  # -15 mm: the left wheel rides on its flange
    assert p.view_spin.value() == -15.0
    assert p.contact_text.text() == "y = -15.00 mm: no contact at y = -15 mm (a wheel rides on its flange)"


def test_the_pair_from_bundled_profiles_and_back_undoable(window):
    """The paper case: S78 -> the bundled pair S1002 on 60E1 -> undo -> S78, Table 4's numbers."""
    p = panel(window)
    assert not widget(window, "contact.profile.wheel", QComboBox).isEnabled()
    assert p.g_note.isVisible() and p.g_note.toPlainText() == "a \u0394r table has no contact angle"
    assert [m.value() for m in p.dr_marks] == [5.0, -30.0]  # c/2 and -(c/2 + S) of the S78 table
    assert p.contact_text.text() == "The contact plot needs a wheel/rail pair."
    assert p.contact_plot.isHidden() and p.gamma_plot.isHidden() and not p.plot.isHidden()
    widget(window, "contact.profile.pair").click()
    assert window.wait_for_result()
    case = window.doc.case
    assert pp.is_pair(case.contact.profile) and case.contact.profile.name == "S1002 on 60E1"
    assert_plots_equal(window, engine(case))
    assert "y_f = <b>6.20 mm</b>" in p.figures.text()
    assert not p.contact_plot.isHidden() and not p.gamma_plot.isHidden()
    assert window.doc.undo_stack.undoText() == "wheel profile S1002 on 60E1"
    window.doc.undo_stack.undo()
    assert window.wait_for_result()
    assert window.doc.case == ykq_engine.paper_case()
    assert_plots_equal(window, engine(ykq_engine.paper_case()))
    window.doc.undo_stack.redo()
    assert window.wait_for_result()
    widget(window, "contact.profile.builtin").click()  # back to S78 as an edit of its own
    assert window.wait_for_result()
    assert window.doc.case.contact.profile == ykq_engine.s78()
    widget(window, "contact.profile.pair").click()  # the pair last used comes back
    assert window.wait_for_result()
    assert window.doc.case.contact.profile == case.contact.profile


def test_a_profile_file_chosen_and_saved_relative(window, tmp_path, monkeypatch):
    (tmp_path / "profiles").mkdir()
    whl = tmp_path / "profiles" / "Car7216_0001r.whl"
    shutil.copy(PROFILES / "Car7216_0001r.whl", whl)
    widget(window, "contact.profile.pair").click()
    assert window.wait_for_result()
    monkeypatch.setattr("PySide6.QtWidgets.QFileDialog.getOpenFileName", staticmethod(lambda *a, **k: (str(whl), "")))
    widget(window, "contact.profile.wheel.browse").click()
    assert window.wait_for_result()
    ref = window.doc.case.contact.profile.wheel
    assert (ref.spec, ref.path, ref.name) == (str(whl), str(whl), "Car7216_0001r")
    assert widget(window, "contact.profile.wheel", QComboBox).currentText() == "Car7216_0001r.whl"
    assert not window.problems
    assert_plots_equal(window, engine(window.doc.case))
    # saved beside the profiles: the path is written relative to the case file
    assert window.save_as(tmp_path / "mine.toml")
    text = (tmp_path / "mine.toml").read_text()
    assert 'wheel = "profiles/Car7216_0001r.whl"' in text and 'rail = "60E1"' in text
    back = ykq_engine.load_case(tmp_path / "mine.toml")
    assert back.contact.profile.wheel.points == ref.points
    # the combo's bundled entry goes back to S1002 (undoable)
    combo = widget(window, "contact.profile.wheel", QComboBox)
    combo.setCurrentIndex(0)
    combo.activated.emit(0)
    assert window.wait_for_result()
    assert window.doc.case.get("contact.profile.wheel") == "S1002"
    window.doc.undo_stack.undo()
    assert window.wait_for_result()
    assert window.doc.case.contact.profile.wheel == ref


def test_a_bad_profile_file_is_reported_and_changes_nothing(window, tmp_path, monkeypatch):
    widget(window, "contact.profile.pair").click()
    assert window.wait_for_result()
    before = window.doc.case
    bad = tmp_path / "bad.whl"
    lines = (PROFILES / "Car7216_0001r.whl").read_text(encoding="latin-1").splitlines()
    k = next(i for i, ln in enumerate(lines) if ln.split() == ["0.0024000", "-19.2776000"])
    lines[k] = "0.0024000    -19.27x76"
    bad.write_text("\n".join(lines) + "\n", encoding="latin-1")
    shown = []
    monkeypatch.setattr(QMessageBox, "warning", staticmethod(lambda *a, **k: shown.append(a[2])))
    assert panel(window).choose_file("wheel", str(bad)) is False
    assert shown == [f"{bad}: line {k + 1}: '-19.27x76' is not a number (a MiniProf point)"]
    assert window.doc.case == before
    assert panel(window).choose_file("rail", str(PROFILES / "Car7216_0001r.whl")) is False
    assert shown[1] == f"{PROFILES / 'Car7216_0001r.whl'}: a .whl file holds a wheel profile, not a rail"
    assert window.doc.case == before


def test_the_set_up_edits_the_case_and_recomputes(pair_window, qtbot):
    win = pair_window
    p = panel(win)
    before = win.doc.case
    g0 = pp.case_geometry(before)
    type_value(qtbot, win, "contact.profile.gauge_mm", 1440)
    case = win.doc.case
    assert case.get("contact.profile.gauge_mm") == 1440.0
    g = pp.case_geometry(case)
    # 5 mm more gauge: 2.5 mm more play for each wheel (less 0.08 mm: the wheelset's roll on the worn tread)
    assert g is not g0 and g.flange_contact_mm == pytest.approx(7.57) and abs(g.flange_contact_mm - 5.15 - 2.5) < 0.1
    assert f"y_f = <b>{g.flange_contact_mm:.2f} mm</b>" in p.figures.text()
    assert [m.value() for m in p.dr_marks][0] == g.flange_contact_mm
    assert_plots_equal(win, engine(case))
    win.doc.undo_stack.undo()
    assert win.wait_for_result()
    assert win.doc.case == before and p._geometry is g0
    # the inclination: typed, committed on Enter, checked by the engine
    combo = widget(win, "contact.profile.rail_inclination", QComboBox)
    combo.setCurrentText("1:2")
    combo.lineEdit().editingFinished.emit()
    assert win.wait_for_result()
    assert win.doc.case.get("contact.profile.rail_inclination") == "1:2"
    assert [pr[0] for pr in win.problems] == ["contact.profile.rail_inclination"]
    assert combo.property("invalid") is True
    win.doc.undo_stack.undo()
    assert win.wait_for_result()
    assert not win.problems and combo.currentText() == "inclined"


def test_nadals_angle_from_the_profiles_is_a_switch(pair_window):
    win = pair_window
    box = widget(win, "limits.flange_angle_from_profile", QCheckBox)
    box.setChecked(False)
    assert win.wait_for_result()
    assert win.doc.case.limits.flange_angle_from_profile is False
    assert "not used: Nadal takes limits.flange_angle_deg" in panel(win).figures.text()
    assert win.result.derived.flange_angle_deg == 70.0
    win.doc.undo_stack.undo()
    assert win.wait_for_result()
    assert box.isChecked() and win.result.derived.flange_angle_deg == pytest.approx(73.0, abs=0.005)


def test_file_open_of_a_case_naming_profile_files_and_its_workbook(window, tmp_path, monkeypatch):
    """File > Open of the example moved elsewhere with its profiles: the pair is read from the
    case file's folder, computed and exported; moved without them, the message names the files."""
    import openpyxl
    folder = tmp_path / "moved"
    (folder / "profiles").mkdir(parents=True)
    for name in ("Car7216_0001r.whl", "MBench_UIC60_v3.ban"):
        shutil.copy(PROFILES / name, folder / "profiles" / name)
    shutil.copy(EXAMPLE, folder / EXAMPLE.name)
    monkeypatch.chdir(tmp_path)
    assert window.open_file(folder / EXAMPLE.name)
    assert window.wait_for_result()
    case = window.doc.case
    assert case.contact.profile.wheel.path == str(folder / "profiles" / "Car7216_0001r.whl")
    assert not window.problems and window.result.derived.flange_contact_mm == 5.15
    assert_plots_equal(window, engine(case))
    assert window.export_excel(tmp_path / "out.xlsx")
    rows = {r[0]: r[1:] for r in openpyxl.load_workbook(tmp_path / "out.xlsx")["Inputs"].iter_rows(values_only=True)
            if r[0] is not None}
    g = pp.case_geometry(case)
    assert rows["flange angle"][0] == g.flange_angle_deg and rows["y_f"][0] == 5.15
    assert rows["conicity (harmonic)"][0] == g.conicity_harmonic
    shown = []
    monkeypatch.setattr(QMessageBox, "warning", staticmethod(lambda *a, **k: shown.append(a[2])))
    alone = tmp_path / "alone.toml"
    shutil.copy(EXAMPLE, alone)
    assert not window.open_file(alone)
    assert str(tmp_path / "profiles" / "Car7216_0001r.whl") in shown[0] and "no such file" in shown[0]
    assert window.doc.case == case


def _wheel(view, steps=-3):
    """A mouse wheel turn (``steps`` notches, < 0: towards the user) over the middle of ``view``."""
    from PySide6.QtCore import QPoint, QPointF, Qt
    from PySide6.QtGui import QWheelEvent
    from PySide6.QtWidgets import QApplication
    vp = view.viewport()
    pos = QPointF(vp.width() / 2, vp.height() / 2)
    event = QWheelEvent(pos, QPointF(vp.mapToGlobal(pos.toPoint())), QPoint(0, 0), QPoint(0, 120 * steps),
                        Qt.NoButton, Qt.NoModifier, Qt.NoScrollPhase, False)
    QApplication.sendEvent(vp, event)


def test_the_wheel_over_a_plot_scrolls_the_panel_until_the_plot_is_clicked(pair_window, qtbot):
    """The wheel/rail tab scrolls (its plots are taller than 768 px allow); the wheel over the
    Delta r plot scrolls the tab and leaves the plot's range; after a click on the plot the
    wheel zooms it (the range doubles or so); a click elsewhere gives the wheel back."""
    from PySide6.QtCore import QPoint, Qt
    from PySide6.QtWidgets import QScrollArea
    win = pair_window
    p = panel(win)
    win.forms.setCurrentIndex(win.forms.indexOf(p.parentWidget().parentWidget()))
    area = [a for a in win.forms.findChildren(QScrollArea) if a.widget() is p][0]
    bar = area.verticalScrollBar()
    assert bar.maximum() > 0  # the tab scrolls
    area.ensureWidgetVisible(p.plot)
    qtbot.wait(20)
    before = bar.value()
    vb = p.plot.getPlotItem().vb
    x_range = [list(r) for r in vb.viewRange()]
    _wheel(p.plot, steps=-3 if before < bar.maximum() else 3)
    assert bar.value() != before
    assert [list(r) for r in vb.viewRange()] == x_range  # not zoomed
    qtbot.mouseClick(p.plot.viewport(), Qt.LeftButton, pos=QPoint(p.plot.viewport().width() // 2, 20))
    assert p.plot.hasFocus()
    after_click = bar.value()
    _wheel(p.plot, steps=-3)
    assert bar.value() == after_click
    span = vb.viewRange()[0][1] - vb.viewRange()[0][0]
    assert span > 1.3 * (x_range[0][1] - x_range[0][0])  # zoomed out
    assert "click the diagram first" in p.plot.toolTip()
    # the focus elsewhere: the wheel scrolls again
    qtbot.mouseClick(p.contact_text, Qt.LeftButton)
    widget(win, "contact.profile.gauge_mm").setFocus()
    qtbot.waitUntil(lambda: not p.plot.hasFocus())
    at = bar.value()
    _wheel(p.plot, steps=3 if at > 0 else -3)
    assert bar.value() != at


def test_a_table_case_reads_the_bundled_pair_once(window, monkeypatch):
    """The Wheel & rail tab of a Δr-table case offers the bundled pair's profiles: the bundled
    files are parsed once (profiles.files caches them), not on every refresh of the forms."""
    calls = []
    real = profile_files._parse_definition
    monkeypatch.setattr(profile_files, "_parse_definition", lambda *a: calls.append(1) or real(*a))
    profile_files._bundled.cache_clear()
    assert not pp.is_pair(window.doc.case.contact.profile)  # the paper case: a table
    for radius in (200.0, 210.0, 220.0):
        window.doc.edit("track.radius_m", radius)
        assert window.wait_for_result()
    assert len(calls) <= 2  # the wheel and the rail, once each
    wheel = widget(window, "contact.profile.wheel", QComboBox)
    assert wheel.currentData() == pp.bundled_pair().wheel.spec
