"""Plain text to markup by the paper's heuristics. (Tests ruth_engine/annotate.py; kept with
the markup tests because annotation produces markup and is checked by its rules.)"""

from __future__ import annotations

import pytest

from ruth_engine.annotate import accented_words, annotate, is_content_word, spell_number
from ruth_engine.errors import MarkupError
from ruth_engine.markup.model import Markup
from ruth_engine.markup.validate import check_markup, phrase_spans


def marks(markup: Markup) -> list[tuple[str, str | None, str | None]]:
    return [(w.text, w.value("accent"), w.value("tone")) for w in markup.words]


def test_new_content_words_accented_and_sentence_tones() -> None:
    markup = annotate("The odds are one in five hundred. Is it an asteroid?")
    assert marks(markup) == [
        ("The", None, None), ("odds", "H*", None), ("are", None, None), ("one", "H*", None),
        ("in", None, None), ("five", "H*", None), ("hundred", "H*", "L-L%"),
        ("Is", None, None), ("it", None, None), ("an", None, None),
        ("asteroid", "H*", "H-H%"),
    ]
    assert check_markup(markup) == []


def test_repeated_content_word_is_not_reaccented_case_insensitively() -> None:
    markup = annotate("Rocks fall. Big rocks fall slowly.")
    assert marks(markup)[2:] == [("Big", "H*", None), ("rocks", None, None),
                                 ("fall", None, None), ("slowly", "H*", "L-L%")]


def test_wh_question_falls() -> None:
    assert annotate("Where is the comet?").words[-1].value("tone") == "L-L%"


def test_commas_semicolons_and_colons_end_intermediate_phrases() -> None:
    markup = annotate("First, second; third: fourth!")
    assert [w.value("tone") for w in markup.words] == ["L-", "L-", "L-", "L-L%"]


def test_long_clause_is_cut_after_every_fourth_content_word() -> None:
    markup = annotate("Red green blue black of white pink grey.")
    assert [w.value("tone") for w in markup.words] == [None, None, None, "L-", None, None, None,
                                                       "L-L%"]


def test_a_cut_never_splits_a_noun_phrase() -> None:
    # the fourth content word is "old": the old cut read "an old L- | spacecraft"
    markup = annotate("Young scientists found an old spacecraft orbiting the moon.")
    tones = {w.text: w.value("tone") for w in markup.words}
    assert tones["old"] is None and tones["spacecraft"] is None
    assert tones["orbiting"] == "L-" and tones["moon"] == "L-L%"


def test_a_run_without_a_constituent_boundary_is_not_cut() -> None:
    markup = annotate("Red green blue black white pink grey.")
    assert [w.value("tone") for w in markup.words][:-1] == [None] * 6


def test_negated_contractions_are_all_auxiliaries() -> None:
    markup = annotate("I can't go, I don't know, it isn't here, we won't stay, they shouldn't care.")
    for word in ("can't", "don't", "isn't", "won't", "shouldn't"):
        assert not is_content_word(word)
    assert all(w.value("accent") is None for w in markup.words
               if w.text.endswith("n't"))


def test_accent_strategies() -> None:
    text = "Tell me about your mother and your father."
    def accented(strategy: str) -> list[str]:
        return [w.text for w in annotate(text, strategy).words if w.value("accent")]
    assert accented("all") == ["Tell", "mother", "father"]
    assert accented("final") == ["father"]
    none = annotate(text, "none")
    assert [(w.text, w.value("accent")) for w in none.words if w.value("accent")] == [
        ("father", "L*")]
    fragment = accented_words("your mother and your father", "none")
    assert [w.value("accent") for w in fragment] == [None] * 5
    assert [w.text for w in accented_words("my 2 cats", "all") if w.value("accent")] == [
        "two", "cats"]


def test_no_cut_when_no_content_word_would_follow() -> None:
    markup = annotate("Red green blue black of it.")
    assert phrase_spans(markup) == [(0, 5)]


def test_phrase_without_new_content_word_accents_its_last_content_word() -> None:
    markup = annotate("Comets fly, comets fly.")
    assert marks(markup)[2:] == [("comets", None, None), ("fly", "H*", "L-L%")]


def test_phrase_of_function_words_accents_its_last_word() -> None:
    markup = annotate("Comets, and it.")
    assert marks(markup)[1:] == [("and", None, None), ("it", "H*", "L-L%")]


def test_apostrophes_kept_other_punctuation_stripped() -> None:
    markup = annotate("RUTH\u2019s \"talking\" head (it's new) -- isn't it?")
    assert [w.text for w in markup.words] == ["RUTH's", "talking", "head", "it's", "new",
                                              "isn't", "it"]
    assert markup.words[3].value("accent") is None  # "it's" is a function word


def test_digits_are_spelled_out() -> None:
    markup = annotate("It weighs 2,004 kilograms.")
    assert [w.text for w in markup.words] == ["It", "weighs", "two", "thousand", "four",
                                              "kilograms"]


@pytest.mark.parametrize(("digits", "words"), [
    ("0", ["zero"]),
    ("21", ["twenty", "one"]),
    ("500", ["five", "hundred"]),
    ("1,250", ["one", "thousand", "two", "hundred", "fifty"]),
    ("3.14", ["three", "point", "one", "four"]),
    ("007", ["zero", "zero", "seven"]),
])
def test_spell_number(digits: str, words: list[str]) -> None:
    assert spell_number(digits) == words


def test_content_words() -> None:
    assert is_content_word("asteroid")
    assert not is_content_word("The")
    assert not is_content_word("they've")


def test_text_without_final_punctuation_still_ends_in_a_final_tone() -> None:
    assert annotate("no period here").words[-1].value("tone") == "L-L%"


@pytest.mark.parametrize("text", ["", "   ", "?!. ,;", "-- ()"])
def test_wordless_text_is_an_error(text: str) -> None:
    with pytest.raises(MarkupError) as caught:
        annotate(text)
    assert caught.value.problems[0].message == (
        "no words to annotate: the text holds no letters or digits")
