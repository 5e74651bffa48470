"""Waiting for the first load, and ``--screenshot``: draw the window once and save it."""

from __future__ import annotations

import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from PySide6.QtCore import QTimer
from PySide6.QtWidgets import QApplication

from workbench.qt.build import Workbench

FAILED = 2  # the file could not be loaded (bad input) or the picture not written
# zlib's fast end for PNG (Qt maps quality 80 to compression level 1): the window's picture
# in a third of the default level's time (0.2 s of a 1.5 s screenshot), 13 % larger.
PNG_QUALITY = 80


def when_loaded(wb: Workbench, then: Callable[[bool], None]) -> None:
    """Call ``then(ok)`` once the request in flight is answered (at once if none is)."""
    doc = wb.document
    if not doc.busy:
        QTimer.singleShot(0, lambda: then(doc.loaded is not None))
        return

    def answered(busy: bool) -> None:
        if not busy:
            doc.busy_changed.disconnect(answered)
            then(doc.loaded is not None)
    doc.busy_changed.connect(answered)


def place(wb: Workbench, at: float, select: Sequence[float] | None) -> None:
    if select:
        wb.document.set_selection((select[0], select[1]))
    wb.document.set_cursor(at)


def arrange_screenshot(wb: Workbench, out: Path, at: float, select: Sequence[float] | None,
                       timeout_s: float, done: Callable[[int], None]) -> None:
    """Once loaded: place the cursor, wait for the viewport's next frame, save the window
    to ``out`` and call ``done(0)``; ``done(2)`` if loading failed (bad input) or the file cannot be written, ``done(3)`` on
    timeout."""
    status: list[str] = []
    wb.qdoc.status.connect(status.append)
    QTimer.singleShot(int(timeout_s * 1000), lambda: _give_up(done, timeout_s))

    def loaded(ok: bool) -> None:
        if not ok:
            # A file that cannot even be read says so before this was wired: the window's
            # status bar has the reason then.
            reason = status[-1] if status else wb.window.statusBar().currentMessage()
            print(f"ruth-workbench: {reason or 'loading failed'}", file=sys.stderr)
            done(FAILED)
            return
        pitch = wb.window.timeline.pitch_tracker
        if pitch.pending:  # synthesised speech: its pitch track comes after the face
            QTimer.singleShot(20, lambda: loaded(True))
            return
        place(wb, at, select)
        viewport = wb.window.viewport
        armed = [True]

        def painted() -> None:
            if armed[0]:
                armed[0] = False
                QTimer.singleShot(0, save)
        viewport.painted.connect(painted)
        viewport.update()

    def save() -> None:
        # The spectrogram comes from a thread of its own, and what waited for the face
        # (the timeline's rows) is laid out once it is painted: both in the picture.
        if wb.window.timeline.spectrogram.pending or wb.window.after_face.waiting:
            QTimer.singleShot(10, save)
            return
        QApplication.processEvents()
        out.parent.mkdir(parents=True, exist_ok=True)
        if not wb.window.grab().save(str(out), None, PNG_QUALITY):
            print(f"ruth-workbench: cannot write {out}", file=sys.stderr)
            done(FAILED)
            return
        print(f"screenshot: {out}", flush=True)  # (a pipe: the benchmark times this line)
        done(0)
    when_loaded(wb, loaded)


def _give_up(done: Callable[[int], None], timeout_s: float) -> None:
    print(f"ruth-workbench: nothing loaded within {timeout_s:.0f} s", file=sys.stderr)
    done(3)

