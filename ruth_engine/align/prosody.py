"""The markup's prosody on an aligned utterance: accents on stressed syllables, ToBI tone
events and break indices, placed by the same rules as synthesis (data/ruth.scm)."""

from __future__ import annotations

from dataclasses import replace

from ruth_engine.markup.model import Markup
from ruth_engine.timed import TimedUtterance, ToneEvent
from ruth_engine.vocab import ACCENTS, BOUNDARY_TONES, INITIAL_TONES, PHRASE_ACCENTS


def with_prosody(markup: Markup, utterance: TimedUtterance) -> TimedUtterance:
    """``utterance`` with the accents, tones and breaks of ``markup`` (same words)."""
    syllables = [replace(s, accent=None) for s in utterance.syllables]
    events: list[ToneEvent] = []
    for i, word in enumerate(markup.words):
        mine = [k for k, s in enumerate(syllables) if s.word == i]
        if not mine:
            continue
        accent, tone = word.value("accent"), word.value("tone")
        if accent in ACCENTS:
            k = next((k for k in mine if syllables[k].stress == 1), mine[0])
            syllables[k] = replace(syllables[k], accent=accent)
            events.append(ToneEvent(accent, k, syllables[k].vowel_mid))
        if tone is not None:
            k = mine[0] if tone in INITIAL_TONES else mine[-1]
            time = syllables[k].start if tone in INITIAL_TONES else syllables[k].end
            events.append(ToneEvent(tone, k, round(time, 6)))
    words = tuple(replace(w, break_index=break_index(markup, i, len(markup.words)))
                  for i, w in enumerate(utterance.words))
    return replace(utterance, words=words, syllables=tuple(syllables),
                   events=tuple(sorted(events, key=lambda e: e.time)))


def break_index(markup: Markup, index: int, count: int) -> int:
    """ToBI break after word ``index``: 3 after a phrase accent, 4 after a boundary tone
    (and at the end of the recording), 1 otherwise."""
    tone = markup.words[index].value("tone")
    if tone in BOUNDARY_TONES or index == count - 1:
        return 4
    return 3 if tone in PHRASE_ACCENTS else 1
