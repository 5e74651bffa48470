"""align(recording, transcript) -> TimedUtterance, the recorded-speech entry point."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ruth_engine.align.boundaries import corrected
from ruth_engine.align.build import bare_utterance
from ruth_engine.align.errors import AlignmentError
from ruth_engine.align.languages import ENGLISH, resolve
from ruth_engine.align.edits import edit_words, transcript_edits
from ruth_engine.align.fit import (DEFAULT_FIT, FitReport, FitThresholds, assess_fit, check_fit,
                                   with_edits)
from ruth_engine.align.chunks import LONG_S, joined, plan, shifted, words_in_part
from ruth_engine.align.lexicon import Pronunciation, lookup, sphinx_phones
from ruth_engine.align.loop import loop_alignment
from ruth_engine.align.prosody import with_prosody
from ruth_engine.align.sphinx import SAMPLE_RATE_HZ, SphinxAlignment, sphinx_align
from ruth_engine.audio import read_audio
from ruth_engine.markup.model import Markup, Word
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.speech.spoken import spoken_words
from ruth_engine.timed import TimedUtterance


def align(audio_path: str | Path, words: Sequence[str] | Markup,
          festival: FestivalProcess | None = None,
          limits: FitThresholds = DEFAULT_FIT) -> TimedUtterance:
    """The words, syllables (with lexical stress) and phones of a recording, timed.

    ``words``: the transcript's words, or markup whose annotations then ride on the
    aligned words (accents on stressed syllables, tone events, break indices).
    Raises AlignmentError, with the scores, if the transcript does not fit.
    """
    markup = words if isinstance(words, Markup) else Markup(tuple(Word(w) for w in words))
    samples, rate = read_audio(audio_path)
    return align_markup(samples, rate, markup, festival, str(audio_path), limits)


@dataclass(frozen=True)
class Aligned:
    utterance: TimedUtterance
    fit: FitReport | None  # None where check=False


def align_markup(samples: npt.NDArray[np.float32], rate: int, markup: Markup,
                 festival: FestivalProcess | None = None, source: str = "<audio>",
                 limits: FitThresholds = DEFAULT_FIT) -> TimedUtterance:
    """As :func:`align`, for samples (n,) already read."""
    return align_checked(samples, rate, markup, festival, source, limits).utterance


def align_checked(samples: npt.NDArray[np.float32], rate: int, markup: Markup,
                  festival: FestivalProcess | None = None, source: str = "<audio>",
                  limits: FitThresholds = DEFAULT_FIT, force: bool = False,
                  aligner: str = "sphinx", language: str = ENGLISH,
                  check: bool = True, boundaries: bool = True) -> Aligned:
    """As :func:`align_markup`, with the fit report; ``force``: a transcript that does
    not fit is aligned all the same (the report names the words that did not fit).
    ``check=False`` (with ``force``): no fit check at all and no report (``fit`` None);
    the phone loop the check needs costs three times the alignment.

    ``aligner``: "sphinx" (pocketsphinx, English only, with the fit check) or "praat"
    (Praat's eSpeak-based aligner, any of :func:`.languages.languages`, with the check of
    :mod:`.sounding`: words over silence or noise).
    ``boundaries``: pocketsphinx's boundaries corrected (:mod:`.boundaries`); False only
    to measure the correction (benchmarks/align.py).
    """
    if not markup.words:
        raise AlignmentError(f"{source}: the transcript has no words")
    if aligner == "praat":
        utterance, lost = _praat(samples, rate, markup, resolve(language), source, force)
        if not check:
            return Aligned(utterance, None)
        from ruth_engine.align.sounding import sounding_report

        sounding = sounding_report(samples, rate, utterance, soundless=lost)
        if not force:
            check_fit(sounding, source)
        return Aligned(utterance, sounding)
    if not check and not force:
        raise AlignmentError("an alignment without the fit check must be forced")
    if aligner != "sphinx":
        raise AlignmentError(f"aligner {aligner!r}: expected sphinx or praat")
    if not resolve(language).startswith("English"):
        raise AlignmentError(f"pocketsphinx aligns English only, not {language}: "
                             f"use the praat aligner")
    spoken = spoken_words(markup)
    parts = [p for s in spoken for p in s.parts]
    owner = [s.markup_index for s in spoken for _ in s.parts]
    if festival is None:
        from ruth_engine.speech.synthesize import shared_festival

        festival = shared_festival()
    lexicon = lookup(edit_words(parts) if check else parts, festival)
    audio = resample(samples, rate)
    pronounce = _pronouncer(lexicon)
    report: FitReport | None = None
    if len(audio) > LONG_S * SAMPLE_RATE_HZ:
        alignment, report = _in_parts(audio, parts, pronounce, source, limits, check)
    else:
        alignment = _sphinx(audio, parts, pronounce, source)
        if check:
            report = fit_report(audio, parts, pronounce, alignment, loop_alignment(audio),
                                limits)
    if report is not None and not force:
        check_fit(report, source, rate)
    if boundaries:
        alignment = corrected(alignment, audio, len(audio) / SAMPLE_RATE_HZ)
    duration = round(len(samples) / rate, 6)
    bare = bare_utterance([w.text for w in markup.words], owner, parts, alignment, lexicon,
                          duration)
    return Aligned(with_prosody(markup, bare), report)


def fit_report(audio: npt.NDArray[np.float32], words: Sequence[str],
               pronounce: Callable[[list[str]], dict[str, str]], alignment: SphinxAlignment,
               loop: SphinxAlignment | None, limits: FitThresholds = DEFAULT_FIT) -> FitReport:
    """The fit check of a recording (16 kHz) of at most :data:`.chunks.LONG_S`: every word
    against the phone loop (:func:`.fit.assess_fit`), then the edit grammar
    (:mod:`.edits`); ``pronounce`` must know :func:`.edits.edit_words`."""
    report = assess_fit(alignment, loop, words, limits)
    if limits.edit_penalty is None:
        return report
    edits = transcript_edits(audio, words, pronounce, limits.edit_penalty, loop,
                             limits.edit_heard_penalty, alignment, limits.filler_penalty)
    # A word the edit brings in, held longer than such words are said, is a drawn-out sound
    # or a hesitation as likely as a word the transcript lacks: a doubt, not a refusal.
    held = [e for e in edits if e.longest_s > limits.edit_longest_word_s]
    return with_edits(report, [(e.index, e.message) for e in edits if e not in held],
                      [(e.index, f"{e.message}, though it lasts {e.longest_s:.2f} s, longer "
                                 f"than such a word is said (a drawn-out sound or a "
                                 f"hesitation?)") for e in held])


def _pronouncer(lexicon: dict[str, Pronunciation]) -> Callable[[list[str]], dict[str, str]]:
    return lambda missing: {w: sphinx_phones(lexicon[w]) for w in missing}


def _sphinx(audio: npt.NDArray[np.float32], parts: Sequence[str],
            pronounce: Callable[[list[str]], dict[str, str]], source: str) -> SphinxAlignment:
    try:
        return sphinx_align(audio, parts, pronounce)
    except AlignmentError as exc:
        raise AlignmentError(f"{source}: {exc}") from exc


def _in_parts(audio: npt.NDArray[np.float32], words: Sequence[str],
              pronounce: Callable[[list[str]], dict[str, str]], source: str,
              limits: FitThresholds,
              check: bool = True) -> tuple[SphinxAlignment, FitReport | None]:
    """A long recording, aligned part by part (:mod:`.chunks`); ``check``: each part
    fit checked against its own phone loop."""
    pieces = plan(audio)
    aligned: list[SphinxAlignment] = []
    loops: list[float] = []
    problems: list[str] = []
    placed = frames = 0
    for k, (a, b) in enumerate(pieces):
        piece = audio[a:b]
        where = f"{source} at {a / SAMPLE_RATE_HZ:.2f}-{b / SAMPLE_RATE_HZ:.2f} s"
        # At most 8 words a second: the grammar need not hold the whole transcript.
        rest = list(words[placed:placed + int(8 * (b - a) / SAMPLE_RATE_HZ) + 10])
        if not rest:
            raise AlignmentError(f"{where}: the transcript's words are all said before this "
                                 f"part of the recording")
        if k == len(pieces) - 1:
            rest = list(words[placed:])
        else:
            try:
                rest = rest[:words_in_part(piece, rest, pronounce)]
            except AlignmentError as exc:
                raise AlignmentError(f"{where}: {exc}") from exc
        part = _sphinx(piece, rest, pronounce, where)
        aligned.append(shifted(part, a / SAMPLE_RATE_HZ, placed, frames))
        if check:
            loop = loop_alignment(piece)
            report = assess_fit(part, loop, rest, limits)
            problems += [f"(in the part at {a / SAMPLE_RATE_HZ:.2f}-{b / SAMPLE_RATE_HZ:.2f} "
                         f"s) {p}" for p in report.recording_problems]
            loops += list(loop.frame_scores if loop is not None else part.frame_scores)
        frames += len(part.frame_scores)
        placed += len(rest)
    if placed != len(words):
        raise AlignmentError(f"{source}: the recording ends before the transcript does: "
                             f"{len(words) - placed} words left, from {words[placed]!r}")
    whole = joined(aligned)
    if not check:
        return whole, None
    loop_whole = SphinxAlignment((), (), 0.0, True, tuple(loops))
    report = assess_fit(whole, loop_whole, words, limits)
    return whole, replace(report, recording_problems=tuple(problems))


def _praat(samples: npt.NDArray[np.float32], rate: int, markup: Markup, language: str,
           source: str, force: bool = False) -> tuple[TimedUtterance, list[int]]:
    """Praat's alignment, and the words it gave no sound (kept with ``force``)."""
    from ruth_engine.align.praat import praat_utterance, praat_words, soundless

    texts = [w.text for w in markup.words]
    aligned = praat_words(samples, rate, punctuated(markup), language)
    duration = round(len(samples) / rate, 6)
    utterance = praat_utterance(texts, aligned, language, duration, source, force)
    return with_prosody(markup, utterance), soundless(aligned, texts)


_PUNCTUATION = {"L-L%": ".", "H-H%": "?", "L-": ",", "H-": ","}


def punctuated(markup: Markup) -> str:
    """The words for Praat's synthesis, each phrase end given its punctuation back (from
    the word's tone: "." for L-L%, "?" for H-H%, "," for L- and H-): eSpeak then pauses
    where the speaker did. Without it the pause between two sentences was missed and the
    words after it drifted (100-140 ms median on eSpeak's French, docs/alignment.md). The
    last word gets none: a final "." lengthened the last word on real prompts and once
    made Praat fail ("The domain of the TextGrid should be equal to one of the domains of
    the DTW")."""
    marked = [w.text + _PUNCTUATION.get(w.value("tone") or "", "") for w in markup.words[:-1]]
    return " ".join(marked + [markup.words[-1].text])


def resample(samples: npt.NDArray[np.float32], rate: int) -> npt.NDArray[np.float32]:
    """To pocketsphinx's 16 kHz (soxr, high quality)."""
    if rate == SAMPLE_RATE_HZ:
        return samples
    import soxr

    out = soxr.resample(samples, rate, SAMPLE_RATE_HZ)
    return np.asarray(out, dtype=np.float32)
