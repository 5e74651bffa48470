"""A design file (TOML) -> :class:`Design`, or every problem in it, each with its line.

``tomllib`` reads the file but keeps no positions, so :class:`_Lines` finds the line of a
key, or of a value under a key, in the text itself. Every item is checked here (its files
exist; markup passes ``ruth check``; a coding reads) so that a bad design is refused
before anything renders.
"""

from __future__ import annotations

import re
import tomllib
from collections import Counter
from pathlib import Path
from typing import Any

from ruth_engine.batch import AUDIO_SUFFIXES
from ruth_engine.errors import MarkupError, Problem, RuthError
from ruth_engine.stimuli.design import (
    DEFAULTS, FACTOR_LEVELS, SCHEMES, Design, DesignError, Factor, Item, Lists, design_problem)

TOP_KEYS = ("items", "factors", "lists", "render")
ITEM_KEYS = ("markup", "audio", "coding", "name")
LIST_KEYS = ("scheme", "seed")
RENDER_KEYS = ("size", "fps")
_HEADER = re.compile(r"^\s*\[\s*([A-Za-z0-9_.\-]+)\s*\]")
_TOML_AT = re.compile(r"\(at line (\d+), column (\d+)\)")
_TOML_END = re.compile(r"\(at end of document\)")


def load_design(path: str | Path) -> Design:
    """Read and check a design; raise :class:`DesignError` with every problem."""
    source = Path(path)
    try:
        text = source.read_text("utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise DesignError([design_problem(source, 1, f"cannot read the design ({exc})")]) from exc
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        at = _TOML_AT.search(str(exc))
        end = (max(len(text.splitlines()), 1), 1)  # "at end of document"
        line, column = (int(at.group(1)), int(at.group(2))) if at else end
        what = _TOML_END.sub("", _TOML_AT.sub("", str(exc))).strip()
        raise DesignError([Problem(str(source), line, column, "",
                                   f"not valid TOML: {what}")]) from exc
    return _Reader(source, text, data).design()


class _Lines:
    """Where a key or a value stands in the TOML text (1-based lines; 1 if not found)."""

    def __init__(self, text: str) -> None:
        self.lines = text.splitlines()

    def key(self, table: str, key: str) -> int:
        current = ""
        own = re.compile(rf"^\s*[\"']?{re.escape(key)}[\"']?\s*=")
        dotted = re.compile(rf"^\s*{re.escape(table)}\.{re.escape(key)}\s*=") if table else None
        inline = re.compile(rf"^\s*{re.escape(table)}\s*=\s*\{{(.*,)?\s*[\"']?"
                            rf"{re.escape(key)}[\"']?\s*=") if table else None
        for number, line in enumerate(self.lines, start=1):
            header = _HEADER.match(line)
            if header:
                current = header.group(1)
            elif current == table and own.match(line):
                return number
            elif current == "" and table and any(
                    p is not None and p.match(line) for p in (dotted, inline)):
                return number
        return 1

    def column(self, line: int, token: str) -> int:
        """Where ``token`` (quoted, else bare) starts on the line; 1 if it is not there."""
        if not token or not 1 <= line <= len(self.lines):
            return 1
        text = self.lines[line - 1]
        for written in (f'"{token}"', f"'{token}'", token):
            if written in text:
                return text.index(written) + 1
        return 1

    def entry(self, start: int, strings: tuple[str, ...],
              used: Counter[tuple[int, tuple[str, ...]]]) -> int:
        """The line at or after ``start`` of the next array entry written with all of
        ``strings`` (``used`` counts the entries already found on each line)."""
        if not strings:
            return start
        for number in range(max(start, 1), len(self.lines) + 1):
            text = self.lines[number - 1]
            if all(_quoted_in(s, text) for s in strings):
                written = max(text.count(f'"{strings[0]}"'), text.count(f"'{strings[0]}'"))
                if used[(number, strings)] < written:
                    used[(number, strings)] += 1
                    return number
        return start

    def value(self, start: int, value: str) -> int:
        """The first line at or after ``start`` that holds ``value`` as a TOML string."""
        for number in range(max(start, 1), len(self.lines) + 1):
            if _quoted_in(value, self.lines[number - 1]):
                return number
        return start


def _quoted_in(value: str, text: str) -> bool:
    return f'"{value}"' in text or f"'{value}'" in text


class _Reader:
    def __init__(self, source: Path, text: str, data: dict[str, Any]) -> None:
        self.source, self.data, self.at = source, data, _Lines(text)
        self.base = source.resolve().parent
        self.problems: list[Problem] = []

    def problem(self, line: int, message: str, token: str = "",
                expected: tuple[str, ...] = ()) -> None:
        self.problems.append(design_problem(self.source, line, message, token, expected,
                                            self.at.column(line, token)))

    def design(self) -> Design:
        for key in self.data:
            if key not in TOP_KEYS:
                self.problem(self.at.key("", key), f"unknown key {key!r}", key, TOP_KEYS)
        factors = self.factors()
        items = self.items()
        lists = self.lists()
        size, fps = self.render()
        if not self.problems:
            self.fit(items, factors, lists)
        if self.problems:
            raise DesignError(sorted(self.problems, key=lambda p: (p.line, p.column)))
        return Design(self.source, tuple(items), tuple(factors), lists, size, fps)

    # -- items ---------------------------------------------------------------------------

    def items(self) -> list[Item]:
        line = self.at.key("", "items")
        entries = self.data.get("items")
        if not isinstance(entries, list) or not entries:
            self.problem(line, "the design needs `items = [...]`: markup files, or tables "
                         "{ audio = \"x.wav\", coding = \"x.eaf\" }")
            return []
        items: list[Item] = []
        cursor, used = line, Counter[tuple[int, tuple[str, ...]]]()
        for entry in entries:
            cursor = self.at.entry(cursor, _strings(entry), used)
            item = self.item(entry, cursor)
            if item is not None:
                items.append(item)
        seen: dict[str, int] = {}
        for item in items:
            if item.name in seen:
                self.problem(item.line, f"two items are called {item.name!r} (the other on "
                             f"line {seen[item.name]}); give one a `name`", item.name)
            seen.setdefault(item.name, item.line)
        return items

    def item(self, entry: Any, line: int) -> Item | None:
        if isinstance(entry, str):
            entry = {"markup": entry}
        if not isinstance(entry, dict):
            self.problem(line, "an item is a markup file name or a table with `markup` or "
                         "`audio` and `coding`", str(entry))
            return None
        for key in entry:
            if key not in ITEM_KEYS:
                self.problem(line, f"unknown item key {key!r}", key, ITEM_KEYS)
        if not all(isinstance(v, str) and v for v in entry.values()):
            self.problem(line, "item keys take non-empty strings")
            return None
        paths = {k: self.base / v for k, v in entry.items() if k != "name"}
        if ("markup" in paths) == ("audio" in paths) or ("audio" in paths) != ("coding" in paths):
            self.problem(line, "an item is either `markup` (synthesised) or `audio` with its "
                         "`coding` (a recording)")
            return None
        missing = [str(p) for p in paths.values() if not p.is_file()]
        if missing:
            self.problem(line, f"no such file: {', '.join(missing)}")
            return None
        main = paths.get("markup") or paths["audio"]
        name = entry.get("name") or main.stem
        if not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9._\-]*", name):
            self.problem(line, f"item name {name!r} must be letters, digits, '.', '_' or '-' "
                         "(it names a folder)", name)
            return None
        item = Item(name, line, paths.get("markup"), paths.get("audio"), paths.get("coding"))
        self.check_item(item)
        return item

    def check_item(self, item: Item) -> None:
        """The item's own problems, refused here with the design's line in front."""
        try:
            if item.markup is not None:
                _check_markup(item.markup)
            else:
                assert item.audio is not None and item.coding is not None
                if item.audio.suffix.lower() not in AUDIO_SUFFIXES:
                    raise RuthError(f"{item.audio}: not a recording RUTH reads "
                                    f"(expected {', '.join(AUDIO_SUFFIXES)})")
                from ruth_engine.batch import read_annotation

                read_annotation(item.coding)
        except MarkupError as exc:
            details = "; ".join(str(p) for p in exc.problems[:5])
            more = f" (and {len(exc.problems) - 5} more)" if len(exc.problems) > 5 else ""
            self.problem(item.line, f"item {item.name!r} does not check: {details}{more}")
        except RuthError as exc:
            self.problem(item.line, f"item {item.name!r} cannot be read: {exc}")

    # -- factors, lists, render ----------------------------------------------------------

    def factors(self) -> list[Factor]:
        table = self.data.get("factors", {})
        if not isinstance(table, dict):
            self.problem(self.at.key("", "factors"), "`factors` must be a table")
            return []
        factors = []
        for name, levels in table.items():
            line = self.at.key("factors", name)
            if name not in FACTOR_LEVELS:
                self.problem(line, f"unknown factor {name!r}", name, tuple(FACTOR_LEVELS))
                continue
            if isinstance(levels, str):
                levels = [levels]
            if not isinstance(levels, list) or not levels or not all(
                    isinstance(v, str) for v in levels):
                self.problem(line, f"factor {name!r} takes a list of levels",
                             expected=FACTOR_LEVELS[name])
                continue
            good = True
            for level in levels:
                if level not in FACTOR_LEVELS[name]:
                    good = False
                    message = f"factor {name!r} has no level {level!r}"
                    self.problem(self.at.value(line, level), message, level,
                                 FACTOR_LEVELS[name])
            if len(set(levels)) != len(levels):
                good = False
                self.problem(line, f"factor {name!r} names a level twice", name)
            if good:
                factors.append(Factor(name, tuple(levels), line))
        return factors

    def lists(self) -> Lists | None:
        table = self.data.get("lists")
        if table is None:
            return None
        if not isinstance(table, dict):
            self.problem(self.at.key("", "lists"), "`lists` must be a table")
            return None
        for key in table:
            if key not in LIST_KEYS:
                self.problem(self.at.key("lists", key), f"unknown key {key!r} in [lists]", key,
                             LIST_KEYS)
        scheme, seed = table.get("scheme", SCHEMES[0]), table.get("seed", 0)
        if scheme not in SCHEMES:
            self.problem(self.at.key("lists", "scheme"), f"unknown list scheme {scheme!r}",
                         str(scheme), SCHEMES)
        if not isinstance(seed, int) or isinstance(seed, bool):
            self.problem(self.at.key("lists", "seed"), "the seed must be a whole number",
                         str(seed))
            return None
        return Lists(str(scheme), seed)

    def render(self) -> tuple[tuple[int, int], int]:
        table = self.data.get("render", {})
        if not isinstance(table, dict):
            self.problem(self.at.key("", "render"), "`render` must be a table")
            return (640, 480), 30
        for key in table:
            if key not in RENDER_KEYS:
                self.problem(self.at.key("render", key), f"unknown key {key!r} in [render]",
                             key, RENDER_KEYS)
        size_text, fps = table.get("size", "640x480"), table.get("fps", 30)
        match = re.fullmatch(r"(\d+)x(\d+)", str(size_text))
        size = (int(match.group(1)), int(match.group(2))) if match else (0, 0)
        if not (16 <= size[0] <= 4096 and 16 <= size[1] <= 4096) or size[0] % 2 or size[1] % 2:
            self.problem(self.at.key("render", "size"), "size must be \"WxH\", even, 16 to "
                         "4096 pixels each", str(size_text))
        if not isinstance(fps, int) or isinstance(fps, bool) or not 1 <= fps <= 120:
            self.problem(self.at.key("render", "fps"), "fps must be 1 to 120", str(fps))
            fps = 30
        return size, fps

    # -- the whole -----------------------------------------------------------------------

    def fit(self, items: list[Item], factors: list[Factor], lists: Lists | None) -> None:
        """Items and factors that cannot go together; a Latin square that cannot balance."""
        named = {f.name: f for f in factors}
        if "coded" in named.get("timing", Factor("timing", (DEFAULTS["timing"],), 0)).levels:
            for item in items:
                if not item.has_coding:
                    self.problem(item.line, f"item {item.name!r} has no coding with times "
                                 "(an .eaf or .TextGrid beside a recording), so it has no "
                                 f"coded timing (factor timing, line {named['timing'].line})")
                elif not _coded_actions(item):
                    self.problem(item.line, f"item {item.name!r}: its coding holds no facial "
                                 "actions (brow, smile, jog, blinks tiers), so `timing = "
                                 f"coded` would show none (factor timing, line "
                                 f"{named['timing'].line})")
        if "voice" in named:
            for item in items:
                if item.is_recording:
                    self.problem(item.line, f"item {item.name!r} is a recording: its voice "
                                 "is the speaker's, so it cannot take factor voice (line "
                                 f"{named['voice'].line})")
        if "web" in named.get("output", Factor("output", (DEFAULTS["output"],), 0)).levels:
            views = named.get("view", Factor("view", (DEFAULTS["view"],), 0))
            if any(v != "front" for v in views.levels):
                self.problem(views.line, "the web page shows RUTH's front view only, so "
                             f"`output = \"web\"` (line {named['output'].line}) cannot be "
                             "crossed with another view: drop the view factor, or render the "
                             "views as mp4 in a design of their own")
        n_conditions = 1
        for factor in factors:
            n_conditions *= len(factor.levels)
        if lists is not None and items and len(items) % n_conditions:
            self.problem(self.at.key("", "items"), f"a Latin square over {n_conditions} "
                         f"conditions needs a multiple of {n_conditions} items, and the "
                         f"design has {len(items)}: add items, or drop [lists]")


def _strings(entry: Any) -> tuple[str, ...]:
    """The strings an item's entry holds: what marks its line in the text."""
    if isinstance(entry, str):
        return (entry,)
    if isinstance(entry, dict):
        return tuple(v for v in entry.values() if isinstance(v, str))
    return ()


def _coded_actions(item: Item) -> int:
    from ruth_engine.schedule.coded import animatable, coded_actions
    from ruth_engine.tiers.eaf import load_eaf
    from ruth_engine.tiers.textgrid import load_textgrid

    assert item.coding is not None
    coding = item.coding
    tiers = load_eaf(coding) if coding.suffix.lower() == ".eaf" else load_textgrid(coding)
    return sum(animatable(a) for a in coded_actions(tiers))


def _check_markup(path: Path) -> None:
    """What ``ruth check`` finds: markup that does not read, breaks the rules, or holds
    words Festival cannot be asked to say."""
    from ruth_engine.markup.reader import read_markup
    from ruth_engine.markup.validate import check_markup
    from ruth_engine.speech.spoken import spoken_words

    markup = read_markup(path)
    problems = check_markup(markup)
    try:
        spoken_words(markup)
    except MarkupError as exc:
        problems += exc.problems
    if problems:
        raise MarkupError(problems)
