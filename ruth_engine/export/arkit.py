"""Schedule -> Epic's Live Link Face CSV: the 52 ARKit blendshapes, head and eye pose, per frame.

Columns: ``Timecode``, ``BlendShapeCount`` (61: the 52 shapes and 9 pose values), the 52 in
the order of Unreal's ``EARFaceBlendShape`` (which Live Link Face writes, PascalCase), then
``HeadYaw, HeadPitch, HeadRoll``, ``LeftEyeYaw, LeftEyePitch, LeftEyeRoll``, ``RightEyeYaw,
RightEyePitch, RightEyeRoll`` in radians. Each blendshape is a clipped sum of RUTH parameters
times gains, from the one table ``MAPPING`` below (docs/interchange.md prints it).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType

import numpy as np
import numpy.typing as npt

from ruth_engine.export.frames import Frames

Array = npt.NDArray[np.float64]

# Apple's 52 names (ARFaceAnchor.BlendShapeLocation), in Live Link Face's column order.
ARKIT_NAMES: tuple[str, ...] = (
    "eyeBlinkLeft", "eyeLookDownLeft", "eyeLookInLeft", "eyeLookOutLeft", "eyeLookUpLeft",
    "eyeSquintLeft", "eyeWideLeft", "eyeBlinkRight", "eyeLookDownRight", "eyeLookInRight",
    "eyeLookOutRight", "eyeLookUpRight", "eyeSquintRight", "eyeWideRight", "jawForward",
    "jawLeft", "jawRight", "jawOpen", "mouthClose", "mouthFunnel", "mouthPucker", "mouthLeft",
    "mouthRight", "mouthSmileLeft", "mouthSmileRight", "mouthFrownLeft", "mouthFrownRight",
    "mouthDimpleLeft", "mouthDimpleRight", "mouthStretchLeft", "mouthStretchRight",
    "mouthRollLower", "mouthRollUpper", "mouthShrugLower", "mouthShrugUpper", "mouthPressLeft",
    "mouthPressRight", "mouthLowerDownLeft", "mouthLowerDownRight", "mouthUpperUpLeft",
    "mouthUpperUpRight", "browDownLeft", "browDownRight", "browInnerUp", "browOuterUpLeft",
    "browOuterUpRight", "cheekPuff", "cheekSquintLeft", "cheekSquintRight", "noseSneerLeft",
    "noseSneerRight", "tongueOut",
)
POSE_COLUMNS: tuple[str, ...] = ("HeadYaw", "HeadPitch", "HeadRoll", "LeftEyeYaw", "LeftEyePitch",
                                 "LeftEyeRoll", "RightEyeYaw", "RightEyePitch", "RightEyeRoll")

EYE_RANGE_DEG = 30.0  # a gaze of 30 degrees is eyeLook* = 1

# ARKit blendshape -> ((RUTH parameter, gain), ...); the value is clip(sum(gain * p), 0, 1).
# Left and Right are the subject's own sides (Apple's convention), as RUTH's "model's left".
# Shapes not named here stay 0 (RUTH has no such movement: jaw sideways, cheek puff, sneer...).
MAPPING: Mapping[str, tuple[tuple[str, float], ...]] = MappingProxyType({
    "jawOpen": (("jaw", 1.0),),
    "mouthClose": (("lower_corners", 0.5),),  # p b m: the lips pressed together
    "mouthPressLeft": (("lower_corners", 1.0),),
    "mouthPressRight": (("lower_corners", 1.0),),
    "mouthFrownLeft": (("lower_corners", 0.4),),
    "mouthFrownRight": (("lower_corners", 0.4),),
    "mouthStretchLeft": (("stretch", 0.5),),
    "mouthStretchRight": (("stretch", 0.5),),
    "mouthPucker": (("round_upper", 0.6), ("pout_lower", 0.4)),
    "mouthFunnel": (("round_upper", 0.5), ("lower_lower", 0.3)),
    "mouthUpperUpLeft": (("raise_upper", 1.0),),
    "mouthUpperUpRight": (("raise_upper", 1.0),),
    "mouthLowerDownLeft": (("lower_lower", 1.0),),
    "mouthLowerDownRight": (("lower_lower", 1.0),),
    "mouthRollLower": (("tuck_lower", 1.0),),  # f v: the lower lip under the upper teeth
    "tongueOut": (("tongue_out", 1.0),),
    "browInnerUp": (("brow_inner", 1.0),),  # AU 1
    "browOuterUpLeft": (("brow_outer", 1.0),),  # AU 2
    "browOuterUpRight": (("brow_outer", 1.0),),
    "browDownLeft": (("frown", 1.0),),  # AU 4
    "browDownRight": (("frown", 1.0),),
    "mouthSmileLeft": (("smile", 1.0),),  # AU 12
    "mouthSmileRight": (("smile", 1.0),),
    "cheekSquintLeft": (("smile", 0.4),),  # AU 6 with a smile
    "cheekSquintRight": (("smile", 0.4),),
    "eyeSquintLeft": (("smile", 0.2),),
    "eyeSquintRight": (("smile", 0.2),),
    "eyeBlinkLeft": (("blink", 1.0),),  # AU 45
    "eyeBlinkRight": (("blink", 1.0),),
    # gaze: eye_yaw > 0 looks to the subject's left: out for the left eye, in for the right
    "eyeLookOutLeft": (("eye_yaw", 1.0 / EYE_RANGE_DEG),),
    "eyeLookInRight": (("eye_yaw", 1.0 / EYE_RANGE_DEG),),
    "eyeLookInLeft": (("eye_yaw", -1.0 / EYE_RANGE_DEG),),
    "eyeLookOutRight": (("eye_yaw", -1.0 / EYE_RANGE_DEG),),
    "eyeLookUpLeft": (("eye_pitch", 1.0 / EYE_RANGE_DEG),),
    "eyeLookUpRight": (("eye_pitch", 1.0 / EYE_RANGE_DEG),),
    "eyeLookDownLeft": (("eye_pitch", -1.0 / EYE_RANGE_DEG),),
    "eyeLookDownRight": (("eye_pitch", -1.0 / EYE_RANGE_DEG),),
})

# Pose column -> (RUTH parameter, sign); degrees in RUTH, radians in the file. RUTH's signs
# (docs/animation.md): head_yaw > 0 turns to the model's left, head_pitch > 0 nods down,
# head_roll > 0 tilts the top of the head to the model's right.
POSE_MAPPING: Mapping[str, tuple[str, float] | None] = MappingProxyType({
    "HeadYaw": ("head_yaw", 1.0), "HeadPitch": ("head_pitch", 1.0), "HeadRoll": ("head_roll", 1.0),
    "LeftEyeYaw": ("eye_yaw", 1.0), "LeftEyePitch": ("eye_pitch", 1.0), "LeftEyeRoll": None,
    "RightEyeYaw": ("eye_yaw", 1.0), "RightEyePitch": ("eye_pitch", 1.0), "RightEyeRoll": None,
})


def pascal(name: str) -> str:
    return name[0].upper() + name[1:]


def blendshapes(frames: Frames) -> Array:
    """The 52 coefficients at each frame: (n_frames, 52), each in [0, 1]."""
    out = np.zeros((frames.n_frames, len(ARKIT_NAMES)))
    for j, name in enumerate(ARKIT_NAMES):
        for param, gain in MAPPING.get(name, ()):
            out[:, j] += gain * frames.column(param)
    clipped: Array = np.clip(out, 0.0, 1.0)
    return clipped


def pose(frames: Frames) -> Array:
    """Head and eye rotations in radians: (n_frames, 9), POSE_COLUMNS order."""
    out = np.zeros((frames.n_frames, len(POSE_COLUMNS)))
    for j, name in enumerate(POSE_COLUMNS):
        rule = POSE_MAPPING[name]
        if rule is not None:
            out[:, j] = rule[1] * np.radians(frames.column(rule[0]))
    return out


def timecode(t: float, fps: float) -> str:
    """Live Link Face's ``HH:MM:SS:FF.mmm``: the frame FF within the second, then its fraction."""
    whole = math.floor(t + 1e-9)
    frame = (t - whole) * fps
    f = math.floor(frame + 1e-6)
    sub = max(0.0, frame - f)
    h, rest = divmod(whole, 3600)
    m, s = divmod(rest, 60)
    return f"{h:02d}:{m:02d}:{s:02d}:{f:02d}.{round(sub * 1000) % 1000:03d}"


def export_arkit(frames: Frames) -> bytes:
    """The CSV (UTF-8, LF line ends), one row per frame."""
    header = ["Timecode", "BlendShapeCount", *(pascal(n) for n in ARKIT_NAMES), *POSE_COLUMNS]
    shapes, rot = blendshapes(frames), pose(frames)
    count = len(ARKIT_NAMES) + len(POSE_COLUMNS)
    lines = [",".join(header)]
    for i, t in enumerate(frames.times):
        values = [f"{v:.6f}" for v in shapes[i]] + [f"{v:.6f}" for v in rot[i]]
        lines.append(",".join([timecode(float(t), frames.fps), str(count), *values]))
    return ("\n".join(lines) + "\n").encode("utf-8")
