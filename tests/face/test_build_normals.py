"""The bake's low-pass of the skin's normals about the nose and mouth (bake.filtered_normals,
issue 12's fifth round): an outlying normal on the plain skin is pulled towards its ring's,
while the lips (not plain), vertices far from the mouth and vertices up the nose's bridge keep
the field's normals. Pure numpy: no scikit-image or pymeshlab needed."""

from __future__ import annotations

import numpy as np

from ruth_engine.face.build.bake import FILTER_CENTRE, FILTER_TOP, filtered_normals


def fan(centre: tuple[float, float, float], tilt: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A vertex at ``centre`` ringed by six neighbours 5 mm away, all facing +z, except the
    centre's normal, tilted by ``tilt`` radians towards +y (an aliased gradient)."""
    ang = np.linspace(0.0, 2.0 * np.pi, 7)[:-1]
    ring = np.stack([0.05 * np.cos(ang), 0.05 * np.sin(ang), np.zeros(6)], axis=1)
    v = np.vstack([np.zeros(3), ring]) + np.asarray(centre)
    t = np.array([[0, 1 + k, 1 + (k + 1) % 6] for k in range(6)], np.int64)
    n = np.tile([0.0, 0.0, 1.0], (7, 1))
    n[0] = [0.0, np.sin(tilt), np.cos(tilt)]
    return v, t, n


def angle_to_z(n: np.ndarray) -> float:
    return float(np.degrees(np.arccos(np.clip(n[2] / np.linalg.norm(n), -1.0, 1.0))))


def test_an_outlying_normal_by_the_mouth_is_pulled_towards_its_ring() -> None:
    v, t, n = fan(FILTER_CENTRE, np.radians(50.0))
    out = filtered_normals(v, t, n, np.ones(7, bool))
    assert angle_to_z(out[0]) < 15.0  # from 50 degrees
    assert np.allclose(np.linalg.norm(out, axis=1), 1.0)


def test_lips_far_vertices_and_the_bridge_keep_the_fields_normals() -> None:
    v, t, n = fan(FILTER_CENTRE, np.radians(50.0))
    plain = np.ones(7, bool)
    plain[0] = False  # a lip vertex
    assert np.allclose(filtered_normals(v, t, n, plain), n)
    far = (FILTER_CENTRE[0] + 1.0, FILTER_CENTRE[1], FILTER_CENTRE[2] - 0.5)  # the cheek by the ear
    v, t, n = fan(far, np.radians(50.0))
    assert angle_to_z(filtered_normals(v, t, n, np.ones(7, bool))[0]) > 45.0
    bridge = (0.0, FILTER_TOP + 0.06, FILTER_CENTRE[2])
    v, t, n = fan(bridge, np.radians(50.0))
    assert np.allclose(filtered_normals(v, t, n, np.ones(7, bool))[0], n[0])
