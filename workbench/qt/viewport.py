"""The live RUTH viewport: the engine's HeadRenderer in a QOpenGLWidget, or, where Qt has
no OpenGL platform (``offscreen``), frames rendered through EGL and shown as an image."""

from __future__ import annotations

import os

import moderngl
import numpy as np
from PySide6.QtCore import QSize, Signal
from PySide6.QtGui import (QGuiApplication, QImage, QOffscreenSurface, QOpenGLContext, QPainter,
                           QPaintEvent, QSurfaceFormat)
from PySide6.QtOpenGLWidgets import QOpenGLWidget
from PySide6.QtWidgets import QSizePolicy, QWidget

from ruth_engine.face.params import FaceParams
from ruth_engine.render.offscreen import Offscreen
from ruth_engine.render.renderer import HeadRenderer
from workbench.qt.model import QtDocument

VIEWPORT_ENV = "RUTH_WORKBENCH_VIEWPORT"  # "gl" or "image" forces one kind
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


def _size_like_a_viewport(widget: QWidget) -> None:
    widget.setMinimumSize(QSize(160, 120))
    widget.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)


def make_viewport(qdoc: QtDocument) -> GLViewport | ImageViewport:
    wanted = os.environ.get(VIEWPORT_ENV, "")
    if wanted == "image" or (wanted != "gl" and not gl_platform_available()):
        return ImageViewport(qdoc)
    return GLViewport(qdoc)
