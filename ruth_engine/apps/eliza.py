"""``ruth eliza``: Weizenbaum's Eliza whose responses are RUTH markup (the paper's first
application, after Norvig's Lisp version).

Each rule is a condition — a sequence of words to find in the user's line — and a few
response templates. The words after the match are recorded and may be copied back into the
response (with I and you swapped), realised by the template's accent strategy: ``none``
(no accents on the copied words), ``final`` (a single accent on their final content word)
or ``all`` (accents on all of their content words). The template's own content words carry
H*; a template may raise the brows (1+2) or frown (4) over the whole response and nod or
tilt the head on its first accented word; a question that starts with an auxiliary rises
(H-H%), any other response falls (L-L%).
"""

from __future__ import annotations

import random
import re
from dataclasses import dataclass

from ruth_engine.annotate import AUXILIARIES, accented_words, is_content_word
from ruth_engine.markup.model import Attribute, Markup, Word
from ruth_engine.markup.validate import validate
from ruth_engine.markup.writer import format_markup

REFLECTIONS = {
    "i": "you", "me": "you", "my": "your", "mine": "yours", "myself": "yourself", "am": "are",
    "i'm": "you're", "i've": "you've", "i'll": "you'll", "i'd": "you'd", "was": "were",
    "you": "I", "your": "my", "yours": "mine", "yourself": "myself", "you're": "I'm",
    "you've": "I've", "are": "am", "we": "you", "us": "you", "our": "your",
    "aren't": "am not", "weren't": "wasn't",
}


@dataclass(frozen=True)
class Template:
    text: str  # "{}" where the copied words go
    copy: str = "final"  # accent strategy for the copied words: none, final, all
    brow: str | None = None  # "1+2" or "4" over the whole response
    jog: str | None = None  # a baton ("D*", "TL*", ...) on the first accented word


@dataclass(frozen=True)
class Rule:
    pattern: tuple[str, ...]  # words to find, in order and together
    templates: tuple[Template, ...]


RULES: tuple[Rule, ...] = (
    Rule(("bye",), (Template("Goodbye. It was nice talking to you.", jog="D*"),)),
    Rule(("hello",), (Template("How do you do. Please state your problem.", brow="1+2", jog="D*"),)),
    Rule(("hi",), (Template("Hello. What seems to be the trouble?", brow="1+2"),)),
    Rule(("i", "need"), (Template("Why do you need {}?", "final", brow="1+2"),
                         Template("Would it really help you to get {}?", "all", brow="1+2"))),
    Rule(("i", "want"), (Template("What would it mean to you if you got {}?", "final", brow="1+2"),
                         Template("Suppose you got {} soon.", "all", jog="D*"))),
    Rule(("i", "feel"), (Template("Do you often feel {}?", "final", brow="1+2"),
                         Template("Tell me more about feeling {}.", "none", jog="D*"))),
    Rule(("i", "think"), (Template("Do you really think {}?", "none", brow="1+2"),
                          Template("But you are not sure {}?", "final", brow="4"))),
    Rule(("i", "am"), (Template("How long have you been {}?", "final", brow="1+2"),
                       Template("Do you believe it is normal to be {}?", "all", brow="4"))),
    Rule(("i'm",), (Template("How long have you been {}?", "final", brow="1+2"),)),
    Rule(("because",), (Template("Is that the real reason?", brow="4", jog="TL*"),
                        Template("What other reasons come to mind?", jog="D*"))),
    Rule(("can", "you"), (Template("What makes you think I can {}?", "final", brow="4"),)),
    Rule(("my",), (Template("Tell me more about your {}.", "final", jog="D*"),
                   Template("Why do you say your {}?", "all", brow="1+2"))),
    Rule(("mother",), (Template("Tell me more about your family.", jog="D*"),)),
    Rule(("father",), (Template("Tell me more about your family.", jog="D*"),)),
    Rule(("you",), (Template("We were discussing you, not me.", brow="4", jog="TR*"),)),
    Rule(("yes",), (Template("You seem quite positive.", jog="D*"),)),
    Rule(("no",), (Template("Why not?", brow="4"),)),
    Rule(("sorry",), (Template("Please don't apologize.", jog="D*"),)),
    Rule((), (Template("Please go on.", jog="D*"), Template("I see.", jog="D*"),
              Template("Very interesting.", brow="1+2"),
              Template("What does that suggest to you?", brow="1+2"))),
)

_WORD = re.compile(r"[^\W_]+(?:'[^\W_]+)*")


class Eliza:
    def __init__(self, seed: int | None = None) -> None:
        self._rng = random.Random(seed)

    def respond(self, line: str) -> Markup:
        """The response to one line of the user's, as valid RUTH markup."""
        words = [w.lower() for w in _WORD.findall(line.replace("\u2019", "'"))]
        for rule in RULES:
            rest = _match(rule.pattern, words)
            if rest is not None:
                template = self._rng.choice(rule.templates)
                return realise(template, " ".join(reflect(rest)))
        raise AssertionError("the last rule matches everything")

    def finished(self, line: str) -> bool:
        return "bye" in {w.lower() for w in _WORD.findall(line)}


def _match(pattern: tuple[str, ...], words: list[str]) -> list[str] | None:
    """The words after the first place ``pattern`` occurs, or None."""
    n = len(pattern)
    for i in range(len(words) - n + 1):
        if tuple(words[i:i + n]) == pattern:
            return words[i + n:]
    return None


def reflect(words: list[str]) -> list[str]:
    return [part for w in words for part in REFLECTIONS.get(w, w).split()]


def realise(template: Template, copied: str) -> Markup:
    """The template's words with the copied words in place, one phrase per sentence."""
    words: list[Word] = []
    for sentence in [s for s in re.split(r"(?<=[.?!])\s+", template.text) if s]:
        words += _sentence(sentence, template, copied)
    words = _actions(words, template)
    markup = Markup(tuple(words))
    validate(markup)
    return markup


def _sentence(sentence: str, template: Template, copied: str) -> list[Word]:
    before, _, after = sentence.partition("{}")
    parts = accented_words(before, "all")
    if "{}" in sentence and copied:
        parts += accented_words(copied, template.copy)
    parts += accented_words(after, "all")
    if not parts:
        return []
    if not any(w.value("accent") for w in parts):
        content = [i for i, w in enumerate(parts) if is_content_word(w.text)]
        at = content[-1] if content else len(parts) - 1
        parts[at] = _with(parts[at], Attribute("accent", "H*"))
    question = sentence.rstrip().endswith("?") and parts[0].text.lower() in AUXILIARIES
    parts[-1] = _with(parts[-1], Attribute("tone", "H-H%" if question else "L-L%"))
    return parts


def _actions(words: list[Word], template: Template) -> list[Word]:
    if template.brow is not None and len(words) >= 2:
        words[0] = _with(words[0], Attribute("brow", template.brow))
        words[-1] = _with(words[-1], Attribute("brow", None))
    if template.jog is not None:
        first = next(i for i, w in enumerate(words) if w.value("accent"))
        words[first] = _with(words[first], Attribute("jog", template.jog))
    return words


def _with(word: Word, attribute: Attribute) -> Word:
    return Word(word.text, word.attributes + (attribute,))


def command_for(markup: Markup) -> str:
    """The ``synthesize`` command for ``markup``, on one line."""
    return "synthesize " + " ".join(format_markup(markup).split())
