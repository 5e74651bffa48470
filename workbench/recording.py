"""Recording mode: a recording and its annotations (Qt-free).

The recording is read, its pitch tracked and its words aligned once (on the loader
thread); each later version of the markup only has its prosody laid on the aligned
utterance again (``with_prosody``) and its schedule derived, which takes milliseconds: an
edit never touches the audio nor aligns again, unless it changes the words themselves.

A coding (the coder's tiers, ``coded``) is timed by the engine's coded alignment, the one
``ruth align --textgrid`` uses (``ruth_engine.align.coded.align_coding``): timed words
and phones are taken as they are, what has no times is aligned, and a coding whose words
are all timed opens without the aligner's fit check. Words typed in the window, unlike
those opened, are checked against the recording by the fit check first (a relabel the
recording does not say is refused, and shown as a problem).

The language and aligner come from the document (``workbench.alignchoice``). Words that do
not fit are refused (:class:`MisfitRefusal`, which keeps the forced alignment), unless the
coder chose to go on with them: then they are aligned and each carries a ``fit`` attribute
in the schedule (as ``ruth align --force`` writes it), shown on the words tier.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from ruth_engine.align.aligner import Aligned
from ruth_engine.align.command import marked_misfits
from ruth_engine.align.fit import FitReport, check_fit
from ruth_engine.align.prosody import with_prosody
from ruth_engine.align.text import with_pause_tones
from ruth_engine.audio import read_audio
from ruth_engine.batch import ANNOTATION_SUFFIXES, AUDIO_SUFFIXES, read_annotation
from ruth_engine.markup.model import Markup
from ruth_engine.schedule.derive import derive_schedule
from ruth_engine.align.errors import AlignmentError
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.tiers.convert import PHONE_TIER_NAMES
from ruth_engine.tiers.model import TierSet
from ruth_engine.timed import TimedUtterance
from workbench.alignchoice import AlignChoice
from workbench.document import Loaded
from workbench.loader import Job
from workbench.sampled import Sampled, pitch_track

# aligner(samples, rate, markup, source=..., force=..., language=..., aligner=...) ->
# Aligned (with the fit report) or TimedUtterance (force, language and aligner are passed
# only where not the default: force True, no fit check); tests pass a fake
Aligner = Callable[..., "TimedUtterance | Aligned"]
Words = tuple[str, ...]
_QuickKey = tuple[Words, bool, object]  # words, plain, the coded timing (words, phones)
QUICK_S = 0.05  # a load this fast runs again on the GUI thread (Session.resynthesise)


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


class MisfitRefusal(AlignmentError):
    """The fit check refused words of the transcript; ``report`` names them, with scores
    (the alignment made all the same is kept: going on with marked words costs nothing)."""

    def __init__(self, message: str, report: FitReport) -> None:
        super().__init__(message)
        self.report = report


def _default_aligner(samples: npt.NDArray[np.float32], rate: int, markup: Markup,
                     source: str = "<audio>", force: bool = False,
                     language: str | None = None, aligner: str | None = None) -> Aligned:
    """The engine's aligner, always without refusing: the fit report is judged here."""
    from ruth_engine.align.aligner import align_checked

    which, lang = AlignChoice(language, aligner).resolved()
    return align_checked(samples, rate, markup, source=source, force=True, aligner=which,
                         language=lang)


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
        self._aligner: Aligner = aligner or _default_aligner
        self._lock = threading.Lock()
        self._audio: _Audio | None = None
        self._aligned: tuple[Words, TimedUtterance] | None = None
        self._report: FitReport | None = None  # the fit report of the alignment kept
        self._forced = False  # the alignment kept was made without the fit check
        self._judged = False  # its words were put to the fit check (not a coding's, taken)
        self.choice = AlignChoice()  # the language, the aligner, going on with misfits
        # The fit report where the latest job was refused for words that do not fit.
        self.refusal: FitReport | None = None
        self._refused: tuple[Words, bool, AlignmentError] | None = None
        self._opened: Words | None = None  # the words first timed: those opened
        self.alignments = 0  # how many times the words were aligned (tests, status)
        self.how = ""  # how the coding was timed last (align_coding's ``how``), if coded
        self._quick_for: _QuickKey | None = None  # see quick()

    def job(self, markup: Markup, plain: bool = False, coded: TierSet | None = None) -> Job:
        """The loader job: the recording with ``markup``'s schedule. ``plain``: the markup
        is a bare transcript, phrased by the pauses found. ``coded``: the coder's tiers,
        whose word and phone times the schedule takes (the aligner's only fill in what
        they do not time)."""
        return lambda: self.load(markup, plain, coded)

    def use(self, choice: AlignChoice) -> None:
        """Align with ``choice`` from the next job on (a new language or aligner aligns
        again; going on with misfits reuses the alignment the fit check refused)."""
        with self._lock:
            if (choice.language, choice.aligner) != (self.choice.language, self.choice.aligner):
                self._aligned, self._report, self._refused = None, None, None
            self.choice = choice

    def load(self, markup: Markup, plain: bool = False, coded: TierSet | None = None) -> Loaded:
        with self._lock:
            self.refusal = None
            read, alignments = self._audio is not None, self.alignments
            started = time.perf_counter()
            key = self._quick_key(markup, plain, coded)
            self._quick_for = None
            audio = self._read()
            report: FitReport | None = None
            if coded is not None and key[2] is not None:
                aligned = self._coded(markup, coded, audio)
            else:
                aligned = self._align(markup, audio)
            words = key[0]
            if self._aligned is not None and self._aligned[0] == words and self._judged:
                report = self._report  # the words the coder went on with stay marked
            if self._opened is None:
                self._opened = words
            took = time.perf_counter() - started
            if read and alignments == self.alignments and took < QUICK_S:
                self._quick_for = key  # these words again: nothing read, nothing aligned
        if plain:
            markup = with_pause_tones(markup, aligned)
        marked = markup
        # The coder chose to go on with words that did not fit, or some may not (doubts).
        if report is not None and (report.problems or report.doubts):
            marked, _ = marked_misfits(markup, Aligned(aligned, report), self.path.name)
        schedule = derive_schedule(marked, with_prosody(markup, aligned), self.path.name)
        return Loaded(schedule, audio.samples, audio.rate_hz, audio.pitch, markup)

    def quick(self, markup: Markup, plain: bool = False, coded: TierSet | None = None) -> bool:
        """Whether loading ``markup`` would only derive its schedule again (milliseconds):
        the last load had the same words the same way, and read and aligned nothing, and no
        load is running, and it took under ``QUICK_S``. A relabel in recording mode is
        that; new words, or words retimed, are not."""
        return not self._lock.locked() and self._quick_for == self._quick_key(markup, plain, coded)

    @staticmethod
    def _quick_key(markup: Markup, plain: bool, coded: TierSet | None) -> _QuickKey:
        """What decides the aligner's part of a load: the words, and the coded words and
        phones (their times) where the coding has words."""
        words = coded.interval_tier("words") if coded is not None else None
        timing = None if words is None or coded is None else \
            (words, tuple(t for t in coded.tiers if t.name.lower() in PHONE_TIER_NAMES))
        return (tuple(w.text for w in markup.words), plain, timing)

    def take_coding(self) -> None:
        """The next coding's words are the coder's (an import), not typed in the window:
        they are timed as opened, without the fit check where all are timed."""
        self._opened = None
        self._quick_for = None

    def _read(self) -> _Audio:
        if self._audio is None:
            samples, rate = read_audio(self.path)
            self._audio = _Audio(samples, rate, pitch_track(samples, rate))
        return self._audio

    def _align(self, markup: Markup, audio: _Audio) -> TimedUtterance:
        return self._aligned_by(audio.samples, audio.rate_hz, markup)

    def _aligned_by(self, samples: npt.NDArray[np.float32], rate: int, markup: Markup,
                    festival: FestivalProcess | None = None, source: str = "",
                    force: bool = False) -> TimedUtterance:
        """The aligner's utterance of ``markup``, kept while its words stay (a refusal
        too); ``force``: without the fit check (an alignment made with it serves too)."""
        words = tuple(w.text for w in markup.words)
        go_on = force or self.choice.force
        if self._aligned is not None and self._aligned[0] == words and \
                (go_on or not self._forced):
            self._judged = self._judged or not force
            self._judge(go_on)
            return self._aligned[1]
        if self._refused is not None and self._refused[:2] == (words, go_on):
            raise self._refused[2]
        options: dict[str, Any] = {"force": True} if go_on else {}
        if self.choice.language is not None:
            options["language"] = self.choice.language
        if self.choice.aligner is not None:
            options["aligner"] = self.choice.aligner
        try:
            result = self._aligner(samples, rate, markup, source=self.path.name, **options)
        except AlignmentError as exc:
            self._refused = (words, go_on, exc)
            raise
        utterance, self._report = (result.utterance, result.fit) if isinstance(result, Aligned) \
            else (result, None)
        # An alignment with its fit report serves either way: the report judges it.
        self._aligned, self._forced = (words, utterance), go_on and self._report is None
        self._judged = not force  # (force: a coding's words, taken without the check)
        self.alignments += 1
        self._judge(go_on)
        return utterance

    def _judge(self, go_on: bool) -> None:
        """Refuse the alignment kept if its words do not fit and the coder did not choose
        to go on with them."""
        report = self._report
        if report is None or go_on or not report.problems:
            return
        self.refusal = report
        try:
            check_fit(report, self.path.name)
        except AlignmentError as exc:
            raise MisfitRefusal(str(exc).replace("--force aligns anyway and marks the words",
                                                 "the coder may go on with them marked"),
                                report) from None

    @property
    def misfits(self) -> FitReport | None:
        """The fit report of the alignment kept, where some words did not fit."""
        report = self._report
        return report if report is not None and report.problems else None

    def _coded(self, markup: Markup, coded: TierSet, audio: _Audio) -> TimedUtterance:
        """The recording timed by the coding (the engine's coded alignment). Words changed
        in the window since it was opened must pass the fit check first, and the phones
        tier (of the old words) is not taken: the phones are aligned inside the words."""
        from ruth_engine.align.coded import align_coding

        words = tuple(w.text for w in markup.words)
        if self._opened is not None and words != self._opened:
            self._align(markup, audio)  # refused: AlignmentError, shown as a problem
            coded = replace(coded, tiers=tuple(t for t in coded.tiers
                                               if t.name.lower() not in PHONE_TIER_NAMES))
        timing = align_coding(audio.samples, audio.rate_hz, coded, words="words",
                              source=self.path.name, aligner=self._aligned_by)
        self.how = timing.how
        return timing.utterance

    @property
    def aligned(self) -> TimedUtterance | None:
        return self._aligned[1] if self._aligned is not None else None
