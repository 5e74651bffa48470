"""One item of a design in all its unfinished conditions: the task a worker runs.

The speech is made once per item and voice (Festival for markup, the aligned recording
for a recording) and every condition reuses it, so conditions differ only in the face:
a channel that is ``off`` loses its actions, ``timing`` picks the rule-timed or the coded
actions, ``view`` the camera, ``output`` an mp4 video or the web page's folder (what
``ruth export web`` writes). Each stimulus is written whole or not at all (render_video
and write_folder build beside it and rename), then its state file records its checksum;
a run that finds the state file and the checksum matching skips the stimulus.

The checksum of a file is the SHA-256 of its bytes; of a folder (a web page), the SHA-256
of the lines ``sha256sum`` prints for its files in byte order of their paths, i.e.
``cd FOLDER && find . -type f -printf '%P\\n' | LC_ALL=C sort | xargs sha256sum | sha256sum``.
"""

from __future__ import annotations

import hashlib
import io
import json
import shutil
import tempfile
from dataclasses import asdict, dataclass, replace
from pathlib import Path

from ruth_engine.errors import RuthError
from ruth_engine.fileio import atomic_write_text
from ruth_engine.schedule.model import Schedule
from ruth_engine.stimuli.design import Condition, Item

STATE = ".ruth-stimuli"  # OUT/.ruth-stimuli/<item>/<condition>.json: one per finished video


@dataclass(frozen=True)
class Job:
    condition: Condition
    file: str  # relative to OUT: "<item>/<condition>.mp4"
    key: str  # the fingerprint of what the file depends on


@dataclass(frozen=True)
class ItemTask:
    item: Item
    out: Path  # absolute: workers run elsewhere
    jobs: tuple[Job, ...]
    size: tuple[int, int]
    fps: int


@dataclass(frozen=True)
class Rendered:
    item: str
    condition: str
    file: str
    duration_s: float
    sha256: str
    key: str


@dataclass(frozen=True)
class ItemResult:
    item: str
    rendered: tuple[Rendered, ...]  # what was finished, even where the item then failed
    error: str = ""


def state_path(out: Path, file: str) -> Path:
    return out / STATE / Path(file).with_suffix(".json")


def sha256_of(path: Path) -> str:
    """A file's SHA-256, or a folder's (the module's docstring says how)."""
    if path.is_dir():
        files = sorted((p.relative_to(path).as_posix() for p in path.rglob("*") if p.is_file()),
                       key=lambda name: name.encode("utf-8"))
        lines = "".join(f"{_file_sha256(path / name)}  {name}\n" for name in files)
        return hashlib.sha256(lines.encode("utf-8")).hexdigest()
    return _file_sha256(path)


def _file_sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def condition_schedule(schedule: Schedule, condition: Condition) -> Schedule:
    """The schedule whose actions drive the face in ``condition``."""
    timed = timed_schedule(schedule, condition.level("timing"))
    off = condition.channels_off
    return replace(timed, actions=tuple(a for a in timed.actions if a.channel not in off))


def timed_schedule(schedule: Schedule, mode: str) -> Schedule:
    """``rule``: the rules' prediction; ``coded``: the coder's actions (copy synthesis)."""
    from ruth_engine.schedule.coded import animated

    return animated(schedule, mode)


def render_item(task: ItemTask) -> ItemResult:
    """Render the task's videos; a RuthError or OSError ends the item, reported."""
    done: list[Rendered] = []
    try:
        _clear_leftovers(task)
        with tempfile.TemporaryDirectory(prefix="ruth-stimuli-") as tmp:
            speeches: dict[str, tuple[Schedule, Path]] = {}
            for job in task.jobs:
                voice = job.condition.level("voice")
                if voice not in speeches:
                    speeches[voice] = _speech(task.item, voice, Path(tmp))
                done.append(_render(task, job, *speeches[voice]))
    except (RuthError, OSError) as exc:
        return ItemResult(task.item.name, tuple(done), str(exc))
    return ItemResult(task.item.name, tuple(done))


def _clear_leftovers(task: ItemTask) -> None:
    """Parts left by a worker killed mid-stimulus (a killed process cannot clean up): a
    video's ``.NAME.part``, a web folder's ``.NAME.XXXX/`` (write_folder's)."""
    folder = task.out / task.item.name
    if folder.is_dir():
        for part in folder.glob(".*"):
            if part.is_dir() and not part.is_symlink():
                shutil.rmtree(part, ignore_errors=True)
            elif part.name.endswith(".part"):
                part.unlink(missing_ok=True)


def _speech(item: Item, voice: str, tmp: Path) -> tuple[Schedule, Path]:
    """The item's rule-timed schedule and its audio file, made once per voice."""
    import soundfile

    from ruth_engine.markup.reader import read_markup
    from ruth_engine.schedule.derive import derive_schedule
    from ruth_engine.speech.synthesize import synthesize

    if item.markup is not None:
        markup = read_markup(item.markup)
        speech = synthesize(markup, voice)
        audio = tmp / f"{item.name}-{voice}.wav"
        wav = io.BytesIO()
        soundfile.write(wav, speech.samples, speech.sample_rate_hz, format="WAV",
                        subtype="PCM_16")
        audio.write_bytes(wav.getvalue())
        return derive_schedule(markup, speech.utterance, audio.name, voice=speech.voice), audio
    from ruth_engine.align.command import aligned_files
    from ruth_engine.batch import read_annotation
    from ruth_engine.schedule.rules import default_rules

    assert item.audio is not None and item.coding is not None
    if item.has_coding:  # the coder's times kept, as ruth align --textgrid keeps them
        from ruth_engine.align.coding_files import coded_files

        files, schedule, _ = coded_files(item.audio, item.coding, default_rules(), tmp)
    else:
        markup, plain = read_annotation(item.coding)
        files, schedule, _ = aligned_files(item.audio, markup, plain, default_rules())
    audio = tmp / schedule.audio
    audio.write_bytes(files[schedule.audio])
    return schedule, audio


def _render(task: ItemTask, job: Job, schedule: Schedule, audio: Path) -> Rendered:
    target = task.out / job.file
    target.parent.mkdir(parents=True, exist_ok=True)
    face = condition_schedule(schedule, job.condition)
    if job.condition.level("output") == "web":
        duration = _write_web(task, job, face, audio, target)
    else:
        from ruth_engine.render.video import render_video

        duration = render_video(face, audio, target, size=task.size, fps=task.fps,
                                view=job.condition.level("view")).video_seconds
    rendered = Rendered(task.item.name, job.condition.name, job.file, round(duration, 3),
                        sha256_of(target), job.key)
    state = state_path(task.out, job.file)
    state.parent.mkdir(parents=True, exist_ok=True)
    atomic_write_text(state, json.dumps(asdict(rendered), indent=1) + "\n")
    return rendered


def _write_web(task: ItemTask, job: Job, face: Schedule, audio: Path, target: Path) -> float:
    """The web page's folder, as ``ruth export web`` writes it; its duration (the speech's,
    which the page plays). Its settings name the condition, never a path or a time, so
    the same design gives the same bytes."""
    from ruth_engine.export.command import export_schedule
    from ruth_engine.export.web import write_folder

    settings = {"fps": float(task.fps), "animate": job.condition.level("timing"),
                "item": task.item.name, "condition": job.condition.name}
    write_folder(target, export_schedule(face, "web", target.name, audio, fps=task.fps,
                                         settings=settings))
    return face.duration


def stimuli_worker_check(voices: tuple[str, ...], paths: tuple[str, ...], web: bool) -> str:
    """What a worker needs for a design: ``worker_can_run``, and three.js for web pages."""
    from ruth_engine.executor import worker_can_run

    if web:
        from ruth_engine.export.web import three_dir

        try:
            three_dir()
        except RuthError as exc:
            return str(exc)
    return worker_can_run(voices, paths)
