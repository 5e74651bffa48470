"""The editing window's real-time pipeline: the one ``ruth live`` runs (``ruth_engine.live``).

There is one real-time pipeline in RUTH Workbench: a :class:`~ruth_engine.live.engine.
LiveRuth` (command queue, display thread) playing through a :class:`~ruth_engine.live.
transport.Transport` (the engine's :class:`~ruth_engine.live.output.SoundThread`:
PulseAudio, else PortAudio, fed in 20 ms units; the animation clock follows the sound
actually heard). ``ruth live`` (headless or windowed) and the editing window are clients of
it alike: the editing window plays a span of its document with ``LiveRuth.play_span`` and
stops it with ``interrupt``. Nothing here runs on a Qt thread or needs Qt. With no sound
device the transport's clock is the system's.

Why PulseAudio's own API and not QAudioSink: see ``ruth_engine/live/pulse.py``
(QAudioSink's count ran 0.25 s ahead of the sound heard).
"""

from __future__ import annotations

from ruth_engine.live.clock import TimeSource
from ruth_engine.live.engine import LiveRuth
from ruth_engine.live.output import SoundThread, open_sink
from ruth_engine.live.transport import Transport


def make_sound_output() -> SoundThread | None:
    """The pipeline's sound thread, or None where there is no sound device."""
    opened = open_sink()
    return None if opened is None else SoundThread(opened)


def make_transport(time_source: TimeSource | None = None) -> Transport:
    """The editing window's transport: on the sound device where there is one, else on
    the system clock; ``time_source`` replaces both (tests), and then no sound is played."""
    if time_source is not None:
        return Transport(source=time_source)
    return Transport.open()  # as ruth live's window opens its sound


def make_pipeline(time_source: TimeSource | None = None) -> LiveRuth:
    """The editing window's LiveRuth, on :func:`make_transport`'s transport. It starts no
    Festival (the window's documents are synthesised by the workbench's loader; a
    ``synthesize`` sent to it would start one of its own)."""
    return LiveRuth(transport=make_transport(time_source), warm_up=False)


__all__ = ["LiveRuth", "Transport", "make_pipeline", "make_sound_output", "make_transport"]
