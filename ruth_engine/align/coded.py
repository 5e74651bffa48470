"""A recording timed by its coding: the coder's word (and phone) times are kept, only what
has no times is aligned (docs/alignment.md, "A coded recording").

- A word interval with one word in it is *timed*: its start and end are the coder's and
  stay so, to the sample. An interval holding several words (a transcript not yet split,
  as ``ruth template --spread one`` leaves it) is *untimed*: its words are aligned inside it.
- With a phone tier whose phones all lie inside timed words and are phones RUTH knows
  (ARPAbet, with or without stress digits), those phones are the utterance's: nothing is
  aligned, Festival's lexicon only gives the syllables and their stress.
- Otherwise pocketsphinx aligns the whole transcript, and its times are mapped onto the
  coding: each timed word's syllables and phones are stretched linearly from the aligner's
  word to the coder's; untimed words and pauses in between keep the aligner's times,
  mapped linearly between the coded words around them.
- When every word is timed, the aligner only places the phones inside them: it runs
  without its fit check (``force``), so a coding whose transcript the aligner would refuse
  (an accent the model fits badly, words relabelled) is still timed by its coder; should
  the aligner fail all the same, each word's phones (Festival's lexicon) are spread evenly
  inside it (``how == "spread"``). Words without times are aligned with the fit check.
- ``realign=True`` aligns everything and keeps no coded word or phone time.

Tone points and action tiers are never moved: they are the coding (ruth_engine.tiers.keep).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from ruth_engine.align.errors import AlignmentError
from ruth_engine.markup.model import Markup
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.tiers.convert import (PHONE_TIER_NAMES, Coding, CodingNote, is_silence,
                                       read_coding, spoken_items, words_tier)
from ruth_engine.tiers.errors import TierError
from ruth_engine.tiers.model import Interval, IntervalTier, TierSet
from ruth_engine.timed import TimedPhone, TimedSyllable, TimedUtterance, TimedWord

PHONES = "phones"
SILENCES = frozenset({"", "sil", "sp", "spn", "pau", "<p:>", "#", "_"})

# align_markup(samples, rate, markup, festival=..., source=...) -> TimedUtterance; called
# with force=True as well (no fit check) when every word of the coding is timed
Aligner = Callable[..., TimedUtterance]


@dataclass(frozen=True)
class CodedTiming:
    """The recording timed by its coding."""

    tiers: TierSet  # the coding, with the times it lacked filled in (see align_coding)
    coding: Coding  # the markup read from it, with its notes
    utterance: TimedUtterance  # the prosody of the markup laid on it
    how: str  # "coded" (nothing aligned), "aligned+kept", "spread" or "realigned"
    aligned_words: tuple[int, ...]  # the words whose times come from the aligner

    @property
    def markup(self) -> Markup:
        return self.coding.markup

    @property
    def notes(self) -> tuple[CodingNote, ...]:
        return self.coding.notes


def align_coding(samples: npt.NDArray[np.float32], rate: int, tierset: TierSet, *,
                 words: str | None = None, realign: bool = False,
                 festival: FestivalProcess | None = None, source: str = "<coding>",
                 aligner: Aligner | None = None) -> CodedTiming:
    """Time the recording by its coding (module docstring).

    Returns the coding with what had no times timed: the words tier with each untimed
    interval split into its aligned words, and (if the coding had none) a ``phones`` tier
    of the aligned phones; every other tier, time and label as it was.
    """
    from ruth_engine.align.prosody import with_prosody

    try:
        chosen = words_tier(tierset, words)
    except TierError as exc:
        raise AlignmentError(f"{source}: {exc}") from exc
    # silence marks on the words tier are pauses, kept as coded (realigned: the aligner's)
    silences = () if realign else tuple(i for i in chosen.items if is_silence(i.label))
    expanded, timed, spans = _split_untimed(replace(chosen, items=spoken_items(chosen)))
    tiers = tierset.with_tier(expanded)
    coding = read_coding(tiers, chosen.name)
    markup = coding.markup
    duration = round(len(samples) / rate, 6)
    last = expanded.items[-1]
    if last.end > duration + 0.001:
        raise AlignmentError(f"{source}: the words run to {last.end:.3f} s ({last.label!r}) but "
                             f"the recording is {duration:.3f} s long; is it the coding of "
                             "this recording?")
    aligned: tuple[int, ...] = ()
    coded_phones = None if realign or not all(timed) else _coded_phones(tierset, expanded)
    align = aligner or _default_aligner
    if coded_phones is not None:
        bare = _from_coded_phones(markup, expanded, coded_phones, _festival(festival),
                                  duration)
        how = "coded"
    elif realign:
        bare, how = align(samples, rate, markup, festival=festival, source=source), "realigned"
        aligned = tuple(range(len(markup.words)))
    elif all(timed):  # the coder timed every word: the aligner only places the phones
        try:
            found = align(samples, rate, markup, festival=festival, source=source, force=True)
            bare, how = _pinned(found, expanded, timed, spans), "aligned+kept"
        except AlignmentError:
            bare = _spread(markup, expanded, _festival(festival), duration)
            how = "spread"
    else:
        found = align(samples, rate, markup, festival=festival, source=source)
        bare, how = _pinned(found, expanded, timed, spans), "aligned+kept"
        aligned = tuple(i for i, t in enumerate(timed) if not t)
    utterance = with_prosody(markup, replace(bare, duration=duration))
    words_out = _words_of(expanded, utterance, timed, realign)
    out = tierset.with_tier(replace(words_out, items=tuple(sorted(
        words_out.items + silences, key=lambda i: i.start))))
    had = [t for t in out.tiers if isinstance(t, IntervalTier) and t.items
           and t.name.lower() in PHONE_TIER_NAMES]
    if not had or realign:
        out = out.with_tier(IntervalTier(PHONES, tuple(
            Interval(p.start, p.end, p.phone) for p in utterance.phones
            if p.phone != "pau" and p.end > p.start and out.xmin <= p.start
            and p.end <= out.xmax)))
    return CodedTiming(out, coding, utterance, how, aligned)


def _default_aligner(samples: npt.NDArray[np.float32], rate: int, markup: Markup,
                     festival: FestivalProcess | None = None, source: str = "<audio>",
                     force: bool = False) -> TimedUtterance:
    from ruth_engine.align.aligner import align_checked

    # Forced here means every word is timed by the coder: no fit check, so no phone loop.
    return align_checked(samples, rate, markup, festival, source, force=force,
                         check=not force).utterance


def _festival(festival: FestivalProcess | None) -> FestivalProcess:
    if festival is not None:
        return festival
    from ruth_engine.speech.synthesize import shared_festival

    return shared_festival()


# -- which words have times --------------------------------------------------------------

Span = tuple[int, int, float, float]  # first word, last word, start, end


def _split_untimed(tier: IntervalTier) -> tuple[IntervalTier, list[bool], list[Span]]:
    """The words tier with each interval of several words split evenly (placeholders for
    the aligner's times), for each word whether the coder timed it, and the coded span of
    each split interval."""
    items: list[Interval] = []
    timed: list[bool] = []
    spans: list[Span] = []
    for item in tier.items:
        tokens = item.label.split()
        if len(tokens) <= 1:
            items.append(item)
            timed.append(True)
            continue
        spans.append((len(items), len(items) + len(tokens) - 1, item.start, item.end))
        step = (item.end - item.start) / len(tokens)
        for k, token in enumerate(tokens):
            end = item.end if k == len(tokens) - 1 else item.start + (k + 1) * step
            items.append(Interval(item.start + k * step, end, token))
            timed.append(False)
    return replace(tier, items=tuple(items)), timed, spans


def _words_of(tier: IntervalTier, utterance: TimedUtterance, timed: Sequence[bool],
              realign: bool) -> IntervalTier:
    """The words tier: coded words as they were, aligned words at the aligner's times."""
    return replace(tier, items=tuple(
        item if t and not realign else Interval(w.start, w.end, item.label)
        for item, w, t in zip(tier.items, utterance.words, timed)))


# -- coded phones: nothing aligned -------------------------------------------------------

def _phone_name(label: str) -> str:
    from ruth_engine.align.evaluate import normalise

    return normalise(label.strip())


def _coded_phones(tierset: TierSet, words: IntervalTier) -> list[list[Interval]] | None:
    """The coded phones of each word (inside it, RUTH's phone names), or None if there is no
    usable phone tier (absent, a phone outside every word, a phone RUTH does not know)."""
    from ruth_engine.schedule.visemes import viseme_table

    tier = next((t for t in tierset.tiers if isinstance(t, IntervalTier)
                 and t.name.lower() in PHONE_TIER_NAMES and t.name != words.name), None)
    if tier is None or not tier.items:
        return None
    known = viseme_table()[1]
    per_word: list[list[Interval]] = [[] for _ in words.items]
    for phone in tier.items:
        name = _phone_name(phone.label)
        if name == "pau" or phone.label.strip().lower() in SILENCES:
            continue
        if name not in known:
            return None
        mid = 0.5 * (phone.start + phone.end)
        owner = next((i for i, w in enumerate(words.items) if w.start <= mid < w.end), None)
        if owner is None:
            return None
        per_word[owner].append(Interval(phone.start, phone.end, name))
    return per_word if all(per_word) else None


def _from_coded_phones(markup: Markup, words: IntervalTier, phones: list[list[Interval]],
                       festival: FestivalProcess, duration: float) -> TimedUtterance:
    from ruth_engine.align.lexicon import lookup
    from ruth_engine.align.syllables import syllable_of_phones
    from ruth_engine.speech.readback import VOWELS
    from ruth_engine.speech.spoken import spoken_words

    spoken = spoken_words(markup)
    lexicon = lookup([p for s in spoken for p in s.parts], festival)
    syllables: list[TimedSyllable] = []
    timed_phones: list[TimedPhone] = []
    for i, (word, mine) in enumerate(zip(words.items, phones)):
        pronunciation = tuple(s for part in spoken[i].parts for s in lexicon[part])
        groups: dict[int, list[Interval]] = {}
        for phone, k in zip(mine, syllable_of_phones([p.label for p in mine], pronunciation)):
            groups.setdefault(k, []).append(phone)
        for k in sorted(groups):
            group = groups[k]
            vowel = next(((p.start, p.end) for p in group if p.label in VOWELS),
                         (group[0].start, group[-1].end))
            index = len(syllables)
            syllables.append(TimedSyllable(i, group[0].start, group[-1].end,
                                           pronunciation[k].stress if k < len(pronunciation)
                                           else 0, None, vowel[0], vowel[1]))
            timed_phones += [TimedPhone(p.label, p.start, p.end, index, i) for p in group]
    timed_words = tuple(TimedWord(w.label, w.start, w.end, 1) for w in words.items)
    return TimedUtterance(timed_words, tuple(syllables), _tiled(timed_phones, duration),
                          (), (), duration)


def _spread(markup: Markup, words: IntervalTier, festival: FestivalProcess,
            duration: float) -> TimedUtterance:
    """Each timed word's phones (Festival's lexicon) spread evenly inside it: the timing of
    a coding the aligner cannot align at all."""
    from ruth_engine.align.lexicon import lookup
    from ruth_engine.speech.spoken import spoken_words

    spoken = spoken_words(markup)
    lexicon = lookup([p for s in spoken for p in s.parts], festival)
    phones: list[list[Interval]] = []
    for i, word in enumerate(words.items):
        names = [p for part in spoken[i].parts for s in lexicon[part] for p in s.phones]
        step = (word.end - word.start) / max(1, len(names))
        phones.append([Interval(word.start + k * step,
                                word.end if k == len(names) - 1 else word.start + (k + 1) * step,
                                name) for k, name in enumerate(names)])
    return _from_coded_phones(markup, words, phones, festival, duration)


def _tiled(phones: list[TimedPhone], duration: float) -> tuple[TimedPhone, ...]:
    """The phones with pauses in the gaps, tiling 0..duration."""
    out: list[TimedPhone] = []
    cursor = 0.0
    for phone in sorted(phones, key=lambda p: p.start):
        if phone.start > cursor:
            out.append(TimedPhone("pau", cursor, phone.start, None, None))
        out.append(phone)
        cursor = max(cursor, phone.end)
    if cursor < duration:
        out.append(TimedPhone("pau", cursor, duration, None, None))
    return tuple(out)


# -- aligned times mapped onto the coded words -------------------------------------------

def _pinned(found: TimedUtterance, words: IntervalTier, timed: Sequence[bool],
            spans: Sequence[Span] = ()) -> TimedUtterance:
    """The aligner's utterance with each timed word at its coded times, its syllables and
    phones stretched with it; everything else mapped between the coded times around it
    (the words of an untimed interval inside that interval)."""
    if len(found.words) != len(words.items):
        raise AlignmentError(f"the aligner gave {len(found.words)} words for "
                             f"{len(words.items)}")
    maps: list[Callable[[float], float]] = []
    knots_from, knots_to = [0.0], [0.0]
    starts = {first: (last, start, end) for first, last, start, end in spans}
    for k, (w, item, t) in enumerate(zip(found.words, words.items, timed)):
        pair = None
        if t:
            maps.append(_linear(w.start, w.end, item.start, item.end))
            pair = (w.start, w.end, item.start, item.end)
        else:
            maps.append(lambda x: x)
            if k in starts:
                last, start, end = starts[k]
                pair = (w.start, found.words[last].end, start, end)
        if pair is not None and pair[0] >= knots_from[-1] and pair[2] >= knots_to[-1]:
            knots_from += [pair[0], pair[1]]
            knots_to += [pair[2], pair[3]]
    end = max(found.duration, knots_from[-1])
    knots_from.append(end)
    knots_to.append(max(end, knots_to[-1]))

    def between(x: float) -> float:
        return _interp(x, knots_from, knots_to)

    def of_word(index: int | None) -> Callable[[float], float]:
        return maps[index] if index is not None and timed[index] else between

    new_words = tuple(
        replace(w, start=item.start, end=item.end) if t
        else replace(w, start=between(w.start), end=between(w.end))
        for w, item, t in zip(found.words, words.items, timed))
    syllables = tuple(
        replace(s, start=f(s.start), end=f(s.end), vowel_start=f(s.vowel_start),
                vowel_end=f(s.vowel_end))
        for s in found.syllables for f in (of_word(s.word),))
    spoken = [replace(p, start=of_word(p.word)(p.start), end=of_word(p.word)(p.end))
              for p in found.phones if p.phone != "pau" and p.word is not None]
    return replace(found, words=new_words, syllables=syllables,
                   phones=_tiled(spoken, found.duration), events=(), targets=())


def _linear(a0: float, a1: float, b0: float, b1: float) -> Callable[[float], float]:
    """The map of a0..a1 onto b0..b1, exact at both ends."""
    def f(x: float) -> float:
        if x == a0:
            return b0
        if x == a1 or a1 == a0:
            return b1
        return b0 + (x - a0) * (b1 - b0) / (a1 - a0)
    return f


def _interp(x: float, xs: Sequence[float], ys: Sequence[float]) -> float:
    for k in range(1, len(xs)):
        if x <= xs[k]:
            if xs[k] == xs[k - 1]:
                return ys[k]
            return _linear(xs[k - 1], xs[k], ys[k - 1], ys[k])(x)
    return ys[-1] + (x - xs[-1])
