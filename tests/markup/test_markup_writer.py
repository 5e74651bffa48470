"""Writing markup: Figure 6's layout, and a lossless round trip for any markup at all."""

from __future__ import annotations

from pathlib import Path

from hypothesis import given
from hypothesis import strategies as st

from ruth_engine.markup.model import Attribute, Markup, Word
from ruth_engine.markup.reader import parse_markup, read_markup
from ruth_engine.markup.writer import format_markup

FIGURE6 = Path(__file__).parents[2] / "examples" / "figure6.ruth"

# Characters that break naive writers: quotes, escapes, parentheses, comments, blanks.
_TRICKY = st.sampled_from(list('"\\();\n\r\t \u00a0\u2028'))
_TEXT = st.text(st.one_of(st.characters(), _TRICKY), max_size=12)

_ATTRIBUTES = st.builds(Attribute, _TEXT, st.none() | _TEXT)
_WORDS = st.builds(Word, _TEXT, st.lists(_ATTRIBUTES, max_size=4).map(tuple))
_MARKUPS = st.builds(Markup, st.lists(_WORDS, max_size=6).map(tuple))


def test_figure6_is_written_in_its_own_layout() -> None:
    text = FIGURE6.read_text(encoding="utf-8")
    body = "".join(text.splitlines(keepends=True)[2:])  # without the comment header
    assert format_markup(read_markup(FIGURE6)) == body


def test_empty_utterance() -> None:
    assert format_markup(Markup(())) == "()\n"


def test_words_are_bare_only_when_safe_and_values_always_quoted() -> None:
    markup = Markup((
        Word("o'clock-3.5", (Attribute("pos", "nn"), Attribute("blink", None))),
        Word("New York", (Attribute("my attr", 'say "hi" \\'),)),
        Word(""),
    ))
    assert format_markup(markup) == (
        '((o\'clock-3.5 ((pos "nn") (blink)))\n'
        ' ("New York" (("my attr" "say \\"hi\\" \\\\")))\n'
        ' ("" ()))\n')


@given(_MARKUPS)
def test_round_trip(markup: Markup) -> None:
    assert parse_markup(format_markup(markup)) == markup
