"""Syllables with lexical stress from Festival's CMU lexicon (and its letter-to-sound
rules for words the lexicon lacks), through ``lex.lookup``."""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

from ruth_engine.errors import FestivalError
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.speech.scheme import scheme_string

_SYLLABLE = re.compile(r"\(\(([a-z0-9 ]+)\) ([0-9])\)")


@dataclass(frozen=True)
class LexSyllable:
    phones: tuple[str, ...]  # Festival's radio phone set, lower case ("ax" included)
    stress: int  # 0 or 1


Pronunciation = tuple[LexSyllable, ...]


def lookup(words: Sequence[str], festival: FestivalProcess) -> dict[str, Pronunciation]:
    """Each distinct word's syllables, in one Festival request."""
    distinct = sorted(set(words))
    if not distinct:
        return {}
    call = "\n".join(
        f'(format t "RUTH\\t%s\\tLEX\\t%s\\t%l\\n" ruth_id {scheme_string(w)} '
        f"(lex.lookup {scheme_string(w)} nil))" for w in distinct)
    found: dict[str, Pronunciation] = {}
    for fields in festival.request(call, timeout_s=10 + 0.05 * len(distinct)):
        if len(fields) == 3 and fields[0] == "LEX":
            found[fields[1]] = parse_entry(fields[2])
    missing = [w for w in distinct if not found.get(w)]
    if missing:
        raise FestivalError(f"Festival's lexicon gave no pronunciation for {missing}")
    return found


def parse_entry(text: str) -> Pronunciation:
    """``("omelet" nil (((aa m) 1) ((l ax t) 0)))`` -> its syllables."""
    return tuple(LexSyllable(tuple(phones.split()), min(int(stress), 1))
                 for phones, stress in _SYLLABLE.findall(text))


def sphinx_phones(pronunciation: Pronunciation) -> str:
    """The pronunciation in pocketsphinx's dictionary notation (CMU ARPAbet, upper case)."""
    return " ".join(_TO_CMU.get(p, p).upper() for s in pronunciation for p in s.phones)


# Festival's radio phone set has a few phones CMUdict lacks.
_TO_CMU = {"ax": "ah", "axr": "er", "el": "l", "em": "m", "en": "n", "pau": "sil"}


def same_phone(lexicon_phone: str, aligned_phone: str) -> bool:
    return _TO_CMU.get(lexicon_phone, lexicon_phone) == aligned_phone
