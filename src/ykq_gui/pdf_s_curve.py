"""The PDF report's S-curve section (propelling; ``ykq_engine.propelling.s_curve``), where the case asks for
it or the report is written with it (``pdf_report.write_pdf_with_s_curve``): the layouts, Z_max
per load state and layout with the station and the limit that sets it, and the largest Y/Q over
the stations against the compressive force Z (``s_curve_image``)."""

from __future__ import annotations

import math
from contextvars import ContextVar

from PySide6.QtCore import Qt, QUrl
from PySide6.QtGui import QFont, QImage, QTextDocument

from ykq_engine import FIELDS
from ykq_engine.assessment import FAIL, PASS

from .pdf_html import (
    KEY_STYLE,
    PICTURE_WIDTH_PX,
    VERDICT_COLOURS,
    esc,
    html_table,
    input_label,
    number_text,
    value_text,
)

#: the S-curve result a report is written with whatever the case's [propel] (``write_pdf_with_s_curve``)
S_CURVE_ASKED: ContextVar = ContextVar("ykq_pdf_s_curve", default=None)


def s_curve_image(propel_result, width_px: int = PICTURE_WIDTH_PX) -> QImage:
    """The largest flanging-wheel Y/Q over the stations against the compressive force Z, one
    curve per layout and load state (the S-curve tab's colours), the Y/Q limit dashed red and
    Z_max dotted, drawn at ``width_px`` with the sizes of the report's other diagrams
    (``plot_parts.PlotLook``) and exported as they are."""
    import pyqtgraph as pg
    import pyqtgraph.exporters as exporters

    from ykq_engine.io.workbook_s_curve import largest_yq

    from .plot_parts import PlotLook
    from .propel_tab import COLOURS, LIMIT_COLOUR
    look = PlotLook(width_px)
    assert look.axis_px is not None  # an export's look has it
    plot = pg.PlotWidget()
    plot.setAttribute(Qt.WidgetAttribute.WA_DontShowOnScreen)
    plot.setBackground("w")
    plot.resize(width_px, round(width_px * 0.62))
    pi = plot.getPlotItem()
    pi.setMenuEnabled(False)
    pi.hideButtons()
    case = propel_result.case
    pi.setTitle(f"Largest Y/Q of the flanging wheel over the stations against Z<br><span style='font-size:"
                f"{look.legend}'>{esc(case.name)} \u00b7 S-curve R1 = {case.propel.radius_1_m:g} m, R2 = "
                f"{case.propel.radius_2_m:g} m</span>", size=look.title)
    height = math.ceil(pi.titleLabel.itemRect().height())  # pyqtgraph keeps the title's row 30 px high
    pi.titleLabel.setMaximumHeight(height)
    pi.layout.setRowFixedHeight(0, height)
    font = QFont()
    font.setPixelSize(look.axis_px)
    for side, label in (("left", "Y/Q flange [\u2013]"), ("bottom", "compressive force Z [kN]")):
        axis = pi.getAxis(side)
        axis.enableAutoSIPrefix(False)
        axis.setStyle(tickFont=font, tickLength=-round(look.axis_px / 2), tickTextOffset=round(look.axis_px / 3))
        axis.setPen(pg.mkPen("k", width=look.line))
        axis.setTextPen(pg.mkPen("k"))
        axis.setLabel(label, **{"font-size": look.label, "color": "#000000"})
        if side == "left":
            axis.setWidth(round(look.axis_px * 3.2 + look.label_px * 1.7))
        else:
            axis.setHeight(round(look.axis_px * 1.6 + look.label_px * 1.7))
    pi.showGrid(x=True, y=True, alpha=0.25)
    legend = pi.addLegend(offset=(8, 4), labelTextSize=look.legend)
    legend.setBrush(pg.mkBrush(255, 255, 255, 225))
    legend.setPen(pg.mkPen("#bdbdbd"))
    limit_value = None
    z_hi = 0.0
    for k, ((state, straight), r) in enumerate(propel_result.results.items()):
        m = r.map
        colour = COLOURS[k % len(COLOURS)]
        pen = pg.mkPen(colour, width=look.pen,
                       style=Qt.PenStyle.SolidLine if state == "empty" else Qt.PenStyle.DashLine)
        z_max = f"Z_max {r.z_max_kN:.2f} kN" if r.reached else f"Z_max \u2265 {r.z_max_kN:.2f} kN"
        pi.plot(m.force_kN, largest_yq(m), pen=pen, name=f"{state}, straight {straight:g} m: {z_max}",
                connect="finite")
        if r.reached:
            pi.addItem(pg.InfiniteLine(r.z_max_kN, angle=90, pen=pg.mkPen(colour, width=look.line,
                                                                          style=Qt.PenStyle.DotLine)))
        limit_value = m.yq_limit
        z_hi = max(z_hi, float(m.force_kN[-1]))
    if limit_value is not None:
        line = pg.InfiniteLine(limit_value, angle=0,
                               pen=pg.mkPen(LIMIT_COLOUR, width=look.pen, style=Qt.PenStyle.DashLine),
                               label=f"Y/Q limit {limit_value:.3f}",
                               labelOpts={"position": 0.97, "color": LIMIT_COLOUR, "anchors": [(1, 1), (1, 1)]})
        line.label.setFont(font)
        pi.addItem(line)
    pi.setXRange(0.0, z_hi or 1.0, padding=0.01)
    plot.show()
    pi.layout.activate()
    try:
        ex = exporters.ImageExporter(pi)
        ex.parameters()["width"] = width_px
        return ex.export(toBytes=True)
    finally:
        plot.close()
        plot.deleteLater()


def s_curve_html(result, doc: QTextDocument, width_doc: int, propel_result=None) -> str:
    """The "S-curve" section where the case asks for it (``io.workbook_s_curve.wanted``; "" otherwise):
    the layouts, Z_max per load state and layout with the station and the limit that sets it
    (as ``ykq-engine propel`` prints it), and the diagram of Y/Q against Z (``s_curve_image``,
    a resource of ``doc``). ``propel_result``: ``propelling.s_curve.propel`` of the case (computed when None)."""
    from ykq_engine.io import workbook_s_curve
    from ykq_engine.propelling.s_curve import propel
    case = result.case
    asked = S_CURVE_ASKED.get()
    if propel_result is None and asked is not None and asked.case == case:
        propel_result = asked
    if not workbook_s_curve.wanted(case) and propel_result is None:
        return ""
    pr = propel_result if propel_result is not None else propel(case)
    name = "ykq-s-curve.png"
    doc.addResource(QTextDocument.ResourceType.ImageResource, QUrl(name), s_curve_image(pr))
    first = next(iter(pr.results.values())).map
    rows = []
    for (state, straight, z, station, limit), r in zip(workbook_s_curve.z_max_rows(pr), pr.results.values(),
                                                         strict=True):  # a row per result
        colour = VERDICT_COLOURS[FAIL] if r.reached else VERDICT_COLOURS[PASS]
        rows.append([esc(state), number_text(straight, 1), f"<b><span style='color:{colour}'>{esc(z)}</span></b>",
                     esc(station), esc(limit)])
    out = ["<h2 style='page-break-before: always'>S-curve</h2>",
           f"<p>{esc(workbook_s_curve.layouts_text(case))}.</p>",
           html_table(("input", "key", "value", "unit"),
                  [[esc(input_label(k) or FIELDS[k].meaning), f"<span style='{KEY_STYLE}'>{esc(k)}</span>",
                    esc(value_text(case.get(k))), esc(FIELDS[k].unit)] for k in FIELDS if k.startswith("propel.")],
                  widths=(52, 30, 10, 8), numeric=(2,), title="Inputs [propel]"),
           html_table(("load state", "intermediate straight [m]", "Z_max [kN]", "station [m]", "set by"), rows,
                  widths=(14, 18, 14, 14, 40), numeric=(1, 2, 3),
                  title="Z_max: the largest compressive force for which every limit holds"),
           f"<p class='small'>{esc(workbook_s_curve.limits_text(first))}. Red: a limit is reached below "
           f"propel.force_max_kN = {esc(f'{case.propel.force_max_kN:g}')} kN (ykq-engine propel exits 1); green: "
           "every limit holds up to it. The stations at Z_max: ykq-engine propel and the workbook's S-curve "
           "sheet.</p>",
           f"<h3>Y/Q against the compressive force Z</h3><p align='center'><img src='{name}' width='{width_doc}'>"
           "</p>",
           "<p class='small'>The largest flanging-wheel Y/Q over the stations of the wagon along the layout "
           "(admissible contact states), one curve per layout (solid: empty wagon, dashed: loaded); dotted "
           "vertical lines: Z_max; dashed red: the Y/Q limit (the smaller of Nadal's and the Y/Q limit).</p>"]
    return "".join(out)
