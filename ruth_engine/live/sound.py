"""The sound thread's logic, Qt-free: speech sent to a sink in small units, and the seconds
of sound the sink has played, as the animation clock's time source.

As in the paper's sound thread, the speech goes to the device in units of
``UNIT_SECONDS`` (20 ms), so a stop or a new play is heard at once: no more than what the
sink already holds (about 0.1 s) is left to play. The display does not keep time on its
own: it reads :class:`PlayedTime`, which the sound thread advances from what the sink says
it has played, so the face follows the sound actually heard, stalls included.

``ruth_engine/live/output.py`` runs a :class:`SoundPlayer` on a thread of its own with a
:class:`ruth_engine.live.pulse.PulseSink` (or the PortAudio fallback), as does
``workbench/qt/audio.py``; tests run it on a fake sink.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from typing import Protocol

import numpy as np
import numpy.typing as npt

UNIT_SECONDS = 0.02  # one unit of sound handed to the sink
SMOOTHING_SECONDS = 0.02  # PlayedTime runs ahead of the sink's last report by at most this
LEAD_WINDOW = 0.5  # seconds of flowing sound over which the sink's lead is measured
TAIL_SECONDS = 0.5  # silence sent after the speech, to push its end through the server
FADE_SECONDS = 0.03  # an interrupted sound fades out over this, instead of clicking off


class Sink(Protocol):
    """A sound device taking 16-bit mono PCM (``PulseSink``, ``PortAudioSink``, or a fake)."""

    def begin(self, sample_rate_hz: int) -> None:
        """Start a new run: ``processed_seconds`` back to 0."""

    def end(self) -> None:
        """Stop at once; whatever is buffered is dropped."""

    def bytes_free(self) -> int: ...

    def write(self, data: bytes) -> int:
        """Bytes taken (all of ``data`` when it fits in ``bytes_free``)."""

    def processed_seconds(self) -> float:
        """Seconds of sound played since ``begin``."""

    def drained(self) -> bool:
        """Whether everything written has been played."""


def pcm16(samples: npt.NDArray[np.float32]) -> bytes:
    """Float samples in -1..1 as little-endian signed 16-bit PCM."""
    return (np.clip(samples, -1.0, 1.0) * 32767.0).astype("<i2").tobytes()


class SoundFeed:
    """Which samples go next: ``start``..``end`` of the speech, wrapping round with ``loop``."""

    def __init__(self, samples: npt.NDArray[np.float32], sample_rate_hz: int, start: float,
                 end: float, loop: bool = False) -> None:
        first = max(0, round(start * sample_rate_hz))
        last = max(first, round(end * sample_rate_hz))
        span = samples[first:last]
        # silence where the span runs past the speech (the schedule may outlast the audio)
        self._span = np.concatenate([span, np.zeros(last - first - len(span), np.float32)])
        self._loop = loop and len(self._span) > 0
        self._next = 0
        self.fed = 0  # samples handed out so far

    @property
    def exhausted(self) -> bool:
        return not self._loop and self._next >= len(self._span)

    def fade_from(self, played: int, n: int) -> SoundFeed:
        """A feed of the ``n`` samples after the first ``played`` of this one, faded
        linearly to silence (a looping feed wraps round)."""
        if len(self._span) == 0 or n <= 0:
            return SoundFeed(np.zeros(0, np.float32), 1, 0.0, 0.0)
        index = (played + np.arange(n)) % len(self._span) if self._loop else \
            np.arange(played, min(played + n, len(self._span)))
        part = self._span[index] * np.linspace(1.0, 0.0, len(index), dtype=np.float32)
        return SoundFeed(part.astype(np.float32), 1, 0.0, float(len(part)))

    def next_unit(self, n: int) -> npt.NDArray[np.float32]:
        """Up to ``n`` samples (fewer only at the end of the span when not looping)."""
        parts: list[npt.NDArray[np.float32]] = []
        wanted = n
        while wanted > 0 and not self.exhausted:
            if self._next >= len(self._span):
                self._next = 0
            part = self._span[self._next:self._next + wanted]
            parts.append(part)
            self._next += len(part)
            wanted -= len(part)
        unit = np.concatenate(parts) if parts else np.zeros(0, np.float32)
        self.fed += len(unit)
        return unit


class PlayedTime:
    """Seconds of sound played, summed over all runs: the animation clock's time source.

    The GUI thread calls :meth:`new_run` as it starts the sound and reads the time by
    calling the object; the sound thread calls :meth:`report` with what its sink has
    played of that run. Reports from a run that is over are ignored, so a late report
    from a stopped run never moves the clock. Between reports (the sink counts in steps of
    about 16 ms) the time runs on at rate 1, by at most ``smoothing`` past the last report
    and never backwards.
    """

    def __init__(self, monotonic: Callable[[], float] = time.monotonic,
                 smoothing: float = SMOOTHING_SECONDS) -> None:
        self._monotonic = monotonic
        self._smoothing = smoothing
        self._lock = threading.Lock()
        self._run = 0
        self._base = 0.0  # seconds played by the runs before this one
        self._reported = 0.0  # of this run, at the last report
        self._reported_at: float | None = None  # when that report changed the value
        self._last = 0.0  # the last value handed out

    def new_run(self) -> int:
        """A run of sound begins now; its id, for its reports. The time so far is kept."""
        with self._lock:
            self._base = self._last
            self._reported, self._reported_at = 0.0, None
            self._run += 1
            return self._run

    def end_run(self) -> None:
        """The sound stopped: the time holds where it is until the next run."""
        with self._lock:
            self._run += 1
            self._base, self._reported, self._reported_at = self._last, 0.0, None

    def report(self, run: int, processed_seconds: float) -> None:
        with self._lock:
            if run != self._run or processed_seconds <= self._reported:
                return
            self._reported = processed_seconds
            self._reported_at = self._monotonic()

    def __call__(self) -> float:
        with self._lock:
            t = self._base + self._reported
            if self._reported_at is not None:
                t += min(self._monotonic() - self._reported_at, self._smoothing)
            self._last = max(self._last, t)
            return self._last


class SoundPlayer:
    """Runs on the sound thread: ``play``/``stop`` as commanded, ``tick`` every few ms to
    keep the sink fed, one unit at a time, and to report what has been heard.

    A sink whose count runs ahead of the sound heard by what it takes at once when it
    starts (a burst it plays only after that) is caught here: that lead is measured over
    the first ``LEAD_WINDOW`` of flowing sound as the most the count ran ahead of the time
    since it began to move, and the player reports the count less that lead. After the speech it sends silence, up to
    ``TAIL_SECONDS``: a server that stops on an underrun would otherwise keep the last
    of the speech (PulseAudio keeps up to its start-up burst), and the count goes on
    through the silence until the end of the speech has been heard.
    """

    def __init__(self, sink: Sink, played: PlayedTime, unit_seconds: float = UNIT_SECONDS,
                 monotonic: Callable[[], float] = time.monotonic) -> None:
        self.sink = sink
        self.played = played
        self.unit_seconds = unit_seconds
        self._monotonic = monotonic
        self._feed: SoundFeed | None = None
        self._run = 0
        self._rate = 0
        self._flowing_since: float | None = None
        self._tail_sent = 0  # samples of silence sent after the speech
        self.lead = 0.0  # seconds the sink's count runs ahead of the sound heard
        self.units_written = 0

    @property
    def playing(self) -> bool:
        return self._feed is not None

    def play(self, run: int, samples: npt.NDArray[np.float32], sample_rate_hz: int,
             start: float, end: float, loop: bool = False) -> None:
        if self._feed is not None:
            self.sink.end()
        self._feed = SoundFeed(samples, sample_rate_hz, start, end, loop)
        self._run, self._rate = run, sample_rate_hz
        self._flowing_since = None
        self._tail_sent = 0
        self.lead = 0.0
        self.sink.begin(sample_rate_hz)
        self.tick()

    def stop(self) -> None:
        if self._feed is not None:
            self.sink.end()
            self._feed = None

    def fade_out(self, seconds: float = FADE_SECONDS) -> None:
        """Stop smoothly: what the sink still holds is dropped and the sound from the
        point heard now fades to silence over ``seconds`` (no click, silent within
        ``seconds`` plus the sink's latency). The run's reports end here."""
        feed = self._feed
        if feed is None:
            return
        heard = self._heard(self.sink.processed_seconds(), self._monotonic())
        faded = feed.fade_from(round(heard * self._rate), round(seconds * self._rate))
        self._run = -1  # no run of the clock's: its time already stopped
        self.sink.begin(self._rate)
        self._feed = faded
        self._flowing_since, self._tail_sent, self.lead = None, 0, 0.0
        self.tick()

    def tick(self) -> None:
        feed = self._feed
        if feed is None:
            return
        unit = max(1, round(self.unit_seconds * self._rate))
        tail = round(TAIL_SECONDS * self._rate)
        while self._tail_sent < tail and self.sink.bytes_free() >= 2 * unit:
            if feed.exhausted:
                self.sink.write(bytes(2 * unit))
                self._tail_sent += unit
            else:
                self.sink.write(pcm16(feed.next_unit(unit)))
            self.units_written += 1
        total = feed.fed / self._rate
        heard = self._heard(self.sink.processed_seconds(), self._monotonic())
        if feed.exhausted and (heard >= total or self.sink.drained()):
            self.played.report(self._run, total)
            self.stop()
        else:
            self.played.report(self._run, heard)

    def _heard(self, processed: float, now: float) -> float:
        if processed <= 0.0:
            return 0.0
        if self._flowing_since is None:
            self._flowing_since = now
        since = now - self._flowing_since
        if since <= LEAD_WINDOW:
            self.lead = max(self.lead, processed - since)
        return max(0.0, processed - self.lead)
