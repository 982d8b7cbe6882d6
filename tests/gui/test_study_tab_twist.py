"""The Study tab over the twisted track (docs/study.md; docs/method.md, "Twisted track"): the
twist as swept input, the twisted-track Y/Q and dQ/Q0 as quantities with their limits and
crossings, offered only where the case enables the twisted track."""

import numpy as np
from PySide6.QtCore import Qt

from ykq_engine.studies.run import run_study
from ykq_engine.studies.study import settings_study
from ykq_gui import study_plots

from .helpers import shown_study


def test_a_twist_study_shows_the_twisted_yq_its_limit_and_crossings(window, qtbot, tmp_path):
    tab = window.study
    item = tab.quantity.model().item(tab.quantity.findData("YQ_flange_twist"))
    assert not item.isEnabled()  # the paper's case: twist off
    key = tab.key.findData("twist.twist_per_mille")
    assert tab.key.itemText(key).endswith("\u2014 no effect here")
    window.doc.edit("twist.enabled", True)
    assert item.isEnabled() and not tab.key.itemText(tab.key.findData("twist.twist_per_mille")).endswith("here")
    for k, v in (("study.key", "twist.twist_per_mille"), ("study.start", 0.0), ("study.stop", 10.0),
                 ("study.count", 51)):
        window.doc.edit(k, v)
    tab = shown_study(window, qtbot)
    direct = run_study(settings_study(window.doc.case))
    tab.quantity.setCurrentIndex(tab.quantity.findData("YQ_flange_twist"))
    plot = tab.line_plot.getPlotItem()
    lines = [i for i in plot.listDataItems() if i.name()]
    assert [i.name() for i in lines] == [f"({c.number}) {c.label}" for c in direct.cases]
    for line, c in zip(lines, direct.cases, strict=True):
        x, y = line.getData()
        np.testing.assert_array_equal(x, direct.values[0])
        np.testing.assert_allclose(y, c.YQ_flange_twist, rtol=0, atol=1e-12)
    # 0.4962 (case 1, no twist: the uniform curve) to 2.591 (case 4 at 10 per mille)
    assert lines[0].getData()[1][0] == direct.cases[0].YQ_flange[0]
    assert abs(float(lines[3].getData()[1][-1]) - 2.591) < 1e-3
    labels = [i.toPlainText() for i in plot.items if hasattr(i, "toPlainText")]
    assert "Y/Q twist 1.20" in labels and not any(t.startswith("Nadal") for t in labels)
    # the limiting twists of check (test_study_twist.py): 8.43, 6.88, 5.34, 3.80 per mille
    for n, g in ((1, "8.43"), (2, "6.88"), (3, "5.34"), (4, "3.80")):
        assert f"({n}) exceeds 1.2 above {g} \u2030" in labels
    assert plot.titleLabel.text.startswith("Worst Y/Q on twisted track")
    assert "(4) maximum initial screw tightening: Y/Q on twisted track exceeds 1.2 (Y/Q twist) above " \
           "twist.twist_per_mille = 3.80 \u2030" in tab.status.text()
    window.grab().save(str(tmp_path / "study_twist.png"))
    # dQ/Q0 with its limit 0.6, crossed at 9.97 per mille by every case
    tab.quantity.setCurrentIndex(tab.quantity.findData("dQ_Q0_twist"))
    labels = [i.toPlainText() for i in plot.items if hasattr(i, "toPlainText")]
    assert "dQ/Q0 twist 0.60" in labels and "(1) exceeds 0.6 above 9.97 \u2030" in labels
    # twist off again: back to the uniform curve's quantity, the twisted ones greyed
    window.doc.edit("twist.enabled", False)
    assert not item.isEnabled() and tab.quantity.currentData() == "YQ_flange"
    assert "twist.enabled" in item.data(Qt.ToolTipRole)
    assert study_plots.TWIST_QUANTITIES == ("YQ_flange_twist", "dQ_Q0_twist")
