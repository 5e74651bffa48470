"""Noun/verb homographs ("object", "record", "present", ...): which reading the words around
one call for, where Festival's own tagger gets it wrong.

Festival tags every word of an utterance (its POS n-gram), but on short texts it often
reads the noun as a verb: in the paper's Figure 6, typed as printed, "any similar object"
comes out as the verb ob-JECT (tag ``vbp``), which moves the stressed vowel and with it the
brow's peak. So a homograph in a noun phrase (after a determiner or possessive, perhaps
with adjectives between) is a noun (``nn``); after "to", a modal, an auxiliary or a
subject pronoun it is a verb (``vb``); anywhere else Festival decides. A ``(pos ...)`` in
the markup always wins: this is only asked where none is given.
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
    """``nn``, ``vb``, or None (Festival decides) for ``words[index]``."""
    if words[index].lower() not in HOMOGRAPHS or index == 0:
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
