"""Round 8's ears, sideburns and hairline round the ear (docs/face.md, "Round 8: ears,
sideburns, collar"), on the field: pure numpy, no bake needed."""

from __future__ import annotations

import numpy as np

from ruth_engine.face.build import skin as S
from ruth_engine.face.build.fields import skin_fields

HAIR = 2  # skin_fields' column for the hair


def surface_out(up: float, forward: np.ndarray) -> np.ndarray:
    """How far out (along the ear's outward axis) the skin's surface lies at each point of a
    line across the ear in its plane, (n,): the first point inside the skin marching in."""
    a = np.arange(0.1, -0.1, -0.0005)
    out = np.empty(len(forward))
    for i, f in enumerate(forward):
        d = S.bald(S.ear_point(np.stack([a, np.full_like(a, up), np.full_like(a, f)], axis=1)))
        out[i] = a[np.argmax(d < 0.0)]
    return out


def test_the_ear_rolls_at_its_rim_and_has_a_ridge_before_its_bowl() -> None:
    """Across the ear from its back rim forwards: the helix (the highest), a groove, the
    antihelix's ridge, then the concha, the deepest; a flat shell has none of these."""
    f = np.arange(-0.16, 0.06, 0.004)
    h = surface_out(0.0, f)
    rim = int(np.argmax(h))
    bowl = rim + int(np.argmin(h[rim:]))
    assert h[bowl] < h[rim] - 0.03  # the concha lies 3 mm and more below the rim's top
    between = h[rim:bowl]
    groove = int(np.argmin(between[: len(between) // 2 + 1]))
    ridge = groove + int(np.argmax(between[groove:]))
    assert between[ridge] > between[groove] + 0.002  # the antihelix stands above the scapha
    assert f[rim] < f[groove] < f[ridge] < f[bowl]


def test_the_ear_is_set_from_the_brow_line_to_the_nose_base() -> None:
    g = np.mgrid[0.6:1.0:0.005, -0.45:0.4:0.005, -0.4:0.2:0.005].reshape(3, -1).T
    inside = g[S.ears(g) < 0.0]
    top, bottom = inside[:, 1].max(), inside[:, 1].min()
    assert abs(top - 0.22) < 0.05  # the brow ridge's height
    assert abs(bottom - S.NOSTRIL[1]) < 0.05  # the nose's base
    # tilted back: the top of the ear lies behind its lobe
    assert inside[inside[:, 1] > top - 0.02, 2].mean() < inside[inside[:, 1] < bottom + 0.02, 2].mean() - 0.05


def test_the_hair_keeps_off_the_ear_and_follows_it() -> None:
    """No hair's colour on the ear's front; just outside its outline above and behind it,
    hair: the hairline runs round the ear instead of across it."""
    q = np.stack(np.meshgrid(np.array([S.EAR_FACE]), np.linspace(-0.25, 0.22, 25),
                             np.linspace(-0.13, 0.1, 20)), axis=-1).reshape(-1, 3)
    on = S.ear_point(q)[S.ears(S.ear_point(q)) < 0.01]
    assert (skin_fields(on)[:, HAIR] < 0.0).all()
    # points on the head a little beyond the outline's top and back (angles round the shell's
    # centre from 40 degrees forward of the top to 100 behind it)
    (fc, bc), (rf, rb) = S.EAR_SHELL
    ang = np.radians(np.linspace(-100.0, 40.0, 15))
    grow = 1.0 + (S.EAR_HAIR_GAP + 0.04) / np.array([rf, rb]).min()
    ring = np.stack([np.full_like(ang, -0.04), bc + rb * grow * np.cos(ang), fc + rf * grow * np.sin(ang)], axis=1)
    p = S.ear_point(ring)
    # onto the skin's surface, along the ear's outward axis
    for _ in range(30):
        p = p + np.outer(-np.clip(S.solid(p), -0.01, 0.01), S.ear_point(np.array([[1.0, 0, 0]]))[0] - S.ear_point(np.zeros((1, 3)))[0])
    assert (skin_fields(p)[:, HAIR] > 0.0).mean() > 0.8


def test_the_sideburn_ends_blunt() -> None:
    """In front of the ear the hairline's bottom is flat over more than half a centimetre (a Gaussian
    drop ended the sideburn in a point)."""
    ang = np.linspace(1.2, 1.5, 121)
    p = np.stack([0.74 * np.sin(ang), np.zeros_like(ang), 0.74 * np.cos(ang)], axis=1)
    h = S.hair_height(p)
    low = h < h.min() + 0.02
    assert low.sum() * (ang[1] - ang[0]) * 0.74 > 0.09  # 9 mm and more of the bottom within 2 mm (the Gaussian: 6)
    assert h.min() < 0.1  # and it comes down to the ear's upper half
