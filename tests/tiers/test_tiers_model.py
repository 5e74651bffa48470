"""The timeline object model: invariants checked in one place, edits, clear errors."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from ruth_engine.tiers.errors import TierError
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, TierSet


def test_values_are_frozen_and_compare_by_value() -> None:
    a = Interval(0.0, 1.0, "far")
    with pytest.raises(AttributeError):
        a.label = "near"  # type: ignore[misc]
    assert IntervalTier("words", (a,)) == IntervalTier("words", (Interval(0.0, 1.0, "far"),))


@pytest.mark.parametrize("items, message", [
    ((Interval(1.0, 1.0, "x"),), "interval 1 [1.0, 1.0] 'x' must have finite times with start < end"),
    ((Interval(0.0, float("nan"), "x"),), "must have finite times"),
    ((Interval(0.0, 1.0, " "),), "has no label; leave unlabelled time as a gap"),
    ((Interval(0.0, 1.0, "a"), Interval(0.5, 2.0, "b")),
     "interval 2 [0.5, 2.0] 'b' starts before interval 1 [0.0, 1.0] 'a' ends"),
])
def test_bad_interval_tiers_say_what_is_wrong(items: tuple[Interval, ...], message: str) -> None:
    with pytest.raises(TierError, match=message.replace("[", r"\[").replace("]", r"\]")):
        IntervalTier("words", items)


def test_points_must_strictly_increase() -> None:
    with pytest.raises(TierError, match=r"point 2 @1.0 'b' is not after point 1 @1.0 'a'"):
        PointTier("tones", (Point(1.0, "a"), Point(1.0, "b")))


def test_tierset_checks_span_names_and_bounds() -> None:
    with pytest.raises(TierError, match="xmin < xmax"):
        TierSet(1.0, 1.0)
    with pytest.raises(TierError, match="two tiers are called 'words'"):
        TierSet(0.0, 1.0, (IntervalTier("words"), PointTier("words")))
    with pytest.raises(TierError, match=r"tier 'tones' runs from 0.5 to 3.0, outside the tier set's 0.0..2.0"):
        TierSet(0.0, 2.0, (PointTier("tones", (Point(0.5, "H*"), Point(3.0, "L-"))),))
    with pytest.raises(TierError, match="a tier needs a name"):
        PointTier("")


def test_touching_intervals_are_fine_and_edits_say_what_happens_on_overlap() -> None:
    tier = IntervalTier("w", (Interval(0.0, 1.0, "a"), Interval(1.0, 2.0, "b")))
    with pytest.raises(TierError, match=r"\[0.5, 1.5\] 'c' overlaps \[0.0, 1.0\] 'a'"):
        tier.with_interval(Interval(0.5, 1.5, "c"))
    replaced = tier.with_interval(Interval(0.5, 1.5, "c"), on_overlap="replace")
    assert replaced.items == (Interval(0.5, 1.5, "c"),)
    assert tier.at(1.0) == Interval(1.0, 2.0, "b") and tier.at(2.0) is None
    points = PointTier("p", (Point(1.0, "a"),))
    with pytest.raises(TierError, match="is at the time of"):
        points.with_point(Point(1.0, "b"))
    assert points.with_point(Point(1.0, "b"), on_overlap="replace").items == (Point(1.0, "b"),)


def test_with_tier_replaces_by_name() -> None:
    tierset = TierSet(0.0, 2.0, (IntervalTier("a"), PointTier("b")))
    changed = tierset.with_tier(IntervalTier("b", (Interval(0.0, 1.0, "x"),)))
    assert changed.names == ("a", "b") and isinstance(changed.get("b"), IntervalTier)
    assert tierset.with_tier(PointTier("c")).names == ("a", "b", "c")


times = st.floats(0.0, 10.0, allow_nan=False)
edits = st.lists(st.tuples(st.booleans(), times, st.floats(0.001, 2.0),
                           st.sampled_from(["error", "replace"]), st.integers(0, 5)), max_size=30)


@given(edits)
def test_any_sequence_of_edits_keeps_the_invariants(ops: list[tuple[bool, float, float, str, int]]) -> None:
    intervals, points = IntervalTier("i"), PointTier("p")
    for add, start, length, mode, index in ops:
        try:
            if add:
                intervals = intervals.with_interval(Interval(start, start + length, "x"),
                                                    on_overlap=mode)  # type: ignore[arg-type]
                points = points.with_point(Point(start, "y"), on_overlap=mode)  # type: ignore[arg-type]
            elif intervals.items:
                intervals = intervals.without(index % len(intervals.items))
        except TierError:
            assert mode == "error"
        ends = [(i.start, i.end) for i in intervals.items]
        assert all(a[1] <= b[0] for a, b in zip(ends, ends[1:]))
        assert all(a.time < b.time for a, b in zip(points.items, points.items[1:]))
