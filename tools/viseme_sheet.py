"""The viseme contact sheet of docs/face.md: every viseme class at its middle, as the lip
model makes it (ruth_engine.animate.poses.viseme_pose), in a mouth close-up from the front and
in profile.

    .venv/bin/python tools/viseme_sheet.py [--out DIR]

Writes DIR/CLASS_front.png and DIR/CLASS_profile.png for each class (default
docs/images/face/visemes) and prints the markdown table that docs/face.md shows.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ruth_engine.animate.poses import viseme_pose  # noqa: E402
from ruth_engine.animate.settings import default_coarticulation  # noqa: E402
from ruth_engine.render.offscreen import Offscreen  # noqa: E402
from ruth_engine.render.png import write_png  # noqa: E402
from ruth_engine.schedule.visemes import viseme_table  # noqa: E402

SIZE = (320, 240)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "images" / "face" / "visemes")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    off = Offscreen(SIZE, supersample=2)
    descriptions = viseme_table()[0]
    rows = ["| class | what | front | profile |", "|---|---|---|---|"]
    rel = args.out.relative_to(ROOT / "docs") if args.out.is_relative_to(ROOT / "docs") else args.out
    for name in default_coarticulation().visemes:
        params = viseme_pose(name)
        for view, suffix in (("mouth", "front"), ("mouth-profile", "profile")):
            write_png(off.image(params, view), args.out / f"{name}_{suffix}.png")
        rows.append(f"| `{name}` | {descriptions.get(name, '')} | ![{name}, front]({rel}/{name}_front.png) "
                    f"| ![{name}, profile]({rel}/{name}_profile.png) |")
    print("\n".join(rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
