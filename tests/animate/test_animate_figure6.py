"""The paper's Figure 6 through the real Festival, animated at 30 fps: brows raised across
"than any similar object", nods on "similar" (down) and "ever" (up), the lips closing for
m and b, the lower lip tucked for f and v, the tongue out for th."""

from __future__ import annotations

import shutil
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

from ruth_engine.animate import FaceTrack, animate
from ruth_engine.markup.reader import parse_markup
from ruth_engine.schedule.derive import derive_schedule
from ruth_engine.schedule.model import Schedule, Word
from ruth_engine.speech.synthesize import synthesize

if shutil.which("festival") is None:
    pytest.skip("Festival is not installed (`make setup` installs it)", allow_module_level=True)

pytestmark = pytest.mark.festival

FIGURE6 = Path(__file__).resolve().parents[2] / "examples" / "figure6.ruth"
FPS = 30.0
LEAD = 0.03


@lru_cache(maxsize=None)
def figure6() -> tuple[Schedule, FaceTrack]:
    markup = parse_markup(FIGURE6.read_text("utf-8"))
    speech = synthesize(markup)
    schedule = derive_schedule(markup, speech.utterance, "speech.wav", voice=speech.voice)
    return schedule, animate(schedule, FPS)


def word(schedule: Schedule, text: str) -> Word:
    return next(w for w in schedule.words if w.text == text)


def during(track: FaceTrack, start: float, end: float) -> np.ndarray:
    t = track.times()
    mask: np.ndarray = (t >= start) & (t <= end)
    return mask


def test_one_frame_per_thirtieth_of_a_second() -> None:
    schedule, track = figure6()
    assert track.n_frames == int(np.ceil(round(schedule.duration * FPS, 9)))
    assert track.dt == pytest.approx(1 / FPS)


def test_brows_raised_across_than_any_similar_object() -> None:
    schedule, track = figure6()
    brow = next(a for a in schedule.actions if a.channel == "brow")
    for name in ("brow_inner", "brow_outer"):
        v = track.column(name)
        for text in ("than", "any", "similar", "object"):
            w = word(schedule, text)
            assert np.all(v[during(track, w.start + 0.02, w.end - 0.02)] > 0.05), (name, text)
        assert v[during(track, brow.peak_start, brow.peak_end)] == pytest.approx(brow.intensity)
        for text in ("far", "ever", "discovered"):
            w = word(schedule, text)
            assert np.all(v[during(track, w.start, w.end)] == 0.0), (name, text)


def test_nods_down_on_similar_and_up_on_ever() -> None:
    schedule, track = figure6()
    pitch = track.column("head_pitch")
    similar, ever = word(schedule, "similar"), word(schedule, "ever")
    assert np.max(pitch[during(track, similar.start, similar.end)]) > 2.5  # + is down
    assert np.min(pitch[during(track, ever.start, ever.end)]) < -2.5
    obj = word(schedule, "object")  # between the nods the head is back at rest
    assert np.any(pitch[during(track, obj.start, obj.end)] == 0.0)


def test_tr_tilts_the_head_over_far_greater() -> None:
    schedule, track = figure6()
    far, greater = word(schedule, "far"), word(schedule, "greater")
    span = during(track, far.end, greater.start + 0.1)
    assert np.all(track.column("head_roll")[span] > 4.0)
    assert np.all(track.column("head_pitch")[span] > 2.0)


def frames_of(schedule: Schedule, track: FaceTrack, phones: set[str]) -> list[np.ndarray]:
    """For each phone of the set, the frames within 30 ms of its (led) centre."""
    out = []
    for p in schedule.phones:
        if p.phone in phones:
            centre = 0.5 * (p.start + p.end) - LEAD
            out.append(during(track, centre - 0.03, centre + 0.03))
    assert out
    return out


def test_lips_close_for_m_and_b() -> None:
    schedule, track = figure6()
    jaw, corners = track.column("jaw"), track.column("lower_corners")
    for frames in frames_of(schedule, track, {"m", "b", "p"}):
        assert np.min(jaw[frames]) <= 0.02 + 1e-9
        assert np.max(corners[frames]) >= 0.35 - 1e-9


def test_lower_lip_tucked_for_f_and_v() -> None:
    schedule, track = figure6()
    for frames in frames_of(schedule, track, {"f", "v"}):
        assert np.max(track.column("tuck_lower")[frames]) >= 0.75


def test_tongue_out_for_th() -> None:
    schedule, track = figure6()
    for frames in frames_of(schedule, track, {"th", "dh"}):
        assert np.max(track.column("tongue_out")[frames]) >= 0.5
