"""Qt adapters: the document's events as Qt signals, and loader replies onto the GUI thread."""

from __future__ import annotations

from PySide6.QtCore import QObject, Signal

from workbench.document import Document, Reply


class QtDocument(QObject):
    """Re-emits a :class:`Document`'s events as Qt signals (views connect to these)."""

    loaded = Signal(object)  # Loaded
    markup = Signal(object)  # Markup | None
    cursor = Signal(float)
    selection = Signal(object)  # tuple[float, float] | None
    busy = Signal(bool)
    status = Signal(str)

    def __init__(self, document: Document, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.document = document
        document.loaded_changed.connect(self.loaded.emit)
        document.markup_changed.connect(self.markup.emit)
        document.cursor_changed.connect(self.cursor.emit)
        document.selection_changed.connect(self.selection.emit)
        document.busy_changed.connect(self.busy.emit)
        document.status_changed.connect(self.status.emit)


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
