"""Bake the head (optionally at a coarse grid) into a scratch file and render a contact sheet.

    .venv/bin/python tools/face_preview.py [--fast] [--model FILE.npz] [-o SHEET.png]

The sheet shows the three neutral views and a row of deformations at 1.0, so a change to
the build can be judged in one picture. ``--model`` renders an existing file instead of baking.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

ROW = ("jaw", "smile", "brow_inner", "brow_outer", "frown", "tongue_out", "blink")


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--fast", action="store_true", help="coarse grid (RUTH_BAKE_FAST)")
    ap.add_argument("--model", type=Path, help="render this .npz instead of baking")
    ap.add_argument("-o", "--out", type=Path, default=Path("/tmp/ruth_sheet.png"))
    args = ap.parse_args()
    if args.fast:
        os.environ["RUTH_BAKE_FAST"] = "1"
    import numpy as np

    from ruth_engine.face.model import load_head_file, save_head
    from ruth_engine.face.params import FaceParams
    from ruth_engine.render.offscreen import Offscreen, standalone_context
    from ruth_engine.render.png import write_png
    from ruth_engine.render.renderer import HeadRenderer

    if args.model is None:
        from ruth_engine.face.build.bake import build

        t0 = time.perf_counter()
        model = build(verbose=True)
        path = Path("/tmp/ruth_preview_head.npz")
        save_head(model, path)
        print(f"baked {model.n_vertices} vertices, {model.n_triangles} triangles "
              f"in {time.perf_counter() - t0:.1f} s -> {path}")
    else:
        path = args.model
    model = load_head_file(path)
    r = HeadRenderer(standalone_context(), model)
    big = Offscreen((400, 400), 2, renderer=r)
    small = Offscreen((240, 240), 2, renderer=r)
    top = [big.image(FaceParams(), v) for v in ("front", "three-quarter", "profile")]
    bottom = [small.image(FaceParams(**{n: 1.0}), "front") for n in ROW]
    bottom += [small.image(FaceParams(jaw=1.0), "three-quarter"),
               small.image(FaceParams(smile=1.0), "three-quarter"),
               small.image(FaceParams(head_yaw=-25, head_pitch=-15), "three-quarter")]
    w = max(400 * 3, 240 * 5)
    sheet = np.full((400 + 240 * 2, w, 3), 255, np.uint8)
    for i, im in enumerate(top):
        sheet[:400, i * 400:(i + 1) * 400] = im
    for i, im in enumerate(bottom):
        r0 = 400 + 240 * (i // 5)
        c0 = 240 * (i % 5)
        sheet[r0:r0 + 240, c0:c0 + 240] = im
    write_png(sheet, args.out)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
