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


# -- codings as a coder makes them (issue 8): the ruth-coding tiers with labels of the
# full ToBI inventory, and tiers of the coder's own ------------------------------------

def _tobi_labels() -> st.SearchStrategy[str]:
    from ruth_engine.tiers.tobi import TOBI_TONES

    tones = [label for label, _ in TOBI_TONES] + ["H*?", "L-?", "L+H*?", "H-L%?"]
    return st.sampled_from(tones)


@st.composite
def codings(draw: st.DrawFn, ms_grid: bool = False) -> TierSet:
    """A coding: words (touching or apart), tones and breaks of the ToBI inventory, brow and
    jog underliners and batons, blinks, and a tier no template names; times at any float
    (or, with ``ms_grid``, whole milliseconds)."""
    from ruth_engine.tiers.tobi import BREAK_INDICES

    span_ms = draw(st.integers(500, 20000))
    xmin = draw(st.integers(0, 1000))
    xmax = xmin + span_ms
    if ms_grid:
        def time(k: int) -> float:
            return k / 1000
    else:
        jitter = draw(st.floats(0.0, 0.999))

        def time(k: int) -> float:
            return (k + jitter) / 1000 if xmin < k < xmax else k / 1000
    ticks = st.integers(xmin + 1, xmax - 1)
    cuts = sorted(draw(st.sets(ticks, min_size=2, max_size=12)))
    words = [Interval(time(a), time(b), draw(st.sampled_from(["far", "greater", "than",
                                                              "a", "Gregson", "ñandú"])))
             for a, b in zip(cuts, cuts[1:]) if draw(st.integers(0, 4))]
    tone_ticks = sorted(draw(st.sets(ticks, max_size=8)))
    tones = [Point(time(k), " ".join(draw(st.lists(_tobi_labels(), min_size=1, max_size=2))))
             for k in tone_ticks]
    breaks = [Point(w.end, draw(st.sampled_from([b for b, _ in BREAK_INDICES])))
              for w in words]
    breaks = [b for i, b in enumerate(breaks) if i == 0 or b.time > breaks[i - 1].time]
    brow_cuts = sorted(draw(st.sets(ticks, max_size=6)))
    brow = [Interval(time(a), time(b), draw(st.sampled_from(["1+2", "4", "1+2?", "AU9"])))
            for a, b in zip(brow_cuts[::2], brow_cuts[1::2])]
    batons = [Point(time(k), draw(st.sampled_from(["D*", "U*", "TL*", "nod"])))
              for k in sorted(draw(st.sets(ticks, max_size=4)))]
    blinks = [Point(time(k), "blink") for k in sorted(draw(st.sets(ticks, max_size=4)))]
    own_cuts = sorted(draw(st.sets(ticks, max_size=6)))
    own = [Interval(time(a), time(b), draw(visible))
           for a, b in zip(own_cuts[::2], own_cuts[1::2])]
    tiers: list[Tier] = [IntervalTier("words", tuple(words)), PointTier("tones", tuple(tones)),
                         PointTier("breaks", tuple(breaks)), IntervalTier("brow", tuple(brow)),
                         PointTier("jog_batons", tuple(batons)),
                         PointTier("blinks", tuple(blinks)),
                         IntervalTier(draw(names.filter(lambda n: n not in TEMPLATE_NAMES)),
                                      tuple(own))]
    return TierSet(xmin / 1000, xmax / 1000, tuple(tiers))


TEMPLATE_NAMES = ("words", "phones", "tones", "breaks", "register", "brow", "brow_batons",
                  "smile", "smile_batons", "jog", "jog_batons", "blinks")
