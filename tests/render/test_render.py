"""Rendering at small sizes: pixel probes where a deformation should (and should not)
change the picture, an approved image, and the ``ruth pose`` command.

Skipped, with the reason printed, only where no OpenGL context can be made.
Set RUTH_APPROVE=1 to rewrite the approved images.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from ruth_engine.face import FaceParams
from ruth_engine.render.camera import projection, view_matrix

try:
    from ruth_engine.render.offscreen import GLUnavailable, Offscreen, render_png, standalone_context

    standalone_context()
    GL_REASON = ""
except (ImportError, GLUnavailable) as exc:  # pragma: no cover - depends on the machine
    GL_REASON = f"no OpenGL context: {exc}"

pytestmark = pytest.mark.skipif(bool(GL_REASON), reason=GL_REASON or "GL available")

SIZE = (160, 120)
APPROVED = Path(__file__).with_name("approved")


@pytest.fixture(scope="module")
def off() -> Offscreen:
    return Offscreen(SIZE, supersample=1)


def pixel(point: tuple[float, float, float], view: str = "front") -> tuple[int, int]:
    """Where a model point lands in a SIZE image: (row, column)."""
    p = projection(SIZE[0] / SIZE[1]) @ view_matrix(view) @ np.array([*point, 1.0])
    x, y = p[0] / p[3], p[1] / p[3]
    return int((1 - y) / 2 * SIZE[1]), int((x + 1) / 2 * SIZE[0])


def region(img: np.ndarray, centre: tuple[float, float, float], half: int = 6) -> np.ndarray:
    r, c = pixel(centre)
    return img[r - half:r + half, c - half:c + half].astype(np.int16)


def changed(a: np.ndarray, b: np.ndarray) -> float:
    return float((np.abs(a.astype(np.int16) - b.astype(np.int16)).max(axis=-1) > 24).mean())


MOUTH = (0.0, -0.52, 0.9)
BROW = (0.15, 0.3, 0.8)
EYE = (0.315, 0.02, 0.77)
FOREHEAD = (0.0, 0.45, 0.85)


def test_the_head_is_drawn_in_the_middle(off: Offscreen) -> None:
    img = off.image()
    corner = img[:8, :8].reshape(-1, 3).mean(axis=0)
    face = region(img, (0.0, -0.1, 0.9)).reshape(-1, 3).mean(axis=0)
    assert face[0] > face[2] + 30  # warm skin against a cool backdrop
    assert corner[2] >= corner[0]


def test_jaw_changes_the_mouth_and_not_the_eyes(off: Offscreen) -> None:
    a, b = off.image(), off.image(FaceParams(jaw=1.0))
    assert changed(region(a, MOUTH), region(b, MOUTH)) > 0.2
    assert changed(region(a, EYE), region(b, EYE)) == 0.0
    assert changed(region(a, FOREHEAD), region(b, FOREHEAD)) == 0.0
    mouth = region(b, (0.0, -0.6, 0.9), 3).reshape(-1, 3).mean(axis=0)
    assert mouth.sum() < region(a, (0.0, -0.6, 0.9), 3).reshape(-1, 3).mean(axis=0).sum()  # dark inside


@pytest.mark.parametrize("name", ["brow_inner", "brow_outer", "frown"])
def test_brows_change_the_brow_region_and_not_the_mouth(off: Offscreen, name: str) -> None:
    a, b = off.image(), off.image(FaceParams(**{name: 1.0}))
    assert changed(a, b) > 0.0
    rows = np.nonzero(np.abs(a.astype(int) - b.astype(int)).max(axis=(1, 2)) > 24)[0]
    # The forehead's skin moves up to the fringe's edge (y 0.56): a raised brow may show a
    # pixel or two more of it under the fringe there
    top, bottom = pixel((0.0, 0.56, 0.8))[0], pixel((0.0, -0.05, 0.8))[0]
    assert rows.min() >= top - 2 and rows.max() <= bottom + 2
    assert changed(region(a, MOUTH), region(b, MOUTH)) == 0.0


def test_blink_covers_the_iris(off: Offscreen) -> None:
    a, b = off.image(), off.image(FaceParams(blink=1.0))
    assert region(b, EYE, 2).mean() > region(a, EYE, 2).mean() + 30  # skin over a dark iris


def test_a_head_turn_changes_the_whole_head(off: Offscreen) -> None:
    a, b = off.image(), off.image(FaceParams(head_yaw=15, head_pitch=5))
    for point in (MOUTH, EYE, BROW):
        assert changed(region(a, point), region(b, point)) > 0.1
    top = pixel((0.0, 1.2, 0.0))[0]
    head_rows = slice(max(top - 4, 0), pixel((0.0, -0.75, 0.6))[0])
    assert changed(a[head_rows], b[head_rows]) > 0.08  # silhouette and features, not one spot
    assert changed(a[-6:], b[-6:]) < 0.05  # the shoulders stay put


def test_three_quarter_view_differs_from_front(off: Offscreen) -> None:
    assert changed(off.image(view="front"), off.image(view="three-quarter")) > 0.1


def _read_png(path: Path) -> np.ndarray:
    import struct
    import zlib

    data, i, idat, w, h = path.read_bytes(), 8, b"", 0, 0
    while i < len(data):
        n = struct.unpack(">I", data[i:i + 4])[0]
        kind = data[i + 4:i + 8]
        if kind == b"IHDR":
            w, h = struct.unpack(">II", data[i + 8:i + 16])
        elif kind == b"IDAT":
            idat += data[i + 8:i + 8 + n]
        i += 12 + n
    raw = np.frombuffer(zlib.decompress(idat), np.uint8).reshape(h, w * 3 + 1)
    assert not raw[:, 0].any()  # our writer uses filter 0 only
    return raw[:, 1:].reshape(h, w, 3)


@pytest.mark.parametrize("name,params,view", [
    ("neutral_front", FaceParams(), "front"),
    ("neutral_three_quarter", FaceParams(), "three-quarter"),
    ("jaw_open", FaceParams(jaw=1.0), "front"),
])
def test_matches_the_approved_image(off: Offscreen, tmp_path: Path, name: str, params: FaceParams,
                                    view: str) -> None:
    from ruth_engine.render.png import write_png

    img = off.image(params, view)
    approved = APPROVED / f"{name}.png"
    if os.environ.get("RUTH_APPROVE"):
        APPROVED.mkdir(exist_ok=True)
        write_png(img, approved)
    assert approved.exists(), f"no approved image {approved}; run with RUTH_APPROVE=1 to make it"
    ref = _read_png(approved)
    bad = changed(img, ref)
    if bad > 0.01:
        write_png(img, approved.with_name(f"{name}.actual.png"))
    assert bad <= 0.01, f"{bad:.1%} of pixels differ from {approved}; actual written beside it"


def test_render_png_writes_a_png(tmp_path: Path) -> None:
    out = tmp_path / "still.png"
    render_png(FaceParams(smile=1.0), out, size=(64, 48))
    img = _read_png(out)
    assert img.shape == (48, 64, 3)
    assert not list(tmp_path.glob("*.part"))


def test_pose_command(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from ruth_engine.render.pose_cli import main

    out = tmp_path / "pose.png"
    assert main(["pose", "jaw=1,brow_inner=0.5", "-o", str(out), "--size", "80x60",
                 "--view", "three-quarter"]) == 0
    assert _read_png(out).shape == (60, 80, 3)
    assert main(["pose", "grin=1", "-o", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert "unknown face parameter 'grin'" in err and "jaw, stretch" in err and "head_yaw" in err
    assert not (tmp_path / "x.png").exists()
