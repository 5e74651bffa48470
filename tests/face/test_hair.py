"""The hair (issue 12, seventh round): a rounded top without a ridge along its middle, the nape
thinning out on the neck, and free-standing locks that are closed, outward-wound meshes whose
tips stand clear of the hair's shell. The skin's field and the locks' sweep are pure numpy: no
scikit-image or pymeshlab needed."""

from __future__ import annotations

import numpy as np

from ruth_engine.face.build import locks as K
from ruth_engine.face.build import skin as S
from ruth_engine.face.build.mesh import signed_volume


def top_height(x: np.ndarray, z: np.ndarray) -> np.ndarray:
    """The height (n,) where vertical lines at (x, z) leave the skin and hair."""
    lo, hi = np.full(len(x), 0.5), np.full(len(x), 1.6)
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        inside = S.solid(np.stack([x, mid, z], axis=1)) < 0.0
        lo, hi = np.where(inside, mid, lo), np.where(inside, hi, mid)
    return lo


def test_the_top_has_no_ridge_along_its_middle() -> None:
    # in front of the crown, the middle stands no more than 3 mm above the mean of the points
    # 12 mm either side (the top's curvature gives under 1 mm); the sixth round's head had a
    # ridge of 8 to 11 mm there, which from the front read as a cap's point
    x = np.array([-0.12, 0.0, 0.12])
    for z in (0.0, 0.1):
        h = top_height(x, np.full(3, z))
        assert h[1] - 0.5 * (h[0] + h[2]) < 0.03, (z, h)


def test_the_hair_lies_on_the_neck_at_the_nape() -> None:
    # at the back, 3 cm above the nape's hairline, the hair covers the neck's back: the point
    # just outside the bald skin there lies inside the hair (on the cranium alone, the hair
    # stopped under the skull and left the neck bare up to it)
    y = -0.62
    z = np.linspace(-0.2, -1.0, 400)
    p = np.stack([np.zeros_like(z), np.full_like(z, y), z], axis=1)
    skin_back = p[np.argmax(S.bald(p) > 0.0)]  # where a line back from inside leaves the skin
    assert S.hair_height(skin_back[None])[0] < y - 0.02
    assert S.hair(skin_back[None] + [0.0, 0.0, -0.005])[0] < 0.0


def test_every_lock_is_a_closed_mesh_wound_outward() -> None:
    for lock in K.LOCKS:
        v, t = K.lock_mesh(lock)
        edges = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
        forward = {tuple(e) for e in edges}
        assert len(forward) == len(edges)  # no edge used twice the same way
        assert all((b, a) in forward for a, b in edges)  # each has its twin the other way
        assert signed_volume(v, t) > 0.0


def test_the_locks_tips_stand_clear_of_the_hair() -> None:
    # each lock's tip at least 2 mm off the shell, and each lock's root buried in it
    for lock in K.LOCKS:
        pts, _, _ = K.path(lock)
        assert S.solid(pts[-1:])[0] > 0.02, lock
        assert S.solid(pts[:1])[0] < 0.0, lock
