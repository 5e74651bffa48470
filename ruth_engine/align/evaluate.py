"""Alignment accuracy against reference phone labels (tests and benchmarks/align.py).

Reference and aligned phones are paired by a minimal edit of their label sequences;
each reference boundary (between two reference intervals, pauses included) is compared
with the start of the aligned phone paired with the interval after it, else the end of
the one paired with the interval before it; unpaired boundaries are not counted.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from ruth_engine.align.syllables import edit_pairs
from ruth_engine.timed import TimedPhone

Segment = tuple[float, float, str]  # start, end, label

# The praatio example files label phones in ARPAbet (bobby), IPA (mary), SAMPA (damon).
REFERENCE_LABELS = {
    "ə": "ah", "θ": "dh", "œ": "ae", "i": "iy", "o": "ow",
    "@": "ah", "eI": "ey", "aI": "ay", "D": "dh", "V": "ah", "A": "aa", "PT": "p",
}


def normalise(label: str) -> str:
    if label not in REFERENCE_LABELS and not label.isascii():
        from ruth_engine.align.praat import arpabet

        label = arpabet(label)  # other IPA labels (parselmouth's north wind recording)
    name = REFERENCE_LABELS.get(label, label).rstrip("012").lower()
    return "pau" if name in ("", "sil", "sp") else name


def read_reference(path: str | Path, tier: str) -> list[Segment]:
    """The intervals of one interval tier of a TextGrid, read by Praat itself."""
    import parselmouth
    from parselmouth.praat import call

    grid = parselmouth.read(str(path))
    for t in range(1, int(call(grid, "Get number of tiers")) + 1):
        if call(grid, "Get tier name", t) == tier:
            n = int(call(grid, "Get number of intervals", t))
            return [(float(call(grid, "Get start time of interval", t, i)),
                     float(call(grid, "Get end time of interval", t, i)),
                     str(call(grid, "Get label of interval", t, i))) for i in range(1, n + 1)]
    raise ValueError(f"{path}: no tier {tier!r}")


def boundary_errors(reference: Sequence[Segment], phones: Sequence[TimedPhone]) -> list[float]:
    """Absolute boundary errors in seconds, one per paired reference boundary."""
    hyp = [(p.start, p.end, p.phone) for p in phones]
    pairs = _pairs([normalise(r[2]) for r in reference], [normalise(h[2]) for h in hyp])
    errors = []
    for i in range(1, len(reference)):
        if i in pairs:
            errors.append(abs(reference[i][0] - hyp[pairs[i]][0]))
        elif i - 1 in pairs:
            errors.append(abs(reference[i][0] - hyp[pairs[i - 1]][1]))
    return errors


def _pairs(a: list[str], b: list[str]) -> dict[int, int]:
    return edit_pairs(a, b)
