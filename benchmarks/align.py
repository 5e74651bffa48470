"""Alignment accuracy and speed on real recordings with reference labels.

Prints the median absolute phone-boundary error, the share of boundaries within 20 and
50 ms (goal: median <= 20 ms; the Montreal Forced Aligner reports 10-20 ms on standard
corpora), the median word-boundary error and the time per second of audio, the model
load excluded (it is printed apart). Recordings: tests/fixtures/recordings (praatio's
examples, labelled by its authors).
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from ruth_engine.align import align  # noqa: E402
from ruth_engine.align.evaluate import boundary_errors, read_reference  # noqa: E402
from ruth_engine.audio import read_audio  # noqa: E402
from ruth_engine.timed import TimedPhone  # noqa: E402

DATA = ROOT / "tests" / "fixtures" / "recordings"
# recording, transcript, phone TextGrid and tier, word TextGrid and tier
CASES = [
    ("bobby.wav", "bobby ripped the ledger", "bobby_phones.TextGrid", "phone",
     "bobby_words.TextGrid", "word"),
    ("mary.wav", "mary rolled the barrel", "mary.TextGrid", "phone", "mary.TextGrid", "word"),
    ("damon_set_test.wav", "damon fried the omelet", "damon_set_test.TextGrid", "phons",
     "damon_set_test.TextGrid", "words"),
]


def main() -> None:
    started = time.perf_counter()
    align(DATA / CASES[0][0], CASES[0][1].split())  # loads pocketsphinx and Festival
    print(f"first call (model load, Festival start): {time.perf_counter() - started:.2f} s")
    phone_errors: list[float] = []
    word_errors: list[float] = []
    seconds = audio_s = 0.0
    for wav, text, phone_grid, phone_tier, word_grid, word_tier in CASES:
        samples, rate = read_audio(DATA / wav)
        audio_s += len(samples) / rate
        started = time.perf_counter()
        utterance = align(DATA / wav, text.split())
        seconds += time.perf_counter() - started
        errors = boundary_errors(read_reference(DATA / phone_grid, phone_tier), utterance.phones)
        words = [TimedPhone(w.text, w.start, w.end, None, i)
                 for i, w in enumerate(utterance.words)]
        word_ref = [(s, e, label.lower()) for s, e, label in read_reference(DATA / word_grid, word_tier)
                    if label.strip()]
        word_errors += [abs(a[0] - b.start) for a, b in zip(word_ref, words)]
        word_errors += [abs(a[1] - b.end) for a, b in zip(word_ref, words)]
        phone_errors += errors
        print(f"{wav}: {len(errors)} boundaries, median {1000 * statistics.median(errors):.1f} ms")
    ms = sorted(1000 * e for e in phone_errors)
    print(f"phone boundaries: {len(ms)}; median {statistics.median(ms):.1f} ms; "
          f"within 20 ms {100 * sum(e <= 20 for e in ms) / len(ms):.0f}%; "
          f"within 50 ms {100 * sum(e <= 50 for e in ms) / len(ms):.0f}%; worst {ms[-1]:.0f} ms")
    print(f"word boundaries: median {1000 * statistics.median(word_errors):.1f} ms")
    print(f"time per second of audio: {1000 * seconds / audio_s:.0f} ms "
          f"({seconds:.2f} s for {audio_s:.2f} s)")


if __name__ == "__main__":
    main()
