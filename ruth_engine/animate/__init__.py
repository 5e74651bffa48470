"""Animation: schedule -> face parameters over time (docs/animation.md).

Lips by dominance coarticulation (Cohen and Massaro 1993) with hard constraints for closure,
other actions by the schedule's templates, head jogs by Figure 8's codes. numpy only.
The numerical modules load on first use, so that importing the errors costs nothing.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from ruth_engine.animate.errors import AnimationConfigError, AnimationError

if TYPE_CHECKING:
    from ruth_engine.animate.gaze import Gaze, default_gaze, load_gaze
    from ruth_engine.animate.settings import (Coarticulation, Jogs, default_coarticulation,
                                              default_jogs, load_coarticulation, load_jogs)
    from ruth_engine.animate.track import FaceTrack, animate, evaluate, frame_count, params_at

__all__ = [
    "AnimationConfigError", "AnimationError", "Coarticulation", "FaceTrack", "Gaze", "Jogs",
    "animate", "default_coarticulation", "default_gaze", "default_jogs", "evaluate",
    "frame_count", "load_coarticulation", "load_gaze", "load_jogs", "params_at",
]

_SETTINGS = ("Coarticulation", "Jogs", "default_coarticulation", "default_jogs",
             "load_coarticulation", "load_jogs")
_TRACK = ("FaceTrack", "animate", "evaluate", "frame_count", "params_at")
_GAZE = ("Gaze", "default_gaze", "load_gaze")


def __getattr__(name: str) -> Any:
    if name in _SETTINGS:
        return getattr(importlib.import_module("ruth_engine.animate.settings"), name)
    if name in _GAZE:
        return getattr(importlib.import_module("ruth_engine.animate.gaze"), name)
    if name in _TRACK:
        return getattr(importlib.import_module("ruth_engine.animate.track"), name)
    raise AttributeError(f"module 'ruth_engine.animate' has no attribute {name!r}")
