"""Does Praat's alignment put the words where there is speech? The fit check of the Praat
aligner, from the recording itself.

Praat's ``To TextGrid (align)`` never refuses a transcript: it stretches the synthesised
words over whatever the recording holds (MFA's Swedish prompt "tyst under denna
inspelning", a recording of room noise only, came back as four words over 1.3 s of it).
There is no acoustic model of the language to score the words against, as pocketsphinx's
phone loop scores English (:mod:`.fit`), but two facts of the recording need none:

- **voicing**: a word whose phones hold a vowel is voiced somewhere (Praat's pitch,
  75-500 Hz, finds a period in some 10 ms frame of it), and silence and noise are not;
- **loudness**: a word is louder, somewhere, than the recording's noise floor (the 5th
  percentile of its 10 ms intensity frames, digital silence aside).

A word with a vowel and no voiced frame is *refused* where its loudest frame is within
``floor_db`` of the floor (it lies over the recording's silence), or within
``doubt_floor_db`` of it while it and the unvoiced words next to it last longer than
``unvoiced_run_s`` (words over a pause of quiet noise); it is *doubted* where it is that
quiet but short (an unvoiced 'de' or 'y' of a real speaker, said short and weak), or
louder but that long (words over louder noise, or a real speaker's creaky or whispered
stretch: MFA's "forced" and "stop" in English, which refusing refused right transcripts).
A word voiced somewhere but holding an unvoiced stretch longer than ``gap_s`` (``doubt_gap_s``:
a doubt) was stretched by Praat over a pause or noise. A recording in which no word has a
voiced frame holds no speech where the words are (the silent prompt; whispered speech too,
which this check cannot judge: ``--force``). The limits were set on the sets of
docs/alignment.md ("A fit check for Praat's aligner").

What it cannot see: words put over *speech* that is not theirs (a transcript with words
the speaker did not say, where Praat squeezes them between the spoken ones). The result
is a :class:`.fit.FitReport` with the same verdicts as pocketsphinx's check (refused,
doubted, marked with ``--force``), its words indexed by the markup's words.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from ruth_engine.align.fit import FitReport, WordFit
from ruth_engine.align.praat import LONGEST_PHONE_S
from ruth_engine.speech.readback import VOWELS
from ruth_engine.timed import TimedUtterance

DIGITAL_SILENCE_DB = -100.0  # Praat's intensity of samples that are all (nearly) zero
NOISE_PERCENTILE = 5.0
SPEECH_PERCENTILE = 95.0


@dataclass(frozen=True)
class SoundingThresholds:
    floor_db: float = 3.0  # an unvoiced word at most this far above the floor is refused
    doubt_floor_db: float = 10.0  # ... at most this far above it, doubted
    # Unvoiced words next to each other lasting longer: refused where within doubt_floor_db
    # of the floor, doubted where louder (noise, or a real speaker's creak or whisper).
    unvoiced_run_s: float = 0.5
    # A word (voiced elsewhere) holding an unvoiced stretch longer than this: refused; longer
    # than the doubt's: doubted (Praat stretched it over a pause or noise).
    gap_s: float = 1.0
    doubt_gap_s: float = 0.6


DEFAULT_SOUNDING = SoundingThresholds()


@dataclass(frozen=True)
class Levels:
    """The recording's 10 ms frames: intensity (dB) and voicing, with their times."""

    times: npt.NDArray[np.float64]  # (n_frames,) seconds
    intensity: npt.NDArray[np.float64]  # (n_frames,) dB
    voiced: npt.NDArray[np.bool_]  # (n_frames,) on the same times
    floor: float  # dB: the noise floor
    speech: float  # dB: the level the speech reaches


def levels(samples: npt.NDArray[np.float32], rate: int) -> Levels:
    """Praat's intensity and pitch of ``samples`` (n,), 10 ms frames, voicing sampled at
    the intensity frames' times (the two tracks start at different times)."""
    from ruth_engine.pitch import intensity_track, pitch_track

    loud = intensity_track(samples, rate)
    pitch = pitch_track(samples, rate)
    times = loud.times()
    values = np.asarray(loud.values, dtype=np.float64)
    if len(values) == 0:  # shorter than Praat's window: one frame of the whole
        rms = float(np.sqrt(np.mean(np.square(samples, dtype=np.float64)))) if len(samples) else 0.0
        times = np.array([len(samples) / rate / 2])
        values = np.array([20 * np.log10(max(rms, 1e-15) / 2e-5)])
    f0 = np.asarray(pitch.values, dtype=np.float64)
    at = np.clip(np.round((times - pitch.t0) / pitch.dt).astype(int), 0, max(len(f0) - 1, 0))
    voiced = f0[at] > 0 if len(f0) else np.zeros(len(times), dtype=bool)
    sounding = values[values > DIGITAL_SILENCE_DB]
    pool = sounding if len(sounding) else values
    return Levels(times, values, voiced, float(np.percentile(pool, NOISE_PERCENTILE)),
                  float(np.percentile(pool, SPEECH_PERCENTILE)))


@dataclass(frozen=True)
class _Word:
    index: int
    text: str
    start: float
    end: float
    peak: float  # dB above the floor, the word's loudest frame
    voiced: int  # voiced frames
    frames: int
    vowel: bool  # its phones hold a vowel
    gap: float  # seconds: its longest run of unvoiced frames
    gap_start: float  # where that run starts


def _measured(utterance: TimedUtterance, found: Levels) -> list[_Word]:
    out = []
    for i, word in enumerate(utterance.words):
        inside = (found.times >= word.start) & (found.times <= word.end)
        if not inside.any():  # shorter than a frame: the nearest frame
            inside = np.zeros(len(found.times), dtype=bool)
            inside[int(np.argmin(np.abs(found.times - (word.start + word.end) / 2)))] = True
        vowel = any(p.phone in VOWELS for p in utterance.phones if p.word == i)
        frames = np.flatnonzero(inside)
        run, first = _longest_run(~found.voiced[frames])
        step = float(found.times[1] - found.times[0]) if len(found.times) > 1 else 0.01
        out.append(_Word(i, word.text, word.start, word.end,
                         float(found.intensity[inside].max()) - found.floor,
                         int(found.voiced[inside].sum()), int(inside.sum()), vowel,
                         run * step, float(found.times[frames[first]]) - step / 2))
    return out


def _longest_run(mask: npt.NDArray[np.bool_]) -> tuple[int, int]:
    """(length, first index) of the longest run of True in ``mask``."""
    best, best_at, length = 0, 0, 0
    for k, on in enumerate(mask):
        length = length + 1 if on else 0
        if length > best:
            best, best_at = length, k - length + 1
    return best, best_at


def sounding_report(samples: npt.NDArray[np.float32], rate: int, utterance: TimedUtterance,
                    limits: SoundingThresholds = DEFAULT_SOUNDING,
                    soundless: Sequence[int] = ()) -> FitReport:
    """Every word of ``utterance`` (Praat's alignment of ``samples``) judged by its voicing
    and loudness against the recording's own (module doc); the words of ``soundless``
    (indices) got no sound from Praat and were given a moment (``--force``): they do not
    fit."""
    found = levels(samples, rate)
    words = _measured(utterance, found)
    silent = [w.vowel and w.voiced == 0 for w in words]
    runs = _runs(words, silent)
    fits = []
    for w, unvoiced, run in zip(words, silent, runs):
        problem = doubt = None
        if unvoiced:
            why = _why(w, found)
            quiet = w.peak <= limits.doubt_floor_db
            lasting = (f"it and the unvoiced words next to it last {run:.2f} s (limit "
                       f"{limits.unvoiced_run_s:.1f} s)")
            if w.peak <= limits.floor_db:
                problem = f"lies over silence: {why}"
            elif quiet and run > limits.unvoiced_run_s:
                problem = f"lies over silence or quiet noise: {why}; {lasting}"
            elif quiet:
                doubt = f"may lie over silence or noise: {why}"
            elif run > limits.unvoiced_run_s:
                doubt = f"may lie over noise: {why}; {lasting}"
        elif w.gap > limits.doubt_gap_s:
            gap = (f"{w.gap:.2f} s of it, from {w.gap_start:.2f} s, has no voiced 10 ms frame "
                   f"(no right word of the calibration had more than 0.52 s so)")
            if w.gap > limits.gap_s:
                problem = (f"is stretched over a pause or noise: {gap}; limit "
                           f"{limits.gap_s:.1f} s")
            else:
                doubt = f"may be stretched over a pause or noise: {gap}"
        held = max(((p.end - p.start, p.phone) for p in utterance.phones if p.word == w.index),
                   default=(0.0, ""))
        if held[0] > LONGEST_PHONE_S:  # refused by praat_utterance unless forced
            long = (f"its phone {held[1]!r} would last {held[0]:.2f} s (at most "
                    f"{LONGEST_PHONE_S:.1f} s is plausible)")
            problem, doubt = long if problem is None else f"{problem}; {long}", None
        if w.index in soundless:
            lost = (f"got no sound in Praat's alignment, and is kept {w.end - w.start:.2f} s "
                    f"long where it would start")
            problem, doubt = lost if problem is None else f"{lost}; {problem}", None
        fits.append(WordFit(w.index, w.text, w.start, w.end, w.frames, round(w.peak, 2), None,
                            problem, doubt))
    labels = tuple(f"word {w.index + 1} {w.text!r} at {w.start:.2f}-{w.end:.2f} s" for w in words)
    recording = _no_speech(words, found)
    if recording is not None:  # then every word lies where there is no speech
        fits = [replace(f, problem=f.problem or f.doubt or "lies where no word is voiced",
                        doubt=None) for f in fits]
    return FitReport(round(found.speech - found.floor, 2), None, tuple(fits),
                     (recording,) if recording else (), labels, by_markup_word=True)


def _why(w: _Word, found: Levels) -> str:
    return (f"no 10 ms frame of it is voiced, though its phones hold a vowel, and its loudest "
            f"is {w.peak:.1f} dB above the recording's noise floor ({found.floor:.1f} dB; its "
            f"speech reaches {found.speech:.1f} dB)")


def _runs(words: Sequence[_Word], silent: Sequence[bool]) -> list[float]:
    """For each unvoiced word, how long it and the unvoiced words right before and after
    it last together (from the first one's start to the last one's end); 0 for the rest."""
    out = [0.0] * len(words)
    k = 0
    while k < len(words):
        if not silent[k]:
            k += 1
            continue
        j = k
        while j + 1 < len(words) and silent[j + 1]:
            j += 1
        for m in range(k, j + 1):
            out[m] = words[j].end - words[k].start
        k = j + 1
    return out


def _no_speech(words: Sequence[_Word], found: Levels) -> str | None:
    if any(w.voiced for w in words):
        return None
    total = sum(w.frames for w in words)
    return (f"no 10 ms frame of any word is voiced ({total} frames; "
            f"{100 * float(found.voiced.mean()):.0f}% of the recording's): it seems to hold no "
            f"speech where the words were put (noise or silence; whispered speech cannot be "
            f"checked so)")
