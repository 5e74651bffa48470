"""The face during playback, from samples of its track instead of one evaluation a frame.

``params_at`` evaluates the whole animation model for one instant (some milliseconds of
Python on this machine, a good part of a software-rendered frame). The model is vectorised
over time, so during playback the face is evaluated in chunks of ``CHUNK_S`` seconds at
``RATE_HZ`` samples a second, each chunk when first needed, and a frame's face is the
linear blend of the two samples around its time: at 240 Hz that is within 2 ms of the
exact face (a lip closure for p, b, m lasts tens of milliseconds), and a loop's second pass
costs nothing. The samples are kept until the inputs of the schedule change.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import numpy.typing as npt

from ruth_engine.animate.track import evaluate
from ruth_engine.face.params import FaceParams
from ruth_engine.schedule.model import Schedule

RATE_HZ = 240.0
CHUNK_S = 0.5


class SampledFaces:
    def __init__(self, rate_hz: float = RATE_HZ, chunk_s: float = CHUNK_S) -> None:
        self.rate_hz = rate_hz
        self.per_chunk = max(1, round(chunk_s * rate_hz))
        self.chunks_evaluated = 0
        self._key: tuple[object, ...] | None = None
        self._schedule: Schedule | None = None
        self._chunks: dict[int, npt.NDArray[np.float64]] = {}  # chunk -> (per_chunk, n_params)

    def face_at(self, key: tuple[object, ...], schedule: Callable[[], Schedule | None],
                t: float) -> FaceParams:
        """The face at ``t`` seconds of ``schedule()``; ``key`` holds what that schedule is
        made from (compared by identity: while it is the same, so are the samples)."""
        if self._key is None or len(key) != len(self._key) \
                or any(a is not b for a, b in zip(key, self._key)):
            self._key, self._schedule, self._chunks = key, schedule(), {}
        if self._schedule is None:
            return FaceParams()
        x = t * self.rate_hz
        i = math.floor(x)
        a, b = self._sample(i), self._sample(i + 1)
        row = a + (x - i) * (b - a)
        return FaceParams(*row.tolist())  # (its fields in the order evaluate gives them)

    def _sample(self, i: int) -> npt.NDArray[np.float64]:  # (n_params,)
        chunk, j = divmod(i, self.per_chunk)
        values = self._chunks.get(chunk)
        if values is None:
            assert self._schedule is not None
            times = (chunk * self.per_chunk + np.arange(self.per_chunk)) / self.rate_hz
            values = evaluate(self._schedule, times)
            self._chunks[chunk] = values
            self.chunks_evaluated += 1
        row: npt.NDArray[np.float64] = values[j]
        return row
