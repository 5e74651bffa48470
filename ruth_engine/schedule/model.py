"""The animation schedule as plain frozen data (saved as JSON: docs/schedule-format.md).

Times are seconds from the start of the audio; ``word`` fields index ``Schedule.words``.
"""

from __future__ import annotations

from dataclasses import dataclass

FORMAT = "ruth-schedule"
VERSION = 1


@dataclass(frozen=True)
class Word:
    text: str
    start: float
    end: float
    attrs: tuple[tuple[str, str | None], ...]  # the markup attributes, in order; None = bare tag

    def attr(self, name: str) -> str | None:
        return dict(self.attrs).get(name)


@dataclass(frozen=True)
class Syllable:
    word: int
    start: float
    end: float
    stress: int  # 0 or 1
    accent: str | None  # ToBI pitch accent on this syllable
    vowel_mid: float


@dataclass(frozen=True)
class Phone:
    phone: str  # Festival radio phone set; "pau" for silence
    start: float
    end: float
    word: int | None  # None for pauses


@dataclass(frozen=True)
class Tone:
    label: str  # a pitch accent or an edge tone
    time: float
    word: int


@dataclass(frozen=True)
class Phrase:
    start: float
    end: float
    first_word: int
    last_word: int
    register: str  # Figure 7's pitch range; "H" when the markup gives none


@dataclass(frozen=True)
class Viseme:
    viseme: str  # a class of ruth_engine/data/visemes.toml
    phone: str  # the phone it shows (a diphthong gives two visemes)
    start: float
    end: float


@dataclass(frozen=True)
class Action:
    """A facial action on a template: 0 at ``start``, rising to ``intensity`` at
    ``peak_start``, held to ``peak_end``, back to 0 at ``end`` (ramp shape from ``shape``)."""

    channel: str  # brow | smile | jog | blink
    label: str  # as in the markup: "1+2", "D*", "blink", ...
    kind: str  # underliner | baton | blink
    start: float
    peak_start: float
    peak_end: float
    end: float
    intensity: float  # 0..1
    first_word: int
    last_word: int
    shape: str = "smooth"  # "linear" or "smooth" (smoothstep ramps)


@dataclass(frozen=True)
class CodedAction:
    """A facial action as the coder set it on a tier: the record, never retimed.

    An underliner is its interval (``start``, ``end``; ``peak`` None); a baton or a blink
    is its point (``peak``; ``start`` and ``end`` None). ``label`` is the tier's label as
    written (a baton's keeps its ``*``).
    """

    channel: str  # brow | smile | jog | blink
    label: str
    kind: str  # underliner | baton | blink
    tier: str  # the tier it was read from
    start: float | None
    peak: float | None
    end: float | None


@dataclass(frozen=True)
class Schedule:
    audio: str  # the audio file, relative to the schedule file
    duration: float
    words: tuple[Word, ...]
    syllables: tuple[Syllable, ...]
    phones: tuple[Phone, ...]
    tones: tuple[Tone, ...]
    phrases: tuple[Phrase, ...]
    visemes: tuple[Viseme, ...]
    actions: tuple[Action, ...]
    voice: str | None = None  # the Festival voice, or None for recorded speech
    coded: tuple[CodedAction, ...] = ()  # the coder's actions, where it came from a coding
