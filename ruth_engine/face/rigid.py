"""Rotations for the rigid parts: eyes, and the head fading into the neck."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

F32 = NDArray[np.float32]


def euler(pitch_deg: float, yaw_deg: float, roll_deg: float) -> NDArray[np.float64]:
    """Rotation matrix: roll about z, then pitch about x, then yaw about y (3, 3)."""
    p, y, r = (math.radians(a) for a in (pitch_deg, yaw_deg, roll_deg))
    rx = np.array([[1, 0, 0], [0, math.cos(p), -math.sin(p)], [0, math.sin(p), math.cos(p)]])
    ry = np.array([[math.cos(y), 0, math.sin(y)], [0, 1, 0], [-math.sin(y), 0, math.cos(y)]])
    rz = np.array([[math.cos(r), -math.sin(r), 0], [math.sin(r), math.cos(r), 0], [0, 0, 1]])
    out: NDArray[np.float64] = ry @ rx @ rz
    return out


def axis_angle(rot: NDArray[np.float64]) -> tuple[NDArray[np.float64], float]:
    """Unit axis and angle (radians) of a rotation matrix."""
    angle = math.acos(max(-1.0, min(1.0, (float(np.trace(rot)) - 1.0) / 2.0)))
    if angle < 1e-9:
        return np.array([1.0, 0.0, 0.0]), 0.0
    axis = np.array([rot[2, 1] - rot[1, 2], rot[0, 2] - rot[2, 0], rot[1, 0] - rot[0, 1]])
    n = float(np.linalg.norm(axis))
    if n < 1e-9:  # angle near pi: take the axis from the symmetric part
        w, v = np.linalg.eigh(rot)
        return v[:, int(np.argmax(w))], angle
    return axis / n, angle


def rotate_weighted(v: F32, axis: NDArray[np.float64], angle: float, weight: F32) -> F32:
    """Rotate each vector ``v[i]`` by ``weight[i] * angle`` about ``axis`` (Rodrigues)."""
    phi = (weight * angle)[:, None]
    k = axis.astype(np.float32)[None, :]
    c, s = np.cos(phi), np.sin(phi)
    out: F32 = (v * c + np.cross(k, v) * s + k * (v @ k.T) * (1.0 - c)).astype(np.float32)
    return out
