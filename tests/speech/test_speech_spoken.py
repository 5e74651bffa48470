from __future__ import annotations

import pytest

from ruth_engine.errors import MarkupError
from ruth_engine.markup.reader import parse_markup
from ruth_engine.numbers import number_words
from ruth_engine.speech.spoken import spoken_words
from ruth_engine.speech.synthesize import festival_words


def _parts(markup_text: str) -> list[tuple[str, ...]]:
    return [w.parts for w in spoken_words(parse_markup(markup_text))]


def test_plain_words_are_lower_cased() -> None:
    assert _parts('((Far ()) ("It\'s" ()))') == [("far",), ("it's",)]


def test_digits_hyphens_and_accents_become_speakable_words() -> None:
    assert _parts('(("500" ()) ("well-known" ()) ("caf\u00e9" ()) ("U.S." ()))') == [
        ("five", "hundred"), ("well", "known"), ("cafe",), ("u", "s"),
    ]


def test_hostile_word_is_refused_with_its_position() -> None:
    text = '((far ())\n ("\\") (system \\"touch /tmp/x\\") (\\"" ((accent "H*") (tone "L-L%"))))'
    with pytest.raises(MarkupError) as caught:
        spoken_words(parse_markup(text, "hostile.ruth"))
    problem, = caught.value.problems
    assert (problem.source, problem.line, problem.column) == ("hostile.ruth", 2, 3)
    assert "word cannot be spoken" in str(problem)
    assert 'system "touch /tmp/x"' in problem.token


def test_bad_pos_value_is_refused() -> None:
    with pytest.raises(MarkupError, match="part-of-speech tag"):
        spoken_words(parse_markup('((object ((pos "nn) (system"))))'))


def test_multi_part_words_put_accent_and_tone_last_register_first() -> None:
    markup = parse_markup('(("500" ((register "L") (accent "H*") (tone "L-L%") (pos "cd"))))')
    words, owner = festival_words(markup, spoken_words(markup))
    assert words == [("five", [("register", "L"), ("pos", "cd")]),
                     ("hundred", [("accent", "H*"), ("tone", "L-L%"), ("pos", "cd")])]
    assert owner == [0, 0]


@pytest.mark.parametrize("n, words", [
    (0, "zero"), (7, "seven"), (13, "thirteen"), (40, "forty"), (99, "ninety nine"),
    (500, "five hundred"), (1001, "one thousand one"),
    (2026, "two thousand twenty six"), (3_000_000, "three million"),
])
def test_number_words(n: int, words: str) -> None:
    assert " ".join(number_words(n)) == words
