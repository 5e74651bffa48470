"""Signed distance primitives and smooth booleans on arrays of points.

Every function takes points ``p`` of shape (n, 3) and returns distances of shape (n,);
negative inside. Units are model units (1 = 10 cm).
"""

from __future__ import annotations

from typing import Callable

import numpy as np
from numpy.typing import NDArray

F = NDArray[np.float64]
SdfFn = Callable[[F], F]


def ellipsoid(p: F, centre: tuple[float, float, float],
              radii: tuple[float, float, float] | F) -> F:
    """Approximate distance to an ellipsoid (Quilez's bound, exact on spheres); ``radii`` may
    also be (n, 3), a radius for each point (an ellipsoid whose depth varies)."""
    q = (p - np.asarray(centre)) / np.asarray(radii)
    k0 = np.linalg.norm(q, axis=1)
    k1 = np.linalg.norm(q / np.asarray(radii), axis=1)
    out: F = k0 * (k0 - 1.0) / np.maximum(k1, 1e-9)
    return out


def capsule(p: F, a: tuple[float, float, float], b: tuple[float, float, float], r: float) -> F:
    pa = p - np.asarray(a)
    ba = np.asarray(b) - np.asarray(a)
    h = np.clip(pa @ ba / float(ba @ ba), 0.0, 1.0)
    out: F = np.linalg.norm(pa - h[:, None] * ba, axis=1) - r
    return out


def smin(a: F, b: F, k: float | F) -> F:
    """Polynomial smooth minimum (union) with blend radius ``k`` (one, or one per point)."""
    h = np.clip(0.5 + 0.5 * (b - a) / k, 0.0, 1.0)
    out: F = b + (a - b) * h - k * h * (1.0 - h)
    return out


def smax(a: F, b: F, k: float) -> F:
    """Smooth maximum (intersection); ``smax(a, -b, k)`` subtracts ``b`` from ``a``."""
    return -smin(-a, -b, k)


def smoothstep(e0: float, e1: float, x: F) -> F:
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    out: F = t * t * (3.0 - 2.0 * t)
    return out


def gradient(f: SdfFn, p: F, h: float = 1e-3) -> F:
    """Central-difference gradient of ``f`` at ``p``: shape (n, 3)."""
    g = np.empty_like(p)
    for i in range(3):
        e = np.zeros(3)
        e[i] = h
        g[:, i] = (f(p + e) - f(p - e)) / (2.0 * h)
    return g


def project(f: SdfFn, p: F, steps: int = 3) -> F:
    """Move points onto the zero set of ``f`` by Newton steps along the gradient."""
    q = p.copy()
    for _ in range(steps):
        g = gradient(f, q)
        n2 = np.maximum(np.sum(g * g, axis=1), 1e-12)
        q -= (f(q) / n2)[:, None] * g
    return q
