"""Recording mode: a recording and its annotations (Qt-free).

The recording is read, its pitch tracked and its words aligned once (on the loader
thread); each later version of the markup only has its prosody laid on the aligned
utterance again (``with_prosody``) and its schedule derived, which takes milliseconds: an
edit never touches the audio nor aligns again, unless it changes the words themselves.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ruth_engine.align.prosody import with_prosody
from ruth_engine.align.text import with_pause_tones
from ruth_engine.audio import read_audio
from ruth_engine.batch import ANNOTATION_SUFFIXES, AUDIO_SUFFIXES, read_annotation
from ruth_engine.markup.model import Markup
from ruth_engine.schedule.derive import derive_schedule
from ruth_engine.timed import TimedUtterance
from workbench.document import Loaded
from workbench.loader import Job
from workbench.sampled import Sampled, pitch_track

# align_markup(samples, rate, markup, source=...) -> TimedUtterance; tests pass a fake
Aligner = Callable[..., TimedUtterance]


def is_recording(path: Path) -> bool:
    return path.suffix.lower() in AUDIO_SUFFIXES


def transcript_beside(audio: Path) -> Path | None:
    """The annotation with the recording's name (.ruth, .eaf, .TextGrid, .txt), best first."""
    for suffix in ANNOTATION_SUFFIXES:
        for candidate in audio.parent.glob(audio.stem + ".*"):
            if candidate.suffix.lower() == suffix:
                return candidate
    return None


def read_transcript(path: Path) -> tuple[Markup, bool]:
    """The markup of a transcript file, and whether it was plain text (no prosody)."""
    return read_annotation(path)


def _default_aligner(samples: npt.NDArray[np.float32], rate: int, markup: Markup,
                     source: str = "<audio>") -> TimedUtterance:
    from ruth_engine.align import align_markup

    return align_markup(samples, rate, markup, source=source)


@dataclass(frozen=True)
class _Audio:
    samples: npt.NDArray[np.float32]  # (n_samples,) mono
    rate_hz: int
    pitch: Sampled


class RecordingSource:
    """One recording; its audio and its alignment are kept between jobs (under a lock:
    jobs run on the loader thread)."""

    def __init__(self, path: Path, aligner: Aligner | None = None) -> None:
        self.path = path
        self._aligner = aligner or _default_aligner
        self._lock = threading.Lock()
        self._audio: _Audio | None = None
        self._aligned: tuple[tuple[str, ...], TimedUtterance] | None = None
        self.alignments = 0  # how many times the words were aligned (tests, status)

    def job(self, markup: Markup, plain: bool = False) -> Job:
        """The loader job: the recording with ``markup``'s schedule. ``plain``: the markup
        is a bare transcript, phrased by the pauses found."""
        return lambda: self.load(markup, plain)

    def load(self, markup: Markup, plain: bool = False) -> Loaded:
        with self._lock:
            audio = self._read()
            aligned = self._align(markup, audio)
        if plain:
            markup = with_pause_tones(markup, aligned)
        schedule = derive_schedule(markup, with_prosody(markup, aligned), self.path.name)
        return Loaded(schedule, audio.samples, audio.rate_hz, audio.pitch, markup)

    def _read(self) -> _Audio:
        if self._audio is None:
            samples, rate = read_audio(self.path)
            self._audio = _Audio(samples, rate, pitch_track(samples, rate))
        return self._audio

    def _align(self, markup: Markup, audio: _Audio) -> TimedUtterance:
        words = tuple(w.text for w in markup.words)
        if self._aligned is None or self._aligned[0] != words:
            utterance = self._aligner(audio.samples, audio.rate_hz, markup,
                                      source=self.path.name)
            self._aligned = (words, utterance)
            self.alignments += 1
        return self._aligned[1]

    @property
    def aligned(self) -> TimedUtterance | None:
        return self._aligned[1] if self._aligned is not None else None
