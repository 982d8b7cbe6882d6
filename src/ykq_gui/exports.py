"""The main window's exports: the two diagrams as PNG or SVG, the Excel workbook and the study
workbook (``ykq_engine.io.workbook``, ``ykq_engine.io.workbook_study``). An export is refused unless the
shown result is the current case's. A diagram is drawn apart for its picture
(``ResultPlots.export_plot``): fonts and pens scaled to ``EXPORT_WIDTH_PX``, the case name,
radius and method in the title, no hover cursor."""

from __future__ import annotations

import importlib
import logging
import tempfile
from pathlib import Path

from PySide6.QtWidgets import QFileDialog, QMessageBox

from ykq_engine.io.atomic import resolve_target, write_atomic

_log = logging.getLogger(__name__)

#: width of an exported PNG (and the size the SVG is drawn at) [px]
EXPORT_WIDTH_PX = 1600


def _mtime_ns(path) -> int | None:
    try:
        return Path(path).stat().st_mtime_ns
    except OSError:
        return None


class Exports:
    """The exports of ``window`` (a ``MainWindow``: its plots, its last result, its document
    and its file actions for the last folder)."""

    def __init__(self, window):
        self.win = window

    def result_is_current(self) -> bool:
        """Wait for the pending sweep; True when the shown result is the current case's."""
        w = self.win
        w.wait_for_result()
        return (w.result is not None and not w.problems and not w.error
                and w.result.case == w.doc.case)

    def export_plot(self, which: str, path=None) -> bool:
        import pyqtgraph.exporters as exporters
        w = self.win
        w.commit_pending(keep_focus=True)
        if not self.result_is_current():
            QMessageBox.warning(w, "Export plot", "The plots show the last valid result, not this case; "
                                "correct its problems before exporting.")
            return False
        if path is None:
            base = "Y1" if which == "Y1" else "YQ"
            path, chosen = QFileDialog.getSaveFileName(
                w, "Export plot", str(Path(w.files.last_dir()) / f"{base}.png"),
                "PNG image (*.png);;SVG drawing (*.svg)")
            if not path:
                return False
            if not Path(path).suffix:
                path += ".svg" if "svg" in chosen.lower() else ".png"
        path = str(path)
        before = _mtime_ns(path)
        # drawn apart at the picture's size: fonts and pens scaled, case labels, no cursor
        plot = w.plots.export_plot("Y1" if which == "Y1" else "YQ", EXPORT_WIDTH_PX)
        try:
            # the exporter writes a file of its own beside nothing: into a private folder, then
            # the engine's atomic writer puts it in place (symbolic links, FIFOs, read-only
            # files: the rules of docs/files.md, as for every other file ykq writes)
            resolve_target(path)
            with tempfile.TemporaryDirectory(prefix="ykq-export-") as folder:
                tmp = str(Path(folder) / ("plot" + Path(path).suffix.lower()))
                if tmp.endswith(".svg"):
                    try:
                        exporters.SVGExporter(plot.getPlotItem()).export(tmp)
                    except ValueError:
                        # pyqtgraph 0.14's SVGExporter cannot parse the path syntax Qt >= 6.9 writes
                        self._svg_by_qt(plot, tmp)
                else:
                    ex = exporters.ImageExporter(plot.getPlotItem())
                    ex.parameters()["width"] = EXPORT_WIDTH_PX
                    if ex.export(tmp) is False:  # QImage.save failed
                        raise OSError("the image could not be saved")
                write_atomic(path, Path(tmp).read_bytes())
        except Exception as exc:  # exporter failures: disk, format, a refused target
            _log.warning("plot export to %s failed", path, exc_info=True)
            QMessageBox.critical(w, "Export plot", f"Cannot write {path}: {exc}")
            return False
        finally:
            plot.close()
            plot.deleteLater()
        after = _mtime_ns(path)
        if after is None or after == before:  # not written (an old file is not an export)
            QMessageBox.critical(w, "Export plot", f"Cannot write {path}")
            return False
        w.statusBar().showMessage(f"Exported {path}", 5000)
        return True

    @staticmethod
    def _svg_by_qt(plot, path: str) -> None:
        """The scene of ``plot`` drawn into Qt's SVG generator, the items in pyqtgraph's export
        mode (markers as paths, not pixmaps), as pyqtgraph's SVGExporter does before it edits
        the XML (the edit that fails)."""
        import pyqtgraph.exporters as exporters
        from PySide6.QtCore import QRect, QRectF
        from PySide6.QtGui import QColor, QPainter
        from PySide6.QtSvg import QSvgGenerator

        from .plot_parts import export_title
        exporter = exporters.SVGExporter(plot.getPlotItem())
        source = exporter.getSourceRect()
        width, height = round(source.width()), round(source.height())
        gen = QSvgGenerator()
        gen.setFileName(path)
        gen.setResolution(plot.logicalDpiX())  # as the axes' pictures were recorded (QPicture scales by DPI)
        gen.setSize(QRect(0, 0, width, height).size())
        gen.setViewBox(QRect(0, 0, width, height))
        title = export_title(plot.base_title, plot.result_case)
        gen.setTitle(title)
        gen.setDescription("ykq: " + title)
        painter = QPainter(gen)
        try:
            painter.fillRect(QRectF(0, 0, width, height), QColor("white"))
            exporter.setExportMode(True, {"painter": painter, "antialias": True, "background": QColor("white"),
                                          "resolutionScale": 1.0})
            exporter.getScene().render(painter, QRectF(0, 0, width, height), source)
        finally:
            exporter.setExportMode(False)
            painter.end()

    def export_excel(self, path=None) -> bool:
        w = self.win
        w.commit_pending(keep_focus=True)
        if not self.result_is_current():
            QMessageBox.warning(w, "Export Excel", "The case has problems; correct them before exporting.")
            return False
        start = w.doc.path.with_suffix(".xlsx") if w.doc.path else Path(w.files.last_dir()) / "ykq-results.xlsx"
        return self._workbook("Export Excel", "Export Excel workbook", start, path, "io.workbook.write_workbook",
                              w.result)

    def export_pdf(self, path=None) -> bool:
        """The PDF report of the shown result (``pdf_report.write_pdf``): asks for the file unless
        ``path`` is given (.pdf added when no suffix is typed); refused unless the result is the
        current case's."""
        w = self.win
        w.commit_pending(keep_focus=True)
        if not self.result_is_current():
            QMessageBox.warning(w, "Export PDF report", "The case has problems; correct them before exporting.")
            return False
        if path is None:
            start = (w.doc.path.with_suffix(".pdf") if w.doc.path
                     else Path(w.files.last_dir()) / "ykq-report.pdf")
            path, _ = QFileDialog.getSaveFileName(w, "Export PDF report", str(start), "PDF document (*.pdf)")
            if not path:
                return False
            if not Path(path).suffix:
                path += ".pdf"
        from PySide6.QtCore import Qt
        from PySide6.QtWidgets import QApplication

        from .pdf_report import write_pdf
        QApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)  # about a second: the diagrams are drawn anew
        error: str | None
        try:
            out = write_pdf(w.result, path, case_file=w.doc.path, edited=w.doc.modified)
        except (OSError, ValueError) as exc:
            error = str(exc)
        else:
            error = None
        finally:
            QApplication.restoreOverrideCursor()
        if error is not None:
            QMessageBox.critical(w, "Export PDF report", error)
            return False
        w.statusBar().showMessage(f"Exported {out}", 5000)
        return True

    def export_study(self, path=None) -> bool:
        """The Study tab's result as a workbook (``io.workbook_study.write_study_workbook``); refused while
        the tab has no result of the current case."""
        w = self.win
        w.commit_pending(keep_focus=True)
        tab = w.study
        if tab.result is None or tab.busy or tab.result.study.case != w.doc.case:
            QMessageBox.warning(w, "Export study", "The Study tab has no result of this case: run the study "
                                "(Study tab, Run) and export when it has finished.")
            return False
        start = (w.doc.path.with_name(w.doc.path.stem + "-study.xlsx") if w.doc.path
                 else Path(w.files.last_dir()) / "ykq-study.xlsx")
        return self._workbook("Export study", "Export study workbook", start, path,
                              "io.workbook_study.write_study_workbook", tab.result)

    def _workbook(self, title: str, dialog_title: str, start: Path, path, writer: str, result) -> bool:
        """Ask for the file (unless ``path`` is given; .xlsx added when no suffix is typed), write
        ``result`` with ``writer``, "module.function" of ``ykq_engine`` (the engine's atomic writer:
        "io.workbook.write_workbook", imported when first used), and say so, or show why it failed."""
        w = self.win
        if path is None:
            path, _ = QFileDialog.getSaveFileName(w, dialog_title, str(start), "Excel workbook (*.xlsx)")
            if not path:
                return False
            if not Path(path).suffix:
                path += ".xlsx"
        try:
            module, name = writer.rsplit(".", 1)
            out = getattr(importlib.import_module(f"ykq_engine.{module}"), name)(result, path, case_file=w.doc.path)
        except (OSError, ImportError, ValueError) as exc:
            QMessageBox.critical(w, title, str(exc))
            return False
        w.statusBar().showMessage(f"Exported {out}", 5000)
        return True
