"""Record the screen while the workbench plays Figure 6, and measure the face's timing as
the screen showed it (issue 14: "no stutter visible in a screen recording").

    .venv/bin/python tools/playback_recording.py [--seconds 4] [--rate 60] [--out DIR]
                                                 [--code CHECKOUT]

Under its own Xvfb when there is no display. The real window (1900x1050, the viewport
640x480, as benchmarks/workbench.py has them; what of the viewport is on screen is grabbed) plays examples/figure6.ruth in a loop; a second process grabs the viewport's
part of the X screen with FFmpeg's x11grab (PyAV) at ``--rate`` grabs a second, each
with the time it was grabbed. Afterwards every grab is matched to the face it shows:
the schedule the window played is rendered off screen at 240 faces a second (the rate
the viewport samples the face at) and each grab gets the media time of the nearest
rendering (on 80x60 grey thumbnails). From the grabs' wall times and media times:

- the wall time between grabs that showed a new frame (at a grab rate below the
  playback's frame rate, every grab shows a new one: the grab interval) and how many of
  those gaps are over 1.5 video frames (50 ms: a stutter the eye sees);
- *held*: a grab showing the same pixels as the one before while the face should have
  moved by then (the renderings of the two times differ);
- grab-to-grab steps of the face's media time less the wall time that passed (about 0
  when smooth), and *jumps*: steps more than 1.5 video frames beyond the wall time;
- the spread (1st to 99th percentile) of media time less wall time (small when the
  pacing is even);
- how far the face on screen is behind the newest frame the window had painted by the
  grab's time (the window's paints are timed on the same monotonic clock): what the X
  server and the grabbing add, apart from the window's own pacing; and the intervals
  between the window's paints.

It writes DIR/strip.png (12 consecutive grabs from the middle, side by side, each
labelled with its wall and media time), DIR/grabs.csv (every grab: wall time, media time,
pixels changed) and prints the numbers. The grabbing costs CPU of its own (a shared
2-core machine plays slower while it records). Festival speaks Figure 6 (kal); the clock
is the sound's where PulseAudio runs, else the system's.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "figure6.ruth"
SIZE = (640, 480)
REFERENCE_HZ = 240.0
THUMB = 8  # thumbnails are 1/THUMB of the frame each way
STRIP = 12
VIDEO_FRAME_S = 1 / 30
MOVED = 0.05  # mean grey difference (0..255) of thumbnails: the face moved (the median
# move over 1/60 s of Figure 6 is 0.1; 12 % of such steps are under 0.01)

Grey = npt.NDArray[np.float32]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--seconds", type=float, default=4.0, help="of playback recorded")
    ap.add_argument("--rate", type=float, default=60.0, help="grabs a second")
    ap.add_argument("--out", type=Path, default=Path("/tmp/ruth-playback-recording"))
    ap.add_argument("--code", type=Path, default=ROOT,
                    help="the checkout whose workbench plays (default: this one)")
    ap.add_argument("--grab", nargs=7, metavar=("X", "Y", "W", "H", "SECONDS", "RATE", "FILE"),
                    help=argparse.SUPPRESS)  # the grabbing child
    args = ap.parse_args()
    if args.grab:
        x, y, w, h, seconds, rate, file = args.grab
        return _grab(int(x), int(y), int(w), int(h), float(seconds), float(rate), Path(file))
    if not os.environ.get("DISPLAY"):
        if shutil.which("xvfb-run") is None:
            raise SystemExit("no display and no xvfb-run (make setup)")
        return subprocess.call(["xvfb-run", "-a", "-s", "-screen 0 1920x1080x24",
                                sys.executable, *sys.argv])
    code, args.out = args.code.resolve(), args.out.resolve()
    sys.path.insert(0, str(code))
    os.chdir(code)  # (its display process is started from the current folder by older code)
    args.out.mkdir(parents=True, exist_ok=True)
    recorded = _record(args.seconds, args.rate, args.out)
    report = _analyse(recorded, args.out)
    print(json.dumps(report, indent=2))
    return 0


# -- the window and the grabbing child ----------------------------------------------------

def _record(seconds: float, rate: float, out: Path) -> dict[str, Any]:
    """Play Figure 6 in the window and grab its viewport meanwhile."""
    os.environ["QT_QPA_PLATFORM"] = "xcb"
    from workbench.qt.viewport import request_gl_format

    request_gl_format()
    from PySide6.QtCore import QPoint, QTimer
    from PySide6.QtWidgets import QApplication

    from workbench.qt.build import build_workbench

    app = QApplication([])
    wb = build_workbench()
    wb.window.resize(1900, 1050)  # as benchmarks/workbench.py has it
    wb.window.show()
    viewport = wb.window.viewport
    viewport.setFixedSize(*SIZE)
    grabs = out / "grabs.npz"
    state: dict[str, Any] = {}
    paints: list[tuple[float, float]] = []  # (perf_counter, media time) of each frame painted

    def painted() -> None:
        if wb.playback.playing and "child" in state:
            paints.append((time.perf_counter(), getattr(viewport, "shown_time", wb.document.cursor)))

    def start() -> None:
        wb.playback.loop = True
        wb.document.set_cursor(0.0)
        wb.playback.play()
        QTimer.singleShot(500, grab)  # past the start

    def grab() -> None:
        seen = viewport.visibleRegion().boundingRect()  # (a layout may clip the viewport)
        corner = viewport.mapToGlobal(seen.topLeft())
        state["seen"] = (seen.x(), seen.y(), seen.width(), seen.height())
        state["child"] = subprocess.Popen(
            [sys.executable, __file__, "--grab", str(corner.x()), str(corner.y()),
             str(seen.width()), str(seen.height()), str(seconds), str(rate), str(grabs)])
        QTimer.singleShot(100, wait)

    def wait() -> None:
        if state["child"].poll() is None:
            QTimer.singleShot(100, wait)
            return
        stats = getattr(viewport, "stats", None)
        state["window"] = {"shown": getattr(stats, "shown", None),
                           "dropped": getattr(stats, "dropped", None),
                           "viewport": type(viewport).__name__}
        wb.playback.stop()
        app.quit()

    viewport.painted.connect(painted)
    wb.qdoc.loaded.connect(lambda _: QTimer.singleShot(300, start))
    wb.session.open(EXAMPLE)
    app.exec()
    schedule = wb.document.driven_schedule()
    duration = wb.document.duration
    wb.close()
    if schedule is None or state.get("child") is None or state["child"].returncode != 0:
        raise SystemExit("nothing was recorded (the example did not load, or the grab failed)")
    with np.load(grabs) as data:
        wall, frames = data["wall"], data["frames"]
    grabs.unlink()  # (some hundred MB)
    return {"schedule": schedule, "duration": duration, "wall": wall, "frames": frames,
            "seen": state["seen"], "window": state["window"],
            "paints": np.array(paints).reshape(-1, 2)}


def _grab(x: int, y: int, w: int, h: int, seconds: float, rate: float, file: Path) -> int:
    """In the child: grab the rectangle of the screen; nothing else meanwhile (the grabs
    are looked at afterwards, in the parent)."""
    import av

    container = av.open(f"{os.environ['DISPLAY']}+{x},{y}", format="x11grab",
                        options={"video_size": f"{w}x{h}", "framerate": f"{rate:g}",
                                 "draw_mouse": "0"})
    walls: list[float] = []
    frames: list[npt.NDArray[np.uint8]] = []  # each (h, w, 3)
    try:
        for frame in container.decode(video=0):
            walls.append(time.perf_counter())
            frames.append(np.asarray(frame.to_ndarray(format="rgb24"), np.uint8))
            if walls[-1] - walls[0] >= seconds:
                break
    finally:
        container.close()
    np.savez(file, wall=np.array(walls), frames=np.stack(frames))  # perf_counter: one clock
    # for every process of this machine (CLOCK_MONOTONIC)
    return 0


# -- what the grabs show ----------------------------------------------------------------------

def _thumb(rgb: npt.NDArray[np.uint8]) -> Grey:
    h, w, _ = rgb.shape
    grey = rgb.astype(np.float32).mean(axis=2)
    thumb: Grey = grey[:h // THUMB * THUMB, :w // THUMB * THUMB].reshape(
        h // THUMB, THUMB, w // THUMB, THUMB).mean(axis=(1, 3))
    return thumb


def _references(schedule: Any, duration: float,
                seen: tuple[int, int, int, int]) -> tuple[npt.NDArray[np.float64], Grey]:
    """The face at every 1/240 s of the schedule, rendered off screen, as thumbnails of
    the part of the viewport that was on screen."""
    from ruth_engine.animate.track import evaluate
    from ruth_engine.face.params import FaceParams
    from ruth_engine.render.offscreen import Offscreen

    x, y, w, h = seen
    times = np.arange(0.0, duration, 1 / REFERENCE_HZ)
    rows = evaluate(schedule, times)
    offscreen = Offscreen(SIZE)
    try:
        thumbs = np.stack([_thumb(offscreen.image(FaceParams(*row.tolist()))[y:y + h, x:x + w])
                           for row in rows])
    finally:
        offscreen.release()
    return times, thumbs


def _analyse(recorded: dict[str, Any], out: Path) -> dict[str, Any]:
    times, refs = _references(recorded["schedule"], recorded["duration"], recorded["seen"])
    frames, wall = recorded["frames"], recorded["wall"] - recorded["wall"][0]
    thumbs = np.stack([_thumb(f) for f in frames])
    flat_refs = refs.reshape(len(refs), -1)
    media = np.empty(len(frames))
    mismatch = np.empty(len(frames))
    for i, t in enumerate(thumbs.reshape(len(thumbs), -1)):
        d = np.abs(flat_refs - t).mean(axis=1)
        media[i], mismatch[i] = times[int(d.argmin())], float(d.min())
    changed = np.array([-1] + [int(np.count_nonzero(np.any(a != b, axis=2)))
                               for a, b in zip(frames[:-1], frames[1:])])
    report = _timing(wall, media, changed, refs, recorded["duration"])
    report |= _behind_the_window(recorded["wall"], media, recorded["paints"], recorded["duration"])
    report["grabs"] = len(frames)
    report["grabbed"] = "x {} y {} w {} h {} of the viewport".format(*recorded["seen"])
    report["match_mean_grey_difference"] = {"median": float(np.median(mismatch)),
                                            "max": float(mismatch.max())}
    report["window"] = recorded["window"]
    _write_csv(out / "grabs.csv", wall, media, changed)
    first = max(0, len(frames) // 2 - STRIP // 2)
    chosen = range(first, min(len(frames), first + STRIP))
    _write_strip(out / "strip.png", frames[first:first + STRIP], chosen, wall, media)
    report["files"] = [str(out / "strip.png"), str(out / "grabs.csv")]
    return report


def _timing(wall: npt.NDArray[np.float64], media: npt.NDArray[np.float64],
            changed: npt.NDArray[np.int64], refs: Grey, duration: float) -> dict[str, Any]:
    dw = np.diff(wall)
    dm = np.mod(np.diff(media) + duration / 2, duration) - duration / 2  # across a loop's wrap
    held = 0
    for i, n in enumerate(changed[1:]):
        if n == 0:  # the same pixels as the grab before: should the face have moved?
            a = int(round(media[i] * REFERENCE_HZ)) % len(refs)
            b = int(round((media[i] + dw[i]) * REFERENCE_HZ)) % len(refs)
            held += bool(np.abs(refs[a] - refs[b]).mean() > MOVED)
    new = wall[np.flatnonzero(changed != 0)]  # the grabs that showed a new frame
    gaps = np.diff(new)
    lag = np.unwrap(media - wall, period=duration)
    return {"grab_interval_ms": _ms(dw),
            "between_new_frames_on_screen_ms": _ms(gaps) | {
                "over_50": int(np.count_nonzero(gaps > 1.5 * VIDEO_FRAME_S))},
            "held": held,
            "face_step_less_wall_step_ms": _ms(dm - dw),
            "jumps": int(np.count_nonzero(dm - dw > 1.5 * VIDEO_FRAME_S)),
            "face_less_wall_spread_ms": 1000 * float(np.percentile(lag, 99) - np.percentile(lag, 1))}


def _behind_the_window(grabbed: npt.NDArray[np.float64], media: npt.NDArray[np.float64],
                       paints: npt.NDArray[np.float64], duration: float) -> dict[str, Any]:
    """How far the face on screen was behind the newest frame the window had painted by
    then (both processes time with the same monotonic clock): what the X server and the
    grabbing add, apart from the window's own pacing."""
    if not len(paints):
        return {}
    last = np.searchsorted(paints[:, 0], grabbed, side="right") - 1
    ok = last >= 0
    behind = np.mod(paints[last[ok], 1] - media[ok] + duration / 2, duration) - duration / 2
    return {"screen_behind_window_ms": _ms(behind) | {
                "over_33": int(np.count_nonzero(behind > VIDEO_FRAME_S))},
            "window_paint_interval_ms": _ms(np.diff(paints[:, 0]))}


def _ms(values: npt.NDArray[np.float64]) -> dict[str, float]:
    if not len(values):
        return {}
    return {"median": round(1000 * float(np.median(values)), 1),
            "p1": round(1000 * float(np.percentile(values, 1)), 1),
            "p99": round(1000 * float(np.percentile(values, 99)), 1),
            "max": round(1000 * float(values.max()), 1)}


def _write_csv(path: Path, wall: npt.NDArray[np.float64], media: npt.NDArray[np.float64],
               changed: npt.NDArray[np.int64]) -> None:
    with path.open("w", newline="", encoding="utf-8") as f:
        out = csv.writer(f)
        out.writerow(["wall_s", "media_s", "pixels_changed"])
        for w, m, c in zip(wall, media, changed):
            out.writerow([f"{w:.4f}", f"{m:.4f}", "" if c < 0 else c])


def _write_strip(path: Path, frames: npt.NDArray[np.uint8], indices: range,
                 wall: npt.NDArray[np.float64], media: npt.NDArray[np.float64]) -> None:
    """The kept consecutive grabs, half size, in two rows, labelled."""
    from PySide6.QtCore import Qt
    from PySide6.QtGui import QColor, QImage, QPainter

    fh, fw = frames.shape[1:3]
    w, h = fw // 2, fh // 2
    cols = (len(frames) + 1) // 2
    sheet = QImage(cols * w, 2 * (h + 18), QImage.Format.Format_RGB32)
    sheet.fill(QColor("white"))
    painter = QPainter(sheet)
    for k, i in enumerate(indices):
        rgb = np.ascontiguousarray(frames[k])
        image = QImage(rgb.data, fw, fh, 3 * fw, QImage.Format.Format_RGB888)
        x, y = (k % cols) * w, (k // cols) * (h + 18)
        painter.drawImage(x, y + 18, image.scaled(w, h, Qt.AspectRatioMode.IgnoreAspectRatio,
                                                  Qt.TransformationMode.SmoothTransformation))
        painter.drawText(x + 4, y + 13, f"#{i}  wall {1000 * wall[i]:.0f} ms  face {1000 * media[i]:.0f} ms")
    painter.end()
    sheet.save(str(path))


if __name__ == "__main__":
    sys.exit(main())
