"""Lip coarticulation by dominance (Cohen and Massaro 1993), vectorised over frames and
segments, then hard constraints (docs/animation.md).

A segment's dominance for a deformation is ``alpha * exp(-theta * tau**c)``, where ``tau`` is
how far the time lies outside the segment's plateau (0 inside it); each frame's mouth is the
dominance-weighted average of the segment goals. Weights are computed in the log domain and
normalised by the largest, so nothing underflows, and every result is a convex combination of
goals (hence in [0, 1]).

The mouth at rest (all goals 0) takes part everywhere with the tiny dominance exp(REST_LOG):
it decides nothing near speech (a segment's dominance is at least 0.05 inside it), but far
from every segment, where all dominances have decayed below it, the mouth relaxes to rest
instead of the blend being 0/0. A segment whose time falloff is below -CUTOFF_LOG is left out
(exactly, frame by frame), which changes a frame by under exp(REST_LOG - CUTOFF_LOG) = 2e-9:
so only segments near a batch of frames need evaluating, and the result does not depend on
how the frames are batched.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ruth_engine.animate.errors import AnimationError
from ruth_engine.animate.settings import Coarticulation, Constraint, SmileBlend
from ruth_engine.face.params import SPEECH_DEFORMATIONS
from ruth_engine.schedule.model import Viseme

Array = npt.NDArray[np.float64]

REST_LOG = -40.0  # log dominance of the mouth at rest
CUTOFF_LOG = 60.0  # a segment takes no part where its falloff -theta * tau**c < -CUTOFF_LOG


@dataclass(frozen=True)
class Segments:
    """The schedule's visemes as arrays, moved earlier by their lead; sorted by centre."""

    classes: tuple[str, ...]  # (n_seg,) viseme class of each segment
    start: Array  # (n_seg,) led start, seconds
    end: Array  # (n_seg,) led end
    lead: Array  # (n_seg,) how much earlier than the audio (start + lead is the audio's start)
    half: Array  # (n_seg,) half-width of the full-dominance plateau
    theta_a: Array  # (n_seg,) anticipatory rate, 1/s
    theta_c: Array  # (n_seg,) carry-over rate, 1/s
    c: Array  # (n_seg,)
    log_alpha: Array  # (n_seg, 10)
    goals: Array  # (n_seg, 10)
    reach: float  # seconds: no segment takes part further than this from its centre

    @property
    def centre(self) -> Array:  # (n_seg,)
        return 0.5 * (self.start + self.end)


def segments(visemes: Sequence[Viseme], model: Coarticulation) -> Segments:
    for v in visemes:
        if v.viseme not in model.visemes:
            raise AnimationError(f"viseme {v.viseme!r} at {v.start:.3f} s has no coarticulation "
                                 f"settings; expected one of {', '.join(model.visemes)}")
    ms = [model.visemes[v.viseme] for v in visemes]
    lead = np.array([m.lead for m in ms], dtype=np.float64)
    start = np.array([v.start for v in visemes], dtype=np.float64) - lead
    end = np.array([v.end for v in visemes], dtype=np.float64) - lead
    order = np.argsort(start + end, kind="stable")  # by led centre, as _window needs
    theta_a = np.array([m.theta_anticipatory for m in ms], dtype=np.float64)[order]
    theta_c = np.array([m.theta_carryover for m in ms], dtype=np.float64)[order]
    c = np.array([m.c for m in ms], dtype=np.float64)[order]
    start, end = start[order], end[order]
    half = 0.5 * model.plateau * (end - start)
    n = len(SPEECH_DEFORMATIONS)
    slowest = np.minimum(theta_a, theta_c)
    reach = float(np.max(half + (CUTOFF_LOG / slowest) ** (1.0 / c))) if ms else 0.0
    return Segments(
        classes=tuple(visemes[i].viseme for i in order), start=start, end=end, lead=lead[order],
        half=half,
        theta_a=theta_a, theta_c=theta_c, c=c,
        log_alpha=np.log(np.array([m.alpha for m in ms], dtype=np.float64).reshape(-1, n)[order]),
        goals=np.array([m.goals for m in ms], dtype=np.float64).reshape(-1, n)[order],
        reach=reach)


def log_falloff(times: Array, centre: Array, half: Array, theta_a: Array, theta_c: Array,
                c: Array) -> Array:
    """``-theta * tau**c`` for every time (n_t,) and segment (n_seg,): (n_t, n_seg)."""
    d = times[:, None] - centre[None, :]
    tau = np.maximum(np.abs(d) - half[None, :], 0.0)
    theta = np.where(d < 0.0, theta_a[None, :], theta_c[None, :])
    result: Array = -theta * tau ** c[None, :]
    return result


def dominance(times: npt.ArrayLike, start: float, end: float, alpha: float,
              theta_anticipatory: float, theta_carryover: float, c: float = 1.0,
              plateau: float = 1.0) -> Array:
    """One segment's dominance function ``D(t)`` at ``times``: (n_t,)."""
    t = np.atleast_1d(np.asarray(times, dtype=np.float64))
    arr = np.array
    falloff = log_falloff(t, arr([0.5 * (start + end)]), arr([0.5 * plateau * (end - start)]),
                          arr([theta_anticipatory]), arr([theta_carryover]), arr([c]))
    result: Array = alpha * np.exp(falloff[:, 0])
    return result


def mouth(times: Array, segs: Segments, smile: Array, model: Coarticulation) -> Array:
    """The ten speech deformations at ``times`` (n_t,), given the smile's value there (n_t,):
    (n_t, 10)."""
    if times.size == 0:
        return np.zeros((0, len(SPEECH_DEFORMATIONS)))
    pick = _window(segs, float(times.min()), float(times.max()))
    blended = blend(times, segs, pick, smile, model.smile)
    for constraint in model.constraints:
        blended = constrain(blended, times, segs, pick, constraint)
    return blended


def _window(segs: Segments, t_min: float, t_max: float) -> slice:
    centre = segs.centre
    lo = int(np.searchsorted(centre, t_min - segs.reach, side="left"))
    hi = int(np.searchsorted(centre, t_max + segs.reach, side="right"))
    return slice(lo, hi)


def blend(times: Array, segs: Segments, pick: slice, smile: Array, blend_smile: SmileBlend
          ) -> Array:
    """``F_p(t) = sum_s D_sp T_sp / sum_s D_sp`` over the picked segments, the smile and the
    rest."""
    n_t, n = len(times), len(SPEECH_DEFORMATIONS)
    falloff = log_falloff(times, segs.centre[pick], segs.half[pick], segs.theta_a[pick],
                          segs.theta_c[pick], segs.c[pick])
    falloff = np.where(falloff < -CUTOFF_LOG, -np.inf, falloff)
    log_d = [falloff[:, :, None] + segs.log_alpha[pick][None, :, :],  # (n_t, n_seg, 10)
             np.full((n_t, 1, n), REST_LOG)]
    goals = [np.broadcast_to(segs.goals[pick][None, :, :], log_d[0].shape), np.zeros((1, 1, n))]
    if blend_smile.goals and blend_smile.alpha > 0.0:
        log_s, goal_s = _smile_dominance(smile, blend_smile)
        log_d.append(log_s[:, None, :])
        goals.append(goal_s[:, None, :])
    logs = np.concatenate(log_d, axis=1)
    all_goals = np.concatenate([np.broadcast_to(g, (n_t, g.shape[1], n)) for g in goals], axis=1)
    w = np.exp(logs - np.max(logs, axis=1, keepdims=True))  # the largest weight is 1
    out: Array = np.sum(w * all_goals, axis=1) / np.sum(w, axis=1)
    return out


def _smile_dominance(smile: Array, blend_smile: SmileBlend) -> tuple[Array, Array]:
    """(log dominance (n_t, 10), goals (1, 10)): ``-inf`` where the smile takes no part."""
    n = len(SPEECH_DEFORMATIONS)
    takes_part = np.zeros(n, dtype=bool)
    goal = np.zeros((1, n))
    for name, value in blend_smile.goals:
        k = SPEECH_DEFORMATIONS.index(name)
        takes_part[k], goal[0, k] = True, value
    strength = blend_smile.alpha * np.clip(smile, 0.0, 1.0)
    with np.errstate(divide="ignore"):
        log_s = np.where(takes_part[None, :] & (strength[:, None] > 0.0),
                         np.log(np.maximum(strength, 1e-300))[:, None], -np.inf)
    return log_s, goal


def constraint_weight(times: Array, segs: Segments, pick: slice, constraint: Constraint
                      ) -> Array:
    """How fully the constraint holds at each time (n_t,): 1 for max(hold, span * duration +
    lead) seconds centred half-way between a segment's led centre and its centre in the audio;
    smoothstep to 0 over ``ramp`` either side.

    So the held shape is seen both where the mouth's timing puts it (led) and in a still taken
    at the middle of the sound in the audio, however short the segment: a frame at the middle
    of an [m] in Praat shows sealed lips, and the release after it follows the audio."""
    mine = np.array([k == constraint.viseme for k in segs.classes[pick]], dtype=bool)
    if not mine.any():
        return np.zeros(len(times))
    start, end = segs.start[pick][mine], segs.end[pick][mine]
    lead = segs.lead[pick][mine]
    half = 0.5 * np.maximum(constraint.hold, constraint.span * (end - start) + lead)
    middle = 0.5 * (start + end) + 0.5 * lead
    outside = np.abs(times[:, None] - middle[None, :]) - half[None, :]
    if constraint.ramp > 0.0:
        u = np.clip(1.0 - outside / constraint.ramp, 0.0, 1.0)
        w = u * u * (3.0 - 2.0 * u)
    else:
        w = (outside <= 0.0).astype(np.float64)
    result: Array = np.max(w, axis=1)
    return result


def constrain(values: Array, times: Array, segs: Segments, pick: slice, constraint: Constraint
              ) -> Array:
    """Raise floors and lower ceilings by the constraint's weight (a floor or max, never an
    average of goals): continuous because the weight is."""
    w = constraint_weight(times, segs, pick, constraint)
    if not w.any():
        return values
    out = values.copy()
    for name, ceiling in constraint.ceilings:
        k = SPEECH_DEFORMATIONS.index(name)
        out[:, k] -= w * np.maximum(out[:, k] - ceiling, 0.0)
    for name, floor in constraint.floors:
        k = SPEECH_DEFORMATIONS.index(name)
        out[:, k] += w * np.maximum(floor - out[:, k], 0.0)
    return out
