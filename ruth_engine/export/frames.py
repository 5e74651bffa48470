"""The face over the whole speech, sampled for an exporter: frame times and parameters.

Every exporter that writes curves samples here, so all of them agree frame for frame with
``ruth render`` and ``ruth still`` (both call ``ruth_engine.animate``). The last sample sits
exactly at the end of the audio, so an exported animation lasts as long as the speech.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ruth_engine.animate.settings import Coarticulation, Jogs
from ruth_engine.animate.track import evaluate, frame_count
from ruth_engine.export.errors import ExportError
from ruth_engine.face.params import PARAMETER_NAMES
from ruth_engine.schedule.model import Schedule

Array = npt.NDArray[np.float64]

MAX_FPS = 240.0


@dataclass(frozen=True, eq=False)
class Frames:
    """Face parameters at ``times``: the frames ``i / fps`` and the end of the audio."""

    fps: float
    times: Array  # (n_frames,), seconds, increasing
    names: tuple[str, ...]  # PARAMETER_NAMES
    values: Array  # (n_frames, n_params)

    @property
    def n_frames(self) -> int:
        return int(self.times.shape[0])

    def column(self, name: str) -> Array:  # (n_frames,)
        result: Array = self.values[:, self.names.index(name)]
        return result


def check_fps(fps: float) -> float:
    if not (math.isfinite(fps) and 0.0 < fps <= MAX_FPS):
        raise ExportError(f"--fps {fps!r}: expected a frame rate above 0 and at most {MAX_FPS:g}")
    return float(fps)


def frame_times(duration: float, fps: float, *, through_end: bool = True) -> Array:
    """``i / fps`` for every frame that starts inside the audio, and ``duration`` itself."""
    times = np.arange(frame_count(duration, check_fps(fps)), dtype=np.float64) / fps
    if through_end and (len(times) == 0 or times[-1] < duration - 1e-9):
        times = np.append(times, duration)
    if len(times) == 0:
        times = np.zeros(1)
    return times


def sample(schedule: Schedule, fps: float, *, coarticulation: Coarticulation | None = None,
           jogs: Jogs | None = None, through_end: bool = True) -> Frames:
    """The schedule's face at its frames (RUTH's rules: ``ruth_engine.animate``)."""
    times = frame_times(schedule.duration, fps, through_end=through_end)
    values = evaluate(schedule, times, coarticulation=coarticulation, jogs=jogs)
    return Frames(fps=float(fps), times=times, names=PARAMETER_NAMES, values=values)


def with_measured(frames: Frames, measured: object) -> Frames:
    """Copy synthesis: the brows, smile, blink and head pose of ``frames`` replaced by a
    measurement (``ruth_engine.importers.openface.Measured``); the lips stay RUTH's."""
    from ruth_engine.importers.openface import DRIVES, Measured, at_times

    if not isinstance(measured, Measured):
        raise ExportError("--animate measured needs measured tracks (ruth import-openface)")
    values = frames.values.copy()
    for track, params in DRIVES.items():
        if track not in measured.tracks:
            continue
        v = at_times(measured, track, frames.times, centre=track.startswith("head_"))
        for p in params:
            values[:, frames.names.index(p)] = np.clip(v, 0.0, 1.0) if not p.startswith("head_") else v
    return Frames(fps=frames.fps, times=frames.times, names=frames.names, values=values)
