"""Free-standing locks of hair: a piece of its own, apart from the skin's mesh.

The skin's hair is a shell on the cranium (``skin.hair``): seen from any side its outline was a
smooth helmet. A few locks (at the fringe, over the temples, on top, behind the ears and at the
back) lie on the shell and lift off it towards their tips, so they break the outline. Each is
swept directly as a mesh (a flattened, arched section along a path that follows the hair's
surface, broad along its body and pointed at its tip), not meshed from a field: marching cubes
of the locks' field and quadric decimation to a few hundred triangles each collapsed their
thin edges (a fifth of the vertices' normals then pointed into the lock). Not mirrored: the
fringe sweeps to one side. The locks are skin coloured as hair all over; where one dips into
the shell it is darkened a little, so it reads as lying on the hair rather than stuck on.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ruth_engine.face.build import skin as S
from ruth_engine.face.build.mesh import I, orient, vertex_normals
from ruth_engine.face.build.sdf import F, gradient

CENTRE = np.array([0.0, 0.22, -0.01])  # the cranium's centre: directions are taken from here
FLAT = 2.3  # a lock is this many times wider (along the scalp) than it is thick
SAMPLES = 8  # points along a lock's path
ROOT_DEPTH = 0.05  # how deep a lock's root lies in the hair's shell
TIP_RADIUS = 0.006  # what is left of a lock's width at its tip
TIP_REACH = 0.15  # the tip's point, beyond the last section, as a share of the root's half-width
RING = 4  # points round a lock's section
ARCH = 0.12  # how much lower a lock's edges lie than its middle, as a share of its half-width


@dataclass(frozen=True)
class Lock:
    """A lock from a root to a tip, each given as a direction from CENTRE (azimuth in degrees,
    0 to the front, positive to the model's left; elevation above the horizontal); ``width``
    its half-width at the root, ``lift`` how far its tip stands off the hair."""

    root: tuple[float, float]
    tip: tuple[float, float]
    width: float
    lift: float
    bend: float = 1.0  # above 1, the lock lies flatter at first and lifts nearer its tip


LOCKS = (
    # the fringe: swept from the parting (model's left) across to the right brow, the tips
    # lifting off just above the fringe's edge (lower, they dipped over it onto the forehead
    # in a hook)
    Lock((28.0, 62.0), (-34.0, 34.0), 0.165, 0.07),
    Lock((40.0, 52.0), (-6.0, 33.0), 0.154, 0.065),
    Lock((55.0, 45.0), (24.0, 35.0), 0.132, 0.07),
    # over the temples, down and forward, standing out beside the forehead from the front
    Lock((-95.0, 58.0), (-66.0, 20.0), 0.143, 0.08),
    Lock((95.0, 58.0), (66.0, 22.0), 0.143, 0.08),
    # on top: from the crown forward, lying flat over the top and lifting towards the front
    Lock((170.0, 72.0), (-20.0, 66.0), 0.187, 0.07, 3.0),
    Lock((-160.0, 68.0), (-60.0, 58.0), 0.165, 0.06, 3.0),
    Lock((160.0, 68.0), (60.0, 60.0), 0.165, 0.06, 3.0),
    # at the back, down from the crown to the nape
    Lock((-165.0, 55.0), (-150.0, -20.0), 0.165, 0.09),
    Lock((165.0, 55.0), (150.0, -20.0), 0.165, 0.09),
)


def direction(az: float, el: float) -> F:
    a, e = np.radians(az), np.radians(el)
    out: F = np.array([np.sin(a) * np.cos(e), np.sin(e), np.cos(a) * np.cos(e)])
    return out


def surface(dirs: F) -> F:
    """Where rays from CENTRE along unit ``dirs`` (n, 3) leave the skin and hair, (n, 3)."""
    lo, hi = np.full(len(dirs), 0.3), np.full(len(dirs), 1.8)
    for _ in range(30):  # bisection: inside at lo, outside at hi
        mid = 0.5 * (lo + hi)
        inside = S.solid(CENTRE + mid[:, None] * dirs) < 0.0
        lo, hi = np.where(inside, mid, lo), np.where(inside, hi, mid)
    out: F = CENTRE + lo[:, None] * dirs
    return out


def _slerp(a: F, b: F, s: F) -> F:
    om = np.arccos(np.clip(a @ b, -1.0, 1.0))
    w0, w1 = np.sin((1 - s) * om) / np.sin(om), np.sin(s * om) / np.sin(om)
    out: F = w0[:, None] * a + w1[:, None] * b
    return out


def radius(lock: Lock, s: F) -> F:
    """A lock's half-width along its path (s from 0 at the root to 1 at the tip)."""
    # narrower at the root too, so its end, where it dips into the shell, shows no blunt cap
    root = 0.55 + 0.45 * np.clip(s / 0.25, 0.0, 1.0)
    # broad along its body, tapering near the tip (tapering all along, the locks read as horns)
    out: F = lock.width * root * (1.0 - s * s) ** 0.8 + TIP_RADIUS * s
    return out


def path(lock: Lock) -> tuple[F, F, F]:
    """Points along a lock (SAMPLES, 3), their half-widths (SAMPLES,) and the scalp's outward
    normal there (SAMPLES, 3): on the hair's surface, sunk at the root, lifting towards the tip."""
    s = np.linspace(0.0, 1.0, SAMPLES)
    dirs = _slerp(direction(*lock.root), direction(*lock.tip), s)
    on = surface(dirs)
    g = gradient(S.solid, on)
    n = g / np.maximum(np.linalg.norm(g, axis=1, keepdims=True), 1e-12)
    r = radius(lock, s)
    # lifting off early and running on at that height, so the tip points along the hair
    # (lifting as s squared curled the tips up into hooks at the fringe)
    off = 0.6 * r / FLAT - ROOT_DEPTH * (1.0 - s) ** 2 + lock.lift * (s * (2.0 - s)) ** lock.bend
    return on + off[:, None] * n, r, n


def lock_mesh(lock: Lock) -> tuple[F, I]:
    """One lock swept along its path: a ring of RING points round each path point (a flattened
    section, arched so that its edges lie lower than its middle, as a lock lying on hair), a
    cap at the root (buried in the shell) and a point at the tip; vertices (n, 3), triangles
    (m, 3) wound outward."""
    pts, r, n = path(lock)
    tan = np.gradient(pts, axis=0)
    tan /= np.linalg.norm(tan, axis=1, keepdims=True)
    side = np.cross(tan, n)
    side /= np.linalg.norm(side, axis=1, keepdims=True)
    up = np.cross(side, tan)
    th = 2.0 * np.pi * np.arange(RING) / RING
    c, s = np.cos(th), np.sin(th)
    across = r[:-1, None] * c  # (SAMPLES - 1, RING)
    height = r[:-1, None] * (s / FLAT - ARCH * c * c)
    rings = (pts[:-1, None, :] + across[..., None] * side[:-1, None, :] + height[..., None] * up[:-1, None, :])
    tip = pts[-1] + TIP_REACH * lock.width * tan[-1]
    v = np.concatenate([rings.reshape(-1, 3), [pts[0] - 0.02 * tan[0], tip]])
    k = len(pts) - 1
    tris = []
    for i in range(k - 1):
        for j in range(RING):
            a, b = i * RING + j, i * RING + (j + 1) % RING
            tris += [(a, b, b + RING), (a, b + RING, a + RING)]
    root, end = k * RING, k * RING + 1
    for j in range(RING):
        tris += [(root, (j + 1) % RING, j), ((k - 1) * RING + j, (k - 1) * RING + (j + 1) % RING, end)]
    t = np.asarray(tris, np.int64)
    return orient(v, t)


def mesh_locks() -> tuple[F, I, F]:
    """Every lock's mesh in one: vertices (n, 3), triangles (m, 3), unit normals (n, 3)."""
    vs, ts, base = [], [], 0
    for lock in LOCKS:
        v, t = lock_mesh(lock)
        vs.append(v)
        ts.append(t + base)
        base += len(v)
    v, t = np.concatenate(vs), np.concatenate(ts)
    return v, t, vertex_normals(v, t)


ROOT_SHADE = 0.05  # a lock's surface within this of the hair's shell starts to darken
ROOT_DARK = 0.6  # the most it darkens (the shader's hollows: up to half the albedo at 1)


def lock_shade(v: F) -> F:
    """0 to ROOT_DARK, the spare field on the locks' vertices (n,): darker the nearer a
    lock's surface lies to the shell (most where it dips into it), as a soft contact shadow."""
    d = S.solid(v)  # negative where the lock's surface lies inside the shell
    out: F = ROOT_DARK * np.clip(1.0 - (d + 0.01) / ROOT_SHADE, 0.0, 1.0)
    return out
