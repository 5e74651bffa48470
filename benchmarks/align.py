"""Alignment accuracy and speed on real recordings with reference phone labels.

For pocketsphinx as ``ruth align`` runs it (boundaries corrected: align/boundaries.py),
pocketsphinx's raw boundaries, the raw boundaries refined on the spectral change
(align_refine.py, an experiment that did not help) and Praat's eSpeak-based aligner
("English (America)"), per recording, pooled over the calibration recordings (those the
corrections' few choices were made on: bobby, damon), over the held-out ones (mary and
every ``--recording``) and over all: the median and 90th-percentile absolute
phone-onset error, the share of onsets within 20 and 50 ms, the words the fit check
refused (the transcripts are right, so the goal is none), and the real-time factor
(seconds of audio per second of work, model loads excluded; printed against a baseline
measured in the same run: reading the audio and resampling it).

Recordings: tests/fixtures/recordings (praatio's examples, labelled by its authors).
More with ``--recording WAV TEXTGRID TIER "transcript"`` (repeatable), e.g. parselmouth's
the_north_wind_and_the_sun.wav with its TextGrid's "phonemes" tier.

With ``--band HZ``, every recording is first resampled to HZ (soxr), as telephone speech
is (Asterisk's prompts: 8000), and aligned from there: what the model's missing band costs
the boundaries (``--band`` changes the baseline's reading too).

Goal on English (issue 10): median <= 10 ms, >= 95% within 50 ms, >= 20x real time.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from ruth_engine.align import AlignmentError  # noqa: E402
from ruth_engine.align.aligner import align_checked, resample  # noqa: E402
from ruth_engine.align.evaluate import boundary_errors, read_reference  # noqa: E402
from ruth_engine.align.loop import forget_loops  # noqa: E402
from align_refine import refined  # noqa: E402
from ruth_engine.audio import read_audio  # noqa: E402

_read_audio = read_audio
from ruth_engine.markup.model import Markup, Word  # noqa: E402
from ruth_engine.timed import TimedUtterance  # noqa: E402

DATA = ROOT / "tests" / "fixtures" / "recordings"
CASES = [
    (DATA / "bobby.wav", DATA / "bobby_phones.TextGrid", "phone", "bobby ripped the ledger"),
    (DATA / "mary.wav", DATA / "mary.TextGrid", "phone", "mary rolled the barrel"),
    (DATA / "damon_set_test.wav", DATA / "damon_set_test.TextGrid", "phons",
     "damon fried the omelet"),
]
Aligner = Callable[[np.ndarray, int, Markup, str], tuple[TimedUtterance, int]]


CALIBRATION = {"bobby.wav", "damon_set_test.wav"}


def sphinx(samples: np.ndarray, rate: int, markup: Markup, source: str) -> tuple[TimedUtterance, int]:
    aligned = align_checked(samples, rate, markup, source=source, force=True)
    refused = len(aligned.fit.misfits) if aligned.fit is not None else 0
    return aligned.utterance, refused


def sphinx_raw(samples: np.ndarray, rate: int, markup: Markup,
               source: str) -> tuple[TimedUtterance, int]:
    aligned = align_checked(samples, rate, markup, source=source, force=True, boundaries=False)
    refused = len(aligned.fit.misfits) if aligned.fit is not None else 0
    return aligned.utterance, refused


def sphinx_refined(samples: np.ndarray, rate: int, markup: Markup,
                   source: str) -> tuple[TimedUtterance, int]:
    from dataclasses import replace

    utterance, refused = sphinx_raw(samples, rate, markup, source)
    return replace(utterance, phones=refined(utterance.phones, samples, rate)), refused


def sphinx_unchecked(samples: np.ndarray, rate: int, markup: Markup,
                     source: str) -> tuple[TimedUtterance, int]:
    """The alignment alone, as for a coding whose words are all timed (no phone loop)."""
    aligned = align_checked(samples, rate, markup, source=source, force=True, check=False)
    return aligned.utterance, 0


def praat(samples: np.ndarray, rate: int, markup: Markup, source: str) -> tuple[TimedUtterance, int]:
    aligned = align_checked(samples, rate, markup, source=source, aligner="praat",
                            language="English (America)")
    return aligned.utterance, 0


ALIGNERS: dict[str, Aligner] = {"pocketsphinx (ruth align)": sphinx,
                                "pocketsphinx, no fit check": sphinx_unchecked,
                                "pocketsphinx raw": sphinx_raw,
                                "pocketsphinx raw + spectral refine": sphinx_refined,
                                "praat (eSpeak)": praat}


def summary(errors: list[float]) -> str:
    ms = np.array(errors) * 1000
    return (f"n={len(ms):3d} median {np.median(ms):5.1f} ms  p90 {np.percentile(ms, 90):5.1f} ms"
            f"  within 20 ms {100 * np.mean(ms <= 20):3.0f}%  within 50 ms "
            f"{100 * np.mean(ms <= 50):3.0f}%")


def banded(rate_hz: int) -> Callable[[Path], tuple[np.ndarray, int]]:
    """A reader that resamples every recording to ``rate_hz``."""
    import soxr

    def read(path: Path) -> tuple[np.ndarray, int]:
        samples, rate = _read_audio(path)
        return np.asarray(soxr.resample(samples, rate, rate_hz), dtype=np.float32), rate_hz

    return read


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--recording", nargs=4, action="append", default=[],
                        metavar=("WAV", "TEXTGRID", "TIER", "TRANSCRIPT"))
    parser.add_argument("--band", type=int, default=None, metavar="HZ",
                        help="resample every recording to HZ first (8000: telephone band)")
    args = parser.parse_args()
    global read_audio
    if args.band is not None:
        read_audio = banded(args.band)
    cases = CASES + [(Path(w), Path(g), t, text) for w, g, t, text in args.recording]
    first = cases[0]
    started = time.perf_counter()
    for aligner in ALIGNERS.values():  # model loads, Festival's start
        samples, rate = read_audio(first[0])
        aligner(samples, rate, Markup(tuple(Word(w) for w in first[3].split())), str(first[0]))
    print(f"first calls (model loads, Festival start): {time.perf_counter() - started:.2f} s")
    audio_s = baseline_s = 0.0
    for wav, *_ in cases:
        started = time.perf_counter()
        samples, rate = read_audio(wav)
        resample(samples, rate)
        baseline_s += time.perf_counter() - started
        audio_s += len(samples) / rate
    print(f"baseline (read + resample): {audio_s / baseline_s:.0f}x real time")
    for name, aligner in ALIGNERS.items():
        pooled: list[float] = []
        split: dict[str, list[float]] = {"calibration": [], "held-out": []}
        refused = 0
        seconds = cpu_s = 0.0
        print(f"\n{name}")
        for wav, grid, tier, text in cases:
            samples, rate = read_audio(wav)
            markup = Markup(tuple(Word(w) for w in text.split()))
            forget_loops()  # each aligner decodes the recording's phone loop itself
            started, cpu_started = time.perf_counter(), time.process_time()
            try:
                utterance, misfits = aligner(samples, rate, markup, str(wav))
            except AlignmentError as exc:
                print(f"  {wav.name}: refused: {exc}")
                refused += len(markup.words)
                continue
            seconds += time.perf_counter() - started
            cpu_s += time.process_time() - cpu_started
            refused += misfits
            errors = boundary_errors(read_reference(grid, tier), utterance.phones)
            pooled += errors
            split["calibration" if wav.name in CALIBRATION else "held-out"] += errors
            print(f"  {wav.name:34s} {summary(errors)}  words refused {misfits}")
        for part, errors in split.items():
            if errors:
                print(f"  {'pooled, ' + part:34s} {summary(errors)}")
        print(f"  {'pooled':34s} {summary(pooled)}  words refused {refused}  "
              f"{audio_s / seconds:.1f}x real time ({seconds:.2f} s for {audio_s:.2f} s; "
              f"CPU time {audio_s / max(cpu_s, 1e-9):.1f}x)")


if __name__ == "__main__":
    main()
