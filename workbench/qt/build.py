"""Building one workbench: document, loader thread, session, playback and window."""

from __future__ import annotations

from dataclasses import dataclass

from PySide6.QtWidgets import QLabel

from ruth_engine.speech.voices import DEFAULT_VOICE
from ruth_engine.live.clock import TimeSource
from workbench.document import Document
from workbench.loader import Loader, SyncLoader
from workbench.qt.audio import Transport, make_pipeline
from workbench.qt.model import QtDocument, ReplyBridge
from workbench.qt.playback import Playback
from workbench.qt.window import MainWindow
from workbench.session import Session
from workbench.sources import FestivalSynthesiser, Synthesiser


@dataclass
class Workbench:
    document: Document
    qdoc: QtDocument
    session: Session
    loader: Loader | SyncLoader
    synthesiser: Synthesiser
    playback: Playback
    window: MainWindow

    def close(self) -> None:
        """Stop playback, close the window, end the loader thread and Festival."""
        self.playback.close()
        self.window.closing_for_good = True  # the program ends: no unsaved-edits question
        self.window.close()
        self.window.deleteLater()
        self.loader.close()
        closer = getattr(self.synthesiser, "close", None)
        if callable(closer):
            closer()


def build_workbench(voice: str = DEFAULT_VOICE, synthesiser: Synthesiser | None = None,
                    sync: bool = False, time_source: TimeSource | None = None) -> Workbench:
    """A QApplication must exist. ``sync`` runs loads on the calling thread (tests). The
    clock follows the sound output where there is a sound device, else the system clock;
    ``time_source`` replaces both (tests), and then no sound is played."""
    document = Document()
    qdoc = QtDocument(document)
    bridge = ReplyBridge(document, qdoc)
    loader: Loader | SyncLoader = (SyncLoader if sync else Loader)(bridge.deliver)
    synth = synthesiser if synthesiser is not None else FestivalSynthesiser(voice)
    session = Session(document, loader.submit, synth)
    playback = Playback(qdoc, make_pipeline(time_source), qdoc)
    window = MainWindow(qdoc, session, playback)
    window.statusBar().addPermanentWidget(QLabel(
        sound_label(playback.transport, time_source is not None)))
    return Workbench(document, qdoc, session, loader, synth, playback, window)


def sound_label(transport: Transport, injected_clock: bool = False) -> str:
    """What the status bar says about the sound: the backend chosen, or why there is none."""
    if transport.sound is not None:
        return f"sound: {transport.backend} ({transport.detail})"
    return "sound: none (test clock)" if injected_clock else "sound: none (system clock)"
