"""A :class:`ruth_engine.live.sound.Sink` on PortAudio through ``sounddevice`` (Debian
``libportaudio2``): the fallback where there is no PulseAudio server (ALSA-only Linux,
macOS, Windows).

PortAudio pulls the sound in a callback on its own thread; the sink keeps what was written
in a small buffer that the callback empties. The clock rule is the same as for PulseAudio:
the time heard is what the callback has taken, less how far ahead of the device's output
the callback runs (``outputBufferDacTime - currentTime``, PortAudio's own measure of the
output latency), never what was merely written.
"""

from __future__ import annotations

import importlib
import threading
from typing import Any

TARGET_SECONDS = 0.1  # the most the sink holds: the most a stop leaves to be heard


class PortAudioUnavailable(Exception):
    """No PortAudio library, or no output device; the message says which."""


def _sounddevice() -> Any:
    try:  # imported by name: sounddevice has no type information
        return importlib.import_module("sounddevice")
    except (ImportError, OSError) as exc:  # sounddevice raises OSError without libportaudio
        raise PortAudioUnavailable(f"no PortAudio (Debian: libportaudio2): {exc}") from exc


def default_output_device() -> str:
    """The name of PortAudio's default output device, or PortAudioUnavailable."""
    sd = _sounddevice()
    try:
        device = sd.query_devices(kind="output")
    except Exception as exc:  # sounddevice.PortAudioError when there is none
        raise PortAudioUnavailable(f"PortAudio has no output device: {exc}") from exc
    return str(device["name"])


class PortAudioSink:
    """16-bit mono playback to PortAudio's default output; one stream per sample rate."""

    def __init__(self) -> None:
        self.device = default_output_device()
        self._sd = _sounddevice()
        self._lock = threading.Lock()
        self._stream: Any = None
        self._rate = 0
        self._pending = bytearray()  # written, not yet taken by the callback
        self._taken = 0  # bytes of sound the callback has handed to the device since begin
        self._dac_lead = 0.0  # seconds from the callback to the device's output, last seen
        self._now = 0.0  # PortAudio's stream time at the last callback
        self._data_end: float | None = None  # stream time when the last sound written is heard

    def begin(self, sample_rate_hz: int) -> None:
        if self._stream is not None and self._rate != sample_rate_hz:
            self.close()
        with self._lock:
            self._pending.clear()
            self._taken, self._dac_lead, self._data_end = 0, 0.0, None
        if self._stream is None:
            self._rate = sample_rate_hz
            self._stream = self._sd.RawOutputStream(
                samplerate=sample_rate_hz, channels=1, dtype="int16", latency="low",
                callback=self._callback)
            self._stream.start()

    def _callback(self, outdata: Any, frames: int, time_info: Any, status: Any) -> None:
        """PortAudio's thread: the next ``frames`` of sound, silence where none is left."""
        wanted = 2 * frames
        now, dac = float(time_info.currentTime), float(time_info.outputBufferDacTime)
        with self._lock:
            chunk = bytes(self._pending[:wanted])
            del self._pending[:wanted]
            self._taken += len(chunk)
            self._dac_lead = max(0.0, dac - now)
            self._now = now
            if chunk and len(chunk) < wanted:  # the last of what was written: heard by then
                self._data_end = dac + len(chunk) / 2 / self._rate
        outdata[:len(chunk)] = chunk
        outdata[len(chunk):wanted] = bytes(wanted - len(chunk))

    def end(self) -> None:
        with self._lock:
            self._pending.clear()

    def bytes_free(self) -> int:
        if self._stream is None:
            return 0
        with self._lock:
            return max(0, 2 * round(TARGET_SECONDS * self._rate) - len(self._pending))

    def write(self, data: bytes) -> int:
        if self._stream is None:
            return 0
        with self._lock:
            self._pending += data
            self._data_end = None
        return len(data)

    def processed_seconds(self) -> float:
        """Seconds heard since ``begin``: taken by the device, less its output latency."""
        if self._stream is None:
            return 0.0
        with self._lock:
            return max(0.0, self._taken / 2 / self._rate - self._dac_lead)

    def drained(self) -> bool:
        with self._lock:
            return (not self._pending and self._data_end is not None
                    and self._now >= self._data_end)

    def close(self) -> None:
        if self._stream is not None:
            self._stream.stop()
            self._stream.close()
            self._stream = None
