"""The head's lights per camera (ruth_engine.render.lighting) and the shade field the
shader darkens hollows by (ruth_engine.face.build.fields.shade_field): no OpenGL needed."""

from __future__ import annotations

import numpy as np

from ruth_engine.face.build import layout as L
from ruth_engine.face.build import skin as S
from ruth_engine.face.build.fields import shade_field
from ruth_engine.face.build.sdf import project
from ruth_engine.face.model import FIELD_NAMES, Part, load_head
from ruth_engine.render import lighting
from ruth_engine.render.camera import view_matrix


def _scene(direction: np.ndarray, view: str) -> np.ndarray:
    """A view-space direction in the scene's frame."""
    out: np.ndarray = view_matrix(view)[:3, :3].T.astype(np.float64) @ direction
    return out


def test_the_front_view_keeps_the_portrait_key() -> None:
    key = lighting.key_light(view_matrix("front"))
    np.testing.assert_allclose(key, lighting.KEY_VIEW, atol=1e-5)


def test_in_profile_the_key_lights_the_face_from_its_front() -> None:
    """Seen from the model's left, a key that followed the camera would light the cheek
    head-on (flat); the partly fixed key comes from the face's front side instead."""
    key = _scene(lighting.key_light(view_matrix("profile")), "profile")
    following = _scene(np.asarray(lighting.KEY_VIEW), "profile")
    assert key[0] < following[0] - 0.3  # much less from the side the camera is on
    assert key[2] > following[2] + 0.1  # more from in front of the face
    assert abs(np.linalg.norm(key) - 1.0) < 1e-5


def test_the_crown_is_where_the_view_puts_it() -> None:
    vm = view_matrix("three-quarter")
    expected = (vm @ np.array([*L.HAIR_CROWN, 1.0]))[:3]
    np.testing.assert_allclose(lighting.crown(vm), expected, atol=1e-5)


def test_the_shade_field_darkens_the_ear_bowls_nostrils_and_hair_grooves_only() -> None:
    # on the concha's floor, and on the rim's top (the helix), in the ear's frame
    bowl = project(S.bald, S.ear_point(np.array([[S.EAR_FACE - 0.01, -0.05, 0.03]])))
    rim = project(S.bald, S.ear_point(np.array([[S.EAR_FACE + 0.03, 0.0, -0.13]])))
    cheek = np.array([[0.45, -0.3, 0.55]])
    tip = np.array([[0.0, -0.222, 1.06]])  # the front of the nose's tip
    assert shade_field(cheek)[0] == 0.0
    assert shade_field(tip)[0] == 0.0
    assert S.ear_cavity(bowl)[0] > 0.8
    assert S.ear_cavity(rim)[0] < 0.1
    nostrils = np.array([[-S.NOSTRIL[0], *S.NOSTRIL[1:]], S.NOSTRIL])
    np.testing.assert_array_equal(shade_field(nostrils), 1.0)
    # round the head at the back, above the hairline: grooves (dark) and crests (not)
    ang = np.linspace(2.4, 3.9, 200)
    back = np.stack([0.8 * np.sin(ang), np.full_like(ang, 0.4), 0.8 * np.cos(ang) - 0.01], axis=1)
    f = shade_field(back)
    assert f.max() > 0.8 and f.min() < 0.1


def test_the_baked_head_carries_the_shade_field_on_the_skin_only() -> None:
    m = load_head()
    shade = m.fields[:, FIELD_NAMES.index("spare")]
    skin = m.part == int(Part.SKIN)
    assert np.all(shade[~skin] == 0.0)
    assert 0.0 <= shade[skin].min() and shade[skin].max() <= 1.0
    assert np.count_nonzero(shade[skin] > 0.5) > 50  # the grooves and bowls are in the bake
