"""Where the eyes look (docs/animation.md, "Gaze"): vestibulo-ocular counter-rotation against
the head, fixation shifts at phrase boundaries and small saccades, from the settings in
ruth_engine/data/gaze.toml (numpy only).

The plan of saccades is drawn once per schedule from the settings' seed (a numpy PCG64
generator, draws in a fixed order), so the same schedule and settings give bit-identical eye
movements whatever frames are asked for; ``idle = false`` leaves only the counter-rotation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ruth_engine.animate.config import known, load_layered, number, table
from ruth_engine.animate.errors import AnimationConfigError
from ruth_engine.schedule.model import Schedule

Array = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Gaze:
    idle: bool
    seed: int
    vor_gain: float
    max_yaw: float
    max_pitch: float
    avert_probability: float
    avert_yaw_sd: float
    avert_pitch: float
    avert_pitch_sd: float
    avert_min: float
    avert_max: float
    return_at: float
    interval_min: float
    interval_max: float
    amplitude_sd: float
    duration_base: float
    duration_per_degree: float
    source: str


@dataclass(frozen=True)
class Saccades:
    """A plan: at ``time[i]`` the eyes start moving to (``yaw[i]``, ``pitch[i]``), arriving
    ``duration[i]`` later. Sorted by time; before the first the eyes look at the viewer."""

    time: Array
    duration: Array
    yaw: Array
    pitch: Array


@lru_cache(maxsize=1)
def default_gaze() -> Gaze:
    return load_gaze()


def load_gaze(path: str | Path | None = None, *, idle: bool | None = None) -> Gaze:
    """The default gaze settings with the file at ``path`` (if any) laid over them; ``idle``,
    when given, overrides the file's ``gaze.idle`` (the CLI's ``--fixed-gaze``)."""
    data, source = load_layered("gaze.toml", path, "gaze")
    known(data, ("gaze", "vor", "fixation", "saccades"), "", source)
    g = table(data["gaze"], "gaze", source)
    known(g, ("idle", "seed"), "gaze", source)
    if not isinstance(g["idle"], bool):
        raise AnimationConfigError(source, "gaze.idle", f"= {g['idle']!r}; expected true or false")
    seed = g["seed"]
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise AnimationConfigError(source, "gaze.seed", f"= {seed!r}; expected a whole number >= 0")
    v = table(data["vor"], "vor", source)
    known(v, ("gain", "max_yaw", "max_pitch"), "vor", source)
    f = table(data["fixation"], "fixation", source)
    names_f = ("avert_probability", "avert_yaw_sd", "avert_pitch", "avert_pitch_sd", "avert_min",
               "avert_max", "return_at")
    known(f, names_f, "fixation", source)
    s = table(data["saccades"], "saccades", source)
    names_s = ("interval_min", "interval_max", "amplitude_sd", "duration_base",
               "duration_per_degree")
    known(s, names_s, "saccades", source)

    def num(t: dict[str, object], section: str, key: str, low: float, high: float,
            low_open: bool = False) -> float:
        return number(t.get(key), f"{section}.{key}", source, low, high, low_open)

    out = Gaze(
        idle=g["idle"] if idle is None else idle, seed=seed,
        vor_gain=num(v, "vor", "gain", 0.0, 1.5),
        max_yaw=num(v, "vor", "max_yaw", 0.0, 50.0), max_pitch=num(v, "vor", "max_pitch", 0.0, 40.0),
        avert_probability=num(f, "fixation", "avert_probability", 0.0, 1.0),
        avert_yaw_sd=num(f, "fixation", "avert_yaw_sd", 0.0, 30.0),
        avert_pitch=num(f, "fixation", "avert_pitch", -30.0, 30.0),
        avert_pitch_sd=num(f, "fixation", "avert_pitch_sd", 0.0, 30.0),
        avert_min=num(f, "fixation", "avert_min", 0.0, 30.0),
        avert_max=num(f, "fixation", "avert_max", 0.0, 40.0),
        return_at=num(f, "fixation", "return_at", 0.0, 1.0),
        interval_min=num(s, "saccades", "interval_min", 0.0, 60.0, low_open=True),
        interval_max=num(s, "saccades", "interval_max", 0.0, 60.0, low_open=True),
        amplitude_sd=num(s, "saccades", "amplitude_sd", 0.0, 10.0),
        duration_base=num(s, "saccades", "duration_base", 0.0, 0.5, low_open=True),
        duration_per_degree=num(s, "saccades", "duration_per_degree", 0.0, 0.05),
        source=source)
    if out.interval_max < out.interval_min:
        raise AnimationConfigError(source, "saccades.interval_max",
                                   f"= {out.interval_max:g}; expected at least interval_min "
                                   f"({out.interval_min:g})")
    if out.avert_max < out.avert_min:
        raise AnimationConfigError(source, "fixation.avert_max",
                                   f"= {out.avert_max:g}; expected at least avert_min "
                                   f"({out.avert_min:g})")
    return out


# Saccades are planned over at most this much of a schedule (a day); after it the eyes hold
# the viewer. A schedule file may claim any finite duration (1e308 s) and the plan is a loop.
PLAN_HORIZON_S = 24 * 3600.0


def plan(schedule: Schedule, gaze: Gaze) -> Saccades:
    """The saccades over the schedule's audio: a fixation shift at each phrase boundary (look
    away at its start, back at the viewer ``return_at`` through it) and small saccades about
    the current fixation at random intervals."""
    empty = np.zeros(0)
    if not gaze.idle or schedule.duration <= 0.0:
        return Saccades(empty, empty, empty, empty)
    rng = np.random.default_rng(gaze.seed)
    horizon = min(schedule.duration, PLAN_HORIZON_S)  # a schedule may claim any duration
    # fixation changes: (time, yaw, pitch), the viewer being (0, 0)
    shifts: list[tuple[float, float, float]] = []
    for phrase in sorted(schedule.phrases, key=lambda p: p.start):
        start = min(max(phrase.start, 0.0), horizon)  # times kept inside what is planned
        end = min(max(phrase.end, start), horizon)
        draw = rng.random()
        yaw = rng.normal(0.0, gaze.avert_yaw_sd)
        pitch = rng.normal(gaze.avert_pitch, gaze.avert_pitch_sd)
        if draw >= gaze.avert_probability:
            continue
        size = math.hypot(yaw, pitch)
        if size < 1e-9:
            yaw, size = gaze.avert_min, gaze.avert_min
        scale = min(max(size, gaze.avert_min), gaze.avert_max) / size
        shifts.append((start, yaw * scale, pitch * scale))
        shifts.append((start + gaze.return_at * (end - start), 0.0, 0.0))
    shifts.sort(key=lambda s: s[0])
    times: list[float] = []
    yaws: list[float] = []
    pitches: list[float] = []
    base = (0.0, 0.0)
    k = 0
    t = float(rng.uniform(gaze.interval_min, gaze.interval_max))
    while True:
        next_shift = shifts[k][0] if k < len(shifts) else math.inf
        if min(t, next_shift) >= horizon:
            break
        if next_shift <= t:
            base = (shifts[k][1], shifts[k][2])
            times.append(next_shift)
            yaws.append(base[0])
            pitches.append(base[1])
            k += 1
            t = next_shift + float(rng.uniform(gaze.interval_min, gaze.interval_max))
            continue
        jitter = rng.normal(0.0, gaze.amplitude_sd, 2)
        times.append(t)
        yaws.append(base[0] + float(jitter[0]))
        pitches.append(base[1] + float(jitter[1]))
        t += float(rng.uniform(gaze.interval_min, gaze.interval_max))
    to_yaw, to_pitch = np.array(yaws), np.array(pitches)
    amplitude = np.hypot(np.diff(to_yaw, prepend=0.0), np.diff(to_pitch, prepend=0.0))
    duration = gaze.duration_base + gaze.duration_per_degree * amplitude
    return Saccades(np.array(times), duration, to_yaw, to_pitch)


def idle_gaze(times: Array, saccades: Saccades) -> tuple[Array, Array]:
    """Eye yaw and pitch (n_t,) each from a plan: each saccade a smooth step (minimum-jerk
    profile) from the previous fixation to its own."""
    n = len(saccades.time)
    if n == 0:
        return np.zeros(len(times)), np.zeros(len(times))
    i = np.searchsorted(saccades.time, times, side="right") - 1  # the last saccade begun
    started = i >= 0
    j = np.maximum(i, 0)
    u = np.clip((times - saccades.time[j]) / saccades.duration[j], 0.0, 1.0)
    s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u)
    prev_yaw = np.r_[0.0, saccades.yaw][j]
    prev_pitch = np.r_[0.0, saccades.pitch][j]
    yaw = np.where(started, prev_yaw + s * (saccades.yaw[j] - prev_yaw), 0.0)
    pitch = np.where(started, prev_pitch + s * (saccades.pitch[j] - prev_pitch), 0.0)
    return yaw, pitch


def eyes(times: Array, head_pitch: Array, head_yaw: Array, saccades: Saccades, gaze: Gaze
         ) -> tuple[Array, Array]:
    """Eye yaw and pitch (n_t,): the idle gaze plus the counter-rotation against the head
    (a nod down turns the eyes up, a turn to the left turns them right), clipped to the
    eyes' range."""
    yaw, pitch = idle_gaze(times, saccades)
    yaw = np.clip(yaw - gaze.vor_gain * head_yaw, -gaze.max_yaw, gaze.max_yaw)
    pitch = np.clip(pitch + gaze.vor_gain * head_pitch, -gaze.max_pitch, gaze.max_pitch)
    return yaw, pitch
