"""Sound output for the real-time pipeline, Qt-free: which device backend is there, and
the sound thread that keeps it fed (the paper's sound thread).

Backends, in order: PulseAudio's simple API (``pulse.py``; PipeWire desktops serve it
too), then PortAudio through ``sounddevice`` (``portaudio.py``). Where neither has a
device, there is no sound and the animation clock is the system's. The backend chosen is
reported (``SoundThread.backend``, ``ruth live``'s ``status``, the workbench's status bar).
"""

from __future__ import annotations

import os
import queue
import threading
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ruth_engine.live.sound import FADE_SECONDS, PlayedTime, Sink, SoundPlayer

TICK_SECONDS = 0.005  # how often the sound thread tops up the sink
BACKENDS = ("pulse", "portaudio")


def sound_server_present() -> bool:
    """Whether a PulseAudio (or PipeWire-Pulse) server is there to talk to, asked before
    connecting: libpulse would otherwise try to start a server of its own."""
    server = os.environ.get("PULSE_SERVER")
    if server:
        return not server.startswith("unix:") or Path(server[5:]).exists()
    runtime = os.environ.get("XDG_RUNTIME_DIR") or f"/run/user/{os.getuid()}"
    return (Path(runtime) / "pulse" / "native").exists()


@dataclass(frozen=True)
class OpenedSink:
    sink: Sink
    backend: str  # "pulse" or "portaudio"
    detail: str  # for the user: which device or server


def open_sink(order: tuple[str, ...] = BACKENDS) -> OpenedSink | None:
    """The first backend in ``order`` that opens, or None (no sound: the system clock)."""
    for backend in order:
        opened = _try(backend)
        if opened is not None:
            return opened
    return None


def _try(backend: str) -> OpenedSink | None:
    if backend == "pulse":
        from ruth_engine.live.pulse import PulseSink, PulseUnavailable

        if not sound_server_present():
            return None
        try:
            probe = PulseSink()
            probe.begin(16000)  # connects now: a server that refuses is found here
            probe.close()
        except PulseUnavailable:
            return None
        # A sink of its own for the sound thread: its stream is opened there, on first play.
        return OpenedSink(PulseSink(), "pulse", os.environ.get("PULSE_SERVER", "PulseAudio"))
    if backend == "portaudio":
        from ruth_engine.live.portaudio import PortAudioSink, PortAudioUnavailable

        try:
            pa = PortAudioSink()
        except PortAudioUnavailable:
            return None
        return OpenedSink(pa, "portaudio", pa.device)
    raise ValueError(f"unknown sound backend {backend!r}; expected one of {', '.join(BACKENDS)}")


@dataclass(frozen=True)
class _Play:
    run: int
    samples: npt.NDArray[np.float32]  # (n_samples,)
    rate: int
    start: float
    end: float
    loop: bool


@dataclass(frozen=True)
class _Stop:
    fade_s: float  # 0: at once


@dataclass(frozen=True)
class _Close:
    pass


_Message = _Play | _Stop | _Close


class SoundThread:
    """The sound thread: frozen messages in, a :class:`SoundPlayer` ticking every 5 ms.
    ``played`` is the animation clock's time source (seconds of sound heard)."""

    def __init__(self, opened: OpenedSink) -> None:
        self.backend, self.detail = opened.backend, opened.detail
        self.played = PlayedTime()
        self._player = SoundPlayer(opened.sink, self.played)
        self._sink = opened.sink
        self._inbox: queue.Queue[_Message] = queue.Queue()
        self._thread = threading.Thread(target=self._run, name="ruth-sound", daemon=True)
        self._thread.start()

    def play(self, samples: npt.NDArray[np.float32], sample_rate_hz: int, start: float,
             end: float, loop: bool = False) -> None:
        """Start the sound now; the played time holds until the sink takes it."""
        run = self.played.new_run()
        self._inbox.put(_Play(run, samples, sample_rate_hz, start, end, loop))

    def stop(self, fade_s: float = FADE_SECONDS) -> None:
        """Stop: the time holds here; the sound fades out over ``fade_s``."""
        self.played.end_run()
        self._inbox.put(_Stop(fade_s))

    def close(self) -> None:
        if self._thread.is_alive():
            self.played.end_run()
            self._inbox.put(_Close())
            self._thread.join(2.0)

    def _run(self) -> None:
        while True:
            try:
                timeout = TICK_SECONDS if self._player.playing else None
                message = self._inbox.get(timeout=timeout)
            except queue.Empty:
                self._player.tick()
                continue
            if isinstance(message, _Close):
                self._player.stop()
                getattr(self._sink, "close", lambda: None)()
                return
            self._handle(message)

    def _handle(self, message: _Play | _Stop) -> None:
        if isinstance(message, _Play):
            self._player.play(message.run, message.samples, message.rate, message.start,
                              message.end, message.loop)
        elif message.fade_s > 0.0:
            self._player.fade_out(message.fade_s)
        else:
            self._player.stop()
