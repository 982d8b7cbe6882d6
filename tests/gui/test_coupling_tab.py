"""The Coupling tab (issue 9): where the forces come from and act, the values at the case's
radius, the F(R) diagram of the coupling geometry and the geometry's inputs, against the engine."""

import numpy as np
import pytest
from PySide6.QtWidgets import QAbstractSpinBox, QCheckBox, QComboBox, QLabel

import ykq_engine
from ykq_engine.columns import format_number
from ykq_engine.coupling import geometry as cg, loads as coupling
from ykq_gui import coupling_plot
from ykq_gui.panels.coupling import RESULT_DECIMALS

from .helpers import assert_plots_equal, engine, type_value, widget


def choose(window, name, value):
    combo = widget(window, name, QComboBox)
    i = combo.findData(value)
    assert i >= 0, (name, value)
    combo.setCurrentIndex(i)
    combo.activated.emit(i)
    assert window.wait_for_result()


def label_value(window, n, key):
    """The number a result label of coupling case (n) shows, as text."""
    text = widget(window, f"derived.coupling[{n}].{key}", QLabel).text()
    return text.split(" = ", 1)[1].split(" ", 1)[0]


def assert_labels_are_the_engines(window):
    case = window.doc.case
    loads = coupling.loads(case)
    result = engine(case)
    for k in range(len(case.couplings)):
        for key in ("C_T_mm", "F_buffer_kN", "M_TLC_kNm"):
            expected = float(loads.quantity(key)[k])
            assert label_value(window, k + 1, key) == format_number(expected, RESULT_DECIMALS), (k, key)
            # the sweep carries the same numbers
            assert float(getattr(result.by_number(k + 1), key)[0]) == expected


@pytest.fixture
def new_window(window):
    assert window.new_case()
    assert window.wait_for_result()
    assert window.doc.case == ykq_engine.Case()
    return window


def test_labels_follow_the_radius(new_window):
    window = new_window
    assert_labels_are_the_engines(window)
    # the paper's numbers at 150 m: C_T 36 / 48 / 59 mm, F 80 / 140 / 200 kN (to 1 mm, 3 kN)
    assert [label_value(window, n, "C_T_mm") for n in (2, 3, 4)] == ["36.1", "47.8", "59.1"]
    assert [label_value(window, n, "F_buffer_kN") for n in (2, 3, 4)] == ["80.4", "138.9", "200.5"]
    assert "R = 150 m" in widget(window, "derived.coupling.radius", QLabel).text()


def test_an_r_edit_updates_the_labels_and_the_diagram(new_window, qtbot):
    window = new_window
    type_value(qtbot, window, "track.radius_m", 300)
    assert window.doc.case.track.radius_m == 300.0
    assert_labels_are_the_engines(window)
    assert [label_value(window, n, "F_buffer_kN") for n in (2, 3, 4)] == ["31.9", "76.0", "131.3"]
    assert "R = 300 m" in widget(window, "derived.coupling.radius", QLabel).text()
    plot = window.forms.coupling.plot
    assert plot.radius_line.value() == 300.0
    x, y = plot.markers.getData()
    at = cg.force_against_radius(coupling.geometry_of(window.doc.case), [300.0])
    np.testing.assert_array_equal(y, [at[lv].inner_force_kN[0] for lv in ("none", "half", "full")])
    assert_plots_equal(window, engine(window.doc.case))


def test_the_diagram_is_force_against_radius(new_window, qtbot):
    window = new_window
    plot = window.forms.coupling.plot
    np.testing.assert_array_equal(plot.radii, np.arange(100.0, 351.0, 2.5))
    assert plot.radii[0] == 100.0 and plot.radii[-1] == 350.0
    expected = cg.force_against_radius(coupling.geometry_of(window.doc.case), plot.radii)
    for level in ("none", "half", "full"):
        x, y = plot.curves[level].getData()
        np.testing.assert_array_equal(x, plot.radii)
        np.testing.assert_array_equal(y, expected[level].inner_force_kN)
    assert plot.radius_line.value() == 150.0
    # a geometry edit redraws it
    type_value(qtbot, window, "coupling_geometry.buffer_spacing_mm", 1600)
    assert window.doc.case.coupling_geometry.buffer_spacing_mm == 1600.0
    expected = cg.force_against_radius(coupling.geometry_of(window.doc.case), plot.radii)
    np.testing.assert_array_equal(plot.curves["full"].getData()[1], expected["full"].inner_force_kN)
    assert_labels_are_the_engines(window)
    # a radius beyond 350 m widens the diagram to it
    assert coupling_plot.radii_for(500.0)[-1] == 500.0


def test_entered_forces_in_the_paper_case(window, qtbot):
    """The paper case: forces entered, the geometry inputs hidden, the labels its eq. (19)."""
    assert_labels_are_the_engines(window)
    assert [label_value(window, n, "M_TLC_kNm") for n in (2, 3, 4)] == ["42.3", "84.5", "126.8"]
    assert widget(window, "coupling[2].force_from", QComboBox).currentData() == "entered"
    assert not widget(window, "coupling[2].tightening", QComboBox).isVisibleTo(window.forms.coupling)
    assert widget(window, "coupling[2].force_kN", QAbstractSpinBox).isVisibleTo(window.forms.coupling)
    # to the geometry: C_T and F_TLC go, the tightening comes, BG stays the preset's
    choose(window, "coupling[2].force_from", "geometry")
    c = window.doc.case.couplings[1]
    assert (c.force_from, c.tightening, c.bg_m, c.preset) == ("geometry", "none", 0.5284, "b36_none")
    assert widget(window, "coupling[2].tightening", QComboBox).isVisibleTo(window.forms.coupling)
    assert not widget(window, "coupling[2].force_kN", QAbstractSpinBox).isVisibleTo(window.forms.coupling)
    assert label_value(window, 2, "F_buffer_kN") == "80.4"
    assert_labels_are_the_engines(window)
    assert_plots_equal(window, engine(window.doc.case))


def test_tightening_train_force_and_geometric_lever(new_window, qtbot):
    window = new_window
    t_spin = widget(window, "coupling[3].tightening_mm", QAbstractSpinBox)
    assert not t_spin.isEnabled() and t_spin.value() == 37.5  # the half level's t, read-only
    choose(window, "coupling[3].tightening", "entered")
    assert t_spin.isEnabled()
    type_value(qtbot, window, "coupling[3].tightening_mm", 60)
    c = window.doc.case.couplings[2]
    assert (c.tightening, c.tightening_mm, c.preset) == ("entered", 60.0, "custom")
    assert_labels_are_the_engines(window)
    type_value(qtbot, window, "coupling[4].train_force_kN", 150)
    assert window.doc.case.couplings[3].train_force_kN == 150.0
    assert_labels_are_the_engines(window)
    auto = widget(window, "coupling[2].bg_m.auto", QCheckBox)
    auto.setChecked(True)
    assert window.wait_for_result()
    assert window.doc.case.couplings[1].bg_m is None
    bg = widget(window, "coupling[2].bg_m", QAbstractSpinBox)
    assert bg.isReadOnly()
    lever = float(coupling.loads(window.doc.case).bg_m[1])
    assert bg.value() == pytest.approx(lever, abs=5e-5) and lever == pytest.approx(0.900, abs=1e-3)
    assert label_value(window, 2, "M_TLC_kNm") == "72.4"
    auto.setChecked(False)
    assert window.wait_for_result()
    assert window.doc.case.couplings[1].bg_m == pytest.approx(lever, abs=5e-5)
    window.undo_action.trigger()
    assert window.wait_for_result()
    assert window.doc.case.couplings[1].bg_m is None


def test_both_ends_model_shows_the_lateral_force(new_window, qtbot):
    window = new_window
    f_c = widget(window, "derived.coupling[3].F_c_kN", QLabel)
    assert window.doc.case.method.coupling_model == "worst"  # both ends among the ends assessed
    assert f_c.isVisibleTo(window.forms.coupling)
    choose(window, "method.coupling_model", "front_end")
    assert not f_c.isVisibleTo(window.forms.coupling)
    choose(window, "method.coupling_model", "both_ends")
    assert window.doc.case.method.coupling_model == "both_ends"
    assert window.doc.case.method.variant == "consistent"
    assert f_c.isVisibleTo(window.forms.coupling) and label_value(window, 3, "F_c_kN") == "0.0"
    # with no train force every case is case (1)
    result = engine(window.doc.case)
    for cr in result.cases:
        np.testing.assert_array_equal(cr.Y1_kN, result.by_number(1).Y1_kN)
    type_value(qtbot, window, "coupling[3].train_force_kN", 100)
    assert label_value(window, 3, "F_c_kN") == "-9.2"
    assert_plots_equal(window, engine(window.doc.case))
    # the entered case (1) uses the train force too in this model
    assert widget(window, "coupling[1].train_force_kN", QAbstractSpinBox).isVisibleTo(window.forms.coupling)


def test_bad_geometry_marks_its_field(new_window, qtbot):
    window = new_window
    choose(window, "coupling[3].tightening", "entered")
    type_value(qtbot, window, "coupling[3].tightening_mm", 80)
    assert [p[0] for p in window.problems] == ["coupling[3].tightening_mm"]
    spin = widget(window, "coupling[3].tightening_mm", QAbstractSpinBox)
    assert spin.property("invalid") is True
    assert "between 0 and 75 mm" in window.problems_label.text()
    type_value(qtbot, window, "coupling[3].tightening_mm", 70)
    assert window.problems == [] and spin.property("invalid") is False


def test_a_buffer_characteristic_from_csv(new_window, tmp_path, monkeypatch):
    window = new_window
    panel = window.forms.coupling
    good = tmp_path / "buffer.csv"
    good.write_text("stroke_mm,force_kN\n0,0\n30,70\n60,210\n105,480\n")
    assert panel.load_buffer(str(good))
    assert window.wait_for_result()
    buf = window.doc.case.coupling_geometry.buffer
    assert (buf.name, buf.stroke_mm, buf.force_kN) == ("buffer", (0.0, 30.0, 60.0, 105.0), (0.0, 70.0, 210.0, 480.0))
    assert "buffer" in widget(window, "coupling_geometry.buffer.name", QLabel).text()
    assert_labels_are_the_engines(window)
    expected = cg.force_against_radius(coupling.geometry_of(window.doc.case), panel.plot.radii)
    np.testing.assert_array_equal(panel.plot.curves["none"].getData()[1], expected["none"].inner_force_kN)
    shown = []
    monkeypatch.setattr("ykq_gui.panels.coupling.QMessageBox.warning", lambda *a: shown.append(a[2]))
    bad = tmp_path / "bad.csv"
    bad.write_text("0,0\n30,70\n20,90\n")
    assert not panel.load_buffer(str(bad))
    assert shown and "bad.csv" in shown[0] and "strictly increasing" in shown[0]
    widget(window, "coupling_geometry.buffer.builtin").click()
    assert window.wait_for_result()
    assert window.doc.case.coupling_geometry.buffer == cg.default_buffer_characteristic()


def test_back_to_entered_forces_without_a_bg_asks_for_one(new_window, qtbot):
    window = new_window
    widget(window, "coupling[2].bg_m.auto", QCheckBox).setChecked(True)
    assert window.wait_for_result()
    choose(window, "coupling[2].force_from", "entered")
    assert [p[0] for p in window.problems] == ["coupling[2].bg_m"]
    bg = widget(window, "coupling[2].bg_m", QAbstractSpinBox)
    assert not bg.isReadOnly() and bg.property("invalid") is True
    type_value(qtbot, window, "coupling[2].bg_m", 0.6)
    assert window.problems == [] and window.doc.case.couplings[1].bg_m == 0.6
    assert label_value(window, 2, "M_TLC_kNm") == format_number(0.6 * 80.0, RESULT_DECIMALS)


def test_a_hidden_diagram_marks_the_radius_when_shown(window):
    """An R edit while the Coupling tab is hidden leaves the markers to the tab's showing (no
    engine call for a hidden diagram on every edit); shown, they are the engine's at that R."""
    forms, plot = window.forms, window.forms.coupling.plot
    coupling_tab = next(i for i in range(forms.count()) if forms.tabText(i) == "Coupling")
    forms.setCurrentIndex(0)
    window.doc.edit("track.radius_m", 260.0)
    assert window.wait_for_result()
    assert not plot.isVisible() and plot.markers.pending is not None
    assert plot.radius_line.value() == 260.0  # the line moves at once
    forms.setCurrentIndex(coupling_tab)
    assert plot.isVisible() and plot.markers.pending is None
    at = cg.force_against_radius(coupling.geometry_of(window.doc.case), [260.0])
    x, y = plot.markers.getData()
    np.testing.assert_array_equal(x, [260.0] * 3)
    np.testing.assert_array_equal(y, [at[lv].inner_force_kN[0] for lv in ("none", "half", "full")])
    # shown, an edit marks at once
    window.doc.edit("track.radius_m", 270.0)
    assert window.wait_for_result()
    assert plot.markers.pending is None
    forms.setCurrentIndex(0)
