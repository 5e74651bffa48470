"""The paper's rules for RUTH markup, checked all at once.

ToBI (as the paper uses it): an utterance is one or more phrases; a phrase ends at a word
whose ``tone`` is a phrase accent or boundary tone and holds at least one pitch accent; a
``register`` sets the pitch range of a phrase from its first word. Facial actions: per
channel (brow, smile, jog) at most one underliner is open at a time, a valued label opens
it and a bare tag ends it on the word that carries the tag; batons (labels ending in
``*``) only on accented words; ``(blink)`` is a bare tag. Attributes the paper does not
define are carried through untouched. Every problem is reported, not just the first, so
one run of the checker lists everything to fix.
"""

from __future__ import annotations

from collections.abc import Iterator

from ruth_engine.errors import MarkupError, Problem
from ruth_engine.markup.model import Attribute, Markup, Word
from ruth_engine.vocab import (
    ACCENTS, ACTION_CODES, FINAL_TONES, INITIAL_TONES, REGISTERS, TONES, Channel,
    accepted_labels, is_baton,
)

_PROSODY_INVENTORIES: dict[str, tuple[str, ...]] = {
    "accent": ACCENTS,
    "tone": TONES,
    "register": tuple(REGISTERS),
}
_UNDERLINER_CHANNELS: tuple[Channel, ...] = tuple(ACTION_CODES)
_CHANNEL_NAMES: dict[str, Channel] = {c.value: c for c in _UNDERLINER_CHANNELS}


def validate(markup: Markup) -> None:
    """Raise MarkupError holding every problem, if there is any."""
    problems = check_markup(markup)
    if problems:
        raise MarkupError(problems)


def check_markup(markup: Markup) -> list[Problem]:
    """Every problem with ``markup``, in file order; an empty list means it is valid."""
    if not markup.words:
        return [Problem(markup.source, 1, 1, "",
                        "the utterance has no words; RUTH needs at least one word")]
    spans = phrase_spans(markup)
    problems: list[Problem] = []
    for word in markup.words:
        problems += _word_problems(word, markup.source)
    problems += _placement_problems(markup, spans)
    for channel in _UNDERLINER_CHANNELS:
        problems += _underliner_problems(markup, channel)
    problems += _phrase_problems(markup, spans)
    return sorted(problems, key=lambda p: (p.line, p.column))


def phrase_spans(markup: Markup) -> list[tuple[int, int]]:
    """Inclusive word-index ranges of the phrases; trailing words without a final tone
    still form a (faulty) last phrase, so that every word belongs to one."""
    spans: list[tuple[int, int]] = []
    start = 0
    for index, word in enumerate(markup.words):
        if word.value("tone") in FINAL_TONES:
            spans.append((start, index))
            start = index + 1
    if start < len(markup.words):
        spans.append((start, len(markup.words) - 1))
    return spans


def _at(source: str, where: Word | Attribute, token: str, message: str,
        expected: tuple[str, ...] = ()) -> Problem:
    return Problem(source, where.line, where.column, token, message, expected)


def _written(attribute: Attribute) -> str:
    """The attribute's value as written, or the bare tag itself."""
    return f"({attribute.name})" if attribute.value is None else attribute.value


def _word_problems(word: Word, source: str) -> list[Problem]:
    problems: list[Problem] = []
    if not word.text.strip():
        problems.append(_at(source, word, word.text, "a word must have some text"))
    seen: dict[str, Attribute] = {}
    for attribute in word.attributes:
        first = seen.setdefault(attribute.name, attribute)
        if first is not attribute:
            problems.append(_at(source, attribute, _written(attribute),
                                f"{attribute.name!r} given twice on word {word.text!r}"
                                f" (first at line {first.line}, column {first.column})"))
        problem = _value_problem(word, attribute, source)
        if problem is not None:
            problems.append(problem)
    return problems


def _value_problem(word: Word, attribute: Attribute, source: str) -> Problem | None:
    name, value = attribute.name, attribute.value
    if name in _PROSODY_INVENTORIES:
        inventory = _PROSODY_INVENTORIES[name]
        if value is None:
            return _at(source, attribute, _written(attribute),
                       f"{name!r} on word {word.text!r} needs a value", inventory)
        if value not in inventory:
            return _at(source, attribute, value, f"unknown {name} on word {word.text!r}",
                       inventory)
    elif name == Channel.BLINK.value and value is not None:
        return _at(source, attribute, value,
                   f"blink on word {word.text!r} is a bare tag and takes no value",
                   ("(blink)",))
    elif name in _CHANNEL_NAMES and value is not None:
        labels = accepted_labels(_CHANNEL_NAMES[name])
        if value not in labels:
            return _at(source, attribute, value, f"unknown {name} code on word {word.text!r}",
                       labels)
        if is_baton(value) and not word.has("accent"):
            return _at(source, attribute, value,
                       f"baton {value!r} on word {word.text!r} needs a pitch accent on the"
                       " same word: batons synchronise with an accented syllable")
    return None


def _placement_problems(markup: Markup, spans: list[tuple[int, int]]) -> list[Problem]:
    """A register, or an initial tone, anywhere but on the first word of its phrase."""
    problems: list[Problem] = []
    for start, end in spans:
        first = markup.words[start].text
        for word in markup.words[start + 1:end + 1]:
            problems += _misplaced(word, first, markup.source)
    return problems


def _misplaced(word: Word, first: str, source: str) -> Iterator[Problem]:
    register = word.get("register")
    if register is not None:
        yield _at(source, register, _written(register),
                  f"a register sets the pitch range of a whole phrase and must be on its"
                  f" first word ({first!r}), not on {word.text!r}")
    tone = word.get("tone")
    if tone is not None and tone.value in INITIAL_TONES:
        yield _at(source, tone, tone.value,
                  f"initial tone {tone.value!r} may stand only on a phrase's first word"
                  f" ({first!r}), not on {word.text!r}")


def _underliner_problems(markup: Markup, channel: Channel) -> list[Problem]:
    """Pair each opening label with the bare tag that ends it, one open at a time."""
    problems: list[Problem] = []
    opened: tuple[Word, Attribute] | None = None
    for word in markup.words:
        attribute = word.get(channel.value)
        if attribute is None:
            continue
        if attribute.value is None:
            if opened is None:
                problems.append(_nothing_open(word, attribute, markup.source))
            opened = None
        elif attribute.value in ACTION_CODES[channel]:
            if opened is not None:
                problems.append(_already_open(word, attribute, opened, markup.source))
            else:
                opened = (word, attribute)
    if opened is not None:
        problems.append(_never_closed(opened, markup.source))
    return problems


def _nothing_open(word: Word, attribute: Attribute, source: str) -> Problem:
    name = attribute.name
    return _at(source, attribute, _written(attribute),
               f"bare ({name}) on word {word.text!r} ends a {name} underliner,"
               f" but none is open")


def _already_open(word: Word, attribute: Attribute, opened: tuple[Word, Attribute],
                  source: str) -> Problem:
    name = attribute.name
    first_word, first = opened
    return _at(source, attribute, _written(attribute),
               f"{name} underliner {attribute.value!r} opens on word {word.text!r} while"
               f" {first.value!r}, opened on {first_word.text!r} at line {first.line},"
               f" column {first.column}, is still open; end that one first with a bare"
               f" ({name})")


def _never_closed(opened: tuple[Word, Attribute], source: str) -> Problem:
    word, attribute = opened
    name = attribute.name
    return _at(source, attribute, _written(attribute),
               f"{name} underliner {attribute.value!r} opened on word {word.text!r} is never"
               f" closed; end it with a bare ({name}) on its last word")


def _phrase_problems(markup: Markup, spans: list[tuple[int, int]]) -> list[Problem]:
    problems = _final_tone_problems(markup)
    for start, end in spans:
        words = markup.words[start:end + 1]
        if not any(word.has("accent") for word in words):
            text = " ".join(word.text for word in words)
            problems.append(_at(markup.source, words[0], text,
                                f"phrase {text!r} has no pitch accent; every phrase needs"
                                " at least one", ACCENTS))
    return problems


def _final_tone_problems(markup: Markup) -> list[Problem]:
    last = markup.words[-1]
    tone = last.value("tone")
    if tone in FINAL_TONES or (tone is not None and tone not in TONES):
        return []  # ends a phrase, or an unknown tone that is reported already
    return [_at(markup.source, last, last.text,
                f"the utterance must end with a phrase-final tone, but its last word"
                f" {last.text!r} has none", FINAL_TONES)]
