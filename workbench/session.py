"""Opening files and asking for speech: the document's commands to the loader (Qt-free)."""

from __future__ import annotations

from collections.abc import Callable
from importlib import resources
from pathlib import Path

from ruth_engine.errors import RuthError
from ruth_engine.markup.model import Markup
from ruth_engine.markup.reader import read_markup
from ruth_engine.speech.voices import VOICES
from workbench.alignchoice import AlignChoice, alignment_choice
from workbench.docfile import RECORDING, Media, Setting
from workbench.document import Document
from workbench.events import Event
from workbench.loader import Job, Request, run_job
from workbench.recording import Aligner, RecordingSource
from workbench.sources import Synthesiser, schedule_file_job, synthesis_job

Submit = Callable[[Request], None]


def bundled_example() -> Path:
    """examples/figure6.ruth, shipped in the package as ruth_engine/data/examples."""
    return Path(str(resources.files("ruth_engine").joinpath("data", "examples", "figure6.ruth")))


class Session:
    def __init__(self, document: Document, submit: Submit, synthesiser: Synthesiser) -> None:
        self.document = document
        self._submit = submit
        self.synthesiser = synthesiser
        # What the speech comes from (Festival, or a recording): workbench/files.py
        voice = getattr(synthesiser, "voice", None)
        self.media = Media(voice=voice) if voice in VOICES else Media()
        self.recording: RecordingSource | None = None
        self.aligner: Aligner | None = None  # None: the engine's align_markup
        self.settings: dict[str, Setting] = {}
        self.opened: Event[Path] = Event()  # after a file was opened (autosave, recovery)
        self.media_changed: Event[Media] = Event()

    def open(self, path: Path) -> int | None:
        """Start loading ``path`` (markup, or a schedule .json beside its audio); the
        request id, or None when the file could not even be read (said on the status)."""
        from workbench.files import open_path

        if path.suffix.lower() not in (".json", ".ruth"):
            return open_path(self, path)
        if path.suffix.lower() == ".json":
            from workbench.files import open_recorded_schedule

            opened = open_recorded_schedule(self, path)
            if opened is not None:
                return opened
        self.set_media(Media(voice=self.media.voice), None)
        doc = self.document
        if path.suffix.lower() == ".json":
            self.settings = {}  # a new document: none of the last one's settings
            doc.set_markup(None, path)
            self.opened.emit(path)
            return self._request(schedule_file_job(path), f"Loading {path.name}")
        try:
            markup = read_markup(path)
        except (OSError, RuthError) as exc:
            from workbench.files import cannot_open

            doc.status_changed.emit(cannot_open(path, exc))
            return None
        self.settings = {}
        doc.set_markup(markup, path)
        self.opened.emit(path)
        return self.resynthesise()

    def resynthesise(self, markup: Markup | None = None) -> int | None:
        """Synthesise the document's markup (or ``markup``) again, or time it on the
        recording in recording mode; the last result stays until then."""
        # (a QAction's triggered(bool) may arrive here as ``markup``)
        markup = markup if isinstance(markup, Markup) else self.document.markup
        if markup is None:
            return None
        doc = self.document
        if markup is doc.markup and doc.tiers is not None and not doc.markup_valid:
            problems = [p for p in doc.problems if not p.is_note]
            if problems:  # the speech source would refuse it: nothing to ask for
                doc.status_changed.emit(f"{len(problems)} problem(s) in the annotation: "
                                        f"nothing is spoken ({problems[0].message})")
                return None
        if self.media.mode == RECORDING and self.recording is not None:
            doc = self.document
            self.recording.use(self.align_choice())
            coded = doc.tiers if doc.coded else None
            job = self.recording.job(markup, coded=coded)
            if self.recording.quick(markup, coded=coded):
                return self._now(job)  # a relabel: milliseconds, shown in the next frame
            return self._request(job, f"Timing the markup on {self.recording.path.name}")
        voice = getattr(self.synthesiser, "voice", "")
        return self._request(synthesis_job(markup, self.synthesiser),
                             f"Synthesising with Festival {voice}".rstrip())

    def align_choice(self) -> AlignChoice:
        """How recording mode aligns: the document's settings, else its template's."""
        return alignment_choice(self.settings, self.document.template)

    def _request(self, job: Job, what: str) -> int:
        request_id = self.document.new_request()
        self.document.status_changed.emit(f"{what}…")
        self._submit(Request(request_id, job))
        return request_id

    def _now(self, job: Job) -> int:
        """Run a job that only derives a schedule again on this thread and take its reply
        at once: the window's next frame has the new face (no frame waits for the loader
        thread's reply, and no frame shows the edit without it)."""
        request_id = self.document.new_request()
        self.document.accept(run_job(Request(request_id, job)))
        return request_id

    def set_media(self, media: Media, recording: RecordingSource | None) -> None:
        """Where the speech comes from from now on (no request is made)."""
        self.media, self.recording = media, recording
        self.document.set_keep_times(media.mode == RECORDING and recording is not None)
        set_voice = getattr(self.synthesiser, "set_voice", None)
        if callable(set_voice):
            set_voice(media.voice)
        self.media_changed.emit(media)
