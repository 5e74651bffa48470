"""Exporters: an animation schedule (+ settings) -> the files another tool reads.

One module per format, each a pure function ``Schedule (+ settings) -> bytes or files`` with
the format's own names kept in one table in that module (docs/interchange.md):

- ``gltf``: a binary glTF (.glb): the head, one morph target per deformation, one animation;
- ``arkit``: Epic's Live Link Face CSV of the 52 ARKit blendshapes and the head and eye pose;
- ``mouth_cues``: Rhubarb Lip Sync's JSON or TSV mouth shapes A-H and X;
- ``bml``: a BML 1.0 block (speech with sync points, face, head, gaze and blink behaviours);
- ``web``: a self-contained web page (three.js) that plays the .glb with its speech.

numpy only: nothing here imports OpenGL or Qt (an import-linter contract checks it).
"""

from ruth_engine.export.errors import ExportError

FORMATS: tuple[str, ...] = ("gltf", "arkit", "mouth-cues", "bml", "web")

__all__ = ["FORMATS", "ExportError"]
