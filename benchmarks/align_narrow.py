"""An experiment, not a setting: could the fit check have limits of its own for
narrow-band (telephone) speech?

The 30's own recordings without ``--recording`` (benchmarks/align_fit.py's first set: 28),
cut to 8 kHz, split into the same halves (alternate recordings); Asterisk's 40 English
prompts (fresh3, ``--asterisk ROOT``) held out. Each transcript, right or wrong (the same
rules), is aligned, its phone loop and the edit grammar decoded once (main's penalties);
then the score limits (utterance, word per frame, word in all) are chosen on the
calibration half by a rule fixed before the run: fewest right transcripts refused, then
most wrong ones caught, then the limits nearest main's; with the edit grammar, and without
it. Printed: main's limits, and each choice, on the three parts.

    python benchmarks/align_narrow.py --asterisk ROOT
"""

from __future__ import annotations

import argparse
import itertools
import sys
import tempfile
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from align_fit import asterisk, corpus, variants  # noqa: E402
from ruth_engine.align import AlignmentError  # noqa: E402
from ruth_engine.align.aligner import _pronouncer, resample  # noqa: E402
from ruth_engine.align.edits import edit_words, transcript_edits  # noqa: E402
from ruth_engine.align.fit import DEFAULT_FIT, FitThresholds, assess_fit, with_edits  # noqa: E402
from ruth_engine.align.lexicon import lookup  # noqa: E402
from ruth_engine.align.loop import forget_loops, loop_alignment  # noqa: E402
from ruth_engine.align.sphinx import SphinxAlignment, sphinx_align  # noqa: E402
from ruth_engine.audio import read_audio  # noqa: E402
from ruth_engine.errors import FestivalError  # noqa: E402
from ruth_engine.speech.synthesize import shared_festival  # noqa: E402

BAND_HZ = 8000
UTTERANCE = [-3, -4, -5, -6, -7, -8, -10, -12, -15]
WORD = [-55, -65, -75, -85, -100, -120]
WORD_TOTAL = [-500, -600, -700, -800, -1000, -1200, -1500, -2000]
PARTS = ("calibration", "held out", "fresh3")


@dataclass(frozen=True)
class Judged:
    part: str
    right: bool
    words: list[str]
    alignment: SphinxAlignment | None  # None: refused before the check (no path, no word)
    loop: SphinxAlignment | None
    edits: list[tuple[int, str]]

    def refused(self, limits: FitThresholds, edits: bool) -> bool:
        if self.alignment is None:
            return True
        report = assess_fit(self.alignment, self.loop, self.words, limits)
        return bool((with_edits(report, self.edits) if edits else report).problems)


def decoded(root: Path) -> list[Judged]:
    out = []
    with tempfile.TemporaryDirectory() as folder:
        cases = corpus([], Path(folder))
        for n, (wav, text) in enumerate(cases + asterisk(root)):
            samples, rate = read_audio(wav)
            if n < len(cases):
                import soxr

                samples = np.asarray(soxr.resample(samples, rate, BAND_HZ), dtype=np.float32)
                rate = BAND_HZ
            audio = resample(samples, rate)
            forget_loops()
            loop = loop_alignment(audio)
            part = "fresh3" if n >= len(cases) else PARTS[n % 2]
            for kind, words in [("correct", text.split())] + list(variants(text).items()):
                out.append(_one(audio, words, loop, part, kind == "correct"))
    return out


def _one(audio: np.ndarray, words: list[str], loop: SphinxAlignment | None, part: str,
         right: bool) -> Judged:
    try:
        pronounce = _pronouncer(lookup(edit_words(words), shared_festival()))
        alignment = sphinx_align(audio, words, pronounce)
    except (AlignmentError, FestivalError):
        return Judged(part, right, words, None, None, [])
    assert DEFAULT_FIT.edit_penalty is not None
    edits = transcript_edits(audio, words, pronounce, DEFAULT_FIT.edit_penalty, loop,
                             DEFAULT_FIT.edit_heard_penalty, alignment)
    return Judged(part, right, words, alignment, loop, [(e.index, e.message) for e in edits])


def counts(rows: list[Judged], limits: FitThresholds, edits: bool) -> str:
    said = []
    for part in PARTS:
        right = [r.refused(limits, edits) for r in rows if r.part == part and r.right]
        wrong = [r.refused(limits, edits) for r in rows if r.part == part and not r.right]
        said.append(f"{part}: right refused {sum(right)} of {len(right)}, wrong caught "
                    f"{sum(wrong)} of {len(wrong)} ({100 * sum(wrong) / max(len(wrong), 1):.0f}%)")
    return "; ".join(said)


def chosen(rows: list[Judged], edits: bool) -> FitThresholds:
    calibration = [r for r in rows if r.part == "calibration"]
    best: tuple[tuple[float, ...], FitThresholds] | None = None
    for u, w, t in itertools.product(UTTERANCE, WORD, WORD_TOTAL):
        limits = replace(DEFAULT_FIT, utterance=u, word=w, word_total=t)
        refused = sum(r.refused(limits, edits) for r in calibration if r.right)
        caught = sum(r.refused(limits, edits) for r in calibration if not r.right)
        key = (refused, -caught, -u - w / 10 - t / 100)
        if best is None or key < best[0]:
            best = (key, limits)
    assert best is not None
    return best[1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--asterisk", type=Path, required=True, metavar="ROOT")
    args = parser.parse_args()
    rows = decoded(args.asterisk)
    print(f"main's limits: {counts(rows, DEFAULT_FIT, True)}")
    for edits in (True, False):
        limits = chosen(rows, edits)
        print(f"chosen {'with' if edits else 'without'} the edit grammar: utterance "
              f"{limits.utterance}, word {limits.word}, word in all {limits.word_total}: "
              f"{counts(rows, limits, edits)}")


if __name__ == "__main__":
    main()
