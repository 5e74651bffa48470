"""Face parameters -> deformed vertex positions and normals (numpy, vectorised).

Each deformation's offset is a piecewise-linear function of its parameter through key
offsets (the paper's Model section): between keys at values t0 < t1 the offset is the
linear blend of theirs, and at 0 it is zero. All deformations together reduce to one
weight vector over every key and one product with the stacked key offsets; normals blend
the keys' precomputed normal offsets the same way. Then the eyes turn, and the head turns
and moves about the neck pivot, the effect fading down the neck by ``head_weight``.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from numpy.typing import NDArray

from ruth_engine.face.build.layout import JAW_OPEN_DEG, TONGUE_OUT_JAW_DEG
from ruth_engine.face.model import HeadModel, Part
from ruth_engine.face.params import DEFORMATIONS, FaceParams
from ruth_engine.face.rigid import axis_angle, euler, rotate_weighted

F32 = NDArray[np.float32]
F64 = NDArray[np.float64]


@lru_cache(maxsize=4)
def _key_table(model: HeadModel) -> tuple[NDArray[np.int64], F64, F64, F64, NDArray[np.bool_]]:
    """What key_weights needs of the model, made once: each key's deformation index, its
    value t, the previous and next key values of its deformation, whether a next one exists."""
    index = np.array([DEFORMATIONS.index(model.deformations[i]) for i in model.key_deformation], np.int64)
    t = model.key_value.astype(np.float64)
    same_prev = np.r_[False, model.key_deformation[1:] == model.key_deformation[:-1]]
    same_next = np.r_[model.key_deformation[:-1] == model.key_deformation[1:], False]
    t_prev = np.where(same_prev, np.r_[0.0, t[:-1]], 0.0)
    t_next = np.where(same_next, np.r_[t[1:], 2.0], 2.0)
    return index, t, t_prev, t_next, same_next


def key_weights(model: HeadModel, values: F64) -> F64:
    """Weight of each key for deformation values (len(DEFORMATIONS),): shape (n_keys,).

    For deformation d with keys at t_1 < ... < t_K = 1 (and an implicit zero key at 0),
    key k's weight is the hat function rising on [t_{k-1}, t_k] and falling on [t_k, t_{k+1}].
    """
    index, t, t_prev, t_next, same_next = _key_table(model)
    p = np.clip(values[index], 0.0, 1.0)
    rise = (p - t_prev) / (t - t_prev)
    fall = np.where(same_next, (t_next - p) / (t_next - t), 1.0)
    w: F64 = np.clip(np.minimum(rise, fall), 0.0, 1.0)
    return w


_JAW = DEFORMATIONS.index("jaw")
_TONGUE_UP = DEFORMATIONS.index("tongue_up")
_TONGUE_OUT = DEFORMATIONS.index("tongue_out")
_TUCK_LOWER = DEFORMATIONS.index("tuck_lower")


def effective_values(params: FaceParams) -> F64:
    """The deformation values the keys are driven by (len(DEFORMATIONS),): the parameters,
    except that the tongue cannot both curl up to the palate and come out between the teeth,
    so ``tongue_out`` takes over from ``tongue_up`` (tongue_up * max(0, 1 - 2 tongue_out));
    the lower lip cannot tuck under the upper incisors while the tongue lies out between
    them, so ``tongue_out`` takes over from ``tuck_lower`` too (tuck_lower * (1 - tongue_out));
    and the jaw opens no further than its own full opening, however much of it tongue_out
    (which parts the jaw a little to let the tongue through) has already used. Every other
    deformation acts alone; with these rules any combination of extremes keeps the tongue,
    teeth and lips apart (tests/face/test_extremes.py)."""
    return effective_deformations(np.array(params.deformation_values()))


def effective_deformations(raw: F64) -> F64:
    """:func:`effective_values` of deformation values (len(DEFORMATIONS),) as they are
    (exporters sample the parameters as arrays)."""
    values: F64 = np.array(raw, dtype=np.float64)
    out = values[_TONGUE_OUT]
    values[_TONGUE_UP] *= max(0.0, 1.0 - 2.0 * out)
    values[_TUCK_LOWER] *= max(0.0, 1.0 - out)
    used = TONGUE_OUT_JAW_DEG / JAW_OPEN_DEG * min(1.0, 4.0 * out)
    values[_JAW] = min(values[_JAW], 1.0 - used)
    return values


@lru_cache(maxsize=4)
def _flat_keys(model: HeadModel) -> tuple[F32, F32]:
    """The key offsets and normal offsets as (n_keys, n_vertices * 3) matrices."""
    k = len(model.key_value)
    return (np.ascontiguousarray(model.key_offsets.reshape(k, -1), np.float32),
            np.ascontiguousarray(model.key_normal_offsets.reshape(k, -1), np.float32))


def blend(model: HeadModel, params: FaceParams) -> tuple[F32, F32]:
    """Positions and (unnormalised) normals after the keyed deformations only."""
    w = key_weights(model, effective_values(params))
    active = np.nonzero(w > 0.0)[0]
    if not len(active):
        return model.positions.copy(), model.normals.copy()
    wa = w[active].astype(np.float32)
    offsets, normal_offsets = _flat_keys(model)
    pos = (wa @ offsets[active]).reshape(-1, 3)
    pos += model.positions
    nrm = (wa @ normal_offsets[active]).reshape(-1, 3)
    nrm += model.normals
    return pos, nrm


# How far the lids follow the eyes' vertical turn (the upper lid rides with the gaze, the lower
# one less), so looking down lowers the upper lid and looking up lifts it: no staring sclera
# above the iris, no lid over the pupil.
LID_FOLLOW_UPPER = 0.75
LID_FOLLOW_LOWER = 0.35


@lru_cache(maxsize=4)
def lid_groups(model: HeadModel) -> tuple[tuple[int, NDArray[np.int64], bool], ...]:
    """The four lid shells as (eye 0 or 1, vertex indices, is the upper lid): the connected
    pieces of the LID part, told apart by side and by where their front lies."""
    lids = np.nonzero(model.part == Part.LID)[0]
    if len(lids) == 0:
        return ()
    label = np.arange(model.n_vertices)
    tri = model.triangles[np.all(np.isin(model.triangles, lids), axis=1)].astype(np.int64)
    while True:  # propagate the smallest label across triangles until nothing changes
        low = label[tri].min(axis=1)
        new = label.copy()
        for k in range(3):
            np.minimum.at(new, tri[:, k], low)
        new = new[new]
        if np.array_equal(new, label):
            break
        label = new
    groups = []
    for root in np.unique(label[lids]):
        idx = lids[label[lids] == root]
        eye = 0 if model.positions[idx, 0].mean() < 0 else 1
        c = model.eye_centres[eye]
        front = idx[model.positions[idx, 2] > c[2] + 0.08]
        upper = bool(len(front) and model.positions[front, 1].mean() > c[1])
        groups.append((eye, idx, upper))
    return tuple(groups)


@lru_cache(maxsize=4)
def _eye_vertices(model: HeadModel) -> tuple[NDArray[np.int64] | slice, ...]:
    """Each eye's vertices: a slice where they are contiguous (as baked), else indices."""
    out: list[NDArray[np.int64] | slice] = []
    for e in range(2):
        idx = np.nonzero(model.eye_index == e)[0]
        contiguous = len(idx) and idx[-1] - idx[0] + 1 == len(idx)
        out.append(slice(int(idx[0]), int(idx[-1]) + 1) if contiguous else idx)
    return tuple(out)


def turn_eyes(model: HeadModel, pos: F32, nrm: F32, params: FaceParams) -> None:
    if params.eye_yaw == 0.0 and params.eye_pitch == 0.0:
        return
    rot = euler(-params.eye_pitch, params.eye_yaw, 0.0).astype(np.float32).T
    for e, sel in enumerate(_eye_vertices(model)):
        c = model.eye_centres[e]
        pos[sel] = (pos[sel] - c) @ rot + c
        nrm[sel] = nrm[sel] @ rot
    if params.eye_pitch == 0.0:
        return
    rots = {upper: euler(-params.eye_pitch * follow, 0.0, 0.0).astype(np.float32).T
            for upper, follow in ((True, LID_FOLLOW_UPPER), (False, LID_FOLLOW_LOWER))}
    for e, idx, upper in lid_groups(model):
        lid_rot = rots[upper]
        c = model.eye_centres[e]
        pos[idx] = (pos[idx] - c) @ lid_rot + c
        nrm[idx] = nrm[idx] @ lid_rot


def move_head(model: HeadModel, pos: F32, nrm: F32, params: FaceParams) -> tuple[F32, F32]:
    rot = euler(params.head_pitch, params.head_yaw, params.head_roll)
    axis, angle = axis_angle(rot)
    wgt = model.head_weight
    if angle > 0.0:
        pos = rotate_weighted(pos - model.neck_pivot, axis, angle, wgt) + model.neck_pivot
        nrm = rotate_weighted(nrm, axis, angle, wgt)
    if params.head_forward or params.head_side:
        shift = np.array([params.head_side, 0.0, params.head_forward], np.float32) * 0.1  # cm
        pos = pos + wgt[:, None] * shift
    return pos.astype(np.float32), nrm


def deform(model: HeadModel, params: FaceParams) -> tuple[F32, F32]:
    """Deformed positions (n_vertices, 3) and unit normals (n_vertices, 3) for one frame."""
    pos, nrm = blend(model, params)
    turn_eyes(model, pos, nrm, params)
    pos, nrm = move_head(model, pos, nrm, params)
    length = np.sqrt(np.einsum("ij,ij->i", nrm, nrm))
    nrm /= np.maximum(length, 1e-12)[:, None]
    return pos, nrm
