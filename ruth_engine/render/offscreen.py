"""Headless rendering through a standalone EGL context: images and PNG stills."""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import moderngl
import numpy as np
from numpy.typing import NDArray

from ruth_engine.errors import RuthError
from ruth_engine.face.params import FaceParams
from ruth_engine.render.png import write_png
from ruth_engine.render.renderer import HeadRenderer


class GLUnavailable(RuthError):
    """No OpenGL context could be made (no EGL, or no Mesa drivers)."""


@lru_cache(maxsize=1)
def standalone_context() -> moderngl.Context:
    try:
        return moderngl.create_standalone_context(backend="egl")  # type: ignore[arg-type]
    except Exception as exc:  # moderngl raises plain Exception for a missing EGL
        raise GLUnavailable(
            f"cannot create a headless OpenGL context ({exc}); on Debian install "
            "libegl1 libegl-mesa0 libgl1 libgl1-mesa-dri") from exc


@lru_cache(maxsize=1)
def _renderer() -> HeadRenderer:
    return HeadRenderer(standalone_context())


class Offscreen:
    """An FBO of a fixed size with the head renderer; ``supersample`` > 1 antialiases."""

    def __init__(self, size: tuple[int, int], supersample: int = 1,
                 renderer: HeadRenderer | None = None) -> None:
        self.renderer = renderer if renderer is not None else _renderer()
        ctx = self.renderer.ctx
        self.size = size
        self.ss = supersample
        big = (size[0] * supersample, size[1] * supersample)
        self.fbo = ctx.framebuffer(color_attachments=[ctx.renderbuffer(big)],
                                   depth_attachment=ctx.depth_renderbuffer(big))
        # read back into, frame after frame: by the number of components (RGB, RGBA)
        self._readbacks: dict[int, tuple[bytearray, NDArray[np.uint8]]] = {}

    def image(self, params: FaceParams | None = None, view: str = "front") -> NDArray[np.uint8]:
        """The rendered frame, (height, width, 3) uint8, top row first."""
        self.renderer.draw(self.fbo, params, view)
        return self.read()

    def image_into(self, out: NDArray[np.uint8], params: FaceParams | None = None,
                   view: str = "front") -> NDArray[np.uint8]:
        """The rendered frame written into ``out`` and returned: no allocation per frame
        (video; the display process's shared memory). ``out`` is (height, width, 3) uint8
        for RGB, or (height, width, 4) for RGBA read back as it is (no conversion; not
        supersampled), C-contiguous, top row first."""
        self.renderer.draw(self.fbo, params, view)
        components = out.shape[2]
        if self.ss > 1:
            if components != 3:
                raise ValueError("a supersampled frame is read back as RGB only")
            out[...] = self.read()
            return out
        raw, pixels = self._readback(components)
        self.fbo.read_into(raw, components=components)
        np.copyto(out, pixels[::-1])  # GL's rows run bottom up
        return out

    def _readback(self, components: int) -> tuple[bytearray, NDArray[np.uint8]]:
        if components not in self._readbacks:
            w, h = self.fbo.size
            raw = bytearray(w * h * components)
            self._readbacks[components] = raw, np.frombuffer(raw, np.uint8).reshape(
                h, w, components)
        return self._readbacks[components]

    def read(self) -> NDArray[np.uint8]:
        w, h = self.fbo.size
        a = np.frombuffer(self.fbo.read(components=3), np.uint8).reshape(h, w, 3)[::-1]
        if self.ss > 1:
            s = self.ss
            a = a.reshape(h // s, s, w // s, s, 3).mean(axis=(1, 3)).round().astype(np.uint8)
        return np.ascontiguousarray(a)

    def release(self) -> None:
        self.fbo.release()


def render_image(params: FaceParams | None = None, size: tuple[int, int] = (640, 480),
                 view: str = "front", supersample: int = 2) -> NDArray[np.uint8]:
    off = Offscreen(size, supersample)
    try:
        return off.image(params, view)
    finally:
        off.release()


def render_png(params: FaceParams | None, path: str | Path, size: tuple[int, int] = (640, 480),
               view: str = "front", supersample: int = 2) -> None:
    """Render one still of the head to a PNG file."""
    write_png(render_image(params, size, view, supersample), Path(path))
