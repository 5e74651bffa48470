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
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.speech.readback import RawReply, parse_reply, timed_utterance
from ruth_engine.speech.scheme import FestivalWord, scheme_string, scheme_word_list
from ruth_engine.speech.scratch import scratch_file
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
    validate(markup)
    chosen = get_voice(voice)
    spoken = spoken_words(markup)
    words, owner = festival_words(markup, spoken)
    process = festival or shared_festival()
    with scratch_file("speech.wav") as wav:  # never below a TMPDIR Festival cannot be sent
        reply = process.request(_synth_call(chosen, wav, words), timeout_s=15 + 0.5 * len(words))
        raw = _parse(reply, process)
        samples, rate = _read_wave(wav)
    _check_pronounced(markup, raw.syllables, owner)
    utterance = timed_utterance(raw, [w.text for w in markup.words], owner)
    warnings = tuple(f"Festival's rules made an out-of-order F0 target at {t.time:.3f} s; "
                     "it was dropped" for t in utterance.dropped_targets)
    if not chosen.follows_f0:
        from ruth_engine.speech.impose import impose_targets

        samples = impose_targets(samples, rate, utterance.targets)
    return Speech(utterance, samples, rate, chosen.name, warnings)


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
