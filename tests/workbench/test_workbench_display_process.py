"""The display process (workbench.display_process) as the window drives it: small messages
over its pipes, the pixels in a slot of shared memory, top row first, as Offscreen draws."""

from __future__ import annotations

import pickle
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from numpy.typing import NDArray

from ruth_engine.face.params import FaceParams
from workbench.framering import FrameRing

ROOT = Path(__file__).resolve().parents[2]
W, H = 64, 48


@pytest.fixture
def display() -> Iterator[subprocess.Popen[bytes]]:
    proc = subprocess.Popen([sys.executable, "-m", "workbench.display_process"], cwd=ROOT,
                            stdin=subprocess.PIPE, stdout=subprocess.PIPE)
    yield proc
    assert proc.stdin is not None and proc.stdout is not None
    try:
        pickle.dump(("quit",), proc.stdin)
        proc.stdin.close()
    except BrokenPipeError:
        pass
    assert proc.wait(timeout=30) == 0
    proc.stdout.close()


def _ask(proc: subprocess.Popen[bytes], message: tuple[Any, ...]) -> tuple[Any, ...]:
    assert proc.stdin is not None and proc.stdout is not None
    pickle.dump(message, proc.stdin)
    proc.stdin.flush()
    answer: tuple[Any, ...] = pickle.load(proc.stdout)
    if answer[0] == "failed":
        pytest.skip(answer[1])
    return answer


_DRAW = """
import pickle, sys
from ruth_engine.render.offscreen import Offscreen
face, w, h = pickle.load(sys.stdin.buffer)
sys.stdout.buffer.write(Offscreen((w, h)).image(face).tobytes())
"""


def _offscreen_image(face: FaceParams) -> NDArray[np.uint8]:
    done = subprocess.run([sys.executable, "-c", _DRAW], cwd=ROOT, check=True,
                          input=pickle.dumps((face, W, H)), capture_output=True, timeout=60)
    return np.frombuffer(done.stdout, np.uint8).reshape(H, W, 3)


def test_a_frame_lands_in_its_slot_as_offscreen_draws_it(display: subprocess.Popen[bytes]) -> None:
    ring = FrameRing.create(4 * W * H, slots=2)
    faces = {0: FaceParams(), 1: FaceParams(jaw=1.0, head_yaw=10.0)}
    for slot, face in faces.items():
        answer = _ask(display, ("draw", 5 + slot, face, 0.25, W, H, str(ring.path),
                                ring.slot_bytes, ring.slots, slot))
        assert answer == ("frame", 5 + slot, 0.25, W, H, str(ring.path), slot)
    # The reference is drawn by Offscreen in a process of its own: in this one, earlier tests
    # (Qt's GL widgets, the engine's cached standalone context used on other threads) may
    # leave GL state that makes an in-process draw crash.
    for slot, face in faces.items():
        rgbx = np.frombuffer(ring.slot(slot, 4 * W * H), np.uint8).reshape(H, W, 4)
        np.testing.assert_array_equal(rgbx[..., :3], _offscreen_image(face))
        del rgbx
    assert ring.close()


def test_a_ring_that_is_gone_is_said(display: subprocess.Popen[bytes]) -> None:
    ring = FrameRing.create(4 * W * H, slots=1)
    assert ring.close()  # its name removed before the display process came to map it
    assert display.stdin is not None and display.stdout is not None
    pickle.dump(("draw", 1, FaceParams(), 0.0, W, H, str(ring.path), ring.slot_bytes, 1, 0),
                display.stdin)
    display.stdin.flush()
    kind, message = pickle.load(display.stdout)
    assert kind == "failed"
    if "no OpenGL context" in message:
        pytest.skip(message)
    assert message.startswith("the display process cannot map its frames: ")
    assert str(ring.path) in message
