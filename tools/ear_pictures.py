"""Pictures for judging the ears, the hairline round them and the shirt's collar (docs/face.md,
"Round 8: ears, sideburns, collar"): close-ups cut from 480x480 views (2x supersampled) of the
neutral head and enlarged: the ear in profile, in three-quarter view and from behind, the
sideburn and the hairline round the ear in profile, and the collar from the front and in
three-quarter view.

    .venv/bin/python tools/ear_pictures.py --out DIR [--model FILE.npz] [--engine DIR]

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
# (name, camera, (row0, row1, col0, col1) of the 480x480 picture, enlargement)
CROPS = (
    ("ear_profile", "profile", (130, 290, 190, 350), 3),
    ("ear_three-quarter", "three-quarter", (130, 290, 270, 430), 3),
    ("ear_back", "back", (160, 290, 300, 400), 3),
    ("hairline_profile", "profile", (90, 310, 150, 370), 2),
    ("collar_front", "front", (330, 420, 140, 340), 2),
    ("collar_three-quarter", "three-quarter", (320, 420, 150, 370), 2),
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
    shots = {view: off.image(FaceParams(), view) for view in {c[1] for c in CROPS}}
    for name, view, (r0, r1, c0, c1), k in CROPS:
        crop = shots[view][r0:r1, c0:c1]
        write_png(np.ascontiguousarray(crop.repeat(k, axis=0).repeat(k, axis=1)), args.out / f"{name}.png")
    print(f"wrote {len(CROPS)} pictures to {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
