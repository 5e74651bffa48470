"""The sampled signals the workbench plots: the waveform and its pitch track (Qt-free)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

Array = npt.NDArray[np.float64]

PITCH_FLOOR_HZ = 60.0
PITCH_CEILING_HZ = 500.0
PITCH_STEP_S = 0.01


@dataclass(frozen=True)
class Sampled:
    """A signal sampled every ``dt`` seconds from ``t0``; NaN where undefined (unvoiced)."""

    t0: float
    dt: float
    values: Array  # (n,)

    def times(self) -> Array:  # (n,)
        return self.t0 + self.dt * np.arange(len(self.values), dtype=np.float64)


def pitch_track(samples: npt.NDArray[np.float32], sample_rate_hz: int,
                floor_hz: float = PITCH_FLOOR_HZ, ceiling_hz: float = PITCH_CEILING_HZ) -> Sampled:
    """F0 in Hz from Praat's autocorrelation method (the engine's ``pitch_track``), NaN when
    unvoiced, as the plot wants it; ``floor_hz``..``ceiling_hz`` as Praat's pitch range."""
    from ruth_engine.pitch import pitch_track as engine_pitch_track

    if len(samples) < sample_rate_hz * 3 / floor_hz:  # shorter than Praat's window
        return Sampled(0.0, PITCH_STEP_S, np.zeros(0))
    track = engine_pitch_track(samples, sample_rate_hz, PITCH_STEP_S, floor_hz, ceiling_hz)
    f0 = np.array(track.values, dtype=np.float64)
    f0[f0 <= 0.0] = math.nan
    return Sampled(track.t0, track.dt, f0)
