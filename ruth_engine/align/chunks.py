"""Long recordings align in parts cut at pauses.

pocketsphinx's two passes over a whole 10-minute recording take many minutes (its
linear grammar of a thousand words keeps too much alive), so a recording longer than
:data:`LONG_S` is cut at pauses into parts of about :data:`PART_S`: a pause is a run of
10 ms frames at least :data:`PAUSE_S` long whose energy is 30 dB or more below the
recording's loud frames; each cut is at a pause's middle. Part by part, a grammar of the
words not yet placed that may stop after any word finds how many of them the part holds
(the last part takes all that are left); then that part is aligned and checked like a
short recording, and the times are shifted back into the whole.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np
import numpy.typing as npt

from ruth_engine.align.errors import AlignmentError
from ruth_engine.align.sphinx import SAMPLE_RATE_HZ, SphinxAlignment, SphinxPhone, SphinxWord

LONG_S = 60.0
PART_S = 30.0
PAUSE_S = 0.25
QUIET_DB = 30.0
FRAME = SAMPLE_RATE_HZ // 100


def pause_cuts(samples: npt.NDArray[np.float32]) -> list[int]:
    """Sample indices at the middle of every pause of 16 kHz ``samples``."""
    n = len(samples) // FRAME
    if n == 0:
        return []
    frames = samples[: n * FRAME].reshape(n, FRAME).astype(np.float64)
    db = 10 * np.log10(np.mean(frames ** 2, axis=1) + 1e-12)
    quiet = db < np.percentile(db, 95) - QUIET_DB
    cuts, start = [], None
    for i, q in enumerate(np.append(quiet, False)):
        if q and start is None:
            start = i
        elif not q and start is not None:
            if (i - start) * FRAME >= PAUSE_S * SAMPLE_RATE_HZ and start > 0 and i < n:
                cuts.append((start + i) // 2 * FRAME)
            start = None
    return cuts


def plan(samples: npt.NDArray[np.float32], part_s: float = PART_S) -> list[tuple[int, int]]:
    """(start, end) samples of the parts: each as long as it can be up to ``part_s``, cut
    at a pause (longer where no pause comes sooner)."""
    limit = int(part_s * SAMPLE_RATE_HZ)
    cuts = pause_cuts(samples)
    parts: list[tuple[int, int]] = []
    start = 0
    while len(samples) - start > limit:
        inside = [c for c in cuts if start < c <= start + limit]
        later = [c for c in cuts if c > start + limit]
        cut = inside[-1] if inside else (later[0] if later else None)
        if cut is None:
            break
        parts.append((start, cut))
        start = cut
    parts.append((start, len(samples)))
    return parts


def words_in_part(samples: npt.NDArray[np.float32], words: Sequence[str],
                  pronounce: Callable[[list[str]], dict[str, str]]) -> int:
    """How many of ``words`` (the next ones to place) are said in ``samples``."""
    from ruth_engine.align.sphinx import count_words

    count = count_words(samples, words, pronounce)
    if count == 0:
        raise AlignmentError(f"no word of the transcript (next: {' '.join(words[:5])!r}) "
                             f"fits this part of the recording")
    return count


def shifted(alignment: SphinxAlignment, seconds: float, first_word: int,
            first_frame: int) -> SphinxAlignment:
    """``alignment`` of a part, its times, word indices and frames moved into the whole."""
    def t(x: float) -> float:
        return round(x + seconds, 6)

    words = tuple(SphinxWord(w.index + first_word, t(w.start), t(w.end), w.score, w.frames,
                             w.first_frame + first_frame, w.min_frames, w.outside_frames)
                  for w in alignment.words)
    phones = tuple(SphinxPhone(p.phone, t(p.start), t(p.end),
                               None if p.word is None else p.word + first_word,
                               p.first_frame + first_frame, p.frames)
                   for p in alignment.phones)
    return SphinxAlignment(words, phones, alignment.score_per_frame, alignment.fillers,
                           alignment.frame_scores)


def joined(parts: Sequence[SphinxAlignment]) -> SphinxAlignment:
    """Shifted parts as one alignment (frame scores end to end, as their words count them)."""
    frames = sum(len(p.frame_scores) for p in parts)
    score = sum(p.score_per_frame * len(p.frame_scores) for p in parts) / max(frames, 1)
    return SphinxAlignment(tuple(w for p in parts for w in p.words),
                           tuple(ph for p in parts for ph in p.phones), score,
                           all(p.fillers for p in parts),
                           tuple(s for p in parts for s in p.frame_scores))
