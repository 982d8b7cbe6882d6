"""The edited case, its file and its undo history.

A ``Case`` is immutable, so every edit is a ``CaseCommand`` holding the case before and after:
undo and redo swap whole cases. Consecutive spin-box steps of one field merge into one command.

Two edits carry a second change in the same command (one undo step):

* the name rule (``labels.modified_name``): the first edit of a case still named as the paper's
  case renames it "… — modified" (a case opened under the paper's name with other inputs is
  named so at once: ``named``);
* switching the ``paper`` variant to ``consistent`` turns the paper's wind rule ``with_F_cn``
  (the wind turns round at the balance speed, where Y1 jumps) into ``worst``, and says so
  (``notice``).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from PySide6.QtCore import QObject, Signal
from PySide6.QtGui import QUndoCommand, QUndoStack

import ykq_engine
from ykq_engine import Case, wind
from ykq_engine.case import parse_coupling_key
from ykq_engine.coupling.loads import PRESETS

from .labels import WIND_DIRECTIONS, edit_text, label, modified_name


def named(case: Case) -> Case:
    """``case`` under the name the name rule gives it (``labels.modified_name``): a case opened
    from a file, or given on the command line, that keeps the paper's name (or takes it by
    default) but whose inputs differ from the paper case's is "… — modified" at once, and one
    named "… — modified" whose inputs are the paper's is the paper case. Opening it does not
    make the document modified: the file's inputs are unchanged (a Save writes the name shown)."""
    name = modified_name(case)
    return case if name == case.name else replace(case, name=name)


class CaseCommand(QUndoCommand):
    ID = 1701

    def __init__(self, doc: CaseDocument, old: Case, new: Case, text: str, merge_key: str | None):
        super().__init__(text)
        self.doc, self.old, self.new, self.merge_key = doc, old, new, merge_key

    def id(self) -> int:
        return self.ID

    def mergeWith(self, other) -> bool:
        if not isinstance(other, CaseCommand) or self.merge_key is None or other.merge_key != self.merge_key:
            return False
        self.new = other.new
        self.setObsolete(self.new == self.old)  # steps that cancel out: no command, not modified
        return True

    def redo(self) -> None:
        self.doc._set_case(self.new)

    def undo(self) -> None:
        self.doc._set_case(self.old)


class CaseDocument(QObject):
    """Holds the case being edited. ``changed`` is emitted after every change of the case."""

    changed = Signal()
    pathChanged = Signal()
    #: a note for the user about what just happened to the case ("" takes the note away)
    notice = Signal(str)

    def __init__(self, case: Case | None = None, parent=None):
        super().__init__(parent)
        self.case = named(case if case is not None else ykq_engine.paper_case())
        self.path: Path | None = None
        self.undo_stack = QUndoStack(self)
        self._notice_index: int | None = None  # the undo index of the edit a notice is about
        self.undo_stack.indexChanged.connect(self._index_changed)

    # -- edits (each one undoable) --------------------------------------------------------
    def edit(self, key: str, value, stepped: bool = False) -> bool:
        """Set one field (``track.radius_m``, ``coupling[2].force_kN``). Returns whether the
        case changed. A coupling key beyond the case's couplings (a late commit from a removed
        row) changes nothing."""
        ck = parse_coupling_key(key)
        if ck is not None and not 0 <= ck[0] < len(self.case.couplings):
            return False
        old = self.case.get(key)
        if old == value and type(old) is type(value):
            return False
        new = self.case.set(key, value)
        text = edit_text(self.case, key, value)
        wind_switched = (key == "method.variant" and value == "consistent" and self.case.method.variant == "paper"
                         and self.case.track.wind_direction == wind.PAPER)
        if wind_switched:
            new = new.set("track.wind_direction", wind.DEFAULT)
            text += f", {label('track.wind_direction')} = {wind.DEFAULT}"
        changed = self.push(new, text, key if stepped else None)
        if changed and wind_switched:
            self.notify(
                f"Variant consistent: the wind direction is now \u201c{WIND_DIRECTIONS[wind.DEFAULT]}\u201d. "
                f"It was \u201c{WIND_DIRECTIONS[wind.PAPER]}\u201d, the paper's rule, which turns the wind round "
                "at the balance speed, where Y\u2081 jumps (the paper variant's A2 and A5 did not use it). "
                "Undo restores both; the Track tab sets the direction.", about_last_edit=True)
        return changed

    def apply_preset(self, index: int, preset_key: str) -> bool:
        return self.push(self.case.set(f"coupling[{index + 1}].preset", preset_key),
                         f"coupling ({index + 1}) from preset {PRESETS[preset_key].label}")

    def add_coupling(self, preset_key: str) -> bool:
        """Add a case made from the preset, its F from the source the case's other B36 cases use
        (``Case.coupling_from_preset``: entered in the paper case, the geometry in a new case). Its
        label is the preset's, unless another case has that label already: then "case n" (n its
        number), so that no two cases read the same."""
        used = {c.label for c in self.case.couplings}
        label_ = PRESETS[preset_key].label
        n = len(self.case.couplings) + 1
        while label_ in used:
            label_, n = f"case {n}", n + 1
        c = self.case.coupling_from_preset(preset_key, label_)  # F from the source the other B36 cases use
        return self.push(replace(self.case, couplings=self.case.couplings + (c,)), f"add coupling case {c.label}")

    def remove_coupling(self, index: int) -> bool:
        removed = self.case.couplings[index]
        return self.push(self.case.remove_coupling(index), f"remove coupling case {removed.label}")

    def set_profile(self, profile) -> bool:
        return self.push(self.case.set("contact.profile", profile), f"wheel profile {profile.name}")

    def push(self, new: Case, text: str, merge_key: str | None = None) -> bool:
        """One undoable change to ``new``; the name rule (``labels.modified_name``) is part of it."""
        if new == self.case:
            return False
        new = replace(new, name=modified_name(new))
        self.undo_stack.push(CaseCommand(self, self.case, new, text, merge_key))
        return True

    # -- notes for the user ----------------------------------------------------------------
    def notify(self, text: str, about_last_edit: bool = False) -> None:
        """Emit ``notice(text)``; a note about the last edit goes away when that edit is undone."""
        self._notice_index = self.undo_stack.index() if about_last_edit else None
        self.notice.emit(text)

    def _index_changed(self, index: int) -> None:
        if self._notice_index is not None and index < self._notice_index:
            self._notice_index = None
            self.notice.emit("")

    # -- whole documents (not undoable: they reset the history) ---------------------------
    def reset(self, case: Case, path: Path | None = None) -> None:
        self.undo_stack.clear()
        self.path = Path(path) if path is not None else None
        self._set_case(named(case))
        self.undo_stack.setClean()
        self.pathChanged.emit()

    def mark_saved(self, path: Path) -> None:
        self.path = Path(path)
        self.undo_stack.setClean()
        self.pathChanged.emit()

    @property
    def modified(self) -> bool:
        return not self.undo_stack.isClean()

    def _set_case(self, case: Case) -> None:
        self.case = case
        self.changed.emit()
