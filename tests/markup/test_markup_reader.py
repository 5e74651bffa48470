"""Reading markup text and files into Markup values."""

from __future__ import annotations

from pathlib import Path

import pytest

from ruth_engine.errors import MarkupError, Problem
from ruth_engine.markup.model import Attribute, Markup, Word
from ruth_engine.markup.reader import parse_markup, read_markup

FIGURE6 = Path(__file__).parents[2] / "examples" / "figure6.ruth"


def structural_problems(text: str) -> tuple[Problem, ...]:
    with pytest.raises(MarkupError) as caught:
        parse_markup(text, "t.ruth")
    return caught.value.problems


def attrs(*pairs: tuple[str, str | None]) -> tuple[Attribute, ...]:
    return tuple(Attribute(name, value) for name, value in pairs)


def test_figure6_word_by_word() -> None:
    markup = read_markup(FIGURE6)
    assert markup.source == str(FIGURE6)
    assert markup.words == (
        Word("far", attrs(("register", "HL"), ("accent", "L+H*"), ("jog", "TR"))),
        Word("greater", attrs(("accent", "!H*"), ("tone", "H-"), ("jog", None))),
        Word("than", attrs(("register", "HL-H"), ("brow", "1+2"))),
        Word("any", ()),
        Word("similar", attrs(("accent", "L+H*"), ("jog", "D*"))),
        # The bundled example adds a part of speech, so Festival says the noun OB-ject.
        Word("object", attrs(("accent", "!H*"), ("tone", "L-"), ("brow", None), ("pos", "nn"))),
        Word("ever", attrs(("register", "L"), ("accent", "L+H*"), ("jog", "U*"))),
        Word("discovered", attrs(("accent", "L+!H*"), ("tone", "L-L%"))),
    )


def test_figure6_positions_count_the_comment_header() -> None:
    words = read_markup(FIGURE6).words
    assert (words[0].line, words[0].column) == (3, 3)
    jog = words[0].get("jog")
    assert jog is not None and (jog.line, jog.column) == (3, 40)
    assert (words[1].line, words[1].column) == (4, 3)


def test_read_markup_accepts_a_string_path_and_names_it() -> None:
    relative = str(FIGURE6)
    assert read_markup(relative).source == relative


def test_bare_words_quoted_words_and_short_entries() -> None:
    markup = parse_markup('(hello "New York" (there) ("o\'clock" ()) (ok ((pos nn) (blink))))')
    assert markup == Markup((
        Word("hello"), Word("New York"), Word("there"), Word("o'clock"),
        Word("ok", attrs(("pos", "nn"), ("blink", None))),
    ))


def test_comments_anywhere() -> None:
    markup = parse_markup('; header\n((far ; the word\n  ((accent "H*"))) ; end\n)\n; tail')
    assert markup.words == (Word("far", attrs(("accent", "H*"))),)


def test_empty_document_is_an_empty_utterance() -> None:
    assert parse_markup("()").words == ()


def test_attribute_wrapped_in_too_few_parentheses() -> None:
    (problem,) = structural_problems('((far (accent "H*")))')
    assert (problem.line, problem.column, problem.token) == (1, 7, "accent")
    assert problem.message == ('attributes must be wrapped in a list of their own,'
                               ' as in (far ((accent "H*")))')


def test_structural_problems_are_collected_across_entries() -> None:
    problems = structural_problems(
        '(()\n (far "x")\n ((a))\n (b () ())\n (c ((a) x))\n (d ((e "1" "2") (f (g)) ())))')
    assert [p.token for p in problems] == ["()", "x", "(", "(", "x", "2", "(", "()"]
    assert [(p.line, p.column, p.message) for p in problems] == [
        (1, 2, "empty word entry"),
        (2, 7, "expected the word's attribute list after the word"),
        (3, 3, "a word entry must start with its word"),
        (4, 8, "word 'b' has more than one attribute list; put all of its attributes"
               " inside one list"),
        (5, 10, "expected an attribute"),
        (6, 13, "attribute 'e' takes at most one value"),
        (6, 21, "the value of 'f' must be a string or a symbol, not a list"),
        (6, 26, "empty attribute"),
    ]


def test_missing_file_is_a_markup_error(tmp_path: Path) -> None:
    path = tmp_path / "missing.ruth"
    with pytest.raises(MarkupError) as caught:
        read_markup(path)
    (problem,) = caught.value.problems
    assert problem.source == str(path)
    assert problem.message == "cannot read markup file: No such file or directory"


def test_directory_is_a_markup_error(tmp_path: Path) -> None:
    with pytest.raises(MarkupError, match="cannot read markup file"):
        read_markup(tmp_path)


def test_undecodable_file_is_a_markup_error(tmp_path: Path) -> None:
    path = tmp_path / "latin1.ruth"
    path.write_bytes(b'((far ())\n (caf\xe9 ()))')
    with pytest.raises(MarkupError) as caught:
        read_markup(path)
    (problem,) = caught.value.problems
    assert (problem.line, problem.column, problem.token) == (2, 6, "e9")
    assert problem.message == "markup file is not valid UTF-8 text"


def test_byte_order_mark_is_ignored(tmp_path: Path) -> None:
    path = tmp_path / "bom.ruth"
    path.write_bytes(b"\xef\xbb\xbf((far ()))")
    assert read_markup(path).words == (Word("far"),)
