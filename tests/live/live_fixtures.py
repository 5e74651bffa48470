"""Test material for the live tests that need no Festival: an acknowledgement sound with a
feedback timing file, as ``play AUDIO SCHEDULE`` plays them."""

from __future__ import annotations

import random
from dataclasses import replace
from pathlib import Path

from ruth_engine.apps.acknowledgements import load_acknowledgements, log_path
from ruth_engine.apps.feedback import feedback_schedule
from ruth_engine.schedule.io import save_schedule


def play_line(folder: Path, name: str = "uh-huh", seed: int = 1, stretch: float = 1.0) -> str:
    """A play command for the shipped sound ``name``; ``stretch`` lengthens its schedule
    (the sound is padded with silence), for a longer animation."""
    sound = next(s for s in load_acknowledgements() if s.name == name)
    schedule = feedback_schedule(sound, random.Random(seed), sound.file)
    schedule = replace(schedule, duration=schedule.duration * stretch)
    path = folder / f"{name}-{seed}-{stretch}.json"
    save_schedule(schedule, path)
    return f"play {log_path().parent / sound.file} {path}"
