"""Rhubarb mouth cues: A-H and X only, tiling the speech without gaps, A on every p, b, m."""

from __future__ import annotations

import json
from dataclasses import replace

import pytest

from ruth_engine.export.errors import ExportError
from ruth_engine.export.mouth_cues import export_json, export_tsv, mouth_cues
from ruth_engine.schedule.model import Schedule, Viseme


def test_json_covers_the_speech_without_gaps(schedule: Schedule) -> None:
    doc = json.loads(export_json(schedule))
    assert doc["metadata"] == {"soundFile": "speech.wav", "duration": round(schedule.duration, 3)}
    cues = doc["mouthCues"]
    assert cues[0]["start"] == 0.0 and cues[-1]["end"] == round(schedule.duration, 3)
    for a, b in zip(cues, cues[1:]):
        assert a["end"] == b["start"]
        assert a["value"] != b["value"] or a["value"] == "A"
    assert {c["value"] for c in cues} <= set("ABCDEFGHX")
    assert all(c["end"] > c["start"] for c in cues)


def test_every_bilabial_closes(schedule: Schedule) -> None:
    cues = mouth_cues(schedule)
    bilabials = [p for p in schedule.phones if p.phone in ("p", "b", "m")]
    assert len(bilabials) >= 6  # made, big, mistake, but, maybe, papa
    for p in bilabials:
        mid = (p.start + p.end) / 2
        cue = next(c for c in cues if c.start <= mid < c.end)
        assert cue.value == "A", (p, cue)
    assert sum(c.value == "A" for c in cues) == len(bilabials)


def test_shapes_follow_the_visemes(schedule: Schedule) -> None:
    by_time = {round((c.start + c.end) / 2, 6): c.value for c in mouth_cues(schedule)}
    assert "X" in by_time.values() and "D" in by_time.values()
    pause = next(v for v in schedule.visemes if v.viseme == "sil")
    cue = next(c for c in mouth_cues(schedule) if c.start <= pause.start < c.end)
    assert cue.value == "X"


def test_tsv_has_a_start_per_cue_and_the_end(schedule: Schedule) -> None:
    lines = export_tsv(schedule).decode().splitlines()
    cues = mouth_cues(schedule)
    assert len(lines) == len(cues) + 1
    assert lines[0] == "0.000\tX" and lines[-1] == f"{schedule.duration:.3f}\tX"
    assert all(len(line.split("\t")) == 2 for line in lines)


def test_an_unknown_viseme_is_refused(schedule: Schedule) -> None:
    bad = replace(schedule, visemes=(Viseme("QQ", "q", 0.0, 0.1),))
    with pytest.raises(ExportError, match="viseme 'QQ' has no Rhubarb mouth shape; expected one of sil"):
        mouth_cues(bad)
