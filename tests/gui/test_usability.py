"""Issue 11 in the forms: the case name, File > New and the wind rule, typed values out of range,
defaulted keys on Open, rounding, widths and layout at 1366x768."""

import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QAbstractSpinBox, QCheckBox, QComboBox, QLabel, QLineEdit, QScrollArea

import ykq_engine
from ykq_engine import FIELDS, columns, wind
from ykq_engine.io.workbook import build_workbook
from ykq_gui import labels as L
from ykq_gui.fields import FieldSpin

from .helpers import assert_plots_equal, engine, type_label, type_value, widget

PAPER = ykq_engine.paper_case()
MODIFIED = PAPER.name + " \u2014 modified"


def show_tab_of(win, w):
    forms = win.forms
    for i in range(forms.count()):
        if forms.widget(i).isAncestorOf(w):
            forms.setCurrentIndex(i)


def type_text(qtbot, win, name, text):
    """Type any text into the number field ``name`` (its tab shown) as a user would, then Enter."""
    spin = widget(win, name, QAbstractSpinBox)
    show_tab_of(win, spin)
    spin.setFocus()
    spin.lineEdit().selectAll()
    qtbot.keyClicks(spin.lineEdit(), text)
    qtbot.keyClick(spin.lineEdit(), Qt.Key_Return)
    assert win.wait_for_result()
    return spin


def problem_row(win, key):
    return widget(win, f"{key}.problem", QLabel)


# -- point 2: the case name --------------------------------------------------------------------

def test_the_case_name_is_an_undoable_field_that_title_and_workbook_use(window, qtbot):
    name = widget(window, "name", QLineEdit)
    assert name.text() == PAPER.name and PAPER.name in window.windowTitle()
    assert L.NAME_RULE in name.toolTip()
    type_label(qtbot, window, "name", "Ks wagon on my curve")
    assert window.doc.case == PAPER.set("name", "Ks wagon on my curve")
    assert window.windowTitle().startswith("Ks wagon on my curve")
    assert window.result.case.name == "Ks wagon on my curve"
    wb = build_workbook(window.result, None)
    assert wb["Results"]["A1"].value == "Ks wagon on my curve"
    window.undo_action.trigger()
    assert window.wait_for_result()
    assert window.doc.case == PAPER and name.text() == PAPER.name
    assert window.windowTitle().startswith(PAPER.name + "[*]") or window.windowTitle().startswith(PAPER.name)


def test_the_first_edit_of_the_paper_case_marks_its_name_in_the_same_undo_step(window, qtbot):
    type_value(qtbot, window, "track.radius_m", 250)
    case = window.doc.case
    assert case.track.radius_m == 250.0 and case.name == MODIFIED
    assert window.doc.undo_stack.count() == 1  # one step: the edit and the rename
    assert widget(window, "name", QLineEdit).text() == MODIFIED
    assert MODIFIED in window.windowTitle()
    assert build_workbook(window.result, None)["Results"]["A1"].value == MODIFIED
    type_value(qtbot, window, "wagon.tare_t", 14)
    assert window.doc.case.name == MODIFIED  # marked once
    window.undo_action.trigger()
    window.undo_action.trigger()
    assert window.wait_for_result()
    assert window.doc.case == PAPER and widget(window, "name", QLineEdit).text() == PAPER.name
    # an edit back to the paper's inputs gives the name back
    type_value(qtbot, window, "track.radius_m", 250)
    type_value(qtbot, window, "track.radius_m", 150)
    assert window.doc.case == PAPER
    # a name of the user's own is never touched
    type_label(qtbot, window, "name", "mine")
    type_value(qtbot, window, "track.radius_m", 200)
    assert window.doc.case.name == "mine"


def test_an_empty_name_is_marked_by_the_engine(window, qtbot):
    edit = widget(window, "name", QLineEdit)
    edit.setFocus()
    edit.selectAll()
    qtbot.keyClick(edit, Qt.Key_Delete)
    qtbot.keyClick(edit, Qt.Key_Return)
    assert window.wait_for_result()
    assert window.problems == [("name", "", "must be a non-empty text")]
    assert edit.property("invalid") is True


# -- point 3: File > New, the variant switch and the wind direction -------------------------------

def test_file_new_says_why_the_curves_change(window):
    note = widget(window, "note", QLabel)
    assert not note.isVisible()
    assert window.new_case()
    assert window.wait_for_result()
    assert window.doc.case == ykq_engine.Case()
    assert note.isVisible()
    assert "consistent" in note.text() and "Table 4" in note.text() and "paper" in note.text()
    widget(window, "note.close").click()
    assert not note.isVisible()


def _choose(combo, data):
    i = combo.findData(data)
    assert i >= 0, data
    combo.setCurrentIndex(i)
    combo.activated.emit(i)


def test_paper_to_consistent_turns_the_paper_wind_rule_into_worst_in_one_step(window):
    direction = widget(window, "track.wind_direction", QComboBox)
    assert direction.currentData() == "with_F_cn" and not direction.isEnabled()  # A2 and A5 fix it
    assert "No effect now" in direction.toolTip()
    note = widget(window, "track.wind_direction.note", QLabel)
    assert note.isVisibleTo(window.forms.track) and note.text() == "fixed by A2 and A5"
    _choose(widget(window, "method.variant", QComboBox), "consistent")
    assert window.wait_for_result()
    case = window.doc.case
    assert case.method == ykq_engine.Method.consistent() and case.track.wind_direction == "worst"
    assert window.doc.undo_stack.count() == 1
    assert direction.currentData() == "worst" and direction.isEnabled()
    assert not widget(window, "track.wind_direction.note", QLabel).isVisibleTo(window.forms.track)
    note = widget(window, "note", QLabel)
    assert note.isVisible() and "worst" in note.text() and "balance speed" in note.text()
    assert_plots_equal(window, engine(case))
    window.undo_action.trigger()
    assert window.wait_for_result()
    assert window.doc.case == PAPER and not note.isVisible()
    assert direction.currentData() == "with_F_cn" and not direction.isEnabled()


def test_wind_direction_and_limits_are_widgets_with_their_specs(window):
    direction = widget(window, "track.wind_direction", QComboBox)
    assert [direction.itemData(i) for i in range(direction.count())] == list(wind.DIRECTIONS)
    assert FIELDS["track.wind_direction"].meaning[1:40] in direction.toolTip()
    for key in ("limits.flange_angle_deg", "limits.flange_friction", "limits.yq_limit", "limits.prudhomme_alpha"):
        spin = widget(window, key, FieldSpin)
        spec = FIELDS[key]
        assert (spin.minimum(), spin.maximum()) == (spec.minimum, spec.maximum)
        assert spin.value() == window.doc.case.get(key)
        assert spec.meaning[1:30] in spin.toolTip()
    window.doc.reset(ykq_engine.Case())
    assert window.wait_for_result()
    _choose(direction, "interior")
    assert window.wait_for_result()
    assert window.doc.case.track.wind_direction == "interior"
    assert_plots_equal(window, engine(ykq_engine.Case().set("track.wind_direction", "interior")))
    spin = widget(window, "limits.yq_limit", FieldSpin)
    spin.setValue(1.2)
    assert window.wait_for_result()
    assert window.doc.case.limits.yq_limit == 1.2 and window.result.case.limits.yq_limit == 1.2


# -- point 4: typed values are taken or explained --------------------------------------------------

@pytest.mark.parametrize("typed, value, message", [
    ("-5", -5.0, "Must be between 100 and 350 m"),
    ("abc", "abc", "Must be a number (m) between 50 and 3000 m"),
    ("5000", 5000.0, "Must be between 50 and 3000 m"),
])
def test_a_typed_value_is_taken_and_the_engine_says_why_it_is_refused(window, qtbot, typed, value, message):
    if typed == "5000":  # with S given, R may go up to 3000 m
        widget(window, "track.overwidening_mm.auto", QCheckBox).setChecked(False)
        assert window.wait_for_result()
    spin = type_text(qtbot, window, "track.radius_m", typed)
    assert window.doc.case.track.radius_m == value and type(window.doc.case.track.radius_m) is type(value)
    assert spin.text().startswith(typed)  # shown as typed, never clamped or dropped
    assert spin.property("invalid") is True
    row = problem_row(window, "track.radius_m")
    assert row.isVisible() and row.text() == message
    assert window.problems and window.problems[0][:2] == ("track.radius_m", value)
    assert window.plots.stale
    window.undo_action.trigger()  # undoable like any edit
    assert window.wait_for_result()
    assert not row.isVisible() and not spin.property("invalid")


def test_a_decimal_comma_and_the_unit_may_be_typed(window, qtbot):
    type_text(qtbot, window, "track.radius_m", "212,5 m")
    assert window.doc.case.track.radius_m == 212.5 and not window.problems


def test_steps_stay_inside_the_range(window):
    spin = widget(window, "track.radius_m", FieldSpin)
    spin.stepBy(-20)  # 150 m in 10 m steps: to 50 m, the lowest radius (with S given)
    assert window.doc.case.track.radius_m == 50.0
    assert not (spin.stepEnabled() & QAbstractSpinBox.StepDownEnabled)


def test_radius_beyond_table_1_tells_to_untick_from_table_1(window, qtbot):
    type_text(qtbot, window, "track.radius_m", "500")
    auto = widget(window, "track.overwidening_mm.auto", QCheckBox)
    s_spin = widget(window, "track.overwidening_mm", QAbstractSpinBox)
    assert auto.isChecked() and auto.property("invalid") is True
    assert s_spin.text() == "\u2013"  # no stale 20.0 mm from Table 1
    r_row, s_row = problem_row(window, "track.radius_m"), problem_row(window, "track.overwidening_mm")
    assert r_row.isVisible() and r_row.text() == "Beyond Table 1, which gives the over-widening S up to 350 m: " \
        "see Over-widening S below"
    assert s_row.isVisible() and s_row.text().startswith("Untick \u201cfrom Table 1\u201d")
    assert "track.overwidening_mm" not in window.problems_label.text()
    assert "untick \u201cfrom Table 1\u201d" in window.problems_label.text()
    for name, symbol in (("clearance_mm", "\u03c3"), ("p_secant_m", "p_s")):
        lab = widget(window, f"derived.{name}", QLabel)
        assert lab.text().startswith(f"{symbol} = \u2013")
        assert "Not known" in lab.toolTip() and "untick" in lab.toolTip()
    auto.setChecked(False)  # what the message says: R = 500 m becomes valid
    assert window.wait_for_result()
    assert not window.problems and not s_row.isVisible() and not auto.property("invalid")
    s = window.doc.case.track.overwidening_mm  # the field's last value, now given
    assert s == 25.0 and s_spin.text() == "25.0 mm"
    assert widget(window, "derived.clearance_mm", QLabel).text() == "\u03c3 = 35.0 mm"
    assert "Not known" not in widget(window, "derived.clearance_mm", QLabel).toolTip()


# -- point 8: Open says which keys the file left out -----------------------------------------------

def test_open_names_the_keys_the_file_left_out(window, tmp_path):
    path = tmp_path / "partial.toml"
    path.write_text('name = "partial"\n[track]\nradius_m = 200.0\n', encoding="utf-8")
    assert window.open_file(path)
    assert window.wait_for_result()
    note = widget(window, "note", QLabel)
    assert note.isVisible() and "partial.toml" in note.text()
    for key in ("wagon", "contact", "speed", "method", "coupling", "track.half_gauge_m"):
        assert key in note.text(), key
    assert "track.radius_m" not in note.text()
    full = tmp_path / "full.toml"
    ykq_engine.save_case(PAPER, full)
    assert window.open_file(full)
    assert not note.isVisible()  # a complete file: no note


# -- point 10: rounding, widths, layout -------------------------------------------------------------

def test_every_derived_value_rounds_as_the_spec_says(shown_window):
    window = shown_window
    d = ykq_engine.derive(window.doc.case)
    for name, q in columns.DERIVED.items():
        for lab in window.forms.derived_labels.get(name, []):
            assert lab.text() == f"{q.display} = {q.format(getattr(d, name))} {q.unit}"
    assert widget(window, "derived.wind_kN").text() == "F_v = 1.043 kN"
    assert window.table.model.text(0, 2) == "-1.043"


def test_semicolon_csv_profile_through_the_gui(window, tmp_path):
    p = ykq_engine.s78()
    path = tmp_path / "semi.csv"
    path.write_text("lateral_mm;delta_r_mm\n" + "".join(
        f"{y!r};{d * 1.1!r}\n".replace(".", ",") for y, d in zip(p.lateral_mm, p.delta_r_mm, strict=True)))
    window.forms.load_profile(str(path))
    assert window.wait_for_result()
    np.testing.assert_allclose(window.doc.case.contact.profile.delta_r_mm, np.array(p.delta_r_mm) * 1.1)


def test_number_fields_of_a_tab_share_one_width_and_one_column(shown_window):
    window = shown_window
    for i, panel in enumerate((window.forms.wagon, window.forms.track, window.forms.contact, window.forms.method)):
        window.forms.setCurrentIndex(window.forms.indexOf(window.forms.widget(i)))
        spins = [s for s in panel.findChildren(FieldSpin)]
        if not spins:
            continue
        assert len({s.width() for s in spins}) == 1, panel
        assert len({s.mapTo(panel, s.rect().topLeft()).x() for s in spins}) == 1, panel


def test_the_coupling_tab_has_no_horizontal_scrollbar_with_five_cases(window):
    window.forms.setCurrentIndex(3)
    window.forms.coupling.add_button.click()
    assert window.wait_for_result()
    assert len(window.doc.case.couplings) == 5
    area = window.forms.widget(3)
    assert isinstance(area, QScrollArea)
    window.forms.coupling.adjustSize()
    from PySide6.QtWidgets import QApplication
    QApplication.processEvents()
    assert area.verticalScrollBar().isVisible()  # five cases need more height than there is
    assert not area.horizontalScrollBar().isVisible()
    assert area.widget().width() <= area.viewport().width()


def test_a_new_coupling_case_gets_a_label_of_its_own(window):
    labels_before = [c.label for c in window.doc.case.couplings]
    window.forms.coupling.add_preset.setCurrentIndex(0)  # "without": case (1)'s preset and label
    window.forms.coupling.add_button.click()
    assert window.wait_for_result()
    new = window.doc.case.couplings[4]
    assert new.preset == "without" and new.label == "case 5" and new.label not in labels_before
    assert widget(window, "coupling[5].label", QLineEdit).text() == "case 5"
    window.undo_action.trigger()
    window.forms.coupling.add_preset.setCurrentIndex(window.forms.coupling.add_preset.findData("b36_full"))
    window.doc.remove_coupling(3)  # (4) was b36_full: its label is free again
    window.forms.coupling.add_button.click()
    assert window.doc.case.couplings[-1].label == "maximum initial screw tightening"


def test_the_forms_use_the_height_at_1366x768(shown_window):
    """The Wagon and Track tabs fill most of the height under the tabs (no large empty area)."""
    window = shown_window
    for i in (0, 1):
        window.forms.setCurrentIndex(i)
        area = window.forms.widget(i)
        panel = area.widget()
        used = max(w.geometry().bottom() for w in panel.children() if hasattr(w, "geometry") and w.isWidgetType()
                   and w.isVisible())
        assert used >= 0.6 * area.viewport().height(), (i, used, area.viewport().height())


def test_a_value_out_of_range_gives_no_runtime_warning(window, qtbot, recwarn):
    type_text(qtbot, window, "track.radius_m", "-5")
    assert window.doc.case.track.radius_m == -5.0
    assert widget(window, "derived.vmax_kmh", QLabel).text() == "V_max = \u2013 km/h"
    assert not [w for w in recwarn.list if issubclass(w.category, RuntimeWarning)]


def test_undo_texts_carry_the_unit(window):
    window.doc.edit("track.radius_m", 187.5)
    assert window.doc.undo_stack.undoText() == "Curve radius R = 187.5 m"
    window.doc.edit("study.key", "coupling[4].force_kN")
    window.doc.edit("study.start", 120.0)
    assert window.doc.undo_stack.undoText() == "Study: from = 120 kN"  # the swept input's unit
    window.doc.edit("study.count", 9)
    assert window.doc.undo_stack.undoText() == "Study: values = 9"
    window.doc.edit("track.cant_mm", None)
    window.doc.edit("track.cant_mm", 40.0)
    window.doc.edit("track.cant_mm", None)
    assert window.doc.undo_stack.undoText() == "Cant h = from rule"
