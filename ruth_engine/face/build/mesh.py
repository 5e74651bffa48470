"""Meshing: marching cubes on a sampled field, orientation, decimation, clean-up."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from ruth_engine.face.build.sdf import F, SdfFn, project

I = NDArray[np.int64]


def sample(f: SdfFn, lo: tuple[float, float, float], hi: tuple[float, float, float], step: float) -> F:
    """Field values on a regular grid, shape (nx, ny, nz), computed a slab at a time."""
    axes = [np.arange(a, b + step / 2, step) for a, b in zip(lo, hi)]
    yy, zz = np.meshgrid(axes[1], axes[2], indexing="ij")
    out = np.empty((len(axes[0]), len(axes[1]), len(axes[2])))
    for i, x in enumerate(axes[0]):
        pts = np.stack([np.full(yy.size, x), yy.ravel(), zz.ravel()], axis=1)
        out[i] = f(pts).reshape(yy.shape)
    return out


def marching(f: SdfFn, lo: tuple[float, float, float], hi: tuple[float, float, float], step: float) -> tuple[F, I]:
    from skimage.measure import marching_cubes

    vol = sample(f, lo, hi, step)
    v, t, _, _ = marching_cubes(vol, 0.0, spacing=(step, step, step))  # type: ignore[no-untyped-call,unused-ignore]  # typed only where scikit-image (bake-only) is installed
    return orient(np.asarray(v, np.float64) + np.asarray(lo), np.asarray(t, np.int64))


def signed_volume(v: F, t: I) -> float:
    a, b, c = v[t[:, 0]], v[t[:, 1]], v[t[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def orient(v: F, t: I) -> tuple[F, I]:
    """Wind a closed mesh so its faces point outward (positive signed volume)."""
    if signed_volume(v, t) < 0:
        t = t[:, ::-1].copy()
    return v, t


Region = tuple[NDArray[np.bool_], int]  # which faces (m,) of the full mesh, and their budget of faces
PRE_FACTOR = 4  # with regions, the whole mesh is first decimated to this many times ``faces``


def decimate(v: F, t: I, faces: int, importance: F, boundary_weight: float = 1.0,
             regions: tuple[Region, ...] = ()) -> tuple[F, I]:
    """Quality-weighted quadric decimation: high ``importance`` keeps detail; a high
    ``boundary_weight`` keeps an open mesh's boundary where it is (it may still lose vertices).

    With ``regions``, each region is decimated by itself to its own budget of faces and the
    rest of the mesh to what is left (``faces`` in all): the quality weights scale the quadric
    error, which is next to nothing on a gently curved surface (a cheek), so weights alone
    cannot buy a region triangles without taking them from the sharp places (the mouth).
    Meshlab does not move the vertices of unselected faces, so a region's border keeps the
    density of the mesh it was cut from: the whole is first decimated to ``PRE_FACTOR`` times
    ``faces``, where the borders are a little finer than the final mesh and each region still
    has more faces than its budget."""
    import pymeshlab

    region_id = np.zeros(len(t))
    for k, (mask, _) in enumerate(regions, start=1):
        region_id[mask & (region_id == 0)] = k
    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=v, face_matrix=t, v_scalar_array=importance,
                               f_scalar_array=region_id))
    opts = dict(qualitythr=0.5, preservenormal=True, preservetopology=True, optimalplacement=True,
                planarquadric=True, qualityweight=True, autoclean=True, boundaryweight=boundary_weight)
    if not regions:
        ms.meshing_decimation_quadric_edge_collapse(targetfacenum=faces, **opts)
    else:
        ms.meshing_decimation_quadric_edge_collapse(targetfacenum=PRE_FACTOR * faces, **opts)
        budgets = [b for _, b in regions]
        budgets.insert(0, faces - sum(budgets))
        for k, budget in enumerate(budgets):
            # with ``selected``, meshlab's target counts the selected faces
            ms.compute_selection_by_condition_per_face(condselect=f"(fq > {k - 0.5}) && (fq < {k + 0.5})")
            ms.meshing_decimation_quadric_edge_collapse(targetfacenum=budget, selected=True, **opts)
        ms.set_selection_none()
    ms.apply_coord_taubin_smoothing(stepsmoothnum=4)
    m = ms.current_mesh()
    return orient(np.asarray(m.vertex_matrix(), np.float64), np.asarray(m.face_matrix(), np.int64))


def in_ellipsoid(p: F, centre: tuple[float, float, float], radii: tuple[float, float, float]) -> NDArray[np.bool_]:
    """Which points (n, 3) lie inside the ellipsoid, (n,)."""
    inside: NDArray[np.bool_] = np.sum(((p - np.asarray(centre)) / np.asarray(radii)) ** 2, axis=1) < 1.0
    return inside


def boundary_vertices(t: I, n: int) -> NDArray[np.bool_]:
    """Which of ``n`` vertices lie on an edge that only one triangle uses."""
    e = np.sort(np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]]), axis=1)
    u, count = np.unique(e, axis=0, return_counts=True)
    out = np.zeros(n, bool)
    out[u[count == 1].ravel()] = True
    return out


def mirror_weld(v: F, t: I) -> tuple[F, I]:
    """Close a half mesh (x >= 0, open along x = 0) with its mirror image: the seam's vertices
    are put on x = 0 and shared, the mirrored triangles wound the other way. The whole is then
    exactly symmetric, so the two sides of the face decimate alike."""
    seam = boundary_vertices(t, len(v))
    # a triangle with every corner on the seam would lie on its own mirror image
    t = t[~seam[t].all(axis=1)]
    used = np.zeros(len(v), bool)
    used[t.ravel()] = True
    renumber = np.cumsum(used) - 1
    v, t, seam = v[used].copy(), renumber[t], seam[used]
    v[seam, 0] = 0.0
    if np.any(v[~seam, 0] <= 1e-6):
        raise ValueError("a vertex off the seam lies on the mirror plane")
    other = np.flatnonzero(~seam)
    index = np.arange(len(v))
    index[other] = len(v) + np.arange(len(other))
    w = v[other].copy()
    w[:, 0] = -w[:, 0]
    tm = index[t][:, ::-1]
    return np.concatenate([v, w]), np.concatenate([t, tm])


def refine(f: SdfFn, v: F) -> F:
    return project(f, v, steps=3)


def vertex_normals(v: F, t: I) -> F:
    """Area-weighted vertex normals, unit length; shape (n, 3)."""
    fn = np.cross(v[t[:, 1]] - v[t[:, 0]], v[t[:, 2]] - v[t[:, 0]])
    n = np.zeros_like(v)
    for k in range(3):
        np.add.at(n, t[:, k], fn)
    out: F = n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-12)
    return out
