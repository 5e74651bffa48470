"""Pitch (F0) and intensity of a recording through Praat (parselmouth), as sampled tracks.

A track is (t0, dt, values): frame i is at ``t0 + i * dt`` seconds. Pitch is in Hz with 0
for unvoiced frames (Praat's autocorrelation method, ``To Pitch (ac)``); intensity in dB.
Tracks are saved beside a schedule as one JSON file (``tracks.json``) and read back equal.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from ruth_engine.errors import RuthError
from ruth_engine.fileio import atomic_write_text

FORMAT, VERSION = "ruth-tracks", 1
TRACKS_NAME = "tracks.json"
DECIMALS = 3  # values are kept rounded, so a saved track reads back equal


class TrackError(RuthError):
    """A tracks file that cannot be read."""


@dataclass(frozen=True)
class Track:
    t0: float  # time of the first frame, seconds
    dt: float  # frame step, seconds
    values: tuple[float, ...]  # (n_frames,)
    unit: str  # "Hz" or "dB"

    def times(self) -> npt.NDArray[np.float64]:
        """(n_frames,) frame times in seconds."""
        return np.asarray(self.t0 + self.dt * np.arange(len(self.values)), dtype=np.float64)


def _track(times: npt.NDArray[np.float64], values: npt.NDArray[np.float64], dt: float,
           unit: str) -> Track:
    clean = np.where(np.isfinite(values), values, 0.0)
    t0 = float(times[0]) if len(times) else 0.0
    return Track(round(t0, 9), dt, tuple(round(float(v), DECIMALS) for v in clean), unit)


def pitch_track(samples: npt.NDArray[np.float32], rate: int, time_step: float = 0.01,
                floor_hz: float = 75.0, ceiling_hz: float = 500.0) -> Track:
    """F0 of samples (n,) mono, in Hz, 0 where unvoiced."""
    import parselmouth

    sound = parselmouth.Sound(samples.astype(np.float64), sampling_frequency=rate)
    pitch = sound.to_pitch_ac(time_step=time_step, pitch_floor=floor_hz,
                              pitch_ceiling=ceiling_hz)
    return _track(np.asarray(pitch.xs()), np.asarray(pitch.selected_array["frequency"]),
                  time_step, "Hz")


def intensity_track(samples: npt.NDArray[np.float32], rate: int, time_step: float = 0.01,
                    minimum_pitch_hz: float = 75.0) -> Track:
    """Intensity of samples (n,) mono, in dB (Praat's ``To Intensity``)."""
    import parselmouth

    sound = parselmouth.Sound(samples.astype(np.float64), sampling_frequency=rate)
    if sound.duration < 6.4 / minimum_pitch_hz:  # Praat needs a few periods of the floor
        return Track(0.0, time_step, (), "dB")
    intensity = sound.to_intensity(minimum_pitch=minimum_pitch_hz, time_step=time_step)
    return _track(np.asarray(intensity.xs()), np.asarray(intensity.values[0]), time_step, "dB")


def tracks_to_json(tracks: Mapping[str, Track]) -> str:
    body = {name: {"t0": t.t0, "dt": t.dt, "unit": t.unit, "values": list(t.values)}
            for name, t in tracks.items()}
    return json.dumps({"format": FORMAT, "version": VERSION, "tracks": body}) + "\n"


def save_tracks(tracks: Mapping[str, Track], path: str | Path) -> None:
    atomic_write_text(path, tracks_to_json(tracks))


def load_tracks(path: str | Path) -> dict[str, Track]:
    try:
        data = json.loads(Path(path).read_text("utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise TrackError(f"{path}: cannot read the tracks ({exc})") from exc
    if not isinstance(data, dict) or data.get("format") != FORMAT or data.get("version") != VERSION:
        raise TrackError(f"{path}: not a RUTH tracks file (expected \"format\": \"{FORMAT}\", "
                         f"\"version\": {VERSION})")
    tracks = data.get("tracks")
    if not isinstance(tracks, dict):
        raise TrackError(f"{path}: \"tracks\" must be an object")
    return {str(name): _read_track(raw, f"{path}: tracks.{name}") for name, raw in tracks.items()}


def _read_track(raw: Any, where: str) -> Track:
    try:
        values = tuple(float(v) for v in raw["values"])
        track = Track(float(raw["t0"]), float(raw["dt"]), values, str(raw["unit"]))
    except (KeyError, TypeError, ValueError) as exc:
        raise TrackError(f"{where}: expected t0, dt, unit and values ({exc})") from exc
    if not all(math.isfinite(v) for v in (track.t0, track.dt, *track.values)) or track.dt <= 0:
        raise TrackError(f"{where}: times and values must be finite and dt positive")
    return track
