"""Does the transcript fit the recording? pocketsphinx never refuses a wrong transcript.

Its scores are relative to the best senone of each frame (0 is a perfect frame), so they
measure how much worse the transcript explains each 10 ms than an unconstrained decode of
the same frame would. Measured on real recordings (docs/alignment.md): right transcripts
score -7 to -14 per frame over the utterance, their worst word -10 to -43; wrong ones -16
to -56 over the utterance, and a single wrong content word -50 to -108 on that word.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ruth_engine.align.errors import AlignmentError
from ruth_engine.align.sphinx import SphinxAlignment


@dataclass(frozen=True)
class FitThresholds:
    utterance: float = -18.0  # least score per frame over the whole recording
    word: float = -60.0  # least score per frame of any one word
    word_min_frames: int = 3  # shorter words are too few frames to judge alone
    longest_phone_s: float = 1.0  # no spoken phone lasts longer


DEFAULT_FIT = FitThresholds()


def check_fit(alignment: SphinxAlignment, words: Sequence[str], source: str,
              limits: FitThresholds = DEFAULT_FIT) -> None:
    """Raise AlignmentError, with the numbers, if the transcript does not fit."""
    problems = []
    if alignment.score_per_frame < limits.utterance:
        problems.append(f"the utterance scores {alignment.score_per_frame:.1f} per frame "
                        f"(a transcript that fits scores above {limits.utterance:.0f})")
    for word in alignment.words:
        if word.frames >= limits.word_min_frames and word.score_per_frame < limits.word:
            problems.append(f"word {word.index + 1} {words[word.index]!r} at "
                            f"{word.start:.2f}-{word.end:.2f} s scores "
                            f"{word.score_per_frame:.1f} per frame (limit {limits.word:.0f})")
    for phone in alignment.phones:
        if phone.word is not None and phone.end - phone.start > limits.longest_phone_s:
            problems.append(f"phone {phone.phone!r} of {words[phone.word]!r} would last "
                            f"{phone.end - phone.start:.2f} s (at most "
                            f"{limits.longest_phone_s:.1f} s is plausible)")
    if problems:
        raise AlignmentError(f"{source}: the transcript does not fit the recording: "
                             + "; ".join(problems))
