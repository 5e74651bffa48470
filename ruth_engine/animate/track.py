"""Schedule -> face parameters over time: every parameter of every frame at once.

The arrow "animation schedule -> face parameters(t)" of the pipeline: a pure function of the
schedule, the frame rate and the settings, deterministic (no clock; the idle gaze's saccades
are drawn from the gaze settings' seed, so the same input gives bit-identical output).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ruth_engine.animate import actions as act
from ruth_engine.animate.coarticulation import mouth, segments
from ruth_engine.animate.errors import AnimationError
from ruth_engine.animate.gaze import Gaze, default_gaze, eyes, plan
from ruth_engine.animate.settings import (HEAD_POSE, Coarticulation, Jogs,
                                          default_coarticulation, default_jogs)
from ruth_engine.face.params import (DEFORMATIONS, EXPRESSION_DEFORMATIONS, PARAMETER_NAMES,
                                     SPEECH_DEFORMATIONS, FaceParams)
from ruth_engine.schedule.model import Schedule

Array = npt.NDArray[np.float64]

# Frames evaluated together: bounds the (frames, segments, parameters) arrays of the blend.
CHUNK_FRAMES = 256

_COLUMNS = {name: i for i, name in enumerate(PARAMETER_NAMES)}


@dataclass(frozen=True, eq=False)
class FaceTrack:
    """Face parameters sampled at frame times ``t0 + i * dt``."""

    t0: float  # seconds, the time of frame 0
    dt: float  # seconds between frames (1 / fps)
    names: tuple[str, ...]  # the columns: ruth_engine.face.params.PARAMETER_NAMES
    values: Array  # (n_frames, n_params), read-only; deformations in [0, 1]

    @property
    def n_frames(self) -> int:
        return int(self.values.shape[0])

    def time(self, index: int) -> float:
        return self.t0 + index * self.dt

    def times(self) -> Array:  # (n_frames,)
        result: Array = self.t0 + np.arange(self.n_frames, dtype=np.float64) * self.dt
        return result

    def column(self, name: str) -> Array:  # (n_frames,)
        if name not in self.names:
            raise KeyError(f"no face parameter {name!r}; expected one of {', '.join(self.names)}")
        result: Array = self.values[:, self.names.index(name)]
        return result

    def frame(self, index: int) -> FaceParams:
        if not 0 <= index < self.n_frames:
            raise IndexError(f"frame {index} outside 0..{self.n_frames - 1}")
        return FaceParams(**{n: float(v) for n, v in zip(self.names, self.values[index])})


def frame_count(duration: float, fps: float) -> int:
    """ceil(duration * fps): one frame per 1/fps of audio, the last starting before its end
    (the product is rounded to 1e-9 first, so 3.0 s at 30 fps is 90 frames, not 91)."""
    return max(0, math.ceil(round(duration * fps, 9)))


def animate(schedule: Schedule, fps: float, *, coarticulation: Coarticulation | None = None,
            jogs: Jogs | None = None, gaze: Gaze | None = None) -> FaceTrack:
    """Every face parameter at every frame ``i / fps`` of the schedule's audio."""
    if not (math.isfinite(fps) and fps > 0.0):
        raise AnimationError(f"frame rate must be a positive number, not {fps!r}")
    times = np.arange(frame_count(schedule.duration, fps), dtype=np.float64) / fps
    values = evaluate(schedule, times, coarticulation=coarticulation, jogs=jogs, gaze=gaze)
    values.setflags(write=False)
    return FaceTrack(t0=0.0, dt=1.0 / fps, names=PARAMETER_NAMES, values=values)


def params_at(schedule: Schedule, t: float, *, coarticulation: Coarticulation | None = None,
              jogs: Jogs | None = None, gaze: Gaze | None = None) -> FaceParams:
    """The face at time ``t`` (seconds), for stills."""
    if not math.isfinite(t):
        raise AnimationError(f"time must be a finite number of seconds, not {t!r}")
    row = evaluate(schedule, np.array([t], dtype=np.float64), coarticulation=coarticulation,
                   jogs=jogs, gaze=gaze)[0]
    return FaceParams(**{n: float(v) for n, v in zip(PARAMETER_NAMES, row)})


def evaluate(schedule: Schedule, times: npt.ArrayLike, *,
             coarticulation: Coarticulation | None = None, jogs: Jogs | None = None,
             gaze: Gaze | None = None) -> Array:
    """Every face parameter (PARAMETER_NAMES order) at each time: (n_t, n_params)."""
    model = coarticulation or default_coarticulation()
    eye_settings = gaze or default_gaze()
    saccades = plan(schedule, eye_settings)  # drawn once for the whole schedule
    t_all = np.asarray(times, dtype=np.float64).reshape(-1)
    segs = segments(schedule.visemes, model)
    expr_goals = act.expression_goals(schedule.actions)  # (n_a, 5)
    pose_goals = act.pose_goals(schedule.actions, jogs or default_jogs())  # (n_a, 5)
    out = np.zeros((len(t_all), len(PARAMETER_NAMES)))
    speech = [_COLUMNS[n] for n in SPEECH_DEFORMATIONS]
    expression = [_COLUMNS[n] for n in EXPRESSION_DEFORMATIONS]
    head = [_COLUMNS[n] for n in HEAD_POSE]
    smile = EXPRESSION_DEFORMATIONS.index("smile")
    for lo in range(0, len(t_all), CHUNK_FRAMES):
        t = t_all[lo:lo + CHUNK_FRAMES]
        templates = act.template(t, schedule.actions)  # (n_t, n_a)
        faces = act.expressions(templates, expr_goals)
        out[lo:lo + len(t), expression] = faces
        out[lo:lo + len(t), speech] = mouth(t, segs, faces[:, smile], model)
        out[lo:lo + len(t), head] = act.pose(templates, pose_goals)
        out[lo:lo + len(t), _COLUMNS["eye_yaw"]], out[lo:lo + len(t), _COLUMNS["eye_pitch"]] = eyes(
            t, out[lo:lo + len(t), _COLUMNS["head_pitch"]], out[lo:lo + len(t), _COLUMNS["head_yaw"]],
            saccades, eye_settings)
    deform = [_COLUMNS[n] for n in DEFORMATIONS]
    out[:, deform] = np.clip(out[:, deform], 0.0, 1.0)
    return out
