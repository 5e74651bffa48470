"""The display process: RUTH's face rendered apart from the GUI, in a process of its own
with its own standalone EGL context (the paper's display thread).

A process, not a thread: moderngl holds Python's GIL for the whole of a draw and its read
back (on software GL, most of a frame), so a thread would stop the GUI thread for as long.

The face's parameters are evaluated by the workbench (``params_at`` is Python: done here it
would add to every frame's time; done there it overlaps the drawing of the frame before).
The pixels never go through a pipe: they are read back into a slot of a ring of shared
memory that the workbench made and shows them from (``workbench.framering``). Requests
come on stdin and answers go to stdout, each a small pickled tuple:

- ``("draw", number, params, t, width, height, ring, slot_bytes, slots, slot)``: the face
  for ``params`` (the face at ``t`` seconds of the animation) into slot ``slot`` of the
  ring mapped from the file ``ring`` (a path; mapped at its first request, and the mapping
  of the ring before let go);
- ``("quit",)``.

Each ``"draw"`` is answered with ``("frame", number, t, width, height, ring, slot)`` once
the slot holds the frame: RGBX8888, top row first, ``4 * width`` bytes a row.
A failure to make a context is answered with ``("failed", message)``, and then the process
ends; a ring that cannot be mapped likewise.

    python -m workbench.display_process
"""

from __future__ import annotations

import pickle
import sys
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from workbench.framering import BYTES_PER_PIXEL, FrameRing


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
    ring: FrameRing | None = None
    try:
        while True:
            try:
                message = pickle.load(requests)
            except EOFError:  # the workbench went
                return
            if message[0] == "quit":
                return
            _, number, params, t, w, h, path, slot_bytes, slots, slot = message
            if ring is None or ring.name != path:
                if ring is not None:
                    ring.close()
                try:
                    ring = FrameRing.attach(Path(path), slot_bytes, slots)
                except OSError as exc:
                    send(out, ("failed", f"the display process cannot map its frames: {exc}"))
                    return
            if offscreen is None or offscreen.size != (w, h):
                if offscreen is not None:
                    offscreen.release()
                offscreen = Offscreen((w, h), renderer=renderer)
            view = ring.slot(slot, BYTES_PER_PIXEL * w * h)
            pixels = np.frombuffer(view, np.uint8).reshape(h, w, BYTES_PER_PIXEL)
            offscreen.image_into(pixels, params)  # RGBA as read back: no conversion
            del pixels  # no view of the slot kept past the frame
            view.release()
            send(out, ("frame", number, t, w, h, path, slot))
    finally:
        if ring is not None:
            ring.close()


def main() -> int:
    try:
        serve(sys.stdin.buffer, sys.stdout.buffer)
    except BrokenPipeError:  # the workbench went while a frame was on its way
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
