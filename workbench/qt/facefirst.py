"""The face first: views whose re-layout can wait (the timeline's rows, its waveform and
spectrogram) wait while the viewport has a new face on its way, and are laid out once it is
painted. When an edit's speech lands, the GUI thread is then free when the display
process's frame arrives, and the first frame after the edit shows the new face a frame
after the reply, not after every row is drawn again (issue 14, "Edits").

While a request for speech is in flight (``busy``) the edited rows wait for its reply too,
so that the loader thread reading Festival's answer does not wait for the GIL behind them.
Work waits at most ``MAX_WAIT_MS`` (a display that failed or is slow holds nothing up);
work asked for again under the same key while it waits replaces the earlier (only the
latest re-layout is done). Work for when no face is on its way runs at once, after any that
waits, in the order asked.
"""

from __future__ import annotations

from collections.abc import Callable

import shiboken6
from PySide6.QtCore import QObject, QTimer

MAX_WAIT_MS = 250

# (key, work, wait): do ``work`` now, or after the new face is painted (AfterFace.call)
Later = Callable[[str, Callable[[], None], bool], None]


def at_once(_key: str, work: Callable[[], None], _wait: bool) -> None:
    """A ``Later`` that waits for nothing (a view without a window's AfterFace)."""
    work()


class AfterFace(QObject):
    """``viewport``: has ``painted`` and, where its frames come later than asked for (the
    display process's), ``face_on_its_way``; without it nothing waits."""

    def __init__(self, viewport: object, parent: QObject | None = None,
                 busy: Callable[[], bool] = lambda: False) -> None:
        super().__init__(parent)
        self._viewport = viewport
        self._busy = busy
        self._pending: dict[str, Callable[[], None]] = {}
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(MAX_WAIT_MS)
        self._timer.timeout.connect(self.run_pending)
        painted = getattr(viewport, "painted", None)
        if painted is not None:
            painted.connect(self._painted)

    @property
    def waiting(self) -> bool:
        """Whether work is held back for the face."""
        return bool(self._pending)

    def _alive(self) -> bool:
        # A signal of the document (which outlives its window) can still reach this after
        # the window, and with it this object's timer, was deleted.
        return shiboken6.isValid(self) and shiboken6.isValid(self._timer)

    def _face_on_its_way(self) -> bool:
        return bool(getattr(self._viewport, "face_on_its_way", False))

    def _holding(self) -> bool:
        # While speech is asked for, the GUI thread stays free for its reply (Festival's
        # answer is read on the loader thread, which needs the GIL): the edited row is
        # drawn with the new face.
        return self._face_on_its_way() or self._busy()

    def busy_changed(self, busy: bool) -> None:
        """The request ended (taken, refused or made stale): what waited for it, and for no
        face, is done now."""
        if not busy and self._pending and not self._face_on_its_way():
            self.run_pending()

    def call(self, key: str, work: Callable[[], None], wait: bool = True) -> None:
        """Do ``work`` once the face on its way is painted, or now if none is or ``wait``
        is False (then the work that waits first)."""
        if not self._alive():  # the window went, and the views the work is for with it
            return
        if wait and self._holding():
            self._pending.pop(key, None)  # the latest goes last, as asked
            self._pending[key] = work
            if not self._timer.isActive():
                self._timer.start()
            return
        self._pending.pop(key, None)  # superseded by this
        self.run_pending()
        work()

    def _painted(self) -> None:
        if self._pending and not self._holding():
            # after this paint has reached the screen: the frame is not held by the work
            QTimer.singleShot(0, self, self.run_pending)

    def run_pending(self) -> None:
        """Do the work held back, now (also what a view that must be current calls)."""
        if not self._alive():
            self._pending.clear()
            return
        self._timer.stop()
        pending, self._pending = self._pending, {}
        for work in pending.values():
            work()
