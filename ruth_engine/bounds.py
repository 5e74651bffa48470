"""Explicit bounds on the numbers and sizes read from files, each refused with a message.

Python reads ``int("9" * 5000)`` with a ValueError (its int-string limit), ``"³".isdigit()``
as true and ``float("1e999")`` as infinity; the readers use these checks instead, so a
hostile number is a clear error naming what it is, never a traceback or an infinite time.
"""

from __future__ import annotations

import math
import re

MAX_TIME_S = 1e7  # a time or duration in any file: about 116 days
MAX_COUNT = 10_000_000  # a count of tiers, items or entries in a file
MAX_WHOLE_DIGITS = 15  # a whole number written in a file (ms, counts, versions)
_ASCII_WHOLE = re.compile(r"[0-9]+")


class OutOfBounds(ValueError):
    """A number that is not one, or lies outside its bounds; the message says which."""


def whole_number(text: str, what: str, maximum: int, unit: str = "") -> int:
    """``text`` as a whole number 0..maximum: ASCII digits only (not "³" or "١").
    ``unit``: words after "number" in the message ("of milliseconds")."""
    digits = text.strip()
    unit = f" {unit}" if unit else ""
    if not _ASCII_WHOLE.fullmatch(digits):
        raise OutOfBounds(f"{what} {_short(text)} is not a whole number{unit} (digits 0-9)")
    if len(digits.lstrip("0")) > MAX_WHOLE_DIGITS or int(digits) > maximum:
        raise OutOfBounds(f"{what} {_short(text)} is too large (at most {maximum}{unit})")
    return int(digits)


def seconds(value: float, what: str, minimum: float = -MAX_TIME_S,
            maximum: float = MAX_TIME_S) -> float:
    """``value`` as a finite time in seconds within ``minimum..maximum``."""
    if not math.isfinite(value):
        raise OutOfBounds(f"{what} {value!r} is not a finite number of seconds")
    if not minimum <= value <= maximum:
        raise OutOfBounds(f"{what} {value!r} lies outside {minimum:g}..{maximum:g} s")
    return float(value)


def _short(text: str, limit: int = 24) -> str:
    return repr(text) if len(text) <= limit else repr(text[:limit]) + f"... ({len(text)} characters)"
