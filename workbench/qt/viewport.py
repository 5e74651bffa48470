"""The live RUTH viewport. By default the face is drawn by a display process of its own
(``workbench.display_process``: its own EGL context, frames paced by the animation clock
while playing) and shown as an image, so that neither rendering nor a GL-composited window
weighs on the GUI thread. ``RUTH_WORKBENCH_VIEWPORT=gl`` asks for the engine's renderer in
a QOpenGLWidget instead, ``image`` for EGL frames rendered on the GUI thread."""

from __future__ import annotations

import os
import time

import moderngl
import numpy as np
from PySide6.QtCore import QSize, Qt, Signal, SignalInstance
from PySide6.QtGui import (QGuiApplication, QImage, QOffscreenSurface, QOpenGLContext, QPainter,
                           QPaintEvent, QResizeEvent, QSurfaceFormat)
from PySide6.QtOpenGLWidgets import QOpenGLWidget
from PySide6.QtWidgets import QSizePolicy, QWidget

from ruth_engine.face.params import FaceParams
from ruth_engine.render.offscreen import Offscreen
from ruth_engine.render.renderer import HeadRenderer
from workbench.framestats import FrameStats
from workbench.sampledfaces import SampledFaces
from workbench.qt.display import Clock, FaceDisplay
from workbench.qt.model import QtDocument

VIEWPORT_ENV = "RUTH_WORKBENCH_VIEWPORT"  # "process" (the default), "gl" or "image"
STILL_WAIT_S = 0.05  # the most the GUI thread waits for a still of the cursor placed
NO_GL_PLATFORMS = {"offscreen", "minimal", "vnc"}


def request_gl_format() -> None:
    """OpenGL 3.3 core with a depth buffer for every QOpenGLWidget: call before the
    QApplication exists."""
    fmt = QSurfaceFormat()
    fmt.setVersion(3, 3)
    fmt.setProfile(QSurfaceFormat.OpenGLContextProfile.CoreProfile)
    fmt.setDepthBufferSize(24)
    QSurfaceFormat.setDefaultFormat(fmt)


def gl_platform_available() -> bool:
    """Whether Qt itself can make an OpenGL context here (xcb, wayland, ... but not offscreen)."""
    if QGuiApplication.platformName() in NO_GL_PLATFORMS:
        return False
    ctx = QOpenGLContext()
    if not ctx.create():
        return False
    surface = QOffscreenSurface()
    surface.create()
    ok = ctx.makeCurrent(surface)
    ctx.doneCurrent()
    return ok


class _FaceFollower:
    """What both viewports share: the face at the document's cursor."""

    qdoc: QtDocument
    params: FaceParams
    frames_painted: int

    def _follow(self, qdoc: QtDocument) -> None:
        self.qdoc = qdoc
        self.params = FaceParams()
        self.frames_painted = 0
        qdoc.cursor.connect(self._refresh)
        qdoc.loaded.connect(self._refresh)

    def _refresh(self, *_: object) -> None:
        doc = self.qdoc.document
        self.params = doc.face_at(doc.cursor)
        self.update()  # type: ignore[attr-defined]

    def attach_playback(self, state: SignalInstance, clock: Clock) -> None:
        """These viewports redraw from the cursor, also while playing."""

    def release(self) -> None:
        """Nothing of their own to end."""


class GLViewport(QOpenGLWidget, _FaceFollower):
    painted = Signal()

    def __init__(self, qdoc: QtDocument, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._follow(qdoc)
        self._ctx: moderngl.Context | None = None
        self._renderer: HeadRenderer | None = None
        _size_like_a_viewport(self)

    @property
    def renderer_name(self) -> str:
        return str(self._ctx.info["GL_RENDERER"]) if self._ctx is not None else "(not yet)"

    def initializeGL(self) -> None:
        self._ctx = moderngl.create_context()
        self._renderer = HeadRenderer(self._ctx)

    def paintGL(self) -> None:
        assert self._ctx is not None and self._renderer is not None
        self._renderer.draw(self._ctx.detect_framebuffer(), self.params)
        self.frames_painted += 1
        self.painted.emit()

    def frame(self) -> QImage:
        return self.grabFramebuffer()


class ImageViewport(QWidget, _FaceFollower):
    painted = Signal()
    renderer_name = "EGL offscreen (image)"

    def __init__(self, qdoc: QtDocument, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._follow(qdoc)
        self._offscreen: Offscreen | None = None
        _size_like_a_viewport(self)

    def paintEvent(self, event: QPaintEvent) -> None:
        image = self.frame()
        QPainter(self).drawImage(self.rect(), image)
        self.frames_painted += 1
        self.painted.emit()

    def frame(self) -> QImage:
        size = (max(1, self.width()), max(1, self.height()))
        if self._offscreen is None or self._offscreen.size != size:
            if self._offscreen is not None:
                self._offscreen.release()
            self._offscreen = Offscreen(size)
        rgb = np.ascontiguousarray(self._offscreen.image(self.params))  # (h, w, 3)
        h, w, _ = rgb.shape
        return QImage(rgb.data, w, h, 3 * w, QImage.Format.Format_RGB888).copy()


class DisplayViewport(QWidget):
    """Shows the frames of a :class:`FaceDisplay`. When paused, it follows the document's
    cursor (each placing asks the display process for a still); while playing, frames
    come on their own schedule from the animation clock, and this widget only paints what
    arrives. ``painted`` fires when what is on screen is the face asked for last (a paint
    of an older frame while a still is on its way does not count); ``frames_painted``
    counts the frames that came and were painted."""

    painted = Signal()
    renderer_name = "EGL display process"

    def __init__(self, qdoc: QtDocument, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.qdoc = qdoc
        self.frames_painted = 0
        self.stats = FrameStats()
        self.playing = False
        self.shown_params = FaceParams()  # the face on screen, and its media time
        self.shown_time = 0.0
        self._params: FaceParams | None = FaceParams()  # None: the cursor's, not yet computed
        self._image: QImage | None = None
        self._fresh = False  # the image arrived since it was last painted
        self._wanted = 0  # the request whose frame would be current
        self._arrived = -1
        self._clock: Clock | None = None
        self._faces = SampledFaces()
        self._failure = ""
        # the last still asked for: (face, media time, size); None while playing
        self._still_asked: tuple[FaceParams, float, tuple[int, int]] | None = None
        self._display = FaceDisplay(self._size(), self)
        self._display.frame.connect(self._frame)
        self._display.failed.connect(self._failed)
        self.setAttribute(Qt.WidgetAttribute.WA_OpaquePaintEvent)
        _size_like_a_viewport(self)
        qdoc.cursor.connect(self._refresh)
        qdoc.loaded.connect(self._refresh)
        qdoc.tiers.connect(self._refresh)
        self._ask_still()

    @property
    def params(self) -> FaceParams:
        """The face at the document's cursor (while playing: at the last tick's cursor)."""
        if self._params is None:
            doc = self.qdoc.document
            self._params = doc.face_at(doc.cursor)
        return self._params

    @property
    def face_on_its_way(self) -> bool:
        """A still was asked for and is not on screen yet (what may wait for it does:
        ``workbench.qt.facefirst``)."""
        return not self.playing and self._arrived < self._wanted and not self._failure

    def attach_playback(self, state: SignalInstance, clock: Clock) -> None:
        """Follow a playback: ``state`` says when it plays, ``clock`` is its animation clock."""
        self._clock = clock
        state.connect(self._playing)

    def release(self) -> None:
        """End the display process (the window closes); the face on screen is kept, in
        memory of its own."""
        if self._image is not None:
            self._image = self._image.copy()
        self._display.close()

    def _size(self) -> tuple[int, int]:
        return (max(1, self.width()), max(1, self.height()))

    def _playing(self, on: bool) -> None:
        if on == self.playing or self._clock is None:
            return
        self.playing = on
        if on:
            self.stats.reset()
            self._still_asked = None
            self._wanted = self._display.play(self._clock, self.sampled_face, self._size())
        else:
            self._ask_still()

    def sampled_face(self, t: float) -> FaceParams:
        """The face at ``t`` of the schedule shown, from samples of its track (cheap: what
        playback draws, and what may follow it a few times a second)."""
        doc = self.qdoc.document
        return self._faces.face_at((doc.loaded, doc.tiers, doc.animate), doc.driven_schedule, t)

    def _refresh(self, *_: object) -> None:
        self._params = None
        if not self.playing:  # while playing, the frames follow the clock by themselves
            self._ask_still(wait=True)

    def _ask_still(self, wait: bool = False) -> None:
        """Ask for the face at the cursor; ``wait``: and paint it before anything else the
        GUI thread has to do (the views that follow the cursor or the edit after this one,
        which repaint the plots: tens of milliseconds on software GL), waiting at most
        ``STILL_WAIT_S`` for it (about one frame's drawing)."""
        doc = self.qdoc.document
        still = (self.params, doc.cursor, self._size())
        if still == self._still_asked and not self._failure:
            return  # that face is on screen or on its way (an edit that moves no face)
        self._still_asked = still
        self._wanted = self._display.show_still(*still)
        if wait and self._display.ready and self.isVisible():
            self._display.wait_for(self._wanted, STILL_WAIT_S)

    def resizeEvent(self, event: QResizeEvent) -> None:
        super().resizeEvent(event)
        if self.playing and self._clock is not None:
            self._still_asked = None
            self._wanted = self._display.play(self._clock, self.sampled_face, self._size())
        else:
            self._ask_still()

    def _frame(self, image: QImage, params: FaceParams, media_t: float, number: int) -> None:
        passed_over = self._fresh  # the one before was never painted
        # first let go of the image before: its slot of shared memory is drawn into again
        self._image, self.shown_params, self.shown_time = image, params, media_t
        self._arrived, self._fresh = number, True
        if passed_over:
            self._display.presented(painted=False)
        self.repaint()

    def _failed(self, message: str) -> None:
        self._failure = message
        self.qdoc.status.emit(f"RUTH's face cannot be drawn: {message}")
        self.update()

    def paintEvent(self, event: QPaintEvent) -> None:
        painter = QPainter(self)
        if self._image is None:
            painter.fillRect(self.rect(), Qt.GlobalColor.black)
            painter.setPen(Qt.GlobalColor.white)
            painter.drawText(self.rect(), Qt.AlignmentFlag.AlignCenter, self._failure)
            return
        if self._image.size() == self.size():  # as drawn: a plain copy, no scaling
            painter.drawImage(0, 0, self._image)
        else:  # (a frame of the size before a resize, until the next)
            painter.drawImage(self.rect(), self._image)
        painter.end()
        current = self._arrived >= self._wanted  # not an older frame, the one asked for on its way
        fresh, self._fresh = self._fresh, False
        if fresh:
            self._display.presented()
            if current:
                self.frames_painted += 1
                if self.playing:
                    self.stats.presented(self.shown_time, time.perf_counter())
        if current and (fresh or not self.playing):  # a repaint of a still counts as painted
            self.painted.emit()

    def frame(self) -> QImage:
        if self._image is None:
            image = QImage(self._size()[0], self._size()[1], QImage.Format.Format_RGB888)
            image.fill(Qt.GlobalColor.black)
            return image
        return self._image.copy()


def _size_like_a_viewport(widget: QWidget) -> None:
    widget.setMinimumSize(QSize(160, 120))
    widget.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)


Viewport = DisplayViewport | GLViewport | ImageViewport


def make_viewport(qdoc: QtDocument) -> Viewport:
    wanted = os.environ.get(VIEWPORT_ENV, "")
    if wanted == "image":
        return ImageViewport(qdoc)
    if wanted == "gl":
        return GLViewport(qdoc) if gl_platform_available() else ImageViewport(qdoc)
    return DisplayViewport(qdoc)
