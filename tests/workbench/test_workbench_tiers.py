"""The read-only tiers taken from the Figure 6 schedule."""

from __future__ import annotations

from workbench.tiers import TIER_NAMES, Envelope, Interval, Point, empty_tiers, schedule_tiers
from workbench_fakes import golden_schedule


def test_every_row_in_order_with_figure6s_labels() -> None:
    tiers = {t.name: t for t in schedule_tiers(golden_schedule())}
    assert tuple(tiers) == TIER_NAMES == tuple(t.name for t in empty_tiers())
    assert [i.label for i in tiers["words"].items if isinstance(i, Interval)] == [
        "far", "greater", "than", "any", "similar", "object", "ever", "discovered"]
    assert [p.label for p in tiers["tones"].items if isinstance(p, Point)][-1] == "L-L%"
    assert [p.label for p in tiers["breaks"].items] == ["1", "3", "1", "1", "1", "3", "1", "4"]
    assert [i.label for i in tiers["register"].items] == ["HL", "HL-H", "L"]
    brow = tiers["brow"].items
    assert len(brow) == 1 and isinstance(brow[0], Envelope) and brow[0].label == "1+2"
    assert [e.label for e in tiers["jog"].items] == ["TR", "D*", "U*"]
    assert tiers["smile"].items == () and tiers["blink"].items == ()
