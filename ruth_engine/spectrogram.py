"""A recording's spectrogram and formants through Praat (parselmouth), as Praat shows them.

Defaults are Praat's Sound editor's: a 5 ms Gaussian window (broad-band), 0 to 5000 Hz,
a dynamic range of 70 dB below the loudest cell; formants by Burg's method, five up to
5500 Hz (Praat's advice for an adult female voice; 5000 Hz for an adult male).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

REFERENCE_PA2_PER_HZ = 4e-10  # Praat's dB reference for spectrogram power (20 uPa squared)


@dataclass(frozen=True)
class SpectrogramSettings:
    window_s: float = 0.005
    max_hz: float = 5000.0
    time_step_s: float = 0.002
    frequency_step_hz: float = 20.0
    dynamic_range_db: float = 70.0


@dataclass(frozen=True)
class Spectrogram:
    """Power in dB, cell (i, j) at frequency ``f0 + i * df`` and time ``t0 + j * dt``."""

    t0: float
    dt: float
    f0: float
    df: float
    db: npt.NDArray[np.float32]  # (n_frequencies, n_times)
    dynamic_range_db: float

    @property
    def duration(self) -> float:
        return float(self.dt * self.db.shape[1])

    def shown(self) -> npt.NDArray[np.float32]:
        """0..1 grey values as Praat paints them: 1 at the loudest cell, 0 from the
        dynamic range below it down."""
        top = float(np.max(self.db)) if self.db.size else 0.0
        scaled = (self.db - (top - self.dynamic_range_db)) / self.dynamic_range_db
        shown: npt.NDArray[np.float32] = np.clip(scaled, 0.0, 1.0).astype(np.float32)
        return shown


@dataclass(frozen=True)
class Formants:
    """Formant frequencies in Hz, NaN where Praat found none: column k is F(k+1)."""

    t0: float
    dt: float
    hz: npt.NDArray[np.float64]  # (n_times, n_formants)

    def times(self) -> npt.NDArray[np.float64]:  # (n_times,)
        return self.t0 + self.dt * np.arange(self.hz.shape[0], dtype=np.float64)


def _sound(samples: npt.NDArray[np.float32], rate: int) -> object:
    import parselmouth

    return parselmouth.Sound(np.asarray(samples, dtype=np.float64), sampling_frequency=rate)


def spectrogram(samples: npt.NDArray[np.float32], rate: int,
                settings: SpectrogramSettings = SpectrogramSettings()) -> Spectrogram:
    """The spectrogram of (n,) mono samples (up to the Nyquist frequency at most)."""
    sound = _sound(samples, rate)
    max_hz = min(settings.max_hz, rate / 2)
    if len(samples) < settings.window_s * rate * 2:  # too short for one analysis window
        return Spectrogram(0.0, settings.time_step_s, 0.0, settings.frequency_step_hz,
                           np.zeros((0, 0), np.float32), settings.dynamic_range_db)
    grid = sound.to_spectrogram(window_length=settings.window_s,  # type: ignore[attr-defined]
                                maximum_frequency=max_hz, time_step=settings.time_step_s,
                                frequency_step=settings.frequency_step_hz)
    power = np.asarray(grid.values, dtype=np.float64)
    db = 10.0 * np.log10(np.maximum(power, 1e-30) / REFERENCE_PA2_PER_HZ)
    return Spectrogram(float(grid.x1) - 0.5 * float(grid.dx), float(grid.dx),
                       float(grid.y1), float(grid.dy), db.astype(np.float32),
                       settings.dynamic_range_db)


def formants(samples: npt.NDArray[np.float32], rate: int, max_formant_hz: float = 5500.0,
             number: int = 5, shown: int = 4, time_step_s: float = 0.01) -> Formants:
    """F1..F``shown`` of (n,) mono samples by Burg's method."""
    sound = _sound(samples, rate)
    if len(samples) < 0.05 * rate:
        return Formants(0.0, time_step_s, np.zeros((0, shown)))
    found = sound.to_formant_burg(time_step=time_step_s,  # type: ignore[attr-defined]
                                  max_number_of_formants=number,
                                  maximum_formant=max_formant_hz)
    times = [found.x1 + i * found.dx for i in range(found.nx)]
    hz = np.array([[found.get_value_at_time(k + 1, t) for k in range(shown)] for t in times],
                  dtype=np.float64).reshape(len(times), shown)
    hz[~np.isfinite(hz)] = math.nan
    return Formants(float(found.x1), float(found.dx), hz)
