"""Forced alignment with pocketsphinx (>= 5.1, whose wheel bundles an en-us model).

Two passes, as pocketsphinx wants them: words through a grammar made of the transcript
(optional silences and fillers between words), then phones and HMM states. Every
acoustic score it reports is relative to the best-scoring senone of each frame, so a
score per frame near 0 means "the transcript explains the sound about as well as
anything could"; a wrong transcript scores far lower (see :mod:`.fit`).
"""

from __future__ import annotations

import re
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import numpy.typing as npt

from ruth_engine.align.errors import AlignmentError

SAMPLE_RATE_HZ = 16000
FRAME_S = 0.01
# Dither-level silence around the recording: pocketsphinx then finds a short pause at
# either end (a recording that starts 50 ms before the speech) instead of stretching the
# first phone back to time 0.
PAD_S = 0.2
PAD_LEVEL = 1e-3
# The shortest span given to a spoken phone that pocketsphinx put wholly in that padding
# (a recording cut mid-speech, its first or last word said before or after it): such a
# word is kept, at the recording's edge, its phones this long each (or shorter where the
# recording is too short for them all), and the fit check names it (:mod:`.fit`).
EDGE_PHONE_S = 0.01
_VARIANT = re.compile(r"\(\d+\)$")


@dataclass(frozen=True)
class SphinxPhone:
    phone: str  # lower-case ARPAbet without stress digits; "pau" for silence and noise
    start: float
    end: float
    word: int | None  # index into the words aligned; None for pauses
    first_frame: int = 0  # index into SphinxAlignment.frame_scores
    frames: int = 0  # 0 where unknown


@dataclass(frozen=True)
class SphinxWord:
    index: int  # into the words aligned
    start: float
    end: float
    score: int  # acoustic score summed over the word's frames (pocketsphinx units)
    frames: int
    first_frame: int = 0  # index into SphinxAlignment.frame_scores
    # The fewest frames its phones' HMM states allow (one frame each); 0 where unknown.
    # A word aligned in no more is squeezed: the transcript may say more than was spoken.
    min_frames: int = 0
    # Its frames in the padding (:data:`PAD_S`) before or after the recording: a word
    # mostly there was not in the recording (one cut mid-speech), whatever its score.
    outside_frames: int = 0

    @property
    def score_per_frame(self) -> float:
        return self.score / max(self.frames, 1)


@dataclass(frozen=True)
class SphinxAlignment:
    words: tuple[SphinxWord, ...]
    phones: tuple[SphinxPhone, ...]
    score_per_frame: float  # over every frame, pauses included
    fillers: bool  # False: the fallback grammar without optional pauses was needed
    # The acoustic score of each 10 ms frame of the padded audio (each HMM state's score
    # spread evenly over its frames), for comparison with the phone loop (:mod:`.loop`).
    frame_scores: tuple[float, ...] = ()


class _NoPath(Exception):
    """pocketsphinx found no alignment (the grammar cannot cover the audio)."""


_lock = threading.Lock()
_decoders: dict[tuple[bool, bool], Any] = {}
# pocketsphinx's default beams (1e-48; words 7e-29) prune the transcript's only path in fast
# or unusual speech: damon's sentence at twice its speed, or a falsetto sentence of MFA's
# test data. Where no path is found with them, the alignment is searched again with these
# (docs/alignment.md, "Fast speech: wider beams").
WIDE_BEAMS = {"beam": 1e-100, "wbeam": 1e-80, "pbeam": 1e-100}
# (fillers, wide beams): the plain attempts first, so every alignment found with the
# default beams (and the fit check's calibration on them) is as it was.
_ATTEMPTS = ((True, False), (False, False), (True, True), (False, True))


def _decoder(fillers: bool, wide: bool = False) -> Any:
    """One decoder per grammar kind and beams per process: loading the model costs 0.3-0.4 s."""
    if (fillers, wide) not in _decoders:
        from pocketsphinx import Decoder

        # lm=None: no language model is needed (loading it costs seconds). bestpath off:
        # with it the first pass's segmentation comes from a lattice that can give a phone
        # fewer frames than its HMM has states, and the second pass then fails
        # ("Alignment failed in frame N"; pocketsphinx PR #500) on correct transcripts.
        _decoders[(fillers, wide)] = Decoder(samprate=SAMPLE_RATE_HZ, loglevel="FATAL",
                                             fsgusefiller=fillers, lm=None, bestpath=False,
                                             **(WIDE_BEAMS if wide else {}))
    return _decoders[(fillers, wide)]


def sphinx_align(samples: npt.NDArray[np.float32], words: Sequence[str],
                 pronounce: Callable[[list[str]], dict[str, str]]) -> SphinxAlignment:
    """Align ``words`` (lower case) to 16 kHz ``samples`` (n,).

    ``pronounce`` gives ARPAbet pronunciations for words pocketsphinx's dictionary lacks.
    """
    pcm = pcm_of(samples)
    duration = len(samples) / SAMPLE_RATE_HZ
    with _lock:
        # The state aligner fails now and then with fillers; the default beams, in fast speech.
        for fillers, wide in _ATTEMPTS:
            decoder = _decoder(fillers, wide)
            _add_words(decoder, words, pronounce)
            try:
                return _parse(_two_passes(decoder, pcm, " ".join(words)), words, duration,
                              fillers, decoder.n_frames())
            except _NoPath:
                _decoders.pop((fillers, wide), None)  # a failed search can leave state behind
    raise AlignmentError(
        f"the transcript does not fit the recording: pocketsphinx found no way to say its "
        f"{len(words)} words in {duration:.2f} s of audio")


def count_words(samples: npt.NDArray[np.float32], words: Sequence[str],
                pronounce: Callable[[list[str]], dict[str, str]]) -> int:
    """How many of ``words``, from the first, are said in ``samples``: one pass through a
    grammar of the words in order that may end after any of them (0 if none fits)."""
    if not words:
        return 0
    pcm = pcm_of(samples)
    n = len(words)
    # From state i: say word i (on to i + 1), or stop (state n is the end).
    transitions: list[tuple[int, int, float] | tuple[int, int, float, str]] = [
        (i, i + 1, 0.9, w) for i, w in enumerate(words)]
    transitions += [(i, n, 0.1) for i in range(1, n)]
    with _lock:
        decoder = _decoder(True)
        _add_words(decoder, words, pronounce)
        try:
            decoder.add_fsg("ruth_count", decoder.create_fsg("ruth_count", 0, n, transitions))
            decoder.activate_search("ruth_count")
            run(decoder, pcm)
            hyp = decoder.hyp()
        except RuntimeError:
            _decoders.pop((True, False), None)
            return 0
    if hyp is None:
        return 0
    said = [_VARIANT.sub("", w).lower() for w in hyp.hypstr.split()]
    return len([w for w in said if not w.startswith(("<", "+", "["))])


@dataclass(frozen=True)
class Said:
    word: str  # lower case, without pocketsphinx's variant number
    start: float
    end: float


def decode_grammar(samples: npt.NDArray[np.float32], final: int,
                   transitions: Sequence[tuple[int, int, float] | tuple[int, int, float, str]],
                   pronounce: Callable[[list[str]], dict[str, str]]) -> list[Said] | None:
    """The words said, best path through a grammar of ``transitions`` (from state 0 to
    ``final``; optional pauses and fillers between words); None where no path was found."""
    pcm = pcm_of(samples)
    words = sorted({t[3] for t in transitions if len(t) == 4})
    duration = len(samples) / SAMPLE_RATE_HZ
    with _lock:
        decoder = _decoder(True)
        _add_words(decoder, words, pronounce)
        try:
            decoder.add_fsg("ruth_grammar", decoder.create_fsg("ruth_grammar", 0, final,
                                                               list(transitions)))
            decoder.activate_search("ruth_grammar")
            run(decoder, pcm)
            if decoder.hyp() is None:
                return None
            segments = [(_VARIANT.sub("", seg.word).lower(), seg.start_frame, seg.end_frame)
                        for seg in decoder.seg()]
        except RuntimeError:
            _decoders.pop((True, False), None)
            return None
    # "(null)": a null transition of the grammar (a word left out), no word said.
    return [Said(w, _time(a, duration), _time(b + 1, duration)) for w, a, b in segments
            if not (w.startswith(("<", "+", "[")) or w in ("sil", "(null)"))]


def pronunciations(words: Sequence[str],
                   pronounce: Callable[[list[str]], dict[str, str]]) -> dict[str, set[str]]:
    """Every phone (CMU, upper case) of any pronunciation of each word, as pocketsphinx's
    dictionary (with its alternates, "the(2)") has it, or ``pronounce`` for the others."""
    out: dict[str, set[str]] = {}
    with _lock:
        decoder = _decoder(True)
        missing = []
        for word in words:
            phones: set[str] = set()
            for k in range(1, 10):
                entry = decoder.lookup_word(word if k == 1 else f"{word}({k})")
                if entry is None:
                    break
                phones |= set(entry.split())
            if phones:
                out[word] = phones
            else:
                missing.append(word)
    for word, phones_text in (pronounce(missing).items() if missing else ()):
        out[word] = set(phones_text.split())
    return out


def pcm_of(samples: npt.NDArray[np.float32]) -> bytes:
    pad = np.random.default_rng(0).normal(0.0, PAD_LEVEL, int(PAD_S * SAMPLE_RATE_HZ))
    padded = np.concatenate([pad, samples, pad])
    pcm: bytes = (np.clip(padded, -1.0, 1.0) * 32767).astype("<i2").tobytes()
    return pcm


def _add_words(decoder: Any, words: Sequence[str], pronounce: Callable[[list[str]], dict[str, str]]) -> None:
    missing = sorted({w for w in words if decoder.lookup_word(w) is None})
    if missing:
        found = sorted(pronounce(missing).items())
        for k, (word, phones) in enumerate(found):  # the search is rebuilt once, at the last
            decoder.add_word(word, phones, k == len(found) - 1)


def _two_passes(decoder: Any, pcm: bytes, text: str) -> Any:
    try:
        decoder.set_align_text(text)
        run(decoder, pcm)
        if decoder.hyp() is None:
            raise _NoPath
        decoder.set_alignment()
        run(decoder, pcm)
        return decoder.get_alignment()
    except RuntimeError as exc:
        raise _NoPath from exc


def run(decoder: Any, pcm: bytes) -> None:
    """One pass of ``decoder`` over the whole of ``pcm``, from a fresh front end: its noise
    estimate (``remove_noise``, fe_noise.c, never reset between utterances) would otherwise
    carry over from the audio decoded before, so that a pass's features and scores depended
    on what the decoder had decoded earlier in the process (0.04 ms a pass)."""
    decoder.reinit_feat()
    decoder.start_utt()
    decoder.process_raw(pcm, full_utt=True)
    decoder.end_utt()


def _parse(alignment: Any, words: Sequence[str], duration: float, fillers: bool,
           n_frames: int) -> SphinxAlignment:
    out_words: list[SphinxWord] = []
    phones: list[SphinxPhone] = []
    frame_scores = [0.0] * n_frames
    total = 0
    for entry in alignment:
        total += entry.score
        name = _VARIANT.sub("", entry.name).lower()
        spoken = not (name.startswith(("<", "+", "[")) or name == "sil")
        index = len(out_words) if spoken else None
        if spoken:
            if len(out_words) >= len(words) or name != words[len(out_words)]:
                raise AlignmentError(f"pocketsphinx aligned {name!r} where the transcript "
                                     f"has {list(words)[len(out_words):][:1]}")
            states = sum(1 for phone in entry for _ in phone)
            out_words.append(SphinxWord(len(out_words), _time(entry.start, duration),
                                        _time(entry.start + entry.duration, duration),
                                        int(entry.score), int(entry.duration), int(entry.start),
                                        states, _outside(int(entry.start),
                                                         int(entry.duration), duration)))
        for phone in entry:
            for state in phone:
                _spread(frame_scores, int(state.start), int(state.duration), float(state.score))
            label = phone.name.lower()
            pause = index is None or label == "sil" or label.startswith("+")
            phones.append(SphinxPhone("pau" if pause else label, _time(phone.start, duration),
                                      _time(phone.start + phone.duration, duration),
                                      None if pause else index, int(phone.start),
                                      int(phone.duration)))
    if len(out_words) != len(words):
        raise _NoPath
    inside = inside_recording(phones, duration)
    return SphinxAlignment(tuple(_spanning(w, inside) for w in out_words), inside,
                           total / max(n_frames, 1), fillers, tuple(frame_scores))


def _outside(first: int, frames: int, duration: float) -> int:
    """How many of the frames ``first``..``first + frames`` of the padded audio lie in the
    padding before or after the recording."""
    pad = round(PAD_S / FRAME_S)
    end = pad + round(duration / FRAME_S)
    return max(0, min(first + frames, pad) - first) + max(0, first + frames - max(first, end))


def inside_recording(phones: Sequence[SphinxPhone], duration: float) -> tuple[SphinxPhone, ...]:
    """``phones`` (times clamped to 0..``duration``) in order and without overlap, each
    spoken phone at least :data:`EDGE_PHONE_S` long (pauses of no length dropped): where
    pocketsphinx put phones in the padding before the recording, they are given the
    recording's first moments, the phones after them pushed on as far as needed; likewise,
    backwards, at its end. Before, such a phone was dropped, and a word all of whose phones
    lay in the padding "got no sound", which even ``--force`` could not get past."""
    count = sum(1 for p in phones if p.word is not None)
    shortest = min(EDGE_PHONE_S, duration / max(count, 1))
    ahead: list[SphinxPhone] = []
    at = 0.0
    for p in phones:  # forward: nothing starts before the phone before it ends
        start = max(p.start, at)
        end = max(p.end, start + (shortest if p.word is not None else 0.0))
        if end > start:
            ahead.append(replace(p, start=round(start, 6), end=round(end, 6)))
            at = end
    out: list[SphinxPhone] = []
    limit = duration
    for p in reversed(ahead):  # backward: nothing ends after the recording or the next phone
        end = min(p.end, limit)
        start = min(p.start, end - (shortest if p.word is not None else 0.0))
        if end > start:
            out.append(replace(p, start=round(max(start, 0.0), 6), end=round(end, 6)))
            limit = max(start, 0.0)
    return tuple(reversed(out))


def _spanning(word: SphinxWord, phones: Sequence[SphinxPhone]) -> SphinxWord:
    """``word`` from its first phone's start to its last's end."""
    mine = [p for p in phones if p.word == word.index]
    if not mine:
        return word
    return replace(word, start=mine[0].start, end=mine[-1].end)


def _spread(scores: list[float], start: int, frames: int, score: float) -> None:
    for f in range(max(start, 0), min(start + frames, len(scores))):
        scores[f] += score / max(frames, 1)


def _time(frame: int, duration: float) -> float:
    return round(min(max(frame * FRAME_S - PAD_S, 0.0), duration), 6)
