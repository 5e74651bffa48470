"""The pipeline's transport, Qt-free: one sound thread (or none) and the animation clock
that follows it, as one object that every client plays through (``ruth live``'s display
thread and the workbench's editing window alike).

``play`` starts a span of a sound, the sound first so the clock starts from the time the
sound thread reports; ``interrupt`` stops both where the clock is, the sound fading out
over ``fade_s`` (no click). With no sound device the clock is the system's (or an
injected time source, for tests). A sound device that stops taking sound can be given up
for the system clock (``use_system_clock``), so that a client never hangs on it.
"""

from __future__ import annotations

import time

import numpy as np
import numpy.typing as npt

from ruth_engine.live.clock import AnimationClock, TimeSource
from ruth_engine.live.output import OpenedSink, SoundThread, open_sink
from ruth_engine.live.sound import FADE_SECONDS


class Transport:
    """Sound and clock together. ``clock`` is the animation clock clients read."""

    def __init__(self, sound: SoundThread | None = None,
                 source: TimeSource | None = None) -> None:
        if sound is not None and source is not None:
            raise ValueError("a transport's clock follows its sound or a given source, not both")
        self.sound = sound
        self._source: TimeSource = sound.played if sound is not None else (
            source if source is not None else time.monotonic)
        self.clock = AnimationClock(self._source)
        self.on_sound = sound is not None  # False once the sound has been given up

    @classmethod
    def open(cls, opened: OpenedSink | None = None, sound: bool = True) -> Transport:
        """The first sound device that opens (PulseAudio, then PortAudio), or none."""
        if not sound:
            return cls()
        found = opened if opened is not None else open_sink()
        return cls(SoundThread(found) if found is not None else None)

    @property
    def backend(self) -> str:
        return self.sound.backend if self.sound is not None else "none"

    @property
    def detail(self) -> str:
        return self.sound.detail if self.sound is not None else ""

    @property
    def playing(self) -> bool:
        return self.clock.playing

    def now(self) -> float:
        return self.clock.now()

    def play(self, samples: npt.NDArray[np.float32], sample_rate_hz: int, start: float,
             end: float, loop: bool = False) -> None:
        """Play ``start``..``end`` s of ``samples`` (looping with ``loop``) from now."""
        self.use_sound_clock()
        if self.sound is not None:  # first, so that the clock starts from the sound's time
            self.sound.play(samples, sample_rate_hz, start, end, loop)
        self.clock.play(start, end, loop)

    def interrupt(self, fade_s: float = FADE_SECONDS) -> float:
        """Stop now: the clock holds where it is (returned), the sound fades out."""
        self.clock.stop()
        if self.sound is not None:
            self.sound.stop(fade_s)
        return self.clock.now()

    def use_system_clock(self) -> None:
        """The sound device took no sound: go on from here by the system clock, until the
        next ``play`` or ``use_sound_clock``."""
        t, (start, end), loop = self.clock.now(), self.clock.span, self.clock.loop
        playing = self.clock.playing
        self.on_sound = False
        self.clock = AnimationClock(time.monotonic)
        self.clock.seek(t)
        if playing:
            self.clock.play(start, end, loop)
            self.clock.seek(t)

    def use_sound_clock(self) -> None:
        """Back on the sound's clock (after ``use_system_clock``), from where it is now."""
        if self.sound is not None and not self.on_sound:
            position = self.clock.now()
            self.clock = AnimationClock(self._source)
            self.clock.seek(position)
            self.on_sound = True

    def close(self) -> None:
        self.clock.stop()
        if self.sound is not None:
            self.sound.close()
