"""Landmarks of the RUTH head, in model units (1 = 10 cm).

Axes: +x to the model's left (the viewer's right in a front view), +y up, +z forward
(out of the face). The eye centres lie about halfway down the head, as in illustration.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

EYE_RADIUS = 0.165
EYE_CENTRES = ((-0.315, 0.02, 0.59), (0.315, 0.02, 0.59))
EYE_CANTHAL_TILT_DEG = 4.0  # outer corners slightly higher: a friendly, open eye
UPPER_LID_EDGE_DEG = 32.0  # above the eye axis, relaxed (19 looked sleepy)
LOWER_LID_EDGE_DEG = -33.0

MOUTH_Y = -0.5  # the line where the lips meet, at the middle
MOUTH_Z = 0.80
MOUTH_HALF_WIDTH = 0.18
MOUTH_UPTURN = 0.014  # the corners sit this much higher than the middle: a slight smile at rest

JAW_HINGE = (0.0, -0.12, -0.02)  # axis along x, in front of the ears
JAW_OPEN_DEG = 17.0
TONGUE_OUT_JAW_DEG = 4.5  # tongue_out parts the jaw this much (fully from tongue_out 0.25 on)

HAIR_CROWN = (0.08, 0.86, -0.32)  # the whorl the hair's clumps radiate from (and its strands run from)

NECK_PIVOT = (0.0, -0.5, -0.18)  # head rotations turn about this point
NECK_FADE = (-1.42, -0.78)  # below the first y nothing moves, above the second all does


def mouth_curve(x: NDArray[np.float64]) -> NDArray[np.float64]:
    """Height of the line between the lips above MOUTH_Y at each x: a gentle upturn."""
    u2 = np.minimum((x / MOUTH_HALF_WIDTH) ** 2, 1.44)
    out: NDArray[np.float64] = MOUTH_UPTURN * u2
    return out
