"""The Qt-free edit commands and undo stack: each edit kind, its undo and redo, what it
refuses and why; a Hypothesis property over random edit sequences."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ruth_engine.tiers.model import IntervalTier, Point, PointTier, TierSet, check_tierset
from workbench.edits import (AddInterval, AddPoint, Delete, EditError, MoveBoundary, MovePoint,
                             Relabel, ReplaceTiers, SplitInterval, UndoStack)
from workbench.tiers import coding_tiers, default_template
from workbench_fakes import figure6_markup, golden_schedule

TIERS = coding_tiers(golden_schedule(), figure6_markup(), default_template())


def words() -> IntervalTier:
    tier = TIERS.interval_tier("words")
    assert tier is not None
    return tier


def test_each_edit_kind_and_its_undo_and_redo() -> None:
    w = words().items
    edits = [
        AddInterval("smile", w[0].start, w[1].end, "S"),
        AddPoint("blinks", (w[4].start + w[4].end) / 2, "blink"),
        Relabel("brow", 0, "4"),
        Delete("jog_batons", 0),
        MovePoint("tones", 0, TIERS.point_tier("tones").items[0].time + 0.05),  # type: ignore[union-attr]
        MoveBoundary(("words",), w[0].end, w[0].end + 0.05),
        SplitInterval("words", (w[7].start + w[7].end) / 2, "again"),
    ]
    stack, tiers, states = UndoStack(), TIERS, [TIERS]
    for edit in edits:
        tiers = stack.push(edit, tiers)
        states.append(tiers)
        check_tierset(tiers)
    assert tiers.interval_tier("brow").items[0].label == "4"  # type: ignore[union-attr]
    assert [i.label for i in tiers.interval_tier("smile").items] == ["S"]  # type: ignore[union-attr]
    assert [p.label for p in tiers.point_tier("jog_batons").items] == ["U*"]  # type: ignore[union-attr]
    assert [i.label for i in tiers.interval_tier("words").items][-2:] == ["discovered", "again"]  # type: ignore[union-attr]
    assert stack.undo_text == "split an interval on words"
    for expected in reversed(states[:-1]):
        assert stack.undo() == expected
    assert stack.undo() is None and not stack.can_undo
    for expected in states[1:]:
        assert stack.redo() == expected
    assert stack.redo() is None


def test_a_shared_boundary_moves_both_intervals_as_in_praat() -> None:
    w = words().items
    t = w[0].end
    assert w[1].start == t
    moved = MoveBoundary(("words",), t, t + 0.04).apply(TIERS)
    far, greater = moved.interval_tier("words").items[:2]  # type: ignore[union-attr]
    assert far.end == greater.start == t + 0.04
    # the register interval "HL" ends where "greater" ends: with both tiers named, both move
    end = w[1].end
    both = MoveBoundary(("words", "register"), end, end - 0.03).apply(TIERS)
    assert both.interval_tier("words").items[1].end == end - 0.03  # type: ignore[union-attr]
    assert both.interval_tier("register").items[0].end == end - 0.03  # type: ignore[union-attr]
    assert both.interval_tier("register").items[1].start == TIERS.interval_tier("register").items[1].start  # type: ignore[union-attr]


def test_what_an_edit_refuses_says_why() -> None:
    w = words().items
    with pytest.raises(EditError, match="overlaps"):
        AddInterval("brow", w[3].start, w[4].end, "4").apply(TIERS)
    with pytest.raises(EditError, match="cannot go to"):
        MoveBoundary(("words",), w[0].end, w[1].end + 0.01).apply(TIERS)
    with pytest.raises(EditError, match="needs some text"):
        Relabel("words", 0, "  ").apply(TIERS)
    with pytest.raises(EditError, match="no boundary at"):
        MoveBoundary(("words",), 0.123456, 0.2).apply(TIERS)
    with pytest.raises(EditError, match="no point tier 'words'"):
        AddPoint("words", 1.0, "x").apply(TIERS)
    with pytest.raises(EditError, match="changes nothing"):
        UndoStack().push(Relabel("brow", 0, "1+2"), TIERS)


def test_a_new_edit_drops_what_could_be_redone_and_clean_follows() -> None:
    stack = UndoStack()
    a = stack.push(Relabel("brow", 0, "4"), TIERS)
    stack.mark_clean()
    assert stack.is_clean
    stack.undo()
    assert not stack.is_clean
    imported = TIERS.with_tier(PointTier("blinks", (Point(1.0, "blink"),)))
    assert stack.push(ReplaceTiers(imported, "import"), TIERS) == imported
    assert not stack.can_redo and not stack.is_clean and stack.undo_text == "import"
    assert a != imported


# -- the property --------------------------------------------------------------------------

NAMES = [t.name for t in TIERS.tiers if t.name not in ("phones", "breaks")]
LABELS = st.sampled_from(["1+2", "4", "S", "D*", "blink", "H*", "L-L%", "word", "x"])
TIMES = st.floats(TIERS.xmin, TIERS.xmax, allow_nan=False)


@st.composite
def an_edit(draw: st.DrawFn, tiers: TierSet) -> object:
    name = draw(st.sampled_from(NAMES))
    tier = tiers.get(name)
    assert tier is not None
    n = len(tier.items)
    kind = draw(st.sampled_from(["add", "relabel", "delete", "move", "split"]))
    if kind in ("relabel", "delete", "move") and n:
        index = draw(st.integers(0, n - 1))
        if kind == "relabel":
            return Relabel(name, index, draw(LABELS))
        if kind == "delete":
            return Delete(name, index)
        if isinstance(tier, PointTier):
            return MovePoint(name, index, draw(TIMES))
        item = tier.items[index]
        return MoveBoundary((name,), draw(st.sampled_from([item.start, item.end])), draw(TIMES))
    if isinstance(tier, PointTier):
        return AddPoint(name, draw(TIMES), draw(LABELS))
    if kind == "split":
        return SplitInterval(name, draw(TIMES), draw(LABELS))
    a, b = sorted((draw(TIMES), draw(TIMES)))
    return AddInterval(name, a, b, draw(LABELS))


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.data())
def test_random_edits_keep_the_invariants_and_undo_all_gives_back_the_original(
        data: st.DataObject) -> None:
    stack, tiers = UndoStack(), TIERS
    for _ in range(data.draw(st.integers(1, 25))):
        edit = data.draw(an_edit(tiers))
        try:
            tiers = stack.push(edit, tiers)  # type: ignore[arg-type]
        except EditError:
            continue
        check_tierset(tiers)  # every tier sorted, apart, inside the span
        assert tiers.names == TIERS.names
    final, done = tiers, len(stack)
    while (before := stack.undo()) is not None:
        tiers = before
    assert tiers == TIERS
    for _ in range(done):
        tiers = stack.redo()  # type: ignore[assignment]
    assert tiers == final
