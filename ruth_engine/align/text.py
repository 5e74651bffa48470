"""Plain transcripts as markup: phrases from punctuation and pauses, no accents.

A plain transcript says nothing about intonation, so no word gets an accent (and so no
facial action is derived); but a schedule needs phrases, so each sentence end gets L-L%
(H-H% after "?"), each comma, semicolon, colon or dash L-, and so does a word followed
by a pause of at least :data:`PAUSE_S` in the recording.
"""

from __future__ import annotations

from dataclasses import replace

from ruth_engine.markup.model import Attribute, Markup, Word
from ruth_engine.timed import TimedUtterance

PAUSE_S = 0.25
_FINAL = {".": "L-L%", "!": "L-L%", "?": "H-H%", ",": "L-", ";": "L-", ":": "L-",
          "-": "L-", "\u2013": "L-", "\u2014": "L-"}
_STRIP = "\"()[]{}\u201c\u201d\u2018\u2019"


def text_markup(text: str, source: str = "<text>") -> Markup:
    words: list[Word] = []
    for token in text.split():
        core = token.strip(_STRIP)
        word = core.rstrip("".join(_FINAL))
        marks = core[len(word):]
        if word:
            words.append(Word(word))
        tone = _tone(marks)
        if tone is not None and words and words[-1].value("tone") != "L-L%":
            words[-1] = _with_tone(words[-1], tone)
    if words and words[-1].value("tone") not in ("L-L%", "H-H%"):
        words[-1] = _with_tone(words[-1], "L-L%")
    return Markup(tuple(words), source)


def with_pause_tones(markup: Markup, utterance: TimedUtterance,
                     pause_s: float = PAUSE_S) -> Markup:
    """L- on every word without a tone that a pause of ``pause_s`` or more follows."""
    pauses = [p for p in utterance.phones if p.phone == "pau" and p.end - p.start >= pause_s]
    words = list(markup.words)
    for i, timed in enumerate(utterance.words[:-1]):
        if words[i].value("tone") is None and any(abs(p.start - timed.end) < 1e-6 for p in pauses):
            words[i] = _with_tone(words[i], "L-")
    return replace(markup, words=tuple(words))


def _tone(marks: str) -> str | None:
    tones = [_FINAL[m] for m in marks if m in _FINAL]
    for strongest in ("H-H%", "L-L%", "L-"):
        if strongest in tones:
            return strongest
    return None


def _with_tone(word: Word, tone: str) -> Word:
    kept = tuple(a for a in word.attributes if a.name != "tone")
    return replace(word, attributes=kept + (Attribute("tone", tone),))
