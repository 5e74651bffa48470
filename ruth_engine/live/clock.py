"""The animation clock: media time in seconds, from an injectable time source.

With no audio device the source is the system's monotonic clock. An audio output supplies
its own source (:class:`ruth_engine.live.sound.PlayedTime`: seconds of sound actually
heard), so that the display follows the sound, as in the paper's display and sound threads.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable

TimeSource = Callable[[], float]  # seconds, monotonic, any origin


class AnimationClock:
    def __init__(self, source: TimeSource = time.monotonic) -> None:
        self._source = source
        self._position = 0.0
        self._playing = False
        self._origin_source = 0.0
        self._origin_media = 0.0
        self._start = 0.0
        self._end = math.inf
        self._loop = False

    @property
    def playing(self) -> bool:
        self._advance()
        return self._playing

    @property
    def loop(self) -> bool:
        return self._loop

    @property
    def span(self) -> tuple[float, float]:
        return (self._start, self._end)

    def now(self) -> float:
        """Media time: where the cursor is (and, while playing, what is being heard)."""
        self._advance()
        return self._position

    def play(self, start: float, end: float, loop: bool = False) -> None:
        """Play ``start``..``end`` from ``start``; with ``loop``, wrap back to ``start``."""
        if not end > start:
            raise ValueError(f"nothing to play between {start} and {end} s")
        self._start, self._end, self._loop = start, end, loop
        self._origin_media = self._position = start
        self._origin_source = self._source()
        self._playing = True

    def stop(self) -> None:
        """Stop where the clock is now."""
        self._advance()
        self._playing = False

    def seek(self, t: float) -> None:
        self._advance()
        self._position = self._origin_media = t
        self._origin_source = self._source()

    def _advance(self) -> None:
        if not self._playing:
            return
        t = self._origin_media + (self._source() - self._origin_source)
        if t >= self._end:
            if self._loop:
                t = self._start + math.fmod(t - self._start, self._end - self._start)
            else:
                t, self._playing = self._end, False
        self._position = t
