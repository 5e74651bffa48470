"""pocketsphinx's words and phones + the lexicon's syllables -> a bare timed utterance
(no accents, no tones: :mod:`.prosody` adds what the markup says)."""

from __future__ import annotations

from collections.abc import Sequence

from ruth_engine.align.errors import AlignmentError
from ruth_engine.align.lexicon import Pronunciation
from ruth_engine.align.sphinx import SphinxAlignment, SphinxPhone
from ruth_engine.align.syllables import syllable_of_phones
from ruth_engine.speech.readback import VOWELS
from ruth_engine.timed import TimedPhone, TimedSyllable, TimedUtterance, TimedWord


def bare_utterance(texts: Sequence[str], owner: Sequence[int], parts: Sequence[str],
                   alignment: SphinxAlignment, lexicon: dict[str, Pronunciation],
                   duration: float) -> TimedUtterance:
    """``texts[i]`` is markup word i; aligned word j is ``parts[j]``, said for ``owner[j]``."""
    by_part: dict[int, list[SphinxPhone]] = {}
    for phone in alignment.phones:
        if phone.word is not None:
            by_part.setdefault(phone.word, []).append(phone)
    syllables: list[TimedSyllable] = []
    phone_syllable: dict[int, int] = {}  # id of a SphinxPhone -> global syllable index
    for j, part in enumerate(parts):
        mine = by_part.get(j, [])
        if not mine:
            raise AlignmentError(f"the word {part!r} got no sound in the alignment")
        for k, group in _groups(mine, syllable_of_phones([p.phone for p in mine], lexicon[part])):
            for phone in group:
                phone_syllable[id(phone)] = len(syllables)
            syllables.append(_syllable(owner[j], group, lexicon[part][k].stress))
    words = tuple(_word(text, [s for s in syllables if s.word == i])
                  for i, text in enumerate(texts))
    phones = _phones(alignment.phones, phone_syllable, syllables, duration)
    return TimedUtterance(words, tuple(syllables), phones, (), (), duration)


def _groups(phones: list[SphinxPhone], indices: list[int]) -> list[tuple[int, list[SphinxPhone]]]:
    groups: list[tuple[int, list[SphinxPhone]]] = []
    for phone, k in zip(phones, indices):
        if groups and groups[-1][0] == k:
            groups[-1][1].append(phone)
        else:
            groups.append((k, [phone]))
    return groups


def _syllable(word: int, phones: list[SphinxPhone], stress: int) -> TimedSyllable:
    start, end = phones[0].start, phones[-1].end
    vowel = next(((p.start, p.end) for p in phones if p.phone in VOWELS), (start, end))
    return TimedSyllable(word, start, end, stress, None, vowel[0], vowel[1])


def _word(text: str, syllables: list[TimedSyllable]) -> TimedWord:
    if not syllables:
        raise AlignmentError(f"the word {text!r} got no sound in the alignment")
    return TimedWord(text, syllables[0].start, syllables[-1].end, 1)


def _phones(aligned: Sequence[SphinxPhone], phone_syllable: dict[int, int],
            syllables: list[TimedSyllable], duration: float) -> tuple[TimedPhone, ...]:
    """Phones tiling 0..duration, neighbouring pauses merged into one ``pau``."""
    out: list[TimedPhone] = []
    for p in aligned:
        syl = phone_syllable.get(id(p))
        if out and out[-1].end < p.start:
            _append(out, TimedPhone("pau", out[-1].end, p.start, None, None))
        phone = (TimedPhone("pau", p.start, p.end, None, None) if syl is None
                 else TimedPhone(p.phone, p.start, p.end, syl, syllables[syl].word))
        _append(out, phone)
    if not out or out[0].start > 0.0:
        out.insert(0, TimedPhone("pau", 0.0, out[0].start if out else duration, None, None))
    if out[-1].end < duration:
        _append(out, TimedPhone("pau", out[-1].end, duration, None, None))
    return tuple(out)


def _append(out: list[TimedPhone], phone: TimedPhone) -> None:
    if out and phone.phone == "pau" and out[-1].phone == "pau":
        out[-1] = TimedPhone("pau", out[-1].start, phone.end, None, None)
    else:
        out.append(phone)
