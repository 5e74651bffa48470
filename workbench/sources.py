"""Where speech comes from: Festival from markup, or a saved schedule with its audio.

Each function returns a job for the loader: a function of no arguments that builds a
:class:`~workbench.document.Loaded` and runs on the loader thread.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ruth_engine.audio import read_audio
from ruth_engine.markup.model import Markup
from ruth_engine.schedule.derive import derive_schedule
from ruth_engine.schedule.io import load_schedule
from ruth_engine.live.synthesiser import FestivalSynthesiser, Synthesiser
from workbench.document import Loaded
from workbench.loader import Job
from workbench.sampled import PITCH_STEP_S, Sampled, pitch_track

AUDIO_NAME = "speech.wav"  # what a synthesised document's schedule names as its audio
# Synthesised speech's pitch is tracked by the view (it costs more than Festival's answer).
NO_PITCH = Sampled(0.0, PITCH_STEP_S, np.zeros(0))

__all__ = ["AUDIO_NAME", "FestivalSynthesiser", "Synthesiser", "schedule_file_job",
           "synthesis_job"]


def synthesis_job(markup: Markup, synthesiser: Synthesiser) -> Job:
    def job() -> Loaded:
        speech = synthesiser(markup)
        schedule = derive_schedule(markup, speech.utterance, AUDIO_NAME, voice=speech.voice)
        return Loaded(schedule, speech.samples, speech.sample_rate_hz, NO_PITCH, markup,
                      speech.warnings, pitch_deferred=True)
    return job


def schedule_file_job(path: Path) -> Job:
    """A schedule.json and the audio it names (relative to the schedule's folder)."""
    def job() -> Loaded:
        schedule = load_schedule(path)
        mono, rate = read_audio(path.parent / schedule.audio)
        return Loaded(schedule, mono, rate, pitch_track(mono, rate))
    return job
