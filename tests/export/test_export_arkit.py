"""The Live Link Face CSV: Epic's columns, one row per frame, and the 52 ARKit curves moving
where the speech and the actions are (jawOpen on open vowels, browDown at the frown baton's
peak, eyeBlink at the blink), from the one documented mapping table."""

from __future__ import annotations

import csv
import io

import numpy as np
import pytest

from ruth_engine.export.arkit import ARKIT_NAMES, MAPPING, POSE_COLUMNS, export_arkit, timecode
from ruth_engine.export.frames import sample
from ruth_engine.face.params import PARAMETER_NAMES
from ruth_engine.schedule.model import Schedule

FPS = 60.0


@pytest.fixture(scope="module")
def table(schedule: Schedule) -> tuple[list[str], np.ndarray]:
    text = export_arkit(sample(schedule, FPS, through_end=False)).decode("utf-8")
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], np.array([[float(v) for v in r[2:]] for r in rows[1:]])


def column(table: tuple[list[str], np.ndarray], name: str) -> np.ndarray:
    header, values = table
    result: np.ndarray = values[:, header.index(name[0].upper() + name[1:]) - 2]
    return result


def at(schedule: Schedule, t: float) -> int:
    return int(round(t * FPS))


def test_columns_are_live_link_faces(table: tuple[list[str], np.ndarray], schedule: Schedule) -> None:
    header, values = table
    assert header[:2] == ["Timecode", "BlendShapeCount"]
    assert len(ARKIT_NAMES) == 52 and len(set(ARKIT_NAMES)) == 52
    assert header[2:54] == [n[0].upper() + n[1:] for n in ARKIT_NAMES]
    assert header[2:5] == ["EyeBlinkLeft", "EyeLookDownLeft", "EyeLookInLeft"]
    assert header[16:20] == ["JawForward", "JawLeft", "JawRight", "JawOpen"]
    assert header[54:] == list(POSE_COLUMNS)
    assert len(values) == int(np.ceil(schedule.duration * FPS))
    assert ((values[:, :52] >= 0) & (values[:, :52] <= 1)).all()


def test_mapping_names_only_arkit_shapes_and_ruth_parameters() -> None:
    assert set(MAPPING) <= set(ARKIT_NAMES)
    assert all(p in PARAMETER_NAMES for terms in MAPPING.values() for p, _ in terms)


def test_jaw_open_on_open_vowels(table: tuple[list[str], np.ndarray], schedule: Schedule) -> None:
    jaw = column(table, "jawOpen")
    open_vowels = [v for v in schedule.visemes if v.viseme == "aa"]
    closed = [v for v in schedule.visemes if v.viseme == "PP"]
    assert open_vowels and closed
    for v in open_vowels:
        assert jaw[at(schedule, (v.start + v.end) / 2)] > 0.3, v
    for v in closed:
        assert jaw[at(schedule, (v.start + v.end) / 2 - 0.03)] < 0.1, v  # the mouth leads by 30 ms


def test_brow_down_at_the_frown_batons_peak(table: tuple[list[str], np.ndarray], schedule: Schedule) -> None:
    frown = next(a for a in schedule.actions if a.label == "4*")
    down = column(table, "browDownLeft")
    peak = at(schedule, (frown.peak_start + frown.peak_end) / 2)
    assert down[peak] == pytest.approx(frown.intensity, abs=0.02)
    assert down[at(schedule, frown.start) - 3] == 0.0 and down[at(schedule, frown.end) + 3] == 0.0
    assert np.array_equal(down, column(table, "browDownRight"))
    raise_ = next(a for a in schedule.actions if a.label == "1+2*")
    assert column(table, "browInnerUp")[at(schedule, raise_.peak_start)] > 0.8
    assert column(table, "browInnerUp")[peak] == 0.0


def test_eye_blink_at_the_blink(table: tuple[list[str], np.ndarray], schedule: Schedule) -> None:
    blink = next(a for a in schedule.actions if a.channel == "blink")
    for side in ("eyeBlinkLeft", "eyeBlinkRight"):
        curve = column(table, side)
        assert curve[at(schedule, (blink.peak_start + blink.peak_end) / 2)] > 0.95
        assert curve[at(schedule, blink.start) - 2] == 0.0
        assert (curve > 0.5).sum() < 0.3 * FPS  # a blink, not a closed eye


def test_head_pitch_follows_the_nod_in_radians(table: tuple[list[str], np.ndarray], schedule: Schedule) -> None:
    header, values = table
    pitch = values[:, header.index("HeadPitch") - 2]
    nod = next(a for a in schedule.actions if a.label == "D")
    mid = at(schedule, (nod.peak_start + nod.peak_end) / 2)
    assert 0.1 < pitch[mid] < 0.2  # 8 degrees down, with a TL* baton's 0.6 share riding on it


def test_timecode_counts_frames_within_the_second() -> None:
    assert timecode(0.0, 30) == "00:00:00:00.000"
    assert timecode(1.5, 30) == "00:00:01:15.000"
    assert timecode(3725.1, 30) == "01:02:05:03.000"
