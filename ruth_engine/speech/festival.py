"""A persistent Festival child process, owned by the project.

One ``festival --pipe`` process loads the RUTH layer (``data/ruth.scm``) once and then
answers requests; starting Festival costs 0.2-0.4 s, a kal sentence 10 ms. Every reply
line is ``RUTH<TAB>id<TAB>KIND<TAB>fields...`` and each request ends with an END line, so
a SIOD error inside a request still ends the request. If Festival is missing, hangs or
dies, :class:`FestivalError` says so, and the next request starts a fresh process.
"""

from __future__ import annotations

import itertools
import os
import queue
import shutil
import subprocess
import threading
import time
from collections import deque
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import NoReturn

from ruth_engine.errors import FestivalError

RUTH_SCM = Path(str(resources.files("ruth_engine") / "data" / "ruth.scm"))
START_TIMEOUT_S = 20.0
STALL_S = 5.0  # no reply line and no CPU time used for this long: Festival is hung
POLL_S = 0.25
INSTALL_HINT = "install it with `make setup` (Debian: apt-get install festival festlex-cmu ...)"

Reply = list[list[str]]  # the fields after "RUTH<TAB>id<TAB>", one list per line


@dataclass(frozen=True)
class Ticket:
    """A request sent (:meth:`FestivalProcess.send`) whose reply is still to be read."""

    request_id: str
    started: int  # the child it went to (FestivalProcess.started when sent)


class FestivalProcess:
    """Talks to one Festival child; restarts it after any failure."""

    def __init__(self, executable: str = "festival", stall_s: float | None = None) -> None:
        self.executable = executable
        self.stall_s = STALL_S if stall_s is None else stall_s
        self._proc: subprocess.Popen[bytes] | None = None
        self._lines: queue.Queue[str | None] = queue.Queue()
        self._stderr: deque[str] = deque(maxlen=40)
        self._ids = itertools.count(1)
        self._lock = threading.RLock()
        self._loading = False  # started, its "ready" line not yet read
        self.started = 0  # how many children were started: a new one knows nothing of the last

    def __enter__(self) -> FestivalProcess:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def running(self) -> bool:
        return self._proc is not None and self._proc.poll() is None

    def request(self, call: str, timeout_s: float = 30.0) -> Reply:
        """Run one Scheme call of the RUTH layer and return its reply lines.

        The request is framed by ``(ruth_begin "N")`` and ``(ruth_end)``, so ``call`` is
        sent as it is: the id never has to be spliced into text that holds user data.
        """
        with self._lock:  # (no other request between this one's sending and its reply)
            return self.reply(self.send(call), timeout_s)

    def send(self, call: str) -> Ticket:
        """Send one call now and return at once (Festival works on it meanwhile);
        :meth:`reply` waits for its answer. Tickets are replied to in the order sent: a
        reply passes over the answers of requests sent before it (stale ones)."""
        with self._lock:
            if not self.running:
                self._spawn()
            request_id = str(next(self._ids))
            self._send(f'(ruth_begin "{request_id}")\n{call}\n(ruth_end)\n')
            return Ticket(request_id, self.started)

    def reply(self, ticket: Ticket, timeout_s: float = 30.0) -> Reply:
        """The reply lines of the request ``ticket`` was sent as."""
        with self._lock:
            if ticket.started != self.started or not self.running:
                raise FestivalError("Festival was stopped after the request was sent (a "
                                    "failure, or another voice); the next request starts "
                                    "a fresh Festival.")
            if self._loading:
                self._collect("ready", START_TIMEOUT_S)
                self._loading = False
            return self._collect(ticket.request_id, timeout_s)

    def start(self, preload: str = "") -> None:
        """Start Festival now without waiting: it loads while the caller works.

        ``preload``: Scheme calls with no reply (e.g. selecting a voice) to run right away.
        """
        with self._lock:
            if not self.running:
                self._spawn()
                if preload:
                    self._send(preload + "\n")

    def close(self) -> None:
        with self._lock:
            self._stop()

    def stderr_tail(self) -> str:
        return "\n".join(self._stderr)

    # -- process management -------------------------------------------------------------

    def _spawn(self) -> None:
        path = shutil.which(self.executable)
        if path is None:
            raise FestivalError(f"Festival is not installed ({self.executable!r} not found); "
                                + INSTALL_HINT)
        self._lines = queue.Queue()
        self._stderr.clear()
        env = dict(os.environ, LC_ALL="C")
        self._proc = subprocess.Popen(
            [path, "--pipe", str(RUTH_SCM)], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
            stderr=subprocess.PIPE, env=env, start_new_session=True,
        )
        threading.Thread(target=self._read_stdout, args=(self._proc,), daemon=True).start()
        threading.Thread(target=self._read_stderr, args=(self._proc,), daemon=True).start()
        self._loading = True
        self.started += 1

    def _stop(self) -> None:
        proc, self._proc = self._proc, None
        self._loading = False
        if proc is None:
            return
        if proc.poll() is None:
            proc.kill()
        proc.wait(timeout=5)
        for stream in (proc.stdin, proc.stdout, proc.stderr):
            if stream is not None:
                stream.close()

    def _send(self, text: str) -> None:
        assert self._proc is not None and self._proc.stdin is not None
        try:
            self._proc.stdin.write(text.encode("ascii"))
            self._proc.stdin.flush()
        except (BrokenPipeError, OSError) as exc:
            self._fail(f"Festival died before it could take a request ({exc})")

    def _collect(self, request_id: str, timeout_s: float) -> Reply:
        """The reply to ``request_id``. A watchdog on progress: Festival that writes nothing
        for :data:`STALL_S` while it uses no CPU (stopped, or blocked) is hung, and is
        stopped then; ``timeout_s`` only bounds a Festival that keeps computing."""
        reply: Reply = []
        deadline = time.monotonic() + timeout_s
        watch = _Progress(self._proc.pid if self._proc is not None else None)
        while True:
            try:
                line = self._lines.get(timeout=POLL_S)
            except queue.Empty:
                if time.monotonic() > deadline:
                    self._fail(f"Festival did not answer within {timeout_s:.0f} s and was stopped")
                stalled = watch.stalled_s()
                if stalled >= self.stall_s:
                    self._fail(f"Festival stopped making progress (no answer and no CPU use "
                               f"for {stalled:.0f} s) and was stopped")
                continue
            watch.answered()
            if line is None:
                self._fail("Festival died")
            fields = line.split("\t")
            if len(fields) < 3 or fields[0] != "RUTH" or fields[1] != request_id:
                continue
            if fields[2] == "END":
                return reply
            reply.append(fields[2:])

    def _fail(self, what: str) -> NoReturn:
        code = None if self._proc is None else self._proc.poll()
        self._stop()
        detail = f" (exit code {code})" if code is not None else ""
        tail = self.stderr_tail()
        message = f"{what}{detail}; the next request starts a fresh Festival."
        if tail:
            message += f"\nFestival said:\n{tail}"
        raise FestivalError(message)

    def _read_stdout(self, proc: subprocess.Popen[bytes]) -> None:
        assert proc.stdout is not None
        lines = self._lines
        for raw in proc.stdout:
            lines.put(raw.decode("utf-8", "replace").rstrip("\r\n"))
        lines.put(None)

    def _read_stderr(self, proc: subprocess.Popen[bytes]) -> None:
        assert proc.stderr is not None
        for raw in proc.stderr:
            self._stderr.append(raw.decode("utf-8", "replace").rstrip())


class _Progress:
    """How long a child has shown no sign of work: no reply line, no CPU time, not runnable.

    Reads ``/proc/PID/stat`` (state, utime, stime); where there is no /proc, a child that
    does not answer is taken to be working (the request's timeout still bounds it).
    """

    def __init__(self, pid: int | None) -> None:
        self.pid = pid
        self._since = time.monotonic()
        self._cpu = self._sample()

    def answered(self) -> None:
        self._since = time.monotonic()

    def stalled_s(self) -> float:
        now, sample = time.monotonic(), self._sample()
        if sample is None or sample[0] in "RD" or sample[1] != (self._cpu or ("", -1))[1]:
            self._since, self._cpu = now, sample  # running, or used CPU since last look
            return 0.0
        return now - self._since

    def _sample(self) -> tuple[str, int] | None:
        if self.pid is None:
            return None
        try:
            with open(f"/proc/{self.pid}/stat", "rb") as handle:
                fields = handle.read().rsplit(b")", 1)[1].split()
        except (OSError, IndexError):
            return None
        # after the command: state, ppid, ..., utime (14th field) and stime (15th)
        return fields[0].decode("ascii", "replace"), int(fields[11]) + int(fields[12])
