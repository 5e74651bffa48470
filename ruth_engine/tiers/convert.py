"""Schedules and markup <-> tier sets, by the conventions of docs/tiers.md.

Tiers hold the annotation (which words carry what) with the times of the speech; the
exact timings of facial actions are not kept: they are derived from the annotation by the
rules (ruth_engine/schedule/derive.py), as a schedule's are. So a tier set made from a
schedule gives back the markup of that schedule (:func:`tiers_to_markup`), and that
markup with the schedule's timing gives back the same tier set.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

from ruth_engine.markup.model import Attribute, Markup, Word
from ruth_engine.markup.spans import underliner_spans
from ruth_engine.markup.validate import phrase_spans
from ruth_engine.schedule.model import Schedule
from ruth_engine.tiers.errors import TierError
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, Tier, TierSet
from ruth_engine.vocab import (ACCENTS, ACTION_CODES, BATON_MARK, BOUNDARY_TONES,
                               DEFAULT_REGISTER, INITIAL_TONES, PHRASE_ACCENTS, REGISTERS,
                               TONES, Channel, is_baton, underliner_code)

WORDS, PHONES, TONES_TIER, BREAKS, REGISTER, BLINKS = (
    "words", "phones", "tones", "breaks", "register", "blinks")
CHANNELS: tuple[Channel, ...] = tuple(ACTION_CODES)  # brow, smile, jog
BATON_SUFFIX = "_batons"
SILENCE = "pau"
# Break indices after a word (ToBI): 1 word boundary, 3 intermediate phrase, 4 intonation
# phrase. Festival's phrasing gives no 0 (clitic) or 2 (mismatch); coders may write them.
BREAK_WORD, BREAK_INTERMEDIATE, BREAK_INTONATION = "1", "3", "4"
ATTRIBUTE_ORDER = ("register", "accent", "tone", "brow", "smile", "jog", "blink")


def tier_names() -> tuple[str, ...]:
    """Every tier a schedule gives, in the order written."""
    actions = tuple(n for c in CHANNELS for n in (c.value, c.value + BATON_SUFFIX))
    return (WORDS, PHONES, TONES_TIER, BREAKS, REGISTER) + actions + (BLINKS,)


def markup_of(schedule: Schedule) -> Markup:
    """The markup a schedule was made from (its words' attributes, as written)."""
    return Markup(tuple(Word(w.text, tuple(Attribute(n, v) for n, v in w.attrs))
                        for w in schedule.words))


# -- schedule (+ markup) -> tiers --------------------------------------------------------

def schedule_to_tiers(schedule: Schedule, markup: Markup | None = None) -> TierSet:
    """The tiers of a schedule; ``markup`` (same words) replaces its words' attributes."""
    markup = markup or markup_of(schedule)
    if [w.text for w in markup.words] != [w.text for w in schedule.words]:
        raise TierError("the markup's words are not the schedule's words")
    spans = [(w.start, w.end) for w in schedule.words]
    tiers: list[Tier] = [
        IntervalTier(WORDS, tuple(Interval(w.start, w.end, w.text) for w in schedule.words)),
        IntervalTier(PHONES, tuple(Interval(p.start, p.end, p.phone) for p in schedule.phones
                                   if p.phone != SILENCE and p.end > p.start)),
        PointTier(TONES_TIER, _tone_points(schedule)),
        PointTier(BREAKS, tuple(Point(end, _break(w)) for w, (_, end) in
                                zip(markup.words, spans))),
        IntervalTier(REGISTER, tuple(_registers(markup, spans))),
    ]
    for channel in CHANNELS:
        tiers.append(IntervalTier(channel.value, tuple(_underliners(markup, spans, channel))))
        tiers.append(PointTier(channel.value + BATON_SUFFIX,
                               tuple(_batons(markup, schedule, channel))))
    blinks = [Point(_peak_time(schedule, i), "blink") for i, w in enumerate(markup.words)
              if w.has(Channel.BLINK.value)]
    tiers.append(PointTier(BLINKS, tuple(blinks)))
    return TierSet(0.0, schedule.duration, tuple(tiers))


def _tone_points(schedule: Schedule) -> tuple[Point, ...]:
    """Tones as points; tones at one instant (L- then %H) share a point, space-separated."""
    points: list[Point] = []
    for tone in sorted(schedule.tones, key=lambda t: t.time):
        if points and points[-1].time == tone.time:
            points[-1] = Point(tone.time, points[-1].label + " " + tone.label)
        else:
            points.append(Point(tone.time, tone.label))
    return tuple(points)


def _break(word: Word) -> str:
    tone = word.value("tone")
    if tone in BOUNDARY_TONES:
        return BREAK_INTONATION
    return BREAK_INTERMEDIATE if tone in PHRASE_ACCENTS else BREAK_WORD


def _registers(markup: Markup, spans: Sequence[tuple[float, float]]) -> Iterator[Interval]:
    for first, last in phrase_spans(markup):
        register = markup.words[first].value("register") or DEFAULT_REGISTER
        yield Interval(spans[first][0], spans[last][1], register)


def _underliners(markup: Markup, spans: Sequence[tuple[float, float]],
                 channel: Channel) -> Iterator[Interval]:
    for span in underliner_spans(markup, channel):
        yield Interval(spans[span.first_word][0], spans[span.last_word][1], span.label)


def _batons(markup: Markup, schedule: Schedule, channel: Channel) -> Iterator[Point]:
    for index, word in enumerate(markup.words):
        label = word.value(channel.value)
        if label is not None and is_baton(label):
            yield Point(_peak_time(schedule, index), label)


def _peak_time(schedule: Schedule, word: int) -> float:
    """The vowel midpoint of the word's accented syllable (else stressed, else first);
    the middle of the word if it has no syllables."""
    syllables = [s for s in schedule.syllables if s.word == word]
    for wanted in (lambda s: s.accent is not None, lambda s: s.stress == 1, lambda s: True):
        for syllable in syllables:
            if wanted(syllable):
                return syllable.vowel_mid
    w = schedule.words[word]
    return 0.5 * (w.start + w.end)


# -- tiers -> markup ---------------------------------------------------------------------

class _Builder:
    """Attributes per word, refusing a second value for one attribute on one word."""

    def __init__(self, words: tuple[Interval, ...]) -> None:
        self.words = words
        self.attrs: list[dict[str, str | None]] = [{} for _ in words]

    def put(self, index: int, name: str, value: str | None, why: str) -> None:
        word = self.attrs[index]
        if name in word:
            old = word[name]
            raise TierError(f"word {index + 1} {self.words[index].label!r} would get {name} "
                            f"{_shown(value)} ({why}) but has {name} {_shown(old)} already; "
                            "markup holds one of each attribute per word")
        word[name] = value

    def markup(self, source: str) -> Markup:
        def ordered(attrs: dict[str, str | None]) -> tuple[Attribute, ...]:
            return tuple(Attribute(n, attrs[n]) for n in ATTRIBUTE_ORDER if n in attrs)

        return Markup(tuple(Word(w.label, ordered(a)) for w, a in zip(self.words, self.attrs)),
                      source)


def _shown(value: str | None) -> str:
    return "(bare)" if value is None else repr(value)


# Names corpora give their word tier besides ours (Praat and ELAN users vary).
WORD_TIER_NAMES = (WORDS, "word", "orthography", "ortho", "transcription")


def words_tier(tierset: TierSet) -> IntervalTier:
    """The tier of words: ``words``, else one of WORD_TIER_NAMES (any case), else the only
    interval tier there is."""
    by_name = {t.name.lower(): t for t in tierset.tiers if isinstance(t, IntervalTier)}
    tier = next((by_name[n] for n in WORD_TIER_NAMES if n in by_name), None)
    if tier is None and len(by_name) == 1:
        tier = next(iter(by_name.values()))
    if tier is None or not tier.items:
        raise TierError(f"the tiers have no {WORDS!r} interval tier with words in it "
                        f"(tiers: {', '.join(tierset.names) or 'none'}; also accepted: "
                        f"{', '.join(WORD_TIER_NAMES[1:])})")
    return tier


def tiers_to_markup(tierset: TierSet) -> Markup:
    """RUTH markup from the labels of a tier set (times only place labels on words)."""
    words = words_tier(tierset)
    builder = _Builder(words.items)
    _read_tones(tierset, builder)
    _read_registers(tierset, builder)
    for channel in CHANNELS:
        _read_underliners(tierset, builder, channel)
        _read_batons(tierset, builder, channel)
    blinks = tierset.point_tier(BLINKS)
    for point in blinks.items if blinks else ():
        builder.put(_word_at(words.items, point.time), "blink", None, f"blink at {point.time}")
    return builder.markup(tierset.name or "<tiers>")


def _read_tones(tierset: TierSet, builder: _Builder) -> None:
    tones = tierset.point_tier(TONES_TIER)
    for point in tones.items if tones else ():
        for label in point.label.split():
            where = f"{TONES_TIER!r} point {label!r} at {point.time}"
            if label not in ACCENTS + TONES:
                raise TierError(f"{where} is not a ToBI label RUTH knows; expected one of "
                                + ", ".join(ACCENTS + TONES))
            index = _word_at(builder.words, point.time, initial=label in INITIAL_TONES)
            builder.put(index, "accent" if label in ACCENTS else "tone", label, where)


def _read_registers(tierset: TierSet, builder: _Builder) -> None:
    tier = tierset.interval_tier(REGISTER)
    for item in tier.items if tier else ():
        if item.label not in REGISTERS:
            raise TierError(f"{REGISTER!r} interval {item.label!r} at {item.start}..{item.end}"
                            " is not a register; expected one of " + ", ".join(REGISTERS))
        first, _ = _words_over(builder.words, item, REGISTER)
        builder.put(first, "register", item.label, f"register from {item.start}")


def _read_underliners(tierset: TierSet, builder: _Builder, channel: Channel) -> None:
    name, codes = channel.value, ACTION_CODES[channel]
    tier = tierset.interval_tier(name)
    for item in tier.items if tier else ():
        if item.label not in codes:
            raise TierError(f"{name!r} interval {item.label!r} at {item.start}..{item.end} is "
                            f"not a {name} code; expected one of " + ", ".join(codes))
        first, last = _words_over(builder.words, item, name)
        if first == last:
            raise TierError(f"{name!r} interval {item.label!r} at {item.start}..{item.end} "
                            f"covers one word only ({builder.words[first].label!r}); a markup "
                            f"underliner opens on one word and ends with a bare ({name}) on a "
                            f"later one; use a baton ({name}_batons) for a single word")
        why = f"{name} underliner {item.label!r} from {item.start}"
        builder.put(first, name, item.label, why)
        builder.put(last, name, None, why)


def _read_batons(tierset: TierSet, builder: _Builder, channel: Channel) -> None:
    name = channel.value + BATON_SUFFIX
    tier = tierset.point_tier(name)
    for point in tier.items if tier else ():
        code = underliner_code(point.label.strip())
        if code not in ACTION_CODES[channel]:
            raise TierError(f"{name!r} point {point.label!r} at {point.time} is not a "
                            f"{channel.value} baton; expected one of "
                            + ", ".join(c + BATON_MARK for c in ACTION_CODES[channel]))
        builder.put(_word_at(builder.words, point.time), channel.value, code + BATON_MARK,
                    f"baton at {point.time}")


def _word_at(words: tuple[Interval, ...], time: float, initial: bool = False) -> int:
    """The word a point belongs to: the word it ends (start < t <= end), or for initial
    tones the word it starts (start <= t < end); else the nearest word."""
    for index, word in enumerate(words):
        if (word.start <= time < word.end) if initial else (word.start < time <= word.end):
            return index
    distances = [max(w.start - time, time - w.end) for w in words]
    return distances.index(min(distances))


def _words_over(words: tuple[Interval, ...], item: Interval, tier: str) -> tuple[int, int]:
    """The first and last words an interval overlaps."""
    over = [i for i, w in enumerate(words) if w.start < item.end and item.start < w.end]
    if not over:
        raise TierError(f"{tier!r} interval {item.label!r} at {item.start}..{item.end} "
                        "covers no word")
    return over[0], over[-1]
