"""Would a small edit of the transcript fit the recording better? The check for short words.

The phone loop (:mod:`.fit`) judges a word by its own frames; a dropped, added or changed
function word ("the" for "a", "north wind" for "the north wind") changes a few 10 ms frames
of a reduced vowel, which the loop cannot tell from the model's noise. So the transcript is
also decoded through a grammar that allows, at every place, small edits of it:

- any word of the transcript left out,
- a short function word (:data:`INSERTABLE`) added before or after any word,
- a function word replaced by another of its class (:data:`CLASSES`: articles,
  pronouns, prepositions, conjunctions, auxiliaries).

Every edit costs a probability in the grammar (against 1 for the transcript's own word), so
the decoder takes one only where the audio is explained far better by it. Two strengths:

- **heard** (``heard_penalty``, 1e-12): an edit the grammar takes at this milder cost stands
  only where the free phone loop (:mod:`.loop`, the same audio with no transcript)
  corroborates it: a word the edit brings in (added, or in place of the transcript's) lies
  inside the recording (not in the padding of :func:`.sphinx.pcm_of`) and the loop heard,
  within 20 ms of its span, one of its phones (any vowel for a word with the reduced vowel
  AH). A word left out needs no corroboration. Without it a mild cost lets the grammar
  explain a breath, a pause or a linking sound by a function word ("mary" preceded by
  "is"; "then at leisure"), which the loop does not hear as that word.
- **taken** (``penalty``, 1e-25): where the milder grammar's edits were not corroborated
  (or the loop could not be decoded), the grammar is decoded again at this cost, and any
  edit it takes stands.

Where an edit stands, the word is named as not fitting: "word 3 'the' at 0.63-0.72 s
sounds like 'a' at 0.64-0.72 s, not 'the' (...)". The costs were calibrated on right and
wrong transcripts (``benchmarks/align_fit.py``, docs/alignment.md).
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from ruth_engine.align.sphinx import (SAMPLE_RATE_HZ, Said, SphinxAlignment, decode_grammar,
                                      pronunciations)

DEFAULT_PENALTY = 1e-25
HEARD_PENALTY = 1e-12  # an edit at this cost stands where the phone loop heard it
HEARD_MARGIN_S = 0.02  # the loop's phones this close to an added word's span count
REDUCED = "AH"  # the reduced vowel: any vowel of the loop corroborates it
VOWELS = frozenset("AA AE AH AO AW AY EH ER EY IH IY OW OY UH UW".split())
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
    heard: tuple[Said, ...] = ()  # the words the edit brings in (none for a word left out)


def transcript_edits(samples: npt.NDArray[np.float32], words: Sequence[str],
                     pronounce: Callable[[list[str]], dict[str, str]],
                     penalty: float = DEFAULT_PENALTY, loop: SphinxAlignment | None = None,
                     heard_penalty: float | None = HEARD_PENALTY) -> list[Edit]:
    """The edits of ``words`` that the recording (16 kHz) supports; [] where none (or where
    the grammar found no path: then the phone loop's check stands alone). ``loop``: the
    phone loop's alignment of the same audio, which corroborates the edits taken at
    ``heard_penalty`` (None: only the edits taken at ``penalty``)."""
    if heard_penalty is not None and loop is not None:
        said = decode_grammar(samples, len(words), _grammar(words, heard_penalty), pronounce)
        if said is not None:
            found = _differences(list(words), said)
            if not found:
                return []
            duration = len(samples) / SAMPLE_RATE_HZ
            spoken = pronunciations(sorted({w.word for e in found for w in e.heard}), pronounce)
            heard = [replace(e, message=f"{e.message}; the free phone loop heard {why} there")
                     if why else e
                     for e in found if (why := _corroborated(e, loop, spoken, duration))
                     is not None]
            if heard:
                return heard
    said = decode_grammar(samples, len(words), _grammar(words, penalty), pronounce)
    return [] if not said else _differences(list(words), said)


def _grammar(words: Sequence[str],
             penalty: float) -> list[tuple[int, int, float] | tuple[int, int, float, str]]:
    n = len(words)
    keep = 1.0 - penalty
    transitions: list[tuple[int, int, float] | tuple[int, int, float, str]] = []
    for i, w in enumerate(words):
        transitions.append((i, i + 1, keep, w))
        transitions.append((i, i + 1, penalty))  # left out
        transitions += [(i, i + 1, penalty, a) for a in alternatives(w)]
    for i in range(n + 1):
        transitions += [(i, i, penalty, f) for f in INSERTABLE]
    return transitions


def _corroborated(edit: Edit, loop: SphinxAlignment, spoken: dict[str, set[str]],
                  duration: float) -> str | None:
    """What the phone loop heard of a word the edit brings in ("'dh'"); None where nothing
    ("" for a word left out, which needs no corroboration)."""
    if not edit.heard:
        return ""
    for said in edit.heard:
        if said.start <= 0.0 or said.end >= duration:  # begins or ends in the padding
            continue
        near = [p.phone.upper() for p in loop.phones if p.word is not None
                and p.end > said.start - HEARD_MARGIN_S and p.start < said.end + HEARD_MARGIN_S]
        phones = spoken.get(said.word, set())
        match = [p for p in near if p in phones] or (
            [p for p in near if p in VOWELS] if REDUCED in phones else [])
        if match:
            return " ".join(repr(p.lower()) for p in dict.fromkeys(match))
    return None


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
                                f"that allows one edit of the transcript took that one)",
                            tuple(said[b0:b1])))
        elif op == "delete":
            out += [Edit(k, "is not heard (the grammar that allows one edit of the "
                            "transcript left it out)") for k in range(a0, a1)]
        else:  # insert
            where = f"{said[b0].start:.2f}-{said[b1 - 1].end:.2f} s"
            index = min(a0, len(words) - 1)
            side = "preceded" if a0 < len(words) else "followed"
            out.append(Edit(index, f"is {side} by {ours} at {where}, which the transcript "
                                   f"lacks (the grammar that allows one edit of the "
                                   f"transcript added it)", tuple(said[b0:b1])))
    return out
