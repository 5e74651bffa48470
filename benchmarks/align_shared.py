"""The speed of the fit check with the Gaussians shared between pocketsphinx's passes
(ruth_engine/align/senones.py) against each pass evaluating them itself, in one run.

On the calibration recordings of benchmarks/align_fit.py (right transcripts only), both ways
in turn (plain, shared, plain, shared), each recording as ``align_checked`` runs it: the
free phone loop, the transcript's alignment, the fit report (edit grammar included); then
``align_checked`` itself (Festival's lexicon, the boundaries, the prosody as well). Every
result of the shared runs must equal the plain runs' (it stops otherwise). Prints CPU and
wall-clock seconds and real-time factors, the ratio shared / plain, and ``uptime``.

    python benchmarks/align_shared.py [--recording WAV TEXT]... [--rounds N]
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from benchmarks.align_fit import corpus  # noqa: E402
from ruth_engine.align import senones  # noqa: E402
from ruth_engine.align.aligner import _pronouncer, align_checked, fit_report, resample  # noqa: E402
from ruth_engine.align.edits import edit_words  # noqa: E402
from ruth_engine.align.lexicon import lookup  # noqa: E402
from ruth_engine.align.loop import forget_loops, loop_alignment  # noqa: E402
from ruth_engine.align.sphinx import SAMPLE_RATE_HZ, sphinx_align  # noqa: E402
from ruth_engine.audio import read_audio  # noqa: E402
from ruth_engine.markup.model import Markup, Word  # noqa: E402
from ruth_engine.speech.synthesize import shared_festival  # noqa: E402


def timed(clock: dict[str, list[float]], name: str, work: Callable[[], Any]) -> Any:
    cpu, wall = time.process_time(), time.perf_counter()
    try:
        return work()
    finally:
        clock[name][0] += time.process_time() - cpu
        clock[name][1] += time.perf_counter() - wall


def one_round(cases: list[tuple[Any, list[str], Any, int, Any]],
              clock: dict[str, list[float]]) -> list[Any]:
    out = []
    for audio, words, pronounce, rate, samples in cases:
        forget_loops()
        loop = timed(clock, "loop", lambda: loop_alignment(audio))
        alignment = timed(clock, "alignment", lambda: sphinx_align(audio, words, pronounce))
        report = timed(clock, "fit report", lambda: fit_report(audio, words, pronounce,
                                                               alignment, loop))
        forget_loops()
        markup = Markup(tuple(Word(w) for w in words))
        whole = timed(clock, "align_checked", lambda: align_checked(samples, rate, markup,
                                                                   force=True))
        out.append((loop, alignment, report, whole.utterance, whole.fit))
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--recording", nargs=2, action="append", default=[],
                        metavar=("WAV", "TRANSCRIPT"))
    parser.add_argument("--rounds", type=int, default=2, help="rounds of each way")
    args = parser.parse_args()
    print("uptime before:", os.popen("uptime").read().strip())
    festival = shared_festival()
    with tempfile.TemporaryDirectory() as folder:
        cases = []
        for wav, text in corpus(args.recording, Path(folder)):
            samples, rate = read_audio(wav)
            words = text.split()
            cases.append((resample(samples, rate), words,
                          _pronouncer(lookup(edit_words(words), festival)), rate, samples))
    audio_s = sum(len(c[0]) for c in cases) / SAMPLE_RATE_HZ
    clocks = {way: defaultdict(lambda: [0.0, 0.0]) for way in ("plain", "shared")}
    results: dict[str, list[Any]] = {}
    one_round(cases[:1], defaultdict(lambda: [0.0, 0.0]))  # models loaded
    for _ in range(args.rounds):
        for way in ("plain", "shared"):
            senones.enable(way == "shared")
            got = one_round(cases, clocks[way])
            if results.setdefault(way, got) != got or results.get("plain", got) != got:
                sys.exit(f"the {way} run's results differ from the plain run's")
    print(f"{len(cases)} recordings, {audio_s:.1f} s of audio, {args.rounds} rounds each; "
          f"results of the shared runs equal to the plain runs'")
    print("uptime after: ", os.popen("uptime").read().strip())
    print("\n| step | plain CPU / wall | shared CPU / wall | shared / plain (CPU) |\n|---|---|---|---|")
    total = {way: [0.0, 0.0] for way in clocks}
    for name in ("loop", "alignment", "fit report", "align_checked"):
        plain, shared = clocks["plain"][name], clocks["shared"][name]
        if name != "align_checked":
            for way, c in (("plain", plain), ("shared", shared)):
                total[way][0] += c[0]
                total[way][1] += c[1]
        print(f"| {name} | {plain[0]:.2f} / {plain[1]:.2f} s | {shared[0]:.2f} / {shared[1]:.2f} s"
              f" | {shared[0] / max(plain[0], 1e-9):.2f} |")
    seconds = args.rounds * audio_s
    for name, c in (("the check (loop + alignment + report)", total),
                    ("align_checked", {w: clocks[w]["align_checked"] for w in clocks})):
        print(f"\n{name}: real time plain {seconds / c['plain'][0]:.1f}x CPU "
              f"({seconds / c['plain'][1]:.1f}x wall), shared {seconds / c['shared'][0]:.1f}x "
              f"CPU ({seconds / c['shared'][1]:.1f}x wall)")


if __name__ == "__main__":
    main()
