"""Edits reach the case they were typed into, and only real edits make the document modified:
focused editors in coupling rows that are rebuilt, typed-but-uncommitted text, no-op edits."""

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QAbstractSpinBox, QLineEdit, QMessageBox

import ykq_engine

from .helpers import focus, type_label, widget


def test_undo_of_add_case_with_focus_in_the_new_row(window, qtbot):
    window.forms.coupling.add_button.click()
    assert window.wait_for_result()
    edit = focus(qtbot, window, "coupling[5].label", QLineEdit)
    qtbot.keyClicks(edit, " typed")
    window.undo_action.trigger()  # the row goes while its editor has focus: no IndexError, no edit
    assert window.wait_for_result()
    assert window.doc.case == ykq_engine.paper_case()
    assert window.doc.undo_stack.count() == 1 and window.doc.undo_stack.index() == 0
    assert not window.doc.modified
    assert window.findChild(QLineEdit, "coupling[5].label") is None


def test_rows_rebuilt_with_focus_in_a_kept_row_do_not_edit_the_new_case(window, qtbot):
    window.forms.coupling.add_button.click()
    assert window.wait_for_result()
    edit = focus(qtbot, window, "coupling[2].label", QLineEdit)
    qtbot.keyClicks(edit, " typed")
    window.undo_action.trigger()
    assert window.wait_for_result()
    assert window.doc.case == ykq_engine.paper_case()  # the typing belonged to the removed rows
    assert window.doc.undo_stack.index() == 0


def test_open_with_focus_in_a_coupling_label_opens_the_file_unchanged(window, qtbot, tmp_path, monkeypatch):
    path = tmp_path / "three.toml"
    three = ykq_engine.Case(couplings=ykq_engine.paper_case().couplings[:3])
    ykq_engine.save_case(three, path)
    edit = focus(qtbot, window, "coupling[2].label", QLineEdit)
    qtbot.keyClicks(edit, " typed")
    asked = []
    monkeypatch.setattr(QMessageBox, "question", staticmethod(lambda *a, **k: asked.append(a) or QMessageBox.Discard))
    assert window.open_file(path)
    assert window.wait_for_result()
    assert window.doc.case == three
    assert not window.doc.modified and window.doc.undo_stack.count() == 0
    assert widget(window, "coupling[2].label", QLineEdit).text() == three.couplings[1].label


def test_edit_of_a_coupling_beyond_the_case_is_ignored(window):
    assert window.doc.edit("coupling[9].label", "x") is False
    assert window.doc.edit("coupling[5].force_kN", 10.0) is False
    assert window.doc.undo_stack.count() == 0
