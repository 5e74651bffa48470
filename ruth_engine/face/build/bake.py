"""Assemble the head: mesh the skin, make the parts, compute fields and deformation keys."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from ruth_engine.face.build import layout as L
from ruth_engine.face.build import locks as K
from ruth_engine.face.build import parts as P
from ruth_engine.face.build import skin as S
from ruth_engine.face.build.fields import importance, shade_field, skin_fields
from ruth_engine.face.build.mesh import I, Region, decimate, in_ellipsoid, marching, mirror_weld, refine, vertex_normals
from ruth_engine.face.build.sdf import F, gradient, smax, smoothstep
from ruth_engine.face.model import FIELD_NAMES, HeadModel, Part

import os

# 4460 asked with the regions' own budgets below (round 7, profile: the head's total as
# before, 6250), less the 400 that the free-standing locks' 520 triangles are paid with
# (locks.py; round 7, hair), and 60 more for the mouth's larger region (round 8, the face's
# front), so that the rest keeps what it had after the mouth's region took 70 faces and the
# fold's 30 of each half; and 260 more for the ears' own budgets below (round 8, ears)
SKIN_FACES = 4380
# Regions of the half mesh decimated to budgets of their own (faces of the half mesh, by the
# faces' centres): the nose (the lobule, the wings and their creases), the cheek under and
# outside the eye (the cheekbone in profile and three-quarter view), the mouth, so that the
# others do not take its triangles, and the mentolabial fold under the lower lip
# (``mesh.decimate``). A face belongs to the first region it lies in.
REGIONS = (  # (centre, radii, faces)
    ((0.06, -0.25, 0.9), (0.12, 0.14, 0.16), 190),
    ((0.52, -0.24, 0.62), (0.2, 0.15, 0.25), 100),
    ((0.0, L.MOUTH_Y, L.MOUTH_Z), (0.24, 0.1, 0.12), 170),
    ((0.0, L.MOUTH_Y - 0.12, 0.86), (0.18, 0.06, 0.1), 30),
)
MOUTH_REGION = 2
# The mouth's region also takes every face within LIP_REACH of the lips' solid, in front of
# the mouth's cavity (round 8). The ellipsoid alone stopped short of the lips' ends above and
# below the corners, where the lips blend into the muzzle; there the rest's coarse triangles
# met the region's fine ones along a line from beside the corners down to the chin, and the
# long triangles across the blend shaded as pale patches outside the corners (a "muzzle").
LIP_REACH = 0.05
LIP_REACH_FRONT = 0.6
# Round 8: budgets of the half mesh's faces for the ear, the hairline round it and the torso
# below the shoulders (``body_regions``), apart from REGIONS, whose budgets are the face's.
# With about 80 faces an ear, the ridge inside its rim did not show; the hairline round the
# ear and the sideburn's end lay across triangles about as wide as the sideburn. The torso
# under the shirt (plain cloth, about 220 faces of the half mesh before) pays for part of it.
EAR_REGION = (0.012, 280)  # faces within this of the ear's envelope (skin.ear_envelope), their faces
EAR_HAIRLINE = ((0.76, 0.0, -0.06), (0.16, 0.36, 0.3), 0.03, 70)  # near the ear (centre, radii), within this of the hairline
TORSO_REGION = (-1.8, 110)  # faces below this height, their faces


def body_regions(centres: F, faces: int) -> tuple[tuple[NDArray[np.bool_], int], ...]:
    """Round 8's decimation regions (``mesh.decimate``) of the faces whose centres (m, 3) are
    given, their budgets scaled with ``faces``."""
    def scaled(n: int) -> int:
        return n * faces // SKIN_FACES

    ear = S.ear_envelope(centres) < EAR_REGION[0]
    c, r, band, n = EAR_HAIRLINE
    hairline = in_ellipsoid(centres, c, r) & (np.abs(centres[:, 1] - S.hair_height(centres)) < band)
    torso = centres[:, 1] < TORSO_REGION[0]
    return (ear, scaled(EAR_REGION[1])), (hairline, scaled(n)), (torso, scaled(TORSO_REGION[1]))


EYE_RIM_REACH = 0.32  # how far from an eye's centre its opening's rim may need the mesh's normals
BOUNDARY_WEIGHT = 20.0  # keeps the half mesh's open edge on the mirror plane while decimating
FILTER_CENTRE = (0.0, -0.4, 0.85)  # where the skin's normals are low-passed: nose, mouth, chin
FILTER_REACH = (0.35, 0.35, 0.35)
FILTER_TOP = 0.0  # and below this height (fading in over 12 mm below it)
GRID_STEP = 0.02 if os.environ.get("RUTH_BAKE_FAST") else 0.0125
LO, HI = (-1.75, -2.72, -1.1), (1.75, 1.3, 1.12)


def closed_skin(p: F) -> F:
    return smax(S.skin(p), -(p[:, 1] + 2.7), 0.02)


@dataclass
class Assembly:
    v: F
    t: I
    n: F
    part: np.ndarray
    fields: F
    eye_index: np.ndarray
    extra: F  # per-piece coordinate (lid alpha, tongue frontness, brow position)
    side: F  # -1 or +1 for parts with a side, else sign(x)
    lid: np.ndarray  # 0 none, 1 upper, 2 lower


def eye_rim_normals(v: F, t: I, n: F) -> F:
    """Normals (n, 3) near the eyes, where the field's gradient is not to be trusted: on the
    eye openings' rims the cut and the face blend, the gradient there is short and points
    between the two, and a vertex whose normal is far from its triangles' shows as a pale or
    dark polygon (the fan round it) on the lower lid and beside the nose. There the mesh's
    own normal takes over, as far as the two disagree."""
    mesh_n = vertex_normals(v, t)
    agree = np.einsum("ij,ij->i", mesh_n, n)
    near = np.min([np.linalg.norm(v - np.asarray(c), axis=1) for c in L.EYE_CENTRES], axis=0) < EYE_RIM_REACH
    w = np.where(near, smoothstep(0.95, 0.75, agree), 0.0)[:, None]
    out = (1.0 - w) * n + w * mesh_n
    normed: F = out / np.maximum(np.linalg.norm(out, axis=1, keepdims=True), 1e-12)
    return normed


def ring_average(t: I, n: F, among: NDArray[np.bool_]) -> F:
    """Each vertex's normal averaged with those of its one ring's neighbours, over the edges
    both of whose ends are ``among`` (a vertex's own normal always counts), unit length."""
    acc = n.copy()
    for a, b in ((0, 1), (1, 2), (2, 0)):
        i, j = t[:, a], t[:, b]
        both = (among[i] & among[j])[:, None]
        np.add.at(acc, i, n[j] * both)
        np.add.at(acc, j, n[i] * both)
    out: F = acc / np.maximum(np.linalg.norm(acc, axis=1, keepdims=True), 1e-12)
    return out


def filtered_normals(v: F, t: I, n: F, plain: NDArray[np.bool_]) -> F:
    """Normals (n, 3) with the field's normals on the plain skin of the lower face averaged over
    each vertex's one ring of plain-skin neighbours. The field's gradient, sampled at the
    coarse mesh's vertices, aliases where it turns faster than the triangles are wide (the
    nose's wings meeting the cheeks, the lips' blend into the muzzle and the chin): a vertex on
    such a fillet got a normal unlike its neighbours', and the long triangles round it showed
    as a pale block. Averaging over the ring low-passes the normals to the mesh's sampling.
    Only about the nose and mouth (FILTER_CENTRE, FILTER_REACH, FILTER_TOP): elsewhere it
    flattened the ears' bowls and the jaw line in profile, and darkened the bridge's sides.
    The lips, the mouth's inside and the hair keep the field's normals (the line between the
    lips and the clumps' grooves live in them) and take no part in the plain skin's average."""
    acc = ring_average(t, n, plain)
    d2 = np.sum(((v - np.asarray(FILTER_CENTRE)) / np.asarray(FILTER_REACH)) ** 2, axis=1)
    # not up the nose's bridge, whose sides it shaded as dark lines between the eyes
    w = np.where(plain, np.exp(-d2) * smoothstep(FILTER_TOP, FILTER_TOP - 0.12, v[:, 1]), 0.0)[:, None]
    out = (1.0 - w) * n + w * acc
    normed: F = out / np.maximum(np.linalg.norm(out, axis=1, keepdims=True), 1e-12)
    return normed


HAIR_EDGE_BAND = (-0.02, 0.08)  # from just below to above the hairline, where the edge stands off


def hair_edge_normals(v: F, t: I, n: F) -> F:
    """Normals (n, 3) with those on the hair's edge over the forehead and the temples (where it
    stands off the skin: ``skin.fringe_front``, ``skin.temple_side``) averaged over each vertex's
    one ring. The edge is a steep ramp a few millimetres high, whose gradient turns faster than
    the coarse triangles are wide: sampled at the vertices it aliased, and the fringe's edge shaded
    as a jagged dark rim of small angular facets (front and three-quarter view)."""
    acc = ring_average(t, n, np.ones(len(n), bool))
    above = v[:, 1] - S.hair_height(v)
    edge = np.minimum(S.fringe_front(v) + S.temple_side(v), 1.0)
    band = (edge > 0.05) & (above > HAIR_EDGE_BAND[0]) & (above < HAIR_EDGE_BAND[1])
    out: F = np.where(band[:, None], acc, n)
    return out


COLLAR_BAND = 0.03  # either side of the neckline, where the shirt's edge stands off


def collar_normals(v: F, t: I, n: F) -> F:
    """Normals (n, 3) with those along the shirt's neckline (``skin.shirt``) averaged over each
    vertex's one ring: the edge is a step of a few millimetres whose gradient, sampled at the
    coarse mesh's vertices, aliased into a wavy rim (as the fringe's edge did)."""
    acc = ring_average(t, n, np.ones(len(n), bool))
    band = np.abs(v[:, 1] - S.collar_height(v)) < COLLAR_BAND
    out: F = np.where(band[:, None], acc, n)
    return out


def region_masks(centres: F, faces: int = SKIN_FACES) -> tuple[Region, ...]:
    """The decimation's regions (``REGIONS``) for faces whose centres are ``centres`` (m, 3):
    which faces each takes (m,), and its budget of faces of the half mesh when the half mesh
    is decimated to ``faces // 2`` (the budgets scale with ``faces``)."""
    masks = [in_ellipsoid(centres, c, r) for c, r, _ in REGIONS]
    near_lips = (S.lips(centres) < LIP_REACH) & (centres[:, 2] > LIP_REACH_FRONT)
    masks[MOUTH_REGION] = masks[MOUTH_REGION] | near_lips
    return tuple((mask, n * faces // SKIN_FACES) for mask, (_, _, n) in zip(masks, REGIONS))


def skin_piece(step: float = GRID_STEP, faces: int = SKIN_FACES) -> P.Piece:
    # Meshed and decimated on the model's left half only (open along x = 0), then closed with
    # its mirror image: decimating the whole head made the two sides differ, and the inner
    # corner of one eye took a dark wedge the other did not. Re-projection onto the field puts
    # the mirrored half on the right side's own surface (the hair's parting is not symmetric).
    v, t = marching(closed_skin, (0.0, LO[1], LO[2]), HI, step)
    centres = v[t].mean(axis=1)
    regions = region_masks(centres, faces) + body_regions(centres, faces)
    v, t = decimate(v, t, faces // 2, importance(v), boundary_weight=BOUNDARY_WEIGHT, regions=regions)
    v, t = mirror_weld(v, t)
    v = refine(closed_skin, v)
    g = gradient(closed_skin, v)
    n = eye_rim_normals(v, t, g / np.maximum(np.linalg.norm(g, axis=1, keepdims=True), 1e-12))
    f = skin_fields(v)
    n = filtered_normals(v, t, n, (f[:, 0] <= 0.0) & (f[:, 1] <= 0.0) & (f[:, 2] <= 0.0))
    n = hair_edge_normals(v, t, n)
    n = collar_normals(v, t, n)
    z = np.zeros(len(v))
    return P.Piece(v, t, n, z, z, z)


BURIED = -0.003  # a lock's triangle with every corner this deep in the hair's shell is dropped


def locks_piece() -> P.Piece:
    """The free-standing locks, less their triangles buried in the hair's shell (about a tenth:
    the roots and the undersides near them), which the depth test would only reject."""
    v, t, n = K.mesh_locks()
    t = t[~(S.solid(v)[t] < BURIED).all(axis=1)]
    used, t = np.unique(t, return_inverse=True)
    v, n, t = v[used], n[used], t.reshape(-1, 3)
    z = np.zeros(len(v))
    return P.Piece(v, t, n, z, z, z)


LOCK_FIELDS = (-1.0, -1.0, 1.0, -1.0, 0.0)  # lip, inner, hair, cloth, blush: hair all over


def assemble(skin: P.Piece, locks: P.Piece | None = None) -> Assembly:
    """The skin, the free-standing locks (part of the skin, coloured as hair all over), the
    eyes, lids, teeth, tongue and brows, in one set of arrays."""
    pieces: list[tuple[P.Piece, Part, int, int, float]] = [(skin, Part.SKIN, -1, 0, 0.0)]
    if locks is not None:
        pieces.append((locks, Part.SKIN, -1, 0, 0.0))
    for e, c in enumerate(L.EYE_CENTRES):
        side = -1.0 if c[0] < 0 else 1.0
        pieces.append((P.eyeball(c), Part.EYE, e, 0, side))
        pieces.append((P.lid(c, int(side), upper=True), Part.LID, -1, 1, side))
        pieces.append((P.lid(c, int(side), upper=False), Part.LID, -1, 2, side))
    pieces.append((P.teeth(upper=True), Part.TEETH, -1, 0, 0.0))
    pieces.append((P.teeth(upper=False), Part.TEETH, -1, 3, 0.0))  # lid code 3: lower teeth
    pieces.append((P.tongue(), Part.TONGUE, -1, 0, 0.0))
    for side in (-1, 1):
        pieces.append((P.brow(closed_skin, side), Part.BROW, -1, 0, float(side)))
    vs, ts, ns, parts, fields, eyes, extra, sides, lids = [], [], [], [], [], [], [], [], []
    base = 0
    for pc, part, eye, lid, side in pieces:
        k = len(pc.v)
        vs.append(pc.v)
        ts.append(pc.t + base)
        ns.append(pc.n)
        parts.append(np.full(k, int(part), np.int8))
        f = np.zeros((k, len(FIELD_NAMES)))
        if pc is locks:
            f[:, :5] = LOCK_FIELDS
            f[:, 7] = K.lock_shade(pc.v)
        elif part == Part.SKIN:
            f[:, :5] = skin_fields(pc.v)
            f[:, 7] = shade_field(pc.v)
        f[:, 5] = pc.iris
        f[:, 6] = pc.lash
        f[:, 4] = np.where(part == Part.SKIN, f[:, 4], 0.0)
        fields.append(f)
        eyes.append(np.full(k, eye, np.int8))
        extra.append(pc.extra)
        sides.append(np.full(k, side) if side else np.sign(pc.v[:, 0]))
        lids.append(np.full(k, lid, np.int8))
        base += k
    return Assembly(np.concatenate(vs), np.concatenate(ts), np.concatenate(ns), np.concatenate(parts),
                    np.concatenate(fields), np.concatenate(eyes), np.concatenate(extra),
                    np.concatenate(sides), np.concatenate(lids))


def head_weight(v: F) -> F:
    return smoothstep(L.NECK_FADE[0], L.NECK_FADE[1], v[:, 1])


def build(step: float = GRID_STEP, faces: int = SKIN_FACES, verbose: bool = True) -> HeadModel:
    from ruth_engine.face.build.keys import Masks, all_keys_of, seal

    t0 = time.perf_counter()
    sk = skin_piece(step, faces)
    a = assemble(sk, locks_piece())
    if verbose:
        print(f"geometry: {len(a.v)} vertices, {len(a.t)} triangles ({time.perf_counter() - t0:.1f} s)")
    masks = Masks(a)
    names, kdef, kval, koff = all_keys_of(masks)
    a.v = a.v + seal(masks)  # the rest mouth is sealed (keys are offsets, made on the open slit)
    base_mesh_n = vertex_normals(a.v, a.t)
    knrm = np.stack([vertex_normals(a.v + o, a.t) - base_mesh_n for o in koff]) if len(koff) else koff
    if verbose:
        print(f"keys: {len(kval)} ({time.perf_counter() - t0:.1f} s)")
    f32 = np.float32
    return HeadModel(
        positions=a.v.astype(f32), normals=a.n.astype(f32), triangles=a.t.astype(np.uint32),
        part=a.part, fields=a.fields.astype(f32), deformations=names,
        key_deformation=np.asarray(kdef, np.int16), key_value=np.asarray(kval, f32),
        key_offsets=np.asarray(koff, f32), key_normal_offsets=np.asarray(knrm, f32),
        eye_index=a.eye_index, eye_centres=np.asarray(L.EYE_CENTRES, f32),
        head_weight=head_weight(a.v).astype(f32), neck_pivot=np.asarray(L.NECK_PIVOT, f32))
