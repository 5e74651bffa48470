"""Close-ups cut from 480x480 views of the neutral head (2x supersampled) and enlarged, for
the tools that judge one part of the head (``face_profile_pictures.py``, ``ear_pictures.py``):
one command line, ``--out DIR [--model FILE.npz] [--engine DIR]``. ``--engine DIR`` renders
with another checkout's engine (head and shaders), for "before" pictures; the cameras are
``tools/face_turnaround.py``'s."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

from face_turnaround import install_cameras  # noqa: E402

SIZE = 480
# (name, camera, (row0, row1, col0, col1) of the 480x480 picture, enlargement)
Crop = tuple[str, str, tuple[int, int, int, int], int]


def main(description: str, crops: Sequence[Crop], views: Sequence[str] = ()) -> int:
    """Write ``neutral_VIEW.png`` for each of ``views`` and ``NAME.png`` for each crop."""
    ap = argparse.ArgumentParser(description=description)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--engine", type=Path, default=ROOT, help="checkout whose engine renders")
    ap.add_argument("--model", type=Path, help="render this head .npz instead of the engine's")
    args = ap.parse_args()
    sys.path.insert(0, str(args.engine.resolve()))
    import numpy as np

    from ruth_engine.face.model import load_head_file
    from ruth_engine.face.params import FaceParams
    from ruth_engine.render.offscreen import Offscreen, standalone_context
    from ruth_engine.render.png import write_png
    from ruth_engine.render.renderer import HeadRenderer

    install_cameras()
    model = load_head_file(args.model) if args.model else None
    off = Offscreen((SIZE, SIZE), 2, renderer=HeadRenderer(standalone_context(), model))
    args.out.mkdir(parents=True, exist_ok=True)
    shots = {view: off.image(FaceParams(), view) for view in {*views, *(c[1] for c in crops)}}
    for view in views:
        write_png(shots[view], args.out / f"neutral_{view}.png")
    for name, view, (r0, r1, c0, c1), k in crops:
        crop = shots[view][r0:r1, c0:c1]
        write_png(np.ascontiguousarray(crop.repeat(k, axis=0).repeat(k, axis=1)),
                  args.out / f"{name}.png")
    print(f"wrote {len(views) + len(crops)} pictures to {args.out}")
    return 0
