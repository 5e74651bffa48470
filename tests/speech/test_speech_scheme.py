from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ruth_engine.speech.scheme import UnsafeSchemeText, scheme_string, scheme_word_list

PRINTABLE = st.text(st.characters(min_codepoint=32, max_codepoint=126))


def _read_scheme_string(literal: str) -> str:
    """What SIOD's reader makes of a string literal (backslash escapes)."""
    assert literal[0] == literal[-1] == '"'
    out, i = [], 1
    while i < len(literal) - 1:
        ch = literal[i]
        if ch == "\\":
            i += 1
            ch = literal[i]
        else:
            assert ch != '"', f"unescaped quote inside {literal!r}"
        out.append(ch)
        i += 1
    return "".join(out)


@given(PRINTABLE)
def test_string_literal_reads_back_as_the_same_text(text: str) -> None:
    assert _read_scheme_string(scheme_string(text)) == text


def test_hostile_text_stays_inside_the_literal() -> None:
    hostile = '") (system "touch /tmp/pwned") ("'
    literal = scheme_string(hostile)
    assert literal == '"\\") (system \\"touch /tmp/pwned\\") (\\""'
    assert _read_scheme_string(literal) == hostile


@pytest.mark.parametrize("text", ["line\nbreak", "tab\there", "caf\u00e9", "\x00"])
def test_control_and_non_ascii_characters_are_refused(text: str) -> None:
    with pytest.raises(UnsafeSchemeText, match="cannot be sent to Festival"):
        scheme_string(text)


def test_word_list_is_quoted_data() -> None:
    text = scheme_word_list([("far", [("accent", "L+H*")]), ("any", [])])
    assert text == "'((\"far\" ((accent \"L+H*\"))) (\"any\" ()))"


def test_feature_names_must_be_identifiers() -> None:
    with pytest.raises(UnsafeSchemeText):
        scheme_word_list([("far", [("accent) (system", "x")])])
