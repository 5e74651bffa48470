"""``ruth align AUDIO --textgrid CODING``: the files of a recording timed by its coding.

Besides what ``ruth align`` always writes (the audio, schedule.json, tracks.json), the
coding itself: DIR/coding.TextGrid or DIR/coding.eaf (the input's format), every tier,
label and time as read, with what had no times filled in (docs/alignment.md).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from ruth_engine.align.coded import CodedTiming, align_coding
from ruth_engine.audio import read_audio
from ruth_engine.markup.model import Attribute, Markup
from ruth_engine.markup.validate import validate
from ruth_engine.pitch import intensity_track, pitch_track, tracks_to_json
from ruth_engine.schedule.model import Schedule
from ruth_engine.schedule.rules import Rules
from ruth_engine.tiers.model import TierSet

CODING_STEM = "coding"


def load_coding(path: Path) -> TierSet:
    """A TextGrid or an EAF, by its suffix."""
    from ruth_engine.tiers.eaf import load_eaf
    from ruth_engine.tiers.textgrid import load_textgrid

    return load_eaf(path) if path.suffix.lower() == ".eaf" else load_textgrid(path)


def coding_bytes(tiers: TierSet, suffix: str, out_path: Path, media: Path | None) -> bytes:
    """The coding in the format of ``suffix`` (.eaf, else TextGrid), linking ``media``."""
    if suffix.lower() == ".eaf":
        from ruth_engine.tiers.commands import coding_vocabularies
        from ruth_engine.tiers.eaf import eaf_text

        return eaf_text(tiers, media=media, eaf_path=out_path,
                        vocabularies=coding_vocabularies(tiers)).encode("utf-8")
    from ruth_engine.tiers.textgrid import textgrid_text

    return textgrid_text(tiers).encode("utf-8")


# Phrase ends from a word's trailing punctuation, as for plain transcripts (align/text.py).
_FINAL_MARKS = {".": "L-L%", "!": "L-L%", "?": "H-H%", ",": "L-", ";": "L-", ":": "L-"}


def punctuation_tones(markup: Markup) -> Markup:
    """Words without tones phrased as a plain transcript is: L-L% (H-H% after "?") after a
    sentence end and on the last word, L- after a comma, semicolon or colon."""
    words = list(markup.words)
    for i, word in enumerate(words):
        core = word.text.rstrip("\"')]}\u201d\u2019")
        tone = _FINAL_MARKS.get(core[-1:]) if core else None
        if i == len(words) - 1 and tone not in ("L-L%", "H-H%"):
            tone = "L-L%"
        if tone is not None:
            words[i] = replace(word, attributes=word.attributes + (Attribute("tone", tone),))
    return replace(markup, words=tuple(words))


def coding_file_name(coding_path: Path) -> str:
    return CODING_STEM + (".eaf" if coding_path.suffix.lower() == ".eaf" else ".TextGrid")


def coded_files(audio: Path, coding_path: Path, rules: Rules, out: Path,
                words: str | None = None,
                realign: bool = False) -> tuple[dict[str, bytes], Schedule, CodedTiming]:
    """The output files by name, the schedule and the timing of a coded recording."""
    from ruth_engine.align.command import SCHEDULE_NAME, audio_copy
    from ruth_engine.align.prosody import with_prosody
    from ruth_engine.align.text import with_pause_tones
    from ruth_engine.pitch import TRACKS_NAME
    from ruth_engine.schedule.coded import with_coding
    from ruth_engine.schedule.derive import derive_schedule
    from ruth_engine.schedule.io import schedule_to_json

    tierset = load_coding(coding_path)
    samples, rate = read_audio(audio)
    timing = align_coding(samples, rate, tierset, words=words, realign=realign,
                          source=str(coding_path))
    markup, utterance = timing.markup, timing.utterance
    if not any(w.has("accent") or w.has("tone") for w in markup.words):
        # words only, as a plain transcript: phrased by punctuation and pauses, no accents
        markup = with_pause_tones(punctuation_tones(markup), utterance)
        utterance = with_prosody(markup, utterance)
    else:
        validate(markup)
    name, audio_bytes = audio_copy(audio, samples, rate)
    schedule = with_coding(derive_schedule(markup, utterance, name, rules), timing.tiers)
    tracks = {"pitch": pitch_track(samples, rate), "intensity": intensity_track(samples, rate)}
    suffix = Path(coding_file_name(coding_path)).suffix
    coding_name = coding_file_name(coding_path)
    files = {name: audio_bytes, SCHEDULE_NAME: schedule_to_json(schedule).encode("utf-8"),
             TRACKS_NAME: tracks_to_json(tracks).encode("utf-8"),
             coding_name: coding_bytes(timing.tiers, suffix, out / coding_name,
                                       out / name)}
    return files, schedule, timing


def coded_lines(timing: CodedTiming, schedule: Schedule, out: Path,
                coding_name: str) -> list[str]:
    """What ``ruth align --textgrid`` prints."""
    words = timing.markup.words
    how = {"coded": "the coder's word and phone times, nothing aligned",
           "aligned+kept": "the coder's word times kept"
           + (f"; {len(timing.aligned_words)} words without times aligned"
              if timing.aligned_words else "; phones aligned inside them"),
           "spread": "the coder's word times kept; the aligner could not place the phones, "
           "so each word's phones (Festival's lexicon) are spread evenly inside it",
           "realigned": "everything aligned again (--realign)"}[timing.how]
    lines = [f"words: tier {timing.coding.words_tier!r}, {len(words)} words; {how}",
             f"{len(schedule.syllables)} syllables, {len(schedule.phrases)} phrases, "
             f"{len(schedule.actions)} actions, {schedule.duration:.2f} s of recorded speech"]
    lines += [f"note: {note}" for note in timing.notes]
    lines += [f"audio:    {out / schedule.audio}", f"schedule: {out / 'schedule.json'}",
              f"tracks:   {out / 'tracks.json'}", f"coding:   {out / coding_name}"]
    return lines
