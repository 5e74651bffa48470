"""The s-expression layer: tokens keep their positions; syntax errors say where and what."""

from __future__ import annotations

import pytest

from ruth_engine.errors import MarkupError, Problem
from ruth_engine.markup.sexpr import Atom, SList, TokenKind, read_document, tokenize


def syntax_error(text: str) -> Problem:
    with pytest.raises(MarkupError) as caught:
        read_document(text, "t.ruth")
    assert len(caught.value.problems) == 1
    return caught.value.problems[0]


def test_tokens_carry_line_and_column() -> None:
    tokens = tokenize('(far\n  "gr\\"eat" ; note\n)')
    assert [(t.kind, t.value, t.line, t.column) for t in tokens] == [
        (TokenKind.OPEN, "(", 1, 1),
        (TokenKind.SYMBOL, "far", 1, 2),
        (TokenKind.STRING, 'gr"eat', 2, 3),
        (TokenKind.CLOSE, ")", 3, 1),
    ]
    assert tokens[2].text == '"gr\\"eat"'


def test_symbols_stop_only_at_whitespace_parens_quotes_and_semicolons() -> None:
    tokens = tokenize('L+!H*"x"1+2;c\n%H)')
    assert [t.value for t in tokens] == ["L+!H*", "x", "1+2", "%H", ")"]


def test_strings_keep_newlines_and_unescape_backslashes() -> None:
    document = read_document('("a\nb\\\\c;()")')
    assert document.items == (Atom("a\nb\\c;()", True, 1, 2),)


def test_nested_lists_are_located_at_their_opening_parenthesis() -> None:
    document = read_document("(\n (far ()))")
    entry = document.items[0]
    assert isinstance(entry, SList)
    assert (entry.line, entry.column) == (2, 2)
    assert entry.items[1] == SList((), 2, 7)


def test_unclosed_list_points_at_the_innermost_open_parenthesis() -> None:
    # far's entry lacks its ')', so it swallows the next entry and is the one left open.
    problem = syntax_error('((far ((accent "H*"))\n (greater ((tone "L-L%")))')
    assert (problem.source, problem.line, problem.column, problem.token) == ("t.ruth", 1, 2, "(")
    assert problem.message == ("unclosed list: this '(' is still open where the input ends"
                               " (line 2, column 27)")
    assert problem.expected == (")",)


def test_stray_close_after_the_top_level_list() -> None:
    problem = syntax_error("((far ())))")
    assert (problem.line, problem.column, problem.token) == (1, 11, ")")
    assert problem.message == "stray ')': the top-level list is already closed"


def test_stray_close_at_the_start() -> None:
    problem = syntax_error("\n )")
    assert (problem.line, problem.column, problem.message) == (2, 2, "stray ')' with no list open")


def test_trailing_input_after_the_top_level_list() -> None:
    problem = syntax_error("((far ()))\n(more)")
    assert (problem.line, problem.column, problem.token) == (2, 1, "(")
    assert problem.message == "unexpected input after the top-level list"
    assert problem.expected == ("end of input",)


def test_unterminated_string() -> None:
    problem = syntax_error('((far ((accent "H*))))')
    assert (problem.line, problem.column, problem.token) == (1, 16, '"H*))))')
    assert problem.message == "unterminated string: no closing '\"' before the end of the input"
    assert problem.expected == ('"',)


def test_unknown_escape() -> None:
    problem = syntax_error('(("a\\nb"))')
    assert (problem.line, problem.column, problem.token) == (1, 5, "\\n")
    assert problem.message == "unknown escape in a string"


def test_empty_input_and_comment_only_input() -> None:
    problem = syntax_error("; nothing here\n")
    assert (problem.line, problem.column, problem.token) == (2, 1, "")
    assert problem.message == "no markup: expected a list of word entries"


def test_top_level_must_be_a_list() -> None:
    problem = syntax_error("far")
    assert problem.message == "markup must be one list of word entries"
    assert str(problem) == "t.ruth:1:1: markup must be one list of word entries (found 'far'); expected ("
