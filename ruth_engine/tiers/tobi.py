"""The ToBI inventory as coders write it, and what RUTH animates for each label.

RUTH animates the tones Festival's rules realise (``ruth_engine.vocab``: ``ACCENTS``,
``TONES``). Coders write more (the MAE_ToBI guidelines, Beckman & Ayers Elam 1997):
uncertainty marks (``*?``, ``X*?``, ``X*``, ``-?``, ``X%?``, a ``?`` after a tone),
markers that are not tones (``HiF0``, ``%r``, ``<``, ``>``), older accents (``H+L*``,
``H*+L``), a boundary tone written apart from its phrase accent (``L%``), break indices
with diacritics (``4p``, ``3-``). Every such label is kept on its tier as written; this
module says what RUTH animates instead (:class:`ToneReading`), never refuses one.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ruth_engine.vocab import ACCENTS, BOUNDARY_TONES, INITIAL_TONES, PHRASE_ACCENTS, TONES

# The accent RUTH animates where the coding says "an accent, type unknown".
UNKNOWN_ACCENT = "H*"
UNKNOWN_PHRASE_ACCENT = "L-"
UNKNOWN_BOUNDARY = "L-L%"

# Labels of the tones tier that are not tones: kept, never animated.
MARKERS: dict[str, str] = {
    "HiF0": "the highest F0 of the intermediate phrase",
    "%r": "the start of a pitch-range reset",
    "<": "an F0 peak later than the accented syllable",
    ">": "an F0 peak earlier than the accented syllable",
}
# Uncertainty labels of MAE_ToBI and the tone RUTH animates for each.
UNCERTAIN: dict[str, tuple[str, str]] = {
    "*": (UNKNOWN_ACCENT, "an accent of unknown type"),
    "X*": (UNKNOWN_ACCENT, "an accent of uncertain type"),
    "*?": (UNKNOWN_ACCENT, "uncertain whether this syllable is accented"),
    "X*?": (UNKNOWN_ACCENT, "uncertain whether accented, and of what type"),
    "-?": (UNKNOWN_PHRASE_ACCENT, "uncertain whether an intermediate phrase ends here"),
    "X-?": (UNKNOWN_PHRASE_ACCENT, "a phrase accent of uncertain type"),
    "%?": (UNKNOWN_BOUNDARY, "uncertain whether an intonation phrase ends here"),
    "X%?": (UNKNOWN_BOUNDARY, "a boundary tone of uncertain type"),
}
# Boundary tones written without their phrase accent; joined with a phrase accent on the
# same word (L- then L% gives L-L%), else taken with the phrase accent of the same height.
LONE_BOUNDARIES: dict[str, str] = {"L%": "L-L%", "H%": "H-H%"}
# The tones-tier vocabulary a coder picks from (ELAN's controlled vocabulary).
TOBI_TONES: tuple[tuple[str, str], ...] = (
    tuple((a, "pitch accent") for a in ACCENTS)
    + tuple((t, "phrase accent") for t in PHRASE_ACCENTS)
    + tuple((t, "phrase accent and boundary tone") for t in BOUNDARY_TONES)
    + tuple((t, "initial boundary tone") for t in INITIAL_TONES)
    + (("!H-H%", "phrase accent and boundary tone"), ("L%", "boundary tone"),
       ("H%", "boundary tone"), ("H+L*", "pitch accent (original ToBI)"),
       ("H*+L", "pitch accent (original ToBI)"))
    + tuple((k, v[1]) for k, v in UNCERTAIN.items())
    + tuple(MARKERS.items()))
# Break indices 0-4, with "-" (uncertain: between this and the next lower) or "p"
# (a hesitation pause), as the ToBI guidelines write them.
BREAK_RE = re.compile(r"[0-4](?:-|p|\?)?|\?")
BREAK_INDICES: tuple[tuple[str, str], ...] = (
    ("0", "clitic group"), ("1", "word boundary"), ("2", "mismatch of break and tone"),
    ("3", "intermediate phrase"), ("4", "intonation phrase"),
    ("1-", "uncertain between 0 and 1"), ("2-", "uncertain between 1 and 2"),
    ("3-", "uncertain between 2 and 3"), ("4-", "uncertain between 3 and 4"),
    ("1p", "hesitation pause"), ("2p", "hesitation pause"), ("3p", "hesitation pause"),
    ("4p", "hesitation pause"))


@dataclass(frozen=True)
class ToneReading:
    """One label of the tones tier: what it is, and what RUTH animates for it.

    ``animated`` is a tone of ``vocab.ACCENTS + vocab.TONES``, or None (not animated);
    ``note`` says what RUTH does where that is not the label as written (else "")."""

    label: str
    kind: str  # "accent", "edge" (phrase accent / boundary tone), "initial", "marker", "unknown"
    animated: str | None
    note: str = ""


def read_tone(label: str) -> ToneReading:
    """What RUTH makes of one label of the tones tier (never raises)."""
    if label in ACCENTS:
        return ToneReading(label, "accent", label)
    if label in INITIAL_TONES:
        return ToneReading(label, "initial", label)
    if label in TONES:
        return ToneReading(label, "edge", label)
    if label in MARKERS:
        return ToneReading(label, "marker", None, f"{label!r} marks {MARKERS[label]}; RUTH "
                           "does not animate it (kept on the tier)")
    if label in UNCERTAIN:
        tone, what = UNCERTAIN[label]
        return _instead(label, tone, f"{what}: RUTH animates {tone}")
    if label in LONE_BOUNDARIES:
        return _instead(label, LONE_BOUNDARIES[label], "a boundary tone without its phrase "
                        f"accent: RUTH animates {LONE_BOUNDARIES[label]} (or joins it to a "
                        "phrase accent on the same word)")
    if label.endswith("?") and len(label) > 1:
        base = read_tone(label[:-1])
        if base.animated is not None:
            return ToneReading(label, base.kind, base.animated,
                               f"uncertain ({label!r}): RUTH animates {base.animated}")
    if label.startswith("!H-") and label.endswith("%") and label[1:] in BOUNDARY_TONES:
        return _instead(label, label[1:], f"Festival's rules have no {label}: RUTH "
                        f"animates {label[1:]}")
    if "*" in label:
        tone = "L*" if re.search(r"L\*", label) else UNKNOWN_ACCENT
        return _instead(label, tone, f"Festival's rules have no {label}: RUTH animates {tone}")
    return ToneReading(label, "unknown", None, f"{label!r} is not a ToBI label RUTH knows; "
                       "it is not animated (kept on the tier)")


def _instead(label: str, tone: str, note: str) -> ToneReading:
    kind = "accent" if tone in ACCENTS else "initial" if tone in INITIAL_TONES else "edge"
    return ToneReading(label, kind, tone, note)


def join_edges(first: str, second: str) -> str | None:
    """A phrase accent and a boundary tone on one word as one tone (``L-`` + ``L%`` ->
    ``L-L%``), or None if they do not make one RUTH animates."""
    joined = first + second[-2:] if first in PHRASE_ACCENTS and second.endswith("%") else None
    return joined if joined in BOUNDARY_TONES else None


def is_break_index(label: str) -> bool:
    """A ToBI break index: 0-4, optionally with ``-`` (uncertain) or ``p`` (hesitation)."""
    return BREAK_RE.fullmatch(label.strip()) is not None
