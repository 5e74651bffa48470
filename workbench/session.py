"""Opening files and asking for speech: the document's commands to the loader (Qt-free)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

from ruth_engine.errors import RuthError
from ruth_engine.markup.reader import read_markup
from workbench.document import Document
from workbench.loader import Job, Request
from workbench.sources import Synthesiser, schedule_file_job, synthesis_job

Submit = Callable[[Request], None]


def bundled_example() -> Path:
    """examples/figure6.ruth of the source tree (the workbench is installed editable)."""
    return Path(__file__).resolve().parent.parent / "examples" / "figure6.ruth"


class Session:
    def __init__(self, document: Document, submit: Submit, synthesiser: Synthesiser) -> None:
        self.document = document
        self._submit = submit
        self.synthesiser = synthesiser

    def open(self, path: Path) -> int | None:
        """Start loading ``path`` (markup, or a schedule .json beside its audio); the
        request id, or None when the file could not even be read (said on the status)."""
        doc = self.document
        if path.suffix.lower() == ".json":
            doc.set_markup(None, path)
            return self._request(schedule_file_job(path), f"Loading {path.name}")
        try:
            markup = read_markup(path)
        except (OSError, RuthError) as exc:
            doc.status_changed.emit(f"Cannot open {path}: {exc}")
            return None
        doc.set_markup(markup, path)
        return self.resynthesise()

    def resynthesise(self) -> int | None:
        """Synthesise the document's markup again; the last result stays until then."""
        markup = self.document.markup
        if markup is None:
            return None
        voice = getattr(self.synthesiser, "voice", "")
        return self._request(synthesis_job(markup, self.synthesiser),
                             f"Synthesising with Festival {voice}".rstrip())

    def _request(self, job: Job, what: str) -> int:
        request_id = self.document.new_request()
        self.document.status_changed.emit(f"{what}…")
        self._submit(Request(request_id, job))
        return request_id
