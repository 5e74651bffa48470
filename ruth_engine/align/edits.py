"""Would a small edit of the transcript fit the recording better? The check for short words.

The phone loop (:mod:`.fit`) judges a word by its own frames; a dropped, added or changed
function word ("the" for "a", "north wind" for "the north wind") changes a few 10 ms frames
of a reduced vowel, which the loop cannot tell from the model's noise. So the transcript is
also decoded through a grammar that allows, at every place, one small edit of it:

- any word of the transcript left out,
- a short function word (:data:`INSERTABLE`) added before or after any word,
- a function word replaced by another of its class (:data:`CLASSES`: articles,
  pronouns, prepositions, conjunctions, auxiliaries).

Every edit costs ``penalty`` (a probability in the grammar, against 1 for the transcript's
own word), so the decoder takes one only where the audio is explained far better by it.
Where it takes one, the word is named as not fitting: "word 3 'the' at 0.63-0.72 s sounds
like 'a' at 0.64-0.72 s, not 'the' (...)". The penalty was calibrated on right and wrong
transcripts (``benchmarks/align_fit.py``, docs/alignment.md): at 1e-25 no right
transcript was edited; at 1e-20 two were (a breath before "mary" heard as "is"; "in the"
of Festival's kal voice heard as "a the").
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ruth_engine.align.sphinx import Said, decode_grammar

DEFAULT_PENALTY = 1e-25
INSERTABLE = ("the", "a", "an", "and", "of", "to", "in", "on", "is", "he", "she", "it", "or",
              "for", "was", "at")
CLASSES = (("the", "a", "an"),
           ("he", "she", "it", "we", "they", "you", "i"),
           ("his", "her", "its", "their", "my", "your", "our"),
           ("in", "on", "at", "of", "to", "for", "from", "with", "by"),
           ("and", "or", "but"),
           ("is", "was", "are", "were", "be"),
           ("has", "have", "had"))


def alternatives(word: str) -> tuple[str, ...]:
    """The function words that may replace ``word`` (none for a content word)."""
    return tuple(w for c in CLASSES if word in c for w in c if w != word)


def edit_words(words: Sequence[str]) -> list[str]:
    """Every word the edit grammar may say (their pronunciations are needed)."""
    return sorted(set(words) | set(INSERTABLE) | {a for w in words for a in alternatives(w)})


@dataclass(frozen=True)
class Edit:
    index: int  # the transcript's word it concerns (for an added word: the word after it,
    # or the last word where it comes at the end)
    message: str


def transcript_edits(samples: npt.NDArray[np.float32], words: Sequence[str],
                     pronounce: Callable[[list[str]], dict[str, str]],
                     penalty: float = DEFAULT_PENALTY) -> list[Edit]:
    """The edits of ``words`` that the recording (16 kHz) supports; [] where none (or where
    the grammar found no path: then the phone loop's check stands alone)."""
    n = len(words)
    keep = 1.0 - penalty
    transitions: list[tuple[int, int, float] | tuple[int, int, float, str]] = []
    for i, w in enumerate(words):
        transitions.append((i, i + 1, keep, w))
        transitions.append((i, i + 1, penalty))  # left out
        transitions += [(i, i + 1, penalty, a) for a in alternatives(w)]
    for i in range(n + 1):
        transitions += [(i, i, penalty, f) for f in INSERTABLE]
    said = decode_grammar(samples, n, transitions, pronounce)
    if not said:
        return []
    return _differences(list(words), said)


def _differences(words: list[str], said: list[Said]) -> list[Edit]:
    heard = [s.word for s in said]
    out: list[Edit] = []
    matcher = difflib.SequenceMatcher(a=words, b=heard, autojunk=False)
    for op, a0, a1, b0, b1 in matcher.get_opcodes():
        if op == "equal":
            continue
        theirs = " ".join(repr(w) for w in words[a0:a1])
        ours = " ".join(repr(s.word) for s in said[b0:b1])
        if op == "replace":
            where = f"{said[b0].start:.2f}-{said[b1 - 1].end:.2f} s"
            out.append(Edit(a0, f"sounds like {ours} at {where}, not {theirs} (the grammar "
                                f"that allows one edit of the transcript took that one)"))
        elif op == "delete":
            out += [Edit(k, "is not heard (the grammar that allows one edit of the "
                            "transcript left it out)") for k in range(a0, a1)]
        else:  # insert
            where = f"{said[b0].start:.2f}-{said[b1 - 1].end:.2f} s"
            index = min(a0, len(words) - 1)
            side = "preceded" if a0 < len(words) else "followed"
            out.append(Edit(index, f"is {side} by {ours} at {where}, which the transcript "
                                   f"lacks (the grammar that allows one edit of the "
                                   f"transcript added it)"))
    return out
