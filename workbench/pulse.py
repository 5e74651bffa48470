"""The PulseAudio sink lives in the engine's real-time package (``ruth_engine.live.pulse``),
shared with ``ruth live``; these names are kept for the workbench's imports."""

from ruth_engine.live.pulse import TARGET_SECONDS, PulseSink, PulseUnavailable

__all__ = ["TARGET_SECONDS", "PulseSink", "PulseUnavailable"]
