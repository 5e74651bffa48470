"""``ruth align``: a recording and its transcript -> DIR/schedule.json (as ``ruth synth``
writes it, its audio the recording), DIR/tracks.json (pitch, intensity) and the audio."""

from __future__ import annotations

import argparse
import io
from pathlib import Path
from typing import Any

from ruth_engine.align.aligner import align_markup
from ruth_engine.align.errors import AlignmentError
from ruth_engine.align.text import text_markup, with_pause_tones
from ruth_engine.align.prosody import with_prosody
from ruth_engine.audio import SOUNDFILE_SUFFIXES, read_audio_noted
from ruth_engine.markup.model import Markup
from ruth_engine.markup.reader import read_markup
from ruth_engine.markup.validate import validate
from ruth_engine.pitch import TRACKS_NAME, intensity_track, pitch_track, tracks_to_json
from ruth_engine.schedule.derive import derive_schedule
from ruth_engine.schedule.io import schedule_to_json
from ruth_engine.schedule.model import Schedule
from ruth_engine.schedule.rules import Rules, load_rules

SCHEDULE_NAME = "schedule.json"
RESERVED = {SCHEDULE_NAME, TRACKS_NAME}


def align_outputs(args: argparse.Namespace) -> tuple[dict[str, bytes], list[str]]:
    """The files to write into ``args.out`` and the lines to print."""
    markup, plain = transcript(args)
    notes: list[str] = []
    files, schedule = aligned_files(Path(args.audio), markup, plain, load_rules(args.rules),
                                    channel=getattr(args, "channel", None), notes=notes)
    name = schedule.audio
    out = Path(args.out)
    lines = [f"{len(markup.words)} words, {len(schedule.syllables)} syllables, "
             f"{len(schedule.phrases)} phrases, {len(schedule.actions)} actions, "
             f"{schedule.duration:.2f} s of recorded speech",
             f"audio:    {out / name}", f"schedule: {out / SCHEDULE_NAME}",
             f"tracks:   {out / TRACKS_NAME}"]
    return files, lines + [f"channels: {note}" for note in notes]


def aligned_files(audio: Path, markup: Markup, plain: bool, rules: Rules,
                  channel: int | None = None, notes: list[str] | None = None
                  ) -> tuple[dict[str, bytes], Schedule]:
    """Align ``markup`` (``plain``: made from a bare transcript, phrased by pauses) with
    the recording; the output files by name (audio copy, schedule, tracks) and the schedule.
    ``channel``: the recording's channel to use (1-based; default chosen by
    ``ruth_engine.audio.choose_channel``); how the channels were made one goes to ``notes``."""
    samples, rate, note = read_audio_noted(audio, channel)
    if note and notes is not None:
        notes.append(note)
    try:
        utterance = align_markup(samples, rate, markup, source=str(audio))
    except AlignmentError as exc:  # named by the recording it is about
        if str(exc).startswith(str(audio)):
            raise
        raise AlignmentError(f"{audio}: {exc}" + (f" ({note})" if note else "")) from exc
    if plain:
        markup = with_pause_tones(markup, utterance)
        utterance = with_prosody(markup, utterance)
    name, audio_bytes = audio_copy(audio, samples, rate)
    schedule = derive_schedule(markup, utterance, name, rules)
    tracks = {"pitch": pitch_track(samples, rate), "intensity": intensity_track(samples, rate)}
    files = {name: audio_bytes, SCHEDULE_NAME: schedule_to_json(schedule).encode("utf-8"),
             TRACKS_NAME: tracks_to_json(tracks).encode("utf-8")}
    return files, schedule


def transcript(args: argparse.Namespace) -> tuple[Markup, bool]:
    """The markup to align, and whether it came from plain text."""
    if args.text is not None:
        return text_markup(args.text), True
    if args.markup is not None:
        markup = read_markup(args.markup)
        validate(markup)
        return markup, False
    from ruth_engine.batch import read_annotation

    return read_annotation(Path(args.textgrid))


def audio_copy(audio: Path, samples: Any, rate: int) -> tuple[str, bytes]:
    """The recording as it is, where the renderer's reader (soundfile) takes it; else (a
    video, MP3, M4A) its sound track as 16-bit WAV."""
    if audio.suffix.lower() in SOUNDFILE_SUFFIXES and audio.name not in RESERVED:
        return audio.name, audio.read_bytes()
    import soundfile

    wav = io.BytesIO()
    soundfile.write(wav, samples, rate, format="WAV", subtype="PCM_16")
    return f"{audio.stem}.wav", wav.getvalue()
