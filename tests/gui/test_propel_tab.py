"""The S-curve tab (ykq_gui.propel_tab): the [propel] inputs edited through the document, the
engine's Z_max and curves on screen, the layout with the three wagons at the worst station."""

import numpy as np
from PySide6.QtWidgets import QAbstractSpinBox

import ykq_engine
from ykq_engine.propelling import s_curve, smallest_radius as s_curve_radius

from .helpers import type_value, widget


def test_the_tab_shows_the_engines_z_max_and_curves(window, qtbot, tmp_path):
    tab = window.propel
    window.views.setCurrentWidget(tab)
    for key in ("propel.radius_1_m", "propel.straight_2_m", "propel.force_max_kN"):
        assert widget(window, key, QAbstractSpinBox).value() == window.doc.case.get(key)
    widget(window, "propel.compute").click()
    expected = s_curve.propel(window.doc.case)
    text = widget(window, "propel.summary").text()
    for (state, straight), r in expected.results.items():
        assert f"{state} wagon, straight {straight:g} m: {r.z_max_kN:.1f} kN, at station " \
               f"{r.z_max_station_m:.2f} m by {r.z_max_limit}" in text
    items = [i for i in tab.yq_plot.getPlotItem().listDataItems()]
    assert len(items) == len(expected.results) == 2
    for item, r in zip(items, expected.results.values(), strict=True):
        x, y = item.getData()
        np.testing.assert_allclose(x, r.map.force_kN, rtol=0, atol=0)
        np.testing.assert_allclose(y, np.nanmax(np.where(r.map.admissible, r.map.yq_flange, np.nan), axis=0),
                                   rtol=0, atol=0)
    # three wagon outlines, the centre line and six pivots on the layout
    assert len(tab.layout_plot.getPlotItem().listDataItems()) == 1 + 3 + 6
    tab.grab().save(str(tmp_path / "s_curve_tab.png"))


def test_an_input_is_an_undoable_edit_and_marks_the_result_stale(window, qtbot):
    window.views.setCurrentWidget(window.propel)
    widget(window, "propel.compute").click()
    type_value(qtbot, window, "propel.radius_2_m", 200.0)
    assert window.doc.case.propel.radius_2_m == 200.0
    assert widget(window, "propel.summary").text().startswith("The case has changed")
    window.doc.undo_stack.undo()
    assert window.doc.case.propel.radius_2_m == 150.0
    assert widget(window, "propel.radius_2_m", QAbstractSpinBox).value() == 150.0
    assert ykq_engine.Case().propel.radius_2_m == 150.0


def test_a_value_out_of_range_is_named_and_computing_waits_for_a_valid_one(window, qtbot):
    window.views.setCurrentWidget(window.propel)
    type_value(qtbot, window, "propel.radius_1_m", 50.0)
    spin = widget(window, "propel.radius_1_m", QAbstractSpinBox)
    assert spin.property("invalid") is True
    assert widget(window, "propel.summary").text() == "propel.radius_1_m = 50: must be between 100 and 350 m"
    assert not widget(window, "propel.compute").isEnabled()
    type_value(qtbot, window, "propel.radius_1_m", 160.0)
    assert spin.property("invalid") is False and widget(window, "propel.compute").isEnabled()


def test_find_radius_shows_the_engines_smallest_radius_and_says_when_none_holds(window, qtbot, tmp_path):
    tab = window.propel
    window.views.setCurrentWidget(tab)
    force = widget(window, "radius_for.force_kN", QAbstractSpinBox)
    force.setValue(100.0)
    widget(window, "propel.compute").click()
    widget(window, "radius_for.compute").click()
    expected = s_curve_radius.radius_for_force(window.doc.case, 100.0)
    text = widget(window, "radius_for.answer").text()
    assert text == tab.radius_text(expected)
    assert text.startswith(f"Smallest radius that holds Z = 100 kN: R = {expected.smallest_m:.2f} m")
    assert "R = 139.03 m" in text and "below it Y/Q is exceeded" in text
    assert "Radii that hold: 139.03 \u2026 350.00 m." in text
    tab.grab().save(str(tmp_path / "s_curve_radius.png"))
    # an edit marks the answer stale; a force no radius holds says so
    type_value(qtbot, window, "propel.straight_2_m", 4.0)
    assert widget(window, "radius_for.answer").text().startswith("The case has changed: press Find radius.")
    force.setValue(150.0)
    widget(window, "radius_for.compute").click()
    text = widget(window, "radius_for.answer").text()
    assert text.startswith("No radius from 100 to 350 m holds Z = 150 kN.")
    assert "Radii that hold" not in text and "Y/Q" in text and "sum Y" in text
