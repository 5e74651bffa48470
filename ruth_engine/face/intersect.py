"""Self-intersection checks of the deformed head (numpy only): do the visible lips and skin
round the mouth pass through the teeth or the tongue, or the upper lip through the lower?

Used by the tests of deformation extremes and handy when changing the keys. Triangle pairs
are pre-filtered by bounding boxes; a pair intersects when an edge of one crosses the other
(Moller and Trumbore's ray-triangle test restricted to the edge), which finds every
crossing of two triangles that are not coplanar.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ruth_engine.face.build.layout import MOUTH_Y, mouth_curve
from ruth_engine.face.model import FIELD_NAMES, HeadModel, Part

F = NDArray[np.float64]
I = NDArray[np.int64]

EPS = 1e-9
CREASE = 0.006  # half the height of the crease where the closed lips meet (model units)


def mouth_triangles(model: HeadModel) -> dict[str, I]:
    """Triangle indices of the parts that must not cross: the visible skin round the mouth
    (lips and the skin about them, not the dark lining of the mouth), the upper and the lower
    lip's visible parts, the teeth, the tongue."""
    tri = model.triangles.astype(np.int64)
    p = model.positions
    part = model.part[tri]
    inner = model.fields[:, FIELD_NAMES.index("inner")][tri].max(axis=1)
    centre = p[tri].mean(axis=1)
    near = ((np.abs(centre[:, 0]) < 0.32) & (np.abs(centre[:, 1] + 0.5) < 0.16)
            & (centre[:, 2] > 0.55))
    skin = np.all(part == Part.SKIN, axis=1) & (inner < 0.0) & near
    # the lips' outer surfaces (facing forward at rest), not the lining of the slit nor the
    # crease along the mouth line, where the sealed lips press together by design
    outer = skin & (model.normals[tri][:, :, 2].mean(axis=1) > 0.3)
    corners = p[tri].astype(np.float64)  # (n, 3, 3)
    dy = corners[:, :, 1] - MOUTH_Y - mouth_curve(corners[:, :, 0])  # each vertex, at rest
    return {"skin": np.nonzero(skin)[0],
            "upper": np.nonzero(outer & np.all(dy > CREASE, axis=1))[0],
            "lower": np.nonzero(outer & np.all(dy < -CREASE, axis=1))[0],
            "teeth": np.nonzero(np.all(part == Part.TEETH, axis=1))[0],
            "tongue": np.nonzero(np.all(part == Part.TONGUE, axis=1))[0]}


def _edges_cross(seg0: F, seg1: F, a: F, b: F, c: F) -> NDArray[np.bool_]:
    """Whether segments seg0-seg1 (n, 3) cross triangles a, b, c (n, 3) (row by row)."""
    d = seg1 - seg0
    e1, e2 = b - a, c - a
    h = np.cross(d, e2)
    det = np.einsum("ij,ij->i", e1, h)
    ok = np.abs(det) > EPS
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = seg0 - a
    u = inv * np.einsum("ij,ij->i", s, h)
    q = np.cross(s, e1)
    v = inv * np.einsum("ij,ij->i", d, q)
    t = inv * np.einsum("ij,ij->i", e2, q)
    out: NDArray[np.bool_] = ok & (u > EPS) & (v > EPS) & (u + v < 1 - EPS) & (t > EPS) & (t < 1 - EPS)
    return out


def crossings(pos: F, tri: I, first: I, second: I) -> I:
    """Pairs (k, 2) of triangle indices, one from ``first`` and one from ``second``, that
    cross each other (triangles sharing a vertex are not counted)."""
    if len(first) == 0 or len(second) == 0:
        return np.zeros((0, 2), np.int64)
    va, vb = pos[tri[first]], pos[tri[second]]  # (n, 3, 3), (m, 3, 3)
    lo_a, hi_a = va.min(axis=1), va.max(axis=1)
    lo_b, hi_b = vb.min(axis=1), vb.max(axis=1)
    overlap = np.all((lo_a[:, None, :] <= hi_b[None, :, :]) & (lo_b[None, :, :] <= hi_a[:, None, :]),
                     axis=2)
    ia, ib = np.nonzero(overlap)
    shared = (tri[first][ia][:, :, None] == tri[second][ib][:, None, :]).any(axis=(1, 2))
    ia, ib = ia[~shared], ib[~shared]
    hit = np.zeros(len(ia), bool)
    for x, y in ((va[ia], vb[ib]), (vb[ib], va[ia])):
        for k in range(3):
            hit |= _edges_cross(x[:, k], x[:, (k + 1) % 3], y[:, 0], y[:, 1], y[:, 2])
    return np.stack([first[ia[hit]], second[ib[hit]]], axis=1)


def mouth_crossings(model: HeadModel, pos: F) -> dict[str, int]:
    """How many triangle pairs cross, for each pair of mouth parts that must stay apart."""
    groups = mouth_triangles(model)
    tri = model.triangles.astype(np.int64)
    p = pos.astype(np.float64)
    pairs = (("skin", "teeth"), ("skin", "tongue"), ("upper", "lower"), ("teeth", "tongue"))
    return {f"{a}/{b}": len(crossings(p, tri, groups[a], groups[b])) for a, b in pairs}
