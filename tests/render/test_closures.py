"""Closures are closures (issue 12): at the middle of every p, b, m of real Festival
utterances, smiling or not, at the voice's rate and faster, the mouth region of a close-up
shows at most 3% of the dark mouth-inside area that an open vowel shows; the mouth at rest is
sealed; a release opens from the centre.

Skipped, with the reason printed, only where no OpenGL context can be made or Festival is
missing.
"""

from __future__ import annotations

import shutil
from functools import lru_cache

import numpy as np
import pytest

from ruth_engine.animate.settings import default_coarticulation
from ruth_engine.animate.track import params_at
from ruth_engine.face import FaceParams
from ruth_engine.markup.reader import parse_markup
from ruth_engine.face.build.layout import MOUTH_HALF_WIDTH
from ruth_engine.render.mouth import BOX, dark_area, dark_mask
from ruth_engine.schedule.derive import derive_schedule
from ruth_engine.schedule.model import Schedule
from ruth_engine.schedule.rate import at_rate
from ruth_engine.speech.synthesize import synthesize

try:
    from ruth_engine.render.offscreen import GLUnavailable, Offscreen, standalone_context

    standalone_context()
    GL_REASON = ""
except (ImportError, GLUnavailable) as exc:  # pragma: no cover - depends on the machine
    GL_REASON = f"no OpenGL context: {exc}"

pytestmark = pytest.mark.skipif(bool(GL_REASON), reason=GL_REASON or "GL available")

SIZE = (320, 240)
MAX_SHARE = 0.03
BILABIALS = frozenset({"p", "b", "m"})
UTTERANCES = {
    "mama": ("mama", "made", "maple", "pie"),
    "bob": ("Bob", "bought", "a", "big", "plum"),
    "pam": ("maybe", "Pam", "will", "bump", "into", "them"),
}
# The aa viseme's goals (ruth_engine/data/coarticulation.toml): an open vowel.
OPEN_VOWEL = FaceParams(jaw=0.7, stretch=0.1, lower_lower=0.1)


@pytest.fixture(scope="module")
def off() -> Offscreen:
    return Offscreen(SIZE, supersample=1)


@pytest.fixture(scope="module")
def open_area(off: Offscreen) -> int:
    area = dark_area(off.image(OPEN_VOWEL, "mouth"))
    assert area > 1500  # the reference really shows the inside of the mouth
    return area


def markup(words: tuple[str, ...], smile: bool) -> str:
    items = []
    for i, w in enumerate(words):
        attrs = ['(accent "H*")'] if i in (0, len(words) - 2) else []
        if smile and i == 0:
            attrs.append('(smile "S")')
        if i == len(words) - 1:
            attrs += ['(accent "H*")', '(tone "L-L%")'] + (["(smile)"] if smile else [])
        items.append(f"({w} ({' '.join(attrs)}))")
    return "(" + "\n ".join(items) + ")"


@lru_cache(maxsize=None)
def speak(name: str, smile: bool) -> Schedule:
    if shutil.which("festival") is None:
        pytest.skip("Festival is not installed (`make setup` installs it)")
    parsed = parse_markup(markup(UTTERANCES[name], smile))
    speech = synthesize(parsed)
    return derive_schedule(parsed, speech.utterance, "speech.wav", voice=speech.voice)


@pytest.mark.festival
@pytest.mark.parametrize("rate", [1.0, 1.6])
@pytest.mark.parametrize("smile", [False, True], ids=["plain", "smiling"])
@pytest.mark.parametrize("name", sorted(UTTERANCES))
def test_lips_are_sealed_at_the_middle_of_every_bilabial(off: Offscreen, open_area: int,
                                                        name: str, smile: bool, rate: float
                                                        ) -> None:
    schedule = at_rate(speak(name, smile), rate)
    bilabials = [v for v in schedule.visemes if v.phone in BILABIALS]
    assert len(bilabials) >= 3
    if smile:
        assert max(a.intensity for a in schedule.actions if a.channel == "smile") >= 0.5
    vowel = [v for v in schedule.visemes if v.viseme == "aa"]
    shares = []
    for v in bilabials:
        t = 0.5 * (v.start + v.end)
        params = params_at(schedule, t)
        assert not smile or params.smile > 0.3
        shares.append(dark_area(off.image(params, "mouth")) / open_area)
    assert max(shares) <= MAX_SHARE, [f"{v.phone}@{v.start:.3f}: {s:.3f}"
                                      for v, s in zip(bilabials, shares)]
    # ... while the vowels between them do open the mouth (the test can fail).
    if vowel:
        v = max(vowel, key=lambda v: v.end - v.start)
        opened = dark_area(off.image(params_at(schedule, 0.5 * (v.start + v.end)), "mouth"))
        assert opened > 0.1 * open_area


@pytest.mark.parametrize("smile", [0.0, 0.5, 1.0])
def test_the_mouth_at_rest_is_sealed_smiling_or_not(off: Offscreen, open_area: int,
                                                    smile: float) -> None:
    assert dark_area(off.image(FaceParams(smile=smile), "mouth")) <= MAX_SHARE * open_area


@pytest.mark.parametrize("smile", [0.0, 1.0])
def test_a_closure_at_its_limits_stays_sealed(off: Offscreen, open_area: int, smile: float
                                              ) -> None:
    """What the PP constraint allows: its floors and ceilings, the most stretch and smile."""
    model = default_coarticulation()
    pp = next(c for c in model.constraints if c.viseme == "PP")
    values = {name: ceiling for name, ceiling in pp.ceilings}
    values.update({name: 1.0 for name, _ in pp.floors})
    for stretch in (0.0, 0.5, 1.0):
        params = FaceParams(**values, stretch=stretch, smile=smile)
        assert dark_area(off.image(params, "mouth")) <= MAX_SHARE * open_area, params


def opening(mask: np.ndarray) -> np.ndarray:
    """The columns of the widest run of adjacent columns holding dark pixels: the opening
    between the lips (a stray shadow pixel at a corner is not part of it)."""
    cols = np.nonzero(mask.any(axis=0))[0]
    runs = np.split(cols, np.nonzero(np.diff(cols) > 1)[0] + 1)
    widest: np.ndarray = max(runs, key=len)
    return widest


@pytest.mark.parametrize("smile", [0.0, 0.7])
def test_a_release_opens_from_the_centre(off: Offscreen, smile: float) -> None:
    """As the jaw starts to open, the lips part in the middle first, the corners later."""
    spans = []
    for jaw, most in ((0.07, 0.55), (0.1, 0.75)):
        mask = dark_mask(off.image(FaceParams(jaw=jaw, smile=smile), "mouth"))
        assert mask.sum() > 0
        cols = opening(mask)
        # the lips' width in pixels (a full smile widens the mouth by about a fifth)
        lips = 2 * MOUTH_HALF_WIDTH / (2 * BOX[0]) * mask.shape[1] * (1 + 0.2 * smile)
        spans.append(cols.max() - cols.min())
        assert spans[-1] <= most * lips
        assert abs(0.5 * (cols.min() + cols.max()) - 0.5 * mask.shape[1]) <= 0.1 * lips
    assert spans[0] < spans[1]
