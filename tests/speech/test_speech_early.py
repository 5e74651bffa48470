"""Festival started before the command line is imported (``ruth synth``), with the real
Festival."""

from __future__ import annotations

import pytest

from ruth_engine.markup.model import Attribute, Markup, Word
from ruth_engine.speech import early
from ruth_engine.speech.synthesize import synthesize


@pytest.fixture(autouse=True)
def nothing_left_over():  # type: ignore[no-untyped-def]
    early.take("")
    yield
    early.take("")


@pytest.mark.parametrize("argv", [
    ["ruth", "render", "schedule.json", "-o", "x.mp4"],
    ["ruth", "synth", "--help"],
    ["ruth", "synth", "f.ruth", "-o", "out", "--voice", "nobody"],
    ["pytest", "synth", "f.ruth", "-o", "out"],
    [],
])
def test_only_ruth_synth_starts_festival(argv: list[str]) -> None:
    early.start_for_command(argv)
    assert early.take("kal") is None


def test_ruth_synth_starts_the_voice_it_names_and_hands_it_over_once() -> None:
    early.start_for_command(["/usr/bin/ruth", "synth", "f.ruth", "-o", "out", "--voice=ked"])
    festival = early.take("ked")
    assert festival is not None
    try:
        assert festival.running
        speech = synthesize(Markup((Word("hello", (Attribute("accent", "H*"), Attribute("tone", "L-L%"))),), "<test>"), "ked", festival)
        assert speech.voice.startswith("ked") and len(speech.samples) > 1000
        assert early.take("ked") is None  # handed over once
    finally:
        festival.close()


def test_a_child_for_another_voice_is_stopped() -> None:
    early.start_for_command(["ruth", "synth", "f.ruth", "-o", "out"])  # the default voice
    festival = early._started.get("kal")
    assert festival is not None and festival.running
    assert early.take("slt") is None
    assert not festival.running
