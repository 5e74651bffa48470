"""The recovery banner: a strip above the window's contents that offers the autosaved
edits of the document just opened. Non-modal, so nothing ever waits on it."""

from __future__ import annotations

import time
from pathlib import Path

from PySide6.QtCore import Signal
from PySide6.QtWidgets import QFrame, QHBoxLayout, QLabel, QPushButton, QSizePolicy, QWidget


class RecoveryBanner(QFrame):
    accepted = Signal()
    discarded = Signal()

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("recoveryBanner")
        self.setStyleSheet("#recoveryBanner { background: #fff3c4; border: 1px solid #d9b200; }")
        self.label = QLabel()
        self.label.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Preferred)
        self.recover_button = QPushButton("Recover")
        self.discard_button = QPushButton("Discard")
        row = QHBoxLayout(self)
        row.setContentsMargins(8, 4, 8, 4)
        row.addWidget(self.label)
        row.addWidget(self.recover_button)
        row.addWidget(self.discard_button)
        self.recover_button.clicked.connect(self.accepted.emit)
        self.discard_button.clicked.connect(self.discarded.emit)

    def offer(self, document: Path | None, recovery: Path) -> None:
        age = max(0.0, time.time() - recovery.stat().st_mtime)
        name = document.name if document is not None else "the untitled document"
        self.label.setText(f"{name[0].upper() + name[1:]} has unsaved edits from {_ago(age)}, "
                           f"autosaved before the workbench stopped unexpectedly ({recovery}). "
                           "Recover them?")



def _ago(seconds: float) -> str:
    if seconds < 90:
        return f"{seconds:.0f} s ago"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min ago"
    return f"{seconds / 3600:.1f} h ago"
