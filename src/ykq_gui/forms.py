"""The input forms, grouped as a user thinks of the problem: wagon, track (with the speed grid),
wheel and rail, coupling cases, method. Every input widget's ``objectName`` is its case-file key
(``track.radius_m``, ``coupling[2].force_kN``). The forms emit edit requests; the main window
turns them into undoable commands on the document and calls ``refresh`` with the new case."""

from __future__ import annotations

import contextlib

from PySide6.QtCore import Qt, Signal
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QFormLayout,
    QFrame,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QScrollArea,
    QSizePolicy,
    QTabWidget,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from ykq_engine import load_profile_csv
from ykq_engine.case import MAX_NAME_CHARS, parse_coupling_key

from . import labels as L
from .fields import DerivedLabel, FieldSpin, OptionalField
from .panels.base import Panel, one_line
from .panels.coupling import CouplingPanel, CouplingRow
from .panels.method import MethodPanel
from .panels.track import TrackPanel
from .panels.wagon import WagonPanel
from .panels.wheelrail import WheelRailPanel
from .wheel import wheel_scrolls_panel


def _scrolled(inner: QWidget) -> QScrollArea:
    area = QScrollArea()
    area.setWidgetResizable(True)
    area.setFrameShape(QFrame.Shape.NoFrame)
    area.setWidget(inner)
    wheel_scrolls_panel(area)  # the wheel over a diagram scrolls the panel (wheel.py)
    return area


class CaseHeader(QWidget):
    """Above the tabs: the case name (an undoable field, ``objectName`` "name") and a note that
    says what just happened to the case (File > New, Open, a variant switch); the note stays
    until it is closed or replaced (or the edit it is about is undone)."""

    def __init__(self, forms: CaseForms):
        super().__init__()
        self.forms = forms
        self.setObjectName("case.header")
        lay = QVBoxLayout(self)
        lay.setContentsMargins(6, 4, 6, 2)
        row = QHBoxLayout()
        caption = QLabel(L.label("name"), self)
        caption.setToolTip(L.tooltip("name"))
        self.name = QLineEdit(self)
        self.name.setObjectName("name")
        self.name.setMaxLength(MAX_NAME_CHARS)
        self.name.setToolTip(f"{L.tooltip('name')}<br>{L.NAME_RULE}")
        self.name.editingFinished.connect(self._name_done)
        caption.setBuddy(self.name)
        row.addWidget(caption)
        row.addWidget(self.name, 1)
        lay.addLayout(row)
        self.note_box = QFrame(self)
        self.note_box.setObjectName("note.box")
        self.note_box.setFrameShape(QFrame.Shape.StyledPanel)
        self.note_box.setStyleSheet("QFrame#note\\.box { background: #e3f2fd; border: 1px solid #90caf9; "
                                    "border-radius: 3px; }")
        nb = QHBoxLayout(self.note_box)
        nb.setContentsMargins(6, 3, 3, 3)
        self.note = QLabel(self.note_box)
        self.note.setObjectName("note")
        self.note.setWordWrap(True)
        self.note.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        # wrap, never widen the column
        self.note.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        close = QToolButton(self.note_box)
        close.setObjectName("note.close")
        close.setText("\u00d7")
        close.setAutoRaise(True)
        close.setToolTip("Close this note")
        close.clicked.connect(lambda: self.show_note(""))
        nb.addWidget(self.note, 1)
        nb.addWidget(close, 0, Qt.AlignmentFlag.AlignTop)
        lay.addWidget(self.note_box)
        self.note_box.hide()

    def _name_done(self) -> None:
        if not self.name.isModified():
            return  # Return or focus out without typing: no edit
        self.name.setModified(False)
        self.forms.edit("name", one_line(self.name.text()), False)

    def show_name(self, name) -> None:
        if self.name.text() != name and not (self.name.hasFocus() and self.name.isModified()):
            self.name.setText(str(name))
            self.name.setCursorPosition(0)

    def show_note(self, text: str) -> None:
        self.note.setText(text)
        self.note_box.setVisible(bool(text))


class CaseForms(QTabWidget):
    """All input forms as tabs (and the case name above them: ``header``, which the window
    places). Signals carry edit requests to the main window."""

    edited = Signal(str, object, bool)  # key, value (None = derive), stepped
    presetRequested = Signal(int, str)
    addRequested = Signal(str)
    removeRequested = Signal(int)
    profileRequested = Signal(object)
    profileError = Signal(str)

    def __init__(self, parent=None) -> None:
        super().__init__(parent)
        self.setObjectName("forms")
        self.spins: dict[str, FieldSpin] = {}
        self.optionals: dict[str, OptionalField] = {}
        self.checks: dict[str, QCheckBox] = {}
        self.combos: dict[str, QComboBox] = {}
        self.derived_labels: dict[str, list[DerivedLabel]] = {}
        self.problem_rows: dict[str, tuple[QFormLayout, QLabel]] = {}
        self.header = CaseHeader(self)
        self.wagon = WagonPanel(self)
        self.track = TrackPanel(self)
        self.contact = WheelRailPanel(self)
        self.coupling = CouplingPanel(self)
        self.method = MethodPanel(self)
        for panel, title in ((self.wagon, "Wagon"), (self.track, "Track"), (self.contact, "Wheel && rail"),
                             (self.coupling, "Coupling"), (self.method, "Method")):
            panel.align_columns()
            name = next(k for k, v in vars(self).items() if v is panel)
            panel.problems.setObjectName(f"panel.{name}.problems")  # panel.wagon.problems ...
            self.addTab(_scrolled(panel), title)
        self._case = None
        self._marked = True
        self._refreshing = False

    def edit(self, key: str, value, stepped: bool = False) -> None:
        if self._refreshing:
            return  # a widget committing while the forms show another case (focus out of a removed row)
        self.edited.emit(key, value, bool(stepped))

    def show_note(self, text: str) -> None:
        self.header.show_note(text)

    def load_profile(self, path: str) -> None:
        try:
            prof = load_profile_csv(path)
        except ValueError as exc:
            self.profileError.emit(str(exc))
            return
        self.profileRequested.emit(prof)

    def refresh(self, case, derived) -> None:
        """Show ``case`` in every widget (no edit signals); ``derived`` may be None."""
        self._refreshing = True
        try:
            self._refresh(case, derived)
        finally:
            self._refreshing = False

    def _refresh(self, case, derived) -> None:
        self._case = case
        self.header.show_name(case.name)
        for key, spin in self.spins.items():
            spin.show_value(case.get(key))
        for key, w in self.optionals.items():
            rule = getattr(w, "derived_of", None)  # a value of the rule that Derived does not hold
            if derived is None:
                d = None
            else:
                d = rule(case, derived) if rule is not None else getattr(derived, w.derived_name)
            w.show_value(case.get(key), d)
        for key, cb in self.checks.items():
            cb.blockSignals(True)
            cb.setChecked(bool(case.get(key)))
            cb.blockSignals(False)
        self.track.show_wind(case)
        self.method.show_method(case.method)
        self.coupling.show_couplings(case.couplings)
        # TypeError, ValueError: a typed text where the Wheel & rail tab formats a number
        # (limits.flange_angle_deg in its figures): its field is marked; the tab keeps what it showed
        with contextlib.suppress(TypeError, ValueError):
            self.contact.show_case(case, derived)
        for name, labels in self.derived_labels.items():
            value = getattr(derived, name) if derived is not None else None
            for lab in labels:
                lab.show_value(value)

    def refresh_couplings(self) -> None:
        if self._case is not None:
            self.coupling.show_couplings(self._case.couplings)

    def field_widgets(self):
        """Every widget whose objectName is a case key (or key prefix), the name's too."""
        yield self.header.name
        for w in self.findChildren(QWidget):
            name = w.objectName()
            keyed = name and "." in name or name.startswith("coupling[")
            own = name.startswith("derived.") or name.startswith("qt_") or name.endswith(".problem")
            if keyed and not own:
                yield w

    #: the panel of an input by the start of its key (the rest: the coupling tab's own rules)
    _PANELS = (("wagon.", "wagon"), ("limits.flange_angle_from_profile", "contact"), ("limits.", "wagon"),
               ("twist.", "wagon"),
               ("track.", "track"), ("speed.", "track"), ("contact", "contact"), ("method.coupling_model", "coupling"),
               ("method.", "method"), ("coupling_geometry", "coupling"), ("coupling", "coupling"))

    def _holder_of(self, key: str) -> Panel | CouplingRow | None:
        """Where a problem of ``key`` that has no field row is shown: the coupling row of
        ``coupling[n].x``, else the panel of the key's section; None for keys of no panel (the
        name above the tabs, the study's settings: the problems line below lists every problem)."""
        ck = parse_coupling_key(key)
        if ck is not None and 0 <= ck[0] < len(self.coupling.rows):
            return self.coupling.rows[ck[0]]
        for start, panel in self._PANELS:
            if key.startswith(start):
                return getattr(self, panel)
        return None

    def mark_problems(self, problems) -> None:
        """Red border on every widget a problem names, the engine's message below its field
        (with the range, and for a radius beyond Table 1 what to untick), and the reason on
        every derived value the engine could not give; clears the others."""
        problems = list(problems or ())
        keys = [str(k) for k, _, _ in problems]
        if not keys and not self._marked:
            return
        self._marked = bool(keys)
        table1 = [p for p in problems if L.beyond_table1(p)]
        if table1:
            keys.append("track.overwidening_mm.auto")  # the box to untick
        for w in self.field_widgets():
            name = w.objectName()
            bad = any(k == name or k.startswith(name + ".") for k in keys) and not isinstance(w, CouplingRow)
            if bool(w.property("invalid")) != bad:
                w.setProperty("invalid", bad)
                w.style().unpolish(w)
                w.style().polish(w)
                w.update()
        messages: dict[str, list[str]] = {}
        # a panel or a coupling row -> its problems without a row
        elsewhere: dict[Panel | CouplingRow, list[str]] = {}
        for p in problems:
            key = str(p[0])
            if key in self.problem_rows:
                messages.setdefault(key, []).append(L.field_message(p))
                continue
            holder = self._holder_of(key)
            if holder is not None:
                elsewhere.setdefault(holder, []).append(L.problem_text(p))
        if table1:
            messages.setdefault("track.overwidening_mm", []).append(L.TABLE1_HINT)
        for key, (form, label) in self.problem_rows.items():
            text = "\n".join(messages.get(key, ()))
            if label.text() != text:
                label.setText(text)
            form.setRowVisible(label, bool(text))
        holders: list[Panel | CouplingRow] = [self.wagon, self.track, self.contact, self.coupling, self.method,
                                               *self.coupling.rows]
        for holder in holders:
            holder.show_problems(elsewhere.get(holder, []))
        reasons = [L.problem_text(p) for p in problems]
        for labels in self.derived_labels.values():
            for lab in labels:
                lab.explain_unknown(reasons)
        # the tab holding a bad field shows it too
        for i in range(self.count()):
            page = self.widget(i)
            assert page is not None  # i < count()
            bad = any(bool(w.property("invalid")) for w in page.findChildren(QWidget))
            title = self.tabText(i).rstrip(" \u26a0")
            new = title + (" \u26a0" if bad else "")
            if new != self.tabText(i):  # a new tab text re-lays out the tab bar: only on change
                self.setTabText(i, new)
