"""Playback: sound and clock are the real-time pipeline's transport
(``ruth_engine.live.transport``, the one ``ruth live`` plays through): play asks it for a
span of the loaded sound, stop interrupts it (the sound fades out over 30 ms). A QTimer
reads the transport's animation clock and moves the cursor, so the viewport (and the
footage) redraw from it.

With a sound output the clock's source is the time the sound has actually played; with
none (no sound device) it is the system clock.
"""

from __future__ import annotations

from PySide6.QtCore import QObject, Qt, QTimer, Signal

from ruth_engine.live.output import SoundThread
from ruth_engine.live.transport import Transport
from workbench.clock import AnimationClock
from workbench.qt.model import QtDocument

FRAME_INTERVAL_MS = 16  # about 60 redraws a second


class Playback(QObject):
    state = Signal(bool)  # playing

    def __init__(self, qdoc: QtDocument, transport: Transport,
                 parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.qdoc = qdoc
        self.transport = transport
        self.loop = False
        self._ticking = False
        self.timer = QTimer(self)
        self.timer.setTimerType(Qt.TimerType.PreciseTimer)
        self.timer.setInterval(FRAME_INTERVAL_MS)
        self.timer.timeout.connect(self.tick)
        qdoc.cursor.connect(self._cursor_moved)
        qdoc.loaded.connect(lambda _: self.stop())

    @property
    def clock(self) -> AnimationClock:
        return self.transport.clock

    @property
    def sound(self) -> SoundThread | None:
        return self.transport.sound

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

    def play_span(self, start: float, end: float) -> None:
        """From ``start`` to ``end`` seconds (clipped to the sound)."""
        doc = self.qdoc.document
        self._start(max(0.0, start), min(end, doc.duration))

    def toggle(self) -> None:
        if self.playing:
            self.stop()
        else:
            self.play()

    def stop(self) -> None:
        if not self.timer.isActive():
            return
        self._halt()
        self.tick()

    def close(self) -> None:
        self.stop()
        self.transport.close()

    def _start(self, start: float, end: float) -> None:
        loaded = self.qdoc.document.loaded
        if loaded is None or not end > start:
            return
        self.transport.play(loaded.samples, loaded.sample_rate_hz, start, end, self.loop)
        self.timer.start()
        self.state.emit(True)
        self.tick()

    def _halt(self) -> None:
        self.transport.interrupt()
        self.timer.stop()
        self.state.emit(False)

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
            self._halt()
