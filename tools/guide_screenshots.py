"""Take the screenshots of docs/user-guide.md (and the README's docs/screenshot-verdict.png and
docs/screenshot-s-curve*.png) offscreen, from the application as it is, at 1366 x 768:

    QT_QPA_PLATFORM=offscreen python tools/guide_screenshots.py [FOLDER]

FOLDER defaults to docs/. Each picture is the whole window, one step of the guide (the S-curve
radius search: the S-curve tab alone).
"""

import os
import sys
import tempfile
from pathlib import Path

os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")

from PySide6.QtCore import QEventLoop, QSettings, QTimer  # noqa: E402
from PySide6.QtWidgets import QAbstractSpinBox, QApplication, QPushButton  # noqa: E402

import ykq_engine  # noqa: E402
import ykq_gui  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
SIZE = (1366, 768)


def settle(app, ms=100):
    loop = QEventLoop()
    QTimer.singleShot(ms, loop.quit)
    loop.exec()
    app.processEvents()


def window(app, case=None, path=None):
    win = ykq_gui.create_window(case, path)
    win.resize(*SIZE)
    win.show()
    assert win.wait_for_result()
    settle(app)
    return win


def tab(win, title):
    forms = win.forms
    for i in range(forms.count()):
        if forms.tabText(i).startswith(title):
            forms.setCurrentIndex(i)
            return
    raise KeyError(title)


def main(folder: Path) -> None:
    folder.mkdir(parents=True, exist_ok=True)  # QImage.save into a missing folder fails silently
    app = QApplication.instance() or QApplication([])
    # the window's layout and recent files go to a folder of their own, not the user's settings
    settings = tempfile.mkdtemp(prefix="ykq-screenshots-")
    QSettings.setDefaultFormat(QSettings.Format.IniFormat)
    for fmt in (QSettings.Format.IniFormat, QSettings.Format.NativeFormat):
        QSettings.setPath(fmt, QSettings.Scope.UserScope, settings)
    win = window(app)
    tab(win, "Wagon")
    win.grab().save(str(folder / "guide-wagon.png"))
    tab(win, "Track")
    settle(app)
    win.grab().save(str(folder / "guide-track.png"))
    tab(win, "Coupling")
    settle(app)
    win.grab().save(str(folder / "guide-coupling.png"))
    tab(win, "Wagon")
    win.tabs.setCurrentWidget(win.tabs.verdict)
    sizes = win.right.sizes()
    win.right.setSizes([sum(sizes) - 300, 300])  # the splitter dragged up: every row in sight
    settle(app)
    win.grab().save(str(folder / "guide-verdict.png"))
    win.grab().save(str(folder / "screenshot-verdict.png"))  # the README's
    win.right.setSizes(sizes)
    # the study: the radius from 100 to 350 m, the paper case with a = 4 m and the paper's sign
    win.doc.edit("wagon.pitch_m", 4.0)
    win.doc.edit("method.coupling_model", "front_end")
    win.doc.edit("study.count", 26)
    assert win.wait_for_result()
    loop = QEventLoop()
    win.study.finished.connect(loop.quit)
    win.views.setCurrentWidget(win.study)
    QTimer.singleShot(120_000, loop.quit)
    loop.exec()
    settle(app)
    win.grab().save(str(folder / "guide-study.png"))
    win.doc.undo_stack.setClean()
    win.close()
    # measured profiles: the example case of a measured wheel on UIC60
    example = ROOT / "examples" / "car7216_uic60_r150.toml"
    win = window(app, ykq_engine.load_case(example), example)
    tab(win, "Wheel")
    settle(app)
    win.grab().save(str(folder / "guide-wheelrail.png"))
    win.close()
    # the S-curve tab: Z_max of the paper case, then the smallest radius for Z = 100 kN
    win = window(app)
    win.views.setCurrentWidget(win.propel)
    win.findChild(QPushButton, "propel.compute").click()
    settle(app)
    win.grab().save(str(folder / "screenshot-s-curve.png"))
    win.findChild(QAbstractSpinBox, "radius_for.force_kN").setValue(100.0)
    win.findChild(QPushButton, "radius_for.compute").click()
    settle(app)
    win.propel.grab().save(str(folder / "screenshot-s-curve-radius.png"))
    win.doc.undo_stack.setClean()
    win.close()


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "docs")
