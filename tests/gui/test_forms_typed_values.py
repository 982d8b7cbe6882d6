"""ykq_gui.forms (with fields and labels): no typed value, however wrong, raises an exception in
the window (sys.excepthook is never called); every field is found by its objectName, which is
its case-file key. A problem whose key has no field row is shown on the panel it belongs to."""

import sys

import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QAbstractSpinBox, QLineEdit

import ykq_engine
from ykq_engine import FIELDS
from ykq_engine.case import spec_key
from ykq_gui import labels as L
from ykq_gui.fields import FieldSpin

GARBAGE = ("abc", "nan", "-inf", "1e999", "-1e308", "12,5,3", "\u2212", "0x10")


@pytest.fixture
def hook(monkeypatch):
    """Every call of sys.excepthook (an exception in a slot or a virtual method), recorded."""
    calls = []
    monkeypatch.setattr(sys, "excepthook", lambda *exc: calls.append(exc))
    return calls


def _type(qtbot, win, spin, text):
    """Type ``text`` over the field's text and press Enter (a text QTest cannot type, with a
    non-ASCII character, is inserted as a paste would)."""
    spin.setFocus()
    spin.lineEdit().selectAll()
    if text.isascii():
        qtbot.keyClicks(spin.lineEdit(), text)
    else:
        spin.lineEdit().insert(text)
    qtbot.keyClick(spin.lineEdit(), Qt.Key_Return)
    win.wait_for_result()


def _spins(win):
    """Every number field of the window whose objectName is a case key (forms and Study tab)."""
    out = []
    for spin in win.findChildren(FieldSpin):
        key = spin.objectName()
        if key.startswith("study.") or spec_key(key) in FIELDS:
            out.append(spin)
    return out


def _in_range(spin) -> list[str]:
    lo, hi = spin.minimum(), spin.maximum()
    return [f"{lo:g}", f"{(lo + hi) / 2:g}", f"{hi:g}", f"{hi * 10 + 1:g}"]


def _described(calls):
    """Each exception once: its type, message and where it was raised."""
    import traceback
    out = []
    for kind, exc, tb in calls:
        where = traceback.extract_tb(tb)[-1] if tb is not None else None
        text = f"{kind.__name__}: {exc}" + (f" at {where.filename}:{where.lineno} in {where.name}" if where else "")
        if text not in out:
            out.append(text)
    return out


def test_garbage_and_in_range_values_in_every_field_raise_nothing(window, qtbot, hook):
    win = window
    spins = _spins(win)
    keys = {s.objectName() for s in spins}
    # every kind of number field is there: forms, coupling rows, coupling geometry, Study tab
    assert {"track.radius_m", "coupling[4].force_kN", "coupling_geometry.screw_tightening_range_mm",
            "contact.friction_c1", "study.start"} <= keys, keys
    assert len(spins) >= 60
    for spin in spins:
        if not spin.isEnabled() or spin.isReadOnly():
            continue
        for text in (*GARBAGE, *_in_range(spin)):
            _type(qtbot, win, spin, text)
        _type(qtbot, win, spin, "abc")  # left wrong while every other field is typed into
    assert not hook, _described(hook)
    # the case holds the texts typed; the window says what is wrong, nothing raised
    assert win.doc.case.get("coupling_geometry.screw_tightening_range_mm") == "abc"
    assert win.problems_label.isVisible()
    for _ in range(win.doc.undo_stack.count()):  # undo everything: each step redraws
        win.doc.undo_stack.undo()
    win.wait_for_result()
    assert not hook, _described(hook)
    assert win.doc.case == ykq_engine.paper_case()


def test_a_text_in_the_tightening_range_leaves_later_edits_working(window, qtbot, hook):
    """'abc' in coupling_geometry.screw_tightening_range_mm raised a TypeError in the coupling
    rows' refresh on every later edit; the rows now show a dash for t at a tightening level."""
    win = window
    new = ykq_engine.Case()  # the B36 presets with F from the coupling geometry at their levels
    assert new.couplings[3].force_from == "geometry" and new.couplings[3].tightening == "full"
    win.doc.reset(new)
    win.wait_for_result()
    spin = win.findChild(QAbstractSpinBox, "coupling_geometry.screw_tightening_range_mm")
    _type(qtbot, win, spin, "abc")
    for value in ("200", "250", "150"):
        _type(qtbot, win, win.findChild(QAbstractSpinBox, "track.radius_m"), value)
    assert not hook, _described(hook)
    t = win.findChild(QAbstractSpinBox, "coupling[4].tightening_mm")
    assert t.text() == "\u2013"  # the level's t is not known while the range is a text
    assert any("coupling_geometry.screw_tightening_range_mm" in ln for ln in win.problems_label.text().splitlines())


@pytest.mark.parametrize("key, panel", [
    ("coupling_geometry.buffer.stroke_mm", "coupling"),
    ("contact.profile", "contact"),
    ("contact.profile.lateral_mm", "contact"),
    ("wagon.nonsense", "wagon"),
])
def test_a_problem_without_a_field_row_is_shown_on_its_panel(window, hook, key, panel):
    """labels.field_message raised KeyError for keys that are not FIELDS (the buffer
    characteristic's points, the wheel/rail pair), so the problem was never shown."""
    message = "must rise strictly" if "buffer" in key else "has no flange contact within 0..15 mm"
    assert L.field_message((key, 3.0, message)) == message[:1].upper() + message[1:]
    window.forms.mark_problems([(key, 3.0, message)])
    label = window.findChild(type(window.problems_label), f"panel.{panel}.problems")
    assert label is not None and not label.isHidden()
    assert label.text() == f"{key} = 3: {message}"
    assert not hook, _described(hook)
    window.forms.mark_problems([])
    assert label.text() == "" and label.isHidden()


def test_a_coupling_case_problem_is_shown_in_its_row(window, hook):
    window.forms.mark_problems([("coupling[2].force_kN", -5.0, "must be between 0 and 5000 kN")])
    row = window.findChild(type(window.problems_label), "coupling[2].problem")
    assert row.text() == "coupling[2].force_kN = -5: must be between 0 and 5000 kN" and not row.isHidden()
    assert window.findChild(QAbstractSpinBox, "coupling[2].force_kN").property("invalid")
    assert not hook


def test_a_long_value_is_shown_shortened(shown_window):
    text = "x" * 100_000
    line = L.problem_text(("track.wind_direction", text, "must be one of worst, exterior"))
    assert len(line) < 200 and line.startswith("track.wind_direction = 'xxxx") and "(100002 characters)" in line
    assert L.problem_text(("track.radius_m", 99.0, "must be between 100 and 350 m")) == \
        "track.radius_m = 99: must be between 100 and 350 m"


def test_names_and_labels_are_single_lines(window, qtbot, hook):
    """A pasted name or label with line breaks or control characters is kept as one line (each
    run of them a space): the engine refuses such names in a case file, and a name reaches the
    window title."""
    name = window.findChild(QLineEdit, "name")
    name.setFocus()
    name.selectAll()
    name.insert("x\nverdict: PASS (forged)\x1b]0;t\x07")
    qtbot.keyClick(name, Qt.Key_Return)
    window.wait_for_result()
    assert window.doc.case.name == "x verdict: PASS (forged) ]0;t"
    label = window.findChild(QLineEdit, "coupling[1].label")
    label.setFocus()
    label.selectAll()
    label.insert("a\r\nb\tc")
    qtbot.keyClick(label, Qt.Key_Return)
    window.wait_for_result()
    assert window.doc.case.couplings[0].label == "a b c"
    assert not hook


def test_the_window_title_never_holds_control_characters(qtbot):
    from dataclasses import replace

    import ykq_gui
    win = ykq_gui.create_window(replace(ykq_engine.paper_case(), name="x\x1b]0;pwned\x07y\nz"))
    qtbot.addWidget(win, before_close_func=lambda w: w.doc.undo_stack.setClean())
    title = win.windowTitle()
    assert "\x1b" not in title and "\x07" not in title and "\n" not in title
    assert title.startswith("x\\x1b]0;pwned\\x07y\\nz")
