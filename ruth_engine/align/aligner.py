"""align(recording, transcript) -> TimedUtterance, the recorded-speech entry point."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ruth_engine.align.build import bare_utterance
from ruth_engine.align.errors import AlignmentError
from ruth_engine.align.fit import DEFAULT_FIT, FitThresholds, check_fit
from ruth_engine.align.lexicon import lookup, sphinx_phones
from ruth_engine.align.prosody import with_prosody
from ruth_engine.align.sphinx import SAMPLE_RATE_HZ, sphinx_align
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


def align_markup(samples: npt.NDArray[np.float32], rate: int, markup: Markup,
                 festival: FestivalProcess | None = None, source: str = "<audio>",
                 limits: FitThresholds = DEFAULT_FIT) -> TimedUtterance:
    """As :func:`align`, for samples (n,) already read."""
    if not markup.words:
        raise AlignmentError(f"{source}: the transcript has no words")
    spoken = spoken_words(markup)
    parts = [p for s in spoken for p in s.parts]
    owner = [s.markup_index for s in spoken for _ in s.parts]
    if festival is None:
        from ruth_engine.speech.synthesize import shared_festival

        festival = shared_festival()
    lexicon = lookup(parts, festival)
    alignment = sphinx_align(resample(samples, rate), parts,
                             lambda missing: {w: sphinx_phones(lexicon[w]) for w in missing})
    check_fit(alignment, parts, source, limits)
    duration = round(len(samples) / rate, 6)
    bare = bare_utterance([w.text for w in markup.words], owner, parts, alignment, lexicon,
                          duration)
    return with_prosody(markup, bare)


def resample(samples: npt.NDArray[np.float32], rate: int) -> npt.NDArray[np.float32]:
    """To pocketsphinx's 16 kHz (soxr, high quality)."""
    if rate == SAMPLE_RATE_HZ:
        return samples
    import soxr

    out = soxr.resample(samples, rate, SAMPLE_RATE_HZ)
    return np.asarray(out, dtype=np.float32)
