"""The loader thread (the paper's loader): prepares speech and schedules off the thread
that asked, one job at a time.

Requests are frozen (an id and a job); outcomes carry the id back, with the job's value
or its error message. Two policies: the workbench's (``supersede=True``: a request still
queued when a newer one arrives is never run, its outcome would be stale anyway) and
``ruth live``'s (every request in order, so the next utterance is prepared while the
current one plays). ``SyncLoader`` runs jobs at once, for tests and scripts.
"""

from __future__ import annotations

import queue
import threading
from collections.abc import Callable
from dataclasses import dataclass
from typing import Generic, TypeVar

T = TypeVar("T")


@dataclass(frozen=True)
class Request(Generic[T]):
    request_id: int
    job: Callable[[], T]


@dataclass(frozen=True)
class Outcome(Generic[T]):
    """What became of request ``request_id``: its value, or an error message."""

    request_id: int
    value: T | None = None
    error: str | None = None


def run_job(request: Request[T]) -> Outcome[T]:
    """Run one job; a failure becomes an outcome with its message, never an exception."""
    try:
        return Outcome(request.request_id, value=request.job())
    except Exception as exc:  # any engine error is reported to whoever asked
        return Outcome(request.request_id, error=f"{type(exc).__name__}: {exc}")


class Loader(Generic[T]):
    """One worker thread; ``on_outcome`` is called from that thread."""

    def __init__(self, on_outcome: Callable[[Outcome[T]], None], supersede: bool = True,
                 name: str = "ruth-loader") -> None:
        self._on_outcome = on_outcome
        self._supersede = supersede
        self._queue: queue.Queue[Request[T] | None] = queue.Queue()
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)
        self._thread.start()

    def submit(self, request: Request[T]) -> None:
        self._queue.put(request)

    def close(self, timeout_s: float = 5.0) -> None:
        self._queue.put(None)
        self._thread.join(timeout_s)

    def _run(self) -> None:
        while (request := self._next()) is not None:
            self._on_outcome(run_job(request))

    def _next(self) -> Request[T] | None:
        request = self._queue.get()
        if not self._supersede:
            return request
        while request is not None:  # the newest queued request (None to stop)
            try:
                newer = self._queue.get_nowait()
            except queue.Empty:
                return request
            request = newer
        return None


class SyncLoader(Generic[T]):
    """Runs each job in ``submit`` on the caller's thread."""

    def __init__(self, on_outcome: Callable[[Outcome[T]], None]) -> None:
        self._on_outcome = on_outcome

    def submit(self, request: Request[T]) -> None:
        self._on_outcome(run_job(request))

    def close(self, timeout_s: float = 5.0) -> None:
        pass
