"""``status`` while an utterance is being prepared: ``preparing`` with its id (the display
thread has taken it from the queue and waits for the loader), then ``idle``."""

from __future__ import annotations

import threading
import time

from ruth_engine.live.engine import LiveRuth
from ruth_engine.live.events import LiveEvent


def test_status_names_the_request_being_prepared() -> None:
    gate = threading.Event()

    def held_festival(markup: object) -> object:
        gate.wait(20)
        raise RuntimeError("no Festival in this test")

    live = LiveRuth(synthesiser=held_festival, max_queue=4)  # type: ignore[arg-type]
    try:
        events: list[LiveEvent] = []
        request = live.submit('synthesize ((hello ((accent "H*") (tone "L-L%"))))',
                              events.append)
        deadline = time.monotonic() + 10
        while live.status()["state"] != "preparing" and time.monotonic() < deadline:
            time.sleep(0.01)
        status = live.status()
        assert status["state"] == "preparing" and status["preparing"] == request
        assert status["queued"] == 0 and status["playing"] is None
        gate.set()
        deadline = time.monotonic() + 10
        while live.status()["state"] != "idle" and time.monotonic() < deadline:
            time.sleep(0.01)
        assert live.status()["state"] == "idle" and live.status()["preparing"] is None
        assert [e.event for e in events if e.request_id == request][-1] == "error"
    finally:
        gate.set()
        live.close()
