"""The parts made directly rather than meshed from the skin field.

Eyeballs (lathe spheres with rings at the pupil and iris), eyelids (shells about the
eye centre, so a blink is a rotation), teeth (a rounded section swept along an arch),
the tongue (a flattened ellipsoid) and the brows (ribbons laid on the skin).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ruth_engine.face.build import layout as L
from ruth_engine.face.build.mesh import I, orient, vertex_normals
from ruth_engine.face.build.sdf import F, SdfFn, gradient, project

PUPIL_DEG = 15.0
IRIS_DEG = 37.0


@dataclass
class Piece:
    v: F  # (n, 3)
    t: I  # (m, 3)
    n: F  # (n, 3) unit normals
    iris: F  # (n,) degrees inside the iris edge (positive inside), eyes only
    lash: F  # (n,) positive on the lash line, lids only
    extra: F  # (n,) a per-piece coordinate the deformations use (see each maker)


def grid_faces(rows: int, cols: int, wrap: bool = False) -> I:
    """Two triangles per cell of a rows x cols vertex grid (row-major)."""
    out = []
    cmax = cols if wrap else cols - 1
    for r in range(rows - 1):
        for c in range(cmax):
            a, b = r * cols + c, r * cols + (c + 1) % cols
            out += [(a, b, a + cols), (b, b + cols, a + cols)]
    return np.array(out, np.int64)


def _piece(v: F, t: I, n: F | None = None, **kw: F) -> Piece:
    z = np.zeros(len(v))
    return Piece(v, t, vertex_normals(v, t) if n is None else n,
                 kw.get("iris", z), kw.get("lash", z), kw.get("extra", z))


def eyeball(centre: tuple[float, float, float]) -> Piece:
    """Sphere with its pole along +z; the cornea bulges a little over the iris."""
    thetas = np.array([0, 7, PUPIL_DEG, 24, 31, IRIS_DEG, 43, 58, 78, 105, 140, 180], float)
    cols = 14
    phi = np.linspace(0, 2 * np.pi, cols, endpoint=False)
    th = np.radians(thetas)[:, None]
    bulge = 1.0 + 0.06 * np.clip(1 - thetas / 45.0, 0, 1)[:, None] ** 1.5
    r = L.EYE_RADIUS * bulge
    d = np.stack([np.sin(th) * np.cos(phi), np.sin(th) * np.sin(phi), np.cos(th) * np.ones_like(phi)], -1)
    v = (r[..., None] * d).reshape(-1, 3) + np.asarray(centre)
    t = grid_faces(len(thetas), cols, wrap=True)
    v, t = orient(v, t)
    iris = np.repeat(IRIS_DEG - thetas, cols)
    return _piece(v, t, iris=iris)


def _lid_frame(side: int) -> F:
    """Rotation (3, 3) of a lid's local frame: canthal tilt, outer corner up."""
    a = math.radians(L.EYE_CANTHAL_TILT_DEG) * (-side)
    return np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])


LID_CORNER_DEG = -3.0  # where the lid edges meet at the corners of the eye
BLINK_EDGE_DEG = -36.0  # the upper lid's edge when closed, overlapping the lower lid
BETA_OUTER, BETA_INNER = 30.0, 152.0  # the corners of the eye, degrees from the lateral pole


def lid_opening(beta_deg: F) -> F:
    """0 at and beyond the corners of the eye, 1 at the middle: the almond's profile."""
    u = np.clip((beta_deg - BETA_OUTER) / (BETA_INNER - BETA_OUTER), 0.0, 1.0)
    out: F = np.sin(np.pi * u) ** 0.55
    return out


def lid_edge(beta_deg: F, upper: bool, close: float = 0.0) -> F:
    """Angle of the lid's edge above the eye axis at each beta; ``close`` 1 shuts the eye."""
    s = lid_opening(beta_deg)
    if upper:
        open_edge = LID_CORNER_DEG + (L.UPPER_LID_EDGE_DEG - LID_CORNER_DEG) * s
        shut = LID_CORNER_DEG - 2.0 + (BLINK_EDGE_DEG - LID_CORNER_DEG + 2.0) * s
        out: F = open_edge + (shut - open_edge) * close
        return out
    out = LID_CORNER_DEG + (L.LOWER_LID_EDGE_DEG - LID_CORNER_DEG) * s + 8.0 * s * close
    return out


def lid_points(centre: tuple[float, float, float], side: int, upper: bool, close: float = 0.0) -> F:
    """Vertices (n, 3) of a lid shell, its edge slid by ``close`` (see ``lid``)."""
    r0 = L.EYE_RADIUS + (0.022 if upper else 0.016)
    far = 165.0 if upper else -160.0
    betas = np.linspace(8, 172, 12)
    edge = lid_edge(betas, upper, close)
    us = np.array([0.0, 0.04, 0.1, 0.22, 0.45, 0.7, 1.0])
    rows = [np.stack([np.full_like(betas, L.EYE_RADIUS + 0.002), edge], 1),
            np.stack([np.full_like(betas, r0 - 0.005), edge], 1)]
    rows += [np.stack([np.full_like(betas, r0), edge + u * (far - edge)], 1) for u in us[1:]]
    pts = []
    for row in rows:
        rr, ar = row[:, 0], np.radians(row[:, 1])
        b = np.radians(betas) if side > 0 else np.radians(180.0 - betas)
        pts.append(np.stack([rr * np.cos(b), rr * np.sin(b) * np.sin(ar), rr * np.sin(b) * np.cos(ar)], 1))
    v: F = np.concatenate(pts) @ _lid_frame(side).T + np.asarray(centre)
    return v


def lid(centre: tuple[float, float, float], side: int, upper: bool) -> Piece:
    """A shell about the eye from its edge to the back, with a rolled margin.

    Local coordinates: pole along x (across the eye), beta from the outer (lateral) pole,
    alpha the angle about x from the forward axis, positive up. A blink slides the edge
    over the sphere (every vertex keeps its beta), so half-closed lids never cut the eye.
    """
    v = lid_points(centre, side, upper)
    n_b = 12
    t = grid_faces(len(v) // n_b, n_b)
    centroid = v[t].mean(axis=1) - np.asarray(centre)
    fn = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    if np.einsum("ij,ij->i", fn[2 * n_b:], centroid[2 * n_b:]).sum() < 0:
        t = t[:, ::-1].copy()
    local = (v - np.asarray(centre)) @ _lid_frame(side)
    al = np.degrees(np.arctan2(local[:, 1], local[:, 2]))
    edge = np.tile(lid_edge(np.linspace(8, 172, n_b), upper), len(v) // n_b)
    band = 8.0 if upper else 2.5
    lash = band - np.abs(al - edge)
    lash[: 2 * n_b] = band  # the margin
    opening = np.tile(lid_opening(np.linspace(8, 172, n_b)), len(v) // n_b)
    # the lash line thins out towards the corners (where the skin closes over the lids)
    lash = lash - (1.5 if not upper else 6.0) * (1 - opening)
    return _piece(v, t, lash=lash)


def teeth(upper: bool) -> Piece:
    """A rounded bar swept along an elliptic arch behind the lips."""
    s = np.linspace(-1.35, 1.35, 15)
    # the lower arch a little inside the upper one (an overbite), so the rows never meet
    a, b, z0 = (0.17, 0.24, 0.665) if upper else (0.16, 0.23, 0.652)
    cx, cz = a * np.sin(s), z0 - b * (1 - np.cos(s))
    out = np.stack([np.sin(s) / a, np.zeros_like(s), np.cos(s) / b * 0 + 1 / b * np.cos(s)], 1)
    out /= np.linalg.norm(out, axis=1, keepdims=True)
    h = 0.062
    # The upper incisors reach a little below the mouth line (hidden by the sealed lips, shown
    # as soon as they part: "ee", "aa", f and v); the lower ones sit below them.
    y_edge = L.MOUTH_Y - 0.02 if upper else L.MOUTH_Y - 0.045
    sgn = 1.0 if upper else -1.0
    # section: (outward offset, vertical offset from the biting edge)
    sec = [(-0.018, sgn * h), (-0.02, sgn * 0.02), (-0.012, 0.0), (0.0, 0.0), (0.008, sgn * 0.02), (0.006, sgn * h)]
    pts = []
    for i in range(len(s)):
        for o, dy in sec:
            pts.append((cx[i] + o * out[i, 0], y_edge + dy, cz[i] + o * out[i, 2]))
    v = np.array(pts)
    t = grid_faces(len(s), len(sec))
    return _fix_outward(v, t, np.array([0.0, y_edge, z0 - b]))


def _fix_outward(v: F, t: I, inside: F) -> Piece:
    fn = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    if np.einsum("ij,ij->i", fn, v[t].mean(axis=1) - inside).sum() < 0:
        t = t[:, ::-1].copy()
    return _piece(v, t)


def tongue() -> Piece:
    # inside the lower arch, its tip behind the lower incisors
    c = np.array([0.0, L.MOUTH_Y - 0.1, 0.41])
    r = np.array([0.12, 0.05, 0.2])
    rows, cols = 9, 14
    th = np.linspace(0, np.pi, rows)[:, None]
    ph = np.linspace(0, 2 * np.pi, cols, endpoint=False)[None, :]
    d = np.stack([np.sin(th) * np.cos(ph), np.cos(th) * np.ones_like(ph), np.sin(th) * np.sin(ph)], -1)
    d[..., 1] = np.where(d[..., 1] < 0, d[..., 1] * 0.5, d[..., 1])  # flat underside
    v = (d * r).reshape(-1, 3) + c
    v[:, 1] -= 0.02 * ((v[:, 0] / r[0]) ** 2)  # a central groove, drooping sides
    t = grid_faces(rows, cols, wrap=True)
    p = _fix_outward(v, t, c)
    p.extra = np.clip((v[:, 2] - (c[2] - r[2])) / (2 * r[2]), 0, 1)  # 0 at the root, 1 at the tip
    return p


def march_z(f: SdfFn, x: F, y: F, z0: float = 1.3) -> F:
    """Points where rays from z = z0 along -z first meet the zero set of ``f`` (n, 3)."""
    p = np.stack([x, y, np.full_like(x, z0)], 1)
    for _ in range(200):
        d = f(p)
        p[:, 2] -= np.maximum(d, 0.0) * 0.9
    return p


def brow(skin: SdfFn, side: int) -> Piece:
    """A tapered ribbon laid on the skin above one eye; ``extra`` runs 0 (inner) to 1 (outer)."""
    k = np.linspace(0, 1, 11)
    x = side * (0.1 + 0.42 * k)
    y = 0.235 + 0.075 * np.sin(np.pi * (k * 0.85 + 0.08)) - 0.03 * k
    width = 0.06 * (1 - k) ** 0.5 * (0.55 + 0.45 * np.sin(np.pi * np.minimum(k * 1.6, 1) / 2)) + 0.008
    on = march_z(skin, x, y)
    g = gradient(skin, on)
    nrm = g / np.linalg.norm(g, axis=1, keepdims=True)
    tang = np.gradient(on, axis=0)
    tang /= np.linalg.norm(tang, axis=1, keepdims=True)
    up = np.cross(nrm, tang) * side
    rows = []
    for off, lift in ((-0.5, 0.004), (-0.2, 0.012), (0.2, 0.012), (0.5, 0.004)):
        rows.append(on + up * (off * width)[:, None] + nrm * lift)
    v = np.concatenate(rows)
    v = march_z(skin, v[:, 0], v[:, 1])
    lifts = np.repeat([0.004, 0.012, 0.012, 0.004], len(k))
    g = gradient(skin, v)
    v = v + g / np.linalg.norm(g, axis=1, keepdims=True) * lifts[:, None]
    t = grid_faces(4, len(k)).reshape(-1, 3)
    # grid_faces wants row-major rows x cols: rows are the 4 offsets, cols along the brow
    p = _fix_outward(v, t, np.array([side * 0.3, 0.1, 0.0]))
    p.extra = np.tile(k, 4)
    return p
