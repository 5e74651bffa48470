"""A :class:`ruth_engine.live.sound.Sink` on PulseAudio's simple API (``libpulse-simple``, Debian
``libpulse0``), through ctypes; PipeWire desktops serve the same API (pipewire-pulse).

Why not QAudioSink: measured against what ``parec`` recorded from a null sink's monitor,
its ``processedUSecs`` ran about 0.25 s ahead of the sound heard (it counts what the
server took, not what it played, and Qt does not give the server's latency), and each
start stalled 0.3-2 s. ``pa_simple_get_latency`` gives the server's latency, so here the
sound played is what was written less that latency: on the null sink it starts at once
and runs at rate 1.000. PortAudio (sounddevice) sees no device where PulseAudio has no
ALSA plugin; it is the fallback where there is no PulseAudio server
(``ruth_engine/live/portaudio.py``).
"""

from __future__ import annotations

import ctypes
import ctypes.util
from dataclasses import dataclass

PA_SAMPLE_S16LE = 3
PA_STREAM_PLAYBACK = 1
NO_PREFERENCE = 0xFFFFFFFF  # (uint32_t) -1: the server chooses
TARGET_SECONDS = 0.1  # the latency kept: the most a stop leaves to be heard
PREBUF_SECONDS = 0.02  # the sound held before the server starts (again) to play
# The server's buffer is twice that, so that a write within the target never blocks.


class PulseUnavailable(Exception):
    """No libpulse-simple, or no server to connect to; the message says which."""


class _Spec(ctypes.Structure):
    _fields_ = [("format", ctypes.c_int), ("rate", ctypes.c_uint32), ("channels", ctypes.c_uint8)]


class _Attr(ctypes.Structure):
    _fields_ = [(name, ctypes.c_uint32)
                for name in ("maxlength", "tlength", "prebuf", "minreq", "fragsize")]


def _library() -> ctypes.CDLL:
    name = ctypes.util.find_library("pulse-simple") or "libpulse-simple.so.0"
    try:
        lib = ctypes.CDLL(name)
    except OSError as exc:
        raise PulseUnavailable(f"no libpulse-simple (Debian: libpulse0): {exc}") from exc
    err = ctypes.POINTER(ctypes.c_int)
    lib.pa_simple_new.restype = ctypes.c_void_p
    lib.pa_simple_new.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p,
                                  ctypes.c_char_p, ctypes.POINTER(_Spec), ctypes.c_void_p,
                                  ctypes.POINTER(_Attr), err]
    lib.pa_simple_write.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_size_t, err]
    lib.pa_simple_get_latency.restype = ctypes.c_uint64
    lib.pa_simple_get_latency.argtypes = [ctypes.c_void_p, err]
    lib.pa_simple_flush.argtypes = [ctypes.c_void_p, err]
    lib.pa_simple_free.argtypes = [ctypes.c_void_p]
    lib.pa_strerror.restype = ctypes.c_char_p
    lib.pa_strerror.argtypes = [ctypes.c_int]
    return lib


@dataclass
class _Stream:
    handle: int
    rate: int


class PulseSink:
    """16-bit mono playback to the default PulseAudio sink; one stream, reopened when the
    sample rate changes. Used by one thread only (the sound thread)."""

    def __init__(self) -> None:
        self._lib = _library()
        self._stream: _Stream | None = None
        self._written = 0  # bytes since begin

    def _open(self, rate: int) -> _Stream:
        spec = _Spec(PA_SAMPLE_S16LE, rate, 1)
        buffer = 2 * 2 * round(TARGET_SECONDS * rate)
        # prebuf: how much the server wants before it (re)starts playing. Its default is the
        # whole buffer, more than the sink ever holds (TARGET_SECONDS), so after a run had
        # drained, the next run's sound waited for ever; one 20 ms unit starts it.
        prebuf = 2 * round(PREBUF_SECONDS * rate)
        attr = _Attr(NO_PREFERENCE, buffer, prebuf, NO_PREFERENCE, NO_PREFERENCE)
        err = ctypes.c_int(0)
        handle = self._lib.pa_simple_new(None, b"RUTH Workbench", PA_STREAM_PLAYBACK, None,
                                         b"speech", ctypes.byref(spec), None,
                                         ctypes.byref(attr), ctypes.byref(err))
        if not handle:
            raise PulseUnavailable(f"cannot play through PulseAudio: {self._error(err)}")
        return _Stream(handle, rate)

    def _error(self, err: ctypes.c_int) -> str:
        return str(self._lib.pa_strerror(err.value).decode("utf-8", "replace"))

    def begin(self, sample_rate_hz: int) -> None:
        if self._stream is not None and self._stream.rate != sample_rate_hz:
            self.close()
        if self._stream is None:
            self._stream = self._open(sample_rate_hz)
        else:
            self.end()
        self._written = 0

    def end(self) -> None:
        if self._stream is not None:
            self._lib.pa_simple_flush(self._stream.handle, None)

    def latency_seconds(self) -> float:
        """The server's whole latency: what it holds and the device's own buffer."""
        if self._stream is None:
            return 0.0
        err = ctypes.c_int(0)
        return int(self._lib.pa_simple_get_latency(self._stream.handle, ctypes.byref(err))) / 1e6

    def bytes_free(self) -> int:
        if self._stream is None:
            return 0
        held = self.latency_seconds()
        return max(0, 2 * round((TARGET_SECONDS - held) * self._stream.rate))

    def write(self, data: bytes) -> int:
        if self._stream is None:
            return 0
        err = ctypes.c_int(0)
        if self._lib.pa_simple_write(self._stream.handle, data, len(data), ctypes.byref(err)) < 0:
            raise PulseUnavailable(f"PulseAudio write failed: {self._error(err)}")
        self._written += len(data)
        return len(data)

    def processed_seconds(self) -> float:
        """Seconds heard since ``begin``: written, less what the server still holds."""
        if self._stream is None:
            return 0.0
        return max(0.0, self._written / 2 / self._stream.rate - self.latency_seconds())

    def drained(self) -> bool:
        return self.latency_seconds() <= 0.0

    def close(self) -> None:
        if self._stream is not None:
            self._lib.pa_simple_free(self._stream.handle)
            self._stream = None
