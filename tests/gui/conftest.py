"""GUI test fixtures: QSettings and QStandardPaths go to a temporary folder, never the user's."""

import pytest
from PySide6.QtCore import QSettings, QStandardPaths


@pytest.fixture(autouse=True)
def isolated_settings(tmp_path, qapp):
    QStandardPaths.setTestModeEnabled(True)
    QSettings.setDefaultFormat(QSettings.IniFormat)
    folder = tmp_path / "settings"
    folder.mkdir()
    for fmt in (QSettings.IniFormat, QSettings.NativeFormat):
        QSettings.setPath(fmt, QSettings.UserScope, str(folder))
    yield folder


@pytest.fixture
def window(qtbot, monkeypatch):
    """The main window on the paper case, first result drawn. Closing never prompts."""
    import ykq_gui
    win = ykq_gui.create_window()
    qtbot.addWidget(win, before_close_func=lambda w: w.doc.undo_stack.setClean())
    win.resize(1366, 768)
    win.show()
    assert win.wait_for_result()
    return win
