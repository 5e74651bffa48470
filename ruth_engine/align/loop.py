"""The free phone loop: what the acoustic model makes of the audio with no transcript.

pocketsphinx decodes the padded audio with its allphone search (any phone after any
other, weighted by the en-us phone bigram the wheel ships); the phone string it finds is
then aligned by the same two passes as a transcript (:func:`.sphinx.sphinx_align`, each
phone a one-phone word), so that its per-frame scores are in the same units as the
transcript's. A transcript that fits scores about as well as the loop on every word; a
wrong word scores far worse there, whatever the voice (:mod:`.fit`).

The loop depends on the audio alone, and costs three times the transcript's alignment, so
the last few recordings' loops are kept (:data:`CACHED`, keyed by the samples' digest): a
transcript corrected and aligned again (the workbench, a refused ``ruth align`` retried in
one process) is checked against the same loop without decoding it again.
"""

from __future__ import annotations

import hashlib
import os
import threading
from collections import OrderedDict
from typing import Any

import numpy as np
import numpy.typing as npt

from ruth_engine.align.errors import AlignmentError
from ruth_engine.align.sphinx import SAMPLE_RATE_HZ, SphinxAlignment, pcm_of, run, sphinx_align

# The 39 phones of CMUdict / the en-us model (silence and noise are fillers).
PHONES = ("AA AE AH AO AW AY B CH D DH EH ER EY F G HH IH IY JH K L M N NG OW OY P R S SH T "
          "TH UH UW V W Y Z ZH").split()
# A one-phone word per phone; no English word is spelt so.
WORD_PREFIX = "ruthphone"

_lock = threading.Lock()
_decoder: list[Any] = []


def _allphone() -> Any:
    if not _decoder:
        from pocketsphinx import Decoder, get_model_path

        lm = os.path.join(get_model_path(), "en-us", "en-us-phone.lm.bin")
        # Context-independent phones, language weight 2, phone insertion 10: of the settings
        # tried on six recordings, the loop whose score came closest to (and most often
        # above) the right transcript's; narrower beams than the default halve its time.
        _decoder.append(Decoder(samprate=SAMPLE_RATE_HZ, loglevel="FATAL", allphone=lm,
                                lm=None, allphone_ci=True, lw=2.0, pip=10.0,
                                beam=1e-30, pbeam=1e-30))
    return _decoder[0]


def loop_phones(samples: npt.NDArray[np.float32]) -> list[str]:
    """The phones (CMU, upper case) of the best free phone-loop decoding of 16 kHz audio."""
    with _lock:
        decoder = _allphone()
        run(decoder, pcm_of(samples))
        return [seg.word for seg in decoder.seg() if seg.word in _KNOWN]


_KNOWN = set(PHONES)


CACHED = 8  # recordings whose loop is kept
_cache: OrderedDict[str, SphinxAlignment | None] = OrderedDict()
_cache_lock = threading.Lock()


def loop_alignment(samples: npt.NDArray[np.float32]) -> SphinxAlignment | None:
    """The phone loop's decoding, aligned as a transcript would be; None where the loop
    found no phone or its phones could not be aligned. Kept for the last :data:`CACHED`
    recordings (the same samples give the same loop)."""
    key = hashlib.sha1(np.ascontiguousarray(samples, dtype=np.float32).tobytes()).hexdigest()
    with _cache_lock:
        if key in _cache:
            _cache.move_to_end(key)
            return _cache[key]
    loop = _decoded(samples)
    with _cache_lock:
        _cache[key] = loop
        while len(_cache) > CACHED:
            _cache.popitem(last=False)
    return loop


def forget_loops() -> None:
    """Decode every loop afresh (benchmarks time the loop; tests count decodings)."""
    with _cache_lock:
        _cache.clear()


def _decoded(samples: npt.NDArray[np.float32]) -> SphinxAlignment | None:
    phones = loop_phones(samples)
    if not phones:
        return None
    words = [WORD_PREFIX + p.lower() for p in phones]
    try:
        return sphinx_align(samples, words,
                            lambda missing: {w: w[len(WORD_PREFIX):].upper() for w in missing})
    except AlignmentError:
        return None
