"""The paper's rules: every problem found, each with its place, token and accepted values."""

from __future__ import annotations

from pathlib import Path

import pytest

from ruth_engine.errors import MarkupError, Problem
from ruth_engine.markup.model import Markup, Word
from ruth_engine.markup.reader import parse_markup, read_markup
from ruth_engine.markup.validate import check_markup, phrase_spans, validate
from ruth_engine.vocab import ACCENTS, FINAL_TONES, REGISTERS, Channel, accepted_labels

FIGURE6 = Path(__file__).parents[2] / "examples" / "figure6.ruth"


def check(text: str) -> list[Problem]:
    return check_markup(parse_markup(text, "t.ruth"))


def only_problem(text: str) -> Problem:
    problems = check(text)
    assert len(problems) == 1, problems
    return problems[0]


def test_figure6_is_valid() -> None:
    markup = read_markup(FIGURE6)
    assert check_markup(markup) == []
    validate(markup)


def test_figure6_phrases() -> None:
    assert phrase_spans(read_markup(FIGURE6)) == [(0, 1), (2, 5), (6, 7)]


def test_trailing_words_without_final_tone_form_a_last_phrase() -> None:
    markup = parse_markup('((a ((accent "H*") (tone "L-"))) (b) (c))')
    assert phrase_spans(markup) == [(0, 0), (1, 2)]


def test_unknown_attributes_are_kept_and_never_flagged() -> None:
    markup = parse_markup('((far ((pos nn) (accent "H*") (gaze "away") (x) (tone "L-L%"))))')
    assert check_markup(markup) == []
    assert markup.words[0].value("pos") == "nn"


def test_empty_utterance() -> None:
    problem = only_problem("()")
    assert problem.message == "the utterance has no words; RUTH needs at least one word"


def test_empty_word_text() -> None:
    problem = only_problem('(("" ((accent "H*") (tone "L-L%"))))')
    assert (problem.line, problem.column, problem.message) == (1, 3, "a word must have some text")


def test_unknown_jog_code_lists_the_accepted_codes() -> None:
    problem = only_problem('((far ((accent "H*") (jog "XX") (tone "L-L%"))))')
    assert (problem.source, problem.line, problem.column) == ("t.ruth", 1, 22)
    assert problem.token == "XX"
    assert problem.message == "unknown jog code on word 'far'"
    assert problem.expected == accepted_labels(Channel.JOG)
    assert str(problem).startswith(
        "t.ruth:1:22: unknown jog code on word 'far' (found 'XX'); expected one of D, U, F, B,")
    assert str(problem).endswith("TL*, TR*")


def test_unknown_accent_tone_register_and_brow() -> None:
    problems = check('((far ((register "X") (accent "H") (brow "2") (tone "L%"))))')
    assert [(p.column, p.token, p.message) for p in problems] == [
        (8, "X", "unknown register on word 'far'"),
        (23, "H", "unknown accent on word 'far'"),
        (36, "2", "unknown brow code on word 'far'"),
        (47, "L%", "unknown tone on word 'far'"),
    ]
    assert problems[0].expected == tuple(REGISTERS)
    assert problems[1].expected == ACCENTS


def test_prosody_attributes_need_values() -> None:
    problems = check('((far ((accent) (tone "L-L%"))) (ever ((accent "H*") (tone))))')
    messages = [(p.token, p.message) for p in problems]
    assert ("(accent)", "'accent' on word 'far' needs a value") in messages
    assert ("(tone)", "'tone' on word 'ever' needs a value") in messages


def test_attribute_given_twice() -> None:
    problem = only_problem('((far ((accent "H*") (accent "L*") (tone "L-L%"))))')
    assert (problem.column, problem.token) == (22, "L*")
    assert problem.message == "'accent' given twice on word 'far' (first at line 1, column 8)"


def test_blink_is_a_bare_tag() -> None:
    problem = only_problem('((far ((accent "H*") (blink "yes") (tone "L-L%"))))')
    assert (problem.column, problem.token, problem.expected) == (22, "yes", ("(blink)",))
    assert problem.message == "blink on word 'far' is a bare tag and takes no value"


def test_baton_on_an_unaccented_word() -> None:
    problem = only_problem('((the ((jog "D*")))\n (far ((accent "H*") (tone "L-L%"))))')
    assert (problem.line, problem.column, problem.token) == (1, 8, "D*")
    assert problem.message == ("baton 'D*' on word 'the' needs a pitch accent on the same word:"
                               " batons synchronise with an accented syllable")


def test_underliner_never_closed() -> None:
    problem = only_problem('((far ((accent "H*") (brow "1+2")))\n (away ((tone "L-L%"))))')
    assert (problem.line, problem.column, problem.token) == (1, 22, "1+2")
    assert problem.message == ("brow underliner '1+2' opened on word 'far' is never closed;"
                               " end it with a bare (brow) on its last word")


def test_bare_tag_with_nothing_open() -> None:
    problem = only_problem('((far ((accent "H*")))\n (away ((tone "L-L%") (smile))))')
    assert (problem.line, problem.column, problem.token) == (2, 23, "(smile)")
    assert problem.message == "bare (smile) on word 'away' ends a smile underliner, but none is open"


def test_second_underliner_while_one_is_open() -> None:
    problem = only_problem(
        '((far ((accent "H*") (jog "D")))\n (and ((jog "U")))\n (away ((tone "L-L%") (jog))))')
    assert (problem.line, problem.column, problem.token) == (2, 8, "U")
    assert problem.message == (
        "jog underliner 'U' opens on word 'and' while 'D', opened on 'far' at line 1, column 22,"
        " is still open; end that one first with a bare (jog)")


def test_underliners_may_span_phrases_and_start_mid_phrase() -> None:
    text = ('((so ((accent "H*")))\n (far ((brow "4") (tone "L-")))\n'
            ' (and ((accent "H*") (tone "L-")))\n (away ((accent "H*") (brow) (tone "L-L%"))))')
    assert check(text) == []


def test_a_baton_may_stand_inside_an_open_underliner() -> None:
    text = '((far ((accent "H*") (jog "D")))\n (away ((accent "H*") (jog "D*") (tone "L-L%"))))'
    problems = check(text)
    assert [p.message for p in problems] == [
        "jog underliner 'D' opened on word 'far' is never closed; end it with a bare (jog) on"
        " its last word"]


def test_phrase_without_accent_names_its_words() -> None:
    problem = only_problem(
        '((far ((accent "H*") (tone "L-")))\n (than) (any ((tone "L-")))\n (away ((accent "H*") (tone "L-L%"))))')
    assert (problem.line, problem.column, problem.token) == (2, 3, "than any")
    assert problem.message == "phrase 'than any' has no pitch accent; every phrase needs at least one"
    assert problem.expected == ACCENTS


def test_missing_final_tone() -> None:
    problem = only_problem('((far ((accent "H*") (tone "L-")))\n (away ((accent "H*"))))')
    assert (problem.line, problem.column, problem.token) == (2, 3, "away")
    assert problem.message == ("the utterance must end with a phrase-final tone, but its last"
                               " word 'away' has none")
    assert problem.expected == FINAL_TONES


def test_register_not_on_a_phrase_first_word() -> None:
    problem = only_problem('((far ((accent "H*")))\n (away ((register "L") (tone "L-L%"))))')
    assert (problem.line, problem.column, problem.token) == (2, 9, "L")
    assert problem.message == ("a register sets the pitch range of a whole phrase and must be on"
                               " its first word ('far'), not on 'away'")


def test_initial_tone_only_on_a_phrase_first_word() -> None:
    assert check('((so ((tone "%H"))) (far ((accent "H*") (tone "L-L%"))))') == []
    problem = only_problem('((so ((accent "H*"))) (far ((tone "%H"))) (away ((tone "L-L%"))))')
    assert (problem.column, problem.token) == (29, "%H")
    assert problem.message == "initial tone '%H' may stand only on a phrase's first word ('so'), not on 'far'"


def test_several_problems_are_reported_together_in_file_order() -> None:
    markup = parse_markup(
        '((far ((jog "XX") (brow "1+2")))\n (than ((register "L")))\n (ever ((smile "S*"))))',
        "t.ruth")
    with pytest.raises(MarkupError) as caught:
        validate(markup)
    problems = caught.value.problems
    assert [(p.line, p.column, p.token) for p in problems] == [
        (1, 3, "far than ever"),  # no accent in the one phrase
        (1, 8, "XX"),
        (1, 19, "1+2"),  # never closed
        (2, 9, "L"),  # register mid-phrase
        (3, 3, "ever"),  # no final tone
        (3, 9, "S*"),  # baton without accent
    ]
    assert str(caught.value).splitlines()[1].startswith("t.ruth:1:8: unknown jog code")


def test_programmatic_markup_without_positions_is_checked_too() -> None:
    problems = check_markup(Markup((Word("far"),)))
    assert [p.message for p in problems] == [
        "the utterance must end with a phrase-final tone, but its last word 'far' has none",
        "phrase 'far' has no pitch accent; every phrase needs at least one",
    ]
