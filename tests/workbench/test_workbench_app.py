"""``ruth-workbench`` as a command: --screenshot under the X server the tests run in, the
offscreen fallback, and the message on a machine with no display."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PySide6.QtGui import QImage

from workbench_fakes import schedule_folder

pytestmark = pytest.mark.usefixtures("qapp")  # only for QImage; the app runs in a child


def run_workbench(*args: str, env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "workbench", *args], capture_output=True,
                          text=True, timeout=120, env=env or dict(os.environ))


def check_screenshot(path: Path) -> None:
    image = QImage(str(path))
    assert image.width() == 1200 and image.height() == 760
    rgb = image.convertToFormat(QImage.Format.Format_RGB888)
    data = np.frombuffer(rgb.constBits(), np.uint8, count=rgb.bytesPerLine() * rgb.height())
    right = data.reshape(rgb.height(), rgb.bytesPerLine())[60:300, 3 * 800:3 * 1150]
    assert right.reshape(-1, 3).std(axis=0).max() > 20, "the viewport part is blank"


def test_screenshot_of_a_schedule_file(tmp_path: Path) -> None:
    schedule = schedule_folder(tmp_path)
    out = tmp_path / "shots" / "main.png"
    done = run_workbench("--screenshot", str(out), "--size", "1200x760", "--at", "1.9",
                         str(schedule))
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == f"screenshot: {out}"
    check_screenshot(out)


def test_screenshot_offscreen_uses_the_image_viewport(tmp_path: Path) -> None:
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    env.pop("DISPLAY", None)
    out = tmp_path / "off.png"
    done = run_workbench("--screenshot", str(out), "--size", "1200x760",
                         str(schedule_folder(tmp_path)), env=env)
    assert done.returncode == 0, done.stderr
    check_screenshot(out)


def test_a_missing_file_fails_the_screenshot(tmp_path: Path) -> None:
    done = run_workbench("--screenshot", str(tmp_path / "x.png"), str(tmp_path / "none.json"))
    assert done.returncode == 2  # bad input
    assert "none.json" in done.stderr and not (tmp_path / "x.png").exists()


def test_without_a_display_it_says_how_to_run_under_xvfb() -> None:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    env["QT_QPA_PLATFORM"] = "xcb"
    done = run_workbench("--screenshot", "x.png", env=env)
    assert done.returncode == 2
    assert "xvfb-run -a ruth-workbench" in done.stderr
