"""Deformation maths without OpenGL: piecewise-linear keys, continuity, ranges, rigid parts."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ruth_engine.face import DEFORMATIONS, FaceParams, ParamError, Part, load_head, parse_params
from ruth_engine.face.deform import deform
from ruth_engine.face.deform import blend, key_weights
from ruth_engine.face.params import PARAMETER_NAMES

MODEL = load_head()
unit = st.floats(0.0, 1.0, allow_nan=False)


def offsets(name: str, value: float) -> np.ndarray:
    pos, _ = blend(MODEL, FaceParams(**{name: value}))
    return pos - MODEL.positions


def keys_of(name: str) -> list[float]:
    i = MODEL.deformations.index(name)
    return [float(t) for d, t in zip(MODEL.key_deformation, MODEL.key_value) if d == i]


def test_model_is_about_4000_polygons_with_every_part() -> None:
    # the paper's budget (about 4000) or a few times more (issue 12: form from every side)
    assert 3500 <= MODEL.n_triangles <= 12000
    for part in Part:
        assert (MODEL.part == part).any(), part
    assert MODEL.deformations == DEFORMATIONS
    assert int(MODEL.triangles.max()) < MODEL.n_vertices


def test_skin_is_wound_outwards() -> None:
    tri = MODEL.triangles[MODEL.part[MODEL.triangles[:, 0]] == Part.SKIN].astype(np.int64)
    v = MODEL.positions.astype(np.float64)
    vol = np.einsum("ij,ij->i", v[tri[:, 0]], np.cross(v[tri[:, 1]], v[tri[:, 2]])).sum() / 6
    assert vol > 0


def test_neutral_is_the_base_geometry() -> None:
    pos, nrm = deform(MODEL, FaceParams())
    np.testing.assert_allclose(pos, MODEL.positions, atol=1e-6)
    np.testing.assert_allclose(np.linalg.norm(nrm, axis=1), 1.0, atol=1e-5)


@pytest.mark.parametrize("name", DEFORMATIONS)
def test_every_deformation_moves_something_and_is_zero_at_zero(name: str) -> None:
    assert np.abs(offsets(name, 1.0)).max() > 0.01
    assert np.abs(offsets(name, 0.0)).max() == 0.0


@pytest.mark.parametrize("name", DEFORMATIONS)
def test_offsets_are_piecewise_linear_between_keys(name: str) -> None:
    ts = [0.0] + keys_of(name)
    for a, b in zip(ts[:-1], ts[1:]):
        mid = offsets(name, (a + b) / 2)
        np.testing.assert_allclose(mid, (offsets(name, a) + offsets(name, b)) / 2, atol=1e-5)
        q = offsets(name, a + 0.25 * (b - a))
        np.testing.assert_allclose(q, 0.75 * offsets(name, a) + 0.25 * offsets(name, b), atol=1e-5)


def test_rotations_have_in_between_keys() -> None:
    assert len(keys_of("jaw")) >= 4 and len(keys_of("blink")) >= 4


@settings(max_examples=60, deadline=None)
@given(values=st.lists(unit, min_size=len(DEFORMATIONS), max_size=len(DEFORMATIONS)))
def test_key_weights_lie_in_0_1_and_sum_to_at_most_one_per_deformation(values: list[float]) -> None:
    w = key_weights(MODEL, np.array(values))
    assert ((w >= 0) & (w <= 1)).all()
    for i in range(len(DEFORMATIONS)):
        assert w[MODEL.key_deformation == i].sum() <= 1.0 + 1e-9


@settings(max_examples=40, deadline=None)
@given(name=st.sampled_from(DEFORMATIONS), p=unit, dp=st.floats(1e-4, 0.02))
def test_deformations_are_continuous(name: str, p: float, dp: float) -> None:
    q = min(1.0, p + dp)
    step = np.abs(offsets(name, q) - offsets(name, p)).max()
    slope = max(np.abs(offsets(name, t)).max() for t in (1.0,)) / min(np.diff([0.0] + keys_of(name)))
    assert step <= slope * (q - p) * 2 + 1e-6


@settings(max_examples=25, deadline=None)
@given(pitch=st.floats(-20, 20), yaw=st.floats(-20, 20), roll=st.floats(-20, 20),
       fwd=st.floats(-3, 3), side=st.floats(-3, 3))
def test_head_pose_is_rigid_on_the_head_and_still_below_the_neck(
        pitch: float, yaw: float, roll: float, fwd: float, side: float) -> None:
    pos, nrm = deform(MODEL, FaceParams(head_pitch=pitch, head_yaw=yaw, head_roll=roll,
                                        head_forward=fwd, head_side=side))
    still = MODEL.head_weight == 0
    np.testing.assert_allclose(pos[still], MODEL.positions[still], atol=1e-6)
    rigid = np.nonzero(MODEL.head_weight == 1)[0][::50]
    d0 = np.linalg.norm(MODEL.positions[rigid][:, None] - MODEL.positions[rigid][None], axis=2)
    d1 = np.linalg.norm(pos[rigid][:, None] - pos[rigid][None], axis=2)
    np.testing.assert_allclose(d1, d0, atol=1e-4)
    assert np.isfinite(pos).all() and np.allclose(np.linalg.norm(nrm, axis=1), 1, atol=1e-4)


def test_the_neck_join_is_smooth() -> None:
    """The head's weight fades over a band of the neck: across any mesh edge it changes
    little, and a turn moves neighbouring vertices by similar amounts (no tearing)."""
    t = MODEL.triangles.astype(np.int64)
    edges = np.concatenate([t[:, [0, 1]], t[:, [1, 2]], t[:, [2, 0]]])
    w = MODEL.head_weight
    assert ((w > 0) & (w < 1)).sum() > 20
    assert np.abs(w[edges[:, 0]] - w[edges[:, 1]]).max() < 0.4
    pos, _ = deform(MODEL, FaceParams(head_yaw=20, head_pitch=15))
    moved = pos - MODEL.positions
    rest = np.linalg.norm(MODEL.positions[edges[:, 0]] - MODEL.positions[edges[:, 1]], axis=1)
    now = np.linalg.norm(pos[edges[:, 0]] - pos[edges[:, 1]], axis=1)
    neck = (w[edges[:, 0]] > 0) & (w[edges[:, 0]] < 1)
    assert (now[neck] / rest[neck]).max() < 1.5  # edges stretch a little, never tear
    assert np.linalg.norm(moved, axis=1)[w == 0].max() < 1e-6


def test_eyes_turn_about_their_centres() -> None:
    pos, _ = deform(MODEL, FaceParams(eye_yaw=25, eye_pitch=-10))
    for e in range(2):
        sel = MODEL.eye_index == e
        r0 = np.linalg.norm(MODEL.positions[sel] - MODEL.eye_centres[e], axis=1)
        r1 = np.linalg.norm(pos[sel] - MODEL.eye_centres[e], axis=1)
        np.testing.assert_allclose(r1, r0, atol=1e-5)
        assert np.abs(pos[sel] - MODEL.positions[sel]).max() > 0.02


def test_jaw_moves_the_lower_face_only() -> None:
    off = np.linalg.norm(offsets("jaw", 1.0), axis=1)
    above = MODEL.positions[:, 1] > -0.2
    assert off[above].max() < 1e-3
    chin = (MODEL.positions[:, 1] < -0.6) & (MODEL.positions[:, 2] > 0.5)
    assert off[chin].min() > 0.1


def test_parse_params_reads_pairs_and_rejects_unknown_names() -> None:
    p = parse_params("jaw=1, brow_inner=0.5,head_yaw=-10")
    assert (p.jaw, p.brow_inner, p.head_yaw) == (1.0, 0.5, -10.0)
    assert parse_params("") == FaceParams()
    with pytest.raises(ParamError, match="unknown face parameter 'grin'; valid names: jaw, stretch"):
        parse_params("grin=1")
    with pytest.raises(ParamError, match="must lie in 0..1"):
        parse_params("jaw=1.5")
    with pytest.raises(ParamError, match="not a number"):
        parse_params("jaw=wide")


@given(name=st.sampled_from(DEFORMATIONS), v=st.floats(allow_nan=True, allow_infinity=True))
def test_deformation_parameters_outside_0_1_are_refused(name: str, v: float) -> None:
    if 0.0 <= v <= 1.0:
        assert getattr(FaceParams(**{name: v}), name) == v
    else:
        with pytest.raises(ParamError):
            FaceParams(**{name: v})


def test_parameter_names_cover_deformations_and_pose() -> None:
    assert set(DEFORMATIONS) < set(PARAMETER_NAMES)
    assert {"head_pitch", "head_yaw", "head_roll", "eye_yaw", "eye_pitch"} < set(PARAMETER_NAMES)
