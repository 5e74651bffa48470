"""Pictures for judging the head's profile and three-quarter form (docs/face.md, seventh round):
the neutral head from the front, in three-quarter view and in profile (480x480), and close-ups
of the nose (profile, three-quarter, three-quarter from below) and of the jaw, neck and collar
(profile, three-quarter), cut from 480x480 views and enlarged.

    .venv/bin/python tools/face_profile_pictures.py --out DIR [--model FILE.npz] [--engine DIR]

``--engine DIR`` renders with another checkout's engine (head and shaders), for "before"
pictures; the cameras are ``tools/face_turnaround.py``'s.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

from face_turnaround import install_cameras  # noqa: E402

SIZE = 480
VIEWS = ("front", "three-quarter", "profile")
# (name, camera, (row0, row1, col0, col1) of the 480x480 picture, enlargement)
CROPS = (
    ("nose_profile", "profile", (170, 290, 80, 200), 3),
    ("nose_three-quarter", "three-quarter", (170, 290, 110, 230), 3),
    ("nose_below", "three-quarter-low", (150, 290, 110, 250), 3),
    ("neck_profile", "profile", (240, 480, 100, 380), 2),
    ("neck_three-quarter", "three-quarter", (240, 480, 60, 340), 2),
)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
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
    shots = {view: off.image(FaceParams(), view) for view in {*VIEWS, *(c[1] for c in CROPS)}}
    for view in VIEWS:
        write_png(shots[view], args.out / f"neutral_{view}.png")
    for name, view, (r0, r1, c0, c1), k in CROPS:
        crop = shots[view][r0:r1, c0:c1]
        write_png(np.ascontiguousarray(crop.repeat(k, axis=0).repeat(k, axis=1)), args.out / f"{name}.png")
    print(f"wrote {len(VIEWS) + len(CROPS)} pictures to {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
