"""``ruth-workbench --live``: the window is a client of the engine's live pipeline. Its
viewport paints the display thread's frames, its command line queues commands, Esc
interrupts; and ``ruth live`` (no --headless) hands over to it and ends with its input."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from PySide6.QtCore import Qt
from pytestqt.qtbot import QtBot

from ruth_engine.live.engine import LiveRuth
from workbench.qt.live import LiveWindow

LIVE_TESTS = Path(__file__).resolve().parents[1] / "live"
sys.path.insert(0, str(LIVE_TESTS))
from live_fixtures import play_line  # noqa: E402


def no_festival(markup: object) -> object:
    raise AssertionError("no Festival here")


def test_the_window_draws_the_live_frames_and_takes_commands(qtbot: QtBot, tmp_path: Path) -> None:
    live = LiveRuth(synthesiser=no_festival)  # type: ignore[arg-type]
    window = LiveWindow(live)
    qtbot.addWidget(window)
    window.resize(640, 560)
    window.show()
    qtbot.waitExposed(window)
    try:
        rest = window.viewport.grabFramebuffer()
        qtbot.keyClicks(window.command_line, play_line(tmp_path, "uh-huh", stretch=3.0))
        qtbot.keyClick(window.command_line, Qt.Key.Key_Return)
        qtbot.waitUntil(lambda: window.viewport.params.jaw > 0.2, timeout=10000)  # "uh": open
        assert window.command_line.text() == ""
        assert "started" in window.last_event.text() or "queued" in window.last_event.text()
        painted = window.viewport.frames_painted
        qtbot.waitUntil(lambda: window.viewport.frames_painted > painted + 5, timeout=5000)
        open_mouth = window.viewport.grabFramebuffer()
        diff = np.abs(_pixels(open_mouth) - _pixels(rest)).max(axis=2)
        assert (diff > 40).sum() > 200  # the face on screen moved
        qtbot.keyClick(window.command_line, Qt.Key.Key_Escape)
        qtbot.waitUntil(lambda: live.latest_frame().request_id == 0, timeout=2000)
        qtbot.waitUntil(lambda: window.viewport.params.jaw == 0.0, timeout=2000)
        assert "sound: none" in " ".join(w.text() for w in window.statusBar().findChildren(
            type(window.last_event)))
    finally:
        live.close()


def _pixels(image: object) -> np.ndarray:
    from PySide6.QtGui import QImage

    assert isinstance(image, QImage)
    rgb = image.convertToFormat(QImage.Format.Format_RGB888)
    data = np.frombuffer(rgb.constBits(), np.uint8).reshape(rgb.height(), rgb.bytesPerLine())
    return data[:, : rgb.width() * 3].reshape(rgb.height(), rgb.width(), 3).astype(np.int16)


def test_ruth_live_hands_over_to_the_window(tmp_path: Path) -> None:
    shot = tmp_path / "live.png"
    began = time.monotonic()
    done = subprocess.run([sys.executable, "-m", "ruth_engine", "live", "--no-sound",
                           "--size", "480x400", "--screenshot", str(shot), "--screenshot-at",
                           "0.5"], input=play_line(tmp_path, "mm") + "\nwait\n",
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert '"event": "finished"' in done.stdout and "screenshot" in done.stderr
    assert shot.exists() and time.monotonic() - began < 120
