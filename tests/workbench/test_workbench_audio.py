"""The sound thread's logic on a fake sink: small units, interruption at once, and the
animation clock following the sound the sink has played (stalls included)."""

from __future__ import annotations

import numpy as np
import pytest

from ruth_engine.live.clock import AnimationClock
from ruth_engine.live.sound import TAIL_SECONDS, PlayedTime, SoundFeed, SoundPlayer, pcm16
from fake_time import FakeTime

RATE = 16000


class FakeSink:
    """Plays at rate 1 on fake time after ``stall`` seconds, holding ``capacity`` bytes; like
    a sound server, counts as processed ``burst`` seconds more than it has played."""

    def __init__(self, time: FakeTime, capacity: int = 3200, stall: float = 0.0,
                 burst: float = 0.0) -> None:
        self.time = time
        self.capacity = capacity
        self.stall = stall
        self.burst = burst
        self.begun_at: float | None = None
        self.written = bytearray()
        self.heard_at_end = 0.0
        self.runs = 0
        self.ended = 0

    def begin(self, sample_rate_hz: int) -> None:
        assert sample_rate_hz == RATE
        self.begun_at, self.written = self.time.t, bytearray()
        self.runs += 1

    def end(self) -> None:
        self.heard_at_end = self.heard_seconds()
        self.begun_at = None
        self.ended += 1

    def _played_bytes(self) -> int:
        if self.begun_at is None:
            return 0
        flowing = max(0.0, self.time.t - self.begun_at - self.stall)
        return min(len(self.written), 2 * round(flowing * RATE))

    def bytes_free(self) -> int:  # the client's buffer: what the server has not taken
        return self.capacity - (len(self.written) - 2 * round(self.processed_seconds() * RATE))

    def write(self, data: bytes) -> int:
        assert len(data) <= self.bytes_free()
        self.written += data
        return len(data)

    def heard_seconds(self) -> float:
        if self.begun_at is None:
            return self.heard_at_end
        return self._played_bytes() / 2 / RATE

    def processed_seconds(self) -> float:
        if self._played_bytes() == 0:
            return 0.0
        return min(len(self.written) / 2 / RATE, self.heard_seconds() + self.burst)

    def drained(self) -> bool:
        return self.processed_seconds() * 2 * RATE >= len(self.written)


def tone(seconds: float, hz: float = 220.0) -> np.ndarray:
    t = np.arange(round(seconds * RATE)) / RATE
    return (0.5 * np.sin(2 * np.pi * hz * t)).astype(np.float32)


@pytest.fixture
def fake() -> FakeTime:
    return FakeTime(50.0)


def run(player: SoundPlayer, fake: FakeTime, seconds: float, clock: AnimationClock | None = None,
        step: float = 0.005) -> list[tuple[float, float]]:
    """Tick the player every ``step`` s; (seconds heard, clock) at each tick."""
    seen = []
    for _ in range(round(seconds / step)):
        fake.t += step
        player.tick()
        if clock is not None:
            seen.append((player.sink.heard_seconds(), clock.now()))  # type: ignore[attr-defined]
    return seen


def test_the_sink_gets_20_ms_units_and_never_more_than_it_holds(fake: FakeTime) -> None:
    sink = FakeSink(fake, capacity=3200)  # 100 ms
    player = SoundPlayer(sink, PlayedTime(fake), monotonic=fake)
    player.play(1, tone(1.0), RATE, 0.0, 1.0)
    assert len(sink.written) == 2 * 5 * 320  # filled with five 20 ms units at once
    run(player, fake, 0.5)
    assert player.units_written == pytest.approx(5 + 0.5 / 0.02, abs=1)
    assert sink.bytes_free() >= 0


def test_the_sound_sent_is_the_span_asked_for_then_silence(fake: FakeTime) -> None:
    sink = FakeSink(fake, capacity=1 << 30)
    samples = tone(2.0)
    SoundPlayer(sink, PlayedTime(fake), monotonic=fake).play(1, samples, RATE, 0.5, 1.25)
    speech = pcm16(samples[8000:20000])
    assert bytes(sink.written[:len(speech)]) == speech
    assert sink.written[len(speech):] == bytes(2 * round(TAIL_SECONDS * RATE))


def test_stop_is_at_once(fake: FakeTime) -> None:
    sink = FakeSink(fake)
    player = SoundPlayer(sink, PlayedTime(fake), monotonic=fake)
    player.play(1, tone(3.0), RATE, 0.0, 3.0)
    run(player, fake, 0.3)
    written = len(sink.written)
    player.stop()
    assert sink.ended == 1 and not player.playing
    run(player, fake, 0.3)
    assert len(sink.written) == written  # nothing more sent


def test_the_clock_follows_the_played_sound_through_a_stall(fake: FakeTime) -> None:
    sink = FakeSink(fake, stall=0.8)
    played = PlayedTime(fake)
    player = SoundPlayer(sink, played, monotonic=fake)
    clock = AnimationClock(played)
    player.play(played.new_run(), tone(2.0), RATE, 1.0, 3.0)
    clock.play(1.0, 3.0)
    seen = run(player, fake, 0.7, clock)
    assert all(t == 1.0 for _, t in seen)  # nothing heard yet: the face waits
    seen = run(player, fake, 1.0, clock)
    for heard, t in seen:
        assert abs(t - (1.0 + heard)) <= 0.021  # at most the smoothing ahead, a tick behind
    assert seen[-1][1] == pytest.approx(1.0 + 0.9, abs=0.03)


def test_the_sinks_lead_is_taken_off(fake: FakeTime) -> None:
    sink = FakeSink(fake, stall=0.3, burst=0.12)  # a sound server's start-up burst
    played = PlayedTime(fake)
    player = SoundPlayer(sink, played, monotonic=fake)
    clock = AnimationClock(played)
    player.play(played.new_run(), tone(2.0), RATE, 0.0, 2.0)
    clock.play(0.0, 2.0)
    seen = run(player, fake, 2.5, clock)
    assert player.lead == pytest.approx(0.12, abs=0.006)
    assert max(abs(t - heard) for heard, t in seen if t < 2.0) <= 0.021
    end = next(i for i, (_, t) in enumerate(seen) if t >= 2.0)
    assert seen[end][0] == pytest.approx(2.0, abs=0.01)  # the end when the end is heard


def test_the_clock_reaches_the_end_when_the_sound_has_drained(fake: FakeTime) -> None:
    sink = FakeSink(fake, stall=0.2)
    played = PlayedTime(fake)
    player = SoundPlayer(sink, played, monotonic=fake)
    clock = AnimationClock(played)
    player.play(played.new_run(), tone(1.0), RATE, 0.0, 1.0)
    clock.play(0.0, 1.0)
    run(player, fake, 1.5)
    assert not player.playing
    assert clock.now() == 1.0 and not clock.playing


def test_a_stopped_run_never_moves_the_clock_again(fake: FakeTime) -> None:
    played = PlayedTime(fake)
    run1 = played.new_run()
    played.report(run1, 0.5)
    played.end_run()
    held = played()
    played.report(run1, 0.9)  # late, from the stopped run
    fake.t += 1.0
    assert played() == held
    run2 = played.new_run()
    assert played() == held  # a new run starts from there
    played.report(run2, 0.25)
    assert played() == pytest.approx(held + 0.25)


def test_played_time_never_goes_back(fake: FakeTime) -> None:
    played = PlayedTime(fake, smoothing=0.02)
    run = played.new_run()
    played.report(run, 0.1)
    fake.t += 0.05
    ahead = played()
    assert ahead == pytest.approx(0.12)
    played.report(run, 0.11)  # the sink reports less than we already showed
    assert played() == ahead


def test_loop_sends_the_span_again_and_again(fake: FakeTime) -> None:
    feed = SoundFeed(np.arange(10, dtype=np.float32), 10, 0.2, 0.5, loop=True)
    units = [feed.next_unit(2).tolist() for _ in range(4)]
    assert units == [[2, 3], [4, 2], [3, 4], [2, 3]]
    assert not feed.exhausted


def test_a_span_past_the_speech_is_padded_with_silence() -> None:
    feed = SoundFeed(np.ones(10, np.float32), 10, 0.5, 1.5)
    assert feed.next_unit(20).tolist() == [1.0] * 5 + [0.0] * 5
    assert feed.exhausted
