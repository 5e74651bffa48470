"""The loader thread: prepares speech and schedule off the GUI thread (the paper's loader).

Requests are frozen (an id and a job); replies carry the id back. A request still queued
when a newer one arrives is never run: its reply would be stale anyway. ``SyncLoader``
runs jobs at once, for tests and for scripts.
"""

from __future__ import annotations

import queue
import threading
from collections.abc import Callable
from dataclasses import dataclass

from workbench.document import Loaded, Reply

Job = Callable[[], Loaded]
ReplyHandler = Callable[[Reply], None]


@dataclass(frozen=True)
class Request:
    request_id: int
    job: Job


def run_job(request: Request) -> Reply:
    """Run one job; a failure becomes a reply with its message, never an exception."""
    try:
        return Reply(request.request_id, loaded=request.job())
    except Exception as exc:  # any engine error is reported on the status bar
        return Reply(request.request_id, error=f"{type(exc).__name__}: {exc}")


class Loader:
    """One worker thread; ``on_reply`` is called from that thread."""

    def __init__(self, on_reply: ReplyHandler) -> None:
        self._on_reply = on_reply
        self._queue: queue.Queue[Request | None] = queue.Queue()
        self._thread = threading.Thread(target=self._run, name="ruth-loader", daemon=True)
        self._thread.start()

    def submit(self, request: Request) -> None:
        self._queue.put(request)

    def close(self, timeout_s: float = 5.0) -> None:
        self._queue.put(None)
        self._thread.join(timeout_s)

    def _run(self) -> None:
        while (request := self._latest(self._queue.get())) is not None:
            self._on_reply(run_job(request))

    def _latest(self, request: Request | None) -> Request | None:
        """The newest queued request (None to stop): older ones are superseded."""
        while request is not None:
            try:
                newer = self._queue.get_nowait()
            except queue.Empty:
                return request
            request = newer
        return None


class SyncLoader:
    """Runs each job in ``submit`` on the caller's thread."""

    def __init__(self, on_reply: ReplyHandler) -> None:
        self._on_reply = on_reply

    def submit(self, request: Request) -> None:
        self._on_reply(run_job(request))

    def close(self, timeout_s: float = 5.0) -> None:
        pass
