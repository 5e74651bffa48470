"""The RUTH head: a baked stylised mesh, its deformations, gaze and head pose (numpy only).

The mesh loads on first use, so that importing the parameter names (for a command
line's help) costs nothing. The deformation function is ``ruth_engine.face.deform.deform``
(the package attribute ``deform`` is its module).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ruth_engine.face.params import DEFORMATIONS, PARAMETER_NAMES, FaceParams, ParamError, parse_params

if TYPE_CHECKING:
    from ruth_engine.face.model import HeadModel, Part, load_head

__all__ = ["DEFORMATIONS", "PARAMETER_NAMES", "FaceParams", "HeadModel", "ParamError", "Part",
           "load_head", "parse_params"]

_LAZY = {"HeadModel": "ruth_engine.face.model", "Part": "ruth_engine.face.model",
         "load_head": "ruth_engine.face.model"}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'ruth_engine.face' has no attribute {name!r}")
