"""Festival started before the command line is imported: ``ruth synth`` spends most of a
second importing and building its parser, and Festival's start and voice loading (0.2-0.4
s) overlap that instead of following it. Only the standard library and the voice table are
imported here."""

from __future__ import annotations

import atexit
from collections.abc import Sequence
from pathlib import Path

from ruth_engine.errors import RuthError
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.speech.voices import DEFAULT_VOICE, VOICES

_started: dict[str, FestivalProcess] = {}  # voice -> the child started for it


def start_for_command(argv: Sequence[str]) -> None:
    """``argv`` as ``sys.argv``: when it runs ``ruth synth``, start Festival now with the
    voice it names (the default where it names none); otherwise do nothing."""
    if not argv or Path(argv[0]).name not in ("ruth", "__main__.py"):
        return
    args = list(argv[1:])
    if args[:1] != ["synth"] or "-h" in args or "--help" in args or _started:
        return
    voice = _option(args, "--voice") or DEFAULT_VOICE
    if voice not in VOICES:
        return  # the parser says so
    festival = started_festival(voice)
    if festival is not None:
        _started[voice] = festival
        atexit.register(festival.close)


def started_festival(voice: str) -> FestivalProcess | None:
    """A Festival child started now with ``voice`` selected, or None where Festival
    cannot start (not installed: the command says so when it needs Festival)."""
    festival = FestivalProcess()
    try:
        festival.start(preload=VOICES[voice].selection_call())
    except RuthError:
        return None
    return festival


def take(voice: str) -> FestivalProcess | None:
    """The child started for ``voice`` (handed over once), or None; one started for
    another voice is stopped."""
    festival = _started.pop(voice, None)
    for other in _started.values():
        other.close()
    _started.clear()
    return festival


def _option(args: list[str], name: str) -> str | None:
    for i, arg in enumerate(args):
        if arg == name and i + 1 < len(args):
            return args[i + 1]
        if arg.startswith(name + "="):
            return arg[len(name) + 1:]
    return None
