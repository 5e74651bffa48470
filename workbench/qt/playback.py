"""Playback: the editing window is one more client of the real-time pipeline that ``ruth
live`` runs (``ruth_engine.live.engine.LiveRuth``: its queue, display thread, sound thread
and animation clock). Play hands it a span of the document (its sound and its current
schedule) with ``play_span``; stop is its ``interrupt`` (the sound fades out over 30 ms).
A QTimer reads the pipeline's animation clock and moves the cursor, so the viewport (and
the footage) redraw from it.

With a sound output the clock's source is the time the sound has actually played; with
none (no sound device) it is the system clock.
"""

from __future__ import annotations

from PySide6.QtCore import QObject, Qt, QTimer, Signal

from ruth_engine.live.engine import LiveRuth, PlaySpan
from ruth_engine.live.output import SoundThread
from ruth_engine.live.prepare import prepared_of
from ruth_engine.live.transport import Transport
from ruth_engine.live.clock import AnimationClock
from workbench.qt.model import QtDocument

FRAME_INTERVAL_MS = 16  # about 60 redraws a second


class Playback(QObject):
    state = Signal(bool)  # playing

    def __init__(self, qdoc: QtDocument, live: LiveRuth,
                 parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.qdoc = qdoc
        self.live = live
        self.loop = False
        self._ticking = False
        self.timer = QTimer(self)
        self.timer.setTimerType(Qt.TimerType.PreciseTimer)
        self.timer.setInterval(FRAME_INTERVAL_MS)
        self.timer.timeout.connect(self.tick)
        qdoc.cursor.connect(self._cursor_moved)
        qdoc.loaded.connect(lambda _: self.stop())

    @property
    def transport(self) -> Transport:
        return self.live.transport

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
        self.live.close()

    def _start(self, start: float, end: float) -> None:
        doc = self.qdoc.document
        loaded = doc.loaded
        if loaded is None or not end > start:
            return
        schedule = doc.driven_schedule() or loaded.schedule  # as edited, or as coded
        prepared = prepared_of(schedule, loaded.samples, loaded.sample_rate_hz, loaded.markup)
        # the window draws the face at its own cursor: the pipeline keeps the clock only
        self.live.play_span(PlaySpan(prepared, start, end, self.loop, own_face=True))
        self.timer.start()
        self.state.emit(True)
        self.tick()

    def _halt(self) -> None:
        self.live.interrupt()  # the clock stops at once; the sound fades out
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
