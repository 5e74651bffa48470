"""A turnaround sheet of the head: six cameras (front, three-quarter, profile, back, and a
three-quarter from above and from below) by a few poses (neutral and action peaks), one PNG,
for judging the head from every side; works with any checkout's engine, so before and after
can be compared (``--engine DIR``; the cameras are this script's own, so a checkout whose
engine has no back view still gets one).

    .venv/bin/python tools/face_turnaround.py [-o SHEET.png] [--engine DIR] [--model FILE.npz]
        [--size PX] [--views front,back] [--poses neutral,smile] [--each DIR]

Rows are poses, columns cameras. ``--each DIR`` also writes every picture on its own as
``DIR/POSE_CAMERA.png``.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ruth_engine.face.params import FaceParams

ROOT = Path(__file__).resolve().parents[1]

# camera: (azimuth in degrees, positive to the model's left; height of the eye above the
# target as a share of the distance: the engine's named views use 0.08)
CAMERAS: dict[str, tuple[float, float]] = {
    "front": (0.0, 0.08),
    "three-quarter": (35.0, 0.08),
    "profile": (90.0, 0.08),
    "back": (180.0, 0.08),
    "three-quarter-high": (35.0, 0.3),
    "three-quarter-low": (35.0, -0.25),
}
POSES: dict[str, dict[str, float]] = {
    "neutral": {},
    "smile": {"smile": 1.0},
    "brow_raise": {"brow_inner": 1.0, "brow_outer": 1.0},
    "frown": {"frown": 1.0},
    "aa": {},  # the open vowel at its middle, as the lip model makes it (viseme_pose)
    "PP": {},  # a bilabial at its middle
}
VISEME_POSES = {"aa": "aa", "PP": "PP"}


def pose_params(pose: str) -> "FaceParams":
    """The face parameters of a pose of POSES."""
    from ruth_engine.animate.poses import viseme_pose
    from ruth_engine.face.params import FaceParams

    return viseme_pose(VISEME_POSES[pose]) if pose in VISEME_POSES else FaceParams(**POSES[pose])


def install_cameras() -> None:
    """Make the engine's renderer accept this script's camera names."""
    import numpy as np

    from ruth_engine.render import camera as C
    from ruth_engine.render import renderer as R

    def view_matrix(view: str) -> "np.ndarray":
        if view not in CAMERAS:
            return C.view_matrix(view)
        azimuth, lift = CAMERAS[view]
        a = math.radians(azimuth)
        t = np.array(C.TARGET)
        eye = t + C.DISTANCE * np.array([math.sin(a), lift, math.cos(a)])
        return C.look_at(eye, t)

    def projection(aspect: float, view: str = "front") -> "np.ndarray":
        return C.projection(aspect, "front" if view in CAMERAS else view)

    R.view_matrix = view_matrix  # type: ignore[assignment]
    R.projection = projection  # type: ignore[assignment]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-o", "--out", type=Path, default=Path("/tmp/ruth_turnaround.png"))
    ap.add_argument("--engine", type=Path, default=ROOT, help="checkout whose engine renders")
    ap.add_argument("--model", type=Path, help="render this head .npz instead of the engine's")
    ap.add_argument("--size", type=int, default=240, help="pixels per picture (square)")
    ap.add_argument("--views", default=",".join(CAMERAS), help="cameras, comma-separated")
    ap.add_argument("--poses", default=",".join(POSES), help="poses, comma-separated")
    ap.add_argument("--each", type=Path, help="also write each picture into this folder")
    args = ap.parse_args()
    sys.path.insert(0, str(args.engine.resolve()))
    import numpy as np

    from ruth_engine.face.model import load_head_file
    from ruth_engine.render.offscreen import Offscreen, standalone_context
    from ruth_engine.render.png import write_png
    from ruth_engine.render.renderer import HeadRenderer

    install_cameras()
    model = load_head_file(args.model) if args.model else None
    off = Offscreen((args.size, args.size), 2, renderer=HeadRenderer(standalone_context(), model))
    views, poses = args.views.split(","), args.poses.split(",")
    s = args.size
    sheet = np.full((s * len(poses), s * len(views), 3), 255, np.uint8)
    if args.each:
        args.each.mkdir(parents=True, exist_ok=True)
    for i, pose in enumerate(poses):
        params = pose_params(pose)
        for j, view in enumerate(views):
            im = off.image(params, view)
            sheet[i * s:(i + 1) * s, j * s:(j + 1) * s] = im
            if args.each:
                write_png(im, args.each / f"{pose}_{view}.png")
    write_png(sheet, args.out)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
