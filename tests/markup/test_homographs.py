"""Noun/verb homographs: Festival's part-of-speech decision, and the context only for the
readings Festival's POS lexicon lacks (the paper's Figure 6 typed as printed says the noun
OB-ject, as with (pos "nn")). The lists of those words are checked against the running
Festival, and every homograph is read right in a noun and in a verb context."""

from __future__ import annotations

from pathlib import Path

import pytest

from ruth_engine.homographs import (HOMOGRAPHS, NO_NOUN_IN_FESTIVAL, NO_VERB_IN_FESTIVAL,
                                    homograph_pos)
from ruth_engine.markup.reader import parse_markup, read_markup
from ruth_engine.markup.model import Markup, Word
from ruth_engine.schedule.derive import derive_schedule
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.speech.scheme import scheme_string, scheme_word_list
from ruth_engine.speech.synthesize import synthesize

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "figure6.ruth"


@pytest.mark.parametrize("text, index, pos", [
    ("far greater than any similar object ever discovered", 5, "nn"),  # no noun in Festival
    ("I saw an object there", 3, "nn"),
    ("they object to the plan", 1, None),  # Festival's tagger: vbp, right
    ("please record the new record", 1, None),  # Festival has both readings: it decides
    ("please record the new record", 4, None),
    ("the very old present", 3, None),
    ("we will reject the reject", 4, "nn"),  # no noun for reject in Festival
    ("we will reject the reject", 2, None),
    ("they would conflict", 2, "vb"),  # no verb for conflict in Festival
    ("the conflict", 1, None),
    ("object", 0, None),
    ("Sometimes protest works", 1, None),  # no telling: Festival decides
    ("the cat sat", 1, None),  # not a homograph
])
def test_context_decides(text: str, index: int, pos: str | None) -> None:
    assert homograph_pos(text.split(), index) == pos


def test_annotate_writes_the_reading_out() -> None:
    from ruth_engine.annotate import annotate

    markup = annotate("Far greater than any similar object ever discovered.")
    assert markup.words[5].value("pos") == "nn"


def _without_pos(markup: Markup) -> Markup:
    return Markup(tuple(Word(w.text, tuple(a for a in w.attributes if a.name != "pos"))
                        for w in markup.words))


@pytest.mark.festival
def test_figure6_as_printed_says_the_noun(festival: FestivalProcess) -> None:
    with_pos = read_markup(EXAMPLE)
    as_printed = _without_pos(with_pos)
    assert as_printed.words[5].value("pos") is None
    a = synthesize(with_pos, "kal", festival)
    b = synthesize(as_printed, "kal", festival)
    stress = [s.stress for s in b.utterance.syllables if s.word == 5]
    assert stress == [1, 0]  # OB-ject
    sa = derive_schedule(with_pos, a.utterance, "speech.wav")
    sb = derive_schedule(as_printed, b.utterance, "speech.wav")
    assert [x.peak_start for x in sa.actions] == [x.peak_start for x in sb.actions]
    # and an explicit (pos "vb") still wins
    verb = parse_markup(str(EXAMPLE.read_text()).replace('(pos "nn")', '(pos "vb")'))
    c = synthesize(verb, "kal", festival)
    assert [s.stress for s in c.utterance.syllables if s.word == 5] == [0, 1]


NOUN_TAGS = ("nn", "nns")
VERB_TAGS = ("vb", "vbp", "vbz", "vbd", "vbn", "vbg")
NOUN_CONTEXT = "they saw the similar {} there".split()  # the homograph is word 4
VERB_CONTEXT = "they will {} it".split()  # word 2
SHOW_POS = ('(mapcar (lambda (w) (format t "RUTH\\t%s\\tW\\t%s\\t%s\\n" ruth_id (item.name w) '
            '(item.feat w (quote pos)))) (utt.relation.items u (quote Word)))')


def _poslex_tags(festival: FestivalProcess, word: str) -> list[str]:
    reply = festival.request(
        '(begin (set! ruth_old_lex (lex.select "english_poslex")) '
        f'(set! ruth_entry (lex.lookup {scheme_string(word)} nil)) (lex.select ruth_old_lex) '
        '(mapcar (lambda (tag) (format t "RUTH\\t%s\\tTAG\\t%s\\n" ruth_id (car tag))) '
        '(car (cdr ruth_entry))) t)')
    return [row[1] for row in reply if row[0] == "TAG"]


def _festival_tags(festival: FestivalProcess, words: list[str]) -> list[str]:
    """Festival's POS decision for each word (the ``pos`` feature after its POS module),
    with the ``pos`` our synthesis would send for the homographs."""
    entries = [(w, [("pos", p)] if (p := homograph_pos(words, i)) else [])
               for i, w in enumerate(words)]
    reply = festival.request(f"(begin (ruth_use_voice \"kal\" 130 90) (set! u (eval (list "
                             f"'Utterance 'Words {scheme_word_list(entries)}))) (Initialize u) "
                             f"(POS u) {SHOW_POS} t)")
    return [row[2] for row in reply if row[0] == "W"]


@pytest.mark.festival
def test_the_words_festival_cannot_read_are_those_its_pos_lexicon_lacks(
        festival: FestivalProcess) -> None:
    lexicon = {w: _poslex_tags(festival, w) for w in sorted(HOMOGRAPHS)}
    listed = {w for w, tags in lexicon.items() if tags}  # the others: the tagger guesses freely
    assert {w for w in listed if not any(t in NOUN_TAGS for t in lexicon[w])} == \
        NO_NOUN_IN_FESTIVAL, lexicon
    assert {w for w in listed if not any(t in VERB_TAGS for t in lexicon[w])} == \
        NO_VERB_IN_FESTIVAL, lexicon


@pytest.mark.festival
def test_every_homograph_is_a_noun_in_a_noun_phrase_and_a_verb_after_will(
        festival: FestivalProcess) -> None:
    wrong = []
    for word in sorted(HOMOGRAPHS):
        noun = _festival_tags(festival, [w.format(word) for w in NOUN_CONTEXT])[4]
        verb = _festival_tags(festival, [w.format(word) for w in VERB_CONTEXT])[2]
        if noun not in NOUN_TAGS or verb not in VERB_TAGS:
            wrong.append((word, noun, verb))
    assert wrong == []
