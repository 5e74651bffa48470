"""Close-ups for judging the head's details (docs/face.md): the eyes' corners at rest and
under the brow raise, the nose and the mouth's corners, cut from a 480x480 front view and
enlarged, and the profile's face.

    .venv/bin/python tools/face_closeups.py [--model FILE.npz] [--out DIR]

Writes DIR/eyes_rest.png, eyes_brows.png (brow_inner and brow_outer 0.8, as in Figure 6 at
1.9 s), nose_mouth.png and profile_face.png (default docs/images/face/closeups).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ruth_engine.face.model import load_head_file  # noqa: E402
from ruth_engine.face.params import FaceParams  # noqa: E402
from ruth_engine.render.offscreen import Offscreen, standalone_context  # noqa: E402
from ruth_engine.render.png import write_png  # noqa: E402
from ruth_engine.render.renderer import HeadRenderer  # noqa: E402

# (name, pose, view, (row0, row1, col0, col1) of the 480x480 picture, enlargement)
CROPS = (
    ("eyes_rest", FaceParams(), "front", (160, 250, 150, 330), 3),
    ("eyes_brows", FaceParams(brow_inner=0.8, brow_outer=0.8), "front", (160, 250, 150, 330), 3),
    ("nose_mouth", FaceParams(), "front", (200, 320, 170, 310), 3),
    ("profile_face", FaceParams(), "profile", (140, 340, 90, 250), 2),
)


Crop = tuple[str, FaceParams, str, tuple[int, int, int, int], int]


def write_closeups(off: Offscreen, crops: tuple[Crop, ...], out: Path) -> None:
    """Each crop (name, pose, view, (row0, row1, col0, col1), enlargement) of ``off``'s picture,
    enlarged by repeating its pixels, as ``out``/name.png."""
    for name, params, view, (r0, r1, c0, c1), k in crops:
        crop = off.image(params, view)[r0:r1, c0:c1]
        write_png(np.ascontiguousarray(crop.repeat(k, axis=0).repeat(k, axis=1)), out / f"{name}.png")

def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--model", type=Path, help="render this head .npz instead of the engine's")
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "images" / "face" / "closeups")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    renderer = HeadRenderer(standalone_context(), load_head_file(args.model)) if args.model else None
    off = Offscreen((480, 480), supersample=2, renderer=renderer)
    write_closeups(off, CROPS, args.out)
    print(f"wrote {len(CROPS)} close-ups to {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
