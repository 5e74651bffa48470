"""The seventh round's build (docs/face.md, "Round 7: profile"): the shirt's geometry and its
colour share one neckline, the crease's shade stays on the nose's wings, and a decimation
region keeps its own budget of faces. The field tests are pure numpy; the decimation test
needs pymeshlab (the bake's extra) and is skipped without it."""

from __future__ import annotations

import numpy as np
import pytest

from ruth_engine.face.build import layout as L
from ruth_engine.face.build import skin as S
from ruth_engine.face.build.fields import skin_fields
from ruth_engine.face.build.mesh import in_ellipsoid

CLOTH = 3  # skin_fields' column for the clothes


def neck_points(n: int = 4000) -> np.ndarray:
    """Random points round the neck from above the collar to the shoulders' top, (n, 3)."""
    rng = np.random.default_rng(7)
    return np.column_stack([rng.uniform(-0.6, 0.6, n), rng.uniform(-1.45, -1.0, n), rng.uniform(-0.6, 0.5, n)])


def test_the_shirt_stands_off_exactly_where_its_colour_is() -> None:
    p = neck_points()
    cloth = skin_fields(p)[:, CLOTH]
    lift = S.shirt(p)
    assert np.all(lift[cloth <= 0.0] == 0.0)  # no bump of skin above the neckline
    assert np.all(lift[cloth > S.COLLAR_RAMP] >= S.SHIRT_THICKNESS)


def test_the_neckline_is_low_and_round_at_the_front_and_level_behind() -> None:
    x = np.linspace(0.0, 0.6, 13)
    front = S.collar_height(np.column_stack([x, np.zeros_like(x), np.full_like(x, 0.3)]))
    back = S.collar_height(np.column_stack([x, np.zeros_like(x), np.full_like(x, -0.5)]))
    assert front[0] == pytest.approx(S.COLLAR_Y - S.COLLAR_DROP)
    assert np.all(np.diff(front) >= 0.0)  # rising towards the sides
    assert front[1] - front[0] < 0.002  # a flat bottom, not a V's point
    assert np.allclose(back, S.COLLAR_Y)


def test_the_crease_shade_lies_on_the_wings_and_nowhere_else() -> None:
    rng = np.random.default_rng(3)
    near = np.asarray(S.ALA_CENTRE) + rng.uniform(-0.08, 0.08, (20000, 3))
    assert S.ala_crease(near).max() > 0.5
    far = rng.uniform(-1.0, 1.0, (5000, 3))
    far = far[np.linalg.norm(np.abs(far) - np.asarray(S.ALA_CENTRE), axis=1) > 0.2]
    assert S.ala_crease(far).max() < 1e-3


def sphere(rings: int = 60, segments: int = 120) -> tuple[np.ndarray, np.ndarray]:
    """A closed latitude-longitude unit sphere, outward wound: vertices (n, 3), triangles (m, 3)."""
    theta = np.linspace(0.0, np.pi, rings + 1)[1:-1]
    phi = np.linspace(0.0, 2.0 * np.pi, segments, endpoint=False)
    tt, pp = np.meshgrid(theta, phi, indexing="ij")
    v = np.column_stack([np.sin(tt).ravel() * np.cos(pp).ravel(), np.sin(tt).ravel() * np.sin(pp).ravel(),
                         np.cos(tt).ravel()])
    v = np.vstack([v, [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]])
    top, bottom = len(v) - 2, len(v) - 1
    idx = np.arange((rings - 1) * segments).reshape(rings - 1, segments)
    nxt = np.roll(idx, -1, axis=1)
    quads = [np.column_stack([idx[:-1].ravel(), idx[1:].ravel(), nxt[1:].ravel()]),
             np.column_stack([idx[:-1].ravel(), nxt[1:].ravel(), nxt[:-1].ravel()])]
    caps = [np.column_stack([np.full(segments, top), idx[0], nxt[0]]),
            np.column_stack([np.full(segments, bottom), nxt[-1], idx[-1]])]
    return v, np.vstack(quads + caps).astype(np.int64)


def test_a_region_keeps_its_own_budget() -> None:
    pytest.importorskip("pymeshlab")
    from ruth_engine.face.build.mesh import decimate

    v, t = sphere()
    cap = ((0.0, 0.0, 1.0), (0.5, 0.5, 0.5))

    def in_cap(w: np.ndarray, tt: np.ndarray) -> int:
        return int(in_ellipsoid(w[tt].mean(axis=1), *cap).sum())

    ones = np.ones(len(v))
    w, tt = decimate(v, t, 1000, ones)
    plain = in_cap(w, tt)  # a cap of about 6% of the area gets about 6% of the faces
    w, tt = decimate(v, t, 1000, ones, regions=((in_ellipsoid(v[t].mean(axis=1), *cap), 300),))
    assert abs(len(tt) - 1000) <= 20
    assert plain < 150 and abs(in_cap(w, tt) - 300) <= 45


def front_point(x: float, y: float) -> np.ndarray:
    """The skin's frontmost point at (x, y): the first zero of the field along -z, (1, 3)."""
    z = np.linspace(1.2, 0.0, 2401)
    p = np.column_stack([np.full_like(z, x), np.full_like(z, y), z])
    return p[np.argmax(S.skin(p) < 0.0)][None, :]


def test_the_mouths_region_reaches_round_the_lips_ends_and_the_fold_has_its_own() -> None:
    """Round 8: the mouth's region is its ellipsoid and the skin near the lips, so that the lips'
    blend into the muzzle above and below the corners is not left to the coarse rest (where it
    shaded as pale patches outside the corners, and the region's edge as a "muzzle" line)."""
    from ruth_engine.face.build.bake import MOUTH_REGION, REGIONS, region_masks

    mouth, fold = MOUTH_REGION, MOUTH_REGION + 1
    for x, y in ((0.2, -0.43), (0.17, -0.57)):  # above the upper lip's end, below the lower's
        p = front_point(x, y)
        assert not in_ellipsoid(p, *REGIONS[mouth][:2])[0]
        assert region_masks(p)[mouth][0][0]
    under = front_point(0.12, -0.63)  # the mentolabial fold, off the lips
    masks = region_masks(under)
    assert not masks[mouth][0][0] and masks[fold][0][0]
    cheek = front_point(0.35, -0.3)
    assert not any(mask[0] for mask, _ in region_masks(cheek)[mouth:])
    budgets = [n for _, n in region_masks(cheek)]
    assert budgets == [n for _, _, n in REGIONS]


def test_the_cheeks_turn_back_from_the_nose_and_nothing_moves_by_the_eyes_and_mouth() -> None:
    """Round 8: the face's front was within about 2 mm of one plane from the nose's side to
    below the pupils (flat from the front); the cheeks' set-back turns it away towards the
    cheekbones, and leaves the eyes' rims, the mouth's corners and the nose's side alone."""
    drop = front_point(0.15, -0.3)[0, 2] - front_point(0.3, -0.3)[0, 2]
    assert drop > 0.035  # 3.5 mm (2.1 before)
    eye_rim = np.asarray(L.EYE_CENTRES[1]) + np.array([0.0, -0.12, 0.12])
    corner = np.array([L.MOUTH_HALF_WIDTH, L.MOUTH_Y + L.MOUTH_UPTURN, L.MOUTH_Z])
    nose_side = np.array([0.09, -0.25, 0.85])
    # under half a millimetre of the set-back
    assert np.all(S.cheek_setback(np.stack([eye_rim, corner, nose_side])) * S.CHEEK_SETBACK < 0.005)
    assert S.cheek_setback(np.array([[0.35, -0.3, 0.78]]))[0] > 0.5
