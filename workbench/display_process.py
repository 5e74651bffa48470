"""The display process: RUTH's face rendered apart from the GUI, in a process of its own
with its own standalone EGL context (the paper's display thread).

A process, not a thread: moderngl holds Python's GIL for the whole of a draw and its read
back (on software GL, most of a frame), so a thread would stop the GUI thread for as long.

The face's parameters are evaluated by the workbench (``params_at`` is Python: done here it
would add to every frame's time; done there it overlaps the drawing of the frame before).
It reads requests from stdin and writes frames to stdout, each a pickled tuple:

- ``("draw", number, params, t, width, height)``: the face for ``params`` (the face at
  ``t`` seconds of the animation);
- ``("quit",)``.

Each ``"draw"`` is answered with ``("frame", number, t, params, width, height, rgb)``, ``rgb`` the (height, width, 3) uint8 pixels top row first, as bytes; a
failure to make a context with ``("failed", message)``, and then the process ends.

    python -m workbench.display_process
"""

from __future__ import annotations

import pickle
import sys
from typing import Any, BinaryIO


def send(out: BinaryIO, message: tuple[Any, ...]) -> None:
    pickle.dump(message, out, protocol=pickle.HIGHEST_PROTOCOL)
    out.flush()


def serve(requests: BinaryIO, out: BinaryIO) -> None:
    try:
        import moderngl

        from ruth_engine.render.offscreen import Offscreen
        from ruth_engine.render.renderer import HeadRenderer

        ctx = moderngl.create_standalone_context(backend="egl")  # type: ignore[arg-type]
        renderer = HeadRenderer(ctx)
    except Exception as exc:  # moderngl raises plain Exception for a missing EGL
        send(out, ("failed", f"no OpenGL context for the display process: {exc}"))
        return
    offscreen: Offscreen | None = None
    while True:
        try:
            message = pickle.load(requests)
        except EOFError:  # the workbench went
            return
        if message[0] == "quit":
            return
        _, number, params, t, w, h = message
        if offscreen is None or offscreen.size != (w, h):
            if offscreen is not None:
                offscreen.release()
            offscreen = Offscreen((w, h), renderer=renderer)
        rgb = offscreen.image(params)
        send(out, ("frame", number, t, params, w, h, rgb.tobytes()))


def main() -> int:
    try:
        serve(sys.stdin.buffer, sys.stdout.buffer)
    except BrokenPipeError:  # the workbench went while a frame was on its way
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
