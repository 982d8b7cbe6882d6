"""Helpers shared by the GUI tests."""

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QAbstractSpinBox

import ykq_engine


def widget(win, name, cls=None):
    from PySide6.QtWidgets import QWidget
    w = win.findChild(cls or QWidget, name)
    assert w is not None, f"no widget named {name}"
    return w


def type_value(qtbot, win, name, value):
    """Type a value into the spin box named ``name`` as a user would, then Enter."""
    spin = widget(win, name, QAbstractSpinBox)
    spin.setFocus()
    spin.lineEdit().selectAll()
    qtbot.keyClicks(spin.lineEdit(), f"{value:g}")
    qtbot.keyClick(spin.lineEdit(), Qt.Key_Return)
    assert win.wait_for_result()
    return spin


def assert_plots_equal(win, result):
    """The plot items hold exactly the engine's arrays, one curve per enabled case."""
    y1, yq = win.plots.curves_y1, win.plots.curves_yq
    assert len(y1) == len(yq) == len(result.cases) > 0
    for item1, itemq, cr in zip(y1, yq, result.cases, strict=True):
        x, y = item1.getData()
        np.testing.assert_allclose(x, cr.speed_kmh, rtol=0, atol=1e-12)
        np.testing.assert_allclose(y, cr.Y1_kN, rtol=0, atol=1e-12)
        x, y = itemq.getData()
        np.testing.assert_allclose(x, cr.speed_kmh, rtol=0, atol=1e-12)
        np.testing.assert_allclose(y, cr.Y_over_Q, rtol=0, atol=1e-12)
        assert item1.case_number == cr.number


def assert_table_equal(win, result):
    m = win.table.model
    assert m.rowCount() == result.speed_kmh.size
    assert m.columnCount() == 3 + 4 * len(result.cases)
    first = result.cases[0]
    for row in (0, result.speed_kmh.size // 2, result.speed_kmh.size - 1):
        assert m.value(row, 0) == first.speed_kmh[row]
        assert m.value(row, 1) == first.F_cn_kN[row]
        assert m.value(row, 2) == first.F_v_kN[row]
        for k, cr in enumerate(result.cases):
            base = 3 + 4 * k
            assert [m.value(row, base + j) for j in range(4)] == [
                cr.Y1_kN[row], cr.Q_e_kN[row], cr.Q_i_kN[row], cr.Y_over_Q[row]]


def engine(case):
    return ykq_engine.sweep(case)


def type_label(qtbot, win, name, text):
    """Replace the text of the line edit ``name`` by typing, then Enter."""
    from PySide6.QtWidgets import QLineEdit
    edit = widget(win, name, QLineEdit)
    edit.selectAll()
    qtbot.keyClicks(edit, text)
    qtbot.keyClick(edit, Qt.Key_Return)
    assert win.wait_for_result()
    return edit


def focus(qtbot, win, name, cls=None):
    """Give the widget ``name`` the keyboard focus, as a click would (its tab shown first)."""
    w = widget(win, name, cls)
    win.activateWindow()
    qtbot.waitUntil(win.isActiveWindow)
    forms = win.forms
    for i in range(forms.count()):
        if forms.widget(i).isAncestorOf(w):
            forms.setCurrentIndex(i)
    w.setFocus()
    qtbot.waitUntil(w.hasFocus)
    return w


def shown_study(window, qtbot, timeout=60000):
    """Show the Study tab and wait for the study it starts (or run it again where it is shown
    already and idle); the tab."""
    tab = window.study
    if window.views.currentWidget() is tab and not tab.busy and not tab._again.isActive():
        with qtbot.waitSignal(tab.finished, timeout=timeout):
            tab.run()
        return tab
    with qtbot.waitSignal(tab.finished, timeout=timeout):
        window.views.setCurrentWidget(tab)
    return tab
