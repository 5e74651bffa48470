"""FestivalSynthesiser.prefetch: the workbench's file synthesised while the window is built,
handed to the first call for that markup, and nothing kept for other markup or a failure."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from ruth_engine.live import synthesiser as module
from ruth_engine.live.synthesiser import FestivalSynthesiser
from ruth_engine.markup.reader import parse_markup, read_markup

FIGURE6 = Path(__file__).resolve().parents[2] / "examples" / "figure6.ruth"


@pytest.fixture
def calls(monkeypatch: pytest.MonkeyPatch) -> list[Any]:
    """synthesize() replaced: each call recorded, its speech a fresh object."""
    made: list[Any] = []

    def fake(markup: Any, voice: str, festival: Any) -> object:
        made.append(markup)
        return object()
    monkeypatch.setattr(module, "synthesize", fake)
    return made


def synthesiser() -> FestivalSynthesiser:
    return FestivalSynthesiser("kal", festival=object())  # type: ignore[arg-type]


def test_the_first_call_for_the_prefetched_markup_gets_its_speech(calls: list[Any]) -> None:
    synth = synthesiser()
    synth.prefetch(lambda: read_markup(FIGURE6)).join()
    assert len(calls) == 1
    early = synth(read_markup(FIGURE6))  # equal markup, read again as the window does
    assert len(calls) == 1
    assert synth(read_markup(FIGURE6)) is not early  # once only: an edit speaks again
    assert len(calls) == 2


def test_other_markup_is_synthesised(calls: list[Any]) -> None:
    synth = synthesiser()
    synth.prefetch(lambda: read_markup(FIGURE6)).join()
    other = parse_markup("((hello) (there))", "<typed>")
    synth(other)
    assert calls[-1] == other and len(calls) == 2


def test_a_failed_prefetch_keeps_nothing(calls: list[Any]) -> None:
    synth = synthesiser()

    def unreadable() -> Any:
        raise OSError("gone")
    synth.prefetch(unreadable).join()
    markup = read_markup(FIGURE6)
    synth(markup)
    assert calls == [markup]
