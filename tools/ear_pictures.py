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

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from crop_pictures import main  # noqa: E402

# (name, camera, (row0, row1, col0, col1) of the 480x480 picture, enlargement)
CROPS = (
    ("ear_profile", "profile", (130, 290, 190, 350), 3),
    ("ear_three-quarter", "three-quarter", (130, 290, 270, 430), 3),
    ("ear_back", "back", (160, 290, 300, 400), 3),
    ("hairline_profile", "profile", (90, 310, 150, 370), 2),
    ("collar_front", "front", (330, 420, 140, 340), 2),
    ("collar_three-quarter", "three-quarter", (320, 420, 150, 370), 2),
)


if __name__ == "__main__":
    raise SystemExit(main(__doc__.split("\n")[0], CROPS))
