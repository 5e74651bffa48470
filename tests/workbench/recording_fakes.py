"""A recording without pocketsphinx: the fake voiced Figure 6 buzz as a WAV, and an
aligner that times any markup with Figure 6's words as the golden schedule does (with
``force``, any eight words)."""

from __future__ import annotations

import threading
from dataclasses import replace
from pathlib import Path
from typing import Any

import soundfile

from ruth_engine.markup.model import Markup
from ruth_engine.timed import TimedUtterance
from workbench.document import Document, Reply
from workbench.loader import SyncLoader
from workbench.session import Session
from workbench_fakes import RATE_HZ, FakeSynthesiser, golden_schedule, utterance_of, voiced_samples


def recording_wav(folder: Path, name: str = "take1.wav") -> Path:
    path = folder / name
    soundfile.write(str(path), voiced_samples(golden_schedule()), RATE_HZ)
    return path


class FakeAligner:
    """Figure 6's golden timing for its eight words; ``calls`` counts alignments."""

    def __init__(self) -> None:
        self.utterance = utterance_of(golden_schedule())
        self.calls = 0
        self.lock = threading.Lock()

    def __call__(self, samples: Any, rate: int, markup: Markup, source: str = "",
                 force: bool = False) -> TimedUtterance:
        with self.lock:
            self.calls += 1
        texts = [w.text for w in markup.words]
        if force and len(texts) == len(self.utterance.words):  # no fit check: any 8 words
            return replace(self.on(samples, rate), words=tuple(
                replace(w, text=t) for w, t in zip(self.utterance.words, texts)))
        if texts != [w.text for w in self.utterance.words]:
            from ruth_engine.align import AlignmentError

            raise AlignmentError(f"{source}: the transcript does not fit the recording")
        return self.on(samples, rate)

    def on(self, samples: Any, rate: int) -> TimedUtterance:
        """The golden timing on this recording, as the real aligner gives it: as long as the
        recording (to the microsecond), the last pause running to its end."""
        duration = round(len(samples) / rate, 6)
        phones = self.utterance.phones
        if phones and phones[-1].phone == "pau":
            phones = phones[:-1] + (replace(phones[-1], end=duration),)
        return replace(self.utterance, phones=phones, duration=duration)


def sync_session() -> tuple[Session, Document, list[Reply]]:
    """A session on the calling thread, with the fake synthesiser and aligner."""
    document = Document()
    replies: list[Reply] = []

    def take(reply: Reply) -> None:
        replies.append(reply)
        document.accept(reply)
    session = Session(document, SyncLoader(take).submit, FakeSynthesiser())
    session.aligner = FakeAligner()
    return session, document, replies
