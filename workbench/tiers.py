"""The read-only tiers shown under the waveform, taken from a schedule (Qt-free).

Interval tiers hold ``Interval(start, end, label)``; point tiers ``Point(time, label)``;
action tiers also keep the template's envelope (start, peak start, peak end, end).
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from ruth_engine.schedule.model import Action, Schedule, Word


class TierKind(Enum):
    INTERVAL = "interval"
    POINT = "point"
    ACTION = "action"


@dataclass(frozen=True)
class Interval:
    start: float
    end: float
    label: str


@dataclass(frozen=True)
class Point:
    time: float
    label: str


@dataclass(frozen=True)
class Envelope:
    """An action: 0 at ``start``, ``intensity`` from ``peak_start`` to ``peak_end``, 0 at ``end``."""

    start: float
    peak_start: float
    peak_end: float
    end: float
    intensity: float
    label: str


@dataclass(frozen=True)
class Tier:
    name: str
    kind: TierKind
    items: tuple[Interval | Point | Envelope, ...]


ACTION_CHANNELS = ("brow", "smile", "jog", "blink")
TIER_NAMES = ("words", "tones", "breaks", "register") + ACTION_CHANNELS


def schedule_tiers(schedule: Schedule) -> tuple[Tier, ...]:
    """Words, ToBI tones, break indices, register, then one tier per action channel."""
    return (
        Tier("words", TierKind.INTERVAL, tuple(Interval(w.start, w.end, w.text)
                                               for w in schedule.words)),
        Tier("tones", TierKind.POINT, tuple(Point(t.time, t.label) for t in schedule.tones)),
        Tier("breaks", TierKind.POINT, tuple(Point(w.end, break_index(w))
                                             for w in schedule.words)),
        Tier("register", TierKind.INTERVAL, tuple(Interval(p.start, p.end, p.register)
                                                  for p in schedule.phrases)),
    ) + tuple(Tier(c, TierKind.ACTION, _envelopes(schedule.actions, c)) for c in ACTION_CHANNELS)


def break_index(word: Word) -> str:
    """ToBI break after a word: 4 after an intonational phrase (a ``%`` tone), 3 after an
    intermediate phrase (a phrase accent alone), 1 otherwise (an initial ``%H`` closes
    nothing)."""
    tone = word.attr("tone") or ""
    return "4" if tone.endswith("%") else "3" if tone.endswith("-") else "1"


def _envelopes(actions: tuple[Action, ...], channel: str) -> tuple[Envelope, ...]:
    return tuple(Envelope(a.start, a.peak_start, a.peak_end, a.end, a.intensity, a.label)
                 for a in actions if a.channel == channel)


def empty_tiers() -> tuple[Tier, ...]:
    """The same rows with nothing on them, shown before anything is loaded."""
    kinds = {"words": TierKind.INTERVAL, "register": TierKind.INTERVAL,
             "tones": TierKind.POINT, "breaks": TierKind.POINT}
    return tuple(Tier(n, kinds.get(n, TierKind.ACTION), ()) for n in TIER_NAMES)
