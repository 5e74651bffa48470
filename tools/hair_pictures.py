"""Pictures for judging the hair (docs/face.md, "Round 7: hair"): the head at rest from the
front, three-quarter, profile and back, the nod's peak from the front (the crown's outline as
an utterance's nod shows it), and close-ups of the fringe's edge and of the nape.

    .venv/bin/python tools/hair_pictures.py [--model FILE.npz] [--out DIR]

Writes DIR/front.png, three-quarter.png, profile.png, back.png, nod.png (480x480) and
fringe_edge.png, nape.png (crops, enlarged).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))

import face_turnaround  # noqa: E402
from face_closeups import write_closeups  # noqa: E402

from ruth_engine.face.model import load_head_file  # noqa: E402
from ruth_engine.face.params import FaceParams  # noqa: E402
from ruth_engine.render.offscreen import Offscreen, standalone_context  # noqa: E402
from ruth_engine.render.png import write_png  # noqa: E402
from ruth_engine.render.renderer import HeadRenderer  # noqa: E402

REST = FaceParams()
NOD = FaceParams(head_pitch=12.0)  # the peak of a downward jog
VIEWS = (("front", REST, "front"), ("three-quarter", REST, "three-quarter"),
         ("profile", REST, "profile"), ("back", REST, "back"), ("nod", NOD, "front"))
# (name, pose, view, (row0, row1, col0, col1) of the 480x480 picture, enlargement)
CROPS = (
    ("fringe_edge", REST, "three-quarter", (60, 200, 120, 360), 2),
    ("nape", REST, "profile", (120, 360, 220, 400), 2),
)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--model", type=Path, help="render this head .npz instead of the engine's")
    ap.add_argument("--out", type=Path, required=True, help="folder for the pictures")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    face_turnaround.install_cameras()
    model = load_head_file(args.model) if args.model else None
    off = Offscreen((480, 480), supersample=2, renderer=HeadRenderer(standalone_context(), model))
    for name, params, view in VIEWS:
        write_png(off.image(params, view), args.out / f"{name}.png")
    write_closeups(off, CROPS, args.out)
    print(f"wrote {len(VIEWS) + len(CROPS)} pictures to {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
