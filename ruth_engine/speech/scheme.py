"""Writing data for Festival's Scheme so that it can only ever be read as data.

Festival's Scheme has ``system``: text spliced into Scheme source could run shell
commands. Everything the project sends that came from a user is a string literal built
here (escaped, and restricted to printable characters), inside a quoted list, passed to
``Utterance``, which does not evaluate its argument.
"""

from __future__ import annotations

from collections.abc import Sequence

from ruth_engine.errors import RuthError


class UnsafeSchemeText(RuthError):
    """Text that cannot be sent to Festival even as a quoted string."""


def scheme_string(text: str) -> str:
    """``text`` as a Scheme string literal: backslashes and quotes escaped.

    Control characters (newlines included) and non-ASCII text are refused: SIOD's reader
    handles neither reliably, and the speech layer never needs them.
    """
    for ch in text:
        if not (" " <= ch <= "~"):
            raise UnsafeSchemeText(f"character {ch!r} cannot be sent to Festival in {text!r}")
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def scheme_number(value: float) -> str:
    if value != value or value in (float("inf"), float("-inf")):
        raise UnsafeSchemeText(f"not a finite number: {value!r}")
    return repr(float(value))


FestivalWord = tuple[str, Sequence[tuple[str, str]]]  # (word, ((feature, value), ...))


def scheme_word_list(words: Sequence[FestivalWord]) -> str:
    """A quoted Words-utterance list: ``'(("far" ((accent "L+H*"))) ...)``."""
    entries = []
    for text, features in words:
        feats = " ".join(f"({_feature_name(n)} {scheme_string(v)})" for n, v in features)
        entries.append(f"({scheme_string(text)} ({feats}))")
    return "'(" + " ".join(entries) + ")"


def _feature_name(name: str) -> str:
    # Feature names are the project's own constants, never user text; check anyway.
    if not name.isidentifier() or not name.isascii():
        raise UnsafeSchemeText(f"not a feature name: {name!r}")
    return name
