"""The baked RUTH head: geometry, material fields and deformation keys (numpy only).

The head is made once by ``tools/bake_head.py`` and shipped as ``data/head.npz``.
Loading it takes milliseconds; nothing here needs OpenGL or scikit-image.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum
from functools import lru_cache
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from ruth_engine.errors import RuthError

HEAD_FILE = Path(__file__).with_name("data") / "head.npz"

F32 = NDArray[np.float32]


class Part(IntEnum):
    """Which material a vertex belongs to (the shader colours each differently)."""

    SKIN = 0  # skin, lips, inner mouth, hair and clothes, told apart by fields
    EYE = 1  # sclera, iris and pupil, told apart by the angle from the eye axis
    LID = 2
    TEETH = 3
    TONGUE = 4
    BROW = 5


# Columns of HeadModel.fields. Signed fields: positive inside the named region, so that
# the shader's threshold at 0 gives a crisp edge however long the triangle.
FIELD_NAMES: tuple[str, ...] = ("lip", "inner", "hair", "cloth", "blush", "iris", "lash", "spare")


class ModelError(RuthError):
    """The baked head file is missing or does not hold what the engine expects."""


@dataclass(frozen=True, eq=False)
class HeadModel:
    positions: F32  # (n_vertices, 3), rest pose
    normals: F32  # (n_vertices, 3), unit
    triangles: NDArray[np.uint32]  # (n_triangles, 3), counter-clockwise seen from outside
    part: NDArray[np.int8]  # (n_vertices,), a Part
    fields: F32  # (n_vertices, len(FIELD_NAMES))
    deformations: tuple[str, ...]  # names, in the order key_deformation indexes
    key_deformation: NDArray[np.int16]  # (n_keys,), index into deformations
    key_value: F32  # (n_keys,), parameter value at which the key offset holds, in (0, 1]
    key_offsets: F32  # (n_keys, n_vertices, 3)
    key_normal_offsets: F32  # (n_keys, n_vertices, 3)
    eye_index: NDArray[np.int8]  # (n_vertices,), 0 or 1 for eyeball vertices, else -1
    eye_centres: F32  # (2, 3)
    head_weight: F32  # (n_vertices,), 1 on the head, fading to 0 down the neck
    neck_pivot: F32  # (3,)

    @property
    def n_vertices(self) -> int:
        return int(self.positions.shape[0])

    @property
    def n_triangles(self) -> int:
        return int(self.triangles.shape[0])


_ARRAYS = ("positions", "normals", "triangles", "part", "fields", "key_deformation", "key_value",
           "key_offsets", "key_normal_offsets", "eye_index", "eye_centres", "head_weight", "neck_pivot")


def save_head(model: HeadModel, path: Path) -> None:
    arrays = {name: getattr(model, name) for name in _ARRAYS}
    np.savez_compressed(path, deformations=np.array(model.deformations), **arrays)


def load_head_file(path: Path) -> HeadModel:
    try:
        with np.load(path) as z:
            data = {name: z[name] for name in _ARRAYS}
            names = tuple(str(s) for s in z["deformations"])
    except (OSError, KeyError, ValueError) as exc:
        raise ModelError(f"cannot read the head model {path}: {exc}; "
                         "rebuild it with `.venv/bin/python tools/bake_head.py`") from exc
    return HeadModel(deformations=names, **data)


@lru_cache(maxsize=1)
def load_head() -> HeadModel:
    """The shipped head (cached: every caller shares one read-only model)."""
    model = load_head_file(HEAD_FILE)
    for a in _ARRAYS:
        getattr(model, a).setflags(write=False)
    return model
