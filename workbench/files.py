"""Opening, saving, importing and exporting: the File menu's commands (Qt-free).

Every reader and writer is the engine's (markup, TextGrid, EAF, schedule JSON); the
workbench document is ``workbench/docfile.py``. Errors are the engine's ``RuthError``s
(or ``OSError``), with the file named; the Qt layer shows them on the status bar.
"""

from __future__ import annotations

import io
import os
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

from ruth_engine.errors import RuthError
from ruth_engine.fileio import atomic_write_bytes, atomic_write_text
from ruth_engine.markup.model import Attribute, Markup
from ruth_engine.markup.validate import check_markup
from ruth_engine.markup.writer import format_markup
from ruth_engine.tiers.model import TierSet
from workbench.docfile import (FESTIVAL, MODES, RECORDING, SUFFIX, Media, WorkbenchFile,
                               load_document, save_document)
from ruth_engine.batch import AUDIO_SUFFIXES
from workbench.recording import RecordingSource, is_recording, read_transcript, transcript_beside

if TYPE_CHECKING:
    from workbench.session import Session

ANNOTATION_KINDS = (".ruth", ".textgrid", ".eaf", ".txt")
EXPORT_KINDS = (".ruth", ".textgrid", ".eaf", ".json")
OPENABLE = (SUFFIX, ".ruth", ".json", ".textgrid", ".eaf") + AUDIO_SUFFIXES


class NothingToExport(RuthError):
    pass


def cannot_open(path: Path, exc: Exception) -> str:
    """"Cannot open FILE: why", the file named once (most errors start with it already)."""
    text = str(exc)
    return f"Cannot open {text}" if text.startswith(str(path)) else f"Cannot open {path}: {text}"


def open_path(session: Session, path: Path) -> int | None:
    """Open any kind the workbench reads (OPENABLE); the request id, or None when the file
    could not be read (said on the status bar; the document on screen stays)."""
    suffix = path.suffix.lower()
    try:
        if suffix == SUFFIX:
            return open_document(session, load_document(path), path)
        if suffix in (".textgrid", ".eaf"):
            return _open_annotation(session, path)
        if is_recording(path):
            transcript = transcript_beside(path)
            if transcript is None and (recovered := _untitled_recovery(path)) is not None:
                return open_document(session, recovered, path)  # offered, and taken at once
            if transcript is None:
                raise RuthError(f"no transcript beside it ({path.stem}.ruth, .eaf, .TextGrid "
                                "or .txt): use File ▸ Open recording… to type one")
            markup, plain = read_transcript(transcript)
            session.settings = {}  # a new document: none of the last one's settings
            return open_recording(session, path, markup, plain)
    except (OSError, RuthError) as exc:
        session.document.status_changed.emit(cannot_open(path, exc))
        return None
    session.document.status_changed.emit(
        f"Cannot open {path}: expected a file ending in {', '.join(OPENABLE)}")
    return None


def open_recorded_schedule(session: Session, path: Path) -> int | None:
    """A schedule of recorded speech (``ruth align`` writes one: no Festival voice) beside
    the recording it names: opened in recording mode on that recording, its words, syllables,
    phones and annotations as the coding, their times kept (not aligned again). None where
    the schedule is not one (Festival's speech, its recording missing, unreadable): the
    caller opens it as a saved schedule of Festival's speech."""
    from ruth_engine.schedule.io import load_schedule
    from ruth_engine.tiers.convert import schedule_to_tiers, tiers_to_markup
    from workbench.validation import FIT_ATTRIBUTE

    try:
        schedule = load_schedule(path)
    except (OSError, RuthError):
        return None
    audio = path.parent / schedule.audio if schedule.audio else None
    if schedule.voice is not None or audio is None or not audio.is_file() or not is_recording(audio):
        return None
    tiers = schedule_to_tiers(schedule)
    markup = tiers_to_markup(tiers)
    # the fit check's marks (`ruth align --force`, or a doubt) stay on their words
    words = tuple(replace(w, attributes=w.attributes + (Attribute(FIT_ATTRIBUTE, note),))
                  if (note := timed.attr(FIT_ATTRIBUTE)) and w.get(FIT_ATTRIBUTE) is None else w
                  for w, timed in zip(markup.words, schedule.words))
    session.settings = {}  # a new document: none of the last one's settings
    return open_recording(session, audio, replace(markup, words=words), False, path, coded=tiers)


def _untitled_recovery(audio: Path) -> WorkbenchFile | None:
    """The autosaved coding of a recording that has no transcript beside it (its
    annotation was typed), if one can be read (one that cannot is reported on opening)."""
    from workbench.autosave import pending_recovery, read_recovery, set_aside

    pending = pending_recovery(audio)
    if pending is None:
        return None
    try:
        return read_recovery(pending)
    except (OSError, RuthError) as exc:
        kept = set_aside(pending)
        raise RuthError(f"its autosaved coding cannot be read ({exc}); it is kept as {kept}; "
                        "and there is no transcript beside it: use File ▸ Open recording… "
                        "to type one") from exc


def _open_annotation(session: Session, path: Path) -> int | None:
    """A TextGrid or EAF: its tiers as coded (every time and tier kept), beside the
    recording it names (an EAF's media descriptor) or has the name of; else spoken by
    Festival."""
    tiers, markup = read_coded(path, session, fresh=True)
    audio, video = linked_media(path, tiers)
    if audio is None:
        audio = recording_beside(path)
    if audio is not None:
        opened = open_recording(session, audio, markup, False, path, coded=tiers)
        if video is not None:
            set_footage(session, video)
        return opened
    session.set_media(Media(voice=session.media.voice), None)
    session.document.set_coded_tiers(tiers, path, base=markup)
    if video is not None:
        set_footage(session, video)
    session.opened.emit(path)
    return session.resynthesise()


# The name the coder's file gave its words tier where it was not ``words`` (``word``,
# ``ortho``, ...): the window works on ``words``, every TextGrid and EAF written gets the
# coder's name back (a document setting, so .ruthwb keeps it too).
WORDS_NAME_SETTING = "words_tier_name"


def read_coded(path: Path, session: Session | None = None,
               fresh: bool = False) -> tuple[TierSet, Markup]:
    """A TextGrid's or EAF's tiers, as they are (the words tier named ``words`` in the
    window; ``session`` remembers the coder's own name for it: in settings of their own
    when ``fresh``, a new document), and the markup RUTH reads from them."""
    from ruth_engine.tiers.convert import tiers_to_markup, words_tier
    from ruth_engine.tiers.eaf import load_eaf
    from ruth_engine.tiers.textgrid import load_textgrid

    tiers = load_eaf(path) if path.suffix.lower() == ".eaf" else load_textgrid(path)
    words = words_tier(tiers)
    own = words.name if words.name != "words" and tiers.get("words") is None else None
    if own is not None:
        tiers = renamed_tier(tiers, own, "words")
    if session is not None:
        if fresh:
            session.settings = {}
        if own is None:
            session.settings.pop(WORDS_NAME_SETTING, None)
        else:
            session.settings[WORDS_NAME_SETTING] = own
    return tiers, tiers_to_markup(tiers)


def renamed_tier(tiers: TierSet, old: str, new: str) -> TierSet:
    from ruth_engine.tiers.model import IntervalTier, PointTier

    def renamed(tier: IntervalTier | PointTier) -> IntervalTier | PointTier:
        if tier.name != old:
            return tier
        return IntervalTier(new, tier.items) if isinstance(tier, IntervalTier) \
            else PointTier(new, tier.items)
    return replace(tiers, tiers=tuple(renamed(t) for t in tiers.tiers))


def with_coders_names(session: Session, tiers: TierSet) -> TierSet:
    """The tiers to write, the words tier under the name the coder's file gave it."""
    own = session.settings.get(WORDS_NAME_SETTING)
    if isinstance(own, str) and own and tiers.get("words") is not None \
            and tiers.get(own) is None:
        return renamed_tier(tiers, "words", own)
    return tiers


def linked_media(path: Path, tiers: TierSet) -> tuple[Path | None, Path | None]:
    """The recording and the video an EAF links (its media descriptors), where they exist
    (a video with no audio linked: the video is the recording too)."""
    from ruth_engine.tiers.elan import linked_media as eaf_media

    if path.suffix.lower() != ".eaf":
        return None, None
    media = eaf_media(tiers.elan, path)
    audio = media.audio if media.audio is not None else media.video
    return audio, media.video


def recording_beside(annotation: Path) -> Path | None:
    for candidate in sorted(annotation.parent.glob(annotation.stem + ".*")):
        if is_recording(candidate):
            return candidate
    return None


def open_recording(session: Session, audio: Path, markup: Markup, plain: bool = False,
                   path: Path | None = None, coded: TierSet | None = None) -> int:
    """Align ``markup`` with the recording ``audio`` (off the GUI thread) and show it;
    ``plain``: a bare transcript, phrased by its punctuation and pauses; ``coded``: the
    coder's tiers, whose times are kept (the aligner only fills in what they lack)."""
    source = RecordingSource(audio.resolve(), session.aligner)
    session.set_media(Media(RECORDING, session.media.voice, source.path), source)
    if coded is not None:
        session.document.set_coded_tiers(coded, path or audio, base=markup)
    else:
        session.document.set_markup(markup, path or audio)
    session.opened.emit(path or audio)
    source.use(session.align_choice())
    return session._request(source.job(markup, plain, coded), f"Aligning {audio.name}")


def attach_recording(session: Session, audio: Path) -> int | None:
    """Time the document's annotations on a recording of them (recording mode)."""
    if session.document.markup is None:
        session.document.status_changed.emit("Nothing to align: open or import markup first")
        return None
    source = RecordingSource(audio.resolve(), session.aligner)
    session.set_media(replace(session.media, mode=RECORDING, recording=source.path), source)
    source.use(session.align_choice())
    return session._request(source.job(session.document.markup), f"Aligning {audio.name}")


def set_mode(session: Session, mode: str) -> int | None:
    """Festival or the recording, on the same annotations."""
    if mode not in MODES:
        raise ValueError(f"mode {mode!r}: expected one of {', '.join(MODES)}")
    if mode == RECORDING and session.recording is None:
        session.document.status_changed.emit(
            "No recording to compare with: File ▸ Attach recording… first")
        session.media_changed.emit(session.media)  # the toolbar goes back
        return None
    if mode == session.media.mode:
        return None
    session.set_media(replace(session.media, mode=mode), session.recording)
    return session.resynthesise()


def open_document(session: Session, doc: WorkbenchFile, path: Path | None,
                  announce: bool = True) -> int | None:
    """Show a workbench document (``announce``: tell the listeners a file was opened)."""
    recording = doc.media.recording
    source = RecordingSource(recording, session.aligner) if recording is not None else None
    session.set_media(doc.media, source)
    session.settings = dict(doc.settings)
    if doc.tiers is not None and doc.coded:
        session.document.set_coded_tiers(doc.tiers, path, base=doc.markup)
    elif doc.tiers is not None:
        session.document.set_tiers(doc.tiers, path, base=doc.markup)
    else:
        session.document.set_markup(doc.markup, path)
    if announce and path is not None:
        session.opened.emit(path)
    return session.resynthesise(doc.markup)  # the speech of these very annotations


def snapshot(session: Session, recovery_of: Path | None = None) -> WorkbenchFile | None:
    markup = session.document.markup
    if markup is None:
        return None
    tiers, coded = session.document.record_tiers()
    return WorkbenchFile(markup, session.media, dict(session.settings), recovery_of, tiers,
                         coded)


def save(session: Session, path: Path) -> None:
    doc = snapshot(session)
    if doc is None:
        raise NothingToExport(f"{path}: nothing to save (no annotations are open)")
    save_document(doc, path)
    session.document.path = path


def import_annotation(session: Session, path: Path) -> int | None:
    """Replace the annotations by those of a markup, TextGrid, EAF or .txt file; the
    speech source stays (a recording is aligned again only if the words differ). A
    TextGrid's or EAF's tiers come in as coded: their times and their own tiers kept."""
    if path.suffix.lower() in (".textgrid", ".eaf"):
        tiers, markup = read_coded(path, session)
        if session.recording is not None:
            session.recording.take_coding()  # its words are the coder's, as if opened
        session.document.set_coded_tiers(tiers, base=markup)
        session.document.status_changed.emit(f"Imported {path.name}: {len(tiers.tiers)} tiers, "
                                             "their times kept")
        return session.resynthesise(markup)
    markup, plain = read_transcript(path)
    if session.media.mode == RECORDING and session.recording is not None:
        session.document.set_markup(markup)
        return session._request(session.recording.job(markup, plain),
                                f"Timing {path.name} on {session.recording.path.name}")
    session.document.set_markup(markup)
    return session.resynthesise(markup)


def export(session: Session, path: Path) -> list[str]:
    """Write the annotations as markup, TextGrid, EAF or schedule JSON (by the suffix);
    the warnings (what the format loses)."""
    from ruth_engine.tiers.commands import LOST_EAF_MS, LOST_TO_MARKUP, format_of

    kind = format_of(path)
    doc = session.document
    if kind == "markup":
        if doc.markup is None:
            raise NothingToExport(f"{path}: no annotations to export")
        atomic_write_text(path, format_markup(doc.markup))
        return [LOST_TO_MARKUP] + [f"the markup breaks a rule of the paper: {p.message}"
                                   for p in check_markup(doc.markup)]
    if doc.loaded is None and not (kind in ("textgrid", "eaf") and doc.tiers is not None):
        raise NothingToExport(f"{path}: nothing is loaded yet (wait for the speech)")
    if kind == "schedule":
        if doc.speech_problems:  # the speech on screen is not of the annotation shown
            raise NothingToExport(f"{path}: the speech source refused the annotation "
                                  f"({doc.speech_problems[0].message}); the schedule would "
                                  "not say what the tiers say")
        _export_schedule(session, path)
        return []
    _export_tiers(session, path, kind)
    return [LOST_EAF_MS] if kind == "eaf" else []


def _export_tiers(session: Session, path: Path, kind: str) -> None:
    from ruth_engine.tiers.commands import coding_vocabularies
    from ruth_engine.tiers.convert import schedule_to_tiers
    from ruth_engine.tiers.eaf import save_eaf
    from ruth_engine.tiers.textgrid import save_textgrid

    from ruth_engine.tiers.keep import coded_export

    loaded = session.document.loaded
    coded, _ = session.document.record_tiers()
    # the document's tiers as they are (coded times, foreign tiers), phones and breaks from
    # the speech only where the coding has none (and there is speech)
    if coded is not None:
        tiers = coded_export(coded, loaded.schedule if loaded else None,
                             loaded.markup if loaded else None)
    else:
        assert loaded is not None
        tiers = schedule_to_tiers(loaded.schedule, loaded.markup)
    tiers = with_coders_names(session, tiers)
    if kind == "textgrid":
        save_textgrid(tiers, path)
    else:
        media = session.media
        save_eaf(tiers, path, media=media.recording, video=shown_footage(media),
                 vocabularies=coding_vocabularies(tiers))


def _export_schedule(session: Session, path: Path) -> None:
    """The schedule; its audio the recording (relative), or the speech written beside."""
    import soundfile

    from ruth_engine.schedule.io import save_schedule

    loaded = session.document.loaded
    assert loaded is not None
    recording = session.media.recording
    if session.media.mode == RECORDING and recording is not None:
        audio = os.path.relpath(recording, path.resolve().parent).replace(os.sep, "/")
    else:
        wav = path.with_suffix(".wav")
        data = io.BytesIO()
        soundfile.write(data, loaded.samples, loaded.sample_rate_hz, format="WAV",
                        subtype="PCM_16")
        atomic_write_bytes(wav, data.getvalue())
        audio = wav.name
    coded = session.document.coded_schedule() or loaded.schedule  # coded actions beside
    save_schedule(replace(coded, audio=audio), path)


def with_attribute(markup: Markup, index: int, name: str, value: str | None) -> Markup:
    """``markup`` with word ``index``'s attribute ``name`` set to ``value`` (None: removed)."""
    word = markup.words[index]
    kept = tuple(a for a in word.attributes if a.name != name)
    attributes = kept if value is None else kept + (Attribute(name, value),)
    words = markup.words[:index] + (replace(word, attributes=attributes),) + markup.words[index + 1:]
    return replace(markup, words=words)


__all__ = ["FESTIVAL", "RECORDING", "open_path", "open_recording", "attach_recording",
           "set_mode", "open_document", "snapshot", "save", "import_annotation", "export",
           "with_attribute", "ANNOTATION_KINDS", "EXPORT_KINDS", "OPENABLE"]


VIDEO_SUFFIXES = frozenset({".mp4", ".mov", ".mkv", ".webm", ".avi", ".m4v"})


def set_footage(session: Session, footage: Path | None, offset: float | None = None) -> None:
    """Show ``footage`` (the video of the recording being coded) beside the viewport,
    ``offset`` seconds into it at document time 0 (kept when None); saved with the document."""
    media = session.media
    session.set_media(replace(media, footage=None if footage is None else footage.resolve(),
                              footage_offset_s=media.footage_offset_s if offset is None
                              else offset), session.recording)


def shown_footage(media: Media) -> Path | None:
    """The footage to show: the one set, else the recording itself when it is a video."""
    if media.footage is not None:
        return media.footage
    recording = media.recording
    return recording if recording is not None and recording.suffix.lower() in VIDEO_SUFFIXES \
        else None
