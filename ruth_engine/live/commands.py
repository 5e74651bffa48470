"""The command language of a live RUTH (the paper's command thread), one command a line:
frozen values, and the parser that makes them from a line or says, by column, what is
wrong with it.

Words from the paper: ``synthesize MARKUP``, ``say TEXT [--accents none|final|all]``,
``canned DIR``, ``play AUDIO SCHEDULE``, ``save DIR``, ``interrupt``, ``wait``,
``status``, ``quit``; ``bml`` is reserved (the exports' BML realizer).
"""

from __future__ import annotations

import re
import shlex
from dataclasses import dataclass
from pathlib import Path

from ruth_engine.annotate import ACCENT_STRATEGIES, annotate
from ruth_engine.errors import MarkupError, Problem, RuthError
from ruth_engine.markup.model import Markup
from ruth_engine.markup.reader import parse_markup
from ruth_engine.markup.validate import validate

MAX_LINE_BYTES = 64 * 1024  # a longer line is refused (and skipped to its end)


@dataclass(frozen=True)
class Synthesize:
    markup: Markup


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
        raise CommandError("'bml' is reserved for BML input and not served by this RUTH yet")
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
