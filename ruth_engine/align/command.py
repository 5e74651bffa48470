"""``ruth align``: a recording and its transcript -> DIR/schedule.json (as ``ruth synth``
writes it, its audio the recording), DIR/tracks.json (pitch, intensity) and the audio."""

from __future__ import annotations

import argparse
import io
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from ruth_engine.align.aligner import Aligned, align_checked
from ruth_engine.align.errors import AlignmentError
from ruth_engine.align.fit import FitReport
from ruth_engine.align.text import text_markup, with_pause_tones
from ruth_engine.align.prosody import with_prosody
from ruth_engine.audio import SOUNDFILE_SUFFIXES, read_audio_noted
from ruth_engine.align.languages import ENGLISH, resolve
from ruth_engine.markup.model import Attribute, Markup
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
    if getattr(args, "textgrid", None) is not None:  # a coding: its times are kept
        from ruth_engine.align.coding_files import coded_files, coded_lines, coding_file_name

        coding = Path(args.textgrid)
        files, schedule, timing = coded_files(
            Path(args.audio), coding, load_rules(args.rules), Path(args.out),
            getattr(args, "words_tier", None), getattr(args, "realign", False))
        return files, coded_lines(timing, schedule, Path(args.out), coding_file_name(coding))
    markup, plain = transcript(args)
    options = AlignOptions(getattr(args, "aligner", None), getattr(args, "language", None),
                           bool(getattr(args, "force", False)), getattr(args, "channel", None))
    notes: list[str] = []
    files, schedule, warnings = aligned_files(Path(args.audio), markup, plain,
                                              load_rules(args.rules), options, notes)
    name = schedule.audio
    out = Path(args.out)
    lines = [f"warning: {w}" for w in warnings] + [f"{len(markup.words)} words, {len(schedule.syllables)} syllables, "
             f"{len(schedule.phrases)} phrases, {len(schedule.actions)} actions, "
             f"{schedule.duration:.2f} s of recorded speech",
             f"audio:    {out / name}", f"schedule: {out / SCHEDULE_NAME}",
             f"tracks:   {out / TRACKS_NAME}"]
    return files, lines + [f"channels: {note}" for note in notes]


@dataclass(frozen=True)
class AlignOptions:
    aligner: str | None = None  # "sphinx" or "praat"; None: sphinx for English, else praat
    language: str | None = None  # an eSpeak language name; None: English
    force: bool = False  # align a transcript that does not fit, marking its words
    channel: int | None = None  # the recording's channel (1-based); None: chosen by audio.py

    def resolved(self) -> tuple[str, str]:
        """(aligner, language) with the defaults filled in."""
        language = resolve(self.language) if self.language else ENGLISH
        aligner = self.aligner or ("sphinx" if language.startswith("English") else "praat")
        return aligner, language


def aligned_files(audio: Path, markup: Markup, plain: bool, rules: Rules,
                  options: AlignOptions = AlignOptions(), notes: list[str] | None = None
                  ) -> tuple[dict[str, bytes], Schedule, list[str]]:
    """Align ``markup`` (``plain``: made from a bare transcript, phrased by pauses) with
    the recording; the output files by name (audio copy, schedule, tracks), the schedule
    and the warnings (with ``force``, one per word that did not fit; the word's ``fit``
    attribute in the schedule says the same). How the recording's channels were made one
    (``ruth_engine.audio.choose_channel``) goes to ``notes``."""
    samples, rate, note = read_audio_noted(audio, options.channel)
    if note and notes is not None:
        notes.append(note)
    aligner, language = options.resolved()
    try:
        aligned = align_checked(samples, rate, markup, source=str(audio), force=options.force,
                                aligner=aligner, language=language)
    except AlignmentError as exc:  # named by the recording it is about
        if str(exc).startswith(str(audio)):
            raise
        raise AlignmentError(f"{audio}: {exc}" + (f" ({note})" if note else "")) from exc
    utterance = aligned.utterance
    warnings: list[str] = []
    if aligned.fit is not None and (aligned.fit.problems or aligned.fit.doubts):
        markup, warnings = marked_misfits(markup, aligned, str(audio))
    if plain:
        markup = with_pause_tones(markup, utterance)
        utterance = with_prosody(markup, utterance)
    name, audio_bytes = audio_copy(audio, samples, rate)
    schedule = derive_schedule(markup, utterance, name, rules)
    tracks = {"pitch": pitch_track(samples, rate), "intensity": intensity_track(samples, rate)}
    files = {name: audio_bytes, SCHEDULE_NAME: schedule_to_json(schedule).encode("utf-8"),
             TRACKS_NAME: tracks_to_json(tracks).encode("utf-8")}
    return files, schedule, warnings


FIT_ATTRIBUTE = "fit"


def marked_misfits(markup: Markup, aligned: Aligned, source: str) -> tuple[Markup, list[str]]:
    """``markup`` with a ``fit`` attribute on each word that did not fit (with ``--force``)
    or may not fit (a doubt, :attr:`.fit.FitReport.doubts`: aligned all the same), and the
    warnings."""
    report: FitReport | None = aligned.fit
    if report is None:
        return markup, []
    words = list(markup.words)
    warnings = [f"{source}: aligned with --force although {p}" for p in report.recording_problems]
    warnings += [f"{source}: the transcript may not fit: {p}" for p in report.recording_doubts]
    spoken = list(range(len(words))) if report.by_markup_word else _spoken_owner(markup)
    for fit in report.misfits + report.doubtful:
        owner = spoken[fit.index] if fit.index < len(spoken) else fit.index
        note = (f"does not fit at {fit.start:.2f}-{fit.end:.2f} s: {fit.problem}"
                if fit.problem is not None else
                f"may not fit at {fit.start:.2f}-{fit.end:.2f} s: {fit.doubt}")
        kept = tuple(a for a in words[owner].attributes if a.name != FIT_ATTRIBUTE)
        words[owner] = replace(words[owner], attributes=kept + (Attribute(FIT_ATTRIBUTE, note),))
        warnings.append(f"{source}: word {owner + 1} {words[owner].text!r} {note}")
    return replace(markup, words=tuple(words)), warnings


def _spoken_owner(markup: Markup) -> list[int]:
    from ruth_engine.speech.spoken import spoken_words

    return [s.markup_index for s in spoken_words(markup) for _ in s.parts]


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
