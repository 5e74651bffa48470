"""Edits of the annotation as commands, and the undo stack that replays them (Qt-free).

Each edit is a frozen value with ``apply(tiers) -> tiers``: a new TierSet, or EditError
saying why it does not fit (the tier model checks its invariants when the new tier is made,
so a TierSet that exists is valid). The stack keeps each edit with the tier sets before and
after it, so undo and redo restore exactly what was there.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, replace
from typing import Protocol

from ruth_engine.errors import RuthError
from ruth_engine.tiers.errors import TierError
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, TierSet
from workbench.events import Event

SAME_TIME_S = 1e-9  # boundaries this close are one boundary (shared by two intervals)


class EditError(RuthError):
    """An edit that does not fit the tiers; the message says why."""


class Edit(Protocol):
    @property
    def text(self) -> str: ...

    def apply(self, tiers: TierSet) -> TierSet: ...


def _interval_tier(tiers: TierSet, name: str) -> IntervalTier:
    tier = tiers.interval_tier(name)
    if tier is None:
        raise EditError(f"there is no interval tier {name!r}")
    return tier


def _point_tier(tiers: TierSet, name: str) -> PointTier:
    tier = tiers.point_tier(name)
    if tier is None:
        raise EditError(f"there is no point tier {name!r}")
    return tier


def _label(label: str) -> str:
    if not label.strip():
        raise EditError("a label needs some text (Delete removes an item)")
    return label.strip()


@contextmanager
def _fits() -> Iterator[None]:
    """The tier model's refusal (overlap, out of range, ...) as this edit's EditError."""
    try:
        yield
    except TierError as exc:
        raise EditError(str(exc)) from exc


def _with(tiers: TierSet, tier: IntervalTier | PointTier) -> TierSet:
    with _fits():
        return tiers.with_tier(tier)


def _item(tier: IntervalTier | PointTier, index: int) -> Interval | Point:
    if not 0 <= index < len(tier.items):
        raise EditError(f"tier {tier.name!r} has no item {index + 1}")
    return tier.items[index]


@dataclass(frozen=True)
class AddInterval:
    tier: str
    start: float
    end: float
    label: str

    @property
    def text(self) -> str:
        return f"add {self.label!r} to {self.tier}"

    def apply(self, tiers: TierSet) -> TierSet:
        with _fits():
            new = _interval_tier(tiers, self.tier).with_interval(
                Interval(self.start, self.end, _label(self.label)))
        return _with(tiers, new)


@dataclass(frozen=True)
class AddPoint:
    tier: str
    time: float
    label: str

    @property
    def text(self) -> str:
        return f"add {self.label!r} to {self.tier}"

    def apply(self, tiers: TierSet) -> TierSet:
        with _fits():
            new = _point_tier(tiers, self.tier).with_point(Point(self.time, _label(self.label)))
        return _with(tiers, new)


@dataclass(frozen=True)
class Relabel:
    tier: str
    index: int
    label: str

    @property
    def text(self) -> str:
        return f"relabel {self.tier} to {self.label!r}"

    def apply(self, tiers: TierSet) -> TierSet:
        tier = tiers.get(self.tier)
        if tier is None:
            raise EditError(f"there is no tier {self.tier!r}")
        item = _item(tier, self.index)
        new_item = replace(item, label=_label(self.label))
        items = tier.items[:self.index] + (new_item,) + tier.items[self.index + 1:]
        return _with(tiers, replace(tier, items=items))  # type: ignore[arg-type]


@dataclass(frozen=True)
class Delete:
    tier: str
    index: int

    @property
    def text(self) -> str:
        return f"delete from {self.tier}"

    def apply(self, tiers: TierSet) -> TierSet:
        tier = tiers.get(self.tier)
        if tier is None:
            raise EditError(f"there is no tier {self.tier!r}")
        _item(tier, self.index)
        return _with(tiers, tier.without(self.index))


@dataclass(frozen=True)
class MovePoint:
    tier: str
    index: int
    time: float

    @property
    def text(self) -> str:
        return f"move a point on {self.tier}"

    def apply(self, tiers: TierSet) -> TierSet:
        tier = _point_tier(tiers, self.tier)
        point = _item(tier, self.index)
        assert isinstance(point, Point)
        with _fits():
            new = tier.without(self.index).with_point(replace(point, time=self.time))
        return _with(tiers, new)


@dataclass(frozen=True)
class MoveBoundary:
    """Move the boundary at ``time`` to ``new_time`` on each of ``tiers``: the end of the
    interval before it and the start of the one after move together (Praat's boundary)."""

    tiers: tuple[str, ...]
    time: float
    new_time: float
    # Tiers whose items inside the intervals either side of the boundary (on the first of
    # ``tiers``) are stretched with them: a word's phones, moved proportionally.
    inside: tuple[str, ...] = ()

    @property
    def text(self) -> str:
        return f"move a boundary on {', '.join(self.tiers)}"

    def apply(self, tiers: TierSet) -> TierSet:
        result = self._boundary(tiers)
        if self.inside:
            result = self._stretch(tiers, result)
        return result

    def _stretch(self, before: TierSet, after: TierSet) -> TierSet:
        """Items of ``inside`` within the intervals beside the boundary, scaled from the
        old spans to the new."""
        first = _interval_tier(before, self.tiers[0])
        spans: list[tuple[float, float, float, float]] = []  # old a, b -> new a, b
        for item in first.items:
            moved = _moved(item, self.time, self.new_time)
            if moved is not item:
                spans.append((item.start, item.end, moved.start, moved.end))

        def scaled(t: float) -> float:
            for a, b, na, nb in spans:
                if a - SAME_TIME_S <= t <= b + SAME_TIME_S:
                    return na + (t - a) / (b - a) * (nb - na) if t not in (a, b) else \
                        (na if t == a else nb)
            return t

        def within(item: Interval) -> bool:
            return any(a - SAME_TIME_S <= item.start and item.end <= b + SAME_TIME_S
                       for a, b, _, _ in spans)
        result = after
        for name in self.inside:
            tier = before.interval_tier(name)
            if tier is None:
                continue
            items = tuple(Interval(scaled(i.start), scaled(i.end), i.label) if within(i) else i
                          for i in tier.items)
            if items != tier.items:
                result = _with(result, IntervalTier(name, items))
        return result

    def _boundary(self, tiers: TierSet) -> TierSet:
        result, moved = tiers, False
        for name in self.tiers:
            tier = _interval_tier(tiers, name)
            items = tuple(_moved(i, self.time, self.new_time) for i in tier.items)
            if items == tier.items:
                continue
            moved = True
            try:
                result = result.with_tier(IntervalTier(name, items))
            except TierError as exc:
                raise EditError(f"the boundary at {self.time:.3f} s cannot go to "
                                f"{self.new_time:.3f} s: {exc}") from exc
        if not moved:
            raise EditError(f"no boundary at {self.time:.3f} s on {', '.join(self.tiers)}")
        return result


def _moved(item: Interval, t: float, new: float) -> Interval:
    start = new if abs(item.start - t) <= SAME_TIME_S else item.start
    end = new if abs(item.end - t) <= SAME_TIME_S else item.end
    return item if (start, end) == (item.start, item.end) else Interval(start, end, item.label)


def boundary_limits(tier: IntervalTier, t: float, xmin: float, xmax: float) -> tuple[float, float]:
    """How far the boundary at ``t`` may move: strictly inside these (the next edges)."""
    lo, hi = xmin, xmax
    for item in tier.items:
        for edge in (item.start, item.end):
            if edge < t - SAME_TIME_S:
                lo = max(lo, edge)
            elif edge > t + SAME_TIME_S:
                hi = min(hi, edge)
    return lo, hi


@dataclass(frozen=True)
class SplitInterval:
    """Split the interval holding ``time`` there; the left part keeps its label, the right
    part takes ``label`` (Praat's "add boundary" followed by typing)."""

    tier: str
    time: float
    label: str

    @property
    def text(self) -> str:
        return f"split an interval on {self.tier}"

    def apply(self, tiers: TierSet) -> TierSet:
        tier = _interval_tier(tiers, self.tier)
        for k, item in enumerate(tier.items):
            if item.start < self.time < item.end:
                parts = (Interval(item.start, self.time, item.label),
                         Interval(self.time, item.end, _label(self.label)))
                return _with(tiers, IntervalTier(tier.name, tier.items[:k] + parts
                                                 + tier.items[k + 1:]))
        raise EditError(f"no interval of {self.tier!r} holds {self.time:.3f} s")


@dataclass(frozen=True)
class ReplaceTiers:
    """Everything at once (an import, a recovered autosave)."""

    tiers: TierSet
    what: str = "replace the annotation"

    @property
    def text(self) -> str:
        return self.what

    def apply(self, tiers: TierSet) -> TierSet:
        return self.tiers


# -- tiers themselves: add, rename, delete, reorder ---------------------------------------

PROTECTED = frozenset({"words"})  # the words hold the markup: never renamed or deleted


def _tier_name(name: str, tiers: TierSet) -> str:
    name = name.strip()
    if not name:
        raise EditError("a tier needs a name")
    if any(c in name for c in '"\n\t'):
        raise EditError(f"tier name {name!r}: no quotes, tabs or line breaks")
    if tiers.get(name) is not None:
        raise EditError(f"there is a tier {name!r} already")
    return name


def _existing(tiers: TierSet, name: str) -> int:
    if tiers.get(name) is None:
        raise EditError(f"there is no tier {name!r}")
    return tiers.names.index(name)


@dataclass(frozen=True)
class AddTier:
    """A new empty tier (``kind`` interval or point) at ``index`` (None: at the end)."""

    name: str
    kind: str
    index: int | None = None

    @property
    def text(self) -> str:
        return f"add {self.kind} tier {self.name!r}"

    def apply(self, tiers: TierSet) -> TierSet:
        name = _tier_name(self.name, tiers)
        if self.kind not in ("interval", "point"):
            raise EditError(f"a tier is an interval or a point tier, not {self.kind!r}")
        tier: IntervalTier | PointTier = IntervalTier(name) if self.kind == "interval" \
            else PointTier(name)
        at = len(tiers.tiers) if self.index is None else max(0, min(self.index,
                                                                    len(tiers.tiers)))
        return replace(tiers, tiers=tiers.tiers[:at] + (tier,) + tiers.tiers[at:])


@dataclass(frozen=True)
class RenameTier:
    old: str
    new: str

    @property
    def text(self) -> str:
        return f"rename tier {self.old!r} to {self.new!r}"

    def apply(self, tiers: TierSet) -> TierSet:
        k = _existing(tiers, self.old)
        if self.old in PROTECTED:
            raise EditError(f"the {self.old!r} tier holds the words RUTH speaks: it keeps its "
                            "name")
        name = _tier_name(self.new, tiers)
        tier = tiers.tiers[k]
        return replace(tiers, tiers=tiers.tiers[:k] + (replace(tier, name=name),)
                       + tiers.tiers[k + 1:])


@dataclass(frozen=True)
class DeleteTier:
    name: str

    @property
    def text(self) -> str:
        return f"delete tier {self.name!r}"

    def apply(self, tiers: TierSet) -> TierSet:
        k = _existing(tiers, self.name)
        if self.name in PROTECTED:
            raise EditError(f"the {self.name!r} tier holds the words RUTH speaks: it cannot "
                            "be deleted")
        return replace(tiers, tiers=tiers.tiers[:k] + tiers.tiers[k + 1:])


@dataclass(frozen=True)
class MoveTier:
    """Tier ``name`` to position ``index`` (0 the top row)."""

    name: str
    index: int

    @property
    def text(self) -> str:
        return f"move tier {self.name!r}"

    def apply(self, tiers: TierSet) -> TierSet:
        k = _existing(tiers, self.name)
        rest = tiers.tiers[:k] + tiers.tiers[k + 1:]
        at = max(0, min(self.index, len(rest)))
        return replace(tiers, tiers=rest[:at] + (tiers.tiers[k],) + rest[at:])


# -- the undo stack --------------------------------------------------------------------

@dataclass(frozen=True)
class Done:
    edit: Edit
    before: TierSet
    after: TierSet


class UndoStack:
    """Edits done, and undone ones that redo can bring back until the next new edit."""

    def __init__(self) -> None:
        self._done: list[Done] = []
        self._index = 0  # edits [0, index) are done; [index, len) can be redone
        self._clean: int | None = 0
        self.changed: Event[None] = Event()

    def push(self, edit: Edit, tiers: TierSet) -> TierSet:
        """Apply ``edit`` to ``tiers`` and keep it; EditError (and nothing kept) if it does
        not fit or changes nothing."""
        after = edit.apply(tiers)
        if after == tiers:
            raise EditError("that changes nothing")
        del self._done[self._index:]
        if self._clean is not None and self._clean > self._index:
            self._clean = None
        self._done.append(Done(edit, tiers, after))
        self._index += 1
        self.changed.emit(None)
        return after

    def undo(self) -> TierSet | None:
        """The tiers before the last edit done, or None when there is none."""
        if not self.can_undo:
            return None
        self._index -= 1
        self.changed.emit(None)
        return self._done[self._index].before

    def redo(self) -> TierSet | None:
        if not self.can_redo:
            return None
        self._index += 1
        self.changed.emit(None)
        return self._done[self._index - 1].after

    def clear(self) -> None:
        self._done, self._index, self._clean = [], 0, 0
        self.changed.emit(None)

    @property
    def can_undo(self) -> bool:
        return self._index > 0

    @property
    def can_redo(self) -> bool:
        return self._index < len(self._done)

    @property
    def undo_text(self) -> str:
        return self._done[self._index - 1].edit.text if self.can_undo else ""

    @property
    def redo_text(self) -> str:
        return self._done[self._index].edit.text if self.can_redo else ""

    def __len__(self) -> int:
        return self._index

    def mark_clean(self) -> None:
        """The current state is saved (a document file's helper calls this)."""
        self._clean = self._index
        self.changed.emit(None)

    @property
    def is_clean(self) -> bool:
        return self._clean == self._index
