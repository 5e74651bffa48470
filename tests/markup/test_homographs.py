"""Noun/verb homographs: the reading their context calls for, in annotate's markup and at
synthesis (the paper's Figure 6 typed as printed says the noun OB-ject, as with (pos "nn"))."""

from __future__ import annotations

from pathlib import Path

import pytest

from ruth_engine.homographs import homograph_pos
from ruth_engine.markup.reader import parse_markup, read_markup
from ruth_engine.markup.model import Markup, Word
from ruth_engine.schedule.derive import derive_schedule
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.speech.synthesize import synthesize

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "figure6.ruth"


@pytest.mark.parametrize("text, index, pos", [
    ("far greater than any similar object ever discovered", 5, "nn"),
    ("I saw an object there", 3, "nn"),
    ("they object to the plan", 1, "vb"),
    ("please record the new record", 1, "vb"),
    ("please record the new record", 4, "nn"),
    ("we want to present it", 3, "vb"),
    ("the very old present", 3, "nn"),
    ("object", 0, None),
    ("Sometimes protest works", 1, None),  # no telling: Festival decides
    ("the cat sat", 1, None),  # not a homograph
])
def test_context_decides(text: str, index: int, pos: str | None) -> None:
    assert homograph_pos(text.split(), index) == pos


def test_annotate_writes_the_reading_out() -> None:
    from ruth_engine.annotate import annotate

    markup = annotate("Far greater than any similar object ever discovered.")
    assert markup.words[5].value("pos") == "nn"


def _without_pos(markup: Markup) -> Markup:
    return Markup(tuple(Word(w.text, tuple(a for a in w.attributes if a.name != "pos"))
                        for w in markup.words))


@pytest.mark.festival
def test_figure6_as_printed_says_the_noun(festival: FestivalProcess) -> None:
    with_pos = read_markup(EXAMPLE)
    as_printed = _without_pos(with_pos)
    assert as_printed.words[5].value("pos") is None
    a = synthesize(with_pos, "kal", festival)
    b = synthesize(as_printed, "kal", festival)
    stress = [s.stress for s in b.utterance.syllables if s.word == 5]
    assert stress == [1, 0]  # OB-ject
    sa = derive_schedule(with_pos, a.utterance, "speech.wav")
    sb = derive_schedule(as_printed, b.utterance, "speech.wav")
    assert [x.peak_start for x in sa.actions] == [x.peak_start for x in sb.actions]
    # and an explicit (pos "vb") still wins
    verb = parse_markup(str(EXAMPLE.read_text()).replace('(pos "nn")', '(pos "vb")'))
    c = synthesize(verb, "kal", festival)
    assert [s.stress for s in c.utterance.syllables if s.word == 5] == [0, 1]
