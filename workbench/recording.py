"""Recording mode: a recording and its annotations (Qt-free).

The recording is read, its pitch tracked and its words aligned once (on the loader
thread); each later version of the markup only has its prosody laid on the aligned
utterance again (``with_prosody``) and its schedule derived, which takes milliseconds: an
edit never touches the audio nor aligns again, unless it changes the words themselves.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ruth_engine.align.prosody import with_prosody
from ruth_engine.align.text import with_pause_tones
from ruth_engine.audio import read_audio
from ruth_engine.batch import ANNOTATION_SUFFIXES, AUDIO_SUFFIXES, read_annotation
from ruth_engine.markup.model import Markup
from ruth_engine.schedule.derive import derive_schedule
from ruth_engine.tiers.model import Interval, TierSet
from ruth_engine.timed import TimedUtterance
from workbench.document import Loaded
from workbench.loader import Job
from workbench.sampled import Sampled, pitch_track

# align_markup(samples, rate, markup, source=...) -> TimedUtterance; tests pass a fake
Aligner = Callable[..., TimedUtterance]


def is_recording(path: Path) -> bool:
    return path.suffix.lower() in AUDIO_SUFFIXES


def transcript_beside(audio: Path) -> Path | None:
    """The annotation with the recording's name (.ruth, .eaf, .TextGrid, .txt), best first."""
    for suffix in ANNOTATION_SUFFIXES:
        for candidate in audio.parent.glob(audio.stem + ".*"):
            if candidate.suffix.lower() == suffix:
                return candidate
    return None


def read_transcript(path: Path) -> tuple[Markup, bool]:
    """The markup of a transcript file, and whether it was plain text (no prosody)."""
    return read_annotation(path)


def _default_aligner(samples: npt.NDArray[np.float32], rate: int, markup: Markup,
                     source: str = "<audio>") -> TimedUtterance:
    from ruth_engine.align import align_markup

    return align_markup(samples, rate, markup, source=source)


@dataclass(frozen=True)
class _Audio:
    samples: npt.NDArray[np.float32]  # (n_samples,) mono
    rate_hz: int
    pitch: Sampled


class RecordingSource:
    """One recording; its audio and its alignment are kept between jobs (under a lock:
    jobs run on the loader thread)."""

    def __init__(self, path: Path, aligner: Aligner | None = None) -> None:
        self.path = path
        self._aligner = aligner or _default_aligner
        self._lock = threading.Lock()
        self._audio: _Audio | None = None
        self._aligned: tuple[tuple[str, ...], TimedUtterance] | None = None
        self.alignments = 0  # how many times the words were aligned (tests, status)

    def job(self, markup: Markup, plain: bool = False, coded: TierSet | None = None) -> Job:
        """The loader job: the recording with ``markup``'s schedule. ``plain``: the markup
        is a bare transcript, phrased by the pauses found. ``coded``: the coder's tiers,
        whose word and phone times the schedule takes (the aligner's only fill in what
        they do not time)."""
        return lambda: self.load(markup, plain, coded)

    def load(self, markup: Markup, plain: bool = False, coded: TierSet | None = None) -> Loaded:
        with self._lock:
            audio = self._read()
            aligned = self._align(markup, audio)
        if coded is not None:
            aligned = retimed(aligned, coded)
        if plain:
            markup = with_pause_tones(markup, aligned)
        schedule = derive_schedule(markup, with_prosody(markup, aligned), self.path.name)
        return Loaded(schedule, audio.samples, audio.rate_hz, audio.pitch, markup)

    def _read(self) -> _Audio:
        if self._audio is None:
            samples, rate = read_audio(self.path)
            self._audio = _Audio(samples, rate, pitch_track(samples, rate))
        return self._audio

    def _align(self, markup: Markup, audio: _Audio) -> TimedUtterance:
        words = tuple(w.text for w in markup.words)
        if self._aligned is None or self._aligned[0] != words:
            utterance = self._aligner(audio.samples, audio.rate_hz, markup,
                                      source=self.path.name)
            self._aligned = (words, utterance)
            self.alignments += 1
        return self._aligned[1]

    @property
    def aligned(self) -> TimedUtterance | None:
        return self._aligned[1] if self._aligned is not None else None


# -- the coder's times ---------------------------------------------------------------------

def retimed(utterance: TimedUtterance, coded: TierSet) -> TimedUtterance:
    """``utterance`` (the aligner's) on the coder's times: each word exactly where the
    ``words`` tier has it, each phone where the ``phones`` tier has it when that word's
    phones are the same, else spread proportionally inside the coded word; pauses follow
    the words around them. The utterance unchanged when the words are not the same."""
    words_tier, phones_tier = coded.interval_tier("words"), coded.interval_tier("phones")
    if words_tier is None or [w.label for w in words_tier.items] != \
            [w.text for w in utterance.words]:
        return utterance
    coded_words = words_tier.items
    coded_phones = phones_tier.items if phones_tier is not None else ()
    maps = [_word_map(utterance, k, word, coded_phones) for k, word in enumerate(coded_words)]
    between = _Map([(0.0, 0.0), (utterance.duration, max(utterance.duration, coded.xmax))]
                   + [(u.start, c.start) for u, c in zip(utterance.words, coded_words)]
                   + [(u.end, c.end) for u, c in zip(utterance.words, coded_words)])

    def at(t: float, word: int | None) -> float:
        return maps[word](t) if word is not None else between(t)

    words = tuple(replace(u, start=c.start, end=c.end) for u, c in zip(utterance.words,
                                                                      coded_words))
    phones = tuple(replace(p, start=at(p.start, p.word), end=at(p.end, p.word))
                   for p in utterance.phones)
    syllables = tuple(replace(s, start=at(s.start, s.word), end=at(s.end, s.word),
                              vowel_start=at(s.vowel_start, s.word),
                              vowel_end=at(s.vowel_end, s.word)) for s in utterance.syllables)
    events = tuple(replace(e, time=at(e.time, utterance.syllables[e.syllable].word))
                   for e in utterance.events)
    targets = tuple(replace(t, time=between(t.time)) for t in utterance.targets)
    return replace(utterance, words=words, phones=phones, syllables=syllables, events=events,
                   targets=tuple(sorted(targets, key=lambda t: t.time)))


def _word_map(utterance: TimedUtterance, k: int, word: Interval,
              coded_phones: Sequence[Interval]) -> _Map:
    u = utterance.words[k]
    mine = [p for p in utterance.phones if p.word == k]
    inside = [p for p in coded_phones if word.start <= p.start and p.end <= word.end]
    pairs = [(u.start, word.start), (u.end, word.end)]
    if [p.phone.lower() for p in mine] == [p.label.lower().rstrip("012") for p in inside]:
        pairs += [(p.start, c.start) for p, c in zip(mine, inside)]
        pairs += [(p.end, c.end) for p, c in zip(mine, inside)]
    return _Map(pairs)


class _Map:
    """A monotone piecewise-linear map of times through the given (from, to) anchors;
    exact at each anchor."""

    def __init__(self, pairs: list[tuple[float, float]]) -> None:
        merged: dict[float, float] = {}
        for x, y in sorted(pairs):
            merged.setdefault(x, y)
        self.xs = list(merged)
        self.ys = [merged[x] for x in self.xs]

    def __call__(self, t: float) -> float:
        xs, ys = self.xs, self.ys
        if len(xs) == 1 or t <= xs[0]:
            return ys[0] + (t - xs[0])
        if t >= xs[-1]:
            return ys[-1] + (t - xs[-1])
        for k in range(1, len(xs)):
            if t <= xs[k]:
                if t == xs[k]:
                    return ys[k]
                a, b = xs[k - 1], xs[k]
                return ys[k - 1] + (t - a) / (b - a) * (ys[k] - ys[k - 1])
        return ys[-1]
