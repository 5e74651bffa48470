"""Schedules and markup <-> tier sets, by the conventions of docs/tiers.md.

Tiers hold the annotation (which words carry what) with the times of the speech; the
exact timings of facial actions are not kept: they are derived from the annotation by the
rules (ruth_engine/schedule/derive.py), as a schedule's are. So a tier set made from a
schedule gives back the markup of that schedule (:func:`tiers_to_markup`), and that
markup with the schedule's timing gives back the same tier set.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass

from ruth_engine.markup.model import Attribute, Markup, Word
from ruth_engine.markup.spans import underliner_spans
from ruth_engine.markup.validate import phrase_spans
from ruth_engine.schedule.model import Schedule
from ruth_engine.tiers.errors import TierError
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, Tier, TierSet
from ruth_engine.tiers.tobi import LONE_BOUNDARIES, is_break_index, join_edges, read_tone
from ruth_engine.vocab import (ACCENTS, ACTION_CODES, BATON_MARK, BOUNDARY_TONES,
                               DEFAULT_REGISTER, INITIAL_TONES, PHRASE_ACCENTS, REGISTERS,
                               Channel, is_baton, underliner_code)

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
    if schedule.coded:
        tiers = [_coded_tier(t, schedule) for t in tiers]
    return TierSet(0.0, schedule.duration, tuple(tiers))


def _coded_tier(tier: Tier, schedule: Schedule) -> Tier:
    """A facial-action tier as the coder set it, where the schedule carries the coding
    (``Schedule.coded``): the coded intervals and points, times and labels verbatim."""
    mine = [a for a in schedule.coded if a.tier == tier.name]
    if tier.name in (WORDS, PHONES, TONES_TIER, BREAKS, REGISTER):
        return tier
    if isinstance(tier, IntervalTier):
        return IntervalTier(tier.name, tuple(Interval(a.start, a.end, a.label) for a in mine
                                             if a.start is not None and a.end is not None))
    return PointTier(tier.name, tuple(Point(a.peak, a.label) for a in mine
                                      if a.peak is not None))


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
#
# The reading is lenient: a label RUTH cannot animate as written is kept on its tier (the
# coding is the record) and reported as a CodingNote saying what RUTH animates instead.
# Only a missing words tier is refused.

# An interval edge or an edge tone this close past a word boundary is taken as on it.
EDGE_TOLERANCE = 0.010


@dataclass(frozen=True)
class CodingNote:
    """A label of the coding RUTH does not animate as written, and what it does instead."""

    tier: str
    index: int  # of the item on its tier
    start: float  # the item's time (a point: start == end)
    end: float
    label: str
    message: str

    def __str__(self) -> str:
        when = f"{self.start}" if self.start == self.end else f"{self.start}..{self.end}"
        return f"{self.tier!r} {self.label!r} at {when}: {self.message}"


@dataclass(frozen=True)
class Coding:
    """The markup RUTH animates from a coding, and the notes on what it animates otherwise."""

    markup: Markup
    notes: tuple[CodingNote, ...]
    words_tier: str  # the name of the tier taken as words


class _Builder:
    """Attributes per word; a second value for one attribute of a word is noted, not kept
    (markup holds one of each attribute per word)."""

    def __init__(self, words: tuple[Interval, ...]) -> None:
        self.words = words
        self.attrs: list[dict[str, str | None]] = [{} for _ in words]
        self.notes: list[CodingNote] = []

    def note(self, tier: str, index: int, item: Interval | Point, message: str) -> None:
        start, end = (item.start, item.end) if isinstance(item, Interval) else \
            (item.time, item.time)
        self.notes.append(CodingNote(tier, index, start, end, item.label, message))

    def put(self, index: int, name: str, value: str | None, tier: str, item_index: int,
            item: Interval | Point) -> bool:
        word = self.attrs[index]
        if name in word:
            old = word[name]
            joined = join_edges(old, value) if name == "tone" and old and value else None
            if joined is not None:
                word[name] = joined
                self.note(tier, item_index, item, f"joined with {old!r} on word {index + 1} "
                          f"{self.words[index].label!r}: RUTH animates {joined}")
                return True
            self.note(tier, item_index, item, f"word {index + 1} {self.words[index].label!r} "
                      f"has {name} {_shown(old)} already; markup holds one {name} per word, so "
                      f"RUTH animates {_shown(old)} and not {_shown(value)}")
            return False
        word[name] = value
        return True

    def markup(self, source: str) -> Markup:
        def ordered(attrs: dict[str, str | None]) -> tuple[Attribute, ...]:
            return tuple(Attribute(n, attrs[n]) for n in ATTRIBUTE_ORDER if n in attrs)

        return Markup(tuple(Word(w.label, ordered(a)) for w, a in zip(self.words, self.attrs)),
                      source)


def _shown(value: str | None) -> str:
    return "(bare)" if value is None else repr(value)


# Names corpora give their word tier besides ours (Praat and ELAN users vary).
WORD_TIER_NAMES = (WORDS, "word", "orthography", "ortho", "transcription")
# Names of phone tiers, never taken as words unless named.
PHONE_TIER_NAMES = ("phones", "phone", "phonemes", "phoneme", "segments", "segment", "seg",
                    "phn", "phons", "phonetic")
# Phone symbols of the phone sets corpora use: ARPAbet (with MFA's stress digits), the
# silence marks of aligners, and one-symbol IPA/SAMPA phones.
_ARPABET = frozenset(
    "aa ae ah ao aw ax axr ay b ch d dh dx eh el em en er ey f g hh ih ix iy jh k l m n ng "
    "ow oy p r s sh t th uh uw v w y z zh sil sp spn pau".split())
_ARPABET_VOWELS = frozenset("aa ae ah ao aw ax axr ay eh er ey ih ix iy ow oy uh uw".split())


# Labels aligners and corpora put on the words tier for silence and noise: pauses, not words.
SILENCE_LABELS = frozenset({"sil", "sp", "spn", "pau", "<sil>", "<p:>", "<p>", "#", "_",
                            "{sil}", "<s>", "</s>", "<unk>"})


def is_silence(label: str) -> bool:
    return label.strip().lower() in SILENCE_LABELS


def spoken_items(tier: IntervalTier) -> tuple[Interval, ...]:
    """The words of a words tier: its intervals but those marking silence (``sil``, ``sp``,
    ``<p:>``, ...), which are pauses."""
    return tuple(i for i in tier.items if not is_silence(i.label))


def is_phone_label(label: str) -> bool:
    """Whether a label reads as one phone (ARPAbet, with or without a stress digit, an
    aligner's silence, or one IPA/SAMPA symbol) rather than a word."""
    text = label.strip()
    low = text.lower()
    if low in _ARPABET or (len(text) == 1 and not text.isascii()) or (low[-1:] in ("0", "1", "2")
                                            and low[:-1] in _ARPABET_VOWELS):
        return True
    return len(text) <= 3 and any(0x250 <= ord(c) <= 0x2FF or c == "ː" for c in text)


def looks_like_phones(tier: IntervalTier) -> bool:
    """Most labels of the tier are phone symbols (and some are not words at all)."""
    labels = [i.label.strip() for i in tier.items if i.label.strip() and not is_silence(i.label)]
    if len(labels) < 3:
        return False
    phones = sum(is_phone_label(label) for label in labels)
    return phones >= 0.75 * len(labels)


def words_tier(tierset: TierSet, name: str | None = None) -> IntervalTier:
    """The tier of words: ``name`` if given, else ``words``, else one of WORD_TIER_NAMES
    (any case), else the only interval tier that is not a phone tier. A tier whose labels
    are phones is refused (TierError) whichever way it was found."""
    intervals = [t for t in tierset.tiers if isinstance(t, IntervalTier)]
    if name is not None:
        tier = tierset.interval_tier(name)
        if tier is None:
            raise TierError(f"there is no interval tier {name!r} to take as words (interval "
                            f"tiers: {', '.join(t.name for t in intervals) or 'none'})")
    else:
        by_name = {t.name.lower(): t for t in intervals}
        tier = next((by_name[n] for n in WORD_TIER_NAMES if n in by_name), None)
        others = [t for t in intervals if t.name.lower() not in PHONE_TIER_NAMES]
        if tier is None and len(others) == 1:
            tier = others[0]
        if tier is None:
            phones = [t.name for t in intervals if t.name.lower() in PHONE_TIER_NAMES]
            why = (f"; {', '.join(map(repr, phones))} holds phones, not words" if phones
                   else "")
            raise TierError(f"the tiers have no {WORDS!r} interval tier with words in it "
                            f"(tiers: {', '.join(tierset.names) or 'none'}; also accepted: "
                            f"{', '.join(WORD_TIER_NAMES[1:])}; or name one with --words-tier)"
                            + why)
    if not spoken_items(tier):
        raise TierError(f"the words tier {tier.name!r} has no words in it")
    if looks_like_phones(tier):
        sample = " ".join(i.label for i in tier.items[:8])
        raise TierError(f"tier {tier.name!r} holds phones ({sample} ...), not words; give the "
                        "tier of words (--words-tier NAME)")
    return tier


def tiers_to_markup(tierset: TierSet, words: str | None = None) -> Markup:
    """RUTH markup from the labels of a tier set (times only place labels on words); labels
    RUTH cannot animate as written are left out or replaced (see :func:`read_coding`)."""
    return read_coding(tierset, words).markup


def read_coding(tierset: TierSet, words: str | None = None) -> Coding:
    """The markup RUTH animates from a coding, with a note for each label it animates
    otherwise than written (never raises for a label; TierError without a words tier)."""
    word_tier = words_tier(tierset, words)
    builder = _Builder(spoken_items(word_tier))
    _read_tones(tierset, builder)
    _read_registers(tierset, builder)
    for channel in CHANNELS:
        _read_underliners(tierset, builder, channel)
        _read_batons(tierset, builder, channel)
    blinks = tierset.point_tier(BLINKS)
    for n, point in enumerate(blinks.items if blinks else ()):
        builder.put(_word_at(builder.words, point.time), "blink", None, BLINKS, n, point)
    return Coding(builder.markup(tierset.name or "<tiers>"), tuple(builder.notes),
                  word_tier.name)


def _read_tones(tierset: TierSet, builder: _Builder) -> None:
    tones = tierset.point_tier(TONES_TIER)
    for n, point in enumerate(tones.items if tones else ()):
        for label in point.label.split():
            reading = read_tone(label)
            one = Point(point.time, label)
            if reading.animated is None:
                builder.note(TONES_TIER, n, one, reading.note)
                continue
            if reading.note:
                builder.note(TONES_TIER, n, one, reading.note)
            tone = reading.animated
            index = _tone_word(builder, n, one, tone)
            if label in LONE_BOUNDARIES:  # L% after L- on the same word joins it
                old = builder.attrs[index].get("tone")
                if old is not None and join_edges(old, label) is not None:
                    tone = label
            builder.put(index, "accent" if tone in ACCENTS else "tone", tone, TONES_TIER, n,
                        one)


def _tone_word(builder: _Builder, n: int, point: Point, tone: str) -> int:
    """The word a tone goes to; an edge tone just past a word's end (or an initial tone just
    before a word's start), within EDGE_TOLERANCE, goes to that word, with a note."""
    words, t = builder.words, point.time
    initial = tone in INITIAL_TONES
    index = _word_at(words, t, initial)
    if tone in ACCENTS:
        return index
    for k, word in enumerate(words):
        edge = word.start if initial else word.end
        off = (edge - t) if initial else (t - edge)
        if k != index and 0 < off <= EDGE_TOLERANCE:
            side = "before the start" if initial else "past the end"
            builder.note(TONES_TIER, n, point, f"{off * 1000:.1f} ms {side} of word {k + 1} "
                         f"{word.label!r}: taken as on its boundary (tolerance "
                         f"{EDGE_TOLERANCE * 1000:.0f} ms)")
            return k
    return index


def _read_registers(tierset: TierSet, builder: _Builder) -> None:
    tier = tierset.interval_tier(REGISTER)
    for n, item in enumerate(tier.items if tier else ()):
        if item.label not in REGISTERS:
            builder.note(REGISTER, n, item, f"{item.label!r} is not a register RUTH knows "
                         "(" + ", ".join(REGISTERS) + "); RUTH keeps the phrase's register")
            continue
        over = _words_over(builder, item, REGISTER, n)
        if over is not None:
            builder.put(over[0], "register", item.label, REGISTER, n, item)


def _read_underliners(tierset: TierSet, builder: _Builder, channel: Channel) -> None:
    name, codes = channel.value, ACTION_CODES[channel]
    tier = tierset.interval_tier(name)
    for n, item in enumerate(tier.items if tier else ()):
        if item.label not in codes:
            builder.note(name, n, item, f"{item.label!r} is not a {name} code RUTH animates "
                         "(" + ", ".join(codes) + "); not animated")
            continue
        over = _words_over(builder, item, name, n)
        if over is None:
            continue
        first, last = over
        if first == last:
            builder.note(name, n, item, f"covers one word only ({builder.words[first].label!r})"
                         f"; a markup underliner spans two words or more, so RUTH animates it "
                         f"as a baton {item.label}{BATON_MARK} on that word")
            builder.put(first, name, item.label + BATON_MARK, name, n, item)
            continue
        if builder.put(first, name, item.label, name, n, item):
            if not builder.put(last, name, None, name, n, item):
                del builder.attrs[first][name]


def _read_batons(tierset: TierSet, builder: _Builder, channel: Channel) -> None:
    name = channel.value + BATON_SUFFIX
    tier = tierset.point_tier(name)
    for n, point in enumerate(tier.items if tier else ()):
        code = underliner_code(point.label.strip())
        if code not in ACTION_CODES[channel]:
            builder.note(name, n, point, f"{point.label!r} is not a {channel.value} baton RUTH "
                         "animates (" + ", ".join(c + BATON_MARK for c in ACTION_CODES[channel])
                         + "); not animated")
            continue
        builder.put(_word_at(builder.words, point.time), channel.value, code + BATON_MARK,
                    name, n, point)


def _word_at(words: tuple[Interval, ...], time: float, initial: bool = False) -> int:
    """The word a point belongs to: the word it ends (start < t <= end), or for initial
    tones the word it starts (start <= t < end); else the nearest word."""
    for index, word in enumerate(words):
        if (word.start <= time < word.end) if initial else (word.start < time <= word.end):
            return index
    distances = [max(w.start - time, time - w.end) for w in words]
    return distances.index(min(distances))


def _words_over(builder: _Builder, item: Interval, tier: str,
                n: int) -> tuple[int, int] | None:
    """The first and last words an interval overlaps; a word it overlaps by no more than
    EDGE_TOLERANCE at either end is not counted, with a note. None (noted) if none."""
    words = builder.words
    over = [i for i, w in enumerate(words) if w.start < item.end and item.start < w.end]
    if not over:
        builder.note(tier, n, item, "covers no word; not animated")
        return None
    for end_index, at_end in ((-1, True), (0, False)):
        if len(over) < 2:
            break
        w = words[over[end_index]]
        overlap = (item.end - w.start) if at_end else (w.end - item.start)
        if overlap <= EDGE_TOLERANCE:
            kept = words[over[end_index - 1 if at_end else 1]]
            edge = "ends" if at_end else "starts"
            builder.note(tier, n, item, f"{edge} {overlap * 1000:.1f} ms into word "
                         f"{over[end_index] + 1} {w.label!r}: taken as {edge[:-1]}ing with "
                         f"{kept.label!r} (tolerance {EDGE_TOLERANCE * 1000:.0f} ms)")
            over = over[:-1] if at_end else over[1:]
    return over[0], over[-1]


def label_note(tier: str, label: str) -> str | None:
    """What RUTH does with one label of a tier, where it does not animate it as written
    (None where it does, or where RUTH does not read the tier): for a label's own display
    on its tier. The notes of :func:`read_coding` also cover where labels fall."""
    text = label.strip()
    if tier == TONES_TIER:
        notes = [read_tone(part).note for part in text.split()]
        return "; ".join(n for n in notes if n) or None
    if tier == BREAKS:
        return None if is_break_index(text) else (
            f"{text!r} is not a ToBI break index (0-4, with - or p); kept, not used")
    if tier == REGISTER:
        return None if text in REGISTERS else (
            f"{text!r} is not a register RUTH knows ({', '.join(REGISTERS)}); not animated")
    for channel in CHANNELS:
        codes = ACTION_CODES[channel]
        if tier == channel.value:
            return None if text in codes else (
                f"{text!r} is not a {channel.value} code RUTH animates ({', '.join(codes)}); "
                "not animated")
        if tier == channel.value + BATON_SUFFIX:
            return None if underliner_code(text) in codes else (
                f"{text!r} is not a {channel.value} baton RUTH animates; not animated")
    return None
