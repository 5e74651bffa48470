"""The document's annotation: the engine's tier model (``ruth_engine.tiers``) laid out by a
corpus template, the markup made from it, and the geometry the editor asks of it (Qt-free).

The coding tiers (words, tones, register, brow, brow_batons, ...) are the truth; markup is
made from them with ``tiers_to_markup``; the schedule comes from speaking that markup.
Two tiers only follow from the others and are not edited: ``phones`` (from the speech) and
``breaks`` (from the tones). Attributes no shown tier holds (``pos``, or the brows when a
template has no brow tier) are carried over from the markup the document was opened with.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass

from ruth_engine.markup.model import Attribute, Markup, Word
from ruth_engine.schedule.model import Action, Schedule
from ruth_engine.tiers.convert import markup_of, schedule_to_tiers, tier_names, tiers_to_markup
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, Tier, TierSet
from ruth_engine.tiers.template import Template, load_template

DEFAULT_TEMPLATE = "ruth-coding"
WORDS = "words"
DERIVED = frozenset({"phones", "breaks"})  # made from the speech and the tones: read-only
# Which tiers hold each markup attribute; an attribute none of them shows is carried over.
ATTRIBUTE_TIERS: dict[str, tuple[str, ...]] = {
    "accent": ("tones",), "tone": ("tones",), "register": ("register",),
    "brow": ("brow", "brow_batons"), "smile": ("smile", "smile_batons"),
    "jog": ("jog", "jog_batons"), "blink": ("blinks",),
}
# The schedule's actions drawn behind a row: tier -> (channel, kind).
ACTION_ROWS: dict[str, tuple[str, str]] = {
    "brow": ("brow", "underliner"), "brow_batons": ("brow", "baton"),
    "smile": ("smile", "underliner"), "smile_batons": ("smile", "baton"),
    "jog": ("jog", "underliner"), "jog_batons": ("jog", "baton"),
    "blinks": ("blink", "blink"),
}


def default_template() -> Template:
    return load_template(DEFAULT_TEMPLATE)


def document_template(name: str) -> Template:
    """The corpus template a document names (its .ruthwb ``template``), else the default
    (the name was checked when the document was read: one gone since falls back)."""
    from ruth_engine.tiers.errors import TierError

    try:
        return load_template(name)
    except TierError:
        return default_template()


def coding_tiers(schedule: Schedule, markup: Markup | None, template: Template) -> TierSet:
    """The template's tiers, in its order, of ``schedule`` spoken from ``markup``."""
    full = schedule_to_tiers(schedule, markup or markup_of(schedule))
    return TierSet(full.xmin, full.xmax, tuple(full.get(s.name) or _empty(s.name, s.kind)
                                                for s in template.tiers))


def empty_coding_tiers(template: Template, duration: float = 1.0) -> TierSet:
    return template.empty(0.0, duration)


def _empty(name: str, kind: str) -> Tier:
    return IntervalTier(name) if kind == "interval" else PointTier(name)


def editable(tiers: TierSet, name: str) -> bool:
    return name not in DERIVED and tiers.get(name) is not None


# -- tiers -> markup ---------------------------------------------------------------------

def markup_from_tiers(tiers: TierSet, base: Markup | None) -> Markup:
    """``tiers_to_markup``, with the attributes no tier shows carried from ``base`` (word by
    word, matched on their text), and positions that name the word: line = word number,
    column 1 the word, column 2 + k its k-th attribute. TierError if the tiers cannot be
    read as markup."""
    made = tiers_to_markup(tiers)
    if base is not None:
        made = _carry(made, base, _carried_names(tiers, base))
    return numbered(Markup(made.words, base.source if base is not None else "<tiers>"))


def _carried_names(tiers: TierSet, base: Markup) -> set[str]:
    names = {a.name for w in base.words for a in w.attributes}
    return {n for n in names if not any(tiers.get(t) for t in ATTRIBUTE_TIERS.get(n, ()))}


def _carry(made: Markup, base: Markup, names: set[str]) -> Markup:
    if not names:
        return made
    words = list(made.words)
    matcher = difflib.SequenceMatcher(a=[w.text for w in base.words],
                                      b=[w.text for w in words], autojunk=False)
    for tag, i0, i1, j0, j1 in matcher.get_opcodes():
        if tag == "equal" or (tag == "replace" and i1 - i0 == j1 - j0):
            for i, j in zip(range(i0, i1), range(j0, j1)):
                extra = tuple(a for a in base.words[i].attributes if a.name in names)
                words[j] = Word(words[j].text, words[j].attributes + extra)
    return Markup(tuple(words), made.source)


def numbered(markup: Markup) -> Markup:
    return Markup(tuple(Word(w.text, tuple(Attribute(a.name, a.value, i + 1, k + 2)
                                           for k, a in enumerate(w.attributes)), i + 1, 1)
                        for i, w in enumerate(markup.words)), markup.source)


# -- geometry for the editor -------------------------------------------------------------

def item_span(item: Interval | Point) -> tuple[float, float]:
    return (item.start, item.end) if isinstance(item, Interval) else (item.time, item.time)


def word_index_at(tiers: TierSet, t: float) -> int | None:
    words = tiers.interval_tier(WORDS)
    for i, w in enumerate(words.items if words else ()):
        if w.start <= t < w.end:
            return i
    return None


def nearest_boundary(tier: IntervalTier, t: float, tolerance: float) -> float | None:
    edges = sorted({e for i in tier.items for e in (i.start, i.end)})
    best = min(edges, key=lambda e: abs(e - t), default=None)
    return best if best is not None and abs(best - t) <= tolerance else None


def nearest_point(tier: PointTier, t: float, tolerance: float) -> int | None:
    if not tier.items:
        return None
    index = min(range(len(tier.items)), key=lambda k: abs(tier.items[k].time - t))
    return index if abs(tier.items[index].time - t) <= tolerance else None


def interval_index_at(tier: IntervalTier, t: float) -> int | None:
    for k, item in enumerate(tier.items):
        if item.start <= t < item.end:
            return k
    return None


def gap_around(tier: IntervalTier, t: float, xmin: float, xmax: float) -> tuple[float, float]:
    """The stretch without intervals that holds ``t`` (empty when ``t`` is inside one)."""
    lo, hi = xmin, xmax
    for item in tier.items:
        if item.start <= t < item.end:
            return t, t
        if item.end <= t:
            lo = max(lo, item.end)
        elif item.start > t:
            hi = min(hi, item.start)
    return lo, hi


def span_for_new_interval(tiers: TierSet, name: str, t: float,
                          selection: tuple[float, float] | None) -> tuple[float, float] | None:
    """Where a new interval on tier ``name`` goes for a gesture at ``t``: on the words tier,
    the selection (or the gap around ``t``); elsewhere the words the selection covers (or
    the word at ``t``), from the first one's start to the last one's end. Clipped to the
    tier's gap at ``t``; None when there is no room."""
    tier = tiers.interval_tier(name)
    if tier is None:
        return None
    lo, hi = gap_around(tier, t, tiers.xmin, tiers.xmax)
    if not hi > lo:
        return None
    if name == WORDS:
        a, b = selection if selection is not None else (lo, hi)
    else:
        a, b = _word_span(tiers, t, selection)
    a, b = max(a, lo), min(b, hi)
    return (a, b) if b > a else None


def _word_span(tiers: TierSet, t: float,
               selection: tuple[float, float] | None) -> tuple[float, float]:
    words = tiers.interval_tier(WORDS)
    items = words.items if words else ()
    a, b = selection if selection is not None else (t, t)
    over = [w for w in items if w.start < b and a < w.end] or [w for w in items
                                                              if w.start <= t < w.end]
    return (over[0].start, over[-1].end) if over else (t, t)


# -- the animation behind the rows ---------------------------------------------------------

@dataclass(frozen=True)
class Envelope:
    """An action: 0 at ``start``, ``intensity`` from ``peak_start`` to ``peak_end``, 0 at ``end``."""

    start: float
    peak_start: float
    peak_end: float
    end: float
    intensity: float
    label: str


def envelopes(schedule: Schedule, tier: str) -> tuple[Envelope, ...]:
    """The schedule's actions that tier ``tier``'s labels made (none for other tiers)."""
    if tier not in ACTION_ROWS:
        return ()
    channel, kind = ACTION_ROWS[tier]
    return tuple(_envelope(a) for a in schedule.actions if a.channel == channel and a.kind == kind)


def _envelope(a: Action) -> Envelope:
    return Envelope(a.start, a.peak_start, a.peak_end, a.end, a.intensity, a.label)


# -- whose times: the speech's, or the coder's -------------------------------------------

def follow_speech(current: TierSet | None, spoken: TierSet) -> TierSet:
    """The tiers of new speech (Festival mode: its times), in the order and with the tiers
    the document has now: a tier the speech does not give (one no template names, one the
    coder added) is kept as it is, and a tier the coder deleted stays deleted."""
    if current is None:
        return spoken
    tiers = tuple(spoken.get(t.name) or t for t in current.tiers)
    xmax = max([spoken.xmax] + [_last(t) for t in tiers])
    return TierSet(spoken.xmin, xmax, tiers, spoken.name, elan=current.elan)


def _last(tier: Tier) -> float:
    if not tier.items:
        return 0.0
    last = tier.items[-1]
    return last.end if isinstance(last, Interval) else last.time


def restore_coded(shown: TierSet, coded: TierSet) -> TierSet | None:
    """Back to the recording (Festival -> recording mode): the coded tiers, with the
    labels edited while Festival's times were shown. Words, phones and every item whose
    label and word did not change keep their coded times exactly; an item added in
    Festival mode goes to the same place in its coded word; a tier the speech does not
    time (the coder's own) is taken as shown. None when the words themselves changed (the
    recording must then be aligned again)."""
    words_shown, words_coded = shown.interval_tier(WORDS), coded.interval_tier(WORDS)
    if words_shown is None or words_coded is None or \
            [w.label for w in words_shown.items] != [w.label for w in words_coded.items]:
        return None
    warp = _Warp(words_shown.items, words_coded.items)
    spoken = set(tier_names())
    tiers: list[Tier] = []
    for tier in shown.tiers:
        old = coded.get(tier.name)
        if tier.name not in spoken or old is None:
            tiers.append(tier)
        elif tier.name in (WORDS, "phones"):
            tiers.append(old)
        else:
            tiers.append(_restored(tier, old, warp))
    xmax = max([coded.xmax] + [_last(t) for t in tiers])
    return TierSet(coded.xmin, xmax, tuple(tiers), coded.name, elan=coded.elan)


def _word_of(words: tuple[Interval, ...], t: float, ends: bool = False) -> int:
    """The word (index) a time lies on: the word it ends (``ends``) or starts."""
    for k, w in enumerate(words):
        if (w.start < t <= w.end) if ends else (w.start <= t < w.end):
            return k
    return min(range(len(words)), key=lambda k: min(abs(words[k].start - t),
                                                    abs(words[k].end - t)))


class _Warp:
    """Festival's times -> the recording's, word by word (proportionally inside a word)."""

    def __init__(self, shown: tuple[Interval, ...], coded: tuple[Interval, ...]) -> None:
        self.shown, self.coded = shown, coded

    def time(self, t: float, ends: bool = False) -> float:
        k = _word_of(self.shown, t, ends)
        a, b = self.shown[k], self.coded[k]
        if t <= a.start:
            return b.start
        if t >= a.end:
            return b.end
        return b.start + (t - a.start) / (a.end - a.start) * (b.end - b.start)


def _restored(tier: Tier, old: Tier, warp: _Warp) -> Tier:
    shown, coded = warp.shown, warp.coded
    if isinstance(tier, IntervalTier):
        kept = {(_word_of(coded, i.start), _word_of(coded, i.end, True), i.label): i
                for i in (old.items if isinstance(old, IntervalTier) else ())}
        items = [kept.get((_word_of(shown, i.start), _word_of(shown, i.end, True), i.label))
                 or Interval(warp.time(i.start), warp.time(i.end, True), i.label)
                 for i in tier.items]
        return IntervalTier(tier.name, _no_overlap(items))
    kept_points = {(_word_of(coded, p.time, True), p.label): p
                   for p in (old.items if isinstance(old, PointTier) else ())}
    points = [kept_points.get((_word_of(shown, p.time, True), p.label))
              or Point(warp.time(p.time, True), p.label) for p in tier.items]
    return PointTier(tier.name, tuple(sorted({p.time: p for p in points}.values(),
                                             key=lambda p: p.time)))


def _no_overlap(items: list[Interval]) -> tuple[Interval, ...]:
    kept: list[Interval] = []
    for item in sorted(items, key=lambda i: i.start):
        if kept and item.start < kept[-1].end:
            continue
        kept.append(item)
    return tuple(kept)
