"""Issue 14's table in one run: every row against its target, each with its baseline
measured in the same run (benchmarks/README.md, "Speed where it is felt").

Rows, whole commands where the table says so:

- viewport during playback, 640x480, the real window under Xvfb, against the bare renderer
  (benchmarks/workbench.py (b); its frame-time percentiles and dropped frames where it
  reports them);
- edit -> painted frame, recording mode (brow relabel), against one bare 640x480 frame;
- edit -> painted frame, Festival kal (Figure 6), against Festival's own round trip (a warm
  ``synthesize()`` of Figure 6 on a running child, measured here) + 2 bare frames;
- ``ruth render`` of the 40-word paragraph, against frames / the bare renderer's rate and the
  audio's duration (benchmarks/render.py);
- ``ruth synth`` of the 40-word paragraph, kal, against ``text2wave`` (median of interleaved
  runs, benchmarks/run.py);
- ``ruth-workbench --screenshot`` of Figure 6: time to the saved screenshot (a painted window)
  and the whole command, against a bare PySide6 window shown, grabbed and saved by the same
  Python (interleaved runs, on an Xvfb started here when there is no display).

    .venv/bin/python benchmarks/speed.py [--quick] [--json FILE] [--compare DIR]

``--quick``: fewer repetitions (a minute or two less, noisier). ``--compare DIR``: each row is
also measured with the code of another checkout (e.g. the main branch), beside this one's, in
the same run. The load average is printed before and after: on a shared machine the numbers
are "under load". Exit 0 whether the targets are met or not; 1 when something fails to run.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent
FIGURE6 = ROOT / "examples" / "figure6.ruth"
TARGETS = {"playback_of_bare": 0.7, "playback_fps": 30.0, "playback_p99_intervals": 1.5,
           "recording_frames": 3.0, "festival_plus_frames": 2.0, "render_of_bare": 1.2,
           "render_of_audio": 0.25, "synth_ratio": 1.3, "screenshot_s": 1.5}
BARE_WINDOW = """
import sys
from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QApplication, QLabel
app = QApplication(sys.argv[:1])
w = QLabel("RUTH")
w.resize(1440, 900)
w.show()
def save():
    w.grab().save(sys.argv[1])
    print("screenshot:", sys.argv[1], flush=True)
    app.quit()
QTimer.singleShot(0, save)  # once shown (ruth-workbench saves once its face is painted)
app.exec()
"""


class BenchError(Exception):
    pass


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    parser.add_argument("--json", metavar="FILE", help="also write the numbers to FILE")
    parser.add_argument("--compare", metavar="DIR", type=Path,
                        help="also measure the code of this checkout, in the same run")
    parser.add_argument("--table", metavar="FILE", type=Path,
                        help="print the table of an earlier run's --json FILE and exit")
    parser.add_argument("--only", metavar="ROWS", help="comma-separated: playback (also the "
                        "window's edits), festival, render, synth, screenshot")
    args = parser.parse_args()
    if args.table is not None:
        earlier = json.loads(args.table.read_text("utf-8"))
        for name, root in earlier["roots"].items():
            print(f"\n== {name}: {root} ==")
            _report(earlier["rows"][name])
        print(f"\nload average before {earlier['load_before']}, after {earlier.get('load_after')}")
        return 0
    roots = {"this": ROOT}
    if args.compare is not None:
        roots["compare"] = args.compare.resolve()
    rows = set((args.only or "playback,festival,render,synth,screenshot").split(","))
    results: dict[str, Any] = {"load_before": os.getloadavg(), "quick": args.quick,
                               "roots": {k: str(v) for k, v in roots.items()}, "rows": {}}
    print(f"issue 14 benchmark; load average {_load()} (a shared 2-core machine: under load "
          "unless this is about 0)", flush=True)
    try:
        with _display() as env:
            for name, root in roots.items():
                results["rows"][name] = _measure(root, env, rows, args.quick)
    except BenchError as exc:
        print(f"benchmark failed: {exc}", file=sys.stderr)
        return 1
    results["load_after"] = os.getloadavg()
    for name, root in roots.items():
        print(f"\n== {name}: {root} ==")
        _report(results["rows"][name])
    print(f"\nload average now {_load()}")
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2) + "\n", "utf-8")
    return 0


def _load() -> str:
    return ", ".join(f"{v:.1f}" for v in os.getloadavg())


def _measure(root: Path, env: dict[str, str], rows: set[str], quick: bool) -> dict[str, Any]:
    env = dict(env, PYTHONPATH=str(root))
    out: dict[str, Any] = {}
    steps: list[tuple[str, Callable[[], Any]]] = [
        ("festival", lambda: _festival_round_trip(root, env, 5 if quick else 15)),
        ("workbench", lambda: _json_of(root, env, "workbench.py", *(
            ["--repeat", "5", "--gui-repeat", "4", "--seconds", "2"] if quick else []))),
        ("render", lambda: _json_of(root, env, "render.py", "--repeat", "1" if quick else "3")),
        ("synth", lambda: _json_of(root, env, "run.py", "--no-warm", "--repeat",
                                   "3" if quick else "7")),
        ("screenshot", lambda: _screenshots(root, env, 2 if quick else 5)),
    ]
    wanted = {"festival": "festival" in rows or "playback" in rows,
              "workbench": "playback" in rows, "render": "render" in rows,
              "synth": "synth" in rows, "screenshot": "screenshot" in rows}
    for name, step in steps:
        if wanted[name]:
            print(f"  [{root.name}] {name} ... (load {_load()})", flush=True)
            out[name] = step()
    return out


def _json_of(root: Path, env: dict[str, str], script: str, *args: str) -> Any:
    """Run one of the benchmarks of ``root`` with ``--json`` and return its numbers."""
    with tempfile.TemporaryDirectory(prefix="ruth-speed-") as tmp:
        numbers = Path(tmp) / "numbers.json"
        command = [sys.executable, str(root / "benchmarks" / script), *args, "--json", str(numbers)]
        # in its own folder: what it starts with ``python -m`` is its own code, not this one's
        done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=1800,
                              cwd=root)
        if done.returncode != 0 or not numbers.exists():
            raise BenchError(f"{script} exited {done.returncode}\n{done.stdout[-2000:]}"
                             f"\n{done.stderr[-2000:]}")
        for line in done.stdout.splitlines():  # its own report, as it prints it
            print(f"    | {line}")
        return json.loads(numbers.read_text("utf-8"))


FESTIVAL_PROBE = """
import json, statistics, sys, time
from ruth_engine.markup.reader import read_markup
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.speech.synthesize import synthesize
markup = read_markup(sys.argv[1])
times = []
with FestivalProcess() as festival:
    synthesize(markup, "kal", festival)
    for _ in range(int(sys.argv[2])):
        t = time.perf_counter()
        synthesize(markup, "kal", festival)
        times.append(time.perf_counter() - t)
print(json.dumps({"median_ms": 1000 * statistics.median(times), "min_ms": 1000 * min(times)}))
"""


def _festival_round_trip(root: Path, env: dict[str, str], repeat: int) -> Any:
    """A warm ``synthesize()`` of Figure 6 with kal: Festival's answer, read back."""
    done = subprocess.run([sys.executable, "-c", FESTIVAL_PROBE, str(FIGURE6), str(repeat)],
                          env=env, capture_output=True, text=True, timeout=300, cwd=root)
    if done.returncode != 0:
        raise BenchError(f"Festival round trip: {done.stderr[-2000:]}")
    return json.loads(done.stdout.strip().splitlines()[-1])


# -- the screenshot: whole commands --------------------------------------------------------

def _screenshots(root: Path, env: dict[str, str], repeat: int) -> dict[str, Any]:
    workbench = shutil.which("ruth-workbench", path=str(BIN)) or "ruth-workbench"
    with tempfile.TemporaryDirectory(prefix="ruth-speed-shot-") as tmp:
        png = str(Path(tmp) / "shot.png")
        commands = {
            "bare": [sys.executable, "-c", BARE_WINDOW, png],
            "workbench": [workbench, "--screenshot", png, "--at", "1.9", str(FIGURE6)],
        }
        times: dict[str, dict[str, list[float]]] = {n: {"shot": [], "whole": []} for n in commands}
        for name, command in commands.items():  # untimed: file cache, bytecode
            _screenshot_once(command, env)
        for i in range(repeat):  # interleaved, alternating which goes first
            for name in (list(commands) if i % 2 == 0 else list(reversed(commands))):
                shot, whole = _screenshot_once(commands[name], env)
                times[name]["shot"].append(shot)
                times[name]["whole"].append(whole)
    return {name: {k: statistics.median(v) for k, v in t.items()} | {"runs": t}
            for name, t in times.items()}


def _screenshot_once(command: list[str], env: dict[str, str]) -> tuple[float, float]:
    """(seconds until the command says it saved the screenshot, seconds until it ended)."""
    started = time.perf_counter()
    proc = subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)
    assert proc.stdout is not None
    shot = None
    for line in proc.stdout:
        if line.startswith("screenshot:") and shot is None:
            shot = time.perf_counter() - started
    _, err = proc.communicate(timeout=300)
    whole = time.perf_counter() - started
    if proc.returncode != 0 or shot is None:
        raise BenchError(f"{' '.join(command[:2])} exited {proc.returncode}: {err[-2000:]}")
    return shot, whole


@contextmanager
def _display() -> Iterator[dict[str, str]]:
    """The environment with a display: this one's, or an Xvfb started for the run."""
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)  # as a user runs it: bytecode cached
    if env.get("DISPLAY") or env.get("WAYLAND_DISPLAY"):
        yield env
        return
    if shutil.which("Xvfb") is None:
        raise BenchError("no display and no Xvfb (make setup)")
    read, write = os.pipe()
    xvfb = subprocess.Popen(["Xvfb", "-displayfd", str(write), "-screen", "0", "1920x1080x24",
                             "-nolisten", "tcp"], pass_fds=(write,),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write)
    try:
        with os.fdopen(read) as f:
            number = f.readline().strip()
        if not number:
            raise BenchError("Xvfb did not start")
        env["DISPLAY"] = f":{number}"
        env["RUTH_BENCH_XVFB_PID"] = str(xvfb.pid)  # its CPU time: workbench.py (b)
        yield env
    finally:
        xvfb.terminate()
        xvfb.wait(timeout=10)


# -- the table ---------------------------------------------------------------------------

def _verdict(ok: bool) -> str:
    return "PASS" if ok else "FAIL"


def _num(value: float | int | None, spec: str) -> str:
    return "n/a" if value is None else format(value, spec)


def _report(r: dict[str, Any]) -> None:
    t = TARGETS
    w = r.get("workbench")
    frame_ms = w["edits"]["frame_ms"] if w else None
    if w:
        win = w["window"]
        of_bare = win["fps"] / win["bare_fps"]
        # The worst second, the 99th percentile and the dropped frames where workbench.py
        # reports them (the display process's branch adds them); judged on what is there.
        worst, p99_ms = win.get("worst_second_fps"), win.get("p99_interval_ms")
        p99 = p99_ms / (1000 / 30) if p99_ms is not None else None
        ok = (of_bare >= t["playback_of_bare"] and win["fps"] >= t["playback_fps"]
              and (worst is None or worst >= t["playback_fps"])
              and (p99 is None or p99 <= t["playback_p99_intervals"]))
        print(f"viewport during playback, 640x480, window under Xvfb: {win['fps']:.1f} frames/s "
              f"= {of_bare:.2f} x the bare renderer ({win['bare_fps']:.0f} frames/s) "
              f"[target >= {t['playback_of_bare']} x and >= {t['playback_fps']:.0f} frames/s at "
              f"all times, p99 <= {t['playback_p99_intervals']} frame intervals] {_verdict(ok)}")
        if p99 is not None or worst is not None or "dropped" in win:
            dropped, shown = win.get("dropped"), win.get("shown")
            of = shown + dropped if shown is not None and dropped is not None else None
            print(f"    worst second {_num(worst, '.0f')} frames/s; frame-time p99 "
                  f"{_num(p99_ms, '.1f')} ms = {_num(p99, '.2f')} frame intervals; dropped "
                  f"{_num(dropped, 'd')} of {_num(of, 'd')} video frames")
        else:
            print("    worst second, frame-time 99th percentile, dropped frames: not reported "
                  "by benchmarks/workbench.py here (judged on frames/s alone)")
        rec = win["gui_edits"]["recording"]
        ratio = rec["median"] / frame_ms
        print(f"edit -> painted frame, recording (brow relabel): median {rec['median']:.1f} ms "
              f"(max {rec['max']:.1f}) = {ratio:.1f} x one bare frame ({frame_ms:.1f} ms) "
              f"[target <= {t['recording_frames']:.0f} x] {_verdict(ratio <= t['recording_frames'])}")
    fest = r.get("festival")
    if w and fest:
        edit = w["window"]["gui_edits"]["festival"]
        allowed = fest["median_ms"] + t["festival_plus_frames"] * frame_ms
        print(f"edit -> painted frame, Festival kal (Figure 6): median {edit['median']:.1f} ms "
              f"(max {edit['max']:.1f}); Festival's round trip {fest['median_ms']:.1f} ms + 2 "
              f"bare frames = {allowed:.1f} ms [target <= that] {_verdict(edit['median'] <= allowed)}")
    if "render" in r:
        rr = r["render"]
        item, base = rr["items"]["paragraph40"], rr["baseline_fps"]
        bare_s = item["frames"] / base
        of_bare = item["median_s"] / bare_s
        applies = bare_s * t["render_of_bare"] <= t["render_of_audio"] * item["audio_s"]
        audio = _verdict(item["ratio"] <= t["render_of_audio"]) if applies else "n/a (renderer too slow)"
        print(f"ruth render, 40 words, 640x480, 30 fps: {item['median_s']:.2f} s for "
              f"{item['frames']} frames = {of_bare:.2f} x frames / bare rate ({base:.0f} frames/s) "
              f"[target <= {t['render_of_bare']}] {_verdict(of_bare <= t['render_of_bare'])}; "
              f"{item['ratio']:.3f} x the audio ({item['audio_s']:.1f} s) "
              f"[target <= {t['render_of_audio']}] {audio}")
    if "synth" in r:
        cold = r["synth"]["voices"]["kal"]["cold"]
        print(f"ruth synth, 40 words, kal: median {cold['ruth']['median_s']:.3f} s against "
              f"text2wave {cold['text2wave']['median_s']:.3f} s = {cold['ratio']:.2f} x "
              f"({len(cold['ruth']['runs_s'])} interleaved runs) [target <= {t['synth_ratio']}] "
              f"{_verdict(cold['ratio'] <= t['synth_ratio'])}")
    if "screenshot" in r:
        s = r["screenshot"]
        wb, bare = s["workbench"], s["bare"]
        print(f"ruth-workbench --screenshot, Figure 6: saved after {wb['shot']:.2f} s, whole "
              f"command {wb['whole']:.2f} s; a bare PySide6 window {bare['shot']:.2f} s / "
              f"{bare['whole']:.2f} s [target: painted window <= {t['screenshot_s']} s] "
              f"{_verdict(wb['shot'] <= t['screenshot_s'])}")


if __name__ == "__main__":
    sys.exit(main())
