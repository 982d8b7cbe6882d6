"""The Wheel & rail tab: the case's wheel profile -- the bundled S78 table, a table of points
from a CSV file, or a wheel/rail pair (bundled S1002 / 60E1 or profile files) with its set-up --
and three plots of what the engine takes from it (docs/contact-geometry.md, "In a case"):

* the two profiles in contact at a displacement chosen with the slider (both sides of the
  wheelset, rolled and lifted as the rigid geometry finds it; nominal gauge);
* the rolling-radius growth Delta r(y) of both wheels, with the single-wheel table the
  equilibrium reads (for a table of points: its points and the three-point interpolation);
* the contact angle gamma(y) of both wheels, with the flange angle of Nadal's limit;

with the flange-contact displacements marked, and the equivalent conicity at 3 mm as a figure.
Every choice is an edit of the case through the document (undoable): the panel emits the
forms' edit and profile requests, as the other panels do. Widget objectNames are case keys."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDoubleSpinBox,
    QFileDialog,
    QGridLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSizePolicy,
    QSlider,
    QVBoxLayout,
)

from ykq_engine import s78
from ykq_engine.profiles import contact_geometry, pair as pp
from ykq_engine.profiles.files import BUNDLED_ALIASES, RAIL, WHEEL

from .. import labels as L
from .base import Panel

#: colours (Okabe-Ito, as the result plots): right (+y, exterior) and left wheel, the table
RIGHT, LEFT, TABLE, MARK = "#0072B2", "#D55E00", "#009E73", "#616161"
#: the displacement of the contact plot: range and slider resolution [mm]
VIEW_RANGE_MM = pp.CONTACT_SPAN_MM
VIEW_STEP_MM = 0.05
FILE_FILTERS = {
    WHEEL: "Wheel profiles (*.whl *.prw *.csv *.txt *.toml);;All files (*)",
    RAIL: "Rail profiles (*.ban *.prr *.csv *.txt *.toml);;All files (*)",
}
#: rail inclinations offered (any 1:n may be typed)
INCLINATIONS = ("auto", "1:40", "1:20", "1:30", "none", "inclined")
_OTHER_FILE = "\x00file"  # the combo entry that opens the file dialog
#: what the user reads beside the set-up fields (ykq_engine.input_labels.LABELS)
PAIR_LABELS = {k: L.LABELS[k] for k in ("contact.profile.rail_inclination", "contact.profile.gauge_mm",
                                        "contact.profile.flange_back_mm", "contact.profile.measuring_plane_mm",
                                        "contact.profile.gauge_height_mm")}


def _plot(parent, name: str, xlabel: str, ylabel: str, height_lines: int) -> pg.PlotWidget:
    w = pg.PlotWidget(parent)
    w.setObjectName(name)
    w.setMinimumHeight(parent.fontMetrics().height() * height_lines)
    w.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Preferred)
    pi = w.getPlotItem()
    pi.setLabel("bottom", xlabel)
    pi.setLabel("left", ylabel)
    pi.showGrid(x=True, y=True, alpha=0.25)
    pi.setMenuEnabled(False)
    return w


def _vline(pi, colour=MARK, style=Qt.PenStyle.DashLine) -> pg.InfiniteLine:
    line = pg.InfiniteLine(pos=0.0, angle=90, pen=pg.mkPen(colour, width=1, style=style))
    pi.addItem(line, ignoreBounds=True)
    return line


class WheelRailPanel(Panel):
    """The Wheel & rail tab (``CaseForms.contact``)."""

    def __init__(self, forms):
        super().__init__(forms)
        self._case = None
        self._geometry = None  # the PairGeometry shown (cached by the engine: identity = unchanged)
        self._shown_profile = None
        self._shown_s = None
        self._last_pair = None  # the pair to come back to after choosing a table
        self._build_choice()
        self._build_plots()
        self._build_setup()
        f = self.group("Rail and contact")
        self.number(f, "contact.rail_head_radius_m")
        self.number(f, "contact.shear_modulus_tf_cm2")
        self.number(f, "contact.poisson_ratio")
        g = self.group("Friction \u03bc = c0 + c1 Q + c2 Q\u00b2 (Q in t), eq. (15)")
        self.number(g, "contact.friction_c0")
        self.number(g, "contact.friction_c1")
        self.number(g, "contact.friction_c2")
        self.lay.addStretch(1)

    # -- widgets ---------------------------------------------------------------------------
    def _build_choice(self) -> None:
        box = QGroupBox("Wheel profile", self)
        box.setObjectName("contact.profile")
        box.setToolTip("What the equilibrium reads: the rolling-radius growth \u0394r(y) of a wheel, from a table of "
                       "points (three-point interpolation, eqs. (11)-(12)) or computed from a wheel and a rail "
                       "profile")
        v = QVBoxLayout(box)
        self.profile_name = QLabel(box)
        self.profile_name.setObjectName("contact.profile.name")
        self.profile_name.setWordWrap(True)
        v.addWidget(self.profile_name)
        row = QHBoxLayout()
        self.builtin = QPushButton("Bundled S78", box)
        self.builtin.setObjectName("contact.profile.builtin")
        self.builtin.setToolTip("Use the bundled S78 table (the paper's profile, calibrated on Table 4)")
        self.builtin.clicked.connect(lambda: self.forms.profileRequested.emit(s78()))
        self.csv = QPushButton("\u0394r table (CSV)\u2026", box)
        self.csv.setObjectName("contact.profile.csv")
        self.csv.setToolTip("Read a table of points from a CSV file with the columns lateral_mm, delta_r_mm "
                            "(separated by ',', or by ';' with a decimal point or comma)")
        self.csv.clicked.connect(self._choose_csv)
        self.pair_button = QPushButton("Wheel && rail profiles", box)
        self.pair_button.setObjectName("contact.profile.pair")
        self.pair_button.setToolTip("Compute \u0394r(y), the flange contact and the flange angle from a wheel and "
                                    "a rail profile (S1002 on 60E1 to start with)")
        self.pair_button.clicked.connect(self._use_pair)
        for b in (self.builtin, self.csv, self.pair_button):
            row.addWidget(b)
        v.addLayout(row)
        grid = QGridLayout()
        self.combos: dict[str, QComboBox] = {}
        for r, (kind, key) in enumerate(((WHEEL, pp.WHEEL_KEY), (RAIL, pp.RAIL_KEY))):
            combo = QComboBox(box)
            combo.setObjectName(key)
            combo.setToolTip(L.tooltip(key))
            combo.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon)
            combo.setMinimumContentsLength(12)
            combo.activated.connect(lambda i, kind=kind: self._combo_chosen(kind, i))
            browse = QPushButton("File\u2026", box)
            browse.setObjectName(f"{key}.browse")
            browse.setToolTip(f"Read the {kind} profile from a file")
            browse.clicked.connect(lambda _=False, kind=kind: self._browse(kind))
            lab = QLabel("Wheel" if kind == WHEEL else "Rail", box)
            lab.setToolTip(L.tooltip(key))
            grid.addWidget(lab, r, 0)
            grid.addWidget(combo, r, 1)
            grid.addWidget(browse, r, 2)
            self.combos[kind] = combo
        grid.setColumnStretch(1, 1)
        v.addLayout(grid)
        self.figures = QLabel(box)
        self.figures.setObjectName("derived.contact.profile")
        self.figures.setWordWrap(True)
        self.figures.setTextFormat(Qt.TextFormat.RichText)
        self.figures.setProperty("derived", True)
        self.figures.setToolTip("Derived from the profiles on the nominal gauge (docs/contact-geometry.md)")
        v.addWidget(self.figures)
        self.from_profile = QCheckBox("Nadal's limit takes the flange angle of the profiles", box)
        self.from_profile.setObjectName("limits.flange_angle_from_profile")
        self.from_profile.setToolTip(L.tooltip("limits.flange_angle_from_profile"))
        self.from_profile.toggled.connect(
            lambda on: self.forms.edit("limits.flange_angle_from_profile", bool(on), False))
        self.forms.checks["limits.flange_angle_from_profile"] = self.from_profile
        v.addWidget(self.from_profile)
        self.lay.addWidget(box)
        self.choice_box = box

    def _build_plots(self) -> None:
        box = QGroupBox("Contact geometry", self)
        v = QVBoxLayout(box)
        self.plots_title = QLabel(box)  # the pair's name (a label wraps; a long group title would not)
        self.plots_title.setObjectName("wheelrail.plots_title")
        self.plots_title.setWordWrap(True)
        v.addWidget(self.plots_title)
        row = QHBoxLayout()
        self.view_label = QLabel("Displacement y", box)
        row.addWidget(self.view_label)
        self.view_slider = QSlider(Qt.Orientation.Horizontal, box)
        self.view_slider.setObjectName("wheelrail.view_slider")
        n = int(round(VIEW_RANGE_MM / VIEW_STEP_MM))
        self.view_slider.setRange(-n, n)
        self.view_spin = QDoubleSpinBox(box)
        self.view_spin.setObjectName("wheelrail.view_lateral_mm")
        self.view_spin.setRange(-VIEW_RANGE_MM, VIEW_RANGE_MM)
        self.view_spin.setDecimals(2)
        self.view_spin.setSingleStep(0.1)
        self.view_spin.setSuffix(" mm")
        self.view_spin.setKeyboardTracking(False)
        tip = ("Lateral displacement of the wheelset shown in the contact plot, + towards the right (+y, "
               "exterior) rail; a view, not an input of the case")
        self.view_slider.setToolTip(tip)
        self.view_spin.setToolTip(tip)
        self.view_slider.valueChanged.connect(lambda k: self.view_spin.setValue(k * VIEW_STEP_MM))
        self.view_spin.valueChanged.connect(self._view_changed)
        row.addWidget(self.view_slider, 1)
        row.addWidget(self.view_spin)
        v.addLayout(row)
        # the profiles in contact: both sides, each around its rail, to scale
        self.contact_plot = pg.GraphicsLayoutWidget(box)
        self.contact_plot.setObjectName("contact.profile.contact_plot")
        self.contact_plot.setMinimumHeight(self.fontMetrics().height() * 12)
        self.contact_plot.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Preferred)
        self.sides = {}
        for col, side in enumerate(("left", "right")):
            pi = self.contact_plot.addPlot(row=0, col=col)
            pi.setMenuEnabled(False)
            pi.setAspectLocked(True)
            pi.showGrid(x=True, y=True, alpha=0.2)
            pi.setTitle(f"{side} wheel ({'-' if side == 'left' else '+'}y)", size="8pt")
            pi.setLabel("bottom", "Y [mm]")
            if col == 0:
                pi.setLabel("left", "Z [mm]")
            colour = RIGHT if side == "right" else LEFT
            rail = pi.plot([], [], pen=pg.mkPen("#424242", width=1.5), fillLevel=-60.0,
                           brush=pg.mkBrush(200, 200, 200, 120))
            wheel = pi.plot([], [], pen=pg.mkPen(colour, width=1.5))
            point = pi.plot([], [], pen=None, symbol="o", symbolSize=7, symbolBrush=colour, symbolPen="k")
            self.sides[side] = (pi, wheel, rail, point)
        self.contact_text = QLabel(box)
        self.contact_text.setObjectName("wheelrail.contact_text")
        self.contact_text.setWordWrap(True)
        v.addWidget(self.contact_plot)
        v.addWidget(self.contact_text)
        # Delta r(y)
        self.plot = _plot(box, "contact.profile.plot", "y [mm]", "\u0394r [mm]", 8)
        pi = self.plot.getPlotItem()
        self.dr_legend = pi.addLegend(offset=(6, 4), labelTextSize="7pt")
        self.dr_right = pi.plot([], [], pen=pg.mkPen(RIGHT, width=1.5), name="right wheel, rigid wheelset")
        self.line = pi.plot([], [], pen=pg.mkPen(TABLE, width=1.5), name="table read by the equilibrium")
        self.points = pi.plot([], [], pen=None, symbol="o", symbolSize=5, symbolBrush=TABLE, symbolPen=TABLE)
        self.dr_marks = (_vline(pi), _vline(pi, style=Qt.PenStyle.DotLine))
        self.dr_view = _vline(pi, "#9e9e9e", Qt.PenStyle.SolidLine)
        v.addWidget(self.plot)
        # gamma(y)
        self.gamma_plot = _plot(box, "contact.profile.gamma_plot", "y [mm]", "\u03b3 [\u00b0]", 8)
        gi = self.gamma_plot.getPlotItem()
        legend = gi.addLegend(labelTextSize="7pt")
        self.g_right = gi.plot([], [], pen=pg.mkPen(RIGHT, width=1.5), name="right wheel")
        self.g_left = gi.plot([], [], pen=pg.mkPen(LEFT, width=1.5, style=Qt.PenStyle.DashLine), name="left wheel")
        legend.anchor(itemPos=(0.5, 0.0), parentPos=(0.5, 0.08))  # centred, between the flanges' curves
        self.g_marks = (_vline(gi), _vline(gi))
        self.g_view = _vline(gi, "#9e9e9e", Qt.PenStyle.SolidLine)
        self.g_angle = pg.InfiniteLine(pos=70.0, angle=0, pen=pg.mkPen(MARK, width=1, style=Qt.PenStyle.DotLine))
        gi.addItem(self.g_angle, ignoreBounds=True)
        self.g_note = pg.TextItem("", color="#616161", anchor=(0.5, 0.5))
        gi.addItem(self.g_note, ignoreBounds=True)
        v.addWidget(self.gamma_plot)
        self.marks_text = QLabel(box)
        self.marks_text.setWordWrap(True)
        self.marks_text.setObjectName("wheelrail.marks_text")
        v.addWidget(self.marks_text)
        self.lay.addWidget(box)
        self.plots_box = box

    def _build_setup(self) -> None:
        f = self.group("Wheel/rail pair set-up (nominal gauge; r0 = wheel radius r)")
        self.setup_form = f
        self.inclination = QComboBox(self)
        self.inclination.setObjectName("contact.profile.rail_inclination")
        self.inclination.setEditable(True)
        self.inclination.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon)
        self.inclination.setMinimumContentsLength(10)  # room for a typed 1:n
        self.inclination.addItems(INCLINATIONS)
        self.inclination.setToolTip(L.tooltip("contact.profile.rail_inclination"))
        self.inclination.activated.connect(lambda i: self._inclination_done())
        editor = self.inclination.lineEdit()
        assert editor is not None  # editable, set above
        editor.editingFinished.connect(self._inclination_done)
        self._add_row(f, "contact.profile.rail_inclination", self._with_derived(self.inclination, ()))
        self.setup_spins = [self.number(f, key) for key in PAIR_LABELS if key != "contact.profile.rail_inclination"]
        for key, text in PAIR_LABELS.items():  # the rows' labels
            w = self.inclination if key == "contact.profile.rail_inclination" else self.forms.spins[key]
            holder = w.parentWidget()  # the field is the row's holder
            assert holder is not None
            caption = f.labelForField(holder)
            assert isinstance(caption, QLabel)  # the row's label (Panel._add_row)
            caption.setText(text)
        self.setup_box = f.parentWidget()

    # -- user actions ------------------------------------------------------------------------
    def _choose_csv(self) -> None:
        path, _ = QFileDialog.getOpenFileName(self, "Wheel profile: \u0394r table (CSV)", self._start_dir(),
                                              "CSV files (*.csv);;All files (*)")
        if path:
            self.forms.load_profile(path)

    def _use_pair(self) -> None:
        pair = self._last_pair
        if pair is None:
            pair = pp.bundled_pair()
        self.forms.profileRequested.emit(pair)

    def _current_pair(self):
        p = self._case.contact.profile if self._case is not None else None
        return p if pp.is_pair(p) else (self._last_pair or pp.bundled_pair())

    def _combo_chosen(self, kind: str, i: int) -> None:
        spec = self.combos[kind].itemData(i)
        if spec == _OTHER_FILE:
            self._browse(kind)
            return
        pair = self._current_pair()
        if pair.ref(kind).spec == spec and pp.is_pair(self._case.contact.profile):
            return
        self._set_ref(kind, spec)

    def _browse(self, kind: str) -> None:
        path, _ = QFileDialog.getOpenFileName(self, f"{kind.capitalize()} profile", self._start_dir(),
                                              FILE_FILTERS[kind])
        if path:
            self.choose_file(kind, path)
        else:
            self._show_combos()  # the combo went to "file...": back to the case's choice

    def choose_file(self, kind: str, path: str) -> bool:
        """Read ``path`` as the pair's ``kind`` ("wheel"/"rail") profile and make it the case's
        (one undoable edit); a bad file is reported (the forms' profileError) and changes nothing."""
        return self._set_ref(kind, str(Path(path).absolute()))

    def _set_ref(self, kind: str, spec: str) -> bool:
        try:
            ref = pp.load_ref(spec, kind, self._start_dir() or None)
        except (ValueError, OSError) as exc:  # ProfileFileError names the file and the line
            self.forms.profileError.emit(str(exc))
            self._show_combos()
            return False
        pair = self._current_pair()
        new = pp.WheelRailPair(ref, pair.rail) if kind == WHEEL else pp.WheelRailPair(pair.wheel, ref)
        self.forms.profileRequested.emit(new)
        return True

    def _inclination_done(self) -> None:
        text = self.inclination.currentText().strip()
        if self._case is not None and text != self._case.get("contact.profile.rail_inclination"):
            self.forms.edit("contact.profile.rail_inclination", text, False)

    def _start_dir(self) -> str:
        """The case file's folder (relative profile paths start there), else the working folder."""
        win = self.window()
        doc = getattr(win, "doc", None)
        path = getattr(doc, "path", None)
        return str(Path(path).parent) if path else ""

    def _view_changed(self, value: float) -> None:
        k = int(round(value / VIEW_STEP_MM))
        if self.view_slider.value() != k:
            self.view_slider.blockSignals(True)
            self.view_slider.setValue(k)
            self.view_slider.blockSignals(False)
        self._draw_contact()

    # -- showing the case ----------------------------------------------------------------------
    def show_case(self, case, derived) -> None:
        """Show ``case``'s wheel profile (the forms' refresh: no edit signals)."""
        self._case = case
        prof = case.contact.profile
        pair = pp.is_pair(prof)
        if pair:
            self._last_pair = prof
        self._show_combos()
        self.inclination.blockSignals(True)
        self.inclination.setCurrentText(str(case.get("contact.profile.rail_inclination")))
        self.inclination.blockSignals(False)
        for w in (*self.combos.values(), self.inclination, *self.setup_spins, self.from_profile):
            w.setEnabled(pair)
        for w in self.findChildren(QPushButton):
            if w.objectName().endswith(".browse"):
                w.setEnabled(pair)
        try:
            geo = pp.case_geometry(case) if pair else None
            error = None
        except ValueError as exc:  # the problems line says it too; the plots show nothing
            geo, error = None, str(exc)
        s = derived.overwidening_mm if derived is not None else None
        if pair:
            self.profile_name.setText(f"<b>{_html(prof.name)}</b> (wheel/rail pair)")
        else:
            self.profile_name.setText(f"<b>{_html(prof.name)}</b> ({len(prof.lateral_mm)} points"
                                      f"{', bundled' if prof.is_builtin else ''}): \u0394r table")
        self._show_figures(case, derived, geo, error)
        self.plots_title.setText(f"<b>{_html(prof.name)}</b>, nominal gauge" if pair else
                                 "A \u0394r table has no profiles: only \u0394r(y) is shown")
        for w in (self.view_label, self.view_slider, self.view_spin, self.contact_plot, self.contact_text,
                  self.gamma_plot):
            w.setVisible(pair)  # the profiles in contact and gamma(y) need a pair
        self.dr_legend.setVisible(pair)
        if geo is self._geometry and prof == self._shown_profile and s == self._shown_s:
            return
        self._geometry, self._shown_profile, self._shown_s = geo, prof, s
        self._draw_dr(case, derived, geo)
        self._draw_gamma(derived, geo)
        self._draw_contact()

    def _show_combos(self) -> None:
        """The wheel and rail choices of the case's pair: the items rebuilt only when they change
        (every refresh of the forms comes here), the choice and the tooltip set when they differ."""
        pair = self._current_pair()
        tip_role = Qt.ItemDataRole.ToolTipRole
        for kind, combo in self.combos.items():
            ref = pair.ref(kind)
            items: list[tuple[str, object, object]] = [(f"{name} (bundled)", name, None)
                                                       for name in pp.BUNDLED_BY_KIND[kind]]
            if not ref.bundled:
                items.append((Path(ref.path).name, ref.spec, ref.path))
            items.append(("other file\u2026", _OTHER_FILE, None))
            combo.blockSignals(True)
            shown = [(combo.itemText(i), combo.itemData(i), combo.itemData(i, tip_role)) for i in range(combo.count())]
            if shown != items:
                combo.clear()
                for text, data, tip in items:
                    combo.addItem(text, data)
                    if tip is not None:
                        combo.setItemData(combo.count() - 1, tip, tip_role)
            i = combo.findData(ref.spec)
            if i < 0:  # a bundled alias (UIC60)
                i = combo.findData(BUNDLED_ALIASES.get(ref.spec, ref.spec))
            if combo.currentIndex() != max(i, 0):
                combo.setCurrentIndex(max(i, 0))
            tip_text = f"{L.tooltip(combo.objectName())}<br>now: {_html(ref.path or ref.points.source)}"
            if combo.toolTip() != tip_text:
                combo.setToolTip(tip_text)
            combo.blockSignals(False)

    def _show_figures(self, case, derived, geo, error) -> None:
        if error is not None:
            self.figures.setText(f"<span style='color:#b71c1c'>{_html(error)}</span>")
            return
        if geo is None:
            yf = derived.flange_contact_mm if derived is not None else None
            self.figures.setText("Flange contact at y_f = c/2 = "
                                 + (f"{yf:.2f} mm" if yf is not None else "\u2013")
                                 + " (half the base clearance); the flange angle of Nadal's limit is "
                                 + f"limits.flange_angle_deg = {case.limits.flange_angle_deg:g}\u00b0")
            return
        used = case.limits.flange_angle_from_profile
        self.figures.setText(
            f"Equivalent conicity \u03bb<sub>e</sub>({geo.conicity_amplitude_mm:g} mm) = "
            f"<b>{geo.conicity_harmonic:.3f}</b> (harmonic; secant {geo.conicity_secant:.3f})<br>"
            f"Flange contact y_f = <b>{geo.flange_contact_mm:.2f} mm</b> (for c/2), "
            f"\u0394r(y_f) = {geo.delta_r.delta_r_mm[-1]:.2f} mm (flange point {geo.flange_point_delta_r_mm:.2f})<br>"
            f"Flange angle \u03b3 = <b>{geo.flange_angle_deg:.2f}\u00b0</b> "
            f"({'for Nadal' if used else 'not used: Nadal takes limits.flange_angle_deg'}); "
            f"r_ref = {geo.reference_radius_mm:.2f} mm")

    def _draw_dr(self, case, derived, geo) -> None:
        if geo is None:
            prof = case.contact.profile
            self.dr_right.setData([], [])
            table = prof if not pp.is_pair(prof) else None
            if table is not None:
                y, dr = table.lateral_mm, table.delta_r_mm
                self.points.setData(list(y), list(dr))
                if len(y) >= 3 and not table.problems():
                    ys = np.linspace(y[0], y[-1], 200)
                    self.line.setData(ys, table.delta_r_at_mm(ys))
                else:
                    self.line.setData([], [])
            else:
                self.points.setData([], [])
                self.line.setData([], [])
        else:
            t = contact_geometry.table(geo.contact)
            y = t["lateral_mm"]
            self.dr_right.setData(y, t["delta_r_right_mm"], connect="finite")
            ty, tdr = np.asarray(geo.delta_r.lateral_mm), np.asarray(geo.delta_r.delta_r_mm)
            lo = -(geo.flange_contact_mm + (derived.overwidening_mm if derived is not None else 0.0)) - 3.0
            keep = ty >= min(lo, -VIEW_RANGE_MM)
            self.line.setData(ty[keep], tdr[keep])
            self.points.setData([ty[-1]], [tdr[-1]])  # the last point: the flange contact
        self._marks(derived, self.dr_marks, interior=True)
        self.plot.getPlotItem().enableAutoRange()

    def _draw_gamma(self, derived, geo) -> None:
        gi = self.gamma_plot.getPlotItem()
        if geo is None:
            self.g_right.setData([], [])
            self.g_left.setData([], [])
            self.g_angle.setVisible(False)
            self.g_note.setText("a \u0394r table has no contact angle")
            self.g_note.setPos(0.0, 0.0)
            self.g_note.setVisible(True)
            for m in self.g_marks:
                m.setVisible(False)
            gi.setRange(xRange=(-VIEW_RANGE_MM, VIEW_RANGE_MM), yRange=(-1, 1))
            return
        self.g_note.setVisible(False)
        t = contact_geometry.table(geo.contact)
        self.g_right.setData(t["lateral_mm"], t["contact_angle_right_deg"], connect="finite")
        self.g_left.setData(t["lateral_mm"], t["contact_angle_left_deg"], connect="finite")
        self.g_angle.setPos(geo.flange_angle_deg)
        self.g_angle.setVisible(True)
        for m, pos in zip(self.g_marks, (geo.flange_contact_mm, -geo.flange_contact_mm), strict=True):
            m.setPos(pos)
            m.setVisible(True)
        gi.enableAutoRange()

    def _marks(self, derived, marks, interior: bool) -> None:
        """The flange-contact displacements the equilibrium reads the table at: +y_f (exterior
        wheel, dashed) and -(y_f + S) (the interior wheel with the axle at the interior rail)."""
        if derived is None:
            for m in marks:
                m.setVisible(False)
            self.marks_text.setText("")
            return
        yf, s = derived.flange_contact_mm, derived.overwidening_mm
        marks[0].setPos(yf)
        marks[1].setPos(-(yf + s))
        for m in marks:
            m.setVisible(True)
        pair = self._geometry is not None or (self._case is not None and pp.is_pair(self._case.contact.profile))
        which = " (\u00b1y_f in \u03b3)" if pair else " = c/2"
        self.marks_text.setText(
            f"Dashed: flange contact y_f = {yf:.2f} mm{which}; dotted: "
            f"\u2212\u2060(y_f\u00a0+\u00a0S) = {-(yf + s):.2f} mm, the interior wheel at its rail (S = {s:g} mm). "
            "y + towards the right (exterior) rail" + (", \u03b3 + leaning to the track centre." if pair else "."))

    def _draw_contact(self) -> None:
        geo = self._geometry
        y = float(self.view_spin.value())
        for _pi, wheel, rail, point in self.sides.values():
            for item in (wheel, rail, point):
                item.setData([], [])
        self.dr_view.setPos(y)
        self.g_view.setPos(y)
        for line in (self.dr_view, self.g_view):
            line.setVisible(geo is not None)
        if geo is None:
            self.contact_text.setText("The contact plot needs a wheel/rail pair.")
            return
        try:
            outlines = contact_geometry.placed_outlines(geo.pair, y)
        except ValueError as exc:
            self.contact_text.setText(f"y = {y:.2f} mm: {exc}")
            return
        res = contact_geometry.solve(geo.pair, [y])
        words = []
        for side in ("left", "right"):
            pi, wheel, rail, point = self.sides[side]
            wy, wz = outlines[f"{side}_wheel"]
            ry, rz = outlines[f"{side}_rail"]
            c = getattr(res, side)
            ty = float(c.track_y_mm[0])
            tz = float(c.rail_z_mm[0])
            centre = ty
            sel_w = np.abs(wy - centre) < 75.0
            sel_r = np.abs(ry - centre) < 75.0
            wheel.setData(wy[sel_w], wz[sel_w])
            rail.setData(ry[sel_r], rz[sel_r])
            point.setData([ty], [tz])
            pi.setRange(xRange=(centre - 25.0, centre + 25.0), yRange=(-30.0, 12.0), padding=0)
            words.append(f"{side}: r = {float(c.rolling_radius_mm[0]):.2f} mm, "
                         f"\u0394r = {float(c.delta_r_mm[0]):+.2f} mm, "
                         f"\u03b3 = {float(c.contact_angle_deg[0]):.1f}\u00b0"
                         + (" (two-point)" if bool(c.two_point[0]) else "")
                         + (" flange" if bool(c.flange_contact[0]) else ""))
        self.contact_text.setText(f"y = {y:.2f} mm, roll {1e3 * float(res.roll_rad[0]):.2f} mrad \u2014 "
                                  + "; ".join(words))


def _html(text) -> str:
    return (str(text).replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;"))
