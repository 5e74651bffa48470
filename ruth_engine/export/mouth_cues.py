"""Schedule -> Rhubarb Lip Sync's mouth cues (JSON or TSV): shapes A-H and X from the visemes.

Rhubarb's shapes: A closed (p b m), B slightly open (most consonants, "ee"), C open (eh, ae),
D wide open (aa), E slightly rounded (ao, er), F puckered (uw, ow, w), G teeth on lip (f v),
H tongue up (l), X idle (silence). The cues follow the schedule's visemes (the audio's timing,
without the face's 30 ms lead), neighbours with the same shape merged, and tile the speech
from 0 to its duration with no gaps. Every p, b, m keeps its own A cue however short.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

from ruth_engine.export.errors import ExportError
from ruth_engine.schedule.model import Schedule, Viseme

# RUTH viseme class -> Rhubarb shape; then the phones Rhubarb tells apart inside a class.
SHAPES: Mapping[str, str] = MappingProxyType({
    "sil": "X", "PP": "A", "FF": "G", "TH": "B", "DD": "B", "kk": "B", "CH": "B", "SS": "B",
    "nn": "B", "RR": "E", "aa": "D", "E": "C", "ih": "B", "oh": "E", "ou": "F",
})
PHONE_SHAPES: Mapping[str, str] = MappingProxyType({
    "l": "H", "el": "H", "ae": "C", "ah": "C", "ax": "C",
})
DECIMALS = 3  # Rhubarb writes 2; 3 keeps a 5 ms closure from rounding away


@dataclass(frozen=True)
class Cue:
    start: float
    end: float
    value: str  # A-H or X


def shape_of(viseme: Viseme) -> str:
    if viseme.phone in PHONE_SHAPES:
        return PHONE_SHAPES[viseme.phone]
    if viseme.viseme not in SHAPES:
        raise ExportError(f"viseme {viseme.viseme!r} has no Rhubarb mouth shape; "
                          f"expected one of {', '.join(SHAPES)}")
    return SHAPES[viseme.viseme]


def mouth_cues(schedule: Schedule) -> list[Cue]:
    """Cues tiling [0, duration]: X where no viseme lies, equal neighbours merged."""
    cues: list[Cue] = []
    at = 0.0
    for v in schedule.visemes:
        start, end = max(v.start, at), min(v.end, schedule.duration)
        if end <= start:
            continue
        if start > at:
            _append(cues, Cue(at, start, "X"))
        _append(cues, Cue(start, end, shape_of(v)))
        at = end
    if at < schedule.duration or not cues:
        _append(cues, Cue(at, max(schedule.duration, at), "X"))
    return cues


def _append(cues: list[Cue], cue: Cue) -> None:
    if cues and cues[-1].value == cue.value and cue.value != "A":
        cues[-1] = Cue(cues[-1].start, cue.end, cue.value)
    else:
        cues.append(cue)


def _round(t: float) -> float:
    return round(t, DECIMALS)


def export_json(schedule: Schedule, sound_file: str | None = None) -> bytes:
    doc = {"metadata": {"soundFile": sound_file if sound_file is not None else schedule.audio,
                        "duration": _round(schedule.duration)},
           "mouthCues": [{"start": _round(c.start), "end": _round(c.end), "value": c.value}
                         for c in mouth_cues(schedule)]}
    return (json.dumps(doc, indent=2) + "\n").encode("utf-8")


def export_tsv(schedule: Schedule) -> bytes:
    """Rhubarb's TSV: ``start<TAB>shape`` per cue, then the end of the last cue with X."""
    cues = mouth_cues(schedule)
    lines = [f"{c.start:.{DECIMALS}f}\t{c.value}" for c in cues]
    lines.append(f"{cues[-1].end:.{DECIMALS}f}\tX")
    return ("\n".join(lines) + "\n").encode("utf-8")
