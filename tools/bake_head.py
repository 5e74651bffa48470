"""Bake the RUTH head into ruth_engine/face/data/head.npz (needs scikit-image and pymeshlab).

    .venv/bin/python tools/bake_head.py

Deterministic: the same code gives the same file.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from ruth_engine.face.build.bake import build  # noqa: E402
from ruth_engine.face.model import HEAD_FILE, save_head  # noqa: E402


def main() -> int:
    t0 = time.perf_counter()
    model = build()
    HEAD_FILE.parent.mkdir(parents=True, exist_ok=True)
    save_head(model, HEAD_FILE)
    print(f"wrote {HEAD_FILE}: {model.n_vertices} vertices, {model.n_triangles} triangles, "
          f"{len(model.key_value)} keys, {HEAD_FILE.stat().st_size / 1e6:.2f} MB "
          f"in {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
