"""Deformations stay independent and bounded (issue 12): any combination of parameters at
their extremes keeps the visible lips, the teeth and the tongue apart (mesh checks), and each
deformation moves only its own region."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from ruth_engine.face import FaceParams, load_head
from ruth_engine.face.deform import deform
from ruth_engine.face.intersect import crossings, mouth_crossings, mouth_triangles
from ruth_engine.face.model import Part
from ruth_engine.face.params import DEFORMATIONS, EXPRESSION_DEFORMATIONS, SPEECH_DEFORMATIONS

MODEL = load_head()
LIPS = SPEECH_DEFORMATIONS + ("smile",)


def grid() -> list[dict[str, float]]:
    """Every deformation alone and every pair at 1, all at once, and a seeded sample of
    corners of the whole cube (gaze and head pose do not move the mouth's parts apart)."""
    combos: list[dict[str, float]] = [{}]
    combos += [{n: 1.0} for n in LIPS]
    combos += [{a: 1.0, b: 1.0} for a, b in itertools.combinations(LIPS, 2)]
    combos.append({n: 1.0 for n in DEFORMATIONS})
    rng = np.random.default_rng(12)
    for _ in range(60):
        on = rng.random(len(DEFORMATIONS)) < 0.5
        values = rng.choice([0.5, 1.0], len(DEFORMATIONS))
        combos.append({n: float(v) for n, v, o in zip(DEFORMATIONS, values, on) if o})
    return combos


def test_no_combination_of_extremes_crosses_lips_teeth_or_tongue() -> None:
    bad = []
    for combo in grid():
        pos, _ = deform(MODEL, FaceParams(**combo))
        found = {k: v for k, v in mouth_crossings(MODEL, pos).items() if v}
        if found:
            bad.append((combo, found))
    assert not bad, bad[:5]


def test_the_check_finds_a_crossing() -> None:
    """Teeth pushed out through the lips are caught (the check can fail)."""
    pos = MODEL.positions.astype(np.float64).copy()
    groups = mouth_triangles(MODEL)
    teeth = np.unique(MODEL.triangles[groups["teeth"]])
    pos[teeth, 2] += 0.17
    tri = MODEL.triangles.astype(np.int64)
    assert len(crossings(pos, tri, groups["skin"], groups["teeth"])) > 0
    assert all(len(groups[k]) > 20 for k in ("upper", "lower", "teeth", "tongue"))


def test_the_parts_at_rest_are_apart() -> None:
    assert not any(mouth_crossings(MODEL, MODEL.positions).values())


@pytest.mark.parametrize("name", SPEECH_DEFORMATIONS)
def test_speech_leaves_the_eyes_and_brows_alone(name: str) -> None:
    pos, _ = deform(MODEL, FaceParams(**{name: 1.0}))
    upper = MODEL.positions[:, 1] > -0.05
    assert np.abs(pos[upper] - MODEL.positions[upper]).max() < 1e-3


@pytest.mark.parametrize("name", [n for n in EXPRESSION_DEFORMATIONS if n != "smile"])
def test_brows_and_blinks_leave_the_mouth_alone(name: str) -> None:
    pos, _ = deform(MODEL, FaceParams(**{name: 1.0}))
    lower = MODEL.positions[:, 1] < -0.35
    assert np.abs(pos[lower] - MODEL.positions[lower]).max() < 1e-3


def test_offsets_are_bounded() -> None:
    """Everything at once moves no vertex further than a few centimetres, and every position
    stays finite."""
    pos, _ = deform(MODEL, FaceParams(**{n: 1.0 for n in DEFORMATIONS}))
    assert np.isfinite(pos).all()
    moved = np.linalg.norm(pos - MODEL.positions, axis=1)
    assert moved.max() < 0.5  # 5 cm: the tongue's tip, out on an open jaw, moves furthest
    skin = MODEL.part == Part.SKIN
    assert moved[skin].max() < 0.35  # 3.5 cm: the chin at the jaw's 17 degrees
