"""Playback: the animation clock drives the cursor (and so the viewport) from a QTimer.

No audio output yet: the clock runs on the system clock, as it will with no audio device.
"""

from __future__ import annotations

from PySide6.QtCore import QObject, Qt, QTimer, Signal

from workbench.clock import AnimationClock
from workbench.qt.model import QtDocument

FRAME_INTERVAL_MS = 16  # about 60 redraws a second


class Playback(QObject):
    state = Signal(bool)  # playing

    def __init__(self, qdoc: QtDocument, clock: AnimationClock,
                 parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.qdoc = qdoc
        self.clock = clock
        self.loop = False
        self._ticking = False
        self.timer = QTimer(self)
        self.timer.setTimerType(Qt.TimerType.PreciseTimer)
        self.timer.setInterval(FRAME_INTERVAL_MS)
        self.timer.timeout.connect(self.tick)
        qdoc.cursor.connect(self._cursor_moved)
        qdoc.loaded.connect(lambda _: self.stop())

    @property
    def playing(self) -> bool:
        return self.timer.isActive()

    def play(self) -> None:
        """From the cursor to the end (from the start when the cursor is at the end)."""
        doc = self.qdoc.document
        start = doc.cursor if doc.cursor < doc.duration - 1e-3 else 0.0
        self._start(start, doc.duration)

    def play_selection(self) -> None:
        """The selection, or everything when there is none."""
        doc = self.qdoc.document
        start, end = doc.selection or (0.0, doc.duration)
        self._start(start, end)

    def toggle(self) -> None:
        if self.playing:
            self.stop()
        else:
            self.play()

    def stop(self) -> None:
        if not self.timer.isActive():
            return
        self.clock.stop()
        self.timer.stop()
        self.tick()
        self.state.emit(False)

    def _start(self, start: float, end: float) -> None:
        if self.qdoc.document.loaded is None or not end > start:
            return
        self.clock.play(start, end, self.loop)
        self.timer.start()
        self.state.emit(True)
        self.tick()

    def tick(self) -> None:
        t = self.clock.now()
        self._ticking = True
        try:
            self.qdoc.document.set_cursor(t)
        finally:
            self._ticking = False
        if not self.clock.playing and self.timer.isActive():
            self.timer.stop()
            self.state.emit(False)

    def _cursor_moved(self, _: float) -> None:
        if self.timer.isActive() and not self._ticking:  # the user took the cursor: stop
            self.clock.stop()
            self.timer.stop()
            self.state.emit(False)
