"""Boundary refinement, an experiment measured by benchmarks/align.py: move each boundary
between two spoken phones to the largest spectral change within +-``reach_s``.

pocketsphinx's boundaries fall on its 10 ms frames; the spectral change (the distance
between the log spectra 10 ms either side, 5 ms steps) peaks where the sound changes.
Measured, it did not help (docs/alignment.md), so ``ruth align`` does not use it.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import numpy.typing as npt

from ruth_engine.timed import TimedPhone

HOP_S = 0.005
WINDOW_S = 0.025


def spectral_change(samples: npt.NDArray[np.float32], rate: int) -> npt.NDArray[np.float64]:
    """Per 5 ms step: the distance between the log spectra 10 ms before and after."""
    hop, size = int(HOP_S * rate), int(WINDOW_S * rate)
    if len(samples) < size + 4 * hop:
        return np.zeros(max(len(samples) // max(hop, 1), 1))
    count = 1 + (len(samples) - size) // hop
    index = np.arange(size)[None, :] + hop * np.arange(count)[:, None]
    frames = samples[index].astype(np.float64) * np.hanning(size)
    spectra = np.log(np.abs(np.fft.rfft(frames, axis=1)) ** 2 + 1e-10)
    bands = np.array_split(spectra, 24, axis=1)
    spectrum = np.stack([b.mean(axis=1) for b in bands], axis=1)
    change = np.zeros(count)
    change[2:-2] = np.linalg.norm(spectrum[4:] - spectrum[:-4], axis=1)
    return change


def refined(phones: tuple[TimedPhone, ...], samples: npt.NDArray[np.float32], rate: int,
            reach_s: float = 0.02, shortest_s: float = 0.02) -> tuple[TimedPhone, ...]:
    """``phones`` with each boundary between two spoken phones moved to the largest
    spectral change within +-``reach_s``, no phone left shorter than ``shortest_s``."""
    change = spectral_change(samples, rate)
    out = list(phones)
    for i in range(1, len(out)):
        left, right = out[i - 1], out[i]
        if left.word is None or right.word is None:
            continue
        lo = max(left.start + shortest_s, right.start - reach_s)
        hi = min(right.end - shortest_s, right.start + reach_s)
        if hi <= lo:
            continue
        # The analysis frame k is centred at k * hop + window / 2.
        steps = np.arange(int(np.ceil((lo - WINDOW_S / 2) / HOP_S)),
                          int(np.floor((hi - WINDOW_S / 2) / HOP_S)) + 1)
        steps = steps[(steps >= 0) & (steps < len(change))]
        if len(steps) == 0:
            continue
        best = steps[int(np.argmax(change[steps]))]
        at = round(float(best * HOP_S + WINDOW_S / 2), 6)
        at = min(max(at, lo), hi)
        out[i - 1] = replace(left, end=at)
        out[i] = replace(right, start=at)
    return tuple(out)
