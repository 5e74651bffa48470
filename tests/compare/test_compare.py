"""`ruth compare` and `ruth batch --compare`: coded facial actions against the schedule
the rules predict (issue 8 item 3)."""

from __future__ import annotations

import csv
import shutil
from pathlib import Path

import pytest

from ruth_engine.cli import main
from ruth_engine.compare import COLUMNS, rows_of, spread
from ruth_engine.schedule.io import load_schedule
from ruth_engine.schedule.model import Action
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier
from ruth_engine.tiers.textgrid import load_textgrid, save_textgrid

DATA = Path(__file__).resolve().parent.parent / "fixtures" / "recordings"
REQUIRED = ("channel,label,kind,coded_start,coded_peak,coded_end,predicted_start,"
            "predicted_peak_start,predicted_peak_end,predicted_end,onset_delta_ms,"
            "peak_delta_ms,offset_delta_ms").split(",")


def test_spread_is_median_and_interquartile_range_in_ms() -> None:
    s = spread([0.010, 0.020, 0.030, 0.040, 0.100])
    assert (s.n, s.median_ms, s.iqr_ms) == (5, 30.0, pytest.approx(20.0))
    assert spread([]).n == 0 and spread([]).median_ms is None
    assert set(REQUIRED) <= set(COLUMNS)


def _coding(path: Path) -> None:
    """bobby.wav coded as a coder would: times of their own, a label of the full ToBI
    inventory and a tier no template names."""
    t = load_textgrid(DATA / "bobby_words.TextGrid")
    words = t.interval_tier("word")
    assert words is not None
    end_ripped = words.items[1].end
    t = t.with_tier(PointTier("tones", (Point(0.18, "H*"), Point(0.52, "L+H*"),
                                        Point(end_ripped, "L-"), Point(0.90, "H*?"),
                                        Point(1.11, "L-L%"))))
    t = t.with_tier(IntervalTier("brow", (Interval(0.05, 0.70, "1+2"),)))
    t = t.with_tier(PointTier("jog_batons", (Point(0.95, "D*"),)))
    t = t.with_tier(PointTier("blinks", (Point(1.0, "blink"),)))
    t = t.with_tier(IntervalTier("my notes", (Interval(0.3, 0.5, "laugh?"),)))
    save_textgrid(t, path)


def _predicted(actions: tuple[Action, ...], channel: str) -> Action:
    (action,) = [a for a in actions if a.channel == channel]
    return action


@pytest.mark.festival
def test_compare_writes_one_row_per_coded_action_against_the_prediction(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    coding = tmp_path / "bobby.TextGrid"
    _coding(coding)
    out = tmp_path / "out"
    assert main(["compare", str(DATA / "bobby.wav"), str(coding), "-o", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "brow: 1 coded, 1 predicted; onset " in printed
    assert "comparison: " + str(out / "comparison.csv") + " (3 coded actions)" in printed
    with (out / "comparison.csv").open(newline="") as f:
        rows = list(csv.DictReader(f))
    assert [(r["channel"], r["label"], r["kind"]) for r in rows] == [
        ("brow", "1+2", "underliner"), ("jog", "D*", "baton"), ("blink", "blink", "blink")]
    brow, jog, blink = rows
    # coded: the coder's times, exactly
    assert (brow["coded_start"], brow["coded_peak"], brow["coded_end"]) == ("0.05", "", "0.7")
    assert (jog["coded_start"], jog["coded_peak"], jog["coded_end"]) == ("", "0.95", "")
    # predicted: the schedule the rules derived, which the same command wrote
    schedule = load_schedule(out / "schedule.json")
    for row, channel in ((brow, "brow"), (jog, "jog"), (blink, "blink")):
        a = _predicted(schedule.actions, channel)
        assert [float(row[k]) for k in ("predicted_start", "predicted_peak_start",
                                        "predicted_peak_end", "predicted_end")] == \
            [a.start, a.peak_start, a.peak_end, a.end]
    a = _predicted(schedule.actions, "brow")
    assert float(brow["onset_delta_ms"]) == pytest.approx((0.05 - a.start) * 1000, abs=1e-3)
    assert float(brow["offset_delta_ms"]) == pytest.approx((0.7 - a.end) * 1000, abs=1e-3)
    assert brow["peak_delta_ms"] == ""
    a = _predicted(schedule.actions, "jog")
    assert float(jog["peak_delta_ms"]) == \
        pytest.approx((0.95 - (a.peak_start + a.peak_end) / 2) * 1000, abs=1e-3)
    with (out / "comparison-summary.csv").open(newline="") as f:
        summary = {r["channel"]: r for r in csv.DictReader(f)}
    assert summary["brow"]["onset_median_ms"] == f"{float(brow['onset_delta_ms']):.1f}"
    assert summary["jog"]["peak_n"] == "1" and summary["jog"]["onset_n"] == "0"
    # the coding written beside keeps every tier as it was
    back = load_textgrid(out / "coding.TextGrid")
    original = load_textgrid(coding)
    assert all(back.get(t.name) == t for t in original.tiers)
    # schedule -> tiers: the coded actions come back as coded, not where the rules put them
    converted = tmp_path / "converted.TextGrid"
    assert main(["convert", str(out / "schedule.json"), str(converted)]) == 0
    tiers = load_textgrid(converted)
    for name in ("brow", "jog_batons", "blinks"):
        assert tiers.get(name) == original.get(name)


@pytest.mark.festival
def test_batch_compare_writes_one_table_for_the_corpus(tmp_path: Path) -> None:
    corpus = tmp_path / "corpus"
    (corpus / "s2").mkdir(parents=True)
    shutil.copy(DATA / "bobby.wav", corpus / "bobby.wav")
    _coding(corpus / "bobby.TextGrid")
    shutil.copy(DATA / "bobby.wav", corpus / "s2" / "take2.wav")
    _coding(corpus / "s2" / "take2.TextGrid")
    shutil.copy(DATA / "mary.wav", corpus / "s2" / "mary.wav")
    (corpus / "s2" / "mary.txt").write_text("Mary rolled the barrel.", "utf-8")
    out = tmp_path / "out"
    assert main(["batch", str(corpus), "-o", str(out), "--jobs", "1", "--compare"]) == 0
    with (out / "comparison.csv").open(newline="") as f:
        rows = list(csv.DictReader(f))
    assert [r["item"] for r in rows] == ["bobby"] * 3 + ["s2/take2"] * 3
    with (out / "comparison-summary.csv").open(newline="") as f:
        summary = {r["channel"]: r for r in csv.DictReader(f)}
    assert summary["brow"]["coded"] == "2" and summary["brow"]["onset_iqr_ms"] == "0.0"
    assert load_schedule(out / "s2" / "take2" / "schedule.json").words[0].start == \
        load_textgrid(DATA / "bobby_words.TextGrid").tiers[0].items[0].start  # type: ignore[union-attr]


def test_a_one_word_underliner_is_set_against_the_baton_ruth_animates_for_it() -> None:
    from ruth_engine.schedule.model import CodedAction, Schedule, Word

    words = (Word("far", 0.0, 0.5, ()), Word("greater", 0.5, 1.0, ()))
    baton = Action("brow", "1+2*", "baton", 0.1, 0.3, 0.3, 0.6, 1.0, 0, 0)
    coded = (CodedAction("brow", "1+2", "underliner", "brow", 0.05, None, 0.45),
             CodedAction("brow", "4", "underliner", "brow", 0.5, None, 0.9))
    schedule = Schedule("a.wav", 1.0, words, (), (), (), (), (), (baton,), coded=coded)
    first, second = rows_of("x", schedule)
    assert first.match.predicted == baton and second.match.predicted is None
    assert first.values()["onset_delta_ms"] == "-50.000"
    assert first.values()["offset_delta_ms"] == "-150.000"
