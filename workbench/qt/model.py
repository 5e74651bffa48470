"""Qt adapters: the document's events as Qt signals, loader replies onto the GUI thread, and
Festival mode's throttle on edits."""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QObject, QTimer, Signal

from workbench.document import Document, Reply


class QtDocument(QObject):
    """Re-emits a :class:`Document`'s events as Qt signals (views connect to these)."""

    loaded = Signal(object)  # Loaded
    markup = Signal(object)  # Markup | None
    cursor = Signal(float)
    selection = Signal(object)  # tuple[float, float] | None
    busy = Signal(bool)
    status = Signal(str)
    tiers = Signal(object)  # TierSet | None
    problems = Signal(object)  # tuple[TierProblem, ...]
    history = Signal()  # the undo stack changed
    markup_edited = Signal(object)  # Markup: valid, and not what the speech says
    times = Signal(str)  # whose times the tiers show (the coder's, or Festival's)

    def __init__(self, document: Document, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.document = document
        document.loaded_changed.connect(self.loaded.emit)
        document.markup_changed.connect(self.markup.emit)
        document.cursor_changed.connect(self.cursor.emit)
        document.selection_changed.connect(self.selection.emit)
        document.busy_changed.connect(self.busy.emit)
        document.status_changed.connect(self.status.emit)
        document.tiers_changed.connect(self.tiers.emit)
        document.problems_changed.connect(self.problems.emit)
        document.history.changed.connect(lambda _: self.history.emit())
        document.markup_edited.connect(self.markup_edited.emit)
        document.times_changed.connect(self.times.emit)


class ReplyBridge(QObject):
    """The loader calls ``deliver`` on its own thread; the document takes the reply on the
    GUI thread (a queued connection, since this object lives there)."""

    replied = Signal(object)  # Reply

    def __init__(self, document: Document, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._document = document
        self.replied.connect(self._accept)

    def deliver(self, reply: Reply) -> None:
        self.replied.emit(reply)

    def _accept(self, reply: object) -> None:
        assert isinstance(reply, Reply)
        self._document.accept(reply)


THROTTLE_MS = 150


class SpeechAfterEdits(QObject):
    """Festival mode: speech is asked for again after edits. The first edit asks at once;
    edits within ``THROTTLE_MS`` of a request are gathered into one request when that time
    is up, so a burst of edits (typing, undo held down) costs one synthesis, not many.
    While ``at_once()`` holds (recording mode: a request costs milliseconds), every edit
    asks at once; the loader runs only the newest of those queued."""

    requested = Signal()

    def __init__(self, qdoc: QtDocument, ask: Callable[[], object],
                 interval_ms: int = THROTTLE_MS, parent: QObject | None = None,
                 at_once: Callable[[], bool] = lambda: False) -> None:
        super().__init__(parent)
        self._ask = ask
        self._at_once = at_once
        self._pending = False
        self.timer = QTimer(self)
        self.timer.setSingleShot(True)
        self.timer.setInterval(interval_ms)
        self.timer.timeout.connect(self._quiet)
        qdoc.markup_edited.connect(self._edited)

    def _edited(self, _: object) -> None:
        if self._at_once():
            self.timer.stop()
            self._pending = False
            self._ask()
            self.requested.emit()
        elif self.timer.isActive():
            self._pending = True
        else:
            self._request()

    def _quiet(self) -> None:
        if self._pending:
            self._request()

    def _request(self) -> None:
        self._pending = False
        self.timer.start()
        self._ask()
        self.requested.emit()
