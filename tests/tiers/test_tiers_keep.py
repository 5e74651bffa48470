"""What an export writes: the coding as it is, plus phones and breaks where it has none."""

from __future__ import annotations

from pathlib import Path

from ruth_engine.schedule.io import load_schedule
from ruth_engine.tiers.convert import schedule_to_tiers
from ruth_engine.tiers.keep import coded_export
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, TierSet
from ruth_engine.tiers.textgrid import parse_textgrid, textgrid_text

GOLDEN = Path(__file__).resolve().parents[1] / "golden" / "schedule" / "figure6.kal.schedule.json"


def test_coded_times_are_exported_as_set_never_snapped_to_the_vowel() -> None:
    schedule = load_schedule(GOLDEN)
    predicted = schedule_to_tiers(schedule)
    words = predicted.interval_tier("words")
    tones = predicted.point_tier("tones")
    assert words is not None and tones is not None
    # the coder's H* a little off the vowel midpoint the rules would put it at
    first = tones.items[0]
    mine = PointTier("tones", (Point(first.time + 0.0123, first.label),) + tones.items[1:])
    coded = TierSet(predicted.xmin, predicted.xmax, (
        words, mine, PointTier("breaks"), IntervalTier("notes", (Interval(0.2, 0.3, "cough"),))))
    out = coded_export(coded, schedule)
    assert out.get("tones") == mine and out.get("notes") == coded.get("notes")
    assert out.get("words") == words
    assert out.get("breaks") == predicted.get("breaks")  # empty in the coding: from the tones
    assert out.get("phones") == predicted.get("phones")  # absent in the coding: the speech's
    assert out.names == ("words", "tones", "breaks", "notes", "phones")
    assert parse_textgrid(textgrid_text(out)) == out


def test_a_coding_with_phones_of_its_own_keeps_them() -> None:
    schedule = load_schedule(GOLDEN)
    predicted = schedule_to_tiers(schedule)
    words = predicted.interval_tier("words")
    assert words is not None
    mfa = IntervalTier("Phone", (Interval(words.items[0].start, words.items[0].end, "F"),))
    coded = TierSet(predicted.xmin, predicted.xmax, (words, mfa))
    assert coded_export(coded, schedule).names == ("words", "Phone", "breaks")
    assert coded_export(coded, None) == coded


def test_a_schedule_carrying_its_coding_gives_back_the_coded_action_tiers() -> None:
    from ruth_engine.schedule.coded import with_coding

    schedule = load_schedule(GOLDEN)
    predicted = schedule_to_tiers(schedule)
    brow = IntervalTier("brow", (Interval(0.1234567, 0.9, "1+2"), Interval(1.0, 1.1, "AU9")))
    blinks = PointTier("blinks", (Point(0.5555, "blink"),))
    coded = predicted.with_tier(brow).with_tier(blinks)
    tiers = schedule_to_tiers(with_coding(schedule, coded))
    assert tiers.get("brow") == brow and tiers.get("blinks") == blinks
    assert tiers.get("tones") == predicted.get("tones") and tiers.get("smile") == IntervalTier("smile")
