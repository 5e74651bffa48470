"""A small s-expression reader for RUTH markup, keeping the 1-based line and column of
every token so that later checks can point at the exact spot in the file.

Syntax: ``(`` and ``)``; ``;`` starts a comment to the end of the line; strings are in
double quotes with the escapes ``\\"`` and ``\\\\`` only (anything else inside a string,
newlines included, is literal, so any text round-trips); a bare symbol is a run of any
characters other than whitespace, parentheses, ``"`` and ``;``. A document is exactly one
list. Syntax errors stop reading: nothing after them can be trusted.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from ruth_engine.errors import MarkupError, Problem

_DELIMITERS = '()";'
_ESCAPES = {'"': '"', "\\": "\\"}


class TokenKind(Enum):
    OPEN = "("
    CLOSE = ")"
    STRING = "string"
    SYMBOL = "symbol"


@dataclass(frozen=True)
class Token:
    kind: TokenKind
    text: str  # the token as written in the file, quotes and escapes included
    value: str  # a string's contents after escapes; otherwise the same as ``text``
    line: int
    column: int


@dataclass(frozen=True)
class Atom:
    """A string or a bare symbol. ``quoted`` says which; ``text`` is the value."""

    text: str
    quoted: bool
    line: int
    column: int


@dataclass(frozen=True)
class SList:
    """A parenthesised list, located at its opening parenthesis."""

    items: tuple[Node, ...]
    line: int
    column: int


Node = Atom | SList


class _Scanner:
    """Walks the text one character at a time, tracking line and column."""

    def __init__(self, text: str, source: str) -> None:
        self.text = text
        self.source = source
        self.index = 0
        self.line = 1
        self.column = 1

    def at_end(self) -> bool:
        return self.index >= len(self.text)

    def peek(self) -> str:
        return self.text[self.index]

    def advance(self) -> str:
        char = self.text[self.index]
        self.index += 1
        if char == "\n":
            self.line, self.column = self.line + 1, 1
        else:
            self.column += 1
        return char


def tokenize(text: str, source: str = "<string>") -> list[Token]:
    """Every token of ``text``, comments and whitespace dropped."""
    scanner = _Scanner(text, source)
    tokens: list[Token] = []
    while _skip_blanks(scanner):
        tokens.append(_next_token(scanner))
    return tokens


def _skip_blanks(scanner: _Scanner) -> bool:
    """Skip whitespace and comments; True if a token follows."""
    while not scanner.at_end():
        char = scanner.peek()
        if char == ";":
            while not scanner.at_end() and scanner.peek() != "\n":
                scanner.advance()
        elif char.isspace():
            scanner.advance()
        else:
            return True
    return False


def _next_token(scanner: _Scanner) -> Token:
    line, column = scanner.line, scanner.column
    char = scanner.peek()
    if char in "()":
        scanner.advance()
        kind = TokenKind.OPEN if char == "(" else TokenKind.CLOSE
        return Token(kind, char, char, line, column)
    if char == '"':
        return _string(scanner)
    start = scanner.index
    while not scanner.at_end() and not _ends_symbol(scanner.peek()):
        scanner.advance()
    symbol = scanner.text[start:scanner.index]
    return Token(TokenKind.SYMBOL, symbol, symbol, line, column)


def _ends_symbol(char: str) -> bool:
    return char.isspace() or char in _DELIMITERS


def _string(scanner: _Scanner) -> Token:
    line, column, start = scanner.line, scanner.column, scanner.index
    scanner.advance()  # the opening quote
    value: list[str] = []
    while not scanner.at_end():
        char = scanner.advance()
        if char == '"':
            return Token(TokenKind.STRING, scanner.text[start:scanner.index], "".join(value),
                         line, column)
        value.append(_escape(scanner) if char == "\\" else char)
    written = scanner.text[start:start + 20].split("\n")[0]
    raise _error(scanner.source, line, column, written,
                 "unterminated string: no closing '\"' before the end of the input",
                 ('"',))


def _escape(scanner: _Scanner) -> str:
    """The character a backslash escape stands for; the backslash is already read."""
    line, column = scanner.line, scanner.column - 1
    if scanner.at_end():
        return "\\"  # the unterminated string is reported by the caller
    char = scanner.advance()
    if char not in _ESCAPES:
        raise _error(scanner.source, line, column, "\\" + char, "unknown escape in a string",
                     ('\\"', "\\\\"))
    return _ESCAPES[char]


def read_document(text: str, source: str = "<string>") -> SList:
    """The one top-level list of ``text``; MarkupError on any syntax error."""
    tokens = tokenize(text, source)
    _check_start(tokens, text, source)
    stack: list[tuple[Token, list[Node]]] = []
    for index, token in enumerate(tokens):
        if token.kind is TokenKind.OPEN:
            stack.append((token, []))
        elif token.kind is TokenKind.CLOSE:
            opener, items = stack.pop()
            node = SList(tuple(items), opener.line, opener.column)
            if not stack:
                _check_rest(tokens[index + 1:], source)
                return node
            stack[-1][1].append(node)
        else:
            stack[-1][1].append(Atom(token.value, token.kind is TokenKind.STRING,
                                     token.line, token.column))
    raise _unclosed(stack[-1][0], text, source)


def _check_start(tokens: list[Token], text: str, source: str) -> None:
    """The document must open with ``(``; the stack walk relies on it."""
    if not tokens:
        line, column = _end_position(text)
        raise _error(source, line, column, "",
                     "no markup: expected a list of word entries", ("(",))
    first = tokens[0]
    if first.kind is TokenKind.CLOSE:
        raise _error(source, first.line, first.column, first.text,
                     "stray ')' with no list open", ("(",))
    if first.kind is not TokenKind.OPEN:
        raise _error(source, first.line, first.column, first.text,
                     "markup must be one list of word entries", ("(",))


def _check_rest(rest: list[Token], source: str) -> None:
    if not rest:
        return
    token = rest[0]
    message = ("stray ')': the top-level list is already closed" if token.kind is TokenKind.CLOSE
               else "unexpected input after the top-level list")
    raise _error(source, token.line, token.column, token.text, message, ("end of input",))


def _unclosed(opener: Token, text: str, source: str) -> MarkupError:
    line, column = _end_position(text)
    return _error(source, opener.line, opener.column, opener.text,
                  f"unclosed list: this '(' is still open where the input ends"
                  f" (line {line}, column {column})", (")",))


def _end_position(text: str) -> tuple[int, int]:
    lines = text.split("\n")
    return len(lines), len(lines[-1]) + 1


def _error(source: str, line: int, column: int, token: str, message: str,
           expected: tuple[str, ...]) -> MarkupError:
    return MarkupError([Problem(source, line, column, token, message, expected)])
