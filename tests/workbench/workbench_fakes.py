"""Speech without Festival for the workbench tests: the golden Figure 6 schedule turned
back into a timed utterance, with a synthetic voiced waveform, from a synthesiser whose
calls can be held back (to make a slow reply arrive after a newer request)."""

from __future__ import annotations

import threading
from typing import Any
from pathlib import Path

import numpy as np
import soundfile

from ruth_engine.markup.model import Markup
from ruth_engine.markup.reader import read_markup
from ruth_engine.schedule.io import load_schedule, save_schedule
from ruth_engine.schedule.model import Schedule
from ruth_engine.speech.synthesize import Speech
from ruth_engine.timed import TimedPhone, TimedSyllable, TimedUtterance, TimedWord, ToneEvent

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "figure6.ruth"
GOLDEN = ROOT / "tests" / "golden" / "schedule" / "figure6.kal.schedule.json"
RATE_HZ = 16000


def golden_schedule() -> Schedule:
    return load_schedule(GOLDEN)


def figure6_markup() -> Markup:
    return read_markup(EXAMPLE)


def utterance_of(schedule: Schedule) -> TimedUtterance:
    """The timed utterance a schedule was derived from (as far as the schedule keeps it)."""
    words = tuple(TimedWord(w.text, w.start, w.end, 1) for w in schedule.words)
    syllables = tuple(TimedSyllable(s.word, s.start, s.end, s.stress, s.accent, s.vowel_mid,
                                    s.vowel_mid) for s in schedule.syllables)

    def syllable_at(word: int | None, t: float) -> int | None:
        if word is None:
            return None
        mine = [i for i, s in enumerate(syllables) if s.word == word]
        return min(mine, key=lambda i: 0.0 if syllables[i].start <= t < syllables[i].end
                   else abs(syllables[i].start - t))
    phones = tuple(TimedPhone(p.phone, p.start, p.end, syllable_at(p.word, p.start), p.word)
                   for p in schedule.phones)
    events = tuple(ToneEvent(t.label, syllable_at(t.word, t.time - 1e-6) or 0, t.time)
                   for t in schedule.tones)
    return TimedUtterance(words, syllables, phones, events, (), schedule.duration)


def voiced_samples(schedule: Schedule) -> np.ndarray:
    """A 120 Hz buzz during each word, silence between: enough for a waveform and F0."""
    t = np.arange(round(schedule.duration * RATE_HZ)) / RATE_HZ
    inside = np.zeros_like(t, dtype=bool)
    for w in schedule.words:
        inside |= (t >= w.start) & (t < w.end)
    return (0.4 * np.sin(2 * np.pi * 120.0 * t) * inside).astype(np.float32)


def schedule_folder(folder: Path) -> Path:
    """A schedule.json with its speech.wav in ``folder``; the schedule's path."""
    schedule = golden_schedule()
    save_schedule(schedule, folder / "schedule.json")
    soundfile.write(str(folder / schedule.audio), voiced_samples(schedule), RATE_HZ)
    return folder / "schedule.json"


class FakeSynthesiser:
    """Says any 8-word markup with Figure 6's timing. ``hold()`` makes the next calls wait
    until ``release()``; ``calls`` counts the calls started."""

    voice = "fake"

    def __init__(self) -> None:
        self._schedule = golden_schedule()
        self._utterance = utterance_of(self._schedule)
        self._samples = voiced_samples(self._schedule)
        self._gate = threading.Event()
        self._gate.set()
        self.started = threading.Semaphore(0)
        self.calls = 0

    def hold(self) -> None:
        self._gate.clear()

    def release(self) -> None:
        self._gate.set()

    def __call__(self, markup: Markup) -> Speech:
        self.calls += 1
        self.started.release()
        if not self._gate.wait(timeout=30):
            raise TimeoutError("the test never released the fake synthesiser")
        return Speech(self._utterance, self._samples, RATE_HZ, self.voice)


def close_workbench(wb: Any) -> None:
    """Close, and delete the window now, while no EGL context is current (its GL resources
    go with it)."""
    from PySide6.QtCore import QCoreApplication, QEvent

    wb.close()
    QCoreApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete.value)
