"""Sound output for the editing window: the real-time pipeline's own (``ruth_engine.live``).

There is one sound path in RUTH Workbench: the engine's :class:`~ruth_engine.live.output.
SoundThread` (PulseAudio, else PortAudio, fed in 20 ms units) under a
:class:`~ruth_engine.live.transport.Transport`, whose animation clock follows the sound
actually heard. The editing window and ``ruth live`` (headless or windowed) both play
through it; nothing here runs on a Qt thread or needs Qt. With no sound device the
transport's clock is the system's.

Why PulseAudio's own API and not QAudioSink: see ``ruth_engine/live/pulse.py``
(QAudioSink's count ran 0.25 s ahead of the sound heard).
"""

from __future__ import annotations

from ruth_engine.live.clock import TimeSource
from ruth_engine.live.output import SoundThread, open_sink, sound_server_present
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
    return Transport(make_sound_output())


__all__ = ["Transport", "make_sound_output", "make_transport", "sound_server_present"]
