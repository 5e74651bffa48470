"""Where speech comes from: Festival from markup, or a saved schedule with its audio.

Each function returns a job for the loader: a function of no arguments that builds a
:class:`~workbench.document.Loaded` and runs on the loader thread. The strategies are the
real-time pipeline's (``ruth_engine.live.prepare``, what ``ruth live``'s loader runs); only
the pitch track is the workbench's own.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from ruth_engine.live.commands import Synthesize
from ruth_engine.live.prepare import AUDIO_NAME, Prepared, load_saved, synthesised
from ruth_engine.live.synthesiser import FestivalSynthesiser, Synthesiser
from ruth_engine.markup.model import Markup
from ruth_engine.speech.synthesize import Speech
from workbench.document import Loaded
from workbench.loader import Job
from workbench.sampled import PITCH_STEP_S, Sampled, pitch_track

# Synthesised speech's pitch is tracked by the view (it costs more than Festival's answer).
NO_PITCH = Sampled(0.0, PITCH_STEP_S, np.zeros(0))

__all__ = ["AUDIO_NAME", "FestivalSynthesiser", "Synthesiser", "schedule_file_job",
           "synthesis_job"]


def _loaded(prepared: Prepared) -> Loaded:
    """The pipeline's prepared animation as the workbench's document shows it (with its
    pitch track)."""
    return Loaded(prepared.schedule, prepared.samples, prepared.sample_rate_hz,
                  pitch_track(prepared.samples, prepared.sample_rate_hz), prepared.markup,
                  prepared.warnings)


def synthesis_job(markup: Markup, synthesiser: Synthesiser) -> Job:
    """Festival from markup: the loader strategy ``ruth live``'s ``synthesize`` uses
    (the pitch track left to the view, after the face: it costs more than Festival's
    answer). Where the synthesiser can, the request is sent now, on the caller's thread
    (the GUI's, before an edit lays out its views again), and the job only waits for the
    answer: Festival does not wait for the loader thread to get Python's lock."""
    sent = _send(synthesiser, markup)
    spoken: Synthesiser = synthesiser if sent is None else (lambda _markup: sent())

    def job() -> Loaded:
        speech, schedule = synthesised(Synthesize(markup), spoken)
        return Loaded(schedule, speech.samples, speech.sample_rate_hz, NO_PITCH, markup,
                      speech.warnings, pitch_deferred=True)
    return job


def _send(synthesiser: Synthesiser, markup: Markup) -> Callable[[], Speech] | None:
    """``synthesiser.send(markup)`` where it has one (a failure is the job's, as if the
    job had sent it)."""
    send = getattr(synthesiser, "send", None)
    if not callable(send):
        return None
    try:
        waiting: Callable[[], Speech] | None = send(markup)
    except Exception as exc:  # raised again by the job, on the loader thread
        error = exc

        def failed() -> Speech:
            raise error
        return failed
    return waiting


def schedule_file_job(path: Path) -> Job:
    """A schedule.json and the audio it names (relative to the schedule's folder): the
    loader strategy of ``ruth live``'s ``canned``."""
    return lambda: _loaded(load_saved(path))
