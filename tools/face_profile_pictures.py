"""Pictures for judging the head's profile and three-quarter form (docs/face.md, seventh round):
the neutral head from the front, in three-quarter view and in profile (480x480), and close-ups
of the nose (profile, three-quarter, three-quarter from below) and of the jaw, neck and collar
(profile, three-quarter), cut from 480x480 views and enlarged.

    .venv/bin/python tools/face_profile_pictures.py --out DIR [--model FILE.npz] [--engine DIR]

``--engine DIR`` renders with another checkout's engine (head and shaders), for "before"
pictures; the cameras are ``tools/face_turnaround.py``'s.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from crop_pictures import main  # noqa: E402

VIEWS = ("front", "three-quarter", "profile")
# (name, camera, (row0, row1, col0, col1) of the 480x480 picture, enlargement)
CROPS = (
    ("nose_profile", "profile", (170, 290, 80, 200), 3),
    ("nose_three-quarter", "three-quarter", (170, 290, 110, 230), 3),
    ("nose_below", "three-quarter-low", (150, 290, 110, 250), 3),
    ("neck_profile", "profile", (240, 480, 100, 380), 2),
    ("neck_three-quarter", "three-quarter", (240, 480, 60, 340), 2),
)


if __name__ == "__main__":
    raise SystemExit(main(__doc__.split("\n")[0], CROPS, VIEWS))
