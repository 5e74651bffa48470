"""The closure pictures of docs/face.md: the mouth at rest, and at the middle of the fourth 'm'
of "mama made maple pie" (the 'm' of "maple"), plain and with a smile underliner, as Festival
says it and the rules animate it (the utterances of tests/render/test_closures.py).

    .venv/bin/python tools/closure_pictures.py [--suffix after] [--out DIR]

Renders the front view at 480x480 (supersampled 2x), cuts the lower face (rows 144-362,
columns 76-404) and scales it to 240x160 by area averaging. Writes DIR/rest_SUFFIX.png,
mama_maple_m_SUFFIX.png and mama_s_maple_m_SUFFIX.png (default docs/images/face/closure).
Needs Festival.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import numpy.typing as npt

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ruth_engine.animate.track import params_at  # noqa: E402
from ruth_engine.face.params import FaceParams  # noqa: E402
from ruth_engine.markup.reader import parse_markup  # noqa: E402
from ruth_engine.render.offscreen import Offscreen  # noqa: E402
from ruth_engine.render.png import write_png  # noqa: E402
from ruth_engine.schedule.derive import derive_schedule  # noqa: E402
from ruth_engine.speech.synthesize import synthesize  # noqa: E402

ROWS, COLS = (144, 362), (76, 404)  # of the 480x480 front view
OUT_SIZE = (160, 240)  # rows, columns
PLAIN = '((mama ((accent "H*"))) (made ()) (maple ((accent "H*"))) (pie ((accent "H*") (tone "L-L%"))))'
SMILING = ('((mama ((accent "H*") (smile "S"))) (made ()) (maple ((accent "H*")))'
           ' (pie ((accent "H*") (tone "L-L%") (smile))))')


def fourth_m(markup: str) -> FaceParams:
    """The face at the middle of the utterance's fourth 'm' (that of "maple")."""
    parsed = parse_markup(markup)
    speech = synthesize(parsed)
    schedule = derive_schedule(parsed, speech.utterance, "speech.wav", voice=speech.voice)
    m = [v for v in schedule.visemes if v.phone == "m"][3]
    return params_at(schedule, 0.5 * (m.start + m.end))


def shrink(image: npt.NDArray[np.uint8]) -> npt.NDArray[np.uint8]:
    """Area-average ``image`` to OUT_SIZE (each output pixel the mean of the source pixels
    it covers, fractional edges weighted)."""
    def weights(n_in: int, n_out: int) -> npt.NDArray[np.float64]:
        w = np.zeros((n_out, n_in))
        edges = np.linspace(0.0, n_in, n_out + 1)
        for i in range(n_out):
            lo, hi = edges[i], edges[i + 1]
            for j in range(int(np.floor(lo)), int(np.ceil(hi))):
                w[i, j] = min(hi, j + 1) - max(lo, j)
        normalised: npt.NDArray[np.float64] = w / w.sum(axis=1, keepdims=True)
        return normalised
    rows, cols = weights(image.shape[0], OUT_SIZE[0]), weights(image.shape[1], OUT_SIZE[1])
    out = np.einsum("ri,ijc,sj->rsc", rows, image.astype(np.float64), cols)
    shrunk: npt.NDArray[np.uint8] = np.clip(np.rint(out), 0, 255).astype(np.uint8)
    return shrunk


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--suffix", default="after")
    ap.add_argument("--out", type=Path, default=ROOT / "docs" / "images" / "face" / "closure")
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    off = Offscreen((480, 480), supersample=2)
    poses = {"rest": FaceParams(), "mama_maple_m": fourth_m(PLAIN),
             "mama_s_maple_m": fourth_m(SMILING)}
    for name, params in poses.items():
        crop = off.image(params, "front")[ROWS[0]:ROWS[1], COLS[0]:COLS[1]]
        write_png(np.ascontiguousarray(shrink(crop)), args.out / f"{name}_{args.suffix}.png")
    print(f"wrote {len(poses)} closure pictures to {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
