"""The loader's strategies (the paper's loader thread): an utterance request becomes a
:class:`Prepared` animation, from Festival or from saved files, and what ``save`` writes."""

from __future__ import annotations

import io
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import numpy.typing as npt

from ruth_engine.animate.track import params_at
from ruth_engine.audio import read_audio
from ruth_engine.face.params import FaceParams
from ruth_engine.fileio import write_files
from ruth_engine.live.commands import Canned, Play, Synthesize, Utterance
from ruth_engine.live.synthesiser import Synthesiser
from ruth_engine.markup.model import Markup
from ruth_engine.markup.writer import format_markup
from ruth_engine.schedule.derive import derive_schedule
from ruth_engine.schedule.io import load_schedule, schedule_to_json
from ruth_engine.schedule.model import Schedule
from ruth_engine.speech.synthesize import Speech

AUDIO_NAME, SCHEDULE_NAME, MARKUP_NAME = "speech.wav", "schedule.json", "utterance.ruth"


@dataclass(frozen=True, eq=False)
class Prepared:
    """One animation ready to play: its schedule and its sound (the display thread
    evaluates the face from the schedule at each frame, about 1 ms each)."""

    schedule: Schedule
    samples: npt.NDArray[np.float32]  # (n_samples,) mono, -1..1
    sample_rate_hz: int
    first_frame: FaceParams  # the face at 0 s, evaluated ahead so the start costs nothing
    markup: Markup | None = None  # None for canned and played animations
    warnings: tuple[str, ...] = ()

    @property
    def duration(self) -> float:
        return self.schedule.duration


def prepare(utterance: Utterance, synthesiser: Synthesiser) -> Prepared:
    """Synthesise, or load, one utterance (runs on the loader thread)."""
    if isinstance(utterance, Synthesize):
        speech, schedule = synthesised(utterance, synthesiser)
        return prepared_of(schedule, speech.samples, speech.sample_rate_hz, utterance.markup,
                         speech.warnings)
    if isinstance(utterance, Canned):
        return load_saved(utterance.folder / SCHEDULE_NAME)
    return load_saved(utterance.schedule, utterance.audio)


def synthesised(utterance: Synthesize, synthesiser: Synthesiser) -> tuple[Speech, Schedule]:
    """Festival's speech of the markup and its schedule: ``prepare``'s strategy for
    ``synthesize`` up to the first frame (the workbench evaluates its face at the cursor,
    not at 0 s, and waits for no more than this)."""
    speech = synthesiser(utterance.markup)
    return speech, derive_schedule(utterance.markup, speech.utterance, AUDIO_NAME,
                                   voice=speech.voice)


def load_saved(schedule_path: Path, audio: Path | None = None) -> Prepared:
    """A saved animation: a schedule file and ``audio`` (default: the audio it names,
    relative to the schedule's folder). The workbench opens a schedule file with it too."""
    schedule = load_schedule(schedule_path)
    samples, rate = read_audio(audio if audio is not None
                               else schedule_path.parent / schedule.audio)
    return prepared_of(schedule, samples, rate)


def prepared_of(schedule: Schedule, samples: npt.NDArray[np.float32], rate: int,
                markup: Markup | None = None, warnings: tuple[str, ...] = ()) -> Prepared:
    """An animation ready to play from its schedule and sound (the face at 0 s evaluated)."""
    return Prepared(schedule, samples, rate, params_at(schedule, 0.0), markup, warnings)


def save_prepared(prepared: Prepared, folder: Path) -> list[str]:
    """Write what reproduces ``prepared`` into ``folder`` (all files or none): the schedule,
    its speech as 16-bit WAV and, when it came from markup, the markup. The names written."""
    import soundfile

    wav = io.BytesIO()
    soundfile.write(wav, prepared.samples, prepared.sample_rate_hz, format="WAV",
                    subtype="PCM_16")
    schedule = replace(prepared.schedule, audio=AUDIO_NAME)
    files = {SCHEDULE_NAME: schedule_to_json(schedule).encode("utf-8"), AUDIO_NAME: wav.getvalue()}
    if prepared.markup is not None:
        files[MARKUP_NAME] = format_markup(prepared.markup).encode("utf-8")
    write_files(folder, files)
    return sorted(files)
