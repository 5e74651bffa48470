"""Noun/verb homographs ("object", "record", "present", ...): Festival's part-of-speech
decision, except where Festival cannot make the right one.

Festival tags every word of an utterance with its POS module (the ``pos`` feature of each
Word, from ``english_poslex``, the WSJ lexicon ``wsj.wp39.poslexR``, and the trigram model
``english_pos_ngram``) and its lexicon then picks the pronunciation of that part of speech.
For most homographs the tagger gets it right from the words around ("the similar record"
``nn``, "will record" ``vb``), and then nothing is sent: Festival decides. But its POS
lexicon knows some homographs in one reading only, and the tagger can never choose the
other: "object" is listed only as ``vb``/``vbp``, so even "the object" is tagged ``vbp`` and
said ob-JECT (the paper's Figure 6, typed as printed, moves the brow's peak with it). For
those words alone the context decides the reading Festival lacks: the noun in a noun phrase
(after a determiner or possessive, perhaps with adjectives between) for the words with no
noun reading, the verb after "to", a modal, an auxiliary or a subject pronoun for the words
with no verb reading. ``tests/markup/test_homographs.py`` asks the running Festival which
words those are. A ``(pos ...)`` in the markup always wins: this is only asked where none
is given.
"""

from __future__ import annotations

from collections.abc import Sequence

# Words whose noun and verb differ in stress (the noun stressed first): CMU's entries.
HOMOGRAPHS: frozenset[str] = frozenset("""
address combat compound conduct conflict console contest contract contrast convert convict
decrease defect desert digest discount escort export extract import incline increase insert
insult object perfect permit present produce progress project protest rebel recall record
refund reject relay subject survey suspect torment transfer transport upset
""".split())

# Homographs that Festival's POS lexicon lists with no noun tag (nn, nns): its tagger calls
# them verbs (or an adjective, a proper noun) even after "the".
NO_NOUN_IN_FESTIVAL: frozenset[str] = frozenset(
    "console convert convict digest escort object perfect reject suspect".split())
# ... and with no verb tag (vb, vbp, vbz, vbd, vbn, vbg): always nouns (or adjectives) there.
NO_VERB_IN_FESTIVAL: frozenset[str] = frozenset(
    "conflict defect desert escort perfect rebel refund".split())

DETERMINERS: frozenset[str] = frozenset("""
a an the this that these those any every each some no another either neither my your his
her its our their whose which what one two three several many few such
""".split())
VERB_CONTEXT: frozenset[str] = frozenset("""
to will would can could shall should may might must do does did don't doesn't didn't won't
can't couldn't wouldn't shouldn't i you we they he she please let's
""".split())
_STOPS = DETERMINERS | VERB_CONTEXT | frozenset("""
of in on at from by with for and or but if as than then is are was were be been
""".split())
_MAX_ADJECTIVES = 3  # "any similar old object": look this far back for the determiner


def homograph_pos(words: Sequence[str], index: int) -> str | None:
    """``nn`` or ``vb`` where the context calls for a reading Festival's tagger cannot give
    ``words[index]``; None where Festival decides (every other word and context)."""
    word = words[index].lower()
    if index == 0 or (word not in NO_NOUN_IN_FESTIVAL and word not in NO_VERB_IN_FESTIVAL):
        return None
    reading = context_reading(words, index)
    if reading == "nn" and word in NO_NOUN_IN_FESTIVAL:
        return "nn"
    if reading == "vb" and word in NO_VERB_IN_FESTIVAL:
        return "vb"
    return None


def context_reading(words: Sequence[str], index: int) -> str | None:
    """The reading the words before ``words[index]`` call for: ``nn`` in a noun phrase,
    ``vb`` after a verb's context, else None."""
    if index == 0:
        return None
    before = [w.lower() for w in words[max(0, index - _MAX_ADJECTIVES - 1):index]]
    if before[-1] in VERB_CONTEXT:
        return "vb"
    for word in reversed(before):  # back over adjectives to what opens the phrase
        if word in DETERMINERS:
            return "nn"
        if word in _STOPS:
            return None
    return None
