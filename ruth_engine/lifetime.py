"""Worker processes that die with their parent (``ruth batch``'s pool).

A pool worker whose parent is killed (kill -9, the OOM killer) would otherwise run its item
to the end, and its Festival child with it. Two guards, both set up by
:func:`die_with_parent` as the pool's initializer:

- Linux: ``prctl(PR_SET_PDEATHSIG, SIGKILL)``, so the kernel kills the worker the moment the
  parent goes;
- everywhere: a daemon thread that sees the parent's pid change (the worker re-parented)
  and ends the worker within :data:`WATCH_S`.

Each worker's Festival child reads its requests from a pipe, so it ends when the worker does.
"""

from __future__ import annotations

import ctypes
import os
import signal
import sys
import threading
import time

PR_SET_PDEATHSIG = 1
WATCH_S = 0.5


def die_with_parent(parent_pid: int) -> None:
    """Make this process end when ``parent_pid`` (its parent) ends."""
    _death_signal()
    if os.getppid() != parent_pid:  # the parent died before this line ran
        os._exit(1)
    threading.Thread(target=_watch, args=(parent_pid,), name="parent-watch", daemon=True).start()


def _death_signal() -> None:
    if not sys.platform.startswith("linux"):
        return
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
    except (OSError, AttributeError):
        pass  # the watch thread still ends the worker


def _watch(parent_pid: int) -> None:
    while os.getppid() == parent_pid:
        time.sleep(WATCH_S)
    os._exit(1)
