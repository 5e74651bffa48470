"""Counting playback's frames (dropped video frames, the time between frames) and the
sampled face used while playing, against the exact one. No Qt."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from ruth_engine.animate.track import params_at
from ruth_engine.face.params import PARAMETER_NAMES
from workbench.framestats import MAX_AHEAD_S, FrameStats, Latency
from workbench.sampledfaces import SampledFaces
from workbench_fakes import golden_schedule

SCHEDULE = golden_schedule()


def test_every_video_frame_shown_drops_none() -> None:
    stats = FrameStats(30.0)
    for i in range(60):  # 60 frames/s of media time, 30 video frames a second
        stats.presented(i / 60, i / 60)
    assert (stats.shown, stats.dropped) == (60, 0)
    assert stats.percentile_interval(99) == pytest.approx(1 / 60)


def test_a_stall_drops_the_video_frames_it_skipped() -> None:
    stats = FrameStats(30.0)
    for t in (0.0, 1 / 30, 2 / 30, 6 / 30, 7 / 30):  # 3, 4 and 5 never shown
        stats.presented(t + 0.001, t)
    assert stats.dropped == 3
    assert stats.percentile_interval(100) == pytest.approx(4 / 30)
    assert stats.percentile_interval(0) == pytest.approx(1 / 30)


def test_a_loop_wrapping_back_is_not_a_drop() -> None:
    stats = FrameStats(30.0)
    for k, t in enumerate((1.9, 1.94, 1.98, 1.0, 1.034, 1.067)):
        stats.presented(t, k / 30)
    assert stats.dropped == 0
    stats.reset()
    assert (stats.shown, stats.dropped, stats.intervals) == (0, 0, [])


def test_sampled_faces_are_exact_at_their_samples() -> None:
    faces = SampledFaces(rate_hz=240.0)
    for k in (0, 37, 240, 700, 1000):
        t = k / 240
        got = faces.face_at(("a",), lambda: SCHEDULE, t)
        want = params_at(SCHEDULE, t)
        for name in PARAMETER_NAMES:
            assert getattr(got, name) == pytest.approx(getattr(want, name), abs=1e-9), (t, name)


@settings(max_examples=60, deadline=None)
@given(st.floats(min_value=0.0, max_value=SCHEDULE.duration))
def test_sampled_faces_are_close_to_the_exact_face_anywhere(t: float) -> None:
    got = SampledFaces().face_at(("a",), lambda: SCHEDULE, t)
    want = params_at(SCHEDULE, t)
    for name in PARAMETER_NAMES:  # a saccade jumps within a few ms: the eyes may lag more
        gap = abs(getattr(got, name) - getattr(want, name))
        assert gap < (0.06 if name.startswith("eye_") else 0.015), (t, name, gap)


def test_the_samples_are_kept_while_the_inputs_are_the_same_and_made_anew_after() -> None:
    faces = SampledFaces(rate_hz=240.0, chunk_s=0.5)
    key = (object(),)
    for t in np.linspace(0.0, 0.45, 30):
        faces.face_at(key, lambda: SCHEDULE, float(t))
    assert faces.chunks_evaluated == 1  # one chunk of 0.5 s, evaluated once
    faces.face_at(key, lambda: SCHEDULE, 1.2)
    assert faces.chunks_evaluated == 2
    neutral = faces.face_at((object(),), lambda: None, 1.2)  # the inputs changed: no schedule
    assert neutral.jaw == 0.0 and faces.chunks_evaluated == 2


def test_frames_are_asked_for_as_far_ahead_as_painting_them_takes() -> None:
    latency = Latency()
    for k in range(60):  # each frame painted 40 ms of the clock after it was asked for
        latency.painted(k * 0.01, k * 0.01 + 0.04)
    assert latency.seconds == pytest.approx(0.04, abs=1e-3)  # the whole of it, not a part
    latency.painted(4.2, 0.01)  # across a loop's wrap: no measure of anything
    latency.painted(1.0, 1.0 + 3.0)  # a stall
    assert latency.seconds == pytest.approx(0.04, abs=1e-3)
    for k in range(60):
        latency.painted(0.0, 0.3)
    assert latency.seconds == MAX_AHEAD_S
