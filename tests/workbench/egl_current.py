"""Another test module may leave a standalone EGL context current on the main thread
(tests/render makes one while it is collected). While it is current, Qt's GLX context
cannot be made current there ("QOpenGLWidget: Failed to make context current"), so the
workbench would rightly fall back to its image viewport. ``set_aside`` makes it not
current for the length of a Qt test and restores it after, for whoever uses it next."""

from __future__ import annotations

import ctypes
from collections.abc import Iterator
from contextlib import contextmanager

EGL_DRAW, EGL_READ = 0x3059, 0x305A


def _egl() -> ctypes.CDLL | None:
    try:
        egl = ctypes.CDLL("libEGL.so.1")
    except OSError:
        return None
    for name in ("eglGetCurrentContext", "eglGetCurrentDisplay", "eglGetCurrentSurface"):
        getattr(egl, name).restype = ctypes.c_void_p
    egl.eglGetCurrentSurface.argtypes = [ctypes.c_int]
    egl.eglMakeCurrent.argtypes = [ctypes.c_void_p] * 4
    return egl


@contextmanager
def set_aside() -> Iterator[None]:
    egl = _egl()
    context = egl.eglGetCurrentContext() if egl is not None else None
    if egl is None or not context:
        yield
        return
    display = egl.eglGetCurrentDisplay()
    draw, read = egl.eglGetCurrentSurface(EGL_DRAW), egl.eglGetCurrentSurface(EGL_READ)
    egl.eglMakeCurrent(display, None, None, None)
    try:
        yield
    finally:
        egl.eglMakeCurrent(display, draw, read, context)
