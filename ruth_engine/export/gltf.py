"""Schedule -> binary glTF 2.0 (.glb): the RUTH head, its deformations and one animation.

Layout (docs/interchange.md):

- node ``body`` (a joint at the origin) > node ``head`` (a joint at the neck pivot) >
  nodes ``eye_R`` and ``eye_L`` (each a mesh, at its eye centre); node ``face``: the skinned
  mesh of everything but the eyeballs, its vertices weighted between ``body`` and ``head`` by
  the model's ``head_weight`` (the head fades into the neck, as ``ruth_engine.face.deform``).
- One morph target per deformation, named in ``mesh.extras.targetNames`` (three.js and
  Blender read them), whose weight is the RUTH parameter itself. A deformation with
  in-between keys (the jaw, tongue, smile and blink) adds a corrective target per in-between
  key, ``NAME@VALUE``; with their weights from ``key_weights`` the blend is exactly RUTH's
  piecewise-linear one, and without them it is the straight line to the full key.
- One animation, ``speech``, sampled at the export's frames (LINEAR), over the whole speech:
  the morph weights, the head's rotation and translation, each eye's rotation.

Written with numpy and the standard library rather than a glTF library: the format is three
chunks and a JSON document, every array here is already a numpy array, and Khronos' validator
checks the result in the tests. Units are metres (the model's unit is 10 cm); +Y up, +Z is
the front of the face, as glTF asks.
"""

from __future__ import annotations

import json
import re
import struct
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from ruth_engine.export.frames import Frames
from ruth_engine.face.deform import key_weights
from ruth_engine.face.model import FIELD_NAMES, HeadModel, Part
from ruth_engine.face.params import DEFORMATIONS
from ruth_engine.face.rigid import euler
from ruth_engine.render.shaders import FRAGMENT
from ruth_engine.schedule.model import Schedule

F32 = npt.NDArray[np.float32]
F64 = npt.NDArray[np.float64]

METRES_PER_UNIT = 0.1  # the model's unit is 10 cm
CM_PER_METRE = 100.0

# glTF's names for the parts of the file this module writes.
GLB_MAGIC, GLB_VERSION = 0x46546C67, 2
CHUNK_JSON, CHUNK_BIN = 0x4E4F534A, 0x004E4942
FLOAT, UNSIGNED_BYTE, UNSIGNED_SHORT, UNSIGNED_INT = 5126, 5121, 5123, 5125
ARRAY_BUFFER, ELEMENT_ARRAY_BUFFER = 34962, 34963
TRIANGLES = 4
NODE_BODY, NODE_HEAD, NODE_EYE_R, NODE_EYE_L, NODE_FACE = range(5)
EYE_NODES = {0: ("eye_R", NODE_EYE_R), 1: ("eye_L", NODE_EYE_L)}  # eye_index 0 is at -x
ANIMATION_NAME = "speech"


# -- colours: the renderer's palette, read from its shader so that the two never drift -------

def palette() -> dict[str, F64]:
    """The albedo constants of ``ruth_engine.render.shaders`` (display values, 0..1)."""
    found = re.findall(r"const vec3 (\w+) = vec3\(([^)]*)\);", FRAGMENT)
    return {name: np.array([float(x) for x in args.split(",")]) for name, args in found}


def _linear(c: F64) -> F64:
    """sRGB-encoded 0..1 -> linear, as glTF's COLOR_0 and baseColorFactor are linear."""
    out: F64 = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    return out


def _edge_width(model: HeadModel, f: F64) -> float:
    """The typical change of a field across a triangle edge that crosses its zero set."""
    e = np.concatenate([model.triangles[:, [0, 1]], model.triangles[:, [1, 2]], model.triangles[:, [2, 0]]])
    a, b = f[e[:, 0]], f[e[:, 1]]
    crossing = (a > 0) != (b > 0)
    return float(np.median(np.abs(a - b)[crossing])) if crossing.any() else 1.0


def _soft(model: HeadModel, f: F64) -> F64:
    """A region's share of a vertex, 0..1: a ramp one edge wide about the field's zero, so the
    interpolated colour changes where the renderer's per-pixel threshold does, not at vertices."""
    out: F64 = np.clip(0.5 + f / _edge_width(model, f), 0.0, 1.0)
    return out


def vertex_colours(model: HeadModel) -> F32:
    """Each vertex's albedo (n_vertices, 4), linear RGBA: the shader's regions, held per vertex
    (the renderer thresholds its fields per pixel; here each region edge is a one-edge ramp)."""
    pal = palette()
    f = {name: model.fields[:, i].astype(np.float64) for i, name in enumerate(FIELD_NAMES)}
    n = model.n_vertices
    part = model.part
    skin = part == Part.SKIN
    rgb = np.tile(pal["SKIN"], (n, 1))
    rgb += (pal["BLUSH"] - pal["SKIN"]) * (np.clip(f["blush"], 0, 1) * 0.35)[:, None]

    def mix(mask: npt.NDArray[np.bool_], colour: F64, share: F64) -> None:
        c = colour if colour.ndim == 2 else np.broadcast_to(colour, (n, 3))
        w = share[mask][:, None]
        rgb[mask] = rgb[mask] * (1.0 - w) + c[mask] * w

    mix(skin, pal["LIP"], _soft(model, f["lip"]))
    depth = np.maximum(f["inner"], 0.0)
    mix(skin, pal["MOUTH"][None, :] * np.exp(-depth * 12.0)[:, None], _soft(model, f["inner"]))
    mix(skin, pal["HAIR"], _soft(model, f["hair"]))
    mix(skin, pal["CLOTH"], _soft(model, f["cloth"]))
    eye = part == Part.EYE
    t = np.clip(f["iris"] / 22.0, 0.0, 1.0)
    s = np.clip((t - 0.1) / 0.8, 0.0, 1.0)
    iris = pal["IRIS_OUT"][None, :] + (pal["IRIS_IN"] - pal["IRIS_OUT"])[None, :] * (s * s * (3 - 2 * s))[:, None]
    hard = np.ones(n)
    rgb[eye] = pal["SCLERA"]
    mix(eye & (f["iris"] > 0), iris, hard)
    mix(eye & (f["iris"] > 22.0), pal["PUPIL"], hard)
    lid = part == Part.LID
    rgb[lid] = pal["SKIN"]
    mix(lid & (f["lash"] > 0), pal["LASH"], hard)
    rgb[part == Part.TEETH] = pal["TEETH"]
    rgb[part == Part.TONGUE] = pal["TONGUE"]
    rgb[part == Part.BROW] = pal["HAIR"] * 0.9
    out = np.ones((n, 4), np.float32)
    out[:, :3] = _linear(np.clip(rgb, 0.0, 1.0))
    return out


# -- morph targets ------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Targets:
    """The morph targets of the face mesh and how RUTH's key weights map onto them."""

    names: tuple[str, ...]  # targetNames: the deformations, then the correctives NAME@VALUE
    positions: F32  # (n_targets, n_vertices, 3), model units
    normals: F32  # (n_targets, n_vertices, 3)
    # weights = key_weights @ from_keys: (n_keys, n_targets)
    from_keys: F64


def morph_targets(model: HeadModel) -> Targets:
    """Deformation d's target is its last key's offset O_K; an in-between key k (value t_k)
    adds the corrective C_k = O_k - t_k O_K. Then sum_k w_k O_k = W O_K + sum_{k<K} w_k C_k
    with W = w_K + sum_{k<K} w_k t_k, which is the parameter itself when t_K = 1."""
    kd, kv = model.key_deformation, model.key_value.astype(np.float64)
    n_keys = len(kd)
    names: list[str] = []
    pos: list[F32] = []
    nrm: list[F32] = []
    columns: list[F64] = []
    correctives: list[tuple[str, F32, F32, F64]] = []
    for name in DEFORMATIONS:
        if name not in model.deformations:
            continue
        keys = [k for k in range(n_keys) if model.deformations[kd[k]] == name]
        last = keys[-1]
        col = np.zeros(n_keys)
        col[last] = 1.0
        for k in keys[:-1]:
            col[k] = kv[k]
            c = np.zeros(n_keys)
            c[k] = 1.0
            correctives.append((f"{name}@{kv[k]:g}",
                                model.key_offsets[k] - np.float32(kv[k]) * model.key_offsets[last],
                                model.key_normal_offsets[k] - np.float32(kv[k]) * model.key_normal_offsets[last],
                                c))
        names.append(name)
        pos.append(model.key_offsets[last])
        nrm.append(model.key_normal_offsets[last])
        columns.append(col)
    for cname, cpos, cnrm, ccol in correctives:
        names.append(cname)
        pos.append(cpos)
        nrm.append(cnrm)
        columns.append(ccol)
    return Targets(tuple(names), np.stack(pos).astype(np.float32), np.stack(nrm).astype(np.float32),
                   np.stack(columns, axis=1))


def target_weights(model: HeadModel, targets: Targets, frames: Frames) -> F64:
    """Each target's weight at each frame: (n_frames, n_targets), each in [0, 1]."""
    deform = np.stack([frames.column(n) for n in DEFORMATIONS], axis=1)
    keys = np.stack([key_weights(model, row) for row in deform])  # (n_frames, n_keys)
    out: F64 = np.clip(keys @ targets.from_keys, 0.0, 1.0)
    return out


# -- rotations -------------------------------------------------------------------------------

def quaternion(rot: F64) -> F64:
    """A rotation matrix (3, 3) -> unit quaternion (x, y, z, w), w >= 0."""
    m = rot
    w = np.sqrt(max(0.0, 1.0 + m[0, 0] + m[1, 1] + m[2, 2])) / 2.0
    x = np.sqrt(max(0.0, 1.0 + m[0, 0] - m[1, 1] - m[2, 2])) / 2.0
    y = np.sqrt(max(0.0, 1.0 - m[0, 0] + m[1, 1] - m[2, 2])) / 2.0
    z = np.sqrt(max(0.0, 1.0 - m[0, 0] - m[1, 1] + m[2, 2])) / 2.0
    x = np.copysign(x, m[2, 1] - m[1, 2])
    y = np.copysign(y, m[0, 2] - m[2, 0])
    z = np.copysign(z, m[1, 0] - m[0, 1])
    q = np.array([x, y, z, w])
    out: F64 = q / np.linalg.norm(q)
    return out


def head_rotations(frames: Frames) -> F64:  # (n_frames, 4)
    return np.stack([quaternion(euler(p, y, r)) for p, y, r in zip(
        frames.column("head_pitch"), frames.column("head_yaw"), frames.column("head_roll"))])


def eye_rotations(frames: Frames) -> F64:  # (n_frames, 4); as deform.turn_eyes
    return np.stack([quaternion(euler(-p, y, 0.0)) for p, y in zip(
        frames.column("eye_pitch"), frames.column("eye_yaw"))])


def head_translations(model: HeadModel, frames: Frames) -> F64:  # (n_frames, 3), metres
    shift = np.stack([frames.column("head_side"), np.zeros(frames.n_frames),
                      frames.column("head_forward")], axis=1) / CM_PER_METRE
    out: F64 = model.neck_pivot.astype(np.float64)[None, :] * METRES_PER_UNIT + shift
    return out


# -- the binary buffer ---------------------------------------------------------------------

@dataclass
class Builder:
    """Collects arrays into one binary buffer with a bufferView and an accessor each."""

    blob: bytearray = field(default_factory=bytearray)
    views: list[dict[str, Any]] = field(default_factory=list)
    accessors: list[dict[str, Any]] = field(default_factory=list)

    def add(self, data: npt.NDArray[Any], kind: str, component: int, *, target: int | None = None,
            bounds: bool = False, normalized: bool = False) -> int:
        raw = np.ascontiguousarray(data).tobytes()
        self.blob.extend(b"\0" * (-len(self.blob) % 4))
        view: dict[str, Any] = {"buffer": 0, "byteOffset": len(self.blob), "byteLength": len(raw)}
        if target is not None:
            view["target"] = target
        self.blob.extend(raw)
        self.views.append(view)
        width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}[kind]
        acc: dict[str, Any] = {"bufferView": len(self.views) - 1, "componentType": component,
                               "count": int(data.size // width), "type": kind}
        if normalized:
            acc["normalized"] = True
        if bounds:
            flat = data.reshape(-1, width)
            acc["min"] = [float(v) for v in flat.min(axis=0)]
            acc["max"] = [float(v) for v in flat.max(axis=0)]
        self.accessors.append(acc)
        return len(self.accessors) - 1


def _indices(b: Builder, triangles: npt.NDArray[np.uint32], n_vertices: int) -> int:
    if n_vertices < 65535:
        return b.add(triangles.astype(np.uint16), "SCALAR", UNSIGNED_SHORT, target=ELEMENT_ARRAY_BUFFER)
    return b.add(triangles.astype(np.uint32), "SCALAR", UNSIGNED_INT, target=ELEMENT_ARRAY_BUFFER)


def _face_mesh(b: Builder, model: HeadModel, keep: npt.NDArray[np.bool_], colours: F32,
               targets: Targets) -> dict[str, Any]:
    index = np.cumsum(keep) - 1
    tris = model.triangles[keep[model.triangles].all(axis=1)]
    pos = model.positions[keep] * np.float32(METRES_PER_UNIT)
    w = np.clip(model.head_weight[keep], 0.0, 1.0).astype(np.float32)
    # An unused slot holds joint 0 with weight 0 (the validator asks for that): on the head
    # alone, slot 0 is the head; between, slot 0 the body and slot 1 the head.
    joints = np.zeros((len(w), 4), np.uint8)
    weights = np.zeros((len(w), 4), np.float32)
    whole, part = w >= 1.0, (w > 0.0) & (w < 1.0)
    joints[whole, 0], weights[whole, 0] = 1, 1.0
    weights[w <= 0.0, 0] = 1.0
    joints[part, 1] = 1
    weights[part, 0], weights[part, 1] = 1.0 - w[part], w[part]
    attributes = {
        "POSITION": b.add(pos.astype(np.float32), "VEC3", FLOAT, target=ARRAY_BUFFER, bounds=True),
        "NORMAL": b.add(model.normals[keep].astype(np.float32), "VEC3", FLOAT, target=ARRAY_BUFFER),
        "COLOR_0": b.add(colours[keep], "VEC4", FLOAT, target=ARRAY_BUFFER),
        "JOINTS_0": b.add(joints, "VEC4", UNSIGNED_BYTE, target=ARRAY_BUFFER),
        "WEIGHTS_0": b.add(weights, "VEC4", FLOAT, target=ARRAY_BUFFER),
    }
    morph = [{"POSITION": b.add((targets.positions[t][keep] * np.float32(METRES_PER_UNIT)).astype(np.float32),
                                "VEC3", FLOAT, target=ARRAY_BUFFER, bounds=True),
              "NORMAL": b.add(targets.normals[t][keep].astype(np.float32), "VEC3", FLOAT,
                              target=ARRAY_BUFFER)}
             for t in range(len(targets.names))]
    primitive = {"attributes": attributes, "indices": _indices(b, index[tris].astype(np.uint32), len(pos)),
                 "material": 0, "mode": TRIANGLES, "targets": morph}
    return {"name": "ruth_face", "primitives": [primitive], "weights": [0.0] * len(targets.names),
            "extras": {"targetNames": list(targets.names)}}


def _eye_mesh(b: Builder, model: HeadModel, e: int, colours: F32) -> dict[str, Any]:
    sel = model.eye_index == e
    index = np.cumsum(sel) - 1
    tris = model.triangles[sel[model.triangles].all(axis=1)]
    pos = (model.positions[sel] - model.eye_centres[e]) * np.float32(METRES_PER_UNIT)
    attributes = {
        "POSITION": b.add(pos.astype(np.float32), "VEC3", FLOAT, target=ARRAY_BUFFER, bounds=True),
        "NORMAL": b.add(model.normals[sel].astype(np.float32), "VEC3", FLOAT, target=ARRAY_BUFFER),
        "COLOR_0": b.add(colours[sel], "VEC4", FLOAT, target=ARRAY_BUFFER),
    }
    primitive = {"attributes": attributes, "indices": _indices(b, index[tris].astype(np.uint32), len(pos)),
                 "material": 1, "mode": TRIANGLES}
    return {"name": EYE_NODES[e][0], "primitives": [primitive]}


def _nodes(model: HeadModel) -> list[dict[str, Any]]:
    pivot = model.neck_pivot.astype(np.float64) * METRES_PER_UNIT
    nodes: list[dict[str, Any]] = [
        {"name": "body", "children": [NODE_HEAD]},
        {"name": "head", "translation": [float(v) for v in pivot], "children": [NODE_EYE_R, NODE_EYE_L]},
    ]
    for e in (0, 1):
        centre = model.eye_centres[e].astype(np.float64) * METRES_PER_UNIT - pivot
        nodes.append({"name": EYE_NODES[e][0], "mesh": 1 + e, "translation": [float(v) for v in centre]})
    nodes.append({"name": "face", "mesh": 0, "skin": 0})
    return nodes


def _animation(b: Builder, model: HeadModel, targets: Targets, frames: Frames) -> dict[str, Any]:
    times = b.add(frames.times.astype(np.float32), "SCALAR", FLOAT, bounds=True)
    outputs = [
        (NODE_FACE, "weights", b.add(target_weights(model, targets, frames).astype(np.float32), "SCALAR", FLOAT)),
        (NODE_HEAD, "rotation", b.add(head_rotations(frames).astype(np.float32), "VEC4", FLOAT)),
        (NODE_HEAD, "translation", b.add(head_translations(model, frames).astype(np.float32), "VEC3", FLOAT)),
    ]
    eyes = eye_rotations(frames).astype(np.float32)
    outputs += [(node, "rotation", b.add(eyes, "VEC4", FLOAT)) for _, node in EYE_NODES.values()]
    samplers = [{"input": times, "output": out, "interpolation": "LINEAR"} for _, _, out in outputs]
    channels = [{"sampler": i, "target": {"node": node, "path": path}}
                for i, (node, path, _) in enumerate(outputs)]
    return {"name": ANIMATION_NAME, "samplers": samplers, "channels": channels,
            "extras": {"fps": frames.fps, "duration": float(frames.times[-1])}}


def gltf_document(schedule: Schedule, frames: Frames, model: HeadModel) -> tuple[dict[str, Any], bytes]:
    """The glTF JSON document and its binary buffer."""
    b = Builder()
    colours = vertex_colours(model)
    targets = morph_targets(model)
    face = _face_mesh(b, model, model.eye_index < 0, colours, targets)
    eyes = [_eye_mesh(b, model, e, colours) for e in (0, 1)]
    pivot = model.neck_pivot.astype(np.float64) * METRES_PER_UNIT
    inverse_bind = np.stack([np.eye(4), np.eye(4)]).astype(np.float32)
    inverse_bind[1, 3, :3] = -pivot  # column-major: the translation is the 4th column
    skin = {"name": "neck", "joints": [NODE_BODY, NODE_HEAD], "skeleton": NODE_BODY,
            "inverseBindMatrices": b.add(inverse_bind, "MAT4", FLOAT)}
    animation = _animation(b, model, targets, frames)
    b.blob.extend(b"\0" * (-len(b.blob) % 4))
    doc: dict[str, Any] = {
        "asset": {"version": "2.0", "generator": "RUTH Workbench (ruth export gltf)",
                  "extras": {"audio": schedule.audio, "duration": schedule.duration}},
        "scene": 0,
        "scenes": [{"name": "RUTH", "nodes": [NODE_BODY, NODE_FACE]}],
        "nodes": _nodes(model),
        "meshes": [face, *eyes],
        "skins": [skin],
        "materials": [
            {"name": "ruth_skin", "pbrMetallicRoughness": {"baseColorFactor": [1.0, 1.0, 1.0, 1.0],
                                                           "metallicFactor": 0.0, "roughnessFactor": 0.75}},
            {"name": "ruth_eye", "pbrMetallicRoughness": {"baseColorFactor": [1.0, 1.0, 1.0, 1.0],
                                                          "metallicFactor": 0.0, "roughnessFactor": 0.25}},
        ],
        "animations": [animation],
        "accessors": b.accessors,
        "bufferViews": b.views,
        "buffers": [{"byteLength": len(b.blob)}],
    }
    return doc, bytes(b.blob)


def glb(document: dict[str, Any], binary: bytes) -> bytes:
    """The GLB container: a 12-byte header, the JSON chunk (space-padded), the BIN chunk."""
    text = json.dumps(document, separators=(",", ":")).encode("utf-8")
    text += b" " * (-len(text) % 4)
    binary += b"\0" * (-len(binary) % 4)
    length = 12 + 8 + len(text) + 8 + len(binary)
    return (struct.pack("<III", GLB_MAGIC, GLB_VERSION, length)
            + struct.pack("<II", len(text), CHUNK_JSON) + text
            + struct.pack("<II", len(binary), CHUNK_BIN) + binary)


def export_gltf(schedule: Schedule, frames: Frames, model: HeadModel | None = None) -> bytes:
    """The schedule's face as a .glb file's bytes."""
    from ruth_engine.face.model import load_head

    doc, binary = gltf_document(schedule, frames, model or load_head())
    return glb(doc, binary)


def read_glb(data: bytes) -> tuple[dict[str, Any], bytes]:
    """A .glb's JSON document and binary chunk (for tests and the web export's checks)."""
    magic, version, length = struct.unpack_from("<III", data, 0)
    if magic != GLB_MAGIC or version != GLB_VERSION or length != len(data):
        raise ValueError("not a glTF 2.0 binary file")
    n_json, _ = struct.unpack_from("<II", data, 12)
    doc = json.loads(data[20:20 + n_json])
    n_bin, _ = struct.unpack_from("<II", data, 20 + n_json)
    start = 28 + n_json
    return doc, data[start:start + n_bin]


def accessor_array(doc: dict[str, Any], binary: bytes, index: int) -> npt.NDArray[Any]:
    """An accessor's data as a numpy array (count, width)."""
    acc = doc["accessors"][index]
    view = doc["bufferViews"][acc["bufferView"]]
    dtype = {FLOAT: np.float32, UNSIGNED_BYTE: np.uint8, UNSIGNED_SHORT: np.uint16,
             UNSIGNED_INT: np.uint32}[acc["componentType"]]
    width = {"SCALAR": 1, "VEC3": 3, "VEC4": 4, "MAT4": 16}[acc["type"]]
    raw = np.frombuffer(binary, dtype, acc["count"] * width, view["byteOffset"] + acc.get("byteOffset", 0))
    return raw.reshape(acc["count"], width)
