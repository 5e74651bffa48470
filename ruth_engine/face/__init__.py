"""The RUTH head: a baked stylised mesh, its deformations, gaze and head pose (numpy only)."""

from ruth_engine.face.deform import deform
from ruth_engine.face.model import HeadModel, Part, load_head
from ruth_engine.face.params import DEFORMATIONS, PARAMETER_NAMES, FaceParams, ParamError, parse_params

__all__ = ["DEFORMATIONS", "PARAMETER_NAMES", "FaceParams", "HeadModel", "ParamError", "Part",
           "deform", "load_head", "parse_params"]
