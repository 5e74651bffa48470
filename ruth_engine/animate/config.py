"""TOML files of the animation layer: defaults shipped in ruth_engine/data, user files laid
over them key by key, and typed reads that name the file and key of any bad value."""

from __future__ import annotations

import math
import tomllib
from collections.abc import Iterable
from importlib import resources
from pathlib import Path
from typing import Any

from ruth_engine.animate.errors import AnimationConfigError

Table = dict[str, Any]


def default_text(name: str) -> str:
    return (resources.files("ruth_engine") / "data" / name).read_text("utf-8")


def load_layered(default_name: str, path: str | Path | None, label: str) -> tuple[Table, str]:
    """(the default table with the file at ``path`` (if any) laid over it, key by key; the
    source to blame for bad values). Unknown keys are refused when the values are read."""
    table = parse(default_text(default_name), f"<default {label}>")
    if path is None:
        return table, f"<default {label}>"
    source = str(path)
    try:
        text = Path(path).read_text("utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise AnimationConfigError(source, "", f"cannot read the {label} file ({exc})") from exc
    merge(table, parse(text, source), source)
    return table, source


def parse(text: str, source: str) -> Table:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise AnimationConfigError(source, "", f"not valid TOML: {exc}") from exc


def merge(base: Table, over: Table, source: str, where: str = "") -> None:
    for key, value in over.items():
        name = f"{where}.{key}" if where else key
        if isinstance(base.get(key), dict):
            merge(base[key], table(value, name, source), source, name)
        else:
            base[key] = value


def table(value: Any, key: str, source: str) -> Table:
    if not isinstance(value, dict):
        raise AnimationConfigError(source, key, f"must be a table, not {value!r}")
    return value


def number(value: Any, key: str, source: str, low: float = -math.inf, high: float = math.inf,
           low_open: bool = False) -> float:
    """A number in [low, high] (or (low, high] with ``low_open``)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise AnimationConfigError(source, key, f"= {value!r}; expected a number")
    x = float(value)
    below = x <= low if low_open else x < low
    if not math.isfinite(x) or below or x > high:
        bracket = "(" if low_open else "["
        raise AnimationConfigError(source, key,
                                   f"= {x:g}; expected a number in {bracket}{low:g}, {high:g}]")
    return x


def known(values: Table, allowed: Iterable[str], key: str, source: str,
          what: str = "key") -> None:
    """Refuse any key of ``values`` not in ``allowed``, naming its full path."""
    accepted = tuple(allowed)
    for name in values:
        if name not in accepted:
            raise AnimationConfigError(source, f"{key}.{name}" if key else name,
                                       f"unknown {what}; expected one of {', '.join(accepted)}")
