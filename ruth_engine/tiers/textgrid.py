"""Praat TextGrid files <-> :class:`TierSet`.

Writes Praat's long text form in UTF-8 (Praat reads UTF-8; it writes UTF-16 itself when a
label is not ASCII). Reads the long and the short text forms, in UTF-8 or UTF-16 (by
byte-order mark, or by the zero bytes of UTF-16 without one).

Both text forms are one stream of values: numbers, "strings" (a doubled quote is a quote)
and <flags>; the long form only adds ``name =`` labels and ``[n]`` indices around them,
which Praat's own reader skips, and so does :func:`_tokens`. Interval tiers in a TextGrid
cover their span without gaps: gaps are written as empty intervals and empty intervals
are not read back. A tier's own xmin/xmax is written as the set's and not read back.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from ruth_engine.bounds import MAX_COUNT, OutOfBounds, seconds, whole_number
from ruth_engine.fileio import atomic_write_text
from ruth_engine.tiers.errors import TierError, TierFormatError
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, Tier, TierSet

INTERVAL_CLASS, POINT_CLASS = "IntervalTier", "TextTier"


# -- writing -----------------------------------------------------------------------------

def textgrid_text(tierset: TierSet) -> str:
    """The tier set in Praat's long text form."""
    if not tierset.tiers:  # Praat refuses to make one, and crashes reading one
        raise TierError("a Praat TextGrid needs at least one tier; this tier set has none")
    lines = ['File type = "ooTextFile"', 'Object class = "TextGrid"', "",
             f"xmin = {_num(tierset.xmin)} ", f"xmax = {_num(tierset.xmax)} ",
             "tiers? <exists> ", f"size = {len(tierset.tiers)} ", "item []: "]
    for n, tier in enumerate(tierset.tiers, 1):
        lines += _tier_lines(n, tier, tierset)
    return "\n".join(lines) + "\n"


def _tier_lines(n: int, tier: Tier, tierset: TierSet) -> list[str]:
    kind = INTERVAL_CLASS if isinstance(tier, IntervalTier) else POINT_CLASS
    lines = [f"    item [{n}]:", f'        class = "{kind}" ', f"        name = {_str(tier.name)} ",
             f"        xmin = {_num(tierset.xmin)} ", f"        xmax = {_num(tierset.xmax)} "]
    if isinstance(tier, IntervalTier):
        filled = _filled(tier, tierset.xmin, tierset.xmax)
        lines.append(f"        intervals: size = {len(filled)} ")
        for i, item in enumerate(filled, 1):
            lines += [f"        intervals [{i}]:", f"            xmin = {_num(item.start)} ",
                      f"            xmax = {_num(item.end)} ",
                      f"            text = {_str(item.label)} "]
    else:
        lines.append(f"        points: size = {len(tier.items)} ")
        for i, point in enumerate(tier.items, 1):
            lines += [f"        points [{i}]:", f"            number = {_num(point.time)} ",
                      f"            mark = {_str(point.label)} "]
    return lines


def _filled(tier: IntervalTier, xmin: float, xmax: float) -> list[Interval]:
    """The tier's intervals with its gaps as empty intervals, covering xmin..xmax."""
    out: list[Interval] = []
    cursor = xmin
    for item in tier.items:
        if item.start > cursor:
            out.append(Interval(cursor, item.start, ""))
        out.append(item)
        cursor = item.end
    if cursor < xmax:
        out.append(Interval(cursor, xmax, ""))
    return out


def _num(value: float) -> str:
    """Shortest text that reads back as the same float; integral values without '.0'."""
    return str(int(value)) if float(value).is_integer() and abs(value) < 1e15 else repr(value)


def _str(text: str) -> str:
    return '"' + text.replace('"', '""') + '"'


def save_textgrid(tierset: TierSet, path: str | Path) -> None:
    atomic_write_text(path, textgrid_text(tierset))


# -- reading -----------------------------------------------------------------------------

@dataclass(frozen=True)
class _Token:
    kind: str  # "num" | "str" | "flag" | "end"
    text: str
    line: int


# An index "[n]" is bounded, so that a line of "[[[[..." is not scanned again from every
# "[" (seconds for 20,000 of them).
_TOKEN = re.compile(r'"(?:[^"]|"")*"|<[A-Za-z]+>|[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][-+]?[0-9]+)?'
                    r'|\[[^\]\n]{0,40}\]|![^\n]*|[A-Za-z_]+|\S', re.DOTALL)


def _tokens(text: str) -> Iterator[_Token]:
    line, pos = 1, 0
    for match in _TOKEN.finditer(text):
        line += text.count("\n", pos, match.start())
        pos = match.start()
        raw = match.group()
        first = raw[0]
        if first == '"':
            if len(raw) < 2 or not raw.endswith('"'):
                raise TierFormatError("", "a string is never closed (missing '\"')", line)
            yield _Token("str", raw[1:-1].replace('""', '"'), line)
        elif first == "<":
            yield _Token("flag", raw, line)
        elif first in "0123456789" or first in "+-." and len(raw) > 1:  # not "³"
            yield _Token("num", raw, line)
        # labels (xmin =, item), [n] indices and ! comments are skipped, as Praat does
    yield _Token("end", "", text.rstrip().count("\n") + 1)  # the last line written


class _Reader:
    def __init__(self, text: str, source: str) -> None:
        self.source = source
        self.tokens = _tokens(text)
        self.last_line = 1

    def _next(self, what: str) -> _Token:
        try:
            token = next(self.tokens)
        except TierFormatError as exc:
            raise TierFormatError(self.source, exc.detail, exc.line) from None
        self.last_line = token.line
        if token.kind == "end":
            raise TierFormatError(self.source, f"the file ends where {what} was expected",
                                  token.line)
        return token

    def _fail(self, token: _Token, what: str) -> TierFormatError:
        return TierFormatError(self.source, f"expected {what}, found {token.text!r}", token.line)

    def string(self, what: str) -> str:
        token = self._next(what)
        if token.kind != "str":
            raise self._fail(token, what + " (a quoted string)")
        return token.text

    def number(self, what: str) -> float:
        token = self._next(what)
        if token.kind != "num":
            raise self._fail(token, what + " (a number)")
        try:
            return seconds(float(token.text), what)
        except OutOfBounds as exc:
            raise TierFormatError(self.source, str(exc), token.line) from None

    def count(self, what: str) -> int:
        token = self._next(what)
        if token.kind != "num":
            raise self._fail(token, what + " (a whole number)")
        try:
            return whole_number(token.text, what, MAX_COUNT)
        except OutOfBounds as exc:
            raise TierFormatError(self.source, str(exc), token.line) from None

    def flag(self, what: str) -> str:
        token = self._next(what)
        if token.kind != "flag":
            raise self._fail(token, what)
        return token.text


def parse_textgrid(text: str, source: str = "<string>") -> TierSet:
    """The tier set of a TextGrid in the long or the short text form."""
    reader = _Reader(text.lstrip("\ufeff"), source)
    file_type = reader.string('the file type "ooTextFile"')
    if file_type not in ("ooTextFile", "ooTextFile short"):
        raise TierFormatError(source, f'expected File type = "ooTextFile", found {file_type!r}'
                              " (Praat's binary files cannot be read; save as a text file)", 1)
    object_class = reader.string('the object class "TextGrid"')
    if object_class != "TextGrid":
        raise TierFormatError(source, f'expected Object class = "TextGrid", found '
                              f"{object_class!r}", reader.last_line)
    xmin, xmax = reader.number("the TextGrid's xmin"), reader.number("the TextGrid's xmax")
    tiers: list[Tier] = []
    if reader.flag("tiers? <exists> or <absent>") == "<exists>":
        for n in range(1, reader.count("the number of tiers") + 1):
            tiers.append(_read_tier(reader, n))
    try:
        return TierSet(xmin, xmax, tuple(tiers), name=Path(source).stem)
    except TierError as exc:
        raise TierFormatError(source, str(exc), None) from exc


def _read_tier(reader: _Reader, n: int) -> Tier:
    kind = reader.string(f'the class of tier {n} ("IntervalTier" or "TextTier")')
    line = reader.last_line
    name = reader.string(f"the name of tier {n}")
    reader.number(f"the xmin of tier {name!r}")
    reader.number(f"the xmax of tier {name!r}")
    size = reader.count(f"the number of items of tier {name!r}")
    try:
        if kind == INTERVAL_CLASS:
            return IntervalTier(name, tuple(_intervals(reader, name, size)))
        if kind == POINT_CLASS:
            return PointTier(name, tuple(_points(reader, name, size)))
    except TierError as exc:
        if isinstance(exc, TierFormatError):
            raise
        raise TierFormatError(reader.source, str(exc), line) from exc
    raise TierFormatError(reader.source, f'tier {n} has class {kind!r}; expected "IntervalTier" '
                          'or "TextTier"', line)


def _intervals(reader: _Reader, name: str, size: int) -> Iterator[Interval]:
    for i in range(1, size + 1):
        start = reader.number(f"the xmin of interval {i} of tier {name!r}")
        end = reader.number(f"the xmax of interval {i} of tier {name!r}")
        label = reader.string(f"the text of interval {i} of tier {name!r}")
        if label.strip():
            yield Interval(start, end, label)


def _points(reader: _Reader, name: str, size: int) -> Iterator[Point]:
    for i in range(1, size + 1):
        time = reader.number(f"the time of point {i} of tier {name!r}")
        yield Point(time, reader.string(f"the mark of point {i} of tier {name!r}"))


def decode_textgrid(data: bytes, source: str) -> str:
    """TextGrid bytes as text: UTF-16 with or without a byte-order mark, else UTF-8."""
    try:
        if data.startswith((b"\xff\xfe", b"\xfe\xff")):
            return data.decode("utf-16")
        if len(data) > 1 and data[0] == 0:
            return data.decode("utf-16-be")
        if len(data) > 1 and data[1] == 0:
            return data.decode("utf-16-le")
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise TierFormatError(source, f"not UTF-8 or UTF-16 text ({exc.reason}); expected a "
                              "TextGrid saved as text", line) from exc


def load_textgrid(path: str | Path) -> TierSet:
    source = str(path)
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise TierFormatError(source, f"cannot read the TextGrid ({exc.strerror or exc})") \
            from exc
    return parse_textgrid(decode_textgrid(data, source), source)
