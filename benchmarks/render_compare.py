"""`ruth render` with two engines (head, shaders) in one run: before and after a change to the face.

    git worktree add --detach /tmp/before main
    .venv/bin/python benchmarks/render_compare.py --before /tmp/before [--repeat N] [--markup FILE]

Synthesises the markup once (this checkout), then times the whole `ruth render` command of its
schedule (640x480, 30 fps by default) with each engine in turn, PYTHONPATH pointing at that
checkout, interleaved and alternating which goes first, after one untimed run of each; and the
bare renderer (draw + read back the neutral head) of each. Prints medians and minimums, the
share of the audio's duration, the CPU seconds of each command (user + system, all its
threads: steadier than wall time on a busy machine) and after / before. No target: the
issue's rule is that after is not slower than before. Exit 0 whatever the numbers; 1 when something fails to run.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RUTH = Path(sys.executable).parent / "ruth"
PARAGRAPH = ROOT / "benchmarks" / "data" / "paragraph40.ruth"
BARE = ("import sys, time; from ruth_engine.render.offscreen import Offscreen; "
        "o = Offscreen(({w}, {h})); o.image(); t = time.perf_counter(); "
        "[o.image() for _ in range(120)]; print(120 / (time.perf_counter() - t))")


def _env(engine: Path) -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(engine)}


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def _run(command: list[str], engine: Path) -> tuple[float, str]:
    """Wall seconds and stdout; the CPU seconds it used are left in _LAST_CPU."""
    global _LAST_CPU
    cpu = _children_cpu()
    started = time.perf_counter()
    # cwd: `python -c` puts the working folder first on sys.path, ahead of PYTHONPATH
    done = subprocess.run(command, capture_output=True, text=True, env=_env(engine), cwd=engine)
    took = time.perf_counter() - started
    _LAST_CPU = _children_cpu() - cpu
    if done.returncode != 0:
        raise SystemExit(f"failed ({engine}): {' '.join(command)}\n{done.stderr}")
    return took, done.stdout


_LAST_CPU = 0.0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--before", type=Path, required=True, help="checkout of the engine before")
    ap.add_argument("--after", type=Path, default=ROOT, help="checkout after (default: this one)")
    ap.add_argument("--markup", type=Path, default=PARAGRAPH)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--size", default="640x480")
    ap.add_argument("--fps", type=int, default=30)
    args = ap.parse_args()
    engines = {"before": args.before.resolve(), "after": args.after.resolve()}
    for label, engine in engines.items():
        _, where = _run([sys.executable, "-c", "import ruth_engine; print(ruth_engine.__file__)"],
                        engine)
        if not where.strip().startswith(str(engine)):
            raise SystemExit(f"{label}: ruth_engine imports from {where.strip()}, not {engine}")
    w, h = args.size.split("x")
    with tempfile.TemporaryDirectory(prefix="ruth-render-compare-") as tmp:
        out = Path(tmp)
        _run([str(RUTH), "synth", str(args.markup.resolve()), "-o", str(out)], engines["after"])
        audio = float(json.loads((out / "schedule.json").read_text("utf-8"))["duration"])
        command = [str(RUTH), "render", str(out / "schedule.json"), "-o", str(out / "video.mp4"),
                   "--size", args.size, "--fps", str(args.fps)]
        times: dict[str, list[float]] = {label: [] for label in engines}
        cpus: dict[str, list[float]] = {label: [] for label in engines}
        for engine in engines.values():
            # Byte-compiled once, so that no run compiles the sources: where Python writes no
            # bytecode (PYTHONDONTWRITEBYTECODE) a fresh checkout compiled its 110 changed
            # modules on every run, 0.3-0.6 s of CPU, and read 11-17% slower than one with
            # its __pycache__ from an install.
            _run([sys.executable, "-m", "compileall", "-q", str(engine / "ruth_engine")], engine)
            _run(command, engine)  # untimed: file cache, shader cache
        for i in range(args.repeat):
            order = list(engines) if i % 2 == 0 else list(reversed(engines))
            for label in order:
                times[label].append(_run(command, engines[label])[0])
                cpus[label].append(_LAST_CPU)
        bare = {label: float(_run([sys.executable, "-c", BARE.format(w=w, h=h)], e)[1])
                for label, e in engines.items()}
    print(f"ruth render of {args.markup.name} ({audio:.2f} s of audio) at {args.size}, "
          f"{args.fps} fps, {args.repeat} runs each, interleaved")
    medians = {}
    for label, ts in times.items():
        medians[label] = statistics.median(ts)
        print(f"{label:6s} median {medians[label]:.2f} s (min {min(ts):.2f}) = "
              f"{medians[label] / audio:.3f} x audio; "
              f"CPU median {statistics.median(cpus[label]):.2f} s; "
              f"bare renderer {bare[label]:.0f} frames/s")
        print(f"       runs, wall / CPU s: "
              + ", ".join(f"{t:.2f} / {c:.2f}" for t, c in zip(ts, cpus[label])))
    print(f"after / before: wall {medians['after'] / medians['before']:.3f}, CPU "
          f"{statistics.median(cpus['after']) / statistics.median(cpus['before']):.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
