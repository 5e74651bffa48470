"""`ruth stimuli` end to end on a small design: Festival, alignment, video, manifest, lists."""

from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import av
import numpy as np
import pytest

from stimuli_support import check_stimuli, make_design

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "export"))

pytestmark = pytest.mark.festival

ITEMS = ["bobby", "mary", "rec-bobby", "rec-bobby-markup"]
CONDITIONS = ["brow-on_jog-on", "brow-on_jog-off", "brow-off_jog-on", "brow-off_jog-off"]


def ruth(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "ruth_engine", *args], capture_output=True,
                          text=True, timeout=600)


def test_a_design_renders_reproducibly_and_resumes(design_file: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    first = ruth("stimuli", str(design_file), "-o", str(out), "--jobs", "2")
    assert first.returncode == 0, first.stderr
    assert "4 items x 4 conditions = 16 videos: 16 rendered, 0 kept" in first.stdout
    assert "stimuli: 4/4 items" in first.stderr  # one task per item, all its conditions
    rows = check_stimuli(out, ITEMS, CONDITIONS)
    assert list(rows[0]) == ["item", "condition", "file", "duration_s", "sha256", "brow", "jog"]
    assert {(r["condition"], r["brow"], r["jog"]) for r in rows} == {
        ("brow-on_jog-on", "on", "on"), ("brow-on_jog-off", "on", "off"),
        ("brow-off_jog-on", "off", "on"), ("brow-off_jog-off", "off", "off")}
    by_file = {r["file"]: r for r in rows}
    # The conditions differ in the face only: one speech, four faces.
    sounds = {c: _sound(out / f"bobby/{c}.mp4") for c in CONDITIONS}
    assert all(np.array_equal(sounds[c], sounds[CONDITIONS[0]]) for c in CONDITIONS)
    assert len({by_file[f"bobby/{c}.mp4"]["sha256"] for c in CONDITIONS}) == 4

    again = ruth("stimuli", str(design_file), "-o", str(out))
    assert "0 rendered, 16 kept (finished before)" in again.stdout, again.stderr

    (out / "mary" / "brow-off_jog-on.mp4").unlink()  # a lost file is made again, alone
    (out / "bobby" / "brow-on_jog-on.mp4").write_bytes(b"damaged")
    third = ruth("stimuli", str(design_file), "-o", str(out))
    assert "2 rendered, 14 kept" in third.stdout, third.stderr
    assert check_stimuli(out, ITEMS, CONDITIONS) == rows  # the same bytes again

    elsewhere = tmp_path / "elsewhere"
    fresh = ruth("stimuli", str(design_file), "-o", str(elsewhere), "--jobs", "1")
    assert fresh.returncode == 0, fresh.stderr
    assert (elsewhere / "manifest.csv").read_bytes() == (out / "manifest.csv").read_bytes()
    for path in sorted((out / "lists").glob("*.csv")):
        assert (elsewhere / "lists" / path.name).read_bytes() == path.read_bytes()


def _sound(path: Path) -> np.ndarray:
    with av.open(str(path)) as container:
        return np.concatenate([f.to_ndarray().ravel() for f in container.decode(audio=0)])


def test_a_bad_design_is_refused_before_anything_renders(design_file: Path,
                                                         tmp_path: Path) -> None:
    text = design_file.read_text().replace('jog = ["on", "off"]', 'jog = ["on", "of"]')
    design_file.write_text(text)
    out = tmp_path / "out"
    result = ruth("stimuli", str(design_file), "-o", str(out))
    assert result.returncode == 2
    assert f"{design_file}:7:14: factor 'jog' has no level 'of'" in result.stderr
    assert not out.exists()


def test_an_item_that_fails_is_reported_and_the_rest_go_on(design_file: Path,
                                                           tmp_path: Path) -> None:
    # A transcript that does not fit its recording fails at alignment; the run goes on.
    (design_file.parent / "wrong.txt").write_text("Mary rolled the barrel and the ledger\n")
    design_file.write_text("""items = ["bobby.ruth", "mary.ruth",
         { audio = "bobby.wav", coding = "wrong.txt", name = "wrong" },
         { audio = "bobby.wav", coding = "bobby.TextGrid", name = "rec" }]
factors = { brow = ["on", "off"] }
lists = { seed = 1 }
render = { size = "96x72", fps = 10 }
""")
    out = tmp_path / "out"
    result = ruth("stimuli", str(design_file), "-o", str(out), "--jobs", "2")
    assert result.returncode == 1
    assert "failed:  wrong: " in result.stderr and "does not fit the recording" in result.stderr
    assert "4 items x 2 conditions = 8 videos: 6 rendered, 0 kept (finished before), " \
           "2 missing" in result.stdout
    assert "lists:    not written" in result.stdout
    assert not (out / "wrong").exists() and not (out / "lists").exists()


def test_rule_and_coded_timing_of_a_coded_recording(design_file: Path, tmp_path: Path) -> None:
    design_file.write_text("""items = [{ audio = "bobby.wav", coding = "bobby.TextGrid" }]
[factors]
timing = ["rule", "coded"]
blink = ["on", "off"]
[render]
size = "96x72"
fps = 10
""")
    out = tmp_path / "out"
    result = ruth("stimuli", str(design_file), "-o", str(out))
    assert result.returncode == 0, result.stderr
    rows = {r["condition"]: r for r in csv.DictReader((out / "manifest.csv").open())}
    assert sorted(rows) == ["timing-coded_blink-off", "timing-coded_blink-on",
                            "timing-rule_blink-off", "timing-rule_blink-on"]
    assert len({r["sha256"] for r in rows.values()}) == 4  # four faces
    sounds = [_sound(out / r["file"]) for r in rows.values()]
    assert all(np.array_equal(s, sounds[0]) for s in sounds)  # one speech
    assert not (out / "lists").exists()  # the design asks for none


WEB_DESIGN = """items = ["bobby.ruth",
         { audio = "bobby.wav", coding = "bobby.TextGrid", name = "rec" }]
[factors]
output = ["mp4", "web"]
[lists]
seed = 3
[render]
size = "96x72"
fps = 10
"""


def test_web_pages_beside_videos_reproducible_resumable_and_played(
        tmp_path: Path) -> None:
    design_file = make_design(tmp_path / "design", WEB_DESIGN)
    out = tmp_path / "out"
    first = ruth("stimuli", str(design_file), "-o", str(out), "--jobs", "2")
    assert first.returncode == 0, first.stderr
    assert "2 items x 2 conditions = 4 stimuli: 4 rendered, 0 kept" in first.stdout
    rows = check_stimuli(out, ["bobby", "rec"], ["output-mp4", "output-web"])
    assert {r["file"] for r in rows} == {"bobby/output-mp4.mp4", "bobby/output-web",
                                         "rec/output-mp4.mp4", "rec/output-web"}
    by_file = {r["file"]: r for r in rows}
    for item in ("bobby", "rec"):  # the page plays what the video shows, as long
        assert abs(float(by_file[f"{item}/output-web"]["duration_s"])
                   - float(by_file[f"{item}/output-mp4.mp4"]["duration_s"])) <= 0.1 + 1e-9

    page = out / "bobby" / "output-web"
    (page / "stimulus.json").write_text("{}")  # a damaged page is made again, the same
    leftover = out / "rec" / ".output-web.x1y2"  # a killed worker's half-built folder
    (leftover / "three").mkdir(parents=True)
    (out / "rec" / "output-mp4.mp4").unlink()
    again = ruth("stimuli", str(design_file), "-o", str(out))
    assert "2 rendered, 2 kept" in again.stdout, again.stderr
    assert check_stimuli(out, ["bobby", "rec"], ["output-mp4", "output-web"]) == rows
    assert not leftover.exists()
    _plays_in_chromium(page, float(by_file["bobby/output-web"]["duration_s"]), tmp_path)


def _plays_in_chromium(folder: Path, duration: float, tmp: Path) -> None:
    """Headless Chromium (tests/export/chromium_cdp.py) loads the stimulus's page from a
    local server and plays it with its sound to its end."""
    import functools
    import shutil
    import threading
    from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer

    from chromium_cdp import Page

    exe = shutil.which("chromium") or shutil.which("chromium-browser")
    if exe is None:
        pytest.skip("Chromium is not installed (make setup installs Debian's chromium)")

    class Quiet(SimpleHTTPRequestHandler):
        def log_message(self, format: str, *args: object) -> None:
            pass

    httpd = ThreadingHTTPServer(("127.0.0.1", 0), functools.partial(Quiet, directory=str(folder)))
    threading.Thread(target=httpd.serve_forever, daemon=True).start()
    try:
        page = Page(exe, f"http://127.0.0.1:{httpd.server_address[1]}/index.html?controls=0",
                    tmp / "profile", (320, 240))
        try:
            page.wait_for("document.body && document.body.dataset.drawn !== undefined "
                          "&& !!window.ruth")
            end = round(duration * 10) / 10 - 0.1
            reached = page.evaluate(f"window.ruth.playTo({end})")
            assert reached["played"] >= end and reached["drawn"] == pytest.approx(end, abs=1e-6)
            picture = page.screenshot(tmp / "web-stimulus.png")
        finally:
            page.close()
    finally:
        httpd.shutdown()
        httpd.server_close()
    with av.open(str(picture)) as container:
        image = next(container.decode(video=0)).to_ndarray(format="rgb24")
    assert image.std() > 20, "the page drew nothing"
