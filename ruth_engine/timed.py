"""The timed utterance: what speech synthesis and recorded-speech alignment both yield.

Times are float seconds from the start of the audio. The hierarchy word -> syllable ->
phone is kept by indices (as Festival's relations, but typed), so the schedule can be
derived the same way whichever source the timing came from.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class TimedWord:
    text: str
    start: float
    end: float
    break_index: int  # ToBI break index after the word: 1 word, 3 intermediate, 4 intonation phrase


@dataclass(frozen=True)
class TimedSyllable:
    word: int  # index into TimedUtterance.words
    start: float
    end: float
    stress: int  # lexical stress: 0 none, 1 primary (Festival's CMU lexicon gives 0/1)
    accent: str | None  # ToBI pitch accent realised on this syllable
    vowel_start: float  # the syllable's (first) vowel; start..end of the syllable if none
    vowel_end: float

    @property
    def vowel_mid(self) -> float:
        return round(0.5 * (self.vowel_start + self.vowel_end), 9)


@dataclass(frozen=True)
class TimedPhone:
    phone: str  # Festival radio phone set (CMU ARPAbet, lower case); "pau" for silence
    start: float
    end: float
    syllable: int | None  # index into TimedUtterance.syllables; None for pauses
    word: int | None  # index into TimedUtterance.words; None for pauses


@dataclass(frozen=True)
class ToneEvent:
    """A ToBI pitch accent or edge tone, attached to the syllable it was realised on."""

    label: str
    syllable: int  # index into TimedUtterance.syllables
    time: float  # accents: the vowel midpoint; edge tones: the end of the syllable


@dataclass(frozen=True)
class F0Target:
    time: float
    f0_hz: float


@dataclass(frozen=True)
class TimedUtterance:
    words: tuple[TimedWord, ...]
    syllables: tuple[TimedSyllable, ...]
    phones: tuple[TimedPhone, ...]
    events: tuple[ToneEvent, ...]
    targets: tuple[F0Target, ...]  # the rule-based F0 targets, in time order
    duration: float  # of the audio, seconds
    dropped_targets: tuple[F0Target, ...] = ()  # out-of-order targets Festival's rules made

    def syllables_of(self, word_index: int) -> list[int]:
        """Indices of the syllables of one word, in time order."""
        return [i for i, s in enumerate(self.syllables) if s.word == word_index]

    def accented_syllable(self, word_index: int) -> int | None:
        """The syllable that carries the word's pitch accent, or None."""
        for i in self.syllables_of(word_index):
            if self.syllables[i].accent is not None:
                return i
        return None

    def stressed_syllable(self, word_index: int) -> int | None:
        """The accented syllable, else the first with primary stress, else the first."""
        accented = self.accented_syllable(word_index)
        if accented is not None:
            return accented
        indices = self.syllables_of(word_index)
        for i in indices:
            if self.syllables[i].stress == 1:
                return i
        return indices[0] if indices else None
