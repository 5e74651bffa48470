"""Writing :class:`Markup` back as text in the layout of the paper's Figure 6.

One word entry per line. Values are always quoted, so that reading them back cannot turn
them into anything else; words and attribute names are bare symbols only when made of
characters that can never be mistaken for syntax. ``parse_markup(format_markup(m)) == m``
for every markup ``m``.
"""

from __future__ import annotations

from ruth_engine.markup.model import Attribute, Markup, Word

_SAFE_PUNCTUATION = "'-."


def format_markup(markup: Markup) -> str:
    """The text of ``markup``, ending in a newline."""
    if not markup.words:
        return "()\n"
    return "(" + "\n ".join(_format_word(word) for word in markup.words) + ")\n"


def _format_word(word: Word) -> str:
    attributes = " ".join(_format_attribute(a) for a in word.attributes)
    return f"({_symbol_or_string(word.text)} ({attributes}))"


def _format_attribute(attribute: Attribute) -> str:
    name = _symbol_or_string(attribute.name)
    if attribute.value is None:
        return f"({name})"
    return f"({name} {_quote(attribute.value)})"


def _symbol_or_string(text: str) -> str:
    safe = text != "" and all(c.isalnum() or c in _SAFE_PUNCTUATION for c in text)
    return text if safe else _quote(text)


def _quote(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'
