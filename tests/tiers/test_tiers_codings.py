"""Random codings (the ruth-coding tiers with the full ToBI inventory and tiers of the
coder's own) survive save, load, export and import unchanged (issue 8): TextGrid exactly,
EAF to the millisecond, TextGrid -> EAF -> TextGrid, the schedule's coded actions; and
what consumes them reads them: Praat the TextGrids, pympi and ELAN's schema the EAFs."""

from __future__ import annotations

from pathlib import Path

import parselmouth
import pympi
import xmlschema
from hypothesis import HealthCheck, given, settings
from parselmouth.praat import call
from tiers_strategies import codings

from ruth_engine.schedule.coded import coded_actions
from ruth_engine.schedule.io import schedule_from_json, schedule_to_json
from ruth_engine.schedule.model import Schedule
from ruth_engine.tiers.convert import read_coding
from ruth_engine.tiers.eaf import eaf_text, parse_eaf, save_eaf
from ruth_engine.tiers.keep import coded_export
from ruth_engine.tiers.model import IntervalTier, TierSet
from ruth_engine.tiers.textgrid import parse_textgrid, save_textgrid, textgrid_text

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = xmlschema.XMLSchema(str(ROOT / "tests" / "fixtures" / "schemas" / "EAFv3.0.xsd"))
SLOW = settings(max_examples=20, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])


@settings(max_examples=150, deadline=None)
@given(codings())
def test_textgrid_keeps_every_time_to_the_sample_and_every_label(coding: TierSet) -> None:
    assert parse_textgrid(textgrid_text(coding)) == coding
    assert coded_export(coding) == coding  # an export writes the coding as it is


@settings(max_examples=150, deadline=None)
@given(codings(ms_grid=True))
def test_eaf_and_textgrid_eaf_textgrid_keep_everything_to_the_millisecond(coding: TierSet) -> None:
    via_eaf = parse_eaf(eaf_text(coding).encode("utf-8"))
    assert via_eaf == coding
    assert parse_textgrid(textgrid_text(via_eaf)) == coding
    assert parse_eaf(eaf_text(parse_textgrid(textgrid_text(coding))).encode()) == coding


@settings(max_examples=100, deadline=None)
@given(codings())
def test_every_label_opens_and_the_coded_actions_ride_in_the_schedule_exactly(
        coding: TierSet) -> None:
    words = coding.interval_tier("words")
    if words is not None and words.items:
        read_coding(coding)  # never refuses a label
    schedule = Schedule("a.wav", coding.xmax, (), (), (), (), (), (), (),
                        coded=coded_actions(coding))
    assert schedule_from_json(schedule_to_json(schedule)).coded == schedule.coded
    brow = coding.interval_tier("brow")
    assert brow is not None
    assert [(a.start, a.end, a.label) for a in schedule.coded if a.tier == "brow"] == \
        [(i.start, i.end, i.label) for i in brow.items]


@SLOW
@given(codings())
def test_praat_reads_the_textgrids(tmp_path: Path, coding: TierSet) -> None:
    path = tmp_path / "c.TextGrid"
    save_textgrid(coding, path)
    grid = parselmouth.read(str(path))
    for n, tier in enumerate(coding.tiers, 1):
        assert call(grid, "Get tier name", n) == tier.name
        if isinstance(tier, IntervalTier):
            labels = [call(grid, "Get label of interval", n, i)
                      for i in range(1, int(call(grid, "Get number of intervals", n)) + 1)]
            assert [x for x in labels if x.strip()] == [i.label for i in tier.items]
            starts = [call(grid, "Get start time of interval", n, i)
                      for i in range(1, len(labels) + 1) if labels[i - 1].strip()]
            assert starts == [i.start for i in tier.items]
        else:
            assert [call(grid, "Get time of point", n, i)
                    for i in range(1, len(tier.items) + 1)] == [p.time for p in tier.items]


@SLOW
@given(codings(ms_grid=True))
def test_pympi_and_elans_schema_read_the_eafs(tmp_path: Path, coding: TierSet) -> None:
    path = tmp_path / "c.eaf"
    save_eaf(coding, path, media=tmp_path / "c.wav", video=tmp_path / "c.mp4")
    assert [str(e) for e in SCHEMA.iter_errors(str(path))][:1] == []
    eaf = pympi.Elan.Eaf(str(path))
    assert list(eaf.get_tier_names()) == list(coding.names)
    for tier in coding.tiers:
        if isinstance(tier, IntervalTier):
            assert eaf.get_annotation_data_for_tier(tier.name) == [
                (round(i.start * 1000), round(i.end * 1000), i.label) for i in tier.items]
    assert len(eaf.media_descriptors) == 2
