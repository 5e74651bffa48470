"""Alignment in any language eSpeak speaks: Praat's ``To TextGrid (align)`` through
parselmouth (a SpeechSynthesizer, the Sound and a one-interval TextGrid of the transcript;
Praat synthesises the text with eSpeak and aligns it to the recording by DTW).

Praat gives words and IPA phones (empty intervals are pauses). For the schedule each
phone becomes the nearest ARPAbet phone (its lip shape is what the face needs: ``ʀ`` is
``r``, ``ç`` is ``hh``, ``y`` is ``uw``, ...); each vowel not directly after another vowel
starts a syllable (a consonant between two vowels opens the second syllable, the rest
close the first); the stressed syllable is the language's usual one
(:func:`.languages.stressed_syllable`). All three are approximations, documented in
docs/alignment.md.
"""

from __future__ import annotations

import unicodedata
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ruth_engine.align.errors import AlignmentError
from ruth_engine.align.languages import stressed_syllable
from ruth_engine.speech.readback import VOWELS
from ruth_engine.timed import TimedPhone, TimedSyllable, TimedUtterance, TimedWord

SILENCE_DB = -35.0  # Praat's silence threshold, and its shortest silent / sounding parts
MIN_SILENT_S = 0.1
MIN_SOUNDING_S = 0.1
LONGEST_PHONE_S = 1.0
# A word of at least this many letters that eSpeak reads as fewer than one sound for every
# LETTERS_PER_SOUND of them: eSpeak cannot read most of its characters (Japanese kanji: eSpeak
# reads kana; "真っ昼間なのに..." came out as 't', 'aa', aligned to 0.1 ms). Spelling is never
# that far from sound in eSpeak's alphabets: French "eaux" is 4 letters for 1 sound.
UNREAD_MIN_LETTERS = 5
LETTERS_PER_SOUND = 5
SYNTH_RATE_HZ = 44100  # the SpeechSynthesizer's own

# IPA (eSpeak's, as Praat writes it) -> the nearest ARPAbet phone of Festival's radio set.
IPA_TO_ARPABET = {
    "i": "iy", "ɪ": "ih", "e": "ey", "ɛ": "eh", "æ": "ae", "a": "aa", "ɑ": "aa", "ɒ": "ao",
    "ɔ": "ao", "o": "ow", "ʊ": "uh", "u": "uw", "ʌ": "ah", "ə": "ah", "ɐ": "ah", "ɜ": "er",
    "ɚ": "er", "ɝ": "er", "y": "uw", "ʏ": "uh", "ø": "ow", "œ": "ao", "ɤ": "ah", "ɯ": "uw",
    "ɨ": "ih", "ʉ": "uw", "ɵ": "ow", "ɘ": "ah", "ɞ": "ah", "ɶ": "ao", "?": "ah",
    "aɪ": "ay", "ai": "ay", "aʊ": "aw", "au": "aw", "ɔɪ": "oy", "ɔʏ": "oy", "oi": "oy",
    "eɪ": "ey", "ei": "ey", "oʊ": "ow", "əʊ": "ow", "ou": "ow",
    "p": "p", "b": "b", "m": "m", "ɱ": "m", "f": "f", "v": "v", "ɸ": "f", "β": "v",
    "ʋ": "v", "θ": "th", "ð": "dh", "t": "t", "d": "d", "ʈ": "t", "ɖ": "d", "n": "n",
    "ɳ": "n", "ɲ": "n", "s": "s", "z": "z", "ʃ": "sh", "ʒ": "zh", "ɕ": "sh", "ʑ": "zh",
    "ʂ": "sh", "ʐ": "zh", "tʃ": "ch", "dʒ": "jh", "ts": "s", "dz": "z", "pf": "f",
    "k": "k", "g": "g", "ɡ": "g", "c": "k", "ɟ": "g", "q": "k", "ŋ": "ng", "ɴ": "ng",
    "h": "hh", "ɦ": "hh", "x": "hh", "ç": "hh", "χ": "hh", "ħ": "hh", "ʕ": "hh",
    "ʔ": "hh", "ɣ": "g", "ʁ": "r", "ʀ": "r", "r": "r", "ɾ": "dx", "ɹ": "r", "ɻ": "r",
    "l": "l", "ɫ": "l", "ɭ": "l", "ʎ": "l", "ɬ": "l", "ɮ": "l", "j": "y", "ɥ": "y",
    "w": "w", "ʍ": "w",
}
# Length, stress, tone and the like: dropped before the lookup.
_MODIFIERS = set("ːˑˈˌʰʲʷˠˤ˞ⁿˡ'-_:;.,0123456789")


@dataclass(frozen=True)
class PraatPhone:
    label: str  # as Praat wrote it (IPA)
    phone: str  # the nearest ARPAbet phone
    start: float
    end: float


@dataclass(frozen=True)
class PraatWord:
    text: str  # as Praat wrote it (the transcript's token)
    start: float
    end: float
    phones: tuple[PraatPhone, ...]


def arpabet(label: str) -> str:
    """The nearest ARPAbet phone of an IPA label ("ʀ" -> "r", "aɪ" -> "ay")."""
    plain = "".join(c for c in label if c not in _MODIFIERS)
    if plain in IPA_TO_ARPABET:  # before decomposing: "ç" is not "c" + cedilla here
        return IPA_TO_ARPABET[plain]
    base = "".join(c for c in unicodedata.normalize("NFD", plain)
                   if not unicodedata.combining(c))
    if base in IPA_TO_ARPABET:
        return IPA_TO_ARPABET[base]
    for size in (2, 1):
        if base[:size] in IPA_TO_ARPABET:
            return IPA_TO_ARPABET[base[:size]]
    return "ah" if not base else "hh"  # an unknown sound: a neutral, open mouth


def praat_words(samples: npt.NDArray[np.float32], rate: int, text: str,
                language: str) -> list[PraatWord]:
    """Praat's words and phones for ``text`` spoken in ``samples`` (n,)."""
    import parselmouth
    from parselmouth.praat import call

    sound = parselmouth.Sound(np.asarray(samples, dtype=np.float64), sampling_frequency=rate)
    try:
        if rate != SYNTH_RATE_HZ:  # the synthesiser's and the sound's rates must be equal
            sound = call(sound, "Resample", SYNTH_RATE_HZ, 50)
        synth = call("Create SpeechSynthesizer", language, "Male1")
        grid = call(sound, "To TextGrid", "sentence", "")
        call(grid, "Set interval text", 1, 1, text)
        aligned = call([synth, sound, grid], "To TextGrid (align)", 1, 1, 1, SILENCE_DB,
                       MIN_SILENT_S, MIN_SOUNDING_S)
    except parselmouth.PraatError as exc:
        raise AlignmentError(f"Praat's aligner ({language}) failed: "
                             f"{str(exc).strip().splitlines()[0]}") from exc
    tiers = {str(call(aligned, "Get tier name", t)): t
             for t in range(1, int(call(aligned, "Get number of tiers")) + 1)}
    if "word" not in tiers or "phoneme" not in tiers:
        raise AlignmentError(f"Praat's aligner gave tiers {sorted(tiers)}, not word and phoneme")
    phones = [PraatPhone(label, arpabet(label), start, end)
              for start, end, label in _intervals(aligned, tiers["phoneme"]) if label]
    starts = [(start, label) for start, _, label in _intervals(aligned, tiers["word"]) if label]
    return words_of(starts, phones)


def words_of(starts: Sequence[tuple[float, str]], phones: Sequence[PraatPhone]) -> list[PraatWord]:
    """Each phone to the last word that starts at or before it; a word ends with its last
    phone. Praat's own word tier ends a word at the first phone eSpeak writes no IPA for
    (Italian's short vowel between 'p' and 'r', "premere": p, '', r, ...), which left
    such words 0-40 ms long and their other phones outside every word."""
    words = []
    for k, (start, label) in enumerate(starts):
        until = starts[k + 1][0] if k + 1 < len(starts) else float("inf")
        mine = tuple(p for p in phones if start - 1e-6 <= p.start < until - 1e-6)
        words.append(PraatWord(label, start, mine[-1].end if mine else start, mine))
    return words


def _intervals(grid: object, tier: int) -> list[tuple[float, float, str]]:
    from parselmouth.praat import call as praat

    n = int(praat(grid, "Get number of intervals", tier))
    return [(round(float(praat(grid, "Get start time of interval", tier, i)), 6),
             round(float(praat(grid, "Get end time of interval", tier, i)), 6),
             str(praat(grid, "Get label of interval", tier, i)).strip()) for i in range(1, n + 1)]


SOUNDLESS_S = 0.01  # the span given, with ``force``, to a word Praat gave no sound


def praat_utterance(texts: Sequence[str], aligned: Sequence[PraatWord], language: str,
                    duration: float, source: str, force: bool = False) -> TimedUtterance:
    """The timed utterance of markup words ``texts`` from Praat's words, one for one.
    ``force``: a word Praat gave no sound is kept, :data:`SOUNDLESS_S` long at its start
    (one neutral vowel), where it would be refused (:func:`soundless`)."""
    aligned = unjoined(aligned, texts)
    if force:
        aligned = [_kept(w, duration) if _soundless(w) else w for w in aligned]
    if len(aligned) != len(texts):
        raise AlignmentError(
            f"{source}: Praat's aligner found {len(aligned)} words where the transcript has "
            f"{len(texts)} ({' '.join(w.text for w in aligned)!r} for {' '.join(texts)!r})")
    syllables: list[TimedSyllable] = []
    words: list[TimedWord] = []
    phones: list[TimedPhone] = []
    for i, (text, word) in enumerate(zip(texts, aligned)):
        letters = sum(ch.isalpha() for ch in text)
        if letters >= UNREAD_MIN_LETTERS and len(word.phones) * LETTERS_PER_SOUND < letters:
            said = " ".join(p.label for p in word.phones) or "nothing"
            raise AlignmentError(
                f"{source}: word {i + 1} {text!r} has {letters} letters, and eSpeak's {language} "
                f"reads it as {len(word.phones)} sounds ({said}): it cannot read most of its "
                f"characters (eSpeak's Japanese reads kana, not kanji): write the word as "
                f"eSpeak reads it, or give a coding with the word's times (--textgrid)")
        if _soundless(word):
            raise AlignmentError(f"{source}: word {i + 1} {text!r} got no sound in the alignment "
                                 f"(--force aligns anyway and marks it)")
        for p in word.phones:
            if p.end - p.start > LONGEST_PHONE_S and not force:  # with force: the report's
                raise AlignmentError(
                    f"{source}: the transcript does not fit the recording: phone {p.label!r} "
                    f"of word {i + 1} {text!r} would last {p.end - p.start:.2f} s at "
                    f"{p.start:.2f} s (at most {LONGEST_PHONE_S:.1f} s is plausible) (--force "
                    f"aligns anyway and marks the word)")
        groups = syllable_groups([p.phone for p in word.phones])
        stressed = stressed_syllable(language, len(groups))
        first = len(syllables)
        for k, group in enumerate(groups):
            mine = [word.phones[j] for j in group]
            vowel = next(((p.start, p.end) for p in mine if p.phone in VOWELS),
                         (mine[0].start, mine[-1].end))
            syllables.append(TimedSyllable(i, mine[0].start, mine[-1].end, int(k == stressed),
                                           None, vowel[0], vowel[1]))
            phones.extend(TimedPhone(p.phone, p.start, p.end, len(syllables) - 1, i)
                          for p in mine)
        words.append(TimedWord(text, syllables[first].start, syllables[-1].end, 1))
    return TimedUtterance(tuple(words), tuple(syllables), _tiled(phones, duration), (), (),
                          duration)


def _kept(word: PraatWord, duration: float) -> PraatWord:
    """A word Praat gave no sound, :data:`SOUNDLESS_S` long (one neutral vowel) where it
    would start."""
    start = min(word.start, duration - SOUNDLESS_S)
    return PraatWord(word.text, start, start + SOUNDLESS_S,
                     (PraatPhone("", "ah", start, start + SOUNDLESS_S),))


def _soundless(word: PraatWord) -> bool:
    return word.end - word.start <= 0.0 or not word.phones


def soundless(aligned: Sequence[PraatWord], texts: Sequence[str]) -> list[int]:
    """The indices of the words Praat gave no sound (no phone, or no time)."""
    return [i for i, w in enumerate(unjoined(aligned, texts)) if _soundless(w)]


def unjoined(aligned: Sequence[PraatWord], texts: Sequence[str]) -> list[PraatWord]:
    """Praat's words, one per transcript word: eSpeak says some pairs as one word, and
    Praat's word tier then has one interval for both (English "in the": ɪ n ð ə), which
    refused every English sentence with "in the". Such a word's phones are shared out in
    order, in proportion to each word's letters, at least one phone each (an
    approximation: the boundary inside is not measured). Unchanged where the counts do not
    come out (the caller refuses, naming both)."""
    out: list[PraatWord] = []
    for word in aligned:
        count = len(word.text.split())
        mine = texts[len(out):len(out) + count]
        if count < 2 or len(word.phones) < count or len(mine) < count:
            out.append(word)
            continue
        letters = [max(sum(ch.isalpha() for ch in t), 1) for t in mine]
        cuts = [0]
        for k in range(1, count):
            share = round(len(word.phones) * sum(letters[:k]) / sum(letters))
            cuts.append(min(max(share, cuts[-1] + 1), len(word.phones) - (count - k)))
        cuts.append(len(word.phones))
        for k, text in enumerate(mine):
            phones = word.phones[cuts[k]:cuts[k + 1]]
            start = word.start if k == 0 else phones[0].start
            out.append(PraatWord(text, start, phones[-1].end, phones))
    return out if len(out) == len(texts) else list(aligned)


def syllable_groups(phones: Sequence[str]) -> list[list[int]]:
    """Phone indices per syllable: a syllable per vowel nucleus (a vowel not right after a
    vowel); of the consonants between two nuclei the last opens the second syllable."""
    nuclei = [j for j, p in enumerate(phones) if p in VOWELS and (j == 0 or phones[j - 1] not in VOWELS)]
    if not nuclei:
        return [list(range(len(phones)))]
    starts = [0]
    for prev, nxt in zip(nuclei, nuclei[1:]):
        last_vowel = prev
        while last_vowel + 1 < nxt and phones[last_vowel + 1] in VOWELS:
            last_vowel += 1
        starts.append(nxt - 1 if nxt - 1 > last_vowel else nxt)
    bounds = starts + [len(phones)]
    return [list(range(a, b)) for a, b in zip(bounds, bounds[1:])]


def _tiled(phones: list[TimedPhone], duration: float) -> tuple[TimedPhone, ...]:
    """Phones tiling 0..duration: the gaps (Praat's pauses) become ``pau``."""
    out: list[TimedPhone] = []
    at = 0.0
    for p in phones:
        start = max(p.start, at)
        if start - at > 1e-6:
            out.append(TimedPhone("pau", at, start, None, None))
        if p.end - start > 1e-6:
            out.append(TimedPhone(p.phone, start, p.end, p.syllable, p.word))
            at = p.end
    if duration - at > 1e-6 or not out:
        out.append(TimedPhone("pau", at, duration, None, None))
    return tuple(out)
