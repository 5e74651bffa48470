"""Pitch and intensity tracks of recordings: values, and the JSON round trip."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from ruth_engine.audio import read_audio
from ruth_engine.pitch import (Track, TrackError, intensity_track, load_tracks, pitch_track,
                               save_tracks, tracks_to_json)

DATA = Path(__file__).resolve().parent.parent / "fixtures" / "recordings"


def test_pitch_of_a_tone_and_silence_is_unvoiced() -> None:
    rate = 16000
    t = np.arange(rate) / rate
    samples = np.concatenate([0.5 * np.sin(2 * np.pi * 150.0 * t), np.zeros(rate)]).astype(np.float32)
    pitch = pitch_track(samples, rate)
    times, values = pitch.times(), np.array(pitch.values)
    assert pitch.unit == "Hz" and pitch.dt == 0.01
    assert np.allclose(values[(times > 0.1) & (times < 0.9)], 150.0, atol=1.0)
    assert np.all(values[times > 1.1] == 0.0)
    loudness = intensity_track(samples, rate)
    assert loudness.unit == "dB" and len(loudness.values) > 100


def test_tracks_of_a_real_recording_round_trip(tmp_path: Path) -> None:
    samples, rate = read_audio(DATA / "mary.wav")
    tracks = {"pitch": pitch_track(samples, rate), "intensity": intensity_track(samples, rate)}
    voiced = [v for v in tracks["pitch"].values if v > 0]
    assert len(voiced) > 50 and 80 < float(np.median(voiced)) < 400
    save_tracks(tracks, tmp_path / "tracks.json")
    assert load_tracks(tmp_path / "tracks.json") == tracks


@settings(max_examples=50, deadline=None)
@given(st.floats(0, 10), st.floats(0.001, 0.1),
       st.lists(st.floats(-1000, 1000).map(lambda v: round(v, 3)), max_size=50))
def test_any_track_reads_back_equal(t0: float, dt: float, values: list[float]) -> None:
    import json
    import tempfile

    track = Track(t0, dt, tuple(values), "Hz")
    with tempfile.TemporaryDirectory() as tmp:
        save_tracks({"pitch": track}, Path(tmp) / "t.json")
        assert load_tracks(Path(tmp) / "t.json") == {"pitch": track}
    assert json.loads(tracks_to_json({"pitch": track}))["tracks"]["pitch"]["t0"] == t0


def test_bad_tracks_files_are_clear_errors(tmp_path: Path) -> None:
    (tmp_path / "a.json").write_text('{"format": "ruth-schedule"}')
    with pytest.raises(TrackError, match=r"a\.json: not a RUTH tracks file"):
        load_tracks(tmp_path / "a.json")
    (tmp_path / "b.json").write_text('{"format": "ruth-tracks", "version": 1, '
                                     '"tracks": {"pitch": {"t0": 0}}}')
    with pytest.raises(TrackError, match=r"tracks\.pitch: expected t0, dt, unit and values"):
        load_tracks(tmp_path / "b.json")
