"""RUTH against Festival: what one 40-word paragraph costs (benchmarks/README.md).

Cold: whole commands, start-up included, run as subprocesses and interleaved --
Festival's own ``text2wave`` of the plain text (the baseline) and ``ruth synth`` of the
same paragraph as RUTH markup. The target is ruth/text2wave <= 2.0 (median against median).
Warm: inside one Python process, ``synthesize()`` + ``derive_schedule()`` on a running
Festival child, against a plain warm Festival round trip (text in, wave file out) on a
``festival --pipe`` child of its own.

Exit 0 whether the target is met or not; 1 only when something fails to run.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "benchmarks" / "data"
TEXT = DATA / "paragraph40.txt"
MARKUP = DATA / "paragraph40.ruth"
TARGET_RATIO = 2.0
WORDS = 40
# The Festival voice function text2wave is given for each RUTH voice (as in data/ruth.scm).
VOICE_FUNCTIONS = {"kal": "voice_kal_diphone", "ked": "voice_ked_diphone",
                   "slt": "voice_cmu_us_slt_arctic_hts"}
SENTINEL = "BENCH-DONE"


class BenchError(Exception):
    """Something the benchmark needs failed to run."""


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    try:
        voices = _voices(args.voice)
        text = _check_inputs()
        results = run(voices, text, args.repeat, not args.no_warm)
    except BenchError as exc:
        print(f"benchmark failed: {exc}", file=sys.stderr)
        return 1
    _print_report(results)
    if args.json:
        Path(args.json).write_text(json.dumps(results, indent=2) + "\n", "utf-8")
        print(f"numbers: {args.json}")
    return 0


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--repeat", type=int, default=5, metavar="N",
                   help="timed repetitions of each command (default 5)")
    p.add_argument("--voice", default="kal",
                   help="voice(s), comma-separated, or 'all' (default kal)")
    p.add_argument("--no-warm", action="store_true", help="skip the warm in-process part")
    p.add_argument("--json", metavar="FILE", help="also write the numbers to FILE")
    return p


def _voices(spec: str) -> list[str]:
    names = list(VOICE_FUNCTIONS) if spec == "all" else [v.strip() for v in spec.split(",")]
    unknown = [v for v in names if v not in VOICE_FUNCTIONS]
    if unknown:
        raise BenchError(f"unknown voice {unknown}; expected {', '.join(VOICE_FUNCTIONS)} or all")
    return names


def _check_inputs() -> str:
    """The paragraph, after checking that the markup says exactly its 40 words."""
    from ruth_engine.markup.reader import read_markup

    text = TEXT.read_text("utf-8").strip()
    plain = [w.strip(".,;:!?").lower() for w in text.split()]
    marked = [w.text.lower() for w in read_markup(MARKUP).words]
    if len(plain) != WORDS or plain != marked:
        raise BenchError(f"{MARKUP.name} must hold the {WORDS} words of {TEXT.name} in order "
                         f"(text has {len(plain)}, markup {len(marked)})")
    return text


def _ruth_executable() -> Path:
    for candidate in (Path(sys.executable).parent / "ruth", ROOT / ".venv" / "bin" / "ruth"):
        if candidate.exists():
            return candidate
    raise BenchError("no `ruth` executable next to this Python or in .venv/bin; run make setup")


# -- cold: whole commands ------------------------------------------------------------------

def run(voices: list[str], text: str, repeat: int, warm: bool) -> dict[str, Any]:
    results: dict[str, Any] = {
        "date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
        "machine": f"{platform.node()} {platform.machine()}, {os.cpu_count()} cores, "
                   f"Python {platform.python_version()}",
        "repeat": repeat, "words": WORDS, "target_ratio": TARGET_RATIO, "voices": {},
    }
    for voice in voices:
        entry = {"cold": _cold(voice, repeat)}
        if warm:
            entry["warm"] = _warm(voice, text, repeat)
        results["voices"][voice] = entry
    return results


def _cold(voice: str, repeat: int) -> dict[str, Any]:
    ruth = _ruth_executable()
    with tempfile.TemporaryDirectory(prefix="ruth-bench-") as tmp:
        out = Path(tmp)
        commands = {
            "text2wave": ["text2wave", "-eval", f"({VOICE_FUNCTIONS[voice]})", str(TEXT),
                          "-o", str(out / "text2wave.wav")],
            "ruth": [str(ruth), "synth", str(MARKUP), "-o", str(out / "ruth"),
                     "--voice", voice],
        }
        times: dict[str, list[float]] = {name: [] for name in commands}
        for name, command in commands.items():  # untimed: fill the file cache
            _timed_command(command, name)
        for i in range(repeat):  # interleaved, alternating which goes first
            order = list(commands) if i % 2 == 0 else list(reversed(commands))
            for name in order:
                times[name].append(_timed_command(commands[name], name))
    summary = {name: _summary(values) for name, values in times.items()}
    summary["ratio"] = summary["ruth"]["median_s"] / summary["text2wave"]["median_s"]
    summary["pass"] = summary["ratio"] <= TARGET_RATIO
    return summary


def _timed_command(command: list[str], name: str) -> float:
    start = time.perf_counter()
    try:
        done = subprocess.run(command, capture_output=True, text=True, check=False)
    except OSError as exc:
        raise BenchError(f"{name}: cannot run {command[0]} ({exc})") from exc
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        raise BenchError(f"{name} exited {done.returncode}: {' '.join(command)}\n"
                         f"{done.stderr.strip()}")
    return elapsed


def _summary(values: list[float]) -> dict[str, Any]:
    return {"median_s": statistics.median(values), "min_s": min(values),
            "runs_s": [round(v, 4) for v in values]}


# -- warm: in-process ------------------------------------------------------------------------

def _warm(voice: str, text: str, repeat: int) -> dict[str, Any]:
    from ruth_engine.markup.reader import read_markup
    from ruth_engine.schedule.derive import derive_schedule
    from ruth_engine.speech.festival import FestivalProcess
    from ruth_engine.speech.synthesize import synthesize

    markup = read_markup(MARKUP)

    def ruth_once() -> None:
        speech = synthesize(markup, voice, festival)
        derive_schedule(markup, speech.utterance, "speech.wav", voice=speech.voice)

    with FestivalProcess() as festival, _PlainFestival(voice) as plain, \
            tempfile.TemporaryDirectory(prefix="ruth-bench-") as tmp:
        wav = str(Path(tmp) / "plain.wav")
        steps: dict[str, Callable[[], None]] = {
            "festival": lambda: plain.text_to_wave(text, wav),
            "ruth": ruth_once,
        }
        for step in steps.values():  # untimed: load the voice in both processes
            step()
        times: dict[str, list[float]] = {name: [] for name in steps}
        for i in range(repeat):
            order = list(steps) if i % 2 == 0 else list(reversed(steps))
            for name in order:
                start = time.perf_counter()
                steps[name]()
                times[name].append(time.perf_counter() - start)
    summary = {name: _summary(values) for name, values in times.items()}
    summary["ratio"] = summary["ruth"]["median_s"] / summary["festival"]["median_s"]
    return summary


class _PlainFestival:
    """A bare ``festival --pipe`` child: plain text in, a wave file out, as text2wave does."""

    def __init__(self, voice: str) -> None:
        try:
            self.proc = subprocess.Popen(["festival", "--pipe"], stdin=subprocess.PIPE,
                                         stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                         text=True, env=dict(os.environ, LC_ALL="C"))
        except OSError as exc:
            raise BenchError(f"cannot start festival ({exc})") from exc
        self._call(f"({VOICE_FUNCTIONS[voice]})")

    def __enter__(self) -> _PlainFestival:
        return self

    def __exit__(self, *exc: object) -> None:
        self.proc.kill()
        self.proc.wait()

    def text_to_wave(self, text: str, wav: str) -> None:
        self._call(f"(utt.save.wave (utt.synth (Utterance Text {_quoted(text)})) "
                   f"{_quoted(wav)} 'riff)")

    def _call(self, scheme: str) -> None:
        assert self.proc.stdin is not None and self.proc.stdout is not None
        self.proc.stdin.write(f'{scheme}\n(format t "\\n{SENTINEL}\\n")\n(fflush nil)\n')
        self.proc.stdin.flush()
        for line in self.proc.stdout:
            if line.strip() == SENTINEL:
                return
        raise BenchError("the plain festival child died")


def _quoted(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


# -- report ----------------------------------------------------------------------------------

def _print_report(results: dict[str, Any]) -> None:
    print(f"RUTH benchmark, {results['date']}, {results['machine']}")
    print(f"{results['words']}-word paragraph, {results['repeat']} timed runs each, interleaved")
    for voice, entry in results["voices"].items():
        cold = entry["cold"]
        print(f"\n[{voice}] whole commands, start-up included (wall s)")
        print(f"  {'':28} {'median':>8} {'min':>8}")
        _row("text2wave (baseline)", cold["text2wave"])
        _row("ruth synth", cold["ruth"])
        verdict = "PASS" if cold["pass"] else "FAIL"
        print(f"  ratio ruth/text2wave (medians) = {cold['ratio']:.2f}  "
              f"(target <= {results['target_ratio']:.1f}): {verdict}")
        if "warm" in entry:
            warm = entry["warm"]
            print(f"[{voice}] warm, in-process (wall s)")
            _row("Festival round trip", warm["festival"])
            _row("synthesize+derive_schedule", warm["ruth"])
            print(f"  ratio ruth/Festival (medians) = {warm['ratio']:.2f}")


def _row(name: str, summary: dict[str, Any]) -> None:
    print(f"  {name:28} {summary['median_s']:8.3f} {summary['min_s']:8.3f}")


if __name__ == "__main__":
    sys.exit(main())
