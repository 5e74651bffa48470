"""The web page, in a real browser: headless Chromium (Debian's chromium) loads it from a
local server, plays it with its sound to the brow raise baton's peak (driven through the
DevTools protocol), and its screenshot shows the brows raised,
where `ruth still` at the same time shows them (and lower at rest)."""

from __future__ import annotations

import functools
import json
import re
import shutil
import subprocess
import threading
from collections.abc import Iterator
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

import av
import numpy as np
import pytest

from chromium_cdp import Page
from ruth_engine.export.command import ExportRequest, write_export
from ruth_engine.schedule.model import Schedule

SCHEDULE = Path(__file__).resolve().parents[1] / "fixtures" / "interchange" / "mixed.schedule.json"
SIZE = (640, 480)
REST = 3.1  # after every action
BROW_COLUMNS = ((250, 295), (345, 390))  # the brows in RUTH's front view at 640x480


def chromium() -> str:
    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        pytest.skip("Chromium is not installed (make setup installs Debian's chromium)")
    return exe


@pytest.fixture(scope="module")
def page(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("web") / "stimulus"
    write_export(ExportRequest("web", SCHEDULE, folder))
    return folder


@pytest.fixture(scope="module")
def server(page: Path) -> Iterator[str]:
    class Quiet(SimpleHTTPRequestHandler):
        def log_message(self, format: str, *args: object) -> None:
            pass

    httpd = ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Quiet, directory=str(page)))
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{httpd.server_address[1]}"
    httpd.shutdown()
    httpd.server_close()


def browser(profile: Path, *extra: str) -> subprocess.CompletedProcess[str]:
    args = [chromium(), "--headless", "--no-sandbox", "--disable-gpu", "--use-gl=angle",
            "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
            "--disable-background-networking", "--disable-component-update", "--disable-sync",
            "--no-first-run", "--autoplay-policy=no-user-gesture-required",
            f"--user-data-dir={profile}", f"--window-size={SIZE[0]},{SIZE[1]}",
            "--virtual-time-budget=20000", *extra]
    return subprocess.run(args, capture_output=True, text=True, timeout=180, check=True)


def screenshot(url: str, out: Path, profile: Path) -> np.ndarray:
    browser(profile, f"--screenshot={out}", url)
    return read_png(out)


def read_png(path: Path) -> np.ndarray:
    with av.open(str(path)) as container:
        frame = next(container.decode(video=0))
        image: np.ndarray = frame.to_ndarray(format="rgb24").astype(np.int32)
    return image


def brow_top(image: np.ndarray) -> float:
    """Median row where the brow starts: in each brow column, below the hair (the first skin
    pixel under the top of the head), the first dark pixel."""
    tops = []
    for x0, x1 in BROW_COLUMNS:
        for x in range(x0, x1):
            col = image[90:230, x].sum(axis=1) / 3.0
            bright = np.nonzero(col > 140)[0]
            if len(bright) == 0:
                continue
            dark = np.nonzero(col[bright[0]:] < 110)[0]
            if len(dark):
                tops.append(90 + bright[0] + dark[0])
    assert len(tops) > 60, "no brows found in the picture"
    return float(np.median(tops))


def still(schedule_path: Path, t: float, out: Path) -> np.ndarray:
    from ruth_engine.animate.track import params_at
    from ruth_engine.render.offscreen import render_png
    from ruth_engine.schedule.io import load_schedule

    render_png(params_at(load_schedule(schedule_path), t), out, size=SIZE, view="front")
    return read_png(out)


def test_the_folder_is_self_contained(page: Path, schedule: Schedule) -> None:
    names = sorted(p.relative_to(page).as_posix() for p in page.rglob("*") if p.is_file())
    assert names == ["index.html", "player.js", "ruth.glb", "speech.wav", "stimulus.json",
                     "three/LICENSE", "three/addons/loaders/GLTFLoader.js",
                     "three/addons/utils/BufferGeometryUtils.js", "three/package.json",
                     "three/three.module.js"]
    assert "MIT" in (page / "three" / "LICENSE").read_text()
    for name in ("index.html", "player.js"):
        assert "http://" not in (page / name).read_text().replace("http://www.w3", "")
        assert "https://" not in (page / name).read_text()
    stim = json.loads((page / "stimulus.json").read_text())
    assert stim["duration"] == schedule.duration and stim["fps"] == 30.0
    assert stim["audio"] == "speech.wav" and stim["parameters"]["animate"] == "rule"
    assert len(stim["actions"]) == len(schedule.actions)


def test_chromium_plays_to_the_brow_peak_and_shows_the_brows_raised(
        server: str, schedule: Schedule, tmp_path: Path) -> None:
    brow = next(a for a in schedule.actions if a.label == "1+2*")
    peak = round((brow.peak_start + brow.peak_end) / 2 * 30) / 30  # a frame at the peak
    page = Page(chromium(), f"{server}/index.html?controls=0", tmp_path / "profile", SIZE)
    try:
        page.wait_for("document.body && document.body.dataset.drawn !== undefined && !!window.ruth")
        reached = page.evaluate(f"window.ruth.playTo({peak})")  # plays the sound, stops there
        assert reached["played"] >= peak and reached["drawn"] == pytest.approx(peak, abs=1e-9)
        web_peak = read_png(page.screenshot(tmp_path / "peak.png"))
        assert page.evaluate(f"window.ruth.seek({REST})") == pytest.approx(REST)
        page.evaluate("new Promise(r => requestAnimationFrame(() => r(1)))")
        web_rest = read_png(page.screenshot(tmp_path / "rest.png"))
    finally:
        page.close()
    assert web_peak.shape[:2] == (SIZE[1], SIZE[0]) and web_peak.std() > 20, "the page drew nothing"
    ruth_peak = still(SCHEDULE, peak, tmp_path / "still-peak.png")
    ruth_rest = still(SCHEDULE, REST, tmp_path / "still-rest.png")
    raised = brow_top(web_rest) - brow_top(web_peak)
    assert raised >= 4, f"the web page's brows rose {raised} px"
    assert brow_top(ruth_rest) - brow_top(ruth_peak) >= 4
    assert abs(brow_top(web_peak) - brow_top(ruth_peak)) <= 4  # the same face, the same camera
    assert abs(brow_top(web_rest) - brow_top(ruth_rest)) <= 4


def test_frame_parameter_seeks_to_that_frame(server: str, tmp_path: Path) -> None:
    a = screenshot(f"{server}/index.html?frame=10&controls=0", tmp_path / "f10.png", tmp_path / "p1")
    b = screenshot(f"{server}/index.html?t={10 / 30}&controls=0", tmp_path / "t.png", tmp_path / "p2")
    assert np.abs(a - b).max() <= 2
