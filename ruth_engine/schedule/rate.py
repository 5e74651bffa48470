"""A schedule played at another rate: every viseme's and action's times divided by a factor
(the closure checks run the rules' lips faster than the voice speaks)."""

from __future__ import annotations

import dataclasses
from typing import TypeVar

from ruth_engine.schedule.model import Schedule

_T = TypeVar("_T")
_TIMES = ("start", "end", "peak_start", "peak_end")


def at_rate(schedule: Schedule, factor: float) -> Schedule:
    """``schedule`` at ``factor`` times its rate: its duration and every viseme's and action's
    times divided by ``factor`` (words, syllables and phones as they are)."""
    def scale(item: _T) -> _T:
        changes = {f.name: getattr(item, f.name) / factor
                   for f in dataclasses.fields(item)  # type: ignore[arg-type]
                   if f.name in _TIMES}
        return dataclasses.replace(item, **changes)  # type: ignore[type-var]
    return dataclasses.replace(schedule, duration=schedule.duration / factor,
                               visemes=tuple(scale(v) for v in schedule.visemes),
                               actions=tuple(scale(a) for a in schedule.actions))
