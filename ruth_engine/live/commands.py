"""The command language of a live RUTH (the paper's command thread), one command a line:
frozen values, and the parser that makes them from a line or says, by column, what is
wrong with it.

Words from the paper: ``synthesize MARKUP``, ``say TEXT [--accents none|final|all]``,
``canned DIR``, ``play AUDIO SCHEDULE``, ``save DIR``, ``interrupt``, ``wait``,
``status``, ``quit``; and ``bml XML``: a BML 1.0 block on one line, read by
``ruth_engine.importers.bml`` into RUTH markup and then spoken as ``synthesize`` speaks it.
"""

from __future__ import annotations

import re
import shlex
from dataclasses import dataclass
from pathlib import Path

from ruth_engine.annotate import ACCENT_STRATEGIES, annotate
from ruth_engine.errors import MarkupError, Problem, RuthError
from ruth_engine.export.errors import ImportRefused
from ruth_engine.importers.bml import import_bml
from ruth_engine.markup.model import Markup, Word
from ruth_engine.markup.reader import parse_markup
from ruth_engine.markup.validate import validate

MAX_LINE_BYTES = 64 * 1024  # a longer line is refused (and skipped to its end)


@dataclass(frozen=True)
class Synthesize:
    markup: Markup
    warnings: tuple[str, ...] = ()  # what reading it changed (a BML baton given an accent)


@dataclass(frozen=True)
class Canned:
    folder: Path  # schedule.json and the audio it names


@dataclass(frozen=True)
class Play:
    audio: Path
    schedule: Path


@dataclass(frozen=True)
class Save:
    folder: Path


@dataclass(frozen=True)
class Interrupt:
    pass


@dataclass(frozen=True)
class Wait:
    pass


@dataclass(frozen=True)
class Status:
    pass


@dataclass(frozen=True)
class Quit:
    pass


Utterance = Synthesize | Canned | Play  # what the loader prepares and the display plays
Command = Synthesize | Canned | Play | Save | Interrupt | Wait | Status | Quit
IMMEDIATE = (Interrupt, Status)  # answered at once, never queued behind an utterance
NAMES = ("synthesize", "say", "canned", "play", "save", "interrupt", "wait", "status", "quit",
         "bml")


class CommandError(RuthError):
    """A line that is not a command: the message, and where (1-based line and column of the
    command line; for markup, the line and column within the markup)."""

    def __init__(self, message: str, line: int = 1, column: int = 1,
                 problems: tuple[Problem, ...] = ()) -> None:
        super().__init__(message)
        self.message, self.line, self.column, self.problems = message, line, column, problems


_SOURCE = "<command>"
_ACCENTS = re.compile(r"\s--accents(?:=|\s+)(?P<value>\S*)\s*$")


def command_name(line: str) -> str:
    """The command word of a line (what a reply names, even for a bad line)."""
    parts = line.strip().split(None, 1)
    return parts[0].lower() if parts else ""


def parse_command(line: str) -> Command:
    """One command from one line (without its newline); CommandError says what is wrong."""
    stripped = line.strip()
    if not stripped:
        raise CommandError("empty line: expected a command (" + ", ".join(NAMES) + ")")
    name = command_name(stripped)
    rest_at = len(line) - len(line.lstrip()) + len(name)
    rest = line[rest_at:].strip()
    rest_column = rest_at + 1 + (len(line[rest_at:]) - len(line[rest_at:].lstrip()))
    if name == "synthesize":
        return Synthesize(_markup(rest))
    if name == "say":
        return Synthesize(_say(rest, rest_column))
    if name == "canned":
        return Canned(Path(_paths(rest, 1, "canned DIR", rest_column)[0]))
    if name == "play":
        audio, schedule = _paths(rest, 2, "play AUDIO SCHEDULE", rest_column)
        return Play(Path(audio), Path(schedule))
    if name == "save":
        return Save(Path(_paths(rest, 1, "save DIR", rest_column)[0]))
    simple: dict[str, Command] = {"interrupt": Interrupt(), "wait": Wait(), "status": Status(), "quit": Quit()}
    if name in simple:
        if rest:
            raise CommandError(f"'{name}' takes no arguments", column=rest_column)
        return simple[name]
    if name == "bml":
        return _bml(rest)
    raise CommandError(f"unknown command {name!r}; expected one of " + ", ".join(NAMES),
                       column=rest_at - len(name) + 1)


def _markup(text: str) -> Markup:
    if not text:
        raise CommandError("'synthesize' needs RUTH markup on the same line")
    try:
        markup = parse_markup(text, _SOURCE)
        validate(markup)
    except MarkupError as exc:
        first = exc.problems[0]
        raise CommandError(f"bad markup: {exc}", first.line, first.column,
                           exc.problems) from exc
    return markup


def _bml(text: str) -> Synthesize:
    """A BML block; a refusal is located (line, column) within the BML, as markup's are."""
    if not text:
        raise CommandError("'bml' needs a BML 1.0 <bml> block on the same line")
    try:
        markup, warnings = import_bml(text.encode("utf-8"), _SOURCE)
        markup, warnings = _with_prosody(markup, warnings)
        validate(markup)
    except ImportRefused as exc:
        line, col = exc.places[0] if exc.places else (1, 1)
        raise CommandError(f"bad BML: {exc}", line, col) from exc
    except MarkupError as exc:  # the markup made has no positions: the BML's start
        raise CommandError(f"BML that makes bad markup: {exc}", 1, 1, exc.problems) from exc
    return Synthesize(markup, tuple(warnings))


def _with_prosody(markup: Markup, warnings: list[str]) -> tuple[Markup, list[str]]:
    """BML from another tool usually has no ToBI: where no word carries a phrase tone, the
    accents and tones come from the rule of thumb (as ``say``); BML batons keep theirs."""
    if any(w.get("tone") is not None for w in markup.words):
        return markup, warnings
    try:
        ruled = annotate(" ".join(w.text for w in markup.words)).words
    except MarkupError:
        return markup, warnings
    if [_bare(w.text) for w in ruled] != [_bare(w.text) for w in markup.words]:
        return markup, warnings  # a number spelled out, a lone dash: left to validation
    words = []
    for word, rule in zip(markup.words, ruled, strict=True):
        added = [a for a in rule.attributes if a.name == "tone"
                 or (a.name == "accent" and word.get("accent") is None)]
        words.append(Word(word.text, word.attributes + tuple(added)))
    return (Markup(tuple(words), markup.source),
            [*warnings, "the BML has no phrase tones: accents and tones added by the rule "
                        "of thumb (as 'say' does)"])


def _bare(word: str) -> str:
    """A word without the punctuation at its edges, lower case (as ``annotate`` splits)."""
    return re.sub(r"^\W+|\W+$", "", word).lower()


def _say(rest: str, column: int) -> Markup:
    accents = "new"
    match = _ACCENTS.search(" " + rest)
    if match is not None:
        accents = match.group("value")
        if accents not in ACCENT_STRATEGIES:
            raise CommandError(f"--accents takes one of {', '.join(ACCENT_STRATEGIES)}, "
                               f"not {accents!r}", column=column + match.start("value") - 1)
        rest = (" " + rest)[:match.start()].strip()
    if not rest:
        raise CommandError("'say' needs the text to say on the same line", column=column)
    try:
        return annotate(rest, accents)
    except MarkupError as exc:
        raise CommandError(f"cannot say that: {exc}", column=column) from exc


def _paths(rest: str, count: int, usage: str, column: int) -> list[str]:
    try:
        parts = shlex.split(rest)
    except ValueError as exc:
        raise CommandError(f"{usage}: {exc}", column=column) from exc
    if len(parts) != count:
        raise CommandError(f"expected {usage} ({count} path{'s' if count > 1 else ''}, "
                           f"quoted if they hold spaces), found {len(parts)}", column=column)
    return parts
