"""What ``ruth convert`` and ``ruth template`` do, apart from argument parsing.

Each conversion returns the warnings the CLI prints: what the direction loses.
"""

from __future__ import annotations

import io
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ruth_engine.audio import read_audio
from ruth_engine.fileio import atomic_write_bytes, atomic_write_text
from ruth_engine.markup.model import Markup
from ruth_engine.markup.reader import read_markup
from ruth_engine.markup.validate import check_markup
from ruth_engine.markup.writer import format_markup
from ruth_engine.schedule.model import Schedule
from ruth_engine.tiers.convert import markup_of, schedule_to_tiers, tiers_to_markup
from ruth_engine.tiers.eaf import load_eaf, save_eaf
from ruth_engine.tiers.errors import TierFormatError
from ruth_engine.tiers.model import IntervalTier, TierSet
from ruth_engine.tiers.template import TEMPLATE_DATE, load_template, new_annotation
from ruth_engine.tiers.textgrid import load_textgrid, save_textgrid
from ruth_engine.tiers.vocabulary import Vocabulary

FORMATS = {".ruth": "markup", ".textgrid": "textgrid", ".eaf": "eaf", ".json": "schedule"}
CODING_TEMPLATE = "ruth-coding"

LOST_SCHEDULE_TO_TIERS = (
    "tiers keep words, phones, tones, breaks, registers and which words carry which "
    "facial actions; the schedule's exact action timings (ramps, peaks, intensities), "
    "syllables, visemes and voice are not kept: they are derived again by the rules")
LOST_TO_MARKUP = ("markup keeps only the words and their labels: every time, the phones "
                  "and the breaks tier (derived from the tones) are not kept")
LOST_SYNTHESIS = ("markup has no times, so the times come from Festival synthesis ({voice}),"
                  " written to {wav}; they are not the times of any recording")
LOST_TIERS_TO_SCHEDULE = ("a schedule from tiers is made by synthesising their markup: the "
                          "tiers' own times are not used (use `ruth align --textgrid` to keep "
                          "a recording's timing)")
LOST_EAF_MS = "EAF keeps times to the millisecond; ELAN has no points: points are 1 ms annotations"


@dataclass
class _Source:
    markup: Markup | None = None
    schedule: Schedule | None = None
    audio: Path | None = None
    tiers: TierSet | None = None


def format_of(path: str | Path) -> str:
    kind = FORMATS.get(Path(path).suffix.lower())
    if kind is None:
        raise TierFormatError(str(path), "unknown kind of file; expected a name ending in "
                              + ", ".join(s if s != ".textgrid" else ".TextGrid"
                                          for s in FORMATS))
    return kind


Synthesizer = Callable[[Markup, str, Path], tuple[Schedule, bytes]]


def convert(in_path: Path, out_path: Path, voice: str,
            synthesize: Synthesizer | None = None) -> list[str]:
    """Convert between markup, TextGrid, EAF and schedule; the warnings of what is lost."""
    source, target = _load(in_path), format_of(out_path)
    warnings: list[str] = []
    if target == "markup":
        _write_markup(_markup(source, warnings), out_path, warnings)
        return warnings
    if source.schedule is None and source.tiers is not None and target != "schedule":
        if target == "eaf":
            warnings.append(LOST_EAF_MS)
        _write_tiers(source.tiers, out_path, None)
        return warnings
    if source.schedule is None:
        markup = _markup(source, warnings)
        if source.tiers is not None:
            warnings.append(LOST_TIERS_TO_SCHEDULE)
        wav = out_path.with_suffix(".wav")
        schedule, wav_bytes = (synthesize or synthesize_schedule)(markup, voice, wav)
        atomic_write_bytes(wav, wav_bytes)
        warnings.append(LOST_SYNTHESIS.format(voice=schedule.voice or voice, wav=wav))
        source = _Source(markup, schedule, wav)
    assert source.schedule is not None
    if target == "schedule":
        _write_schedule(source, out_path)
        return warnings
    warnings.append(LOST_SCHEDULE_TO_TIERS)
    if target == "eaf":
        warnings.append(LOST_EAF_MS)
    _write_tiers(schedule_to_tiers(source.schedule, source.markup), out_path, source.audio)
    return warnings


def _load(path: Path) -> _Source:
    from ruth_engine.schedule.io import load_schedule

    kind = format_of(path)
    if kind == "markup":
        return _Source(markup=read_markup(path))
    if kind == "schedule":
        schedule = load_schedule(path)
        return _Source(schedule=schedule, audio=path.parent / schedule.audio)
    return _Source(tiers=load_textgrid(path) if kind == "textgrid" else load_eaf(path))


def _markup(source: _Source, warnings: list[str]) -> Markup:
    if source.markup is not None:
        return source.markup
    warnings.append(LOST_TO_MARKUP)
    if source.schedule is not None:
        return markup_of(source.schedule)
    assert source.tiers is not None
    return tiers_to_markup(source.tiers)


def _write_markup(markup: Markup, path: Path, warnings: list[str]) -> None:
    for problem in check_markup(markup):
        warnings.append(f"the markup breaks a rule of the paper: {problem.message}")
    atomic_write_text(path, format_markup(markup))


def _write_schedule(source: _Source, path: Path) -> None:
    import dataclasses
    import os

    from ruth_engine.schedule.io import save_schedule

    assert source.schedule is not None and source.audio is not None
    audio = os.path.relpath(source.audio.resolve(), path.resolve().parent).replace(os.sep, "/")
    save_schedule(dataclasses.replace(source.schedule, audio=audio), path)


def coding_vocabularies(tierset: TierSet) -> dict[str, Vocabulary]:
    """The ruth-coding template's vocabularies of the tiers with its names and kinds."""
    template = load_template(CODING_TEMPLATE)
    kinds = {t.name: t.kind for t in template.tiers}
    vocabularies = template.vocabularies()
    return {t.name: vocabularies[t.name] for t in tierset.tiers
            if t.name in vocabularies
            and kinds[t.name] == ("interval" if isinstance(t, IntervalTier) else "point")}


def _write_tiers(tierset: TierSet, path: Path, media: Path | None) -> None:
    if format_of(path) == "textgrid":
        save_textgrid(tierset, path)
    else:
        save_eaf(tierset, path, media=media, vocabularies=coding_vocabularies(tierset))


def synthesize_schedule(markup: Markup, voice: str, wav: Path) -> tuple[Schedule, bytes]:
    """Festival's speech of the markup: its schedule (audio ``wav``) and the WAV bytes."""
    import soundfile

    from ruth_engine.schedule.derive import derive_schedule
    from ruth_engine.speech.synthesize import synthesize

    speech = synthesize(markup, voice)
    schedule = derive_schedule(markup, speech.utterance, wav.name, voice=speech.voice)
    data = io.BytesIO()
    soundfile.write(data, speech.samples, speech.sample_rate_hz, format="WAV", subtype="PCM_16")
    return schedule, data.getvalue()


# -- template ----------------------------------------------------------------------------

def make_template(name: str, audio: Path | None, out: Path, text: str | None,
                  spread: str) -> TierSet:
    """Write a new annotation (.TextGrid, .eaf) of ``audio``, or an ELAN template (.etf)."""
    template = load_template(name)
    suffix = out.suffix.lower()
    if suffix not in (".textgrid", ".eaf", ".etf"):
        raise TierFormatError(str(out), "expected an output name ending in .TextGrid, .eaf "
                              "or .etf")
    if suffix == ".etf":
        tierset = template.empty(0.0, 1.0)
        save_eaf(tierset, out, media=audio, vocabularies=template.vocabularies(),
                 template=True, date=TEMPLATE_DATE)
        return tierset
    if audio is None:
        raise TierFormatError(str(out), "a .TextGrid or .eaf annotation spans a recording: "
                              "give the AUDIO file")
    samples32, rate = read_audio(audio)
    samples = samples32.astype(np.float64)
    tierset = new_annotation(template, len(samples) / rate, text, spread, samples, rate)
    if suffix == ".textgrid":
        save_textgrid(tierset, out)
    else:
        save_eaf(tierset, out, media=audio, vocabularies=template.vocabularies())
    return tierset
