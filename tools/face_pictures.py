"""Regenerate the pictures in docs/face.md: the neutral face and every deformation at 1.0.

    .venv/bin/python tools/face_pictures.py
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ruth_engine.face.params import DEFORMATIONS, FaceParams  # noqa: E402
from ruth_engine.render.offscreen import Offscreen  # noqa: E402
from ruth_engine.render.png import write_png  # noqa: E402

OUT = ROOT / "docs" / "images" / "face"
EXTRA = {  # poses worth a picture beside the deformations
    "pose_nod_turn": FaceParams(head_pitch=12, head_yaw=-15, head_roll=6),
    "pose_gaze": FaceParams(eye_yaw=20, eye_pitch=10),
    "combo_speech_th": FaceParams(jaw=0.3, tongue_out=1.0),
    "combo_speech_f": FaceParams(tuck_lower=1.0, raise_upper=0.4, jaw=0.1),
}


def main() -> int:
    OUT.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    big = Offscreen((480, 480), supersample=2)
    small = Offscreen((320, 320), supersample=2)
    for view in ("front", "three-quarter", "profile"):
        write_png(big.image(FaceParams(), view), OUT / f"neutral_{view}.png")
    for name in DEFORMATIONS:
        params = FaceParams(**{name: 1.0})
        write_png(small.image(params, "front"), OUT / f"{name}.png")
        write_png(small.image(params, "three-quarter"), OUT / f"{name}_tq.png")
    for name, params in EXTRA.items():
        write_png(small.image(params, "front"), OUT / f"{name}.png")
    print(f"wrote pictures to {OUT} in {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
