"""Animation: schedule -> face parameters over time (docs/animation.md).

Lips by dominance coarticulation (Cohen and Massaro 1993) with hard constraints for closure,
other actions by the schedule's templates, head jogs by Figure 8's codes. numpy only.
"""

from ruth_engine.animate.errors import AnimationConfigError, AnimationError
from ruth_engine.animate.settings import (Coarticulation, Jogs, default_coarticulation,
                                          default_jogs, load_coarticulation, load_jogs)
from ruth_engine.animate.track import FaceTrack, animate, evaluate, frame_count, params_at

__all__ = [
    "AnimationConfigError", "AnimationError", "Coarticulation", "FaceTrack", "Jogs", "animate",
    "default_coarticulation", "default_jogs", "evaluate", "frame_count", "load_coarticulation",
    "load_jogs", "params_at",
]
