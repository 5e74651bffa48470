"""A stimulus design as frozen values: items, factors and their levels, conditions, lists.

A design crosses every item with every combination of factor levels (a condition). A
factor the design does not name keeps its default level (``DEFAULTS``) in every
condition. Read from TOML by :func:`ruth_engine.stimuli.load.load_design`
(docs/corpus-scale.md has the format).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path

from ruth_engine.errors import MarkupError, Problem
from ruth_engine.speech.voices import DEFAULT_VOICE, VOICES

ON_OFF = ("on", "off")
CHANNEL_FACTORS = ("brow", "smile", "jog", "blink")  # on: the item's actions; off: none
VIEWS = ("front", "three-quarter", "profile")  # ruth_engine.render.camera.VIEWS
OUTPUTS = ("mp4", "web")  # web: the folder `ruth export web` writes (front view)
CODED_SUFFIXES = (".eaf", ".textgrid")  # codings whose tiers carry the coder's times
FACTOR_LEVELS: dict[str, tuple[str, ...]] = {
    **{name: ON_OFF for name in CHANNEL_FACTORS},
    "timing": ("rule", "coded"),
    "voice": tuple(VOICES),
    "view": VIEWS,
    "output": OUTPUTS,
}
DEFAULTS: dict[str, str] = {**{name: "on" for name in CHANNEL_FACTORS}, "timing": "rule",
                            "voice": DEFAULT_VOICE, "view": "front", "output": "mp4"}
SCHEMES = ("latin-square",)


class DesignError(MarkupError):
    """A design that cannot be run: every problem, each with the design file and line."""


@dataclass(frozen=True)
class Item:
    """One utterance of the design: a markup file to synthesise, or a recording with
    its coding (RUTH markup, an ELAN .eaf or a Praat .TextGrid) to align."""

    name: str  # unique in the design: the folder of its files, its name in the manifest
    line: int  # where the design names it
    markup: Path | None = None
    audio: Path | None = None
    coding: Path | None = None

    @property
    def is_recording(self) -> bool:
        return self.audio is not None

    @property
    def has_coding(self) -> bool:
        """Whether the item carries a coder's timing (``timing = "coded"`` needs one)."""
        return self.coding is not None and self.coding.suffix.lower() in CODED_SUFFIXES

    @property
    def inputs(self) -> tuple[Path, ...]:
        return tuple(p for p in (self.markup, self.audio, self.coding) if p is not None)


@dataclass(frozen=True)
class Factor:
    name: str
    levels: tuple[str, ...]
    line: int


@dataclass(frozen=True)
class Condition:
    """One combination of levels, in the design's factor order."""

    levels: tuple[tuple[str, str], ...]  # (factor, level)

    @property
    def name(self) -> str:
        """``brow-on_jog-off``: factor names hold no ``-``, levels no ``_``."""
        return "_".join(f"{factor}-{level}" for factor, level in self.levels) or "all"

    def level(self, factor: str) -> str:
        return dict(self.levels).get(factor, DEFAULTS[factor])

    def file(self, item: str) -> str:
        """Where the item's stimulus in this condition goes, relative to the output folder:
        ``<item>/<condition>.mp4``, or the folder ``<item>/<condition>`` of a web page."""
        return f"{item}/{self.name}" + (".mp4" if self.level("output") == "mp4" else "")

    @property
    def channels_off(self) -> frozenset[str]:
        return frozenset(c for c in CHANNEL_FACTORS if self.level(c) == "off")


@dataclass(frozen=True)
class Lists:
    scheme: str  # "latin-square"
    seed: int


@dataclass(frozen=True)
class Design:
    path: Path
    items: tuple[Item, ...]
    factors: tuple[Factor, ...]
    lists: Lists | None
    size: tuple[int, int] = (640, 480)
    fps: int = 30

    @property
    def conditions(self) -> tuple[Condition, ...]:
        """Every combination of the factors' levels, the last factor varying fastest."""
        names = [f.name for f in self.factors]
        return tuple(Condition(tuple(zip(names, combo)))
                     for combo in itertools.product(*(f.levels for f in self.factors)))

    @property
    def voices(self) -> tuple[str, ...]:
        levels = {c.level("voice") for c in self.conditions}
        return tuple(sorted(levels))


def design_problem(path: Path, line: int, message: str, token: str = "",
                   expected: tuple[str, ...] = (), column: int = 1) -> Problem:
    return Problem(str(path), max(line, 1), column, token, message, expected)
