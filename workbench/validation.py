"""Checking the annotation as the user types, with every problem placed on its tier (Qt-free).

Two layers: the tiers' own problems (a label outside the tier's controlled vocabulary, an
underliner over one word, two labels that would fall on one word), then, once the tiers
read as markup, ``check_markup``'s. A markup problem names its word and attribute through
the positions :func:`workbench.tiers.numbered` gives (line = word, column = attribute), and
lands on the tier that holds that attribute, at the item on that word.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ruth_engine.errors import Problem
from ruth_engine.markup.model import Markup
from ruth_engine.markup.validate import check_markup
from ruth_engine.tiers.errors import TierError
from ruth_engine.schedule.model import Schedule
from ruth_engine.tiers.model import Interval, IntervalTier, Point, TierSet
from ruth_engine.tiers.template import Template
from ruth_engine.vocab import is_baton
from ruth_engine.tiers.convert import CodingNote, label_note, read_coding, tier_names
from ruth_engine.tiers.tobi import is_break_index, read_tone
from workbench.tiers import ATTRIBUTE_TIERS, DERIVED, WORDS, item_span, markup_from_tiers


SPOKEN = frozenset(tier_names())  # the tiers RUTH reads; any other is the coder's own


PROBLEM, NOTE = "problem", "note"
FIT = "fit"  # a word the aligner's fit check found not to fit, aligned as the coder chose
FIT_ATTRIBUTE = "fit"  # the schedule word's attribute that says so (ruth align --force)


@dataclass(frozen=True)
class TierProblem:
    """A problem at ``start``..``end`` (equal for a point) on tier ``tier``; a ``note``
    says what RUTH does with a label it does not animate as written (kept, not a fault)."""

    tier: str
    start: float
    end: float
    message: str
    severity: str = PROBLEM

    def where(self) -> str:
        at = f"{self.start:.3f} s" if self.end == self.start else \
            f"{self.start:.3f}–{self.end:.3f} s"
        return f"{self.tier} at {at}"

    @property
    def is_note(self) -> bool:
        """Not a fault of the annotation (nothing is refused for it): a note, or a fit
        warning."""
        return self.severity in (NOTE, FIT)

    @property
    def is_fit(self) -> bool:
        return self.severity == FIT


def fit_warnings(schedule: Schedule) -> tuple[TierProblem, ...]:
    """One warning on the words tier per scheduled word with a ``fit`` attribute: the
    word the recording did not fit, with the scores the aligner gave it."""
    out = []
    for i, word in enumerate(schedule.words):
        note = word.attr(FIT_ATTRIBUTE)
        if note is not None:
            out.append(TierProblem("words", word.start, word.end,
                                   f"word {i + 1} {word.text!r} {note}", FIT))
    return tuple(out)


@dataclass(frozen=True)
class Checked:
    markup: Markup | None  # None when the tiers cannot be read as markup
    problems: tuple[TierProblem, ...]  # problems and notes, all at once

    @property
    def valid(self) -> bool:
        return self.markup is not None and not any(not p.is_note for p in self.problems)


def check_tiers(tiers: TierSet, template: Template, base: Markup | None = None) -> Checked:
    """The markup of ``tiers`` (attributes no tier shows carried from ``base``) and every
    problem found, all at once: the tiers' own (labels outside a vocabulary, underliners
    over one word), the reading's (two labels on one word; what RUTH animates instead of a
    label: notes), and the markup's rules."""
    problems = tier_problems(tiers, template)
    try:
        coding = read_coding(tiers)
        markup = markup_from_tiers(tiers, base)
    except TierError as exc:  # no words tier at all
        problems.append(_conversion_problem(tiers, str(exc)))
        return Checked(None, tuple(problems))
    problems += _reading(tiers, coding.notes, problems)
    problems += [_placed(p, tiers, markup) for p in check_markup(markup)]
    return Checked(markup, tuple(problems))


def _reading(tiers: TierSet, notes: tuple[CodingNote, ...],
             found: list[TierProblem]) -> list[TierProblem]:
    """The reading's notes on their items (a second label on one word is a problem: RUTH
    drops it), and each label RUTH does not animate as written, said on its item."""
    flagged = {(p.tier, p.start, p.end) for p in found}
    out: list[TierProblem] = []
    seen: set[tuple[str, float, float]] = set()
    for note in notes:
        key = (note.tier, note.start, note.end)
        if key in flagged or (key in seen and "already" not in note.message):
            continue
        seen.add(key)
        severity = PROBLEM if "already" in note.message else NOTE
        out.append(TierProblem(note.tier, note.start, note.end, note.message, severity))
    for tier in tiers.tiers:
        if tier.name not in SPOKEN or tier.name in DERIVED:
            continue
        for item in tier.items:
            start, end = item_span(item)
            if (tier.name, start, end) in flagged | seen:
                continue
            message = label_note(tier.name, item.label)
            if message:
                out.append(TierProblem(tier.name, start, end, message, NOTE))
    return out


def tier_problems(tiers: TierSet, template: Template) -> list[TierProblem]:
    vocabularies = template.vocabularies()
    problems: list[TierProblem] = []
    for tier in tiers.tiers:
        if tier.name in DERIVED:
            continue
        vocabulary = vocabularies.get(tier.name)
        for item in tier.items:
            labels = item.label.split() if tier.name == "tones" else [item.label]
            for label in labels:
                if vocabulary is not None and not _known(tier.name, label, vocabulary.values):
                    problems.append(_on(tier.name, item, f"{label!r} is not in the {tier.name} "
                                        f"vocabulary ({vocabulary.id}): expected one of "
                                        + ", ".join(vocabulary.values)))
        if isinstance(tier, IntervalTier) and tier.name != WORDS and tier.name in SPOKEN:
            problems += _coverage(tiers, tier)
    return problems


def _known(tier: str, label: str, values: tuple[str, ...]) -> bool:
    """A label of the tier's vocabulary; on tones any ToBI label (``H*?`` is ToBI, and
    not a vocabulary entry), on breaks any break index."""
    if label in values:
        return True
    if tier == "tones":
        return read_tone(label).kind != "unknown"
    if tier == "breaks":
        return is_break_index(label)
    return False


def _coverage(tiers: TierSet, tier: IntervalTier) -> list[TierProblem]:
    words = tiers.interval_tier(WORDS)
    problems: list[TierProblem] = []
    for item in tier.items:
        over = [w for w in (words.items if words else ()) if w.start < item.end
                and item.start < w.end]
        if not over:
            problems.append(_on(tier.name, item, f"{item.label!r} covers no word"))
        elif len(over) == 1 and tier.name in ("brow", "smile", "jog"):
            problems.append(_on(tier.name, item, f"underliner {item.label!r} covers one word "
                                f"only ({over[0].label!r}); an underliner spans two or more "
                                f"words: use a baton ({tier.name}_batons) on one word"))
    return problems


def _on(tier: str, item: Interval | Point, message: str) -> TierProblem:
    start, end = item_span(item)
    return TierProblem(tier, start, end, message)


_WORD_IN_MESSAGE = re.compile(r"word (\d+) ")


def _conversion_problem(tiers: TierSet, message: str) -> TierProblem:
    """A TierError from tiers_to_markup: on the word it names, else over the whole span."""
    found = _WORD_IN_MESSAGE.search(message)
    words = tiers.interval_tier(WORDS)
    if found and words is not None and 0 < int(found.group(1)) <= len(words.items):
        word = words.items[int(found.group(1)) - 1]
        return TierProblem(WORDS, word.start, word.end, message)
    return TierProblem(WORDS, tiers.xmin, tiers.xmax, message)


def _placed(problem: Problem, tiers: TierSet, markup: Markup) -> TierProblem:
    """Where a check_markup problem goes: the tier of its attribute, at the item on its
    word; word-level problems (a phrase without an accent, no final tone) on the tones."""
    words = tiers.interval_tier(WORDS)
    index = problem.line - 1
    if words is None or not 0 <= index < len(words.items):
        return TierProblem(WORDS, tiers.xmin, tiers.xmax, problem.message)
    word = words.items[index]
    attributes = markup.words[index].attributes
    k = problem.column - 2
    if 0 <= k < len(attributes):
        attribute = attributes[k]
        name = _tier_of(tiers, attribute.name, attribute.value)
    else:
        name = "tones" if tiers.get("tones") is not None and problem.expected else WORDS
        if "phrase" in problem.message and "no pitch accent" in problem.message:
            return TierProblem(name, word.start, _phrase_end(words, index, problem.token),
                               problem.message)
    return _at_word(tiers, name, word, problem.message)


def _tier_of(tiers: TierSet, attribute: str, value: str | None) -> str:
    names = ATTRIBUTE_TIERS.get(attribute, ())
    if len(names) == 2:  # an underliner tier and a baton tier
        names = (names[1],) if value is not None and is_baton(value) else (names[0],)
    return next((n for n in names if tiers.get(n) is not None), WORDS)


def _phrase_end(words: IntervalTier, first: int, text: str) -> float:
    last = min(len(words.items), first + len(text.split())) - 1
    return words.items[last].end


def _at_word(tiers: TierSet, name: str, word: Interval, message: str) -> TierProblem:
    """On the item of tier ``name`` that lies on ``word`` (the word's span if none)."""
    tier = tiers.get(name)
    for item in tier.items if tier is not None and name != WORDS else ():
        start, end = item_span(item)
        on_word = (word.start < start <= word.end) if start == end else \
            (start < word.end and word.start < end)
        if on_word:
            return TierProblem(name, start, end, message)
    return TierProblem(name, word.start, word.end, message)
