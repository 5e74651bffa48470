"""The live RUTH's threads without Festival: requests in order, frames on schedule,
interrupt dropping the queue and the face back at rest, save, limits."""

from __future__ import annotations

import queue
import time
from pathlib import Path

import pytest

from ruth_engine.live.commands import Play, parse_command
from ruth_engine.live.engine import REST_SECONDS, LiveRuth, PlaySpan
from ruth_engine.live.events import LiveEvent, event_from_json
from ruth_engine.live.prepare import prepare
from ruth_engine.live.transport import Transport
from live_fixtures import play_line
from fake_time import FakeTime


class Replies:
    """Every event, kept until a test takes it (events of one request stay in order)."""

    def __init__(self) -> None:
        self.events: queue.Queue[LiveEvent] = queue.Queue()
        self.kept: list[LiveEvent] = []

    def __call__(self, event: LiveEvent) -> None:
        self.events.put(event_from_json(event.to_json()))  # as a client reads it

    def next(self, request_id: int, kind: str, timeout: float = 10.0) -> LiveEvent:
        deadline = time.monotonic() + timeout
        while True:
            for event in self.kept:
                if event.request_id == request_id and event.event in (kind, "error"):
                    self.kept.remove(event)
                    assert event.event == kind, event
                    return event
            left = deadline - time.monotonic()
            if left <= 0:
                raise AssertionError(f"no {kind} for {request_id}; came: "
                                     + "; ".join(e.to_json() for e in self.kept))
            try:
                self.kept.append(self.events.get(timeout=left))
            except queue.Empty:
                pass


def no_festival(markup: object) -> object:
    raise AssertionError("these tests need no Festival")


@pytest.fixture
def live() -> LiveRuth:
    ruth = LiveRuth(synthesiser=no_festival, max_queue=4)  # type: ignore[arg-type]
    yield ruth  # type: ignore[misc]
    ruth.close()


def test_requests_play_in_order_on_the_clock(live: LiveRuth, tmp_path: Path) -> None:
    replies = Replies()
    first = live.submit(play_line(tmp_path, "mm-hmm"), replies)
    second = live.submit(play_line(tmp_path, "hm-question"), replies)
    assert replies.next(first, "queued") and replies.next(second, "queued")
    a0, a1 = replies.next(first, "started"), replies.next(first, "finished")
    b0, b1 = replies.next(second, "started"), replies.next(second, "finished")
    assert a1.wall <= b0.wall and b0.wall - a1.wall < 0.05  # prepared while the first played
    duration = a0.get("duration")
    assert abs((a1.wall - a0.wall) - duration) < 0.06 and abs(a1.t - duration) < 1e-3
    assert a1.get("frames") >= 0.6 * duration * live.fps  # frames evaluated on schedule
    assert b1.t > 0.5 and live.latest_frame().request_id == second


def test_interrupt_stops_drops_the_queue_and_returns_to_rest(live: LiveRuth, tmp_path: Path) -> None:
    replies = Replies()
    playing = live.submit(play_line(tmp_path, "uh-huh", stretch=4.0), replies)
    waiting = live.submit(play_line(tmp_path, "mm"), replies)
    replies.next(playing, "started")
    time.sleep(0.5)
    assert live.latest_frame().request_id == playing
    sent = time.monotonic()
    stop = live.submit("interrupt", replies)
    dropped = replies.next(waiting, "interrupted")
    stopped = replies.next(playing, "interrupted")
    assert time.monotonic() - sent < 0.1
    assert dropped.get("dropped") is True and 0.4 < stopped.get("played") < 0.75
    assert replies.next(stop, "finished").get("dropped") == 1
    time.sleep(REST_SECONDS + 0.05)
    frame = live.latest_frame()
    assert frame.request_id == 0 and frame.params.jaw == 0.0 and frame.params.blink == 0.0
    assert live.status()["state"] == "idle"


def test_save_then_canned_replays_it(live: LiveRuth, tmp_path: Path) -> None:
    replies = Replies()
    nothing = live.submit(f"save {tmp_path / 'none'}", replies)
    assert "nothing to save" in replies.next(nothing, "error").get("message")
    assert not (tmp_path / "none").exists()
    played = live.submit(play_line(tmp_path, "yeah"), replies)
    saved = live.submit(f"save {tmp_path / 'kept'}", replies)
    duration = replies.next(played, "started").get("duration")
    assert replies.next(saved, "saved").get("files") == ["schedule.json", "speech.wav"]
    canned = live.submit(f"canned {tmp_path / 'kept'}", replies)
    start, end = replies.next(canned, "started"), replies.next(canned, "finished")
    assert start.get("duration") == duration and abs(end.wall - start.wall - duration) < 0.06


def test_limits_and_errors_leave_it_running(live: LiveRuth, tmp_path: Path) -> None:
    replies = Replies()
    long_line = live.submit("say " + "la " * 30000, replies)
    assert "line too long" in replies.next(long_line, "error").get("message")
    missing = live.submit(f"canned {tmp_path / 'nowhere'}", replies)
    assert "nowhere" in replies.next(missing, "error").get("message")
    ids = [live.submit(play_line(tmp_path, "mm", stretch=3.0), replies) for _ in range(6)]
    refused = [i for i in ids if _first(replies, i).event == "error"]
    assert len(refused) >= 1  # at most 4 may wait
    live.submit("interrupt", replies)
    status = live.submit("status", replies)
    assert replies.next(status, "finished").get("queued") == 0


def _first(replies: Replies, request_id: int) -> LiveEvent:
    while True:
        for event in replies.kept:
            if event.request_id == request_id:
                return event
        replies.kept.append(replies.events.get(timeout=5))


def test_a_span_the_client_holds_plays_through_the_same_queue(tmp_path: Path) -> None:
    """``play_span``, the editing window's entrance: a span of an animation it holds, on the
    same queue, clock and events; a new span replaces what plays; with ``own_face`` the
    display thread keeps the clock only (no frames, no blend to rest)."""
    fake = FakeTime()
    live = LiveRuth(synthesiser=no_festival, transport=Transport(source=fake),  # type: ignore[arg-type]
                    warm_up=False)
    try:
        replies = Replies()
        command = parse_command(play_line(tmp_path, "uh-huh"))
        assert isinstance(command, Play)
        prepared = prepare(command, no_festival)  # type: ignore[arg-type]
        frames = live.latest_frame().index
        looping = live.play_span(PlaySpan(prepared, 0.2, 0.6, loop=True, own_face=True), replies)
        assert live.clock.playing and live.clock.now() == pytest.approx(0.2)  # started
        assert replies.next(looping, "queued").command == "play"
        assert replies.next(looping, "started").get("duration") == pytest.approx(0.4)
        fake.t += 0.5
        assert live.clock.now() == pytest.approx(0.3)  # wrapped back: 0.2 + (0.5 mod 0.4)
        assert live.status()["playing"] == looping
        assert live.latest_frame().index == frames  # its client draws the face

        once = live.play_span(PlaySpan(prepared, 0.0, 0.25), replies)
        stopped = replies.next(looping, "interrupted")
        assert stopped.get("played") == pytest.approx(0.3) and stopped.get("rest_in") == 0.0
        assert replies.next(once, "started") and live.clock.now() == pytest.approx(0.0)
        fake.t += 1.0
        done = replies.next(once, "finished")
        assert done.t == pytest.approx(0.25) and done.get("frames") >= 1
        assert live.latest_frame().request_id == once
    finally:
        live.close()
