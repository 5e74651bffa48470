"""The workbench's loader: the engine's loader thread (``ruth_engine.live.loader``, shared
with ``ruth live``) with the workbench's policy: a request still queued when a newer one
arrives is never run, its reply would be stale anyway. Replies are the document's
:class:`~workbench.document.Reply`. ``SyncLoader`` runs jobs at once, for tests and scripts.
"""

from __future__ import annotations

from collections.abc import Callable

from ruth_engine.live import loader as engine
from workbench.document import Loaded, Reply

Job = Callable[[], Loaded]
ReplyHandler = Callable[[Reply], None]
Request = engine.Request[Loaded]


def _reply(outcome: engine.Outcome[Loaded]) -> Reply:
    return Reply(outcome.request_id, loaded=outcome.value, error=outcome.error)


def run_job(request: Request) -> Reply:
    """Run one job; a failure becomes a reply with its message, never an exception."""
    return _reply(engine.run_job(request))


class Loader:
    """One worker thread; ``on_reply`` is called from that thread."""

    def __init__(self, on_reply: ReplyHandler) -> None:
        self._loader: engine.Loader[Loaded] = engine.Loader(
            lambda outcome: on_reply(_reply(outcome)), supersede=True)

    def submit(self, request: Request) -> None:
        self._loader.submit(request)

    def close(self, timeout_s: float = 5.0) -> None:
        self._loader.close(timeout_s)


class SyncLoader:
    """Runs each job in ``submit`` on the caller's thread."""

    def __init__(self, on_reply: ReplyHandler) -> None:
        self._on_reply = on_reply

    def submit(self, request: Request) -> None:
        self._on_reply(run_job(request))

    def close(self, timeout_s: float = 5.0) -> None:
        pass
