"""Counting the frames of a playback: how many were shown, how many video frames of the
animation clock were never shown (dropped), and the time between shown frames.

A frame is *dropped* when a whole video frame interval of media time (1/30 s, RUTH's video
rate) passes with no frame shown inside it: 30 frames/s at all times means every interval
gets at least one. A jump back in media time (a loop wrapping, a new play) starts counting
afresh from there, without counting the jump.

And the other measure a playback keeps of its frames: how long the way from asking for a
frame to its being painted is (:class:`Latency`), so that each is asked for the time at
which it will be seen.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

VIDEO_FPS = 30.0
MAX_AHEAD_S = 0.1  # the most a frame is drawn ahead of the clock
LATENCY_WEIGHT = 0.2  # of the newest frame, in the running estimate of the latency
MAX_LATENCY_SAMPLE_S = 0.5  # longer between asking and painting: a stall or a loop's wrap


@dataclass
class FrameStats:
    fps: float = VIDEO_FPS
    shown: int = 0
    dropped: int = 0
    intervals: list[float] = field(default_factory=list)  # (shown - 1,) wall seconds between frames
    _slot: int | None = None
    _wall: float | None = None

    def reset(self) -> None:
        self.shown = self.dropped = 0
        self.intervals = []
        self._slot = self._wall = None

    def presented(self, media_t: float, wall_t: float) -> None:
        """A frame showing ``media_t`` seconds of the animation reached the screen at
        ``wall_t`` (seconds, any monotonic origin)."""
        slot = math.floor(media_t * self.fps + 1e-9)
        if self._slot is not None and slot > self._slot:
            self.dropped += slot - self._slot - 1
        self._slot = slot
        if self._wall is not None:
            self.intervals.append(wall_t - self._wall)
        self._wall = wall_t
        self.shown += 1

    def percentile_interval(self, q: float) -> float | None:
        """The ``q``-th percentile (0..100) of the times between frames, in seconds."""
        if not self.intervals:
            return None
        ordered = sorted(self.intervals)
        return ordered[min(len(ordered) - 1, max(0, math.ceil(q / 100 * len(ordered)) - 1))]


class Latency:
    """A running estimate of the media time that passes between asking for a frame and
    its being painted: a frame asked for ``seconds`` ahead of the clock shows the face of
    the time it is on screen."""

    def __init__(self) -> None:
        self.seconds = 0.0

    def painted(self, clock_when_asked: float, clock_now: float) -> None:
        """A frame asked for when the clock read ``clock_when_asked`` is painted now."""
        passed = clock_now - clock_when_asked
        if 0.0 <= passed <= MAX_LATENCY_SAMPLE_S:  # (negative: across a loop's wrap)
            estimate = self.seconds + LATENCY_WEIGHT * (passed - self.seconds)
            self.seconds = min(MAX_AHEAD_S, estimate)
