"""Markup -> speech: a waveform and its timed utterance, through Festival.

The entry point "synthesise from markup"; recorded speech has its own ("align a
recording"), and both yield a :class:`Speech`.
"""

from __future__ import annotations

import atexit
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt
import soundfile

from ruth_engine.markup.model import Markup
from ruth_engine.homographs import homograph_pos
from ruth_engine.markup.validate import validate
from ruth_engine.speech.festival import FestivalProcess, Ticket
from ruth_engine.speech.readback import RawReply, parse_reply, timed_utterance
from ruth_engine.speech.scheme import FestivalWord, scheme_string, scheme_word_list
from ruth_engine.speech.scratch import scratch_path
from ruth_engine.speech.spoken import SpokenWord, spoken_words
from ruth_engine.speech.voices import DEFAULT_VOICE, Voice, get_voice
from ruth_engine.errors import FestivalError, MarkupError, Problem
from ruth_engine.timed import TimedUtterance


@dataclass(frozen=True)
class Speech:
    utterance: TimedUtterance
    samples: npt.NDArray[np.float32]  # (n_samples,) mono, -1..1
    sample_rate_hz: int
    voice: str
    warnings: tuple[str, ...] = ()


_shared: FestivalProcess | None = None


def shared_festival() -> FestivalProcess:
    """The process-wide Festival child, started on first use and closed at exit."""
    global _shared
    if _shared is None:
        _shared = FestivalProcess()
        atexit.register(_shared.close)
    return _shared


def synthesize(markup: Markup, voice: str = DEFAULT_VOICE,
               festival: FestivalProcess | None = None) -> Speech:
    """Validate the markup, have Festival say it, and read back every timing."""
    return start_synthesis(markup, voice, festival).result()


def start_synthesis(markup: Markup, voice: str = DEFAULT_VOICE,
                    festival: FestivalProcess | None = None) -> PendingSpeech:
    """``synthesize`` up to Festival's answer: the markup validated and the request sent,
    so that Festival works while the caller goes on (the workbench sends an edit's request
    from the GUI thread before it lays out its views again, and reads the answer on its
    loader thread). Replies are read in the order sent."""
    validate(markup)
    chosen = get_voice(voice)
    spoken = spoken_words(markup)
    words, owner = festival_words(markup, spoken)
    process = festival or shared_festival()
    wav = scratch_path("speech.wav")  # never below a TMPDIR Festival cannot be sent
    try:
        ticket = process.send(_synth_call(chosen, wav, words))
    except BaseException:
        wav.unlink(missing_ok=True)
        raise
    return PendingSpeech(markup, chosen, owner, process, ticket, wav, 15 + 0.5 * len(words))


@dataclass(frozen=True, eq=False)
class PendingSpeech:
    """A synthesis sent to Festival whose answer is not read yet."""

    markup: Markup
    voice: Voice
    owner: list[int]  # the markup word of each Festival word
    process: FestivalProcess
    ticket: Ticket
    wav: Path  # where Festival writes the speech (removed once read, or by ``discard``)
    timeout_s: float

    def result(self) -> Speech:
        """Wait for Festival's answer and read back the speech and every timing."""
        try:
            reply = self.process.reply(self.ticket, self.timeout_s)
            raw = _parse(reply, self.process)
            samples, rate = _read_wave(self.wav)
        finally:
            self.discard()
        markup, owner = self.markup, self.owner
        _check_pronounced(markup, raw.syllables, owner)
        utterance = timed_utterance(raw, [w.text for w in markup.words], owner)
        warnings = tuple(f"Festival's rules made an out-of-order F0 target at {t.time:.3f} s; "
                         "it was dropped" for t in utterance.dropped_targets)
        if not self.voice.follows_f0:
            from ruth_engine.speech.impose import impose_targets

            samples = impose_targets(samples, rate, utterance.targets)
        return Speech(utterance, samples, rate, self.voice.name, warnings)

    def discard(self) -> None:
        """Remove the speech file (for a synthesis never read: once Festival answered it,
        i.e. once a request sent after it was read)."""
        self.wav.unlink(missing_ok=True)


def festival_words(markup: Markup, spoken: Sequence[SpokenWord]) -> tuple[list[FestivalWord], list[int]]:
    """The Words list for Festival, and for each Festival word the markup word it says.

    Register goes on a word's first part; accent and tone on its last (English stresses
    the last part of "well known", "five hundred"); a part-of-speech tag on every part: the
    markup's ``pos``, else, for a noun/verb homograph, the reading its context calls for
    (``ruth_engine.homographs``), else none (Festival's tagger decides).
    """
    words: list[FestivalWord] = []
    owner: list[int] = []
    texts = [w.text for w in markup.words]
    for item in spoken:
        word = markup.words[item.markup_index]
        last = len(item.parts) - 1
        for k, part in enumerate(item.parts):
            features = []
            if k == 0 and word.value("register"):
                features.append(("register", word.value("register") or ""))
            for name in ("accent", "tone") if k == last else ():
                if word.value(name):
                    features.append((name, word.value(name) or ""))
            pos = word.value("pos") or homograph_pos(texts, item.markup_index)
            if pos:
                features.append(("pos", pos))
            words.append((part, features))
            owner.append(item.markup_index)
    return words, owner


def _synth_call(voice: Voice, wav: Path, words: list[FestivalWord]) -> str:
    return (f"(ruth_synth {voice.scheme_arguments()} {scheme_string(str(wav))} "
            f"{scheme_word_list(words)})")


def _parse(reply: list[list[str]], process: FestivalProcess) -> RawReply:
    try:
        return parse_reply(reply)
    except FestivalError as exc:
        tail = process.stderr_tail()
        raise FestivalError(f"{exc}" + (f"\nFestival said:\n{tail}" if tail else "")) from exc


def _read_wave(path: Path) -> tuple[npt.NDArray[np.float32], int]:
    try:
        samples, rate = soundfile.read(str(path), dtype="float32", always_2d=False)
    except (OSError, RuntimeError) as exc:
        raise FestivalError(f"Festival wrote no readable wave ({exc})") from exc
    return np.asarray(samples, dtype=np.float32), int(rate)


def _check_pronounced(markup: Markup, syllables: Sequence[tuple[int, int, float, float]],
                      owner: Sequence[int]) -> None:
    """Festival says nothing at all for a word it cannot pronounce: make that an error."""
    voiced = {owner[festival_word - 1] for festival_word, *_ in syllables}
    problems = [
        Problem(markup.source, w.line, w.column, w.text,
                "Festival found no pronunciation for this word")
        for i, w in enumerate(markup.words) if i not in voiced
    ]
    if problems:
        raise MarkupError(problems)
