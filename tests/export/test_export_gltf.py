"""The .glb: Khronos' validator finds 0 errors; the morph targets reproduce RUTH's deformation
exactly; the animation drives the morph weights, the head and the eyes over the whole speech."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

from ruth_engine.export.frames import sample
from ruth_engine.export.gltf import (NODE_FACE, NODE_HEAD, accessor_array, export_gltf, morph_targets,
                                     read_glb, target_weights)
from ruth_engine.face.deform import blend
from ruth_engine.face.model import load_head
from ruth_engine.face.params import DEFORMATIONS, FaceParams
from ruth_engine.schedule.model import Schedule

NODE_TOOLS = Path(__file__).resolve().parents[2] / "tools" / "node"


@pytest.fixture(scope="module")
def glb(schedule: Schedule) -> bytes:
    return export_gltf(schedule, sample(schedule, 30))


def validate(node: str, path: Path) -> dict[str, object]:
    out = subprocess.run([node, str(NODE_TOOLS / "validate-gltf.mjs"), str(path)],
                         capture_output=True, text=True, check=True, timeout=120)
    report: dict[str, object] = json.loads(out.stdout)
    return report


def test_khronos_validator_finds_no_errors(node: str, glb: bytes, tmp_path: Path) -> None:
    path = tmp_path / "ruth.glb"
    path.write_bytes(glb)
    report = validate(node, path)
    issues = report["issues"]
    assert isinstance(issues, dict)
    assert issues["numErrors"] == 0, issues["messages"]
    assert issues["numWarnings"] == 0, issues["messages"]
    info = report["info"]
    assert isinstance(info, dict)
    assert info["animationCount"] == 1 and info["hasMorphTargets"] and info["hasSkins"]


def test_the_validator_does_catch_a_broken_file(node: str, glb: bytes, tmp_path: Path) -> None:
    doc, binary = read_glb(glb)
    doc["accessors"][0]["count"] += 10  # runs past its buffer view
    from ruth_engine.export.gltf import glb as pack

    path = tmp_path / "broken.glb"
    path.write_bytes(pack(doc, binary))
    issues = validate(node, path)["issues"]
    assert isinstance(issues, dict) and issues["numErrors"] > 0


def test_one_target_per_deformation_named_in_extras(glb: bytes) -> None:
    doc, _ = read_glb(glb)
    face = doc["meshes"][doc["nodes"][NODE_FACE]["mesh"]]
    names = face["extras"]["targetNames"]
    assert names[:len(DEFORMATIONS)] == list(DEFORMATIONS)
    assert all("@" in n for n in names[len(DEFORMATIONS):])  # in-between keys: correctives
    assert len(face["primitives"][0]["targets"]) == len(names)
    assert [n["name"] for n in doc["nodes"]] == ["body", "head", "eye_R", "eye_L", "face"]


@pytest.mark.parametrize("seed", range(5))
def test_morph_targets_reproduce_ruths_deformation(seed: int) -> None:
    model = load_head()
    rng = np.random.default_rng(seed)
    params = FaceParams(**{n: float(v) for n, v in zip(DEFORMATIONS, rng.random(len(DEFORMATIONS)))})
    expected, _ = blend(model, params)
    targets = morph_targets(model)
    from ruth_engine.export.frames import Frames
    from ruth_engine.face.params import PARAMETER_NAMES

    row = np.array([getattr(params, n) for n in PARAMETER_NAMES])[None, :]
    frames = Frames(30.0, np.zeros(1), PARAMETER_NAMES, row)
    w = target_weights(model, targets, frames)[0]
    got = model.positions + np.tensordot(w, targets.positions, axes=1)
    assert np.abs(got - expected).max() < 1e-5
    assert np.allclose(w[:len(DEFORMATIONS)], [getattr(params, n) for n in DEFORMATIONS])


def test_animation_lasts_the_speech_and_moves_face_and_head(glb: bytes, schedule: Schedule) -> None:
    doc, binary = read_glb(glb)
    anim = doc["animations"][0]
    paths = {(c["target"]["node"], c["target"]["path"]): anim["samplers"][c["sampler"]]
             for c in anim["channels"]}
    weights = paths[(NODE_FACE, "weights")]
    times = accessor_array(doc, binary, weights["input"])[:, 0]
    assert times[0] == 0.0 and times[-1] == pytest.approx(schedule.duration, abs=1e-6)
    names = doc["meshes"][0]["extras"]["targetNames"]
    w = accessor_array(doc, binary, weights["output"]).reshape(len(times), len(names))
    brow = schedule.actions[1]
    assert brow.label == "1+2*"
    at_peak = int(np.argmin(np.abs(times - (brow.peak_start + brow.peak_end) / 2)))
    assert w[at_peak, names.index("brow_inner")] > 0.8
    assert w[-1, names.index("brow_inner")] < 0.01
    assert w[:, names.index("jaw")].max() > 0.3
    rotation = accessor_array(doc, binary, paths[(NODE_HEAD, "rotation")]["output"])
    nod = schedule.actions[4]
    assert nod.label == "D"
    i = int(np.argmin(np.abs(times - nod.peak_start)))
    angle = 2 * np.degrees(np.arccos(min(1.0, abs(float(rotation[i, 3])))))
    assert angle > 5.0  # the D underliner's 8 degree nod
    assert np.allclose(np.linalg.norm(rotation, axis=1), 1.0, atol=1e-5)


def test_colours_come_from_the_renderers_palette() -> None:
    from ruth_engine.export.gltf import palette, vertex_colours
    from ruth_engine.face.model import Part

    pal = palette()
    needed = {"SKIN", "LIP", "BLUSH", "HAIR", "CLOTH", "MOUTH", "SCLERA", "IRIS_OUT", "IRIS_IN",
              "PUPIL", "LASH", "TEETH", "TONGUE"}
    assert needed <= set(pal), "the renderer's shader no longer names a colour the export uses"
    model = load_head()
    colours = vertex_colours(model)
    assert colours.shape == (model.n_vertices, 4) and ((colours >= 0) & (colours <= 1)).all()
    teeth = colours[model.part == Part.TEETH][0, :3]
    assert teeth == pytest.approx(((pal["TEETH"] + 0.055) / 1.055) ** 2.4, abs=1e-6)  # linear
