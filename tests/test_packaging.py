"""Runtime dependencies are what the app imports: scipy only for the tests, no platformdirs."""

import os
import subprocess
import sys
from pathlib import Path

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

ROOT = Path(__file__).resolve().parent.parent
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text("utf-8"))["project"]


def _names(requirements):
    return {r.split(";")[0].split(">")[0].split("=")[0].split("<")[0].strip().lower() for r in requirements}


def test_runtime_dependencies_are_imported_by_the_app():
    runtime = _names(PROJECT["dependencies"])
    assert "scipy" not in runtime and "platformdirs" not in runtime
    assert {"numpy", "openpyxl", "pyside6-essentials", "pyqtgraph", "tomli-w"} <= runtime
    assert "scipy" in _names(PROJECT["optional-dependencies"]["test"])


def test_the_engine_and_the_gui_load_no_scipy():
    code = ("import sys, ykq_engine, ykq_engine.io.workbook, ykq_gui.app, ykq_gui.selftest\n"
            "ykq_engine.sweep(ykq_engine.paper_case())\n"
            "print(sorted(m for m in sys.modules if m.split('.')[0] in ('scipy', 'platformdirs')))")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120,
                       env=dict(os.environ, QT_QPA_PLATFORM="offscreen"))
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip() == "[]"


def _bundle():
    import importlib.util
    spec = importlib.util.spec_from_file_location("ykq_installers_bundle_pkg", ROOT / "installers" / "bundle.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_bundle_filters_of_the_smaller_folder():
    b = _bundle()
    assert not b.keep_linux_lib("libstdc++.so.6") and not b.keep_linux_lib("libX11.so.6")
    assert b.keep_linux_lib("PySide6/Qt/lib/libQt6Core.so.6") and b.keep_linux_lib("libdbus-1.so.3")
    assert not b.keep_data_file("pyqtgraph/icons/peegee/peegee.svg")
    assert b.keep_data_file("pyqtgraph/icons/auto.png") and b.keep_data_file("ykq_gui/resources/ykq.svg")
    assert b.strippable("numpy/_core/_multiarray_umath.cpython-311-x86_64-linux-gnu.so")
    assert not b.strippable("numpy.libs/libscipy_openblas64_-32a4b2a6.so")
    assert not b.keep_qt_file("PySide6/Qt/plugins/platforms/libqwayland.so")
    assert not b.keep_qt_file("PySide6/Qt/plugins/wayland-shell-integration/libxdg-shell.so")
    assert not b.keep_qt_file("PySide6/Qt/lib/libQt6WaylandClient.so.6")
    assert not b.keep_qt_file("PySide6/Qt/plugins/imageformats/libqjpeg.so")
    excludes = b.excludes()
    assert "numpy.random" in excludes and "numpy.fft" not in excludes and "_codecs_jp" in excludes
    assert b.installed_from_checkout() == b.RESOURCES.resolve().is_relative_to(ROOT)


def test_the_bundle_holds_every_file_pip_installs_as_package_data():
    b = _bundle()
    bundled = {(Path(src).resolve(), dest) for src, dest in b.datas()}
    package_data = tomllib.loads((ROOT / "pyproject.toml").read_text("utf-8"))["tool"]["setuptools"]["package-data"]
    n = 0
    for package, patterns in package_data.items():
        for pattern in patterns:
            for path in b.package_dir(package).glob(pattern):
                dest = Path(*package.split("."), Path(pattern).parent).as_posix()
                assert (path.resolve(), dest) in bundled, (package, pattern, path)
                n += 1
    assert n >= 15  # the engine's tables and profiles, the icons
