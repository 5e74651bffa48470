"""An aligner that answers as the engine's does in the workbench (an ``Aligned`` with its
fit report, never refusing), with one word that does not fit, and that keeps the language
and aligner it was asked for."""

from __future__ import annotations

from typing import Any

from ruth_engine.align.aligner import Aligned
from ruth_engine.align.fit import FitReport, WordFit
from ruth_engine.markup.model import Markup
from espeak_speech import espeak_speech
from recording_fakes import FakeAligner

MISFIT = 2  # Figure 6's third word
GERMAN = "Der Nordwind und die Sonne stritten sich, wer von ihnen der Stärkere wäre."


def german_speech() -> tuple[Any, int, list[tuple[float, float, str]]]:
    """eSpeak's German speech of :data:`GERMAN` through Praat, and its own word intervals
    (tests/espeak_speech.py, as tests/align/test_align_praat.py makes its recordings)."""
    return espeak_speech(GERMAN, "German")


class MisfitAligner(FakeAligner):
    def __init__(self) -> None:
        super().__init__()
        self.asked: list[dict[str, Any]] = []

    def __call__(self, samples: Any, rate: int, markup: Markup, source: str = "",  # type: ignore[override]
                 force: bool = False, **options: Any) -> Aligned:
        self.asked.append(dict(options, force=force))
        utterance = FakeAligner.__call__(self, samples, rate, markup, source, True)
        words = []
        for i, w in enumerate(utterance.words):
            bad = i == MISFIT
            words.append(WordFit(i, w.text, w.start, w.end, 30, -90.0 if bad else -2.0, -4.0,
                                 "scores -90.0 per frame, the free phone loop -4.0 over the "
                                 "same 0.30 s: 86.0 worse (limit 55)" if bad else None))
        labels = tuple(f"word {i + 1} {w.text!r} at {w.start:.2f}-{w.end:.2f} s"
                       for i, w in enumerate(utterance.words))
        return Aligned(utterance, FitReport(-6.0, -4.0, tuple(words), (), labels))
