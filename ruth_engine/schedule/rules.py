"""Timing rules for actions, read from TOML (defaults: ruth_engine/data/rules.toml)."""

from __future__ import annotations

import functools

import tomllib
from dataclasses import dataclass, fields
from importlib import resources
from pathlib import Path
from typing import Any

from ruth_engine.errors import RulesError

SHAPES = ("smooth", "linear")
BATON_PEAKS = ("vowel", "vowel_mid")


@dataclass(frozen=True)
class UnderlinerRule:
    intensity: float
    lead: float
    lag: float
    min_attack: float
    min_decay: float
    shape: str


@dataclass(frozen=True)
class BatonRule:
    intensity: float
    peak: str
    attack: float
    decay: float
    shape: str


@dataclass(frozen=True)
class BlinkRule:
    intensity: float
    close: float
    closed: float
    open: float
    shape: str


@dataclass(frozen=True)
class Rules:
    underliners: dict[str, UnderlinerRule]  # by channel: brow, smile, jog
    batons: dict[str, BatonRule]
    blink: BlinkRule


DEFAULT_RULES_TEXT = (resources.files("ruth_engine") / "data" / "rules.toml").read_text("utf-8")


@functools.cache
def default_rules() -> Rules:
    """The shipped rules, parsed once per process (about 6 ms of TOML each time otherwise,
    on every utterance ``ruth live`` derives); shared, so never to be changed in place."""
    return rules_from_table(_parse(DEFAULT_RULES_TEXT, "<default rules>"))


def load_rules(path: str | Path | None = None) -> Rules:
    """The default rules, with the values of the file at ``path`` (if any) laid over them."""
    table = _parse(DEFAULT_RULES_TEXT, "<default rules>")
    if path is not None:
        try:
            text = Path(path).read_text("utf-8")
        except (OSError, UnicodeDecodeError) as exc:
            raise RulesError(f"{path}: cannot read the rules file ({exc})") from exc
        _merge(table, _parse(text, str(path)), str(path))
    return rules_from_table(table, str(path or "<default rules>"))


def _parse(text: str, source: str) -> dict[str, Any]:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise RulesError(f"{source}: not valid TOML: {exc}") from exc


def _merge(base: dict[str, Any], over: dict[str, Any], source: str, where: str = "") -> None:
    for key, value in over.items():
        name = f"{where}.{key}" if where else key
        if key not in base:
            raise RulesError(f"{source}: unknown rule {name!r}; expected one of {', '.join(base)}")
        if isinstance(base[key], dict):
            if not isinstance(value, dict):
                raise RulesError(f"{source}: {name!r} must be a table")
            _merge(base[key], value, source, name)
        else:
            base[key] = value


def rules_from_table(table: dict[str, Any], source: str = "<rules>") -> Rules:
    underliners = {c: _rule(UnderlinerRule, table[c]["underliner"], f"{c}.underliner", source)
                   for c in ("brow", "smile", "jog")}
    batons = {c: _rule(BatonRule, table[c]["baton"], f"{c}.baton", source)
              for c in ("brow", "smile", "jog")}
    return Rules(underliners, batons, _rule(BlinkRule, table["blink"], "blink", source))


def _rule(cls: type[Any], values: dict[str, Any], name: str, source: str) -> Any:
    kwargs = {}
    for f in fields(cls):
        value = values.get(f.name)
        if f.name == "shape":
            _check_choice(value, SHAPES, f"{name}.shape", source)
        elif f.name == "peak":
            _check_choice(value, BATON_PEAKS, f"{name}.peak", source)
        else:
            value = _check_number(value, f.name == "intensity", f"{name}.{f.name}", source)
        kwargs[f.name] = value
    return cls(**kwargs)


def _check_choice(value: object, choices: tuple[str, ...], name: str, source: str) -> None:
    if value not in choices:
        raise RulesError(f"{source}: {name} = {value!r}; expected one of {', '.join(choices)}")


def _check_number(value: object, unit: bool, name: str, source: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise RulesError(f"{source}: {name} = {value!r}; expected a number")
    number = float(value)
    high = 1.0 if unit else 5.0
    if not 0.0 <= number <= high:
        raise RulesError(f"{source}: {name} = {number}; expected a number from 0 to {high:g}")
    return number
