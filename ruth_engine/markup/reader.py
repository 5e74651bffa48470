"""Reading RUTH markup (the paper's Figure 6) into :class:`Markup` values.

The grammar: one list of word entries, ``((WORD ((name "value") (name) ...)) ...)``.
A word entry is ``(WORD ATTRLIST)``, ``(WORD)`` or a bare WORD; WORD is a symbol or a
string; a value is a string or a bare symbol, whose text is kept as written. Each entry is
read on its own so that one bad entry does not hide the problems of the others; all of
them are raised together. The paper's rules (inventories, phrasing) are checked later, by
:mod:`ruth_engine.markup.validate`.
"""

from __future__ import annotations

from pathlib import Path

from ruth_engine.errors import MarkupError, Problem
from ruth_engine.markup.model import Attribute, Markup, Word
from ruth_engine.markup.sexpr import Atom, Node, SList, read_document

_ENTRY_FORM = '(WORD ((name "value") ...))'
_ATTRIBUTE_FORMS = ('(name "value")', "(name)")


def parse_markup(text: str, source: str = "<string>") -> Markup:
    """The markup written in ``text``; MarkupError holding every problem found."""
    document = read_document(text, source)
    words: list[Word] = []
    problems: list[Problem] = []
    for node in document.items:
        word, found = _read_entry(node, source)
        problems.extend(found)
        if word is not None:
            words.append(word)
    if problems:
        raise MarkupError(problems)
    return Markup(tuple(words), source)


MAX_MARKUP_BYTES = 2_000_000


def read_markup(path: str | Path) -> Markup:
    """The markup in the file at ``path``, named in errors as given."""
    source = str(path)
    try:
        data = Path(path).read_bytes()
    except OSError as error:
        reason = error.strerror or str(error)
        raise MarkupError([Problem(source, 1, 1, "", f"cannot read markup file: {reason}")]) \
            from error
    if len(data) > MAX_MARKUP_BYTES:
        raise MarkupError([Problem(source, 1, 1, "", f"the file has {len(data)} bytes; markup "
                                   f"is read up to {MAX_MARKUP_BYTES} (about 40,000 words)")])
    return parse_markup(_decode(data, source), source)


def _decode(data: bytes, source: str) -> str:
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as error:
        before = data[:error.start]
        line = before.count(b"\n") + 1
        column = len(before) - (before.rfind(b"\n") + 1) + 1  # in bytes: the text is not UTF-8
        bad = data[error.start:error.end].hex(" ")
        raise MarkupError([Problem(source, line, column, bad,
                                   "markup file is not valid UTF-8 text", ("UTF-8",))]) \
            from error


def _problem(source: str, node: Node, token: str, message: str,
             expected: tuple[str, ...] = ()) -> Problem:
    return Problem(source, node.line, node.column, token, message, expected)


def _token(node: Node) -> str:
    return node.text if isinstance(node, Atom) else "("


def _read_entry(node: Node, source: str) -> tuple[Word | None, list[Problem]]:
    """One word entry; None with the reasons when it cannot be read."""
    if isinstance(node, Atom):
        return Word(node.text, (), node.line, node.column), []
    shape = _entry_shape_problem(node, source)
    if shape is not None:
        return None, [shape]
    head = node.items[0]
    assert isinstance(head, Atom)  # _entry_shape_problem checked it
    if len(node.items) == 1:
        return Word(head.text, (), head.line, head.column), []
    attributes, problems = _read_attributes(node.items[1], source)
    if problems:
        return None, problems
    return Word(head.text, attributes, head.line, head.column), []


def _entry_shape_problem(entry: SList, source: str) -> Problem | None:
    items = entry.items
    if not items:
        return _problem(source, entry, "()", "empty word entry", (_ENTRY_FORM,))
    if isinstance(items[0], SList):
        return _problem(source, items[0], "(",
                        "a word entry must start with its word", (_ENTRY_FORM,))
    if len(items) > 2:
        word = items[0].text
        return _problem(source, items[2], _token(items[2]),
                        f"word {word!r} has more than one attribute list; put all of its"
                        " attributes inside one list", (_ENTRY_FORM,))
    return None


def _read_attributes(node: Node, source: str) -> tuple[tuple[Attribute, ...], list[Problem]]:
    if isinstance(node, Atom):
        return (), [_problem(source, node, node.text,
                             "expected the word's attribute list after the word",
                             (_ENTRY_FORM,))]
    if node.items and isinstance(node.items[0], Atom):
        # The usual slip: ``(far (accent "H*"))`` with the outer list left out.
        return (), [_problem(source, node, node.items[0].text,
                             "attributes must be wrapped in a list of their own, as in"
                             ' (far ((accent "H*")))', (_ENTRY_FORM,))]
    attributes: list[Attribute] = []
    problems: list[Problem] = []
    for item in node.items:
        result = _read_attribute(item, source)
        if isinstance(result, Problem):
            problems.append(result)
        else:
            attributes.append(result)
    return tuple(attributes), problems


def _read_attribute(node: Node, source: str) -> Attribute | Problem:
    if isinstance(node, Atom):
        return _problem(source, node, node.text, "expected an attribute", _ATTRIBUTE_FORMS)
    if not node.items:
        return _problem(source, node, "()", "empty attribute", _ATTRIBUTE_FORMS)
    name = node.items[0]
    if isinstance(name, SList):
        return _problem(source, name, "(", "an attribute must start with its name",
                        _ATTRIBUTE_FORMS)
    if len(node.items) > 2:
        return _problem(source, node.items[2], _token(node.items[2]),
                        f"attribute {name.text!r} takes at most one value", _ATTRIBUTE_FORMS)
    value = node.items[1] if len(node.items) == 2 else None
    if isinstance(value, SList):
        return _problem(source, value, "(",
                        f"the value of {name.text!r} must be a string or a symbol, not a list",
                        _ATTRIBUTE_FORMS)
    text = None if value is None else value.text
    return Attribute(name.text, text, node.line, node.column)
