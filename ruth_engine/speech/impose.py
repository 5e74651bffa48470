"""Impose rule-based F0 targets on a waveform with Praat (PSOLA, through parselmouth).

Festival's HTS voice (slt) ignores F0 targets: H* and L* give bit-identical waves. So its
accents and registers are heard, RUTH re-synthesises its speech along the targets that
tobi_rules computed, keeping every timing.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
import parselmouth
from parselmouth.praat import call

from ruth_engine.timed import F0Target

PITCH_FLOOR_HZ = 75.0
PITCH_CEILING_HZ = 600.0


def impose_targets(samples: npt.NDArray[np.float32], sample_rate_hz: int,
                   targets: Sequence[F0Target]) -> npt.NDArray[np.float32]:
    """The same speech, its pitch following ``targets`` (time order), same length."""
    if not targets:
        return samples
    sound = parselmouth.Sound(samples.astype(np.float64), sampling_frequency=sample_rate_hz)
    manipulation = call(sound, "To Manipulation", 0.01, PITCH_FLOOR_HZ, PITCH_CEILING_HZ)
    tier = call("Create PitchTier", "targets", sound.xmin, sound.xmax)
    for target in targets:
        call(tier, "Add point", target.time, target.f0_hz)
    call([tier, manipulation], "Replace pitch tier")
    result = call(manipulation, "Get resynthesis (overlap-add)")
    values = np.asarray(result.values[0], dtype=np.float32)
    out = np.zeros_like(samples)
    n = min(len(out), len(values))
    out[:n] = values[:n]
    peak = float(np.max(np.abs(out))) if n else 0.0
    return out * (0.9 / peak) if peak > 0.9 else out
