"""Phones to visemes, by the table in ruth_engine/data/visemes.toml."""

from __future__ import annotations

import tomllib
from collections.abc import Sequence
from functools import lru_cache
from importlib import resources

from ruth_engine.errors import ScheduleError
from ruth_engine.schedule.model import Phone, Viseme

NEXT_VOWEL = "next_vowel"
VOWEL_CLASSES = frozenset({"aa", "E", "ih", "oh", "ou", "RR"})


@lru_cache(maxsize=1)
def viseme_table() -> tuple[dict[str, str], dict[str, tuple[str, ...]]]:
    """(classes with descriptions, phone -> its viseme classes)."""
    text = (resources.files("ruth_engine") / "data" / "visemes.toml").read_text("utf-8")
    table = tomllib.loads(text)
    phones = {name: tuple(classes) for name, classes in table["phones"].items()}
    return dict(table["classes"]), phones


def viseme_classes() -> tuple[str, ...]:
    return tuple(viseme_table()[0])


def visemes_for(phones: Sequence[Phone]) -> tuple[Viseme, ...]:
    """One viseme per phone (two for a diphthong, each over half its time)."""
    _, table = viseme_table()
    out: list[Viseme] = []
    for index, phone in enumerate(phones):
        classes = table.get(phone.phone)
        if classes is None:
            raise ScheduleError(f"phone {phone.phone!r} at {phone.start:.3f} s has no viseme; "
                                f"expected one of {', '.join(sorted(table))}")
        if classes == (NEXT_VOWEL,):
            classes = (_next_vowel(phones, index, table),)
        step = (phone.end - phone.start) / len(classes)
        for k, viseme in enumerate(classes):
            out.append(Viseme(viseme, phone.phone, phone.start + k * step,
                              phone.start + (k + 1) * step))
    return tuple(out)


def _next_vowel(phones: Sequence[Phone], index: int, table: dict[str, tuple[str, ...]]) -> str:
    for phone in phones[index + 1:]:
        first = table.get(phone.phone, ("sil",))[0]
        if first in VOWEL_CLASSES:
            return first
        if first == "sil":
            break
    return "ih"  # an "h" before no vowel: an open, neutral mouth
