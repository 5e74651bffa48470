"""Two corrections of pocketsphinx's phone boundaries, measured by benchmarks/align.py.

1. **Frame centre.** pocketsphinx says "phone X starts at frame t"; frame t is the
   25.6 ms analysis window that starts at t x 10 ms, so the sound changed between the
   centres of frames t - 1 and t: 7.8 ms after the frame's start. Every time is moved
   by that much (a property of the front end, not a value fitted to recordings).
2. **Speech onsets after a pause.** The first phone after a pause (or at the start of
   the recording) is often stretched back into the silence or a voice bar, by 25-65 ms.
   Its start is moved to the largest 10 ms rise of the energy above 1 kHz (a burst, a
   fricative's noise, a vowel's formants; a voice bar is below it) from 80 ms before its
   start to its end, if that rise is at least 3 dB. The energy is floored at the
   recording's own noise (its 5th percentile, digital silence aside), so the edge of
   digital silence (padding, the cuts of a long recording) is not taken for an onset.

Boundaries between spoken phones, apart from (1), are left as pocketsphinx found them: a
spectral-change refinement of those made them worse (benchmarks/align_refine.py).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import numpy.typing as npt

from ruth_engine.align.sphinx import FRAME_S, SAMPLE_RATE_HZ, SphinxAlignment, SphinxPhone

WINDOW_S = 0.025625  # pocketsphinx's default -wlen
FRAME_CENTRE_S = round(WINDOW_S / 2 - FRAME_S / 2, 6)  # 0.007813
SHORTEST_S = 0.005  # no phone is made shorter than this
REACH_S = 0.08
RISE_LAG_S = 0.01
RISE_MIN_DB = 3.0
BAND_HZ = 1000.0
HOP_S = 0.0025
DIGITAL_SILENCE_DB = -100.0
NOISE_PERCENTILE = 5.0
ENVELOPE_WINDOW_S = 0.01


def corrected(alignment: SphinxAlignment, samples: npt.NDArray[np.float32],
              duration: float) -> SphinxAlignment:
    """``alignment`` of 16 kHz ``samples`` with both corrections."""
    return onsets_refined(frame_centred(alignment, duration), samples)


def frame_centred(alignment: SphinxAlignment, duration: float) -> SphinxAlignment:
    """Every time moved to the frame centre (times at 0 or at ``duration``, where
    pocketsphinx's padding clamped them, stay)."""
    def moved(t: float) -> float:
        if t <= 0.0 or t >= duration:
            return t
        return round(max(min(t + FRAME_CENTRE_S, duration - SHORTEST_S), t), 6)

    phones = tuple(replace(p, start=moved(p.start), end=moved(p.end)) for p in alignment.phones)
    words = tuple(replace(w, start=moved(w.start), end=moved(w.end)) for w in alignment.words)
    return replace(alignment, phones=tuple(p for p in phones if p.end > p.start), words=words)


def band_energy(samples: npt.NDArray[np.float32]) -> tuple[npt.NDArray[np.float64],
                                                            npt.NDArray[np.float64]]:
    """(times, dB): the energy above :data:`BAND_HZ` of 10 ms windows every 2.5 ms."""
    hop, size = int(HOP_S * SAMPLE_RATE_HZ), int(ENVELOPE_WINDOW_S * SAMPLE_RATE_HZ)
    if len(samples) < size:
        return np.zeros(0), np.zeros(0)
    count = 1 + (len(samples) - size) // hop
    index = np.arange(size)[None, :] + hop * np.arange(count)[:, None]
    frames = samples[index].astype(np.float64) * np.hanning(size)
    power = np.abs(np.fft.rfft(frames, axis=1)) ** 2
    keep = np.fft.rfftfreq(size, 1.0 / SAMPLE_RATE_HZ) >= BAND_HZ
    db = 10.0 * np.log10(power[:, keep].sum(axis=1) + 1e-12)
    # Floored at the recording's own noise (digital silence, as between the parts of a
    # long recording or in padding, is not a noise floor to rise from).
    sounding = db[db > DIGITAL_SILENCE_DB]
    if len(sounding):
        db = np.maximum(db, np.percentile(sounding, NOISE_PERCENTILE))
    return np.arange(count) * HOP_S + ENVELOPE_WINDOW_S / 2, db


def onsets_refined(alignment: SphinxAlignment,
                   samples: npt.NDArray[np.float32]) -> SphinxAlignment:
    """Each spoken phone after a pause (or first in the recording) starting at the
    largest energy rise near its start; the pause before it and its word follow."""
    times, db = band_energy(samples)
    lag = int(round(RISE_LAG_S / HOP_S))
    if len(db) <= lag:
        return alignment
    rise = np.full(len(db), -np.inf)
    rise[lag:] = db[lag:] - db[:-lag]
    phones = list(alignment.phones)
    moved: dict[int, tuple[float, float]] = {}  # word index -> (old start, new start)
    for i, phone in enumerate(phones):
        if phone.word is None or (i > 0 and phones[i - 1].word is not None):
            continue
        before = phones[i - 1] if i > 0 else None
        lo = max(before.start + SHORTEST_S if before else 0.0, phone.start - REACH_S)
        hi = max(phone.end - SHORTEST_S, lo)  # the phone's own span: its burst is in it
        at = _largest_rise(times, rise, lo, hi, RISE_LAG_S / 2)
        if at is None:
            continue
        if before is not None:
            phones[i - 1] = replace(before, end=at)
        phones[i] = replace(phone, start=at)
        moved[phone.word] = (phone.start, at)
    words = tuple(replace(w, start=moved[w.index][1])
                  if w.index in moved and abs(w.start - moved[w.index][0]) < 1e-6 else w
                  for w in alignment.words)
    return replace(alignment, phones=tuple(phones), words=words)


def _largest_rise(times: npt.NDArray[np.float64], rise: npt.NDArray[np.float64], lo: float,
                  hi: float, half_lag: float) -> float | None:
    """The time (the middle of the 10 ms rise) of the largest rise between lo and hi."""
    centre = times - half_lag
    inside = np.flatnonzero((centre >= lo) & (centre <= hi))
    if len(inside) == 0:
        return None
    best = inside[int(np.argmax(rise[inside]))]
    if not rise[best] >= RISE_MIN_DB:
        return None
    return round(float(centre[best]), 6)
