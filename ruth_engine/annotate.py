"""Plain text to RUTH markup by the paper's rule of thumb: "it works quite well to just put
an H* on content words that have not been used before in the discourse, and to put an L-
or L-L% at natural boundaries, after every few content words" (DeCarlo et al. 2004).

Natural boundaries here are commas, semicolons and colons (L-) and sentence ends (L-L%, or
H-H% for a yes-no question, one that ends in '?' and starts with an auxiliary). A phrase
is also cut after every fourth content word, but only at a clause or phrase boundary found
by part of speech: after a content word and before a word that opens a new constituent (a
preposition, conjunction, determiner, pronoun, wh-word or auxiliary), never inside a noun
phrase ("an old spacecraft" stays together), and only if another content word follows
before the next boundary, so that no phrase is left with nothing worth accenting.
Negated contractions ("can't", "don't", "isn't", "won't", ...) are all auxiliaries.
Numbers are spelled out, because the markup goes to Festival word by word.

Accent strategies (the paper's Eliza templates): ``new`` (the rule of thumb above),
``all`` (every content word), ``final`` (the last content word of each phrase) and
``none`` (no accents: a phrase, which must carry one, gets a single low ``L*`` on its last
content word). :func:`accented_words` marks up a fragment with no tones, for templates.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from ruth_engine.errors import MarkupError, Problem
from ruth_engine.homographs import homograph_pos
from ruth_engine.markup.model import Attribute, Markup, Word
from ruth_engine.markup.validate import validate
from ruth_engine.numbers import spell_number

CONTENT_WORDS_PER_PHRASE = 4
ACCENT_STRATEGIES = ("new", "none", "final", "all")

FUNCTION_WORDS: frozenset[str] = frozenset("""
a an the and or but nor so yet if then than because as though although while whether
of in on at to from by with for about into onto over under up down out off through
between among after before during without within upon against per via like
past across around behind beyond toward towards along near beside
i me my mine myself you your yours yourself yourselves he him his himself she her hers
herself it its itself we us our ours ourselves they them their theirs themselves one's
this that these those who whom whose which what where when why how there here
be am is are was were been being do does did done have has had having
will would shall should can could may might must not no
some any all each every either neither such own both few many much more most
""".split())

# A phrase may be cut before one of these (it opens a new constituent), never elsewhere.
PHRASE_OPENERS: frozenset[str] = frozenset("""
and or but nor so yet if then because though although while whether unless until since
of in on at to from by with for about into onto over under through between among after
before during without within upon against per via like past across around behind beyond
toward towards along near beside
a an the this that these those some any every each no
i you he she it we they who whom whose which what where when why how there
is are am was were be been do does did will would shall should can could may might must
has have had
""".split())

# A yes-no question starts with one of these.
AUXILIARIES: frozenset[str] = frozenset("""
is are am was were do does did can could will would should shall have has had may might
must isn't aren't wasn't weren't don't doesn't didn't can't couldn't won't wouldn't
shouldn't haven't hasn't hadn't
""".split())

_TOKEN = re.compile(
    r"(?P<number>\d+(?:,\d{3})*(?:\.\d+)?)"
    r"|(?P<word>[^\W\d_]+(?:'[^\W\d_]+)*)"
    r"|(?P<pause>[,;:])"
    r"|(?P<end>[.!?]+)"
)



@dataclass
class _Sentence:
    """Clauses (runs of words between pauses) and how the sentence ended."""

    clauses: list[list[str]]
    ending: str = "."


def annotate(text: str, accents: str = "new") -> Markup:
    """Markup for ``text`` with accents (by ``accents``, one of ACCENT_STRATEGIES) and
    phrase tones by the paper's heuristics."""
    _check_strategy(accents)
    sentences = _sentences(text)
    if not sentences:
        raise MarkupError([Problem("<string>", 1, 1, text[:20],
                                   "no words to annotate: the text holds no letters or digits")])
    seen: set[str] = set()
    words: list[Word] = []
    for sentence in sentences:
        words += _annotate_sentence(sentence, seen, accents)
    markup = Markup(tuple(_with_homograph_pos(words)))
    validate(markup)  # the heuristics promise valid markup; fail loudly if they break it
    return markup


def _with_homograph_pos(words: list[Word]) -> list[Word]:
    """A noun/verb homograph gets the ``pos`` its context calls for, written out so that the
    reading is seen in the markup (``ruth_engine.homographs``)."""
    texts = [w.text for w in words]
    out = []
    for index, word in enumerate(words):
        pos = homograph_pos(texts, index)
        out.append(Word(word.text, word.attributes + (Attribute("pos", pos),)) if pos else word)
    return out


def _sentences(text: str) -> list[_Sentence]:
    sentences: list[_Sentence] = []
    current = _Sentence([[]])
    for match in _TOKEN.finditer(text.replace("\u2019", "'")):
        kind, token = match.lastgroup, match.group()
        if kind == "number":
            current.clauses[-1] += spell_number(token)
        elif kind == "word":
            current.clauses[-1].append(token)
        elif kind == "pause":
            current.clauses.append([])
        else:
            current.ending = token
            sentences.append(current)
            current = _Sentence([[]])
    sentences.append(current)
    return [s for s in (_drop_empty(s) for s in sentences) if s.clauses]


def _drop_empty(sentence: _Sentence) -> _Sentence:
    return _Sentence([c for c in sentence.clauses if c], sentence.ending)


def accented_words(text: str, accents: str, seen: set[str] | None = None) -> list[Word]:
    """The words of ``text`` (punctuation dropped, numbers spelled out) with accents by
    ``accents`` and no tones: a fragment for a template, which adds the phrase's tones.
    With ``none`` no word is accented."""
    _check_strategy(accents)
    seen = set() if seen is None else seen
    plain = [w for s in _sentences(text) for clause in s.clauses for w in clause]
    marks = _accents(plain, accents, seen)
    return [Word(w, (Attribute("accent", "H*"),) if m else ()) for w, m in zip(plain, marks)]


def _check_strategy(accents: str) -> None:
    if accents not in ACCENT_STRATEGIES:
        raise ValueError(f"accent strategy {accents!r}: expected one of "
                         + ", ".join(ACCENT_STRATEGIES))


def _annotate_sentence(sentence: _Sentence, seen: set[str], accents: str = "new") -> list[Word]:
    phrases = [p for clause in sentence.clauses for p in _split_clause(clause)]
    words: list[Word] = []
    for index, phrase in enumerate(phrases):
        last = index == len(phrases) - 1
        words += _annotate_phrase(phrase, _final_tone(sentence) if last else "L-", seen,
                                  accents)
    return words


def _final_tone(sentence: _Sentence) -> str:
    first = sentence.clauses[0][0].lower()
    return "H-H%" if "?" in sentence.ending and first in AUXILIARIES else "L-L%"


def _split_clause(clause: list[str]) -> list[list[str]]:
    """Cut after every few content words, at a constituent boundary only, unless no content
    word would follow the cut."""
    phrases: list[list[str]] = [[]]
    count = 0
    for index, word in enumerate(clause):
        phrases[-1].append(word)
        count += is_content_word(word)
        rest = clause[index + 1:]
        if (count >= CONTENT_WORDS_PER_PHRASE and _boundary_after(word, rest)
                and any(is_content_word(w) for w in rest)):
            phrases.append([])
            count = 0
    return phrases


def _boundary_after(word: str, rest: list[str]) -> bool:
    """A content word followed by a word that opens a new constituent: a place where a
    phrase may end without splitting a noun phrase."""
    if not rest or not is_content_word(word):
        return False
    following = rest[0].lower()
    return following in PHRASE_OPENERS or _is_negated_auxiliary(following) or (
        "'" in following and following.split("'")[0] in PHRASE_OPENERS)


def _accents(phrase: list[str], accents: str, seen: set[str]) -> list[bool]:
    if accents == "new":
        return [_is_new(word, seen) for word in phrase]
    content = [is_content_word(word) for word in phrase]
    for word in phrase:
        seen.add(word.lower())
    if accents == "all":
        return content
    marks = [False] * len(phrase)
    if accents == "final" and any(content):
        marks[max(i for i, c in enumerate(content) if c)] = True
    return marks


def _annotate_phrase(phrase: list[str], tone: str, seen: set[str],
                     accents: str = "new") -> list[Word]:
    accented = _accents(phrase, accents, seen)
    label = "L*" if accents == "none" else "H*"
    if not any(accented):
        accented[_fallback_accent(phrase)] = True
    words = []
    for index, (text, accent) in enumerate(zip(phrase, accented)):
        attributes = [Attribute("accent", label)] if accent else []
        if index == len(phrase) - 1:
            attributes.append(Attribute("tone", tone))
        words.append(Word(text, tuple(attributes)))
    return words


def _is_new(word: str, seen: set[str]) -> bool:
    """A content word not used before in the text (remembering it from now on)."""
    if not is_content_word(word):
        return False
    key = word.lower()
    new = key not in seen
    seen.add(key)
    return new


def _fallback_accent(phrase: list[str]) -> int:
    """Where to accent a phrase with no new content word: its last content word, or last word."""
    content = [i for i, word in enumerate(phrase) if is_content_word(word)]
    return content[-1] if content else len(phrase) - 1


def is_content_word(word: str) -> bool:
    """Not a function word; a clitic form such as "it's" counts as its host, and every
    negated auxiliary ("can't", "don't", "isn't", "won't", ...) is a function word."""
    key = word.lower()
    return (key not in FUNCTION_WORDS and key.split("'")[0] not in FUNCTION_WORDS
            and not _is_negated_auxiliary(key))


def _is_negated_auxiliary(key: str) -> bool:
    return key.endswith("n't") or key == "ain't"
