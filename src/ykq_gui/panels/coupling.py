"""The Coupling tab: the coupling cases (ERRI B36 RP 32 presets, entered or from the coupling
geometry), the coupling model and the coupling geometry."""

from __future__ import annotations

import logging
import math
from typing import TYPE_CHECKING

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QApplication,
    QCheckBox,
    QComboBox,
    QFileDialog,
    QFormLayout,
    QGridLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QMessageBox,
    QPushButton,
    QSizePolicy,
    QVBoxLayout,
    QWidget,
)

from ykq_engine import FIELDS
from ykq_engine.case import MAX_COUPLING_CASES, MAX_LABEL_CHARS
from ykq_engine.columns import COUPLING as COUPLING_QUANTITIES, format_number
from ykq_engine.coupling import geometry as cg, loads as engine_coupling
from ykq_engine.coupling.loads import B36_PRESETS, PRESETS, WITHOUT_MOMENT

from .. import labels as L
from ..coupling_plot import CouplingForcePlot
from ..fields import FieldSpin
from .base import Panel, one_line, show_lines

_log = logging.getLogger(__name__)

if TYPE_CHECKING:  # the tab widget that holds the panels (types only: it imports them)
    from ..forms import CaseForms

PRESET_ORDER = (WITHOUT_MOMENT, *B36_PRESETS)
FORCE_SOURCE_TEXT = {"entered": "F_TLC and BG as entered (paper)",
                     "geometry": "F from the coupling geometry at R"}
TIGHTENING_TEXT = {"none": "screw not tightened (t = 0)", "half": "screw half tightened (t = S\u1d39)",
                   "full": "screw fully tightened (t = 2S\u1d39)", "entered": "screw tightened by t ="}
MODEL_TEXT = {"worst": "worst of the ends (front, rear, both): each output the worse",
              "front_end": "front end angled (paper): curve entry, M_TLC turns the nose inwards",
              "rear_end": "rear end angled: curve exit, M_TLC turns the nose outwards",
              "both_ends": "both ends, uniform curve: couples cancel"}
#: the coupling-geometry inputs of the tab and their captions (ykq_engine.input_labels.LABELS)
GEOMETRY_CAPTIONS = {k: L.LABELS[k] for k in L.LABELS if k.startswith("coupling_geometry.")}
#: decimals of the computed C_T [mm], F [kN], M_TLC [kN m], F_c [kN] below each case (the paper
#: gives C_T to 1 mm and F to 1 kN; the workbook and the coupling CSV hold the full values)
RESULT_DECIMALS = 1
#: decimals of the coupling-geometry fields (fields.py's default is 3)
_GEOMETRY_DECIMALS = {"mm": 1, "kN": 1, "m": 3, "kN/mm": 3}
_ROW_CAPTIONS = {"compression_mm": "C_T", "force_kN": "F_TLC", "bg_m": "BG", "tightening_mm": "t",
                 "train_force_kN": "Train force Z"}


def _combo(parent, name: str, items: dict, tip: str) -> QComboBox:
    box = QComboBox(parent)
    box.setObjectName(name)
    box.setToolTip(tip)
    # long texts do not widen the tab
    box.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon)
    box.setMinimumContentsLength(14)
    for value, text in items.items():
        box.addItem(text, value)
    return box


def _select(box: QComboBox, value) -> None:
    box.blockSignals(True)
    box.setCurrentIndex(max(0, box.findData(value)))
    box.blockSignals(False)


def _read_only(spin: FieldSpin, on: bool) -> None:
    """A spin box that shows a value the engine computes (read-only, no arrows) or an input."""
    if spin.isReadOnly() != on:
        spin.setReadOnly(on)
        spin.setButtonSymbols(FieldSpin.ButtonSymbols.NoButtons if on else FieldSpin.ButtonSymbols.UpDownArrows)
        spin.setProperty("derived", on)


class CouplingRow(QGroupBox):
    """One coupling case: on/off, name, preset, where F comes from (entered / the coupling
    geometry with the screw tightening), C_T, F_TLC, BG (or the geometric lever), the train force
    Z, remove; and, read-only, C_T, F and M_TLC at the case's radius (``coupling.loads.loads``)."""

    #: its fields line up in its own grid, not in the panel's column (``Panel.align_columns``)
    aligns_own_columns = True

    def __init__(self, forms: CaseForms, index: int):
        super().__init__(f"({index + 1})")
        self.forms, self.index = forms, index
        n = index + 1
        pre = f"coupling[{n}]"
        self.setObjectName(pre)
        grid = QGridLayout(self)
        grid.setVerticalSpacing(4)
        self.enabled = QCheckBox("on", self)
        self.enabled.setObjectName(f"{pre}.enabled")
        self.enabled.setToolTip("Compute and draw this coupling case")
        self.enabled.toggled.connect(lambda on: forms.edit(f"{pre}.enabled", bool(on), False))
        self.label = QLineEdit(self)
        self.label.setObjectName(f"{pre}.label")
        self.label.setMaxLength(MAX_LABEL_CHARS)
        self.label.setToolTip(f"<b>{pre}.label</b><br>Name of the coupling case (legend and table)")
        self.label.editingFinished.connect(self._label_done)
        self.remove = QPushButton("Remove", self)
        self.remove.setObjectName(f"{pre}.remove")
        self.remove.setToolTip("Remove this coupling case")
        self.remove.clicked.connect(lambda: forms.removeRequested.emit(self.index))
        self.preset = QComboBox(self)
        self.preset.setObjectName(f"{pre}.preset")
        self.preset.setToolTip("ERRI B36 RP 32 screw-coupling preset: fills C_T, F_TLC, BG and the tightening")
        for p in PRESET_ORDER:
            self.preset.addItem(p.label, p.key)
        self.preset.addItem("custom values", "custom")
        self.preset.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon)
        self.preset.setMinimumContentsLength(14)
        self.preset.activated.connect(self._preset_chosen)
        self.force_from = _combo(self, f"{pre}.force_from", FORCE_SOURCE_TEXT, L.tooltip(f"{pre}.force_from"))
        self.force_from.activated.connect(
            lambda i: forms.edit(f"{pre}.force_from", self.force_from.itemData(i), False))
        self.tightening = _combo(self, f"{pre}.tightening", TIGHTENING_TEXT, L.tooltip(f"{pre}.tightening"))
        self.tightening.activated.connect(
            lambda i: forms.edit(f"{pre}.tightening", self.tightening.itemData(i), False))
        self.spins: dict[str, FieldSpin] = {}
        for name in ("compression_mm", "force_kN", "bg_m", "tightening_mm", "train_force_kN"):
            spin = FieldSpin(f"{pre}.{name}", self)
            spin.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Fixed)  # may shrink to its minimum
            spin.committed.connect(forms.edit)
            self.spins[name] = spin
        self.bg_auto = QCheckBox("geometric BG", self)
        self.bg_auto.setObjectName(f"{pre}.bg_m.auto")
        self.bg_auto.setToolTip("On: BG is the geometric lever M_TLC/F_TLC of the coupling geometry (CG10); "
                                "off: the BG entered (with F from the geometry only)")
        self.bg_auto.toggled.connect(self._bg_auto_toggled)
        # what the engine computes at the case's radius: C_T, F, M_TLC (and F_c, both ends)
        self.results: dict[str, QLabel] = {}
        for q in COUPLING_QUANTITIES:
            if q.key == "BG_m":
                continue  # BG is in its spin box
            lab = QLabel(self)
            lab.setObjectName(f"derived.{pre}.{q.key}")
            lab.setProperty("derived", True)
            lab.setToolTip(f"Computed by the engine at the case's radius: {q.meaning}")
            lab.setWordWrap(q.key == "F_c_kN")
            self.results[q.key] = lab
        grid.addWidget(self.enabled, 0, 0)
        grid.addWidget(self.label, 0, 1, 1, 4)
        grid.addWidget(self.remove, 0, 5)
        grid.addWidget(QLabel("Preset", self), 1, 0)
        grid.addWidget(self.preset, 1, 1, 1, 5)
        grid.addWidget(QLabel("Forces", self), 2, 0)
        grid.addWidget(self.force_from, 2, 1, 1, 5)
        self.t_caption = self._caption("tightening_mm")
        grid.addWidget(self.tightening, 3, 1, 1, 3)
        grid.addWidget(self.t_caption, 3, 4, Qt.AlignmentFlag.AlignRight)
        grid.addWidget(self.spins["tightening_mm"], 3, 5)
        self.entered_only: list[QWidget] = []  # C_T and F_TLC: inputs of entered forces only
        for col, name in ((0, "compression_mm"), (2, "force_kN"), (4, "bg_m")):
            cap = self._caption(name)
            grid.addWidget(cap, 4, col)
            grid.addWidget(self.spins[name], 4, col + 1)
            if name != "bg_m":
                self.entered_only += [cap, self.spins[name]]
        self.z_caption = self._caption("train_force_kN")
        grid.addWidget(self.z_caption, 5, 0, 1, 2)
        grid.addWidget(self.spins["train_force_kN"], 5, 2, 1, 2)
        grid.addWidget(self.bg_auto, 4, 0, 1, 4)  # where C_T and F_TLC are, which it never shows with
        for col, key in ((0, "C_T_mm"), (2, "F_buffer_kN"), (4, "M_TLC_kNm")):
            grid.addWidget(self.results[key], 6, col, 1, 2)
        grid.addWidget(self.results["F_c_kN"], 7, 0, 1, 6)
        # the problems of this coupling case's inputs (the fields above have no rows of their own)
        self.problems = QLabel(self)
        self.problems.setObjectName(f"{pre}.problem")
        self.problems.setWordWrap(True)
        self.problems.setStyleSheet("color: #b71c1c;")
        self.problems.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.problems.hide()
        grid.addWidget(self.problems, 8, 0, 1, 6)
        for c in (1, 3, 5):
            grid.setColumnStretch(c, 1)

    def show_problems(self, lines: list[str]) -> None:
        show_lines(self, self.problems, lines)

    def _caption(self, name: str) -> QLabel:
        spin = self.spins[name]
        lab = QLabel(_ROW_CAPTIONS[name], self)
        lab.setToolTip(L.tooltip(spin.key))
        return lab

    def _label_done(self) -> None:
        if not self.label.isModified():
            return  # Return or focus out without typing: nothing to commit (not even a strip)
        self.label.setModified(False)
        text = one_line(self.label.text())
        self.forms.edit(f"coupling[{self.index + 1}].label", text, False)

    def _preset_chosen(self, i: int) -> None:
        key = self.preset.itemData(i)
        if key in PRESETS:
            self.forms.presetRequested.emit(self.index, key)
        else:
            self.forms.refresh_couplings()

    def _bg_auto_toggled(self, on: bool) -> None:
        self.forms.edit(f"coupling[{self.index + 1}].bg_m", None if on else float(self.spins["bg_m"].value()),
                        False)

    def _level_tightening(self, level):
        """The screw tightening of ``level`` in the case's coupling geometry, or None."""
        case = self.forms._case
        if case is None:
            return None
        try:
            with np.errstate(all="ignore"):
                t = cg.tightening_mm(level, engine_coupling.geometry_of(case))
            t = float(t)
        except Exception:  # a text typed into the geometry, a level the engine does not know
            _log.debug("no screw tightening for %r", level, exc_info=True)
            return None
        return t if math.isfinite(t) else None

    def show_case(self, c, loads=None, k: int | None = None, model: str = "worst",
                  radius_m: float | None = None) -> None:
        """Show coupling case ``c``; ``loads`` (``coupling.loads.loads`` of the case, or None) and its
        index ``k`` give the values at the radius ``radius_m``."""
        w: QWidget
        for w in (self.enabled, self.label, self.preset, self.bg_auto):
            w.blockSignals(True)
        self.enabled.setChecked(bool(c.enabled))
        if self.label.text() != c.label:
            self.label.setText(c.label)
        i = self.preset.findData(c.preset)
        self.preset.setCurrentIndex(i if i >= 0 else self.preset.count() - 1)
        self.bg_auto.setChecked(c.bg_m is None)
        for w in (self.enabled, self.label, self.preset, self.bg_auto):
            w.blockSignals(False)
        _select(self.force_from, c.force_from)
        _select(self.tightening, c.tightening)
        geometry = c.force_from == "geometry"

        def at(name):  # the engine's value at the radius, or None
            if loads is None or k is None:
                return None
            x = float(np.asarray(loads.quantity(name))[k])
            return x if math.isfinite(x) else None

        # entered: C_T, F_TLC and BG are inputs; from the geometry only BG (or the geometric lever)
        for name in ("compression_mm", "force_kN"):
            self.spins[name].show_value(getattr(c, name))
        bg_spin = self.spins["bg_m"]
        # the geometric lever is shown read-only; entered forces need a BG typed (the validation
        # names coupling[n].bg_m when there is none)
        _read_only(bg_spin, c.bg_m is None and geometry)
        bg = at("BG_m") if c.bg_m is None else c.bg_m
        if bg is not None:
            bg_spin.show_value(round(bg, bg_spin._base_decimals) if c.bg_m is None else bg)
        # t: the value of the level (read-only) or the one entered; None (a dash) where the
        # coupling geometry has a typed text or a value the engine refuses (its field is marked)
        t = c.tightening_mm if c.tightening == "entered" else self._level_tightening(c.tightening)
        self.spins["tightening_mm"].show_value(t)
        self.spins["train_force_kN"].show_value(c.train_force_kN)
        on = bool(c.enabled)
        for w in (self.label, self.preset, self.force_from, self.spins["bg_m"]):
            w.setEnabled(on)
        for name in ("compression_mm", "force_kN"):
            self.spins[name].setEnabled(on)
        # the inputs of the geometry only where they count (entered forces, one end: none of them)
        z_used = geometry or model in ("both_ends", "worst")
        for w, shown in ((self.tightening, geometry), (self.t_caption, geometry),
                         (self.spins["tightening_mm"], geometry), (self.bg_auto, geometry),
                         (self.z_caption, z_used), (self.spins["train_force_kN"], z_used),
                         *((w, not geometry) for w in self.entered_only)):
            if w.isVisibleTo(self) != shown:
                w.setVisible(shown)
        self.tightening.setEnabled(on)
        self.spins["tightening_mm"].setEnabled(on and c.tightening == "entered")
        self.spins["train_force_kN"].setEnabled(on)
        self.bg_auto.setEnabled(on)
        # the values at the radius (read-only labels)
        for q in COUPLING_QUANTITIES:
            lab = self.results.get(q.key)
            if lab is None:
                continue
            value = at(q.key)
            text = "\u2013" if value is None else format_number(value, RESULT_DECIMALS)
            note = ""
            if q.key == "F_c_kN":
                note = " at the body centre with both ends (their M_TLC cancel)"
            lab.setText(f"{q.display} = {text} {q.unit}{note}")
            shown = q.key != "F_c_kN" or model in ("both_ends", "worst")
            if lab.isVisibleTo(self) != shown:
                lab.setVisible(shown)


class CouplingPanel(Panel):
    """The Coupling tab: where the forces act (method.coupling_model), F against R of the
    coupling geometry, the coupling cases, the coupling geometry and its buffer characteristic."""

    def __init__(self, forms: CaseForms):
        super().__init__(forms)
        top = QGroupBox("Where the coupling forces act", self)
        tv = QVBoxLayout(top)
        self.model = _combo(top, "method.coupling_model", MODEL_TEXT, L.tooltip("method.coupling_model"))
        self.model.activated.connect(lambda i: forms.edit("method.coupling_model", self.model.itemData(i), False))
        tv.addWidget(self.model)
        self.lay.addWidget(top)
        fig = QGroupBox("Buffer force F from the coupling geometry (no train force)", self)
        fv = QVBoxLayout(fig)
        fv.setContentsMargins(4, 4, 4, 4)
        self.plot = CouplingForcePlot(fig)
        fv.addWidget(self.plot)
        self.lay.addWidget(fig)
        # the intro names the radius the values below each case are computed at
        self.radius_note = QLabel(self)
        self.radius_note.setObjectName("derived.coupling.radius")
        self.radius_note.setWordWrap(True)
        self.lay.addWidget(self.radius_note)
        self.rows_box = QVBoxLayout()
        self.lay.addLayout(self.rows_box)
        add = QHBoxLayout()
        self.add_preset = QComboBox(self)
        self.add_preset.setObjectName("coupling.add_preset")
        for p in PRESET_ORDER:
            self.add_preset.addItem(p.label, p.key)
        self.add_preset.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon)
        self.add_preset.setMinimumContentsLength(14)
        self.add_button = QPushButton("Add case", self)
        self.add_button.setObjectName("coupling.add")
        self.add_button.setToolTip("Add a coupling case made from the chosen preset")
        self.add_button.clicked.connect(lambda: forms.addRequested.emit(self.add_preset.currentData()))
        add.addWidget(self.add_preset, 1)
        add.addWidget(self.add_button)
        self.lay.addLayout(add)
        # the coupling geometry (docs/coupling-geometry.md, section 2)
        box = QGroupBox("Coupling geometry (wagon and identical neighbours)", self)
        box.setObjectName("coupling_geometry")
        form = QFormLayout(box)
        form.setFieldGrowthPolicy(QFormLayout.FieldGrowthPolicy.AllNonFixedFieldsGrow)
        for key, caption in GEOMETRY_CAPTIONS.items():
            spin = FieldSpin(key, box)
            spin.setSizePolicy(QSizePolicy.Policy.Preferred, QSizePolicy.Policy.Fixed)
            spin._base_decimals = _GEOMETRY_DECIMALS.get(FIELDS[key].unit, 3)
            spin.setDecimals(spin._base_decimals)
            spin.committed.connect(forms.edit)
            forms.spins[key] = spin  # CaseForms shows its value
            lab = QLabel(caption, box)
            lab.setToolTip(L.tooltip(key))
            form.addRow(lab, spin)
        buf = QHBoxLayout()
        self.buffer_name = QLabel(box)
        self.buffer_name.setObjectName("coupling_geometry.buffer.name")
        self.buffer_name.setWordWrap(True)
        self.buffer_builtin = QPushButton("Bundled", box)
        self.buffer_builtin.setObjectName("coupling_geometry.buffer.builtin")
        self.buffer_builtin.setToolTip("Use the bundled characteristic: the paper's three points and an assumed end "
                                       "point (105 mm, 450 kN)")
        self.buffer_builtin.clicked.connect(
            lambda: forms.edit("coupling_geometry.buffer", cg.default_buffer_characteristic(), False))
        self.buffer_csv = QPushButton("Load CSV\u2026", box)
        self.buffer_csv.setObjectName("coupling_geometry.buffer.csv")
        self.buffer_csv.setToolTip("Read a buffer characteristic from a CSV file with the columns stroke_mm, force_kN")
        self.buffer_csv.clicked.connect(self._choose_csv)
        buf.addWidget(self.buffer_name, 1)
        buf.addWidget(self.buffer_builtin)
        buf.addWidget(self.buffer_csv)
        holder = QWidget(box)
        holder.setObjectName("coupling_geometry.buffer")
        holder.setLayout(buf)
        buf.setContentsMargins(0, 0, 0, 0)
        cap = QLabel("Buffer characteristic (force against stroke by points, CG8):", box)
        cap.setWordWrap(True)
        cap.setToolTip("Force of one buffer against its stroke, by points (monotone cubic), (CG8)")
        form.addRow(cap)
        form.addRow(holder)
        self.lay.addWidget(box)
        self.lay.addStretch(1)
        self.rows: list[CouplingRow] = []
        self._loads_key = None
        self._loads = None

    def _choose_csv(self) -> None:
        path, _ = QFileDialog.getOpenFileName(self, "Buffer characteristic (CSV)", "",
                                              "CSV files (*.csv);;All files (*)")
        if path:
            self.load_buffer(path)

    def load_buffer(self, path: str) -> bool:
        """Read a buffer characteristic CSV and edit the case with it; a bad file is a message
        naming the file and line (``coupling.geometry.load_buffer_characteristic_csv``)."""
        case = self.forms._case
        stroke = case.coupling_geometry.buffer_stroke_mm if case is not None else None
        try:
            ch = cg.load_buffer_characteristic_csv(path, buffer_stroke_mm=stroke)
        except ValueError as exc:
            QMessageBox.warning(self, "Buffer characteristic", str(exc))
            return False
        self.forms.edit("coupling_geometry.buffer", ch, False)
        return True

    def loads(self, case):
        """``coupling.loads.loads`` of the case shown (cached on what it depends on); None where the
        inputs give none (the validation names the field)."""
        key = (case.couplings, case.track.radius_m, case.coupling_geometry, case.wagon.pitch_m,
               case.method.coupling_model)
        if key != self._loads_key:
            self._loads_key = key
            try:
                with np.errstate(all="ignore"):
                    self._loads = engine_coupling.loads(case)
            except Exception:  # an invalid input (marked by the validation): no values
                _log.debug("no coupling loads for the case", exc_info=True)
                self._loads = None
        return self._loads

    def show_couplings(self, couplings) -> None:
        if len(self.rows) != len(couplings):
            # a focused editor in a row about to go would commit on focus out, into the new case
            focus = QApplication.focusWidget()
            focused_row = next((r for r in self.rows if focus is not None and r.isAncestorOf(focus)), None)
            refocus = None
            if focus is not None and focused_row is not None:
                refocus = focus.objectName()
                focus.blockSignals(True)
                try:
                    focus.clearFocus()
                finally:
                    focus.blockSignals(False)
            for r in self.rows:
                self.rows_box.removeWidget(r)
                r.hide()
                r.setParent(None)  # out of the widget tree now (findChild), deleted later
                r.deleteLater()
            self.rows = []
            for i in range(len(couplings)):
                r = CouplingRow(self.forms, i)
                self.rows_box.addWidget(r)
                self.rows.append(r)
            if refocus is not None:
                again = next((w for r in self.rows for w in r.findChildren(QWidget, refocus)), None)
                (again if again is not None and again.isEnabled() else self.add_preset).setFocus()
        case = self.forms._case
        loads = model = radius = None
        if case is not None and case.couplings == tuple(couplings):
            model, radius = case.method.coupling_model, case.track.radius_m
            if isinstance(radius, bool) or not isinstance(radius, (int, float)) or not math.isfinite(radius):
                radius = None  # a typed text or NaN: the Track tab marks it
            loads = self.loads(case) if radius is not None else None
            at = f"R = {radius:g} m" if radius is not None else "the curve radius (not valid: see the Track tab)"
            self.radius_note.setText(f"Coupling cases, numbered as the curves (1), (2) \u2026 of Figures 3 and 4; "
                                     f"below each, its C_T, F and M_TLC at {at} (computed).")
            _select(self.model, model)
            g = case.coupling_geometry
            builtin = g.buffer == cg.default_buffer_characteristic()
            self.buffer_name.setText(f"<b>{g.buffer.name}</b> ({len(g.buffer.stroke_mm)} points"
                                     f"{', bundled' if builtin else ''})")
            try:
                geometry = engine_coupling.geometry_of(case)
            except Exception:  # an invalid geometry (marked by the validation): no drawing
                _log.debug("no coupling geometry for the case", exc_info=True)
                geometry = None
            self.plot.show_geometry(geometry, radius)
        for k, (r, c) in enumerate(zip(self.rows, couplings, strict=True)):  # a row per case (made above)
            r.show_case(c, loads, k, model or "worst", radius)
            r.remove.setEnabled(len(couplings) > 1)
        self.add_button.setEnabled(len(couplings) < MAX_COUPLING_CASES)
