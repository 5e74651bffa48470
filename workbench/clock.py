"""The animation clock lives in the engine's real-time package (``ruth_engine.live.clock``),
shared with ``ruth live``; this name is kept for the workbench's imports."""

from ruth_engine.live.clock import AnimationClock, TimeSource

__all__ = ["AnimationClock", "TimeSource"]
