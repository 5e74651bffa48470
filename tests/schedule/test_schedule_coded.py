"""The coder's actions beside the prediction: reading, copy synthesis, matching, JSON."""

from __future__ import annotations

import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from ruth_engine.errors import ScheduleError
from ruth_engine.schedule.coded import (animated, coded_actions, match_actions, unanimatable,
                                        with_coding)
from ruth_engine.schedule.io import load_schedule, save_schedule, schedule_from_json, schedule_to_json
from ruth_engine.schedule.model import CodedAction, Schedule
from ruth_engine.schedule.rules import default_rules
from ruth_engine.tiers.convert import schedule_to_tiers
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, TierSet

GOLDEN = Path(__file__).parent.parent / "golden" / "schedule" / "figure6.kal.schedule.json"


@pytest.fixture(scope="module")
def figure6() -> Schedule:
    return load_schedule(GOLDEN)


def coder_tiers(schedule: Schedule) -> TierSet:
    """Figure 6's tiers with the coder's own times: the brow raise coded wider than its
    words, the nod 40 ms late, and a blink of the coder's at 3.3 s."""
    tiers = schedule_to_tiers(schedule)
    brow = IntervalTier("brow", (Interval(1.05, 2.85, "1+2"),))
    jog = tiers.point_tier("jog_batons")
    assert jog is not None
    late = PointTier("jog_batons", tuple(Point(p.time + 0.040, p.label) for p in jog.items))
    blinks = PointTier("blinks", (Point(3.3, "blink"),))
    return tiers.with_tier(brow).with_tier(late).with_tier(blinks)


def test_coded_actions_are_the_tiers_verbatim(figure6: Schedule) -> None:
    coded = coded_actions(coder_tiers(figure6))
    brow = [a for a in coded if a.channel == "brow"]
    assert brow == [CodedAction("brow", "1+2", "underliner", "brow", 1.05, None, 2.85)]
    nods = [a for a in coded if a.tier == "jog_batons"]
    assert [(a.label, a.kind, a.start, a.end) for a in nods] == [("D*", "baton", None, None),
                                                                ("U*", "baton", None, None)]
    baton_times = [p.time for p in schedule_to_tiers(figure6).point_tier("jog_batons").items]  # type: ignore[union-attr]
    assert [a.peak for a in nods] == [t + 0.040 for t in baton_times]
    assert [a for a in coded if a.kind == "blink"] == [
        CodedAction("blink", "blink", "blink", "blinks", None, 3.3, None)]
    starts = [a.start if a.start is not None else a.peak for a in coded]
    assert starts == sorted(starts)


def test_rule_mode_is_the_prediction(figure6: Schedule) -> None:
    coded = with_coding(figure6, coder_tiers(figure6))
    assert animated(coded, "rule") is coded
    assert animated(coded, "rule").actions == figure6.actions


def test_coded_mode_puts_each_action_where_the_coder_did(figure6: Schedule) -> None:
    schedule = animated(with_coding(figure6, coder_tiers(figure6)), "coded")
    rules = default_rules()
    (brow,) = [a for a in schedule.actions if a.channel == "brow"]
    assert (brow.start, brow.end) == (1.05, 2.85)
    assert brow.peak_start == pytest.approx(1.05 + rules.underliners["brow"].min_attack)
    assert brow.peak_end == pytest.approx(2.85 - rules.underliners["brow"].min_decay)
    assert (brow.first_word, brow.last_word) == (2, 5)
    coded_nods = [a.peak for a in schedule.coded if a.tier == "jog_batons"]
    nods = [a for a in schedule.actions if a.kind == "baton"]
    assert [a.peak_start for a in nods] == coded_nods == [a.peak_end for a in nods]
    (blink,) = [a for a in schedule.actions if a.kind == "blink"]
    assert 0.5 * (blink.peak_start + blink.peak_end) == pytest.approx(3.3)
    assert blink.start < blink.peak_start and blink.end > blink.peak_end
    # The jog underliner TR of the prediction came from the coding's jog tier, as coded.
    (tr,) = [a for a in schedule.actions if a.label == "TR"]
    assert (tr.start, tr.end) == (figure6.words[0].start, figure6.words[1].end)
    assert schedule.words == figure6.words and schedule.visemes == figure6.visemes


def test_a_short_underliner_keeps_its_ramps_inside_it(figure6: Schedule) -> None:
    tiers = TierSet(0.0, figure6.duration, (IntervalTier("smile", (Interval(1.0, 1.3, "S"),)),))
    (smile,) = animated(with_coding(figure6, tiers), "coded").actions
    assert smile.start == 1.0 and smile.end == 1.3
    assert 1.0 < smile.peak_start <= smile.peak_end < 1.3


def test_labels_the_face_cannot_show_are_kept_but_not_animated(figure6: Schedule) -> None:
    tiers = TierSet(0.0, figure6.duration, (
        IntervalTier("brow", (Interval(1.0, 2.0, "1+2?"), Interval(2.1, 3.0, "4"))),))
    schedule = with_coding(figure6, tiers)
    assert [a.label for a in schedule.coded] == ["1+2?", "4"]
    assert [a.label for a in unanimatable(schedule)] == ["1+2?"]
    assert [a.label for a in animated(schedule, "coded").actions] == ["4"]


def test_coded_mode_needs_a_coding(figure6: Schedule) -> None:
    with pytest.raises(ScheduleError, match="carries no coded actions"):
        animated(figure6, "coded")
    with pytest.raises(ScheduleError, match="expected one of rule, coded"):
        animated(figure6, "measured-by-hand")


def test_matching_pairs_each_coded_action_with_its_prediction(figure6: Schedule) -> None:
    schedule = with_coding(figure6, coder_tiers(figure6))
    matches = {(m.coded.channel, m.coded.label): m for m in match_actions(schedule)}
    predicted = {(a.channel, a.label): a for a in figure6.actions}
    brow = matches[("brow", "1+2")]
    assert brow.predicted == predicted[("brow", "1+2")]
    assert brow.onset_delta == pytest.approx(1.05 - predicted[("brow", "1+2")].start)
    assert brow.offset_delta == pytest.approx(2.85 - predicted[("brow", "1+2")].end)
    assert brow.peak_delta is None
    nod = matches[("jog", "D*")]
    assert nod.predicted == predicted[("jog", "D*")]
    assert nod.peak_delta == pytest.approx(0.040, abs=1e-6)  # tiers put batons on the peak
    assert nod.onset_delta is None and nod.offset_delta is None
    blink = matches[("blink", "blink")]
    assert blink.predicted is None and blink.peak_delta is None  # the rules predict none


def test_the_coded_animation_matches_its_coding_exactly(figure6: Schedule) -> None:
    coded = with_coding(figure6, coder_tiers(figure6))
    copy = replace(animated(coded, "coded"), coded=coded.coded)
    for match in match_actions(copy):
        assert match.predicted is not None
        for delta in (match.onset_delta, match.peak_delta, match.offset_delta):
            assert delta is None or delta == pytest.approx(0.0, abs=1e-9)


def test_coded_actions_survive_json(figure6: Schedule, tmp_path: Path) -> None:
    schedule = with_coding(figure6, coder_tiers(figure6))
    assert schedule_from_json(schedule_to_json(schedule)) == schedule
    assert '"coded_actions"' not in schedule_to_json(figure6)  # absent: written as before
    assert schedule_from_json(schedule_to_json(figure6)).coded == ()


def test_a_bad_coded_action_in_json_is_refused(figure6: Schedule) -> None:
    text = schedule_to_json(with_coding(figure6, coder_tiers(figure6)))
    with pytest.raises(ScheduleError, match=r"coded_actions\[0\]\.start is not a finite"):
        schedule_from_json(text.replace('"tier": "jog", "start": 0.22', '"tier": "jog", "start": 1e999'))


def _ruth(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "ruth_engine", *args], capture_output=True,
                          text=True, timeout=120)


def test_still_animate_coded_shows_the_coders_brow(figure6: Schedule, tmp_path: Path) -> None:
    """At 1.08 s the rules' brow raise has barely begun; the coder's began at 0.4 s."""
    import av
    import numpy as np

    def pixels(name: str) -> np.ndarray:
        with av.open(str(tmp_path / name)) as png:
            return next(png.decode(video=0)).to_ndarray(format="rgb24").astype(float)

    tiers = TierSet(0.0, figure6.duration, (IntervalTier("brow", (Interval(0.4, 1.6, "1+2"),)),))
    path = tmp_path / "schedule.json"
    save_schedule(with_coding(figure6, tiers), path)
    for mode in ("rule", "coded"):
        done = _ruth("still", str(path), "--at", "1.08", "--animate", mode, "--size", "160x120",
                     "-o", str(tmp_path / f"{mode}.png"))
        assert done.returncode == 0, done.stderr
    rule, coded = pixels("rule.png"), pixels("coded.png")
    assert np.abs(rule - coded).max() > 40  # the brows moved

    bare = tmp_path / "bare.json"
    save_schedule(figure6, bare)
    done = _ruth("still", str(bare), "--at", "1", "--animate", "coded", "-o",
                 str(tmp_path / "x.png"))
    assert done.returncode == 2 and "carries no coded actions" in done.stderr
    assert not (tmp_path / "x.png").exists()
