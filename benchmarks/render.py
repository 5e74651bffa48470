"""How fast `ruth render` makes video: render time over audio duration, and against the bare
renderer.

Targets (issue 14), for a 640x480, 30 fps video on a 2-core machine without a GPU: the whole
command within 1.2 x (frames / the bare renderer's rate), and at most 0.25 x the audio's
duration wherever the bare renderer allows it (when frames / bare rate is itself above
0.25 x audio / 1.2, only the first target applies). Measured in one run: the whole
`ruth render` command (start-up, animation, rendering, H.264/AAC encoding, render and encode
overlapping), and as the baseline the bare renderer (draw + read back the neutral head, no
animation, no encoding) on the same machine, so the cost of everything around the renderer
shows as a ratio.

    .venv/bin/python benchmarks/render.py [--repeat N] [--size WxH] [--fps N] [--json FILE]

Exit 0 whether the target is met or not; 1 only when something fails to run.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
RUTH = Path(sys.executable).parent / "ruth"
MARKUPS = {"figure6": ROOT / "examples" / "figure6.ruth",
           "paragraph40": ROOT / "benchmarks" / "data" / "paragraph40.ruth"}
TARGET_OF_AUDIO = 0.25  # whole command / audio duration
TARGET_OF_BARE = 1.2  # whole command / (frames / bare renderer's frames per second)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--size", default="640x480")
    parser.add_argument("--fps", type=int, default=30)
    parser.add_argument("--json", metavar="FILE")
    args = parser.parse_args()
    width, height = (int(v) for v in args.size.split("x"))
    results: dict[str, Any] = {"size": args.size, "fps": args.fps, "items": {}}
    with tempfile.TemporaryDirectory(prefix="ruth-bench-render-") as tmp:
        results["baseline_fps"] = _bare_renderer_fps((width, height))
        for name, markup in MARKUPS.items():
            results["items"][name] = _measure(name, markup, Path(tmp), args)
    _report(results)
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2) + "\n", "utf-8")
    return 0


def _run(*command: str) -> float:
    started = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True)
    took = time.perf_counter() - started
    if done.returncode != 0:
        raise SystemExit(f"benchmark failed: {' '.join(command)}\n{done.stderr}")
    return took


def _measure(name: str, markup: Path, tmp: Path, args: argparse.Namespace) -> dict[str, Any]:
    out = tmp / name
    _run(str(RUTH), "synth", str(markup), "-o", str(out))
    schedule = json.loads((out / "schedule.json").read_text("utf-8"))
    frames = -(-int(schedule["duration"] * args.fps * 1e6) // 1_000_000)
    video = out / "video.mp4"
    command = (str(RUTH), "render", str(out / "schedule.json"), "-o", str(video),
               "--size", args.size, "--fps", str(args.fps))
    _run(*command)  # once untimed: file cache, shader cache
    times = [_run(*command) for _ in range(args.repeat)]
    median = statistics.median(times)
    return {"audio_s": schedule["duration"], "frames": frames, "median_s": median,
            "min_s": min(times), "ratio": median / schedule["duration"],
            "fps": frames / median}


def _bare_renderer_fps(size: tuple[int, int], frames: int = 120) -> float:
    from ruth_engine.render.offscreen import Offscreen

    offscreen = Offscreen(size)
    offscreen.image()
    started = time.perf_counter()
    for _ in range(frames):
        offscreen.image()
    took = time.perf_counter() - started
    offscreen.release()
    return frames / took


def verdict(r: dict[str, Any], base_fps: float) -> tuple[float, bool, bool, bool]:
    """(time / (frames / bare rate), that target met, the audio target applies, met)."""
    bare_s = r["frames"] / base_fps
    of_bare = r["median_s"] / bare_s
    applies = bare_s * TARGET_OF_BARE <= TARGET_OF_AUDIO * r["audio_s"]
    return of_bare, of_bare <= TARGET_OF_BARE, applies, r["ratio"] <= TARGET_OF_AUDIO


def _report(results: dict[str, Any]) -> None:
    base = results["baseline_fps"]
    print(f"ruth render at {results['size']}, {results['fps']} fps (targets: whole command "
          f"<= {TARGET_OF_BARE} x frames / bare renderer rate; <= {TARGET_OF_AUDIO} x audio "
          "duration where the bare renderer allows it)")
    print(f"baseline, bare renderer (draw + read back, neutral head): {base:.0f} frames/s")
    for name, r in results["items"].items():
        of_bare, bare_ok, applies, audio_ok = verdict(r, base)
        audio_verdict = ("PASS" if audio_ok else "FAIL") if applies else "n/a (renderer too slow)"
        print(f"{name:12s} audio {r['audio_s']:5.2f} s, {r['frames']:4d} frames: "
              f"median {r['median_s']:.2f} s (min {r['min_s']:.2f}), {r['fps']:.0f} frames/s")
        print(f"{'':12s} {of_bare:.2f} x frames/bare rate  {'PASS' if bare_ok else 'FAIL'};  "
              f"{r['ratio']:.3f} x audio  {audio_verdict}")


if __name__ == "__main__":
    sys.exit(main())
