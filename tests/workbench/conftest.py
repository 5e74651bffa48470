"""Workbench tests: Qt tests run inside the Xvfb that pytest-xvfb starts, on the xcb
platform (QOpenGLWidget cannot work under "offscreen"); a Qt warning fails the test
(``qt_log_level_fail`` in pyproject.toml). The Qt-free modules are tested without Qt."""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
QT_FREE = {"test_workbench_document.py", "test_workbench_clock.py", "test_workbench_loader.py",
           "test_workbench_tiers.py", "test_workbench_files.py", "test_workbench_autosave.py",
           "test_workbench_recording.py", "test_workbench_coded.py",
           "test_workbench_framering.py", "test_workbench_display_process.py"}

os.environ["QT_QPA_PLATFORM"] = "xcb"
# QtMultimedia says once per process that it found no PipeWire (it uses FFmpeg and
# PulseAudio here): not a fault of the test that happens to load it first.
os.environ.setdefault("QT_LOGGING_RULES", "qt.multimedia.symbolsresolver.warning=false")
os.environ.pop("RUTH_WORKBENCH_VIEWPORT", None)
# Autosave and recovery files go to a folder of this run, never the user's own.
os.environ["RUTH_WORKBENCH_STATE_DIR"] = tempfile.mkdtemp(prefix="ruth-workbench-state-")
# QSettings (geometry, recent files, last folders) too: never the user's own configuration.
os.environ["XDG_CONFIG_HOME"] = tempfile.mkdtemp(prefix="ruth-workbench-config-")


def pytest_configure(config: pytest.Config) -> None:
    from workbench.qt.viewport import request_gl_format

    request_gl_format()  # before pytest-qt makes the QApplication


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if os.environ.get("DISPLAY"):
        return
    skip = pytest.mark.skip(reason="no X display: install xvfb (make setup) so pytest-xvfb "
                            "can start one")
    for item in items:
        path = Path(str(item.fspath))
        if path.parent == HERE and path.name not in QT_FREE:
            item.add_marker(skip)


@pytest.fixture(autouse=True)
def _no_egl_context_current() -> Iterator[None]:
    from egl_current import set_aside

    with set_aside():
        yield


@pytest.fixture
def fake_synth() -> Iterator[object]:
    from workbench_fakes import FakeSynthesiser

    synth = FakeSynthesiser()
    yield synth
    synth.release()


@pytest.fixture
def workbench(qtbot: object, fake_synth: object) -> Iterator[object]:
    """A shown window with the fake synthesiser and the threaded loader, closed after."""
    from workbench.qt.build import build_workbench
    from workbench_fakes import close_workbench

    wb = build_workbench(synthesiser=fake_synth)  # type: ignore[arg-type]
    wb.window.resize(1280, 800)
    wb.window.show()
    qtbot.waitExposed(wb.window)  # type: ignore[attr-defined]
    yield wb
    close_workbench(wb)

