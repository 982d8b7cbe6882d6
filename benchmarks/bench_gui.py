"""GUI latency: median time from an edit (track.radius_m set through its widget, the paper case)
to both redrawn diagrams over 50 edits (goal <= 16 ms, one 60 Hz frame: dragging a
value stays smooth), and the time from starting Python to the first drawn main window (goal
< 2 s). Runs offscreen unless a display is asked for with QT_QPA_PLATFORM. The machine's load
shows in the figures: on 2 shared cores, compare the quartiles too.

Where an edit's time goes (timed per call, the paper case, medians): the engine's sweep about
3.7 ms and its verdict (assess) 2.4 ms; the forms' refresh 1 ms (the Coupling tab's markers at
the radius, an engine solve of about 3 ms, wait until that tab is shown; the Wheel & rail tab
reads the bundled profiles once); the Study and S-curve tabs' set_case 0.6 ms; the diagrams'
data and texts 1.5 ms and their drawing about 1 ms each (curves and markers; axes and texts are
cached pixmaps); the results table 1 ms (cells); the rest Qt's event handling and painting of the
other widgets (the table, the status bar).

    python benchmarks/bench_gui.py
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

STARTUP_CHILD = r"""
import sys, time
from PySide6.QtCore import QSettings, QStandardPaths, QTimer
QStandardPaths.setTestModeEnabled(True)
QSettings.setDefaultFormat(QSettings.IniFormat)
QSettings.setPath(QSettings.IniFormat, QSettings.UserScope, sys.argv[1])
import ykq_gui
from ykq_gui.app import application
app = application()
win = ykq_gui.create_window()
win.show()
def drawn():
    win.wait_for_result()
    win.plots.y1.repaint(); win.plots.yq.repaint(); win.repaint()
    print("DRAWN", len(win.plots.curves_y1), flush=True)
    app.quit()
QTimer.singleShot(0, drawn)
app.exec()
"""


def startup_s(settings_dir: str) -> float:
    t0 = time.perf_counter()
    proc = subprocess.Popen([sys.executable, "-c", STARTUP_CHILD, settings_dir], stdout=subprocess.PIPE, text=True)
    for line in proc.stdout:
        if line.startswith("DRAWN"):
            t = time.perf_counter() - t0
            assert line.split()[1] == "4", line
            proc.wait(30)
            return t
    raise RuntimeError("the window was never drawn")


class _PaintWatch:
    """Records which of some widgets received a paint event since ``reset``."""

    def __init__(self, widgets):
        from PySide6.QtCore import QEvent, QObject

        watch = self

        class Filter(QObject):
            def eventFilter(self, obj, event):
                if event.type() == QEvent.Paint:
                    watch.seen.add(id(obj))
                return False

        self.widgets = widgets
        self.filter = Filter()
        self.seen: set[int] = set()
        for w in widgets:
            w.installEventFilter(self.filter)

    def reset(self):
        self.seen.clear()

    def all(self) -> bool:
        return all(id(w) in self.seen for w in self.widgets)


def edit_latencies_ms(settings_dir: str, n: int = 50) -> list[float]:
    from PySide6.QtCore import QSettings, QStandardPaths
    QStandardPaths.setTestModeEnabled(True)
    QSettings.setDefaultFormat(QSettings.IniFormat)
    QSettings.setPath(QSettings.IniFormat, QSettings.UserScope, settings_dir)
    from PySide6.QtWidgets import QAbstractSpinBox, QApplication

    import ykq_engine
    import ykq_gui
    win = ykq_gui.create_window()
    win.resize(1366, 768)
    win.show()
    win.wait_for_result()
    QApplication.processEvents()
    spin = win.findChild(QAbstractSpinBox, "track.radius_m")
    painted = _PaintWatch([win.plots.y1.viewport(), win.plots.yq.viewport()])
    out = []
    for i in range(n):
        radius = 150.0 + 4.0 * ((i % 25) + 1)
        painted.reset()
        t0 = time.perf_counter()
        spin.setValue(radius)  # what Enter after typing does: one committed edit
        win.wait_for_result()
        painted.reset()  # count only paints of the new result
        while not painted.all():  # the event loop paints both diagrams
            QApplication.processEvents()
        out.append((time.perf_counter() - t0) * 1000.0)
        assert win.result.case.track.radius_m == radius
        QApplication.processEvents()  # let the rest of the window settle before the next edit
    expected = ykq_engine.sweep(win.doc.case)
    assert (win.plots.curves_y1[0].getData()[1] == expected.cases[0].Y1_kN).all()
    win.doc.undo_stack.setClean()
    win.close()
    return out


def study_waits_ms(key: str, count: int) -> tuple[float, float]:
    """The longest time the window's event loop waits (a 5 ms timer's largest gap) while the
    Study tab runs a ``count``-value study over ``key``, and in the 2 s after it has drawn it."""
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication

    import ykq_gui
    win = ykq_gui.create_window()
    win.resize(1366, 768)
    win.show()
    win.wait_for_result()
    win.doc.edit("study.key", key)
    win.doc.edit("study.count", count)
    if key != "track.radius_m":
        win.doc.edit("study.start", 0.0)
        win.doc.edit("study.stop", 400.0)
    gaps: dict[str, float] = {"during": 0.0, "after": 0.0}
    state = {"phase": "during", "last": time.perf_counter(), "end": None}

    def tick() -> None:
        now = time.perf_counter()
        gaps[state["phase"]] = max(gaps[state["phase"]], now - state["last"])
        state["last"] = now

    def finished() -> None:
        tick()
        state["phase"], state["end"] = "after", time.perf_counter()

    timer = QTimer()
    timer.timeout.connect(tick)
    timer.start(5)
    win.study.finished.connect(finished)
    win.views.setCurrentWidget(win.study)
    while state["end"] is None or time.perf_counter() - state["end"] < 2.0:
        QApplication.processEvents()
        time.sleep(0.001)
    timer.stop()
    win.doc.undo_stack.setClean()
    win.close()
    return gaps["during"] * 1000.0, gaps["after"] * 1000.0


def main() -> int:
    with tempfile.TemporaryDirectory() as d:
        starts = [startup_s(d) for _ in range(3)]
        lat = edit_latencies_ms(d)
        waits = [(key, n, *study_waits_ms(key, n))
                 for key, n in (("track.radius_m", 100000), ("coupling[4].force_kN", 100000))]
    med = statistics.median(lat)
    q1, _, q3 = statistics.quantiles(lat, n=4)
    print(f"edit -> redrawn plot: median {med:.1f} ms over {len(lat)} edits "
          f"(quartiles {q1:.1f} / {q3:.1f}, min {min(lat):.1f}, max {max(lat):.1f}; goal <= 16 ms) "
          f"{'OK' if med <= 16 else 'SLOW'}")
    best = min(starts)
    print(f"start -> first drawn window: {best:.2f} s (best of 3; all {', '.join(f'{s:.2f}' for s in starts)}; "
          f"goal < 2 s) {'OK' if best < 2 else 'SLOW'}")
    for key, n, during, after in waits:
        print(f"Study tab, {n} values of {key}: the window waits at most {during:.0f} ms while it runs, "
              f"{after:.0f} ms once drawn (goal < 200 ms) {'OK' if max(during, after) < 200 else 'SLOW'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
