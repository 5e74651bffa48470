"""The shared memory between the display process and the window (workbench.framering)."""

from __future__ import annotations

import numpy as np
import pytest

from workbench.framering import FrameRing, SlotPool

FRAME = 4 * 64 * 48


def test_a_slot_written_by_one_mapping_is_read_by_the_other() -> None:
    ring = FrameRing.create(FRAME, slots=3)
    other = FrameRing.attach(ring.path, ring.slot_bytes, ring.slots)
    assert not ring.path.exists()  # the name goes once the display process has it mapped
    np.frombuffer(other.slot(1, FRAME), np.uint8)[:] = 7
    assert set(bytes(ring.slot(1, FRAME))) == {7}
    assert set(bytes(ring.slot(0, FRAME))) == {0}  # the other slots untouched
    assert set(bytes(ring.slot(2, FRAME))) == {0}
    assert other.close() and ring.close()


def test_a_slot_out_of_the_ring_is_refused() -> None:
    ring = FrameRing.create(FRAME, slots=2)
    with pytest.raises(IndexError, match="slot 2 of 2"):
        ring.slot(2, FRAME)
    with pytest.raises(IndexError, match=f"{ring.slot_bytes + 1} of {ring.slot_bytes} bytes"):
        ring.slot(0, ring.slot_bytes + 1)
    assert ring.close()


def test_a_ring_whose_slot_is_still_viewed_stays_mapped() -> None:
    ring = FrameRing.create(FRAME, slots=2)
    held = ring.slot(0, FRAME)
    assert not ring.close()  # (a QImage of the last frame shown, say)
    assert not ring.path.exists()
    held[0] = 1  # still memory, not a crash
    held.release()


def test_the_pool_lends_each_slot_once_until_it_comes_back() -> None:
    pool = SlotPool(slots=3)
    taken = [pool.take(FRAME) for _ in range(3)]
    assert all(t is not None for t in taken)
    assert sorted(slot for _, slot in taken) == [0, 1, 2]  # type: ignore[misc]
    assert pool.take(FRAME) is None
    ring, slot = taken[1]  # type: ignore[misc]
    pool.give_back(ring.name, slot)
    pool.give_back(ring.name, slot)  # twice: still one slot
    assert pool.take(FRAME) == (ring, slot)
    assert pool.take(FRAME) is None
    pool.close()
    assert not ring.path.exists()


def test_a_larger_frame_gets_a_new_ring_and_the_old_goes_when_its_slots_are_back() -> None:
    pool = SlotPool(slots=2)
    first = pool.take(FRAME)
    assert first is not None
    old, slot = first
    larger = old.slot_bytes + 4
    second = pool.take(larger)
    assert second is not None and second[0] is not old and second[0].slot_bytes >= larger
    assert pool.ring_of(old.name) is old  # a frame of it is still on its way or shown
    pool.give_back(old.name, slot)
    assert pool.ring_of(old.name) is None
    pool.close()
