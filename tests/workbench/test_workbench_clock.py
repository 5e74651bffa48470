"""The animation clock on a fake time source."""

from __future__ import annotations

import pytest

from ruth_engine.live.clock import AnimationClock
from fake_time import FakeTime


@pytest.fixture
def fake() -> FakeTime:
    return FakeTime(100.0)


def test_play_advances_with_the_source(fake: FakeTime) -> None:
    clock = AnimationClock(fake)
    clock.play(1.0, 4.0)
    fake.t += 0.25
    assert clock.now() == pytest.approx(1.25)
    assert clock.playing


def test_stopped_clock_holds_its_time(fake: FakeTime) -> None:
    clock = AnimationClock(fake)
    clock.play(0.0, 4.0)
    fake.t += 1.5
    clock.stop()
    fake.t += 10.0
    assert clock.now() == pytest.approx(1.5)
    assert not clock.playing


def test_the_end_stops_the_clock_at_the_end(fake: FakeTime) -> None:
    clock = AnimationClock(fake)
    clock.play(2.0, 3.0)
    fake.t += 5.0
    assert clock.now() == 3.0
    assert not clock.playing


def test_loop_wraps_back_to_the_start(fake: FakeTime) -> None:
    clock = AnimationClock(fake)
    clock.play(2.0, 3.0, loop=True)
    fake.t += 2.25
    assert clock.now() == pytest.approx(2.25)
    assert clock.playing


def test_seek_while_playing_goes_on_from_there(fake: FakeTime) -> None:
    clock = AnimationClock(fake)
    clock.play(0.0, 4.0)
    fake.t += 1.0
    clock.seek(3.0)
    fake.t += 0.5
    assert clock.now() == pytest.approx(3.5)


def test_an_empty_span_is_refused(fake: FakeTime) -> None:
    with pytest.raises(ValueError, match="nothing to play between 2 and 2 s"):
        AnimationClock(fake).play(2, 2)
