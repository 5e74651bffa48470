"""Named face parameters: the deformations (each 0..1), gaze and rigid head pose."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace

from ruth_engine.errors import RuthError

# Figure 3's ten visible-speech deformations, then brows, smile and blink (the paper's Model).
SPEECH_DEFORMATIONS: tuple[str, ...] = (
    "jaw", "stretch", "lower_corners", "round_upper", "raise_upper",
    "pout_lower", "lower_lower", "tuck_lower", "tongue_up", "tongue_out",
)
EXPRESSION_DEFORMATIONS: tuple[str, ...] = ("brow_inner", "brow_outer", "frown", "smile", "blink")
DEFORMATIONS: tuple[str, ...] = SPEECH_DEFORMATIONS + EXPRESSION_DEFORMATIONS

# Rotations in degrees, translations in centimetres.
POSE: dict[str, str] = {
    "eye_yaw": "gaze to the model's left, degrees",
    "eye_pitch": "gaze up, degrees",
    "head_pitch": "nod down (chin towards chest), degrees",
    "head_yaw": "turn to the model's left, degrees",
    "head_roll": "tilt the top of the head to the model's right, degrees",
    "head_forward": "move the head towards the viewer, cm",
    "head_side": "move the head to the model's left, cm",
}


class ParamError(RuthError):
    """An unknown face parameter, or a value out of range."""


@dataclass(frozen=True)
class FaceParams:
    """One frame's face: deformations in [0, 1]; gaze and head pose as in ``POSE``."""

    jaw: float = 0.0
    stretch: float = 0.0
    lower_corners: float = 0.0
    round_upper: float = 0.0
    raise_upper: float = 0.0
    pout_lower: float = 0.0
    lower_lower: float = 0.0
    tuck_lower: float = 0.0
    tongue_up: float = 0.0
    tongue_out: float = 0.0
    brow_inner: float = 0.0
    brow_outer: float = 0.0
    frown: float = 0.0
    smile: float = 0.0
    blink: float = 0.0
    eye_yaw: float = 0.0
    eye_pitch: float = 0.0
    head_pitch: float = 0.0
    head_yaw: float = 0.0
    head_roll: float = 0.0
    head_forward: float = 0.0
    head_side: float = 0.0

    def __post_init__(self) -> None:
        for f in fields(self):
            v = getattr(self, f.name)
            if not math.isfinite(v):
                raise ParamError(f"face parameter {f.name} must be a finite number, not {v!r}")
            if f.name in DEFORMATIONS and not 0.0 <= v <= 1.0:
                raise ParamError(f"deformation {f.name} must lie in 0..1, not {v!r}")

    def deformation_values(self) -> tuple[float, ...]:
        return tuple(float(getattr(self, n)) for n in DEFORMATIONS)

    def with_values(self, **values: float) -> FaceParams:
        return replace(self, **values)


PARAMETER_NAMES: tuple[str, ...] = tuple(f.name for f in fields(FaceParams))


def parse_params(text: str) -> FaceParams:
    """``"jaw=1, brow_inner=0.5"`` -> FaceParams; unknown names and bad values raise ParamError."""
    values: dict[str, float] = {}
    for item in (s.strip() for s in text.split(",")):
        if not item:
            continue
        name, eq, raw = (s.strip() for s in item.partition("="))
        if name not in PARAMETER_NAMES:
            raise ParamError(f"unknown face parameter {name!r}; valid names: {', '.join(PARAMETER_NAMES)}")
        if not eq:
            raise ParamError(f"face parameter {name!r} needs a value, as in {name}=0.5")
        try:
            values[name] = float(raw)
        except ValueError:
            raise ParamError(f"face parameter {name!r} has value {raw!r}, which is not a number") from None
    return FaceParams(**values)
