"""Where the head's lights are, per camera (numpy only; the shaders take them as uniforms).

The key light is partly fixed in the scene: KEY_FIXED of it stays where the front view's
portrait key is, the rest follows the camera. A three-quarter view and a profile are then lit
from the face's front side, so its form (brow, nose, lips, chin, the cheek's turn) is
modelled by light and shade, not only by its outline, while the front view is lit exactly as
a portrait (both parts agree there) and no view is left in the dark (the back is lit from
above).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ruth_engine.face.build.layout import HAIR_CROWN
from ruth_engine.render.camera import view_matrix

KEY_VIEW = (-0.49693, 0.54210, 0.67763)  # the portrait key in view space: above left, in front
KEY_FIXED = 0.45  # how much of the key stays fixed in the scene (0: it follows the camera)


def _front_key_in_scene() -> NDArray[np.float64]:
    r = view_matrix("front")[:3, :3].astype(np.float64)
    out: NDArray[np.float64] = r.T @ np.asarray(KEY_VIEW)
    return out


KEY_SCENE = _front_key_in_scene()  # (3,), unit


def key_light(view: NDArray[np.float32]) -> NDArray[np.float32]:
    """The key's unit direction in the view space of the 4x4 view matrix ``view``, (3,)."""
    fixed = view[:3, :3].astype(np.float64) @ KEY_SCENE
    k = KEY_FIXED * fixed + (1.0 - KEY_FIXED) * np.asarray(KEY_VIEW)
    out: NDArray[np.float32] = (k / np.linalg.norm(k)).astype(np.float32)
    return out


def crown(view: NDArray[np.float32]) -> NDArray[np.float32]:
    """The hair's whorl in view space, (3,)."""
    out: NDArray[np.float32] = (view[:3, :3] @ np.asarray(HAIR_CROWN, np.float32) + view[:3, 3]).astype(np.float32)
    return out
