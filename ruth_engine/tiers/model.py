"""The timeline object model: frozen intervals, points, tiers and tier sets.

Times are float seconds. Every invariant is checked in one place, :func:`check_items` for
a tier and :func:`check_tierset` for a set, run when the value is made; so a tier or tier
set that exists is valid. Edits return new values and say what happens on overlap.

- An interval has ``start < end``, both finite, and a label with visible text: an
  interval tier holds only labelled stretches; unlabelled time is a gap (Praat's empty
  intervals, which the formats write and skip on reading).
- A tier's items are sorted; intervals do not overlap (they may touch); points have
  strictly increasing times.
- A tier set has ``xmin < xmax``, every item inside ``[xmin, xmax]``, and tier names
  that are non-empty and unique.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Literal

from ruth_engine.tiers.elan import ElanInfo
from ruth_engine.tiers.errors import TierError

OnOverlap = Literal["error", "replace"]


@dataclass(frozen=True)
class Interval:
    start: float
    end: float
    label: str


@dataclass(frozen=True)
class Point:
    time: float
    label: str


@dataclass(frozen=True)
class IntervalTier:
    name: str
    items: tuple[Interval, ...] = ()

    def __post_init__(self) -> None:
        check_items(self)

    def with_interval(self, interval: Interval, on_overlap: OnOverlap = "error") -> IntervalTier:
        """A tier with ``interval`` added; on overlap raise, or drop the overlapped ones."""
        clashes = [i for i in self.items if i.start < interval.end and interval.start < i.end]
        if clashes and on_overlap == "error":
            raise TierError(f"tier {self.name!r}: {_show(interval)} overlaps {_show(clashes[0])}")
        kept = [i for i in self.items if i not in clashes] + [interval]
        return replace(self, items=tuple(sorted(kept, key=lambda i: i.start)))

    def without(self, index: int) -> IntervalTier:
        return replace(self, items=self.items[:index] + self.items[index + 1:])

    def at(self, time: float) -> Interval | None:
        """The interval holding ``time`` (start inclusive, end exclusive), or None."""
        for item in self.items:
            if item.start <= time < item.end:
                return item
        return None


@dataclass(frozen=True)
class PointTier:
    name: str
    items: tuple[Point, ...] = ()

    def __post_init__(self) -> None:
        check_items(self)

    def with_point(self, point: Point, on_overlap: OnOverlap = "error") -> PointTier:
        """A tier with ``point`` added; a point at the same time raises or is replaced."""
        clashes = [p for p in self.items if p.time == point.time]
        if clashes and on_overlap == "error":
            raise TierError(f"tier {self.name!r}: {_show(point)} is at the time of "
                            f"{_show(clashes[0])}")
        kept = [p for p in self.items if p.time != point.time] + [point]
        return replace(self, items=tuple(sorted(kept, key=lambda p: p.time)))

    def without(self, index: int) -> PointTier:
        return replace(self, items=self.items[:index] + self.items[index + 1:])


Tier = IntervalTier | PointTier


@dataclass(frozen=True)
class TierSet:
    xmin: float
    xmax: float
    tiers: tuple[Tier, ...] = ()
    name: str = field(default="", compare=False)  # e.g. the file stem; no format keeps it
    # What an EAF read held besides annotations (media, participants, parent tiers,
    # vocabularies, ...), written back by save_eaf; kept by with_tier and replace().
    elan: ElanInfo | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        check_tierset(self)

    def get(self, name: str) -> Tier | None:
        for tier in self.tiers:
            if tier.name == name:
                return tier
        return None

    def interval_tier(self, name: str) -> IntervalTier | None:
        tier = self.get(name)
        return tier if isinstance(tier, IntervalTier) else None

    def point_tier(self, name: str) -> PointTier | None:
        tier = self.get(name)
        return tier if isinstance(tier, PointTier) else None

    def with_tier(self, tier: Tier) -> TierSet:
        """The set with ``tier`` replacing the tier of that name, or added at the end."""
        names = [t.name for t in self.tiers]
        if tier.name in names:
            i = names.index(tier.name)
            return replace(self, tiers=self.tiers[:i] + (tier,) + self.tiers[i + 1:])
        return replace(self, tiers=self.tiers + (tier,))

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(t.name for t in self.tiers)


# -- the invariants, in one place --------------------------------------------------------

def check_items(tier: Tier) -> None:
    """Raise TierError unless the tier's items are well formed, sorted and apart."""
    if not isinstance(tier.name, str) or not tier.name.strip():
        raise TierError(f"a tier needs a name, not {tier.name!r}")
    if isinstance(tier, IntervalTier):
        _check_intervals(tier.name, tier.items)
    else:
        _check_points(tier.name, tier.items)


def _check_intervals(name: str, items: tuple[Interval, ...]) -> None:
    for n, item in enumerate(items, 1):
        if not isinstance(item, Interval):
            raise TierError(f"interval tier {name!r}: item {n} is {item!r}, not an Interval")
        if not (_finite(item.start) and _finite(item.end)) or not item.start < item.end:
            raise TierError(f"interval tier {name!r}: interval {n} {_show(item)} must have "
                            "finite times with start < end")
        if not isinstance(item.label, str) or not item.label.strip():
            raise TierError(f"interval tier {name!r}: interval {n} {_show(item)} has no "
                            "label; leave unlabelled time as a gap")
        if n > 1 and item.start < items[n - 2].end:
            raise TierError(f"interval tier {name!r}: interval {n} {_show(item)} starts "
                            f"before interval {n - 1} {_show(items[n - 2])} ends; intervals "
                            "must be sorted and must not overlap")


def _check_points(name: str, items: tuple[Point, ...]) -> None:
    for n, item in enumerate(items, 1):
        if not isinstance(item, Point):
            raise TierError(f"point tier {name!r}: item {n} is {item!r}, not a Point")
        if not _finite(item.time) or not isinstance(item.label, str):
            raise TierError(f"point tier {name!r}: point {n} {_show(item)} needs a finite "
                            "time and a text label")
        if n > 1 and item.time <= items[n - 2].time:
            raise TierError(f"point tier {name!r}: point {n} {_show(item)} is not after "
                            f"point {n - 1} {_show(items[n - 2])}; points must be in "
                            "strictly increasing time")


def check_tierset(tierset: TierSet) -> None:
    """Raise TierError unless the span is valid, names are unique and items inside it."""
    xmin, xmax = tierset.xmin, tierset.xmax
    if not (_finite(xmin) and _finite(xmax)) or not xmin < xmax:
        raise TierError(f"a tier set spans xmin..xmax with xmin < xmax, both finite; got "
                        f"{xmin!r}..{xmax!r}")
    seen: set[str] = set()
    for tier in tierset.tiers:
        if not isinstance(tier, (IntervalTier, PointTier)):
            raise TierError(f"{tier!r} is not a tier")
        if tier.name in seen:
            raise TierError(f"two tiers are called {tier.name!r}; tier names must be unique")
        seen.add(tier.name)
        _check_inside(tier, xmin, xmax)


def _check_inside(tier: Tier, xmin: float, xmax: float) -> None:
    if not tier.items:
        return
    first, last = tier.items[0], tier.items[-1]
    low = first.start if isinstance(first, Interval) else first.time
    high = last.end if isinstance(last, Interval) else last.time
    if low < xmin or high > xmax:
        raise TierError(f"tier {tier.name!r} runs from {low} to {high}, outside the tier "
                        f"set's {xmin}..{xmax}")


def _finite(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) \
        and math.isfinite(value)


def _show(item: Interval | Point) -> str:
    if isinstance(item, Interval):
        return f"[{item.start}, {item.end}] {item.label!r}"
    return f"@{item.time} {item.label!r}"
