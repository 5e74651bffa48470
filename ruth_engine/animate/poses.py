"""The face each viseme class makes at its middle: for contact sheets, tests and the
workbench's viseme previews (numpy only).

A viseme's pose is what the lip model itself gives (docs/animation.md): the class spoken for
``DURATION`` seconds between two silences, sampled at the middle of the sound. So the pose
carries the class's goals, its dominance against the silences either side and its hard
constraint, exactly as speech shows it, not a separate table that could drift from the model.
"""

from __future__ import annotations

from ruth_engine.animate.settings import Coarticulation, default_coarticulation
from ruth_engine.animate.track import params_at
from ruth_engine.face.params import FaceParams
from ruth_engine.schedule.model import Schedule, Viseme

DURATION = 0.2  # seconds: a long, carefully spoken sound
PAUSE = 0.3


def viseme_schedule(viseme: str, duration: float = DURATION) -> Schedule:
    """Silence, the viseme class for ``duration`` seconds, silence."""
    visemes = (Viseme("sil", "pau", 0.0, PAUSE), Viseme(viseme, viseme, PAUSE, PAUSE + duration),
               Viseme("sil", "pau", PAUSE + duration, 2 * PAUSE + duration))
    return Schedule(audio="", duration=2 * PAUSE + duration, words=(), syllables=(), phones=(),
                    tones=(), phrases=(), visemes=visemes, actions=())


def viseme_pose(viseme: str, *, coarticulation: Coarticulation | None = None,
                duration: float = DURATION) -> FaceParams:
    """The face at the middle of the viseme class (an AnimationError for an unknown class)."""
    model = coarticulation or default_coarticulation()
    return params_at(viseme_schedule(viseme, duration), PAUSE + 0.5 * duration,
                     coarticulation=model)
