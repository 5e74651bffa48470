"""Frames between the display process and the window without sending them through a pipe:
a few slots of one shared memory file that both processes map.

The window makes the ring (:meth:`FrameRing.create`), asks the display process for a frame
into a slot that is free, and shows the frame from the slot itself (a QImage over its
memory: no copy); the slot is free again when a newer frame is shown. Each slot is
``slot_bytes`` long; a frame fills its first ``4 * width * height`` bytes, RGBX8888 (Qt's
``Format_RGBX8888``: R, G, B, then an unused byte, per pixel), top row first. The file
lies in ``/dev/shm`` where there is one (memory, never written to disk); the display
process removes its name once it has mapped it (the memory stays until both have
unmapped it), and the window removes it too if the display process never came to.

A tmpfs file takes memory only for the pages written: a ring sized for a large screen
costs what the frames drawn into it take.
"""

from __future__ import annotations

import mmap
import os
import tempfile
from pathlib import Path

SLOTS = 4  # the frame shown and three on their way while playing
BYTES_PER_PIXEL = 4
SHM_FOLDER = Path("/dev/shm")
ROOMY_PIXELS = 3840 * 2160  # a ring made for a frame no larger has room for this many


class FrameRing:
    """``slots`` slots of ``slot_bytes`` each, mapped from the file at ``path``."""

    def __init__(self, path: Path, slot_bytes: int, slots: int, memory: mmap.mmap) -> None:
        self.path = path
        self.name = str(path)  # what the messages carry (and a cheap key)
        self.slot_bytes = slot_bytes
        self.slots = slots
        self._memory = memory
        self._view = memoryview(memory)

    @classmethod
    def create(cls, frame_bytes: int, slots: int = SLOTS) -> FrameRing:
        """A new ring whose slots hold at least ``frame_bytes`` (room for a large screen's
        frame where that is more)."""
        slot_bytes = max(frame_bytes, BYTES_PER_PIXEL * ROOMY_PIXELS)
        folder = SHM_FOLDER if SHM_FOLDER.is_dir() else None
        fd, name = tempfile.mkstemp(prefix="ruth-frames-", dir=folder)
        try:
            os.ftruncate(fd, slot_bytes * slots)
            memory = mmap.mmap(fd, slot_bytes * slots)
        except OSError:
            os.close(fd)
            Path(name).unlink(missing_ok=True)
            raise
        os.close(fd)
        return cls(Path(name), slot_bytes, slots, memory)

    @classmethod
    def attach(cls, path: Path, slot_bytes: int, slots: int) -> FrameRing:
        """The ring another process made, mapped here; its name removed (raises OSError
        when it is gone)."""
        with open(path, "r+b") as file:
            memory = mmap.mmap(file.fileno(), slot_bytes * slots)
        try:
            path.unlink(missing_ok=True)
        except OSError:  # not while the maker has it open (Windows): it removes it itself
            pass
        return cls(path, slot_bytes, slots, memory)

    def slot(self, index: int, nbytes: int) -> memoryview:
        """The first ``nbytes`` of slot ``index`` (a view of the shared memory)."""
        if not 0 <= index < self.slots or not 0 <= nbytes <= self.slot_bytes:
            raise IndexError(f"slot {index} of {self.slots}, {nbytes} of {self.slot_bytes} bytes")
        start = index * self.slot_bytes
        return self._view[start:start + nbytes]

    def close(self) -> bool:
        """Unmap (and remove the name if still there); False while a view of a slot is
        still held somewhere (then the memory goes with the last of them)."""
        self.path.unlink(missing_ok=True)
        self._view.release()
        try:
            self._memory.close()
        except BufferError:
            return False
        return True


class SlotPool:
    """Which slots of the current ring are free, and rings retired (a larger frame needed
    a new one) until their slots have all come back."""

    def __init__(self, slots: int = SLOTS) -> None:
        self.slots = slots
        self.ring: FrameRing | None = None
        self._free: dict[str, list[int]] = {}  # by ring name
        self._rings: dict[str, FrameRing] = {}

    def take(self, frame_bytes: int) -> tuple[FrameRing, int] | None:
        """A free slot with room for ``frame_bytes`` (a new ring when the current is too
        small), or None while every slot is in use."""
        if self.ring is None or self.ring.slot_bytes < frame_bytes:
            old = self.ring
            self.ring = FrameRing.create(frame_bytes, self.slots)
            self._rings[self.ring.name] = self.ring
            self._free[self.ring.name] = list(range(self.slots))
            if old is not None:
                self._retire_if_done(old)
        free = self._free[self.ring.name]
        if not free:
            return None
        return self.ring, free.pop(0)

    def give_back(self, name: str, slot: int) -> None:
        free = self._free.get(name)
        if free is None or slot in free:
            return
        free.append(slot)
        ring = self._rings[name]
        if ring is not self.ring:
            self._retire_if_done(ring)

    def ring_of(self, name: str) -> FrameRing | None:
        return self._rings.get(name)

    def close(self) -> None:
        for ring in self._rings.values():
            ring.close()
        self._rings.clear()
        self._free.clear()
        self.ring = None

    def _retire_if_done(self, ring: FrameRing) -> None:
        if len(self._free[ring.name]) == ring.slots:
            ring.close()
            del self._rings[ring.name], self._free[ring.name]
