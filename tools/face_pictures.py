"""Regenerate the pictures in docs/face.md: the neutral face, every deformation at 1.0, and
each action at its peak and each of the issue's viseme classes at its middle, from the front,
three-quarter and profile.

    .venv/bin/python tools/face_pictures.py
    .venv/bin/python tools/face_pictures.py --actions-only --engine DIR --out DIR
    .venv/bin/python tools/face_pictures.py --turnaround-only --engine DIR --out DIR

The turnaround (``turnaround/POSE_CAMERA.png``): neutral and a few action peaks from six
cameras, the back and a three-quarter from above and below among them
(``tools/face_turnaround.py``, whose cameras work with any checkout's engine).

``--engine DIR`` renders with the engine (head, shaders) of another checkout, for "before"
pictures: ``git archive REV | tar -x -C /tmp/before`` and pass ``--engine /tmp/before``.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "docs" / "images" / "face"
VIEWS = ("front", "three-quarter", "profile")
# Each action at its peak (docs/face.md, "Actions and visemes from every side"): keywords.
ACTIONS: dict[str, dict[str, float]] = {
    "neutral": {},
    "brow_raise": {"brow_inner": 1.0, "brow_outer": 1.0},  # AU 1+2
    "frown": {"frown": 1.0},  # AU 4
    "smile": {"smile": 1.0},
    "blink": {"blink": 1.0},
    "nod": {"head_pitch": 12.0},  # the peak of a downward jog
    "tongue_up": {"jaw": 0.5, "tongue_up": 1.0},  # t d l n with the jaw open
}
# The issue's viseme classes at their middle, as the lip model makes them
# (ruth_engine.animate.poses.viseme_pose), from every side; "PP_smile" is p b m under a
# smile underliner (smile 0.7): the lips must stay closed.
VISEMES = ("PP", "FF", "TH", "DD", "ih", "aa", "ou", "CH")
SMILE_UNDERLINER = 0.7
EXTRA: dict[str, dict[str, float]] = {  # poses worth a picture beside the deformations
    "pose_nod_turn": {"head_pitch": 12, "head_yaw": -15, "head_roll": 6},
    "pose_gaze": {"eye_yaw": 20, "eye_pitch": 10},
    "combo_speech_th": {"jaw": 0.3, "tongue_out": 1.0},
    "combo_speech_f": {"tuck_lower": 1.0, "raise_upper": 0.4, "jaw": 0.1},
}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=Path, default=OUT, help="folder for the pictures")
    ap.add_argument("--engine", type=Path, default=ROOT, help="checkout whose engine renders")
    ap.add_argument("--actions-only", action="store_true", help="only the actions from every side")
    ap.add_argument("--turnaround-only", action="store_true", help="only the turnaround")
    args = ap.parse_args()
    sys.path.insert(0, str(args.engine.resolve()))
    from dataclasses import replace

    import face_turnaround

    from ruth_engine.animate.poses import viseme_pose
    from ruth_engine.face.params import DEFORMATIONS, FaceParams
    from ruth_engine.render.offscreen import Offscreen
    from ruth_engine.render.png import write_png

    out: Path = args.out
    (out / "actions").mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    face_turnaround.install_cameras()
    turn = Offscreen((240, 240), supersample=2)
    (out / "turnaround").mkdir(exist_ok=True)
    for pose in face_turnaround.POSES:
        for camera in face_turnaround.CAMERAS:
            write_png(turn.image(face_turnaround.pose_params(pose), camera),
                      out / "turnaround" / f"{pose}_{camera}.png")
    if args.turnaround_only:
        print(f"wrote pictures to {out} in {time.perf_counter() - t0:.1f} s")
        return 0
    big = Offscreen((480, 480), supersample=2)
    small = Offscreen((320, 320), supersample=2)
    for name, kw in ACTIONS.items():
        for view in VIEWS:
            write_png(small.image(FaceParams(**kw), view), out / "actions" / f"{name}_{view}.png")
    poses = {f"viseme_{v}": viseme_pose(v) for v in VISEMES}
    poses["viseme_PP_smile"] = replace(poses["viseme_PP"], smile=SMILE_UNDERLINER)
    for name, params in poses.items():
        for view in VIEWS:
            write_png(small.image(params, view), out / "actions" / f"{name}_{view}.png")
    if not args.actions_only:
        for view in VIEWS:
            write_png(big.image(FaceParams(), view), out / f"neutral_{view}.png")
        for name in DEFORMATIONS:
            params = FaceParams(**{name: 1.0})
            write_png(small.image(params, "front"), out / f"{name}.png")
            write_png(small.image(params, "three-quarter"), out / f"{name}_tq.png")
        for name, kw in EXTRA.items():
            write_png(small.image(FaceParams(**kw), "front"), out / f"{name}.png")
    print(f"wrote pictures to {out} in {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
