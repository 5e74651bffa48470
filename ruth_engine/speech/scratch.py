"""Private temporary folders for files Festival writes, on paths that never depend on the
user's environment being ASCII.

A path handed to Festival is a Scheme string, and Festival's reader takes ASCII only; a
TMPDIR with "ü", a quote, a backslash or a newline would make every synthesis fail. So the
folder is made below the first of TMPDIR, /tmp, /var/tmp and ~/.cache whose path is plain
printable ASCII, and its own name is ``ruth-`` and random letters.

``scratch_path`` hands out one file at a time in a folder made once per process (removed
at exit): making and removing a folder for every utterance cost 5-10 ms of the live
command-to-first-frame time on a loaded machine.
"""

from __future__ import annotations

import atexit
import itertools
import os
import shutil
import tempfile
import threading
from pathlib import Path

from ruth_engine.errors import FestivalError

_SAFE = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789/._-+~,@%")


def is_plain_path(path: str) -> bool:
    """Only letters, digits and ``/._-+~,@%``: nothing a Scheme string has to escape."""
    return bool(path) and all(c in _SAFE for c in path)


def scratch_dir() -> tempfile.TemporaryDirectory[str]:
    """A new private folder (mode 0700) on a plain ASCII path; removed on ``cleanup``."""
    for base in _candidates():
        if is_plain_path(base) and os.path.isdir(base) and os.access(base, os.W_OK | os.X_OK):
            try:
                return tempfile.TemporaryDirectory(prefix="ruth-", dir=base)
            except OSError:
                continue
    raise FestivalError("no folder for Festival's temporary files: TMPDIR, /tmp, /var/tmp and "
                        "~/.cache are missing, not writable or not plain ASCII paths; set "
                        "TMPDIR to a writable folder such as /tmp")


def _candidates() -> list[str]:
    found = [os.environ.get("TMPDIR", ""), "/tmp", "/var/tmp",
             str(Path.home() / ".cache")]
    return [os.path.abspath(p) for p in found if p]


_lock = threading.Lock()
_shared: tempfile.TemporaryDirectory[str] | None = None
_serial = itertools.count(1)


def scratch_path(name: str) -> Path:
    """A path ``NUMBER-name`` of its own in the process's private scratch folder, made on
    first use (and again if something removed it); the caller removes the file (the
    folder goes at exit in any case)."""
    global _shared
    with _lock:
        if _shared is None or not os.path.isdir(_shared.name):
            _shared = scratch_dir()
            atexit.register(shutil.rmtree, _shared.name, True)
        return Path(_shared.name) / f"{next(_serial)}-{name}"
