"""What the standalone build bundles: one list shared by installers/ykq.spec and the tests.

Every path here is computed from this file's location (the repository root is its parent's
parent), so nothing from the developer's machine is baked into the build. Both the spec and
tests/test_installers.py import this module; keep it free of PyInstaller imports.
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SRC = ROOT / "src"
RESOURCES = ROOT / "resources"
INSTALLERS = ROOT / "installers"

APP_NAME = "ykq"


def _version() -> str:
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib
    with open(ROOT / "pyproject.toml", "rb") as f:
        return tomllib.load(f)["project"]["version"]


VERSION = _version()
ENTRY_SCRIPT = INSTALLERS / "ykq_main.py"

ICON_SIZES = (16, 32, 48, 64, 128, 256, 512)
ICON_SVG = RESOURCES / "ykq.svg"
ICON_ICO = RESOURCES / "ykq.ico"      # Windows executable / installer icon
ICON_ICNS = RESOURCES / "ykq.icns"    # macOS .app icon
ICON_PNGS = {n: RESOURCES / f"ykq-{n}.png" for n in ICON_SIZES}

# Package data: (glob relative to ROOT, destination folder inside the frozen app).
# The destinations mirror the package layout so importlib.resources finds the files.
DATA_GLOBS: list[tuple[str, str]] = [
    ("src/ykq_engine/data/*.csv", "ykq_engine/data"),     # S78 profile, Table 4, ...
    ("src/ykq_engine/data/*.toml", "ykq_engine/data"),
    ("resources/*.svg", "ykq_gui/resources"),             # app icon (the window loads ykq.svg)
    ("resources/*.png", "ykq_gui/resources"),
    ("resources/*.ico", "ykq_gui/resources"),
    ("examples/*.toml", "examples"),                      # the paper case as a case file
]

# The package ykq_gui.resources is the top-level folder resources/ (pyproject's package-dir);
# the spec adds it as a module explicitly because it is not below src/ykq_gui/.
RESOURCES_PACKAGE = ("ykq_gui.resources", RESOURCES / "__init__.py")

# Qt modules that ykq (and pyqtgraph, as ykq uses it) needs. Everything else of PySide6 is excluded.
# pyqtgraph >= 0.14 imports QtOpenGL and QtOpenGLWidgets unconditionally (pyqtgraph.Qt.OpenGLHelpers).
QT_MODULES_USED = ("QtCore", "QtGui", "QtWidgets", "QtSvg", "QtOpenGL", "QtOpenGLWidgets")

QT_MODULES_EXCLUDED = (
    "Qt3DAnimation", "Qt3DCore", "Qt3DExtras", "Qt3DInput", "Qt3DLogic", "Qt3DRender",
    "QtAxContainer", "QtBluetooth", "QtCharts", "QtConcurrent", "QtDataVisualization", "QtDBus",
    "QtDesigner", "QtGraphs", "QtGraphsWidgets", "QtHelp", "QtHttpServer", "QtLabsStyleKit",
    "QtLocation", "QtMultimedia", "QtMultimediaWidgets", "QtNetwork", "QtNetworkAuth", "QtNfc",
    "QtPdf", "QtPdfWidgets", "QtPositioning", "QtPrintSupport",
    "QtQml", "QtQmlFeatures", "QtQuick", "QtQuick3D", "QtQuickControls2", "QtQuickTest",
    "QtQuickWidgets", "QtRemoteObjects", "QtScxml", "QtSensors", "QtSerialBus", "QtSerialPort",
    "QtSpatialAudio", "QtSql", "QtStateMachine", "QtSvgWidgets", "QtTest", "QtTextToSpeech",
    "QtUiTools", "QtWebChannel", "QtWebEngineCore", "QtWebEngineQuick", "QtWebEngineWidgets",
    "QtWebSockets", "QtWebView", "QtXml",
)

# Python packages that must never end up in the app (developer tools, other GUI toolkits, ...).
EXCLUDED_PACKAGES = (
    "tkinter", "_tkinter", "turtle", "turtledemo", "idlelib", "lib2to3", "pydoc_data",
    "matplotlib", "IPython", "ipykernel", "jupyter_client", "jupyter_core", "notebook",
    "pytest", "_pytest", "pytestqt", "hypothesis", "py", "pluggy", "sphinx", "docutils",
    "setuptools", "pkg_resources", "pip", "wheel", "PyInstaller", "pandas", "PIL", "lxml",
    "yaml",  # only numpy.__config__ (show_config) would use it
    "charset_normalizer", "numpy.f2py", "numpy.distutils",
    # No networking: drop OpenSSL (hashlib falls back to its built-in algorithms) and readline.
    "ssl", "_ssl", "_hashlib", "readline",
    "PyQt5", "PyQt6", "PySide2", "shiboken2",
    # Parts of pyqtgraph that ykq does not use (OpenGL, Jupyter, demos, flowchart, canvas).
    "pyqtgraph.opengl", "pyqtgraph.jupyter", "pyqtgraph.examples", "pyqtgraph.flowchart",
    "pyqtgraph.canvas",
)

# Qt plugin folders (below PySide6/Qt/plugins) worth keeping; every other folder is dropped.
QT_PLUGIN_DIRS_KEPT = (
    "platforms", "platformthemes", "platforminputcontexts", "imageformats", "iconengines",
    "styles", "xcbglintegrations", "wayland-decoration-client", "wayland-graphics-integration-client",
    "wayland-shell-integration",
)
# Single plugins dropped from the kept folders (unused platforms and image formats).
QT_PLUGINS_DROPPED = (
    "qvnc", "qlinuxfb", "qeglfs", "qminimalegl", "qvkkhrdisplay", "qpdf", "qtiff", "qwebp",
    "qicns", "qtga", "qwbmp",
    "qgtk3",  # needs the system's GTK 3 and drags in cairo/gdk; xdgdesktopportal covers dialogs
)
# Qt translations are dropped: ykq's UI is English only.
DROP_QT_TRANSLATIONS = True


def _python_sources(package: str) -> list[Path]:
    return sorted((SRC / package).rglob("*.py"))


def engine_imports_scipy() -> bool:
    """True if any engine or GUI module imports scipy; scipy is bundled only then (it is big)."""
    pattern = re.compile(r"^\s*(?:import|from)\s+scipy\b", re.MULTILINE)
    return any(pattern.search(p.read_text("utf-8", errors="replace"))
               for pkg in ("ykq_engine", "ykq_gui") for p in _python_sources(pkg))


def excludes() -> list[str]:
    out = list(EXCLUDED_PACKAGES) + [f"PySide6.{m}" for m in QT_MODULES_EXCLUDED]
    if not engine_imports_scipy():
        out.append("scipy")
    if sys.version_info >= (3, 11):
        out.append("tomli")  # the stdlib tomllib is used instead
    return out


def hidden_imports() -> list[str]:
    """Every module of ykq_engine and ykq_gui (the GUI may import some lazily), plus the Qt
    modules used (pyqtgraph imports QtSvg in a try block)."""
    mods: list[str] = []
    for pkg in ("ykq_engine", "ykq_gui"):
        for p in _python_sources(pkg):
            parts = list(p.relative_to(SRC).with_suffix("").parts)
            if parts[-1] == "__init__":
                parts.pop()
            if parts[-1] == "__main__":
                continue
            mods.append(".".join(parts))
    mods += [f"PySide6.{m}" for m in QT_MODULES_USED]
    return mods


def datas() -> list[tuple[str, str]]:
    """(absolute source file, destination folder in the app) for every bundled data file."""
    out: list[tuple[str, str]] = []
    for pattern, dest in DATA_GLOBS:
        for path in sorted(ROOT.glob(pattern)):
            if path.is_file():
                out.append((str(path), dest))
    return out


def keep_qt_file(dest: str) -> bool:
    """Filter for the binaries/datas PyInstaller collected: False for unneeded Qt plugins and
    translations. `dest` is the destination path inside the app, e.g.
    'PySide6/Qt/plugins/platforms/libqvnc.so'."""
    d = dest.replace("\\", "/")
    if DROP_QT_TRANSLATIONS and "/translations/" in f"/{d}" and ("PySide6" in d or "Qt" in d):
        return False
    m = re.search(r"(?:^|/)plugins/([^/]+)/([^/]+)$", d)
    if m and ("PySide6" in d or "Qt" in d):
        folder, name = m.groups()
        if folder not in QT_PLUGIN_DIRS_KEPT:
            return False
        stem = re.sub(r"^lib", "", name.split(".")[0])
        if stem in QT_PLUGINS_DROPPED:
            return False
    # Qt libraries of excluded modules that a plugin might still have dragged in.
    for mod in ("WebEngine", "Quick", "Qml", "3D", "Multimedia", "Pdf", "VirtualKeyboard",
                "Network", "EglFS", "EglFs"):
        if re.search(rf"(?:^|/)(?:lib)?Qt6?{mod}", d):
            return False
    return True
