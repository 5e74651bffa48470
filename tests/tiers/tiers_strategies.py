"""Hypothesis strategies for tier sets, shared by the format tests of tests/tiers/."""

from __future__ import annotations

from hypothesis import strategies as st

from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, Tier, TierSet

# Labels as coders write them: any printable text (quotes, '!', '[', non-ASCII), no
# control characters (XML cannot hold most of them).
labels = st.text(st.characters(blacklist_categories=("Cc", "Cs")), max_size=12)
visible = labels.filter(lambda s: s.strip() != "")
names = st.text(st.characters(blacklist_categories=("Cc", "Cs", "Zs")), min_size=1, max_size=10)


@st.composite
def tiersets(draw: st.DrawFn, ms_grid: bool = False, min_tiers: int = 0) -> TierSet:
    """Tier sets; with ``ms_grid`` every time is a whole millisecond (what EAF holds)."""
    if ms_grid:
        low = draw(st.integers(0, 1000))
        high = low + draw(st.integers(1, 20000))
        xmin, xmax = low / 1000, high / 1000
        time = st.integers(low, high).map(lambda k: k / 1000)
    else:
        xmin = draw(st.floats(0, 100, allow_nan=False))
        xmax = xmin + draw(st.floats(1e-3, 100, allow_nan=False))
        time = st.floats(xmin, xmax, allow_nan=False)
        if not xmin < xmax:
            xmax = xmin + 1.0
    tiers: list[Tier] = []
    for name in draw(st.lists(names, min_size=min_tiers, max_size=4, unique=True)):
        times = sorted(draw(st.sets(time, max_size=10)))
        if draw(st.booleans()):
            pairs = list(zip(times[::2], times[1::2]))
            tiers.append(IntervalTier(name, tuple(Interval(a, b, draw(visible))
                                                  for a, b in pairs if a < b)))
        else:
            tiers.append(PointTier(name, tuple(Point(t, draw(labels)) for t in times)))
    return TierSet(xmin, xmax, tuple(tiers))
