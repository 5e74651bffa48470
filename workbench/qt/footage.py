"""The original footage beside the viewport: QtMultimedia decodes it (QMediaPlayer into a
QVideoSink) and :class:`FootageView` paints its frames, so the footage can be grabbed for
screenshots (a QVideoWidget grabs blank).

It follows the document's cursor, which the animation clock drives during playback:
footage time = cursor + offset. Scrubbing seeks the paused player (a frame comes in a few
ms). Playing, the player runs on its own once the clock moves; each frame as it comes is
compared with the clock, and when they disagree by more than a frame on average the
player is seeked ahead by what it lags (its frames come 1-2 frames late on two busy
cores), so the footage follows the clock, and so the sound.
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QLoggingCategory, QObject, QRect, Qt, QUrl, Signal
from PySide6.QtGui import QColor, QImage, QPainter, QPaintEvent
from PySide6.QtMultimedia import QMediaPlayer, QVideoFrame, QVideoSink
from PySide6.QtWidgets import QDoubleSpinBox, QHBoxLayout, QLabel, QVBoxLayout, QWidget

from workbench.qt.model import QtDocument
from workbench.qt.playback import Playback

FRAME_SECONDS = 1 / 30  # how far the footage may stray from the clock before a seek
SETTLE_FRAMES = 5  # frames to wait after a seek before judging the player again
AVERAGING = 0.2  # weight of each new frame in the running average of the stray
# Qt looks for PipeWire first and says so when it is missing; it then uses what is there.
QUIET_RULES = "qt.multimedia.symbolsresolver.warning=false"


def quiet_multimedia() -> None:
    """Silence QtMultimedia's warning that PipeWire's library is missing: Qt warnings fail
    the tests, and this one says nothing is wrong."""
    QLoggingCategory.setFilterRules(QUIET_RULES)


class Footage(QObject):
    """The footage player, kept on the clock: ``frame_shown`` carries each frame's start
    time in footage seconds."""

    frame_shown = Signal(float)
    opened = Signal(object)  # Path | None

    def __init__(self, qdoc: QtDocument, playback: Playback, parent: QObject | None = None) -> None:
        super().__init__(parent)
        quiet_multimedia()
        self.qdoc = qdoc
        self.playback = playback
        self.path: Path | None = None
        self.offset = 0.0  # footage seconds at document time 0
        self.player = QMediaPlayer(self)
        self.sink = QVideoSink(self)
        self.player.setVideoSink(self.sink)  # no audio output: the sound thread plays speech
        self.image = QImage()
        self.shown_at: float | None = None  # footage seconds of the frame on screen
        self.seeks = 0
        self.lead = 0.0  # seconds the player is seeked ahead of the clock, learnt playing
        self._stray = 0.0  # running average: the frame's start less the clock (s)
        self._since_seek = 0  # frames
        self._play_from: float | None = None
        self.sink.videoFrameChanged.connect(self._frame)
        self.player.mediaStatusChanged.connect(self._status)
        qdoc.cursor.connect(self._follow)
        playback.state.connect(self._playing_changed)

    def open(self, path: Path | None, offset: float = 0.0) -> None:
        """Show ``path`` (None: no footage), ``offset`` seconds into it at document time 0."""
        self.path, self.offset = path, offset
        self.player.stop()
        self.image, self.shown_at = QImage(), None
        self.player.setSource(QUrl.fromLocalFile(str(path)) if path is not None else QUrl())
        self.opened.emit(path)
        if path is not None:
            self._seek(self.qdoc.document.cursor + offset)

    def set_offset(self, offset: float) -> None:
        self.offset = offset
        if not self.playback.playing:
            self._seek(self.qdoc.document.cursor + offset)

    @property
    def duration(self) -> float:
        return self.player.duration() / 1000

    def _status(self, status: QMediaPlayer.MediaStatus) -> None:
        if status == QMediaPlayer.MediaStatus.LoadedMedia and not self.playback.playing:
            self._seek(self.qdoc.document.cursor + self.offset)  # a seek while loading is lost

    def _frame(self, frame: QVideoFrame) -> None:
        if not frame.isValid():
            return
        self.image = frame.toImage()
        self.shown_at = frame.startTime() / 1e6
        if self.player.playbackState() == QMediaPlayer.PlaybackState.PlayingState:
            self._judge(self.shown_at)
        self.frame_shown.emit(self.shown_at)

    def _judge(self, shown_at: float) -> None:
        """Playing: keep the frame on screen within the frame the clock is in."""
        wanted = self.playback.clock.now() + self.offset
        self._since_seek += 1
        self._stray += AVERAGING * (shown_at - wanted - self._stray)
        if self._since_seek < SETTLE_FRAMES:
            return
        if not -FRAME_SECONDS < self._stray < 0.25 * FRAME_SECONDS:
            self.lead += -0.5 * FRAME_SECONDS - self._stray  # aim at the middle of the frame
            self._seek(wanted + self.lead)

    def _seek(self, t: float) -> None:
        if self.player.playbackState() == QMediaPlayer.PlaybackState.StoppedState:
            self.player.pause()  # a stopped player shows nothing; a paused one, the frame
        self.player.setPosition(max(0, round(t * 1000)))
        self._since_seek, self._stray = 0, 0.0
        self.seeks += 1

    def _playing_changed(self, playing: bool) -> None:
        if self.path is None:
            return
        if playing:
            self._play_from = self.qdoc.document.cursor
        else:
            self._play_from = None
            self.player.pause()
            self._seek(self.qdoc.document.cursor + self.offset)

    def _follow(self, cursor: float) -> None:
        if self.path is None:
            return
        wanted = cursor + self.offset
        if not self.playback.playing:
            if self.player.playbackState() == QMediaPlayer.PlaybackState.PlayingState:
                self.player.pause()
            self._seek(wanted)
            return
        if self.player.playbackState() != QMediaPlayer.PlaybackState.PlayingState:
            if cursor != self._play_from:  # the clock moves: the sound is being heard
                self._seek(wanted + self.lead)
                self.player.play()


class FootageView(QWidget):
    """The footage's current frame, fitted to the widget, on black."""

    painted = Signal()

    def __init__(self, footage: Footage, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.footage = footage
        self.setMinimumSize(160, 120)
        footage.frame_shown.connect(lambda _: self.update())
        footage.opened.connect(lambda _: self.update())

    def paintEvent(self, event: QPaintEvent) -> None:
        painter = QPainter(self)
        painter.fillRect(self.rect(), QColor("black"))
        image = self.footage.image
        if image.isNull():
            painter.setPen(QColor("gray"))
            text = "no footage" if self.footage.path is None else "…"
            painter.drawText(self.rect(), Qt.AlignmentFlag.AlignCenter, text)
        else:
            painter.drawImage(_fit(image, self.rect()), image)
        painter.end()
        self.painted.emit()


def _fit(image: QImage, box: QRect) -> QRect:
    scale = min(box.width() / image.width(), box.height() / image.height())
    w, h = round(image.width() * scale), round(image.height() * scale)
    return QRect(box.x() + (box.width() - w) // 2, box.y() + (box.height() - h) // 2, w, h)


class FootagePanel(QWidget):
    """The footage with its offset (seconds of footage at document time 0)."""

    def __init__(self, footage: Footage, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.footage = footage
        self.view = FootageView(footage)
        self.offset = QDoubleSpinBox()
        self.offset.setRange(-3600.0, 3600.0)
        self.offset.setDecimals(3)
        self.offset.setSingleStep(1 / 30)
        self.offset.setSuffix(" s")
        self.offset.setToolTip("Footage time at document time 0: the footage shows cursor + offset")
        self.offset.valueChanged.connect(footage.set_offset)
        self.name = QLabel()
        row = QHBoxLayout()
        row.addWidget(QLabel("Footage offset"))
        row.addWidget(self.offset)
        row.addWidget(self.name, 1)
        column = QVBoxLayout(self)
        column.setContentsMargins(0, 0, 0, 0)
        column.addWidget(self.view, 1)
        column.addLayout(row)
        footage.opened.connect(self._opened)

    def _opened(self, path: object) -> None:
        self.name.setText(path.name if isinstance(path, Path) else "")
        self.offset.blockSignals(True)
        self.offset.setValue(self.footage.offset)
        self.offset.blockSignals(False)
        self.setVisible(path is not None)
