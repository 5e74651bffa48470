"""A Python client of a live RUTH (Qt-free): start one (``ruth live --headless`` as a child
process, or the window) or connect to one (``HOST:PORT`` or a Unix socket path), send
commands, iterate over its events.

    with LiveClient.start() as ruth:
        rid = ruth.send('say Hello there.')
        ruth.wait_for(rid, "finished")

Every line sent gets exactly one immediate reply, in order (``queued`` or ``error``, with
``seq``: the line's number on this connection), so :meth:`send` returns the request's id.
"""

from __future__ import annotations

import collections
import os
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import BinaryIO

from ruth_engine.errors import RuthError
from ruth_engine.live.events import LiveEvent, event_from_json

FINAL = ("finished", "interrupted", "error", "saved")  # no more events for the request after


class LiveClientError(RuthError):
    """The live RUTH went away, refused a command, or did not answer in time."""


class LiveClient:
    def __init__(self, reader: BinaryIO, writer: BinaryIO,
                 process: subprocess.Popen[bytes] | None = None,
                 sock: socket.socket | None = None) -> None:
        self._reader, self._writer = reader, writer
        self.process, self._sock = process, sock
        self._events: collections.deque[LiveEvent] = collections.deque()
        self._cond = threading.Condition()
        self._seq = 0
        self._by_seq: dict[int, LiveEvent] = {}
        self._closed = False
        self._thread = threading.Thread(target=self._read, name="ruth-client", daemon=True)
        self._thread.start()

    @classmethod
    def start(cls, args: Sequence[str] = (), headless: bool = True,
              stderr: int | None = None) -> LiveClient:
        """A new live RUTH as a child process (its log on our stderr unless told)."""
        command = [sys.executable, "-m", "ruth_engine", "live",
                   *(["--headless"] if headless else []), *args]
        process = subprocess.Popen(command, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                   stderr=stderr, env=dict(os.environ))
        assert process.stdin is not None and process.stdout is not None
        return cls(process.stdout, process.stdin, process=process)  # type: ignore[arg-type]

    @classmethod
    def connect(cls, address: str, token: str | None = None, timeout_s: float = 10.0) -> LiveClient:
        """``HOST:PORT`` (TCP) or the path of a Unix socket, tried until ``timeout_s``."""
        deadline = time.monotonic() + timeout_s
        while True:
            try:
                sock = _open(address)
                break
            except OSError as exc:
                if time.monotonic() > deadline:
                    raise LiveClientError(f"cannot connect to a live RUTH at {address}: {exc}")
                time.sleep(0.1)
        client = cls(sock.makefile("rb"), sock.makefile("wb"), sock=sock)
        if token is not None:
            client._write(f"token {token}")
        return client

    def __enter__(self) -> LiveClient:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # -- sending -------------------------------------------------------------------------

    def send(self, line: str, timeout_s: float = 10.0) -> int:
        """Send one command; its request id (LiveClientError if it was refused)."""
        first = self.send_line(line, timeout_s)
        if first.event == "error":
            raise LiveClientError(f"{first.command}: {first.get('message')}")
        return first.request_id

    def send_line(self, line: str, timeout_s: float = 10.0) -> LiveEvent:
        """Send one command; its immediate reply (``queued`` or ``error``)."""
        if "\n" in line or "\r" in line:
            raise LiveClientError("a command is one line: it may not hold a newline")
        if not line.strip() or line.lstrip().startswith("#"):
            raise LiveClientError("an empty line or a comment is no command (RUTH skips it)")
        with self._cond:
            self._seq += 1
            seq = self._seq
        self._write(line)
        with self._cond:
            if not self._cond.wait_for(lambda: seq in self._by_seq or self._closed, timeout_s):
                raise LiveClientError(f"no reply to {line[:40]!r} within {timeout_s} s")
            if seq not in self._by_seq:
                raise LiveClientError("the live RUTH went away")
            return self._by_seq.pop(seq)

    def _write(self, line: str) -> None:
        try:
            self._writer.write((line + "\n").encode("utf-8"))
            self._writer.flush()
        except (OSError, ValueError) as exc:
            raise LiveClientError(f"the live RUTH went away: {exc}") from exc

    def end_input(self) -> None:
        """Close our side: the live RUTH finishes its queue (and, on stdin, exits)."""
        try:
            self._writer.close()
        except OSError:
            pass
        if self._sock is not None:
            try:
                self._sock.shutdown(socket.SHUT_WR)
            except OSError:
                pass

    # -- receiving -----------------------------------------------------------------------

    def _read(self) -> None:
        try:
            for raw in self._reader:
                self._take(raw)
        except (OSError, ValueError):  # the connection was reset or closed: RUTH went away
            pass
        with self._cond:
            self._closed = True
            self._cond.notify_all()

    def _take(self, raw: bytes) -> None:
        try:
            event = event_from_json(raw.decode("utf-8"))
        except ValueError:
            return
        with self._cond:
            seq = event.get("seq")
            if isinstance(seq, int) and event.event in ("queued", "error"):
                self._by_seq[seq] = event
            self._events.append(event)
            self._cond.notify_all()

    def events(self, timeout_s: float | None = None) -> Iterator[LiveEvent]:
        """Every event, as it comes, until the live RUTH goes away (or ``timeout_s`` passes
        with nothing new)."""
        while True:
            with self._cond:
                if not self._cond.wait_for(lambda: self._events or self._closed, timeout_s):
                    return
                if not self._events:
                    return
                event = self._events.popleft()
            yield event

    def wait_for(self, request_id: int, *kinds: str, timeout_s: float = 60.0) -> LiveEvent:
        """The next event of ``kinds`` (default: any final one) for ``request_id``; events
        of other requests are kept for :meth:`events`. An error raises LiveClientError."""
        wanted = kinds or FINAL
        deadline = time.monotonic() + timeout_s
        with self._cond:
            while True:
                for event in self._events:
                    if event.request_id == request_id and (event.event in wanted
                                                           or event.event == "error"):
                        self._events.remove(event)
                        if event.event == "error" and "error" not in wanted:
                            raise LiveClientError(f"request {request_id} ({event.command}): "
                                                  f"{event.get('message')}")
                        return event
                left = deadline - time.monotonic()
                if self._closed or left <= 0:
                    raise LiveClientError(f"no {'/'.join(wanted)} for request {request_id}")
                self._cond.wait(left)

    def close(self, timeout_s: float = 30.0) -> int | None:
        """End the input and wait for a child RUTH to exit; its exit code."""
        self.end_input()
        code: int | None = None
        if self.process is not None:
            try:
                code = self.process.wait(timeout_s)
            except subprocess.TimeoutExpired:
                self.process.kill()
                code = self.process.wait()
        if self._sock is not None:
            try:
                self._sock.shutdown(socket.SHUT_RDWR)
            except OSError:
                pass
            self._sock.close()
        self._thread.join(2.0)
        self._reader.close()
        return code


def _open(address: str) -> socket.socket:
    host, sep, port = address.rpartition(":")
    if sep and port.isdigit() and not Path(address).exists():
        return socket.create_connection((host.strip("[]") or "127.0.0.1", int(port)))
    sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    sock.connect(address)
    return sock
