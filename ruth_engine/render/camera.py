"""Camera matrices for the named views (numpy only; column-major for OpenGL on upload)."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ruth_engine.errors import RuthError

M4 = NDArray[np.float32]

# Azimuth of the camera around the head, degrees; positive moves it to the model's left.
VIEWS: dict[str, float] = {"front": 0.0, "three-quarter": 35.0, "profile": 90.0}
TARGET = (0.0, -0.24, 0.1)  # the point the camera looks at: mid-face, a little low
DISTANCE = 10.0
FOV_Y_DEG = 19.0

# Close-ups of the mouth, for judging visemes: (azimuth, target, vertical field of view).
MOUTH_TARGET = (0.0, -0.52, 0.78)
CLOSE_UPS: dict[str, tuple[float, tuple[float, float, float], float]] = {
    "mouth": (0.0, MOUTH_TARGET, 4.6),
    "mouth-profile": (90.0, (0.0, -0.52, 0.78), 6.0),
}
VIEW_NAMES: tuple[str, ...] = (*VIEWS, *CLOSE_UPS)


class ViewError(RuthError):
    """An unknown view name."""


def look_at(eye: NDArray[np.float64], target: NDArray[np.float64]) -> M4:
    f = target - eye
    f /= np.linalg.norm(f)
    s = np.cross(f, np.array([0.0, 1.0, 0.0]))
    s /= np.linalg.norm(s)
    u = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m.astype(np.float32)


def perspective(fov_y_deg: float, aspect: float, near: float, far: float) -> M4:
    f = 1.0 / math.tan(math.radians(fov_y_deg) / 2.0)
    m = np.zeros((4, 4))
    m[0, 0], m[1, 1] = f / aspect, f
    m[2, 2], m[2, 3] = (far + near) / (near - far), 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m.astype(np.float32)


def _frame(view: str) -> tuple[float, tuple[float, float, float], float]:
    if view in VIEWS:
        return VIEWS[view], TARGET, FOV_Y_DEG
    if view in CLOSE_UPS:
        return CLOSE_UPS[view]
    raise ViewError(f"unknown view {view!r}; expected one of {', '.join(VIEW_NAMES)}")


def view_matrix(view: str) -> M4:
    azimuth, target, _ = _frame(view)
    a = math.radians(azimuth)
    t = np.array(target)
    eye = t + DISTANCE * np.array([math.sin(a), 0.08, math.cos(a)])
    return look_at(eye, t)


def projection(aspect: float, view: str = "front") -> M4:
    # Keep the head the same size whatever the aspect: widen, never crop, a tall frame.
    fov_y = _frame(view)[2]
    fov = fov_y if aspect >= 0.75 else math.degrees(
        2 * math.atan(math.tan(math.radians(fov_y) / 2) * 0.75 / aspect))
    return perspective(fov, aspect, 1.0, 30.0)
