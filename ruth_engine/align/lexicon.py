"""Syllables with lexical stress from Festival's CMU lexicon (and its letter-to-sound
rules for words the lexicon lacks), through ``lex.lookup``."""

from __future__ import annotations

import re
import weakref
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


# What each running Festival child said of each word, kept for the child's life (a fresh
# child, after a failure, asks again): every voice RUTH speaks with uses Festival's CMU
# lexicon (ruth_engine.speech.voices), so a child's answers stay what they were. A coding
# timed again after a relabel in the workbench asks for the same few words every time.
_said: weakref.WeakKeyDictionary[FestivalProcess, tuple[int, dict[str, Pronunciation]]] = \
    weakref.WeakKeyDictionary()


def lookup(words: Sequence[str], festival: FestivalProcess) -> dict[str, Pronunciation]:
    """Each distinct word's syllables, in one Festival request (none for the words this
    child was asked before)."""
    distinct = sorted(set(words))
    if not distinct:
        return {}
    known = _known(festival)
    asked = [w for w in distinct if w not in known]
    if asked:
        call = "\n".join(
            f'(format t "RUTH\\t%s\\tLEX\\t%s\\t%l\\n" ruth_id {scheme_string(w)} '
            f"(lex.lookup {scheme_string(w)} nil))" for w in asked)
        found: dict[str, Pronunciation] = {}
        for fields in festival.request(call, timeout_s=10 + 0.05 * len(asked)):
            if len(fields) == 3 and fields[0] == "LEX":
                found[fields[1]] = parse_entry(fields[2])
        known = _known(festival)  # (of the child that answered, if it was started anew)
        known.update((w, p) for w, p in found.items() if p)
    missing = [w for w in distinct if not known.get(w)]
    if any("'" in w for w in missing):
        known.update(_apostrophes(missing, festival))
        missing = [w for w in distinct if not known.get(w)]
    if missing:
        raise FestivalError(f"Festival's lexicon gave no pronunciation for {missing}")
    return {w: known[w] for w in distinct}


_SIBILANTS = frozenset("s z sh zh ch jh".split())
_VOICELESS = frozenset("p t k f th".split())


def _apostrophes(words: Sequence[str], festival: FestivalProcess) -> dict[str, Pronunciation]:
    """Festival's letter-to-sound rules give nothing for a word with an apostrophe that its
    lexicon lacks (LibriVox's sonnet: "beauty's", "feed'st"): a possessive "'s" is said as
    its stem and the ending ("beauty" + z, "world" + z, "light" + s, "rose" + ih z), any
    other such word as its letters without the apostrophe ("feedst")."""
    stems = {w: w[:-2] for w in words if w.endswith("'s") and w[:-2].isalpha()}
    bare = {w: w.replace("'", "") for w in words
            if w not in stems and "'" in w and w.replace("'", "").isalpha()}
    try:
        said = lookup(sorted(set(stems.values()) | set(bare.values())), festival)
    except FestivalError:
        return {}
    out = {w: said[b] for w, b in bare.items()}
    for word, stem in stems.items():
        *first, last = said[stem]
        end = last.phones[-1] if last.phones else ""
        out[word] = tuple(first) + (
            (last, LexSyllable(("ih", "z"), 0)) if end in _SIBILANTS else
            (LexSyllable(last.phones + ("s" if end in _VOICELESS else "z",), last.stress),))
    return out


def _known(festival: FestivalProcess) -> dict[str, Pronunciation]:
    """The words the running child of ``festival`` has answered for."""
    started = festival.started
    kept = _said.get(festival)
    if kept is None or kept[0] != started:
        kept = (started, {})
        _said[festival] = kept
    return kept[1]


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
