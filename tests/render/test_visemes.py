"""Every viseme class is distinct (issue 12): at the middle of each class spoken between two
silences (ruth_engine.animate.poses), the front view's mouth region at 640x480 differs from
every other class's by at least FLOOR (mean absolute difference of the pixels, 0..1).

The classes are the issue's: p b m, f v, th, "ee", "oo"/w, "aa", t d (l n share the tongue-up
shape with them) and sh ch. Before issue 12 the closest pair (ih and DD) differed by 0.026.
"""

from __future__ import annotations

import itertools

import pytest

from ruth_engine.animate.poses import viseme_pose
from ruth_engine.face import FaceParams
from ruth_engine.render.mouth import dark_area, difference

try:
    from ruth_engine.render.offscreen import GLUnavailable, Offscreen, standalone_context

    standalone_context()
    GL_REASON = ""
except (ImportError, GLUnavailable) as exc:  # pragma: no cover - depends on the machine
    GL_REASON = f"no OpenGL context: {exc}"

pytestmark = pytest.mark.skipif(bool(GL_REASON), reason=GL_REASON or "GL available")

CLASSES = ("PP", "FF", "TH", "ih", "ou", "aa", "DD", "CH")
FLOOR = 0.03


@pytest.fixture(scope="module")
def images() -> dict[str, object]:
    off = Offscreen((640, 480), supersample=1)
    return {c: off.image(viseme_pose(c), "front") for c in CLASSES}


def test_every_pair_of_viseme_classes_differs(images: dict[str, object]) -> None:
    diffs = {(a, b): difference(images[a], images[b], "front")  # type: ignore[arg-type]
             for a, b in itertools.combinations(CLASSES, 2)}
    close = {pair: round(d, 4) for pair, d in diffs.items() if d < FLOOR}
    assert not close, f"viseme classes too alike (floor {FLOOR}): {close}"


def test_open_classes_open_and_closed_ones_close(images: dict[str, object]) -> None:
    off = Offscreen((640, 480), supersample=1)
    rest = dark_area(off.image(FaceParams(), "front"), "front")
    area = {c: dark_area(images[c], "front") for c in CLASSES}  # type: ignore[arg-type]
    assert area["aa"] > max(area[c] for c in CLASSES if c != "aa")  # aa is the open one
    # closed as in tests/render/test_closures.py: at most 3% of the open vowel's dark area
    assert max(rest, area["PP"]) <= 0.03 * area["aa"]
    assert area["FF"] < 0.1 * area["aa"]  # the lower lip closes the mouth under the teeth
