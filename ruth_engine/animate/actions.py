"""The schedule's facial actions over time: each action's template (the paper's Figure 5)
times its goal, vectorised over frames and actions (docs/animation.md).

Brows, smile and blink are deformations (0..1): overlapping actions on one deformation combine
by their maximum, so a baton inside an underliner of the same deformation never pushes it past
the stronger of the two and never out of range. Jogs are rigid head movements: overlapping jogs
add, so a baton nod rides on a held turn or tilt.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from types import MappingProxyType

import numpy as np
import numpy.typing as npt

from ruth_engine.animate.errors import AnimationError
from ruth_engine.animate.settings import HEAD_POSE, Jogs
from ruth_engine.face.params import EXPRESSION_DEFORMATIONS
from ruth_engine.schedule.model import Action
from ruth_engine.vocab import BATON_MARK

Array = npt.NDArray[np.float64]

MIN_RAMP = 1e-9  # seconds: a shorter ramp is a step (and never divides by a subnormal)

# The goal of each non-jog action code (the paper's Model: AU 1 raises the inner brow, AU 2
# the outer, AU 4 frowns; RUTH's smile; the blink), keyed by (channel, code without "*").
EXPRESSION_GOALS: Mapping[tuple[str, str], tuple[tuple[str, float], ...]] = MappingProxyType({
    ("brow", "1+2"): (("brow_inner", 1.0), ("brow_outer", 1.0)),
    ("brow", "4"): (("frown", 1.0),),
    ("smile", "S"): (("smile", 1.0),),
    ("blink", "blink"): (("blink", 1.0),),
})


def template(times: Array, actions: Sequence[Action]) -> Array:
    """Each action's template at each time: (n_t, n_actions). 0 before ``start``, a ramp to
    ``intensity`` at ``peak_start`` (smoothstep or linear by ``shape``), held to ``peak_end``,
    a ramp back to 0 at ``end``; a ramp of (nearly) zero length is a step."""
    def col(name: str) -> Array:
        return np.array([getattr(a, name) for a in actions], dtype=np.float64)[None, :]
    start, peak_start, peak_end, end = col("start"), col("peak_start"), col("peak_end"), col("end")
    smooth = np.array([a.shape != "linear" for a in actions], dtype=bool)[None, :]
    t = times[:, None]
    up = _ramp(_progress(t - start, peak_start - start), smooth)
    down = _ramp(_progress(end - t, end - peak_end), smooth)
    result: Array = col("intensity") * np.minimum(up, down)
    return result


def _progress(elapsed: Array, length: Array) -> Array:
    """elapsed / length, clipped to [0, 1]; a length under a nanosecond is a step at 0."""
    ramp = length > MIN_RAMP
    safe = np.where(ramp, length, 1.0)
    step = (elapsed >= 0.0).astype(np.float64)
    return np.where(ramp, np.clip(elapsed / safe, 0.0, 1.0), step)


def _ramp(u: Array, smooth: npt.NDArray[np.bool_]) -> Array:
    result: Array = np.where(smooth, u * u * (3.0 - 2.0 * u), u)
    return result


def code_of(action: Action) -> str:
    return action.label.removesuffix(BATON_MARK)


def expression_goals(actions: Sequence[Action]) -> Array:
    """Each action's goal per expression deformation (EXPRESSION_DEFORMATIONS order):
    (n_actions, 5); jogs have none."""
    goals = np.zeros((len(actions), len(EXPRESSION_DEFORMATIONS)))
    for i, action in enumerate(actions):
        if action.channel == "jog":
            continue
        found = EXPRESSION_GOALS.get((action.channel, code_of(action)))
        if found is None:
            codes = [code for channel, code in EXPRESSION_GOALS if channel == action.channel]
            raise AnimationError(f"{action.channel} action {action.label!r} at "
                                 f"{action.start:.3f} s: unknown code; expected one of "
                                 f"{', '.join(codes) or '(none: unknown channel)'}")
        for name, goal in found:
            goals[i, EXPRESSION_DEFORMATIONS.index(name)] = goal
    return goals


def pose_goals(actions: Sequence[Action], jogs: Jogs) -> Array:
    """Each action's head movement at full template (HEAD_POSE order): (n_actions, 5)."""
    goals = np.zeros((len(actions), len(HEAD_POSE)))
    for i, action in enumerate(actions):
        if action.channel != "jog":
            continue
        move = jogs.codes.get(code_of(action))
        if move is None:
            raise AnimationError(f"jog action {action.label!r} at {action.start:.3f} s: unknown "
                                 f"code; expected one of {', '.join(jogs.codes)}")
        size = move.baton if action.kind == "baton" else move.underliner
        for name, weight in move.direction:
            goals[i, HEAD_POSE.index(name)] = weight * size
    return goals


def expressions(templates: Array, goals: Array) -> Array:
    """Brows, frown, smile, blink (n_t, 5) from templates (n_t, n_a) and goals (n_a, 5):
    the maximum over actions, so in [0, 1]."""
    if templates.shape[1] == 0:
        return np.zeros((templates.shape[0], goals.shape[1]))
    result: Array = np.max(templates[:, :, None] * goals[None, :, :], axis=1)
    return np.clip(result, 0.0, 1.0)


def pose(templates: Array, goals: Array) -> Array:
    """Head pose offsets (n_t, 5): the sum over jogs."""
    result: Array = templates @ goals
    return result
