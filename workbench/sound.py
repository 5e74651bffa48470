"""The sound thread's logic lives in the engine's real-time package (``ruth_engine.live.sound``),
shared with ``ruth live``; these names are kept for the workbench's imports."""

from ruth_engine.live.sound import (LEAD_WINDOW, SMOOTHING_SECONDS, TAIL_SECONDS, UNIT_SECONDS,
                                    PlayedTime, Sink, SoundFeed, SoundPlayer, pcm16)

__all__ = ["LEAD_WINDOW", "SMOOTHING_SECONDS", "TAIL_SECONDS", "UNIT_SECONDS", "PlayedTime",
           "Sink", "SoundFeed", "SoundPlayer", "pcm16"]
