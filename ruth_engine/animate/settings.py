"""The coarticulation and jog settings (ruth_engine/data/coarticulation.toml, jogs.toml) as
frozen data, with user files laid over the defaults (docs/animation.md)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from types import MappingProxyType
from typing import Any

from ruth_engine.animate.config import Table, known, load_layered, number, table
from ruth_engine.animate.errors import AnimationConfigError
from ruth_engine.face.params import SPEECH_DEFORMATIONS
from ruth_engine.schedule.visemes import viseme_classes
from ruth_engine.vocab import JOG_CODES

HEAD_POSE: tuple[str, ...] = ("head_pitch", "head_yaw", "head_roll", "head_forward", "head_side")

_VISEME_KEYS = ("alpha", "alpha_by", "theta_anticipatory", "theta_carryover", "c", "goals", "lead")
_CONSTRAINT_KEYS = ("hold", "span", "ramp", "max", "min")


@dataclass(frozen=True)
class VisemeModel:
    """One viseme class: goals and dominance per speech deformation (SPEECH_DEFORMATIONS order)."""

    goals: tuple[float, ...]  # (10,) 0..1
    alpha: tuple[float, ...]  # (10,) dominance strength, (0, 1]
    theta_anticipatory: float  # 1/s, before the segment
    theta_carryover: float  # 1/s, after it
    c: float  # exponent on the time distance
    lead: float  # seconds the mouth leads the audio for this class


@dataclass(frozen=True)
class SmileBlend:
    """The smile's part in the lip blend: dominance alpha * smile(t) for the named goals."""

    alpha: float
    goals: tuple[tuple[str, float], ...]


@dataclass(frozen=True)
class Constraint:
    """A floor (``floors``) or ceiling (``ceilings``) held around the centre of each segment of
    ``viseme``: in full for max(hold, span * duration) seconds, fading over ``ramp``."""

    viseme: str
    hold: float
    span: float
    ramp: float
    ceilings: tuple[tuple[str, float], ...]
    floors: tuple[tuple[str, float], ...]


@dataclass(frozen=True)
class Coarticulation:
    plateau: float  # the central fraction of a segment at full dominance
    visemes: Mapping[str, VisemeModel]
    smile: SmileBlend
    constraints: tuple[Constraint, ...]  # applied in this order
    source: str  # the file it came from, or "<default coarticulation>"


@dataclass(frozen=True)
class JogMove:
    """A Figure 8 code: pose offset = direction * (baton or underliner) * template(t)."""

    direction: tuple[tuple[str, float], ...]  # (HEAD_POSE name, weight) pairs
    baton: float  # degrees (cm for translations) at full intensity
    underliner: float


@dataclass(frozen=True)
class Jogs:
    codes: Mapping[str, JogMove]
    source: str


# -- coarticulation ---------------------------------------------------------------------

@lru_cache(maxsize=1)
def default_coarticulation() -> Coarticulation:
    return load_coarticulation()


def load_coarticulation(path: str | Path | None = None) -> Coarticulation:
    """The default coarticulation settings, with the file at ``path`` (if any) laid over them.

    Raises AnimationConfigError (with ``source`` and ``key``) for unreadable files, unknown
    keys, and values of the wrong type or out of range."""
    data, source = load_layered("coarticulation.toml", path, "coarticulation")
    known(data, ("timing", "visemes", "smile", "constraints"), "", source)
    timing = table(data["timing"], "timing", source)
    known(timing, ("lead", "plateau"), "timing", source)
    lead = number(timing["lead"], "timing.lead", source, 0.0, 0.2)
    plateau = number(timing["plateau"], "timing.plateau", source, 0.0, 1.0)
    visemes = table(data["visemes"], "visemes", source)
    classes = viseme_classes()
    known(visemes, classes, "visemes", source, "viseme class")
    missing = [c for c in classes if c not in visemes]
    if missing:
        raise AnimationConfigError(source, "visemes", f"no settings for {', '.join(missing)}")
    models = {c: _viseme(table(visemes[c], f"visemes.{c}", source), f"visemes.{c}", lead, source)
              for c in classes}
    constraints = table(data["constraints"], "constraints", source)
    known(constraints, classes, "constraints", source, "viseme class")
    return Coarticulation(
        plateau=plateau, visemes=MappingProxyType(models),
        smile=_smile(table(data["smile"], "smile", source), source),
        constraints=tuple(_constraint(table(v, f"constraints.{c}", source), c, source)
                          for c, v in constraints.items()),
        source=source)


def _viseme(raw: Table, key: str, lead: float, source: str) -> VisemeModel:
    known(raw, _VISEME_KEYS, key, source)
    for name in ("alpha", "theta_anticipatory", "theta_carryover", "c", "goals"):
        if name not in raw:
            raise AnimationConfigError(source, f"{key}.{name}", "missing")
    alpha = number(raw["alpha"], f"{key}.alpha", source, 0.0, 1.0, low_open=True)
    alpha_by = _values(raw.get("alpha_by", {}), f"{key}.alpha_by", source, SPEECH_DEFORMATIONS,
                       low_open=True)
    goals = _values(raw["goals"], f"{key}.goals", source, SPEECH_DEFORMATIONS)
    return VisemeModel(
        goals=tuple(goals.get(p, 0.0) for p in SPEECH_DEFORMATIONS),
        alpha=tuple(alpha_by.get(p, alpha) for p in SPEECH_DEFORMATIONS),
        theta_anticipatory=number(raw["theta_anticipatory"], f"{key}.theta_anticipatory", source,
                                  0.0, 1000.0, low_open=True),
        theta_carryover=number(raw["theta_carryover"], f"{key}.theta_carryover", source,
                               0.0, 1000.0, low_open=True),
        c=number(raw["c"], f"{key}.c", source, 0.0, 4.0, low_open=True),
        lead=number(raw.get("lead", lead), f"{key}.lead", source, 0.0, 0.2))


def _values(raw: Any, key: str, source: str, allowed: tuple[str, ...], low: float = 0.0,
            high: float = 1.0, low_open: bool = False) -> dict[str, float]:
    """A table of parameter name -> number, every name in ``allowed``."""
    values = table(raw, key, source)
    known(values, allowed, key, source, "parameter")
    return {name: number(v, f"{key}.{name}", source, low, high, low_open)
            for name, v in values.items()}


def _smile(raw: Table, source: str) -> SmileBlend:
    known(raw, ("alpha", "goals"), "smile", source)
    goals = _values(raw.get("goals", {}), "smile.goals", source, SPEECH_DEFORMATIONS)
    return SmileBlend(alpha=number(raw.get("alpha"), "smile.alpha", source, 0.0, 1.0),
                      goals=tuple(goals.items()))


def _constraint(raw: Table, viseme: str, source: str) -> Constraint:
    key = f"constraints.{viseme}"
    known(raw, _CONSTRAINT_KEYS, key, source)
    return Constraint(
        viseme=viseme,
        hold=number(raw.get("hold", 0.0), f"{key}.hold", source, 0.0, 1.0),
        span=number(raw.get("span", 0.0), f"{key}.span", source, 0.0, 1.0),
        ramp=number(raw.get("ramp", 0.0), f"{key}.ramp", source, 0.0, 1.0),
        ceilings=tuple(_values(raw.get("max", {}), f"{key}.max", source,
                               SPEECH_DEFORMATIONS).items()),
        floors=tuple(_values(raw.get("min", {}), f"{key}.min", source,
                             SPEECH_DEFORMATIONS).items()))


# -- jogs -------------------------------------------------------------------------------

@lru_cache(maxsize=1)
def default_jogs() -> Jogs:
    return load_jogs()


def load_jogs(path: str | Path | None = None) -> Jogs:
    """The default jog movements, with the file at ``path`` (if any) laid over them."""
    data, source = load_layered("jogs.toml", path, "jogs")
    known(data, ("codes",), "", source)
    codes = table(data["codes"], "codes", source)
    known(codes, JOG_CODES, "codes", source, "jog code")
    missing = [c for c in JOG_CODES if c not in codes]
    if missing:
        raise AnimationConfigError(source, "codes", f"no movement for {', '.join(missing)}")
    return Jogs(codes=MappingProxyType({c: _jog(table(codes[c], f"codes.{c}", source),
                                                f"codes.{c}", source) for c in JOG_CODES}),
                source=source)


def _jog(raw: Table, key: str, source: str) -> JogMove:
    known(raw, ("direction", "baton", "underliner"), key, source)
    direction = _values(raw.get("direction", {}), f"{key}.direction", source, HEAD_POSE,
                        -5.0, 5.0)
    return JogMove(direction=tuple(direction.items()),
                   baton=number(raw.get("baton"), f"{key}.baton", source, 0.0, 45.0),
                   underliner=number(raw.get("underliner"), f"{key}.underliner", source,
                                     0.0, 45.0))
