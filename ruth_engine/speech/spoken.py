"""From markup words to the words Festival is asked to say.

Festival's Words utterance skips the tokeniser: a word it has no letter-to-sound rule
for ("well-known", "500", "café") silently comes out as nothing. So each markup word is
turned here into one or more plain lower-case words, or refused with a clear error: a
hostile word such as ``") (system "rm") ("`` never gets as far as Festival.
"""

from __future__ import annotations

import re
import unicodedata
from dataclasses import dataclass

from ruth_engine.errors import MarkupError, Problem
from ruth_engine.markup.model import Markup, Word
from ruth_engine.numbers import spell_number

MAX_WORD_CHARS = 100  # the longest English words have about 45 letters
_ALLOWED = re.compile(r"[a-z0-9'.,\-]+")
_PART = re.compile(r"[a-z']+|[0-9]+(?:,[0-9]{3})*(?:\.[0-9]+)?")
POS_VALUE = re.compile(r"[a-z$]{1,6}")  # Festival's part-of-speech tags: nn, vb, jj, ...


@dataclass(frozen=True)
class SpokenWord:
    """The Festival words that say one markup word."""

    markup_index: int
    parts: tuple[str, ...]


def spoken_words(markup: Markup) -> tuple[SpokenWord, ...]:
    """Every markup word as Festival words; one MarkupError listing every word refused."""
    spoken: list[SpokenWord] = []
    problems: list[Problem] = []
    for index, word in enumerate(markup.words):
        parts, problem = _parts(word, markup.source)
        if problem is not None:
            problems.append(problem)
        spoken.append(SpokenWord(index, parts))
    problems.extend(_pos_problems(markup))
    if problems:
        raise MarkupError(problems)
    return tuple(spoken)


def _parts(word: Word, source: str) -> tuple[tuple[str, ...], Problem | None]:
    if len(word.text) > MAX_WORD_CHARS:
        return (), Problem(source, word.line, word.column, word.text[:20] + "...",
                           f"word of {len(word.text)} characters cannot be spoken: at most "
                           f"{MAX_WORD_CHARS}")
    plain = _plain(word.text)
    parts: list[str] = []
    if _ALLOWED.fullmatch(plain):
        for piece in _PART.findall(plain):
            parts.extend(spell_number(piece) if piece[0].isdigit() else [piece.strip("'")])
    parts = [p for p in parts if p]
    if parts:
        return tuple(parts), None
    return (), Problem(
        source, word.line, word.column, word.text,
        "word cannot be spoken: a word is letters, digits, apostrophes, hyphens, commas and periods",
    )


def _plain(text: str) -> str:
    decomposed = unicodedata.normalize("NFKD", text)
    return "".join(c for c in decomposed if not unicodedata.combining(c)).lower()


def _pos_problems(markup: Markup) -> list[Problem]:
    problems = []
    for word in markup.words:
        attribute = word.get("pos")
        if attribute is not None and not POS_VALUE.fullmatch(attribute.value or ""):
            problems.append(Problem(
                markup.source, attribute.line, attribute.column, attribute.value or "",
                "a part-of-speech tag for Festival is 1 to 6 lower-case letters",
                ("nn", "vb", "jj", "in", "dt"),
            ))
    return problems
