"""The Study tab's line plot keeps its items (ykq_gui.study_plots.StudyLines.draw): the curves
are made once per set of coupling cases and given new data by every redraw, the crossings'
crosses and labels are a pool whose spare items are hidden, and the legend holds one entry per
coupling case however often the plot is drawn."""

import numpy as np
import pyqtgraph as pg

from .helpers import shown_study


def _texts(plot):
    """The TextItems of the line plot: (shown, hidden) lists of their texts."""
    items = [i for i in plot.items if isinstance(i, pg.TextItem)]
    return [i.toPlainText() for i in items if i.isVisible()], [i.toPlainText() for i in items if not i.isVisible()]


def _curves(plot):
    return [i for i in plot.listDataItems() if i.name()]


def _crosses(plot):
    """The crossings' crosses shown, as (x, y)."""
    return [(float(i.xData[0]), float(i.yData[0])) for i in plot.listDataItems()
            if i.isVisible() and i.opts["symbol"] == "x"]


def test_a_redraw_reuses_the_curves_and_hides_the_spare_crossing_labels(window, qtbot):
    window.doc.edit("wagon.pitch_m", 4.0)
    window.doc.edit("method.coupling_model", "front_end")  # docs/study.md's example: crossings
    window.doc.edit("study.count", 26)
    tab = shown_study(window, qtbot)
    plot = tab.line_plot.getPlotItem()
    curves = [id(i) for i in _curves(plot)]
    assert len(curves) == 4
    tab.quantity.setCurrentIndex(tab.quantity.findData("SumY_abs_kN"))
    shown, hidden = _texts(plot)
    assert "(3) exceeds 32.87 kN above R = 298 m" in shown and "(4) exceeds 32.87 kN above R = 148 m" in shown
    assert [id(i) for i in _curves(plot)] == curves  # the same items, with the new quantity's data
    np.testing.assert_allclose(_curves(plot)[2].getData()[1], tab.result.cases[2].SumY_abs_kN, rtol=0, atol=1e-12)
    items = len(plot.items)
    tab.quantity.setCurrentIndex(tab.quantity.findData("YQ_flange"))
    tab.quantity.setCurrentIndex(tab.quantity.findData("SumY_abs_kN"))
    assert len(plot.items) == items  # redraws make no new items
    assert _texts(plot)[0] == shown
    # a study that ends before R = 298 m: one crossing of Prud'homme's limit is left
    window.doc.edit("study.stop", 250.0)
    tab = shown_study(window, qtbot)
    assert [id(i) for i in _curves(plot)] == curves
    assert tab.quantity.currentData() == "SumY_abs_kN"
    shown, hidden = _texts(plot)
    crossing_labels = [t for t in shown if " exceeds " in t]
    assert crossing_labels == ["(4) exceeds 32.87 kN above R = 148 m"]
    assert "(3) exceeds 32.87 kN above R = 298 m" not in shown + hidden
    assert "" in hidden  # the spare label: hidden, and it says nothing
    assert len(plot.items) == items
    assert len(_crosses(plot)) == 1
    # no crossing of the Y/Q limit below 250 m: its cross and label are hidden too
    tab.quantity.setCurrentIndex(tab.quantity.findData("YQ_flange"))
    shown, _hidden = _texts(plot)
    assert [t for t in shown if " exceeds " in t] == [] and _crosses(plot) == []
    assert "Y/Q limit 0.80" in shown and not any(t.startswith("Prud'homme") for t in shown)


def test_the_rings_of_points_not_assessable_are_hidden_where_every_point_is(window, qtbot):
    # case (4) has speeds without an admissible contact state at some radii (R = 140 m, ...)
    for key, value in (("wagon.pitch_m", 4.0), ("method.coupling_model", "front_end"), ("study.count", 26),
                       ("coupling[4].force_kN", 150.0), ("coupling[4].bg_m", 0.634)):
        window.doc.edit(key, value)
    tab = shown_study(window, qtbot)
    plot = tab.line_plot.getPlotItem()

    def rings():
        return [i for i in plot.listDataItems() if i.isVisible() and not i.name() and i.opts["symbol"] == "o"]

    shown = rings()
    assert len(shown) == 1
    c4 = tab.result.cases[3]
    bad = ~c4.all_admissible & np.isfinite(c4.YQ_flange)
    assert 140.0 in shown[0].xData
    np.testing.assert_array_equal(shown[0].xData, tab.result.values[0][bad])
    np.testing.assert_array_equal(shown[0].yData, c4.YQ_flange[bad])
    window.doc.undo_stack.undo()
    window.doc.undo_stack.undo()  # case (4) as the paper has it: every point assessable
    tab = shown_study(window, qtbot)
    assert not bool(np.any(~tab.result.cases[3].all_admissible))
    assert rings() == []


def test_the_legend_has_one_entry_per_coupling_case_after_redraws(window, qtbot):
    tab = shown_study(window, qtbot)
    plot = tab.line_plot.getPlotItem()

    def entries():
        return [(sample.item, label.text) for sample, label in tab.legend.items]

    def expected():
        return [f"({c.number}) {c.label}" for c in tab.result.cases]

    for key in ("SumY_abs_kN", "Y1_kN", "YQ_flange", "SumY_abs_kN", "YQ_flange"):
        tab.quantity.setCurrentIndex(tab.quantity.findData(key))
    tab._draw_lines()
    tab = shown_study(window, qtbot)  # the same study again
    assert [t for _i, t in entries()] == expected() and len(expected()) == 4
    assert [i for i, _t in entries()] == _curves(plot)  # each entry is the sample of its own curve
    window.doc.edit("coupling[2].enabled", False)
    tab = shown_study(window, qtbot)
    assert [t for _i, t in entries()] == expected() and [c.number for c in tab.result.cases] == [1, 3, 4]
    assert [i for i, _t in entries()] == _curves(plot) and len(_curves(plot)) == 3
    window.doc.edit("coupling[3].label", "renamed case")
    tab = shown_study(window, qtbot)
    assert [t for _i, t in entries()] == expected() and "(3) renamed case" in expected()
    assert [i.name() for i in _curves(plot)] == expected()
    window.doc.edit("coupling[2].enabled", True)
    tab = shown_study(window, qtbot)
    for key in ("SumY_abs_kN", "YQ_flange"):
        tab.quantity.setCurrentIndex(tab.quantity.findData(key))
    assert [t for _i, t in entries()] == expected() and len(entries()) == 4
    assert [i for i, _t in entries()] == _curves(plot)


def test_a_curve_hidden_from_its_legend_entry_is_shown_again_by_a_redraw(window, qtbot):
    """As when every redraw made new curves: a click on a legend entry hides its curve until
    the next redraw."""
    tab = shown_study(window, qtbot)
    plot = tab.line_plot.getPlotItem()
    curve = _curves(plot)[1]
    curve.setVisible(False)  # what a click on the legend's sample does
    tab.quantity.setCurrentIndex(tab.quantity.findData("SumY_abs_kN"))
    assert curve.isVisible() and _curves(plot)[1] is curve


def test_a_long_title_keeps_the_axis_end_and_the_colour_bar_in_view(window, qtbot):
    """The heat map of case (1) has the long title "...: 0.8 not reached (max 0.497): no red line"
    and the twisted track's unloading a long line-plot title: each title is cut at its ends, so
    the plots keep their width (the colour bar and the end of the x axis stay inside the view) and
    the unloading's axis reads 0.1 ... 0.7, not 100 ... 700 "(x0.001)"."""
    window.resize(1366, 768)
    window.doc.edit("twist.enabled", True)
    window.doc.edit("study.key", "twist.twist_per_mille")
    window.doc.edit("study.start", 0.0)
    window.doc.edit("study.stop", 10.0)
    tab = shown_study(window, qtbot)
    tab.map_case.setCurrentIndex(0)
    tab.quantity.setCurrentIndex(tab.quantity.findData("dQ_Q0_twist"))
    qtbot.wait(50)
    assert tab.map_plot.getPlotItem().titleLabel.text.startswith("Y/Q flange of case (1); 0.8 not reached")
    for widget in (tab.map_plot, tab.line_plot):
        item = widget.getPlotItem()
        assert item.sceneBoundingRect().right() <= widget.viewport().width() + 1  # the plot fits its view
    bar = tab.heat_map.colour_bar
    assert bar.isVisible() and bar.sceneBoundingRect().right() <= tab.map_plot.viewport().width() + 1
    axis = tab.line_plot.getPlotItem().getAxis("left")
    assert axis.autoSIPrefixScale == 1.0 and "x0.001" not in axis.labelString()
