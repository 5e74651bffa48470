"""The tiers an export writes: the coding as it is, never the prediction written over it.

A coding's tiers (words, phones, tones, actions, tiers no template names) are the coder's
record: :func:`coded_export` keeps every one of them, item for item, time for time. The
only tiers taken from the schedule are the ones that follow from the speech and that the
coding leaves empty or lacks: ``phones`` (the aligned or synthesised phones) and
``breaks`` (from the tones), so that an export of a coding without them still has them.
"""

from __future__ import annotations

from dataclasses import replace

from ruth_engine.markup.model import Markup
from ruth_engine.schedule.model import Schedule
from ruth_engine.tiers.convert import BREAKS, PHONES, PHONE_TIER_NAMES, schedule_to_tiers
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, Tier, TierSet

# Tiers that follow from the speech: filled from the schedule where the coding has none.
FROM_SPEECH = (PHONES, BREAKS)


def coded_export(coded: TierSet, schedule: Schedule | None = None,
                 markup: Markup | None = None) -> TierSet:
    """Every tier of ``coded`` as it is, in its order; ``phones`` and ``breaks`` from the
    schedule (spoken from ``markup``) where the coding lacks them or leaves them empty."""
    if schedule is None:
        return coded
    predicted = schedule_to_tiers(schedule, markup)
    has_phones = any(isinstance(t, IntervalTier) and t.items and t.name.lower()
                     in PHONE_TIER_NAMES for t in coded.tiers)
    out = coded
    for name in FROM_SPEECH:
        mine = coded.get(name)
        if (mine is not None and mine.items) or (name == PHONES and has_phones):
            continue
        theirs = predicted.get(name)
        if theirs is None or not theirs.items:
            continue
        out = out.with_tier(_inside(theirs, coded.xmin, coded.xmax))
    return out


def _inside(tier: Tier, xmin: float, xmax: float) -> Tier:
    """The tier's items that lie within xmin..xmax (a schedule may run past a coding)."""
    if isinstance(tier, IntervalTier):
        kept: tuple[Interval, ...] = tuple(i for i in tier.items
                                           if xmin <= i.start and i.end <= xmax)
        return replace(tier, items=kept)
    assert isinstance(tier, PointTier)
    points: tuple[Point, ...] = tuple(p for p in tier.items if xmin <= p.time <= xmax)
    return replace(tier, items=points)
