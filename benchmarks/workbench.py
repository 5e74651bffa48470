"""The workbench's three targets (issue 5), each against a baseline measured in the same run.

(a) Edit -> viewport updated: recording mode (the markup's prosody laid on the aligned
    utterance, ``with_prosody`` + ``derive_schedule`` + ``params_at`` + one 640x480 frame,
    no re-alignment), target <= 100 ms; Festival mode with kal for a sentence (Figure 6:
    ``synthesize`` + ``derive_schedule`` + ``params_at`` + one frame), target <= 300 ms.
    Baseline: one bare frame.
(a') The same edits through the real window (``build_workbench``, as the app builds it),
    under Xvfb: the brow underliner relabelled 1+2 <-> 4 with ``Document.edit(Relabel)``
    (what a user's relabel does), timed from the edit call until the viewport has painted a
    frame whose parameters show the new brow (frown > 0.5 for 4, brow_inner > 0.5 for
    1+2) at the brow peak, where the cursor stands: Festival kal on Figure 6, and the
    recording bobby.wav ("Bobby ripped the ledger", brow 1+2 underliner; aligned once,
    never again). Each edit waits for the last to settle (no gathering of edits).
(b) Viewport frames per second during playback at 640x480, in the real window under Xvfb
    (the window's own viewport), target >= 30 in every second and >= 0.7 x the bare
    renderer; the 99th percentile of the time between frames <= 1.5 video frame intervals
    (1/30 s); dropped frames (video frame intervals of media time no frame showed) counted.
    Baseline: the bare renderer (draw + read back), in the same run: the mean of 2 s just
    before and 2 s just after the window. Also the CPU time per frame painted of the
    window's process, the display process and the X server.
(c) Animation clock against the audio clock during playback: at each frame painted, the
    media time it shows less the sound heard by then, target within one frame (33 ms).
    On a PulseAudio null sink started here (plain process) when pulseaudio is installed,
    else on the system clock (then said so).

    .venv/bin/python benchmarks/workbench.py [--repeat N] [--seconds S] [--json FILE]
                                             [--playback-only]

(b) and (c) run in a child process under ``xvfb-run`` when there is no display. Exit 0
whether the targets are met or not; 1 only when something fails to run.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
# This file is called workbench.py: keep its folder off the path, so that ``import
# workbench`` finds the package.
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != Path(__file__).resolve().parent]
EXAMPLE = ROOT / "examples" / "figure6.ruth"
SIZE = (640, 480)
FRAME_S = 1 / 30
TARGETS = {"recording_ms": 100.0, "festival_ms": 300.0, "fps": 30.0, "agreement_ms": 1000 * FRAME_S,
           "fps_ratio": 0.7, "p99_intervals": 1.5}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=15)
    parser.add_argument("--seconds", type=float, default=4.0, help="of playback for (b), (c)")
    parser.add_argument("--json", metavar="FILE")
    parser.add_argument("--gui-repeat", type=int, default=10, help="edits in the window, per mode")
    parser.add_argument("--playback-only", action="store_true", help="only (b) and (c)")
    parser.add_argument("--window-probe", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.window_probe:
        print(json.dumps(_window_probe(args.seconds, args.gui_repeat)))
        return 0
    results: dict[str, Any] = {}
    if not args.playback_only:
        results["edits"] = _edit_latency(args.repeat)
    results["window"] = _window(args.seconds, 0 if args.playback_only else args.gui_repeat)
    _report(results)
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2) + "\n", "utf-8")
    return 0


def _median_ms(step: Callable[[], object], repeat: int) -> float:
    step()  # warm
    times = []
    for _ in range(repeat):
        started = time.perf_counter()
        step()
        times.append(time.perf_counter() - started)
    return 1000 * statistics.median(times)


def _edit_latency(repeat: int) -> dict[str, float]:
    from ruth_engine.align.prosody import with_prosody
    from ruth_engine.animate.track import params_at
    from ruth_engine.markup.reader import read_markup
    from ruth_engine.render.offscreen import Offscreen
    from ruth_engine.schedule.derive import derive_schedule
    from ruth_engine.speech.synthesize import synthesize

    markup = read_markup(EXAMPLE)
    offscreen = Offscreen(SIZE)
    utterance = synthesize(markup, "kal").utterance  # stands for the aligned recording
    t = 1.9

    def frame() -> object:
        return offscreen.image(None)

    def recording() -> object:
        schedule = derive_schedule(markup, with_prosody(markup, utterance), "speech.wav")
        return offscreen.image(params_at(schedule, t))

    def festival() -> object:
        speech = synthesize(markup, "kal")
        schedule = derive_schedule(markup, speech.utterance, "speech.wav", voice="kal")
        return offscreen.image(params_at(schedule, t))
    try:
        return {"frame_ms": _median_ms(frame, repeat), "recording_ms": _median_ms(recording, repeat),
                "festival_ms": _median_ms(festival, max(5, repeat // 2))}
    finally:
        offscreen.release()


def _bare_fps(seconds: float = 2.0) -> float:
    from ruth_engine.render.offscreen import Offscreen

    offscreen = Offscreen(SIZE)
    offscreen.image(None)
    n, started = 0, time.perf_counter()
    while time.perf_counter() - started < seconds:
        offscreen.image(None)
        n += 1
    offscreen.release()
    return n / (time.perf_counter() - started)


def _window(seconds: float, gui_repeat: int) -> dict[str, Any]:
    before = _bare_fps()
    with _pulse_server() as pulse_env:
        env = dict(os.environ, **pulse_env)
        command = [sys.executable, __file__, "--window-probe", "--seconds", str(seconds),
                   "--gui-repeat", str(gui_repeat)]
        if not env.get("DISPLAY"):
            if shutil.which("xvfb-run") is None:
                raise SystemExit("benchmark failed: no display and no xvfb-run (make setup)")
            command = ["xvfb-run", "-a", "-s", "-screen 0 1920x1080x24", *command]
        done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=300)
    if done.returncode != 0:
        raise SystemExit(f"benchmark failed: the window probe exited {done.returncode}\n{done.stderr}")
    result: dict[str, Any] = json.loads(done.stdout.strip().splitlines()[-1])
    after = _bare_fps()
    # before and after the window: on a shared machine the load moves in between
    result["bare_fps"] = (before + after) / 2
    result["bare_fps_before_after"] = [before, after]
    result["audio"] = "PulseAudio null sink" if pulse_env else "none: system clock"
    return result


@contextmanager
def _pulse_server() -> Iterator[dict[str, str]]:
    """A PulseAudio null sink as a plain process, or {} where pulseaudio is missing."""
    if shutil.which("pulseaudio") is None:
        yield {}
        return
    sys.path.insert(0, str(ROOT / "tests" / "workbench"))
    from null_sink import NullSinkError, null_sink

    try:
        with null_sink("ruth_bench") as env:
            yield env
    except NullSinkError as exc:
        raise SystemExit(f"benchmark failed: {exc}") from exc


def _window_probe(seconds: float, gui_repeat: int) -> dict[str, Any]:
    """In the child: the real window, 640x480 GL viewport, playing the example in a loop."""
    sys.path.insert(0, str(ROOT / "tests" / "workbench"))
    from workbench.qt.viewport import request_gl_format

    request_gl_format()
    from PySide6.QtCore import QTimer
    from PySide6.QtWidgets import QApplication

    from workbench.qt.build import build_workbench
    from workbench_fakes import FakeSynthesiser  # Figure 6's golden timing, no Festival

    from workbench.framestats import FrameStats

    app = QApplication([])
    # first: app.quit() below would end every later event loop
    gui = _gui_edits(gui_repeat) if gui_repeat else None
    wb = build_workbench(synthesiser=FakeSynthesiser())
    wb.window.resize(1900, 1050)
    wb.window.show()
    viewport = wb.window.viewport
    viewport.setFixedSize(*SIZE)
    samples: list[tuple[float, float]] = []  # (media time painted, sound heard by then)
    sound = wb.playback.sound
    state: dict[str, Any] = {}
    stats = FrameStats(1 / FRAME_S)
    walls: list[float] = []  # when each frame was painted

    def painted() -> None:
        if not (wb.playback.playing and state.get("moving")):
            return
        shown = getattr(viewport, "shown_time", wb.document.cursor)  # the frame's own time
        wall = time.perf_counter()
        stats.presented(shown, wall)
        walls.append(wall)
        if sound is not None:
            heard = state["start"] + (sound.played() - state["origin"])
            samples.append((shown, heard))

    def loaded(_: object) -> None:
        QTimer.singleShot(200, start)  # after the document has placed its cursor

    def start() -> None:
        wb.playback.loop = True
        state["start"] = 0.0
        state["origin"] = sound.played() if sound is not None else 0.0
        wb.document.set_cursor(0.0)
        wb.playback.play()
        QTimer.singleShot(0, wait_for_motion)

    def wait_for_motion() -> None:
        if wb.document.cursor <= 0.0:  # the sound has not started flowing yet
            QTimer.singleShot(5, wait_for_motion)
            return
        state["moving"] = True
        state["frames0"], state["t0"] = viewport.frames_painted, time.perf_counter()
        state["cpu0"] = _cpu_seconds(viewport)
        QTimer.singleShot(int(seconds * 1000), finish)

    def finish() -> None:
        frames = viewport.frames_painted - state["frames0"]
        state["fps"] = frames / (time.perf_counter() - state["t0"])
        state["cpu_ms_per_frame"] = {name: 1000 * (t - state["cpu0"][name]) / max(1, frames)
                                     for name, t in _cpu_seconds(viewport).items()
                                     if name in state["cpu0"]}
        state["label"] = wb.window.frames_label.text() if hasattr(wb.window, "frames_label") else ""
        wb.playback.stop()
        app.quit()

    viewport.painted.connect(painted)
    wb.qdoc.loaded.connect(loaded)
    wb.session.open(EXAMPLE)
    app.exec()
    size = (viewport.width(), viewport.height())
    wb.close()
    duration = 4.26  # Figure 6; a loop wraps media time, so compare modulo it
    lags = [((heard - shown + duration / 2) % duration) - duration / 2 for shown, heard in samples]
    p99 = stats.percentile_interval(99)
    return {"fps": state.get("fps", 0.0), "viewport": list(size), "viewport_kind": type(viewport).__name__,
            "worst_second_fps": _worst_second(walls),
            "p99_interval_ms": 1000 * p99 if p99 is not None else None,
            "dropped": stats.dropped, "shown": stats.shown, "status_bar": state.get("label", ""),
            "cpu_ms_per_frame": state.get("cpu_ms_per_frame", {}),
            "agreement_ms": {"median": 1000 * statistics.median(map(abs, lags)) if lags else None,
                             "p95": 1000 * sorted(map(abs, lags))[int(0.95 * len(lags))] if lags else None,
                             "max": 1000 * max(map(abs, lags)) if lags else None,
                             "frames": len(lags)},
            "gui_edits": gui}


def _cpu_seconds(viewport: Any) -> dict[str, float]:
    """CPU seconds so far of the window's process, its display process (where it has one)
    and the X server of this display (where it can be found): where a frame's time goes."""
    out = {"window": time.process_time()}
    display = getattr(getattr(viewport, "_display", None), "_proc", None)
    for name, pid in (("display process", getattr(display, "pid", None)),
                      ("X server", _x_server_pid())):
        if pid is not None:
            try:
                fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            out[name] = (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
    return out


def _x_server_pid() -> int | None:
    """speed.py's Xvfb (it says which), else one started for this display (xvfb-run)."""
    if os.environ.get("RUTH_BENCH_XVFB_PID", "").isdigit():
        return int(os.environ["RUTH_BENCH_XVFB_PID"])
    display = os.environ.get("DISPLAY", "").split(".")[0]
    for entry in Path("/proc").iterdir() if display and Path("/proc").is_dir() else []:
        try:
            command = (entry / "cmdline").read_bytes().split(b"\0")
        except OSError:
            continue
        if entry.name.isdigit() and command[0].endswith((b"Xvfb", b"Xorg")) \
                and display.encode() in command:
            return int(entry.name)
    return None


def _worst_second(walls: list[float]) -> float | None:
    """The fewest frames painted in any one second of the measured playback."""
    if not walls or walls[-1] - walls[0] < 1.0:
        return None
    counts, j = [], 0
    for i, start in enumerate(walls):
        if start > walls[-1] - 1.0:
            break
        while j < len(walls) and walls[j] < start + 1.0:
            j += 1
        counts.append(j - i)
    return float(min(counts))


RECORDING = ROOT / "tests" / "fixtures" / "recordings" / "bobby.wav"


def _bobby_markup() -> Any:
    """"Bobby ripped the ledger" with accents, a final tone and a brow 1+2 underliner."""
    from ruth_engine.markup.model import Attribute as A, Markup, Word

    return Markup((Word("bobby", (A("accent", "H*"), A("brow", "1+2"))), Word("ripped", (A("accent", "H*"),)),
                   Word("the"), Word("ledger", (A("accent", "H*"), A("tone", "L-L%"), A("brow", None)))),
                  "<benchmark>")


def _gui_edits(repeat: int) -> dict[str, Any]:
    """In the child, a QApplication running: edit -> painted frame in the real window."""
    from PySide6.QtCore import QEventLoop, QTimer

    from workbench import files
    from workbench.edits import Relabel
    from workbench.qt.build import build_workbench

    wb = build_workbench("kal")
    wb.window.resize(1900, 1050)
    wb.window.show()
    viewport = wb.window.viewport
    viewport.setFixedSize(*SIZE)
    doc = wb.document

    def until(signal: Any, done: Callable[[], bool], start: Callable[[], object] = lambda: None,
              timeout_s: float = 60.0) -> float | None:
        """Call ``start``; seconds until ``done()`` holds when ``signal`` fires (None: timed out)."""
        loop, got = QEventLoop(), {}

        def check(*_: object) -> None:
            if "t" not in got and done():
                got["t"] = time.perf_counter()
                loop.quit()
        timer = QTimer()
        timer.setSingleShot(True)
        timer.timeout.connect(loop.quit)
        signal.connect(check)
        started = time.perf_counter()
        start()
        if "t" not in got:
            timer.start(int(timeout_s * 1000))
            loop.exec()
        timer.stop()
        signal.disconnect(check)
        return got["t"] - started if "t" in got else None

    def settle(ms: int = 300) -> None:
        loop = QEventLoop()
        QTimer.singleShot(ms, loop.quit)
        loop.exec()
        if doc.busy:
            until(wb.qdoc.busy, lambda: not doc.busy)

    def shows(label: str) -> Callable[[], bool]:
        return (lambda: viewport.params.frown > 0.5) if label == "4" else \
            (lambda: viewport.params.brow_inner > 0.5 and viewport.params.frown < 0.1)

    def brow_peak() -> float:
        assert doc.loaded is not None
        action = next(a for a in doc.loaded.schedule.actions if a.channel == "brow")
        return (action.peak_start + action.peak_end) / 2

    def measure(mode: str) -> dict[str, Any]:
        doc.set_cursor(brow_peak())
        settle()
        assert viewport.params.brow_inner > 0.5, f"{mode}: no brow raise at the peak"
        times, loaded_at, returned = [], [], []
        for k in range(repeat + 1):  # the first is a warm-up
            label = "4" if k % 2 == 0 else "1+2"
            assert doc.tiers is not None
            brow = doc.tiers.interval_tier("brow")
            assert brow is not None
            index = next(i for i, item in enumerate(brow.items) if item.label in ("1+2", "4"))
            marks: dict[str, float] = {}

            def edit() -> None:
                doc.edit(Relabel("brow", index, label))
                marks["returned"] = time.perf_counter()
            loaded = lambda _: marks.setdefault("loaded", time.perf_counter())  # noqa: E731
            wb.qdoc.loaded.connect(loaded)
            started = time.perf_counter()
            took = until(viewport.painted, shows(label), edit, timeout_s=30.0)
            wb.qdoc.loaded.disconnect(loaded)
            if took is None:
                raise SystemExit(f"{mode}: relabel to {label} never reached the viewport")
            if k:
                times.append(1000 * took)
                returned.append(1000 * (marks["returned"] - started))
                loaded_at.append(1000 * (marks.get("loaded", started) - started))
            settle()
        return {"median": statistics.median(times), "max": max(times), "n": len(times),
                "edit_call_median": statistics.median(returned),
                "loaded_median": statistics.median(loaded_at)}

    try:
        opened = until(wb.qdoc.loaded, lambda: doc.loaded is not None, lambda: wb.session.open(EXAMPLE))
        if opened is None:
            raise SystemExit("Festival kal: Figure 6 never loaded")
        festival = measure("Festival kal")
        aligned = until(wb.qdoc.busy, lambda: not doc.busy and doc.loaded is not None
                        and doc.loaded.schedule.audio == RECORDING.name,
                        lambda: files.open_recording(wb.session, RECORDING, _bobby_markup()))
        if aligned is None or doc.problems:
            raise SystemExit(f"bobby.wav did not load: {doc.problems}")
        recording = measure("recording")
    finally:
        wb.close()
    return {"festival": festival, "recording": recording, "align_s": aligned}


def _playback_row(w: dict[str, Any]) -> str:
    """(b): frames/s, the ratio to the bare renderer, the worst second, p99 and drops."""
    ratio = w["fps"] / w["bare_fps"]
    p99 = w.get("p99_interval_ms")
    p99_frames = p99 / (1000 * FRAME_S) if p99 is not None else None
    worst = w.get("worst_second_fps")
    ok = (w["fps"] >= TARGETS["fps"] and ratio >= TARGETS["fps_ratio"]
          and (worst is None or worst >= TARGETS["fps"])
          and p99_frames is not None and p99_frames <= TARGETS["p99_intervals"])
    worst_text = f"{worst:.0f}" if worst is not None else "n/a"
    p99_text = f"{p99:.1f} ms = {p99_frames:.2f} frame intervals" if p99_frames is not None else "n/a"
    return (f"  (b) viewport during playback, {w['viewport'][0]}x{w['viewport'][1]} {w['viewport_kind']}: "
            f"{w['fps']:.1f} frames/s, {ratio:.2f} x the bare renderer ({w['bare_fps']:.0f} frames/s), "
            f"worst second {worst_text} frames; p99 frame time {p99_text}; "
            f"{w.get('dropped', 'n/a')} dropped of {w.get('shown', 0) + w.get('dropped', 0)} video frames "
            f"(targets >= {TARGETS['fps']:.0f} frames/s in every second, >= {TARGETS['fps_ratio']} x, "
            f"p99 <= {TARGETS['p99_intervals']} intervals) {'PASS' if ok else 'FAIL'}"
            + (f"\n      status bar: {w['status_bar']}" if w.get("status_bar") else "")
            + (f"\n      bare renderer before / after the window: "
               + " / ".join(f"{v:.0f}" for v in w["bare_fps_before_after"]) + " frames/s"
               if w.get("bare_fps_before_after") else "")
            + ("\n      CPU per frame painted: " + ", ".join(
                f"{name} {ms:.1f} ms" for name, ms in w["cpu_ms_per_frame"].items())
               if w.get("cpu_ms_per_frame") else ""))


def _report(r: dict[str, Any]) -> None:
    w = r["window"]

    def verdict(ok: bool) -> str:
        return "PASS" if ok else "FAIL"
    print("RUTH workbench benchmark (issue 5, playback issue 14)")
    print(f"  baseline: bare renderer {w['bare_fps']:.0f} frames/s (640x480 draw + read back, this run)")
    print(_playback_row(w))
    _report_agreement(w)
    if "edits" not in r:
        return
    e = r["edits"]
    print(f"  baseline: one bare 640x480 frame {e['frame_ms']:.1f} ms")
    print(f"  (a) edit -> viewport, recording mode: {e['recording_ms']:.1f} ms "
          f"(target <= {TARGETS['recording_ms']:.0f}; {e['recording_ms'] / e['frame_ms']:.1f} x a frame) "
          f"{verdict(e['recording_ms'] <= TARGETS['recording_ms'])}")
    print(f"  (a) edit -> viewport, Festival kal, Figure 6: {e['festival_ms']:.1f} ms "
          f"(target <= {TARGETS['festival_ms']:.0f}) {verdict(e['festival_ms'] <= TARGETS['festival_ms'])}")
    for mode, name, target in (("festival", "Festival kal, Figure 6", "festival_ms"),
                               ("recording", "recording bobby.wav", "recording_ms")):
        g = w["gui_edits"][mode]
        print(f"  (a') edit -> painted frame in the window, {name}: median {g['median']:.1f} ms, "
              f"max {g['max']:.1f} ms over {g['n']} relabels (target <= {TARGETS[target]:.0f}; "
              f"edit call {g['edit_call_median']:.1f} ms, loaded at {g['loaded_median']:.1f} ms) "
              f"{verdict(g['max'] <= TARGETS[target])}")


def _report_agreement(w: dict[str, Any]) -> None:
    a = w["agreement_ms"]
    if a["median"] is None:
        print(f"  (c) animation against audio clock: not measured (audio: {w['audio']})")
    else:
        print(f"  (c) animation against audio clock ({w['audio']}, {a['frames']} frames): median "
              f"{a['median']:.1f} ms, 95% {a['p95']:.1f} ms, max {a['max']:.1f} ms "
              f"(target within {TARGETS['agreement_ms']:.1f}) {'PASS' if a['p95'] <= TARGETS['agreement_ms'] else 'FAIL'}")


if __name__ == "__main__":
    sys.exit(main())
