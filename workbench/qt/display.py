"""The GUI side of the display process (``workbench.display_process``): asks it for
frames and hands them to the viewport as QImages.

While playing, at most ``IN_FLIGHT`` frames are on their way (one being drawn, the next
ones waiting, while the viewport paints the one before: the display process does not wait
for a GUI thread that was late to ask); the next is asked for only when the viewport has
painted (:meth:`FaceDisplay.presented`), so a busy GUI never queues stale frames. Each
frame is asked for the media time at which it is expected on screen: the animation clock's
time now plus the media time that passed, for the frames before it, between asking and
painting (``workbench.framestats.Latency``).
The face at that time is evaluated here, while the display process draws the frame before.
At most ``MAX_FPS`` frames a second. A still (the cursor placed, an edit landed) is drawn
once, alone.

The frames come through shared memory (``workbench.framering``): each request names a free
slot of the ring, the answer says the slot holds the frame, and the QImage handed on is a
view of that slot (RGBX8888, which Qt paints without a conversion of note). The image is
valid until the next frame is handed on: then its slot may be drawn into again. Only the
small messages go through the pipes.
"""

from __future__ import annotations

import math
import pickle
import queue
import subprocess
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, Protocol

from PySide6.QtCore import QObject, Qt, QTimer, Signal
from PySide6.QtGui import QImage

from ruth_engine.face.params import FaceParams
from workbench.framering import BYTES_PER_PIXEL, SlotPool
from workbench.framestats import Latency

MAX_FPS = 120.0  # frames a second at most while playing (software GL draws fewer)
IN_FLIGHT = 3  # frames on their way at once while playing


class Clock(Protocol):
    """What the display needs of the animation clock."""

    @property
    def span(self) -> tuple[float, float]: ...

    @property
    def loop(self) -> bool: ...

    def now(self) -> float: ...


def ahead(clock: Clock, seconds: float) -> float:
    """The clock's media time ``seconds`` from now, wrapped as a loop wraps (else held at
    the end of the span)."""
    start, end = clock.span
    t = clock.now() + max(0.0, seconds)
    if t < end:
        return t
    if clock.loop and end > start:
        return start + math.fmod(t - start, end - start)
    return end


class FaceDisplay(QObject):
    # QImage (a view of shared memory, valid until the next), FaceParams, media time, number
    frame = Signal(object, object, float, int)
    failed = Signal(str)
    _arrived = Signal()  # a message of the display process is in the inbox (reader thread)

    def __init__(self, size: tuple[int, int], parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._size = size
        self._number = 0
        # of each frame on its way: the clock's time when it was asked for, the ring and
        # slot it goes to
        self._in_flight: list[tuple[float, str, int]] = []
        self._slots = SlotPool(IN_FLIGHT + 1)  # the frame shown and those on their way
        self._shown: tuple[str, int] | None = None  # the slot of the frame last handed on
        self._faces: dict[tuple[str, int], FaceParams] = {}  # asked for, by ring and slot
        self._asked_at = 0.0
        self._latency = Latency()
        self._still: tuple[FaceParams, float, int] | None = None
        self._clock: Clock | None = None  # set while playing
        self._playing_number = 0
        self._closed = False
        self._face_at: Callable[[float], FaceParams] = lambda t: FaceParams()
        self._pace = QTimer(self)
        self._pace.setSingleShot(True)
        self._pace.setTimerType(Qt.TimerType.PreciseTimer)  # (coarse: 5 % late, fewer frames)
        self._pace.timeout.connect(self._pump)
        self._inbox: queue.SimpleQueue[tuple[Any, ...]] = queue.SimpleQueue()
        self._handed = 0  # the number of the newest frame handed on
        self._arrived.connect(self._take_all)
        # run from the folder this workbench package is in: the child imports the same code
        # as this process, whatever the current folder holds
        self._proc = subprocess.Popen([sys.executable, "-m", "workbench.display_process"],
                                      stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                      cwd=Path(__file__).resolve().parents[2])
        self._reader = threading.Thread(target=self._read, name="ruth-display-reader",
                                        daemon=True)
        self._reader.start()

    # -- what the viewport asks -------------------------------------------------------

    @property
    def ready(self) -> bool:
        """A frame has come (the display process has its context and its head)."""
        return self._handed > 0

    def wait_for(self, number: int, timeout_s: float) -> bool:
        """Hand on what comes, here and now, until request ``number``'s frame has been
        handed on (True) or ``timeout_s`` has passed (False: it comes as usual)."""
        deadline = time.perf_counter() + timeout_s
        while self._handed < number:
            remaining = deadline - time.perf_counter()
            if remaining <= 0 or self._closed:
                return False
            try:
                message = self._inbox.get(timeout=remaining)
            except queue.Empty:
                return False
            self._take(message)
            if message[0] != "frame":
                return False
        return True

    def show_still(self, params: FaceParams, media_t: float, size: tuple[int, int]) -> int:
        """Draw ``params`` at ``size`` (stops following the clock); the request's number."""
        self._number += 1
        self._size, self._clock = size, None
        self._still = (params, media_t, self._number)
        self._pump()
        return self._number

    def play(self, clock: Clock, face_at: Callable[[float], FaceParams],
             size: tuple[int, int]) -> int:
        """Follow ``clock``, frame after frame, each the face ``face_at`` its time."""
        self._number += 1
        self._size, self._clock, self._still = size, clock, None
        self._face_at = face_at
        self._playing_number = self._number
        self._pump()
        return self._number

    def presented(self, painted: bool = True) -> None:
        """The oldest frame on its way is on screen (``painted``) or was passed over for a
        newer one: the next may be asked for."""
        if not self._in_flight:
            return
        asked, _, _ = self._in_flight.pop(0)
        if painted and self._clock is not None:
            self._latency.painted(asked, self._clock.now())
        self._pump()

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        self._pace.stop()
        self._send(("quit",))
        try:
            self._proc.wait(timeout=5.0)
        except subprocess.TimeoutExpired:
            self._proc.kill()
            self._proc.wait()
        self._reader.join(timeout=5.0)
        for pipe in (self._proc.stdin, self._proc.stdout):
            if pipe is not None:
                pipe.close()
        self._slots.close()  # (the memory stays mapped while the last image is held)

    # -- the requests -----------------------------------------------------------------

    def _pump(self) -> None:
        if self._closed:
            return
        w, h = self._size
        if self._still is not None:
            if self._in_flight:
                return
            params, t, number = self._still
            if self._ask(number, params, t, w, h):
                self._still = None
        elif self._clock is not None and len(self._in_flight) < IN_FLIGHT:
            wait = self._asked_at + 1.0 / MAX_FPS - time.perf_counter()
            if wait > 0:
                self._pace.start(max(1, round(1000 * wait)))
                return
            t = ahead(self._clock, self._latency.seconds)
            self._ask(self._playing_number, None, t, w, h, self._clock.now())

    def _ask(self, number: int, params: FaceParams | None, media_t: float, w: int, h: int,
             clock_now: float = math.nan) -> bool:
        """Ask for a frame into a free slot (``params`` None: the face at ``media_t``;
        ``clock_now``: the clock's time now, while playing); False when no slot is free
        (one comes back with the next frame shown)."""
        try:
            taken = self._slots.take(BYTES_PER_PIXEL * w * h)
        except OSError as exc:  # no shared memory to be had
            self._closed = True
            self.failed.emit(f"no shared memory for the frames: {exc}")
            return False
        if taken is None:
            return False
        ring, slot = taken
        if params is None:
            params = self._face_at(media_t)
        self._in_flight.append((clock_now, ring.name, slot))
        self._faces[ring.name, slot] = params
        self._asked_at = time.perf_counter()
        self._send(("draw", number, params, media_t, w, h, ring.name, ring.slot_bytes,
                    ring.slots, slot))
        if self._clock is not None:
            self._pump()  # the next, while this one is drawn
        return True

    def _send(self, message: tuple[Any, ...]) -> None:
        pipe = self._proc.stdin
        if pipe is None or (self._closed and message[0] != "quit"):
            return
        try:
            pickle.dump(message, pipe, protocol=pickle.HIGHEST_PROTOCOL)
            pipe.flush()
        except (BrokenPipeError, OSError, ValueError):  # the process is gone
            pass

    # -- the frames -------------------------------------------------------------------

    def _read(self) -> None:
        """On the reader thread: every message, until the process ends."""
        pipe = self._proc.stdout
        assert pipe is not None
        while True:
            try:
                message = pickle.load(pipe)
            except (EOFError, OSError, ValueError, pickle.UnpicklingError):
                message = ("gone",)
            self._inbox.put(message)
            try:
                self._arrived.emit()
            except RuntimeError:  # the display went with its window
                return
            if message[0] in ("gone", "failed"):
                return

    def _take_all(self) -> None:
        while True:
            try:
                message = self._inbox.get_nowait()
            except queue.Empty:
                return
            self._take(message)

    def _take(self, message: tuple[Any, ...]) -> None:
        kind = message[0]
        if kind == "frame":
            _, number, t, w, h, name, slot = message
            ring = self._slots.ring_of(name)
            params = self._faces.pop((name, slot), None)
            if ring is None or params is None or self._closed:
                return
            image = QImage(ring.slot(slot, BYTES_PER_PIXEL * w * h), w, h, BYTES_PER_PIXEL * w,
                           QImage.Format.Format_RGBX8888)
            if self._shown is not None:  # the frame before is replaced by this one
                self._slots.give_back(*self._shown)
            self._shown = (name, slot)
            self._handed = max(self._handed, number)
            self.frame.emit(image, params, t, number)
        elif kind == "failed" or (kind == "gone" and not self._closed):
            for _, name, slot in self._in_flight:
                self._slots.give_back(name, slot)
            self._in_flight.clear()
            self.failed.emit(message[1] if kind == "failed" else "the display process ended")
