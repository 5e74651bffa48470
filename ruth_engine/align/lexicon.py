"""Syllables with lexical stress from Festival's CMU lexicon (and its letter-to-sound
rules for words the lexicon lacks), through ``lex.lookup``.

A word the lexicon lacks that is a lexicon word with a regular ending ("aligner": "align"
+ "er") or two lexicon words run together ("overwatch") is said as its parts are
(:func:`derived`): the letter-to-sound rules read the letters as they are spelt ("aligner"
as "ax l ay g n er", with the 'g' of the spelling), and the fit check then found a right
transcript's word far worse than the free phone loop (the MFA test speaker's "montreal
forced aligner", 689-3228 worse; docs/alignment.md).
"""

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
        found = _ask(asked, festival)
        known = _known(festival)  # (of the child that answered, if it was started anew)
        known.update(found)
    missing = [w for w in distinct if not known.get(w)]
    if any("'" in w for w in missing):
        known.update(_apostrophes(missing, festival))
        missing = [w for w in distinct if not known.get(w)]
    if missing:
        raise FestivalError(f"Festival's lexicon gave no pronunciation for {missing}")
    return {w: known[w] for w in distinct}


def _ask(words: Sequence[str], festival: FestivalProcess) -> dict[str, Pronunciation]:
    """Festival's entry for each of ``words`` (none where it has none); a word its lexicon
    lacks is said as its parts where it is made of lexicon words (:func:`derived`), else as
    the letter-to-sound rules read it."""
    call = "\n".join(
        f'(format t "RUTH\\t%s\\tLEX\\t%s\\t%l\\t%s\\n" ruth_id {scheme_string(w)} '
        f'(lex.lookup {scheme_string(w)} nil) '
        f'(if (lex.lookup_all {scheme_string(w)}) "lexicon" "rules"))' for w in words)
    found: dict[str, Pronunciation] = {}
    guessed: list[str] = []
    for fields in festival.request(call, timeout_s=10 + 0.05 * len(words)):
        if len(fields) in (3, 4) and fields[0] == "LEX":
            found[fields[1]] = parse_entry(fields[2])
            if fields[3:] == ["rules"]:
                guessed.append(fields[1])
    found = {w: p for w, p in found.items() if p}
    if guessed:
        parts = {w: _parts(w) for w in guessed}
        stems = sorted({q for options in parts.values() for option in options
                        for q, _ in option if q not in found} - set(guessed))
        entries = _lexicon_entries(stems, festival) if stems else {}
        entries.update((w, p) for w, p in found.items() if w not in guessed)
        for word, options in parts.items():
            said = derived(options, entries)
            if said:
                found[word] = said
    return found


def _lexicon_entries(words: Sequence[str], festival: FestivalProcess) -> dict[str, Pronunciation]:
    """Festival's lexicon's own entry for each of ``words`` that it has (no rules)."""
    call = "\n".join(
        f'(format t "RUTH\\t%s\\tLEX\\t%s\\t%l\\n" ruth_id {scheme_string(w)} '
        f"(car (lex.lookup_all {scheme_string(w)})))" for w in words)
    out: dict[str, Pronunciation] = {}
    for fields in festival.request(call, timeout_s=10 + 0.05 * len(words)):
        if len(fields) == 3 and fields[0] == "LEX" and (said := parse_entry(fields[2])):
            out[fields[1]] = said
    return out


# Regular endings: (spelling, what follows the stem). "ED" and "S" are said as the stem's
# end asks ("t"/"d"/"ih d"; "s"/"z"/"ih z"), the others as written.
_ENDINGS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("ers", ("er", "z")), ("er", ("er",)), ("ings", ("ih", "ng", "z")), ("ing", ("ih", "ng")),
    ("ed", ("ED",)), ("es", ("S",)), ("s", ("S",)), ("ly", ("l", "iy")),
    ("ness", ("n", "ax", "s")), ("ment", ("m", "ax", "n", "t")),
    ("ments", ("m", "ax", "n", "t", "s")), ("less", ("l", "ax", "s")), ("ful", ("f", "ax", "l")),
    ("able", ("ax", "b", "ax", "l")))
POSSESSIVE = ("S",)  # "'s", said as a plural's "-s" is
MIN_STEM = 3  # letters of a stem
MIN_WORD = 4  # letters of each word of a compound ("over" + "watch"; not "more" + "no")
# A stem whose last vowel letter is single and followed by one consonant letter doubles
# it before a vowel ending ("run", "runner"), so such a spelling before one lost an 'e'
# ("baker" from "bake").
_SINGLE_CLOSED = re.compile(r"(^|[^aeiou])[aeiou][^aeiouwxy]$")


def _parts(word: str) -> list[list[tuple[str, tuple[str, ...] | None]]]:
    """The ways ``word`` may be made of parts, most likely first: [(stem, ending phones)]
    for a stem and an ending (its spelling undone: "timer" from "time", "runner" from
    "run", "happier" from "happy"), [(first, None), (second, None)] for a compound."""
    options: list[list[tuple[str, tuple[str, ...] | None]]] = []
    if not word.isalpha():
        return options
    for ending, phones in _ENDINGS:
        base = word[:-len(ending)]
        if not word.endswith(ending) or len(base) < MIN_STEM:
            continue
        stems = [base]
        if ending[0] in "aeiou":
            stems.insert(0 if _SINGLE_CLOSED.search(base) else 1, base + "e")
            if len(base) > MIN_STEM and base[-1] == base[-2] and base[-1] not in "aeiouls":
                stems.append(base[:-1])
        if base.endswith("i"):
            stems.append(base[:-1] + "y")
        options += [[(stem, phones)] for stem in stems]
    options += [[(word[:k], None), (word[k:], None)]
                for k in range(len(word) - MIN_WORD, MIN_WORD - 1, -1)]
    return options


def derived(options: Sequence[Sequence[tuple[str, tuple[str, ...] | None]]],
            entries: dict[str, Pronunciation]) -> Pronunciation | None:
    """The first of ``options`` (:func:`_parts`) whose parts all have ``entries``, said as
    its parts: a stem's syllables and its ending (a syllable of its own where the ending
    has a vowel, else added to the stem's last), a compound's words one after the other."""
    for option in options:
        if not all(stem in entries for stem, _ in option):
            continue
        if option[0][1] is None:
            return tuple(s for stem, _ in option for s in entries[stem])
        stem, ending = option[0]
        said = entries[stem]
        assert ending is not None
        *first, last = said
        end = last.phones[-1] if last.phones else ""
        if ending == ("ED",):
            ending = ("ih", "d") if end in ("t", "d") else ("t",) if end in _VOICELESS | {
                "s", "sh", "ch"} else ("d",)
        elif ending == ("S",):
            ending = ("ih", "z") if end in _SIBILANTS else ("s",) if end in _VOICELESS else ("z",)
        if any(p in _VOWELS for p in ending):
            return tuple(said) + (LexSyllable(ending, 0),)
        return tuple(first) + (LexSyllable(last.phones + ending, last.stress),)
    return None


_VOWELS = frozenset("aa ae ah ao aw ax axr ay eh er ey ih iy ow oy uh uw".split())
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
        possessive = derived([[(stem, POSSESSIVE)]], said)
        assert possessive is not None  # (the stem is in said)
        out[word] = possessive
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
