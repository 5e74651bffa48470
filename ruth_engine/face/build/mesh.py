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


def decimate(v: F, t: I, faces: int, importance: F) -> tuple[F, I]:
    """Quality-weighted quadric decimation: high ``importance`` keeps detail."""
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.add_mesh(pymeshlab.Mesh(vertex_matrix=v, face_matrix=t, v_scalar_array=importance))
    ms.meshing_decimation_quadric_edge_collapse(
        targetfacenum=faces, qualitythr=0.5, preservenormal=True, preservetopology=True,
        optimalplacement=True, planarquadric=True, qualityweight=True, autoclean=True)
    ms.apply_coord_taubin_smoothing(stepsmoothnum=4)
    m = ms.current_mesh()
    return orient(np.asarray(m.vertex_matrix(), np.float64), np.asarray(m.face_matrix(), np.int64))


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
