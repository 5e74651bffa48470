"""Would a small edit of the transcript fit the recording better? The check for short words.

The phone loop (:mod:`.fit`) judges a word by its own frames; a dropped, added or changed
function word ("the" for "a", "north wind" for "the north wind") changes a few 10 ms frames
of a reduced vowel, which the loop cannot tell from the model's noise. So the transcript is
also decoded through a grammar that allows, at every place, small edits of it:

- any word of the transcript left out,
- a short function word (:data:`INSERTABLE`) added before or after any word,
- a function word replaced by another of its class (:data:`CLASSES`: articles,
  pronouns, prepositions, conjunctions, auxiliaries).

Every edit costs a probability in the grammar (against 1 for the transcript's own word), so
the decoder takes one only where the audio is explained far better by it. A hesitation
(:data:`FILLERS`: "uh", "um", "hm", held 150 ms at least) may come anywhere at
:data:`FILLER_PENALTY`, and is no edit: speakers hesitate where no transcript writes it.
Two strengths:

- **heard** (``heard_penalty``, 1e-12): an edit the grammar takes at this milder cost stands
  only where the free phone loop (:mod:`.loop`, the same audio with no transcript)
  corroborates it: a word the edit brings in (added, or in place of the transcript's) lies
  inside the recording (not in the padding of :func:`.sphinx.pcm_of`) and the loop heard,
  within 20 ms of its span, one of its phones (any vowel for a word with the reduced vowel
  AH). A word left out needs no corroboration. Without it a mild cost lets the grammar
  explain a breath, a pause or a linking sound by a function word ("mary" preceded by
  "is"; "then at leisure"), which the loop does not hear as that word. A phone the loop
  heard over the transcript's own phone, or over a phone whose near phone it is
  (:data:`NEAR_PHONES`: 'v' for 'dh', a vowel for a post-vocalic 'r' or a stop's
  aspiration), is that phone of the transcript, and corroborates no word added there.
  A word put in place of the transcript's is corroborated by what tells the two apart: a
  phone the transcript's word lacks, or, where the loop heard none of the transcript's
  word's own phones there, a phone they share ("she" -> "he": 'iy' and no 'sh'; but not
  "was" -> "is" where the loop heard 'w' as well as the 'z' both have).
- **taken** (``penalty``, 1e-25): where the milder grammar's edits were not corroborated
  (or the loop could not be decoded), the grammar is decoded again at this cost, and any
  edit it takes stands, except one whose words the loop heard only as the transcript's
  own phones, one of them at least as a near phone of the transcript's phone there: the
  grammar's word then explains an accent (ked's 'dh' of "near the door", heard as 'v':
  "near of the door"), not a word the transcript lacks.

Where an edit stands, the word is named as not fitting: "word 3 'the' at 0.63-0.72 s
sounds like 'a' at 0.64-0.72 s, not 'the' (...)". The costs were calibrated on right and
wrong transcripts (``benchmarks/align_fit.py``, docs/alignment.md).
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from ruth_engine.align.sphinx import (SAMPLE_RATE_HZ, Said, SphinxAlignment, SphinxPhone,
                                      decode_grammar, pronunciations)

DEFAULT_PENALTY = 1e-25
HEARD_PENALTY = 1e-12  # an edit at this cost stands where the phone loop heard it
# Hesitations that speakers add and transcripts leave out: the grammar may say one
# anywhere at this probability, and that is no edit of the transcript. Without them a
# hesitation, a breath or a lengthened sound was explained by a short function word ("an",
# "of", "a") that one loop phone corroborated, and right transcripts of real speakers were
# refused (the MFA set, docs/alignment.md).
FILLER_PENALTY = 1e-8
FILLER_PREFIX = "ruthfiller"  # a grammar word spelt so is a filler; no English word is
# Five phones each, so at least 150 ms (three 10 ms states a phone): a hesitation is held
# longer than a reduced "a" or "an" is said (30-100 ms where the calibration's transcripts
# left one out), so the filler explains a hesitation and not a word the transcript lacks.
# With one-phone fillers ("uh" AH, "um" AH M) two function words dropped from the 30
# recordings' transcripts passed as hesitations (docs/alignment.md).
FILLERS = {"uh": "AH AH AH AH AH", "um": "AH AH AH M M", "hm": "HH M M M M"}
# A transcript's own word of these is a hesitation, not a word of the language.
HESITATIONS = frozenset({"uh", "um", "hm", "hmm", "er", "erm", "ah", "mm", "uhm", "eh"})
HEARD_MARGIN_S = 0.02  # the loop's phones this close to an added word's span count
REDUCED = "AH"  # the reduced vowel: any vowel of the loop corroborates it
VOWELS = frozenset("AA AE AH AO AW AY EH ER EY IH IY OW OY UH UW".split())
# Consonants by manner, place (lips to velum, in order) and voicing, for the near phones.
_CONSONANTS = {
    "P": ("stop", 0, False), "B": ("stop", 0, True), "T": ("stop", 3, False),
    "D": ("stop", 3, True), "K": ("stop", 6, False), "G": ("stop", 6, True),
    "CH": ("affricate", 4, False), "JH": ("affricate", 4, True),
    "F": ("fricative", 1, False), "V": ("fricative", 1, True), "TH": ("fricative", 2, False),
    "DH": ("fricative", 2, True), "S": ("fricative", 3, False), "Z": ("fricative", 3, True),
    "SH": ("fricative", 4, False), "ZH": ("fricative", 4, True),
    "M": ("nasal", 0, True), "N": ("nasal", 3, True), "NG": ("nasal", 6, True),
    "L": ("liquid", 3, True), "R": ("liquid", 4, True), "W": ("glide", 0, True),
    "Y": ("glide", 5, True)}
STOPS = frozenset(p for p, (manner, _, _) in _CONSONANTS.items() if manner == "stop")
# A diphthong glides from one vowel quality to another, which the loop may hear apart (and
# accents move its start: Canadian raising, London's 'ay' and 'ow').
_DIPHTHONGS = {"AY": "AA AE AH IH IY", "AW": "AA AE AH UH UW", "EY": "EH AE IH IY",
               "OW": "AO AH UH UW", "OY": "AO OW IH IY"}


def _one_feature_apart(a: str, b: str) -> bool:
    """The same manner, and either the same place and the other voicing, or the same
    voicing and the next place of that manner ('t' ~ 'd', 'd' ~ 'b', 'th' ~ 'f', 'n' ~ 'm')."""
    (manner, place, voiced), (manner_b, place_b, voiced_b) = _CONSONANTS[a], _CONSONANTS[b]
    if manner != manner_b or a == b:
        return False
    if place == place_b:
        return voiced != voiced_b
    places = sorted({q for m, q, v in _CONSONANTS.values() if m == manner and v == voiced})
    return voiced == voiced_b and abs(places.index(place) - places.index(place_b)) == 1


# What a speaker (or the model) makes of a phone of the transcript, as the free phone loop
# hears it. A consonant as one a single feature away (the same manner; the other voicing,
# or the next place): the confusions listeners make most (Miller and Nicely 1955), and the
# accents' own: th-fronting ('dh' as 'v', 'th' as 'f': London, Cockney, African American
# English, many learners; ked's "near the door"), final devoicing ('d' as 't': German,
# Dutch, Slavic learners; the LibriVox reader's "bud"). An 'r' after a vowel as a vowel
# (r-vocalisation: the non-rhotic accents, "near" as "nee-uh"). A voiceless stop as a
# vowel: its release, aspiration, is a voiceless vowel-like noise (ked's "book" before a
# pause: the loop heard its 'k' as 'k' 'ih' 'b'). A pause as a stop (a stop's closure is
# silence). A diphthong as either of its vowels. A phone the loop heard over the
# transcript's phone, one of that phone's near phones, is the transcript's phone said so,
# not the phone of a word added to it (:func:`_accounted`).
_NEAR_CONSONANTS = {a: frozenset(b for b in _CONSONANTS if _one_feature_apart(a, b))
                    for a in _CONSONANTS}
NEAR_PHONES: dict[str, frozenset[str]] = {
    **_NEAR_CONSONANTS, **{a: _NEAR_CONSONANTS[a] | VOWELS for a in ("R", "P", "T", "K")},
    "PAU": STOPS, **{a: frozenset(parts.split()) for a, parts in _DIPHTHONGS.items()}}
INSERTABLE = ("the", "a", "an", "and", "of", "to", "in", "on", "is", "he", "she", "it", "or",
              "for", "was", "at")
CLASSES = (("the", "a", "an"),
           ("he", "she", "it", "we", "they", "you", "i"),
           ("his", "her", "its", "their", "my", "your", "our"),
           ("in", "on", "at", "of", "to", "for", "from", "with", "by"),
           ("and", "or", "but"),
           ("is", "was", "are", "were", "be"),
           ("has", "have", "had"))


def alternatives(word: str) -> tuple[str, ...]:
    """The function words that may replace ``word`` (none for a content word)."""
    return tuple(w for c in CLASSES if word in c for w in c if w != word)


def edit_words(words: Sequence[str]) -> list[str]:
    """Every word the edit grammar may say (their pronunciations are needed)."""
    return sorted(set(words) | set(INSERTABLE) | {a for w in words for a in alternatives(w)})


@dataclass(frozen=True)
class Edit:
    index: int  # the transcript's word it concerns (for an added word: the word after it,
    # or the last word where it comes at the end)
    message: str
    heard: tuple[Said, ...] = ()  # the words the edit brings in (none for a word left out)
    added: bool = False  # the words are added (else they replace the transcript's)
    replaced: tuple[str, ...] = ()  # the transcript's words they replace (a change)

    @property
    def longest_s(self) -> float:
        """How long the longest word it brings in lasts (0 for a word left out)."""
        return max((s.end - s.start for s in self.heard), default=0.0)


def transcript_edits(samples: npt.NDArray[np.float32], words: Sequence[str],
                     pronounce: Callable[[list[str]], dict[str, str]],
                     penalty: float = DEFAULT_PENALTY, loop: SphinxAlignment | None = None,
                     heard_penalty: float | None = HEARD_PENALTY,
                     alignment: SphinxAlignment | None = None,
                     filler_penalty: float | None = FILLER_PENALTY) -> list[Edit]:
    """The edits of ``words`` that the recording (16 kHz) supports; [] where none (or where
    the grammar found no path: then the phone loop's check stands alone). ``loop``: the
    phone loop's alignment of the same audio, which corroborates the edits taken at
    ``heard_penalty`` (None: only the edits taken at ``penalty``). ``alignment``: the
    transcript's own, which accounts for some of what the loop heard (:func:`_accounted`):
    a phone of the transcript said with an accent is no word added to it. ``filler_penalty``:
    the probability of a filler (:data:`FILLERS`) anywhere (None: none)."""
    duration = len(samples) / SAMPLE_RATE_HZ
    pronounce = _with_fillers(pronounce)
    hesitant = _hesitant(words)
    if heard_penalty is not None and loop is not None:
        said = _spoken(decode_grammar(samples, len(words),
                                      _grammar(words, heard_penalty, filler_penalty), pronounce))
        if said is not None:
            found = _differences(list(words), said)
            if not found:
                return []
            spoken = pronunciations(sorted({w.word for e in found for w in e.heard}
                                           | {w for e in found for w in e.replaced}), pronounce)
            heard = [replace(e, message=f"{e.message}; the free phone loop heard {why} there")
                     if why else e
                     for e in found
                     if (why := _corroborated(e, loop, spoken, duration, alignment,
                                              hesitant)) is not None]
            if heard:
                return heard
    said = _spoken(decode_grammar(samples, len(words), _grammar(words, penalty, filler_penalty),
                                  pronounce))
    found = [] if not said else _differences(list(words), said)
    if not found or loop is None or alignment is None:
        return found
    spoken = pronunciations(sorted({w.word for e in found for w in e.heard}), pronounce)
    return [e for e in found if not _accent_only(e, loop, spoken, alignment, hesitant)]


def _with_fillers(pronounce: Callable[[list[str]], dict[str, str]]
                  ) -> Callable[[list[str]], dict[str, str]]:
    def said(missing: list[str]) -> dict[str, str]:
        fillers = {w: FILLERS[w[len(FILLER_PREFIX):]] for w in missing
                   if w.startswith(FILLER_PREFIX)}
        rest = [w for w in missing if w not in fillers]
        return {**fillers, **(pronounce(rest) if rest else {})}
    return said


def _spoken(said: list[Said] | None) -> list[Said] | None:
    """The words said, without the grammar's fillers (no edit of the transcript)."""
    return None if said is None else [s for s in said if not s.word.startswith(FILLER_PREFIX)]


def _grammar(words: Sequence[str], penalty: float, filler_penalty: float | None = None
             ) -> list[tuple[int, int, float] | tuple[int, int, float, str]]:
    n = len(words)
    keep = 1.0 - penalty
    transitions: list[tuple[int, int, float] | tuple[int, int, float, str]] = []
    for i, w in enumerate(words):
        transitions.append((i, i + 1, keep, w))
        transitions.append((i, i + 1, penalty))  # left out
        transitions += [(i, i + 1, penalty, a) for a in alternatives(w)]
    for i in range(n + 1):
        transitions += [(i, i, penalty, f) for f in INSERTABLE]
        if filler_penalty is not None:
            transitions += [(i, i, filler_penalty, FILLER_PREFIX + f) for f in FILLERS]
    return transitions


def _hesitant(words: Sequence[str]) -> frozenset[int]:
    """The places of the transcript's own hesitations ("um", "uh", ...)."""
    return frozenset(i for i, w in enumerate(words) if w in HESITATIONS)


def _corroborated(edit: Edit, loop: SphinxAlignment, spoken: dict[str, set[str]],
                  duration: float, alignment: SphinxAlignment | None = None,
                  hesitant: frozenset[int] = frozenset()) -> str | None:
    """What the phone loop heard of a word the edit brings in ("'dh'"), and the transcript
    does not account for (:func:`_accounted`, where ``alignment`` is given; ``hesitant``:
    the transcript's hesitations, :func:`_hesitant`); None where nothing ("" for a word
    left out, which needs no corroboration)."""
    if not edit.heard:
        return ""
    replaced = set().union(*(spoken.get(w, set()) for w in edit.replaced))
    for said in edit.heard:
        if said.start <= 0.0 or said.end >= duration:  # begins or ends in the padding
            continue
        phones = spoken.get(said.word, set())
        exact, vowels = _heard(said, loop, phones)
        match = ([p for p in exact if _accounted(p, alignment, edit.added, hesitant) is None]
                 or [p for p in vowels
                     if _accounted(p, alignment, edit.added, hesitant) is None])
        if replaced:
            match = _telling(said, loop, phones, replaced, match)
        if match:
            return " ".join(repr(p) for p in dict.fromkeys(q.phone.lower() for q in match))
    return None


def _telling(said: Said, loop: SphinxAlignment, phones: set[str], replaced: set[str],
             match: list[SphinxPhone]) -> list[SphinxPhone]:
    """Of the loop's phones that corroborate a word put in place of the transcript's
    (``match``), those that tell the two apart: the phones the transcript's word lacks;
    else, where the loop heard none of the transcript's word's own phones there either,
    the phones they share ("she" -> "he": the loop's 'iy', and no 'sh'); else none ("was"
    -> "is": 'z' is in both, and the loop heard the 'w' of "was")."""
    own = [p for p in match if p.phone.upper() not in replaced]
    if own:
        return own
    theirs = replaced - phones
    if any(p.phone.upper() in theirs for p in _near(said, loop)):
        return []
    return match


def _near(said: Said, loop: SphinxAlignment) -> list[SphinxPhone]:
    """The loop's spoken phones within :data:`HEARD_MARGIN_S` of the word's span."""
    return [p for p in loop.phones if p.word is not None
            and p.end > said.start - HEARD_MARGIN_S and p.start < said.end + HEARD_MARGIN_S]


def _heard(said: Said, loop: SphinxAlignment,
           phones: set[str]) -> tuple[list[SphinxPhone], list[SphinxPhone]]:
    """The loop's phones within :data:`HEARD_MARGIN_S` of the word's span that are its
    phones, and those that are vowels where the word has the reduced vowel (else [])."""
    near = _near(said, loop)
    exact = [p for p in near if p.phone.upper() in phones]
    vowels = [p for p in near if p.phone.upper() in VOWELS] if REDUCED in phones else []
    return exact, vowels


def _accounted(heard: SphinxPhone, alignment: SphinxAlignment | None,
               added: bool, hesitant: frozenset[int] = frozenset()) -> str | None:
    """How the transcript's own alignment accounts for a phone the loop heard: "near" (the
    transcript has a near phone of it over most of its span, :data:`NEAR_PHONES`: ked's
    'dh' heard as 'v'; or any vowel over a vowel of one of the transcript's hesitations,
    ``hesitant``, whose quality varies: MFA's crossword reader's drawn-out "um" heard as
    'ao' 'iy'), "own" (the same phone, where the edit adds a word: the loop heard
    the transcript's phone, which a word changed may share with its replacement: 'iy' of
    "she" and "he"); None where it does not, or ``alignment`` is None."""
    if alignment is None:
        return None
    overlap, ours, word = max(((min(heard.end, p.end) - max(heard.start, p.start),
                                p.phone.upper(), p.word) for p in alignment.phones),
                              default=(0.0, "", None), key=lambda o: o[0])
    theirs = heard.phone.upper()
    if 2 * overlap <= heard.end - heard.start:
        return None
    if word in hesitant and ours in VOWELS and theirs in VOWELS and ours != theirs:
        return "near"
    if ours == theirs:
        return "own" if added else None
    if theirs in NEAR_PHONES.get(ours, ()):
        return "near"
    return None


def _accent_only(edit: Edit, loop: SphinxAlignment, spoken: dict[str, set[str]],
                 alignment: SphinxAlignment,
                 hesitant: frozenset[int] = frozenset()) -> bool:
    """True where each word the edit brings in was heard by the loop only as the
    transcript's own phones and, one at least, as a near phone of the transcript's phone
    there: the grammar's word explains an accent (ked's "near the door", whose 'dh' the
    model hears as 'v', "near of the door" to the strict grammar), not a word the transcript
    lacks. An edit the loop heard nothing of stands (the grammar hears what the loop
    cannot), and so does a word left out."""
    if not edit.heard:
        return False
    for said in edit.heard:
        exact, vowels = _heard(said, loop, spoken.get(said.word, set()))
        how = [_accounted(p, alignment, edit.added, hesitant) for p in (exact or vowels)]
        if not how or None in how or "near" not in how:
            return False
    return True


def _differences(words: list[str], said: list[Said]) -> list[Edit]:
    heard = [s.word for s in said]
    out: list[Edit] = []
    matcher = difflib.SequenceMatcher(a=words, b=heard, autojunk=False)
    for op, a0, a1, b0, b1 in matcher.get_opcodes():
        if op == "equal":
            continue
        theirs = " ".join(repr(w) for w in words[a0:a1])
        ours = " ".join(repr(s.word) for s in said[b0:b1])
        if op == "replace":
            where = f"{said[b0].start:.2f}-{said[b1 - 1].end:.2f} s"
            out.append(Edit(a0, f"sounds like {ours} at {where}, not {theirs} (the grammar "
                                f"that allows one edit of the transcript took that one)",
                            tuple(said[b0:b1]), replaced=tuple(words[a0:a1])))
        elif op == "delete":
            out += [Edit(k, "is not heard (the grammar that allows one edit of the "
                            "transcript left it out)") for k in range(a0, a1)]
        else:  # insert
            where = f"{said[b0].start:.2f}-{said[b1 - 1].end:.2f} s"
            index = min(a0, len(words) - 1)
            side = "preceded" if a0 < len(words) else "followed"
            out.append(Edit(index, f"is {side} by {ours} at {where}, which the transcript "
                                   f"lacks (the grammar that allows one edit of the "
                                   f"transcript added it)", tuple(said[b0:b1]), True))
    return out
