"""Exporting the viewport as video with a progress dialog that can be cancelled.

The export (``workbench.export``) runs on a thread of its own: it renders through a
standalone EGL context, which must never be current on the GUI thread beside the
QOpenGLWidget. Progress comes back to the GUI thread as queued signals.
"""

from __future__ import annotations

import threading
from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtCore import QObject, Qt, Signal
from PySide6.QtWidgets import QProgressDialog, QWidget

from ruth_engine.errors import RuthError
from workbench.document import Loaded

if TYPE_CHECKING:  # workbench.export imports PyAV and moderngl: only when a video is made
    from workbench.export import ExportJob


class VideoExport(QObject):
    """One export: ``start`` it; ``finished`` carries (ok, message) on the GUI thread."""

    progressed = Signal(int, int)  # frames done, frames in all
    finished = Signal(bool, str)

    def __init__(self, job: ExportJob, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.job = job
        self.frames_done = 0
        self._cancel = threading.Event()
        self._thread = threading.Thread(target=self._run, name="RUTH video export", daemon=True)
        self.dialog = QProgressDialog(f"Exporting {job.out_path.name}…", "Cancel", 0, 100, parent)
        self.dialog.setWindowTitle("Export video")
        self.dialog.setWindowModality(Qt.WindowModality.WindowModal)
        self.dialog.setMinimumDuration(0)
        self.dialog.setAutoClose(False)
        self.dialog.setAutoReset(False)
        self.dialog.canceled.connect(self.cancel)
        self.progressed.connect(self._show_progress)
        self.finished.connect(self._done)

    def start(self) -> None:
        self.dialog.setValue(0)
        self.dialog.show()
        self._thread.start()

    def cancel(self) -> None:
        self._cancel.set()

    def wait(self, timeout: float | None = None) -> bool:
        self._thread.join(timeout)
        return not self._thread.is_alive()

    def _run(self) -> None:
        from workbench.export import ExportCancelled, export_video

        try:
            info = export_video(self.job, self.progressed.emit, self._cancel.is_set)
        except ExportCancelled:
            self.finished.emit(False, "export cancelled; no file written")
        except RuthError as exc:
            self.finished.emit(False, f"export failed: {exc}")
        else:
            self.finished.emit(True, f"exported {info.frames} frames ({info.video_seconds:.2f} s) "
                                     f"to {info.path}")

    def _show_progress(self, done: int, total: int) -> None:
        self.frames_done = done
        self.dialog.setMaximum(total)
        self.dialog.setValue(done)

    def _done(self, ok: bool, message: str) -> None:
        self.dialog.close()


def export_document(parent: QWidget, loaded: Loaded | None, path: Path, footage: Path | None,
                    footage_offset: float) -> VideoExport | None:
    """Start exporting ``loaded`` to ``path``, beside ``footage`` when given; None when
    nothing is loaded."""
    if loaded is None:
        return None
    from workbench.export import ExportJob

    job = ExportJob(loaded.schedule, loaded.samples, loaded.sample_rate_hz, path,
                    footage=footage, footage_offset=footage_offset)
    export = VideoExport(job, parent)
    export.start()
    return export
