"""Where a live RUTH's commands come from: standard input and local connections, one
command a line; each source's replies go back to it, one JSON object a line.

Connections: ``--listen 127.0.0.1:PORT`` (TCP, loopback only unless ``--allow-remote``
with a ``--token`` that every connection must send first, as ``token SECRET``) and
``--socket PATH`` (a Unix socket, mode 0600). Lines longer than
``MAX_LINE_BYTES`` are refused with an error and skipped to their end.
"""

from __future__ import annotations

import hmac
import ipaddress
import os
import socket
import sys
import threading
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import BinaryIO

from ruth_engine.errors import RuthError
from ruth_engine.live.commands import MAX_LINE_BYTES
from ruth_engine.live.engine import LiveRuth
from ruth_engine.live.events import LiveEvent


class ListenError(RuthError):
    """An address that cannot or may not be listened on."""


class TooLong:
    """A line that went past the limit (its text is not kept)."""

    def __init__(self, size: int) -> None:
        self.size = size


class LineWriter:
    """Events to one stream as JSON lines; a closed stream is noticed, never raised."""

    def __init__(self, stream: BinaryIO) -> None:
        self._stream = stream
        self._lock = threading.Lock()
        self.closed = False

    def send(self, event: LiveEvent) -> None:
        data = (event.to_json() + "\n").encode("utf-8")
        with self._lock:
            if self.closed:
                return
            try:
                self._stream.write(data)
                self._stream.flush()
            except (OSError, ValueError):
                self.closed = True


def read_lines(stream: BinaryIO | FdLines,
               limit: int = MAX_LINE_BYTES) -> Iterator[str | TooLong]:
    """Lines without their newline (UTF-8, bad bytes replaced); a line over ``limit`` bytes
    is one :class:`TooLong`, and the rest of it is skipped."""
    while True:
        raw = stream.readline(limit + 1)
        if not raw:
            return
        if len(raw) > limit and not raw.endswith(b"\n"):
            size = len(raw)
            while raw and not raw.endswith(b"\n"):
                raw = stream.readline(limit + 1)
                size += len(raw)
            yield TooLong(size)
            continue
        yield raw.rstrip(b"\r\n").decode("utf-8", "replace")


def serve_stream(live: LiveRuth, lines: Iterator[str | TooLong],
                 reply: Callable[[LiveEvent], None]) -> None:
    """Every line to ``live`` in order, numbered (``seq``) for the client's matching."""
    for seq, line in enumerate(lines, start=1):
        if isinstance(line, TooLong):
            live.refuse(reply, "?", f"line too long: {line.size} bytes, more than "
                        f"{MAX_LINE_BYTES}; it was skipped", seq)
        elif line.strip() and not line.lstrip().startswith("#"):
            live.submit(line, reply, seq)


def parse_address(text: str, allow_remote: bool) -> tuple[str, int]:
    """``HOST:PORT`` to listen on; a host that is not loopback needs ``allow_remote``."""
    host, sep, port = text.rpartition(":")
    if not sep or not port.isdigit() or not 0 <= int(port) < 65536:
        raise ListenError(f"--listen {text!r}: expected HOST:PORT, e.g. 127.0.0.1:7777")
    host = host.strip("[]") or "127.0.0.1"
    try:
        loopback = host == "localhost" or ipaddress.ip_address(host).is_loopback
    except ValueError:
        raise ListenError(f"--listen {text!r}: {host!r} is not an IP address") from None
    if not loopback and not allow_remote:
        raise ListenError(f"--listen {text!r}: only loopback addresses (127.0.0.1, ::1) are "
                          "served unless --allow-remote is given with --token")
    return host, int(port)


class Listener:
    """Accepts connections on one socket; each connection is served on a thread of its own."""

    def __init__(self, live: LiveRuth, sock: socket.socket, token: str | None,
                 log: Callable[[str], None]) -> None:
        self.live, self._sock, self._token, self._log = live, sock, token, log
        self.address = sock.getsockname()
        self._thread = threading.Thread(target=self._accept, name="ruth-listen", daemon=True)
        self._thread.start()

    @classmethod
    def tcp(cls, live: LiveRuth, host: str, port: int, token: str | None,
            log: Callable[[str], None]) -> Listener:
        family = socket.AF_INET6 if ":" in host else socket.AF_INET
        sock = socket.socket(family, socket.SOCK_STREAM)
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind((host, port))
        sock.listen(8)
        return cls(live, sock, token, log)

    @classmethod
    def unix(cls, live: LiveRuth, path: Path, token: str | None,
             log: Callable[[str], None]) -> Listener:
        if path.exists() and path.is_socket():
            path.unlink()  # a stale socket from an earlier run
        sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
        old = os.umask(0o177)
        try:
            sock.bind(str(path))
        finally:
            os.umask(old)
        sock.listen(8)
        return cls(live, sock, token, log)

    def close(self) -> None:
        try:
            self._sock.close()
        except OSError:
            pass

    def _accept(self) -> None:
        while True:
            try:
                conn, peer = self._sock.accept()
            except OSError:
                return
            threading.Thread(target=self._serve, args=(conn, peer), daemon=True,
                             name="ruth-connection").start()

    def _serve(self, conn: socket.socket, peer: object) -> None:
        with conn, conn.makefile("rb") as infile, conn.makefile("wb") as outfile:
            writer = LineWriter(outfile)
            lines = read_lines(infile)
            if self._token is not None and not self._authorised(next(lines, "")):
                self._log(f"ruth live: connection from {peer} refused: no valid token")
                writer.send(LiveEvent(0, "token", "error", 0.0, self.live.wall(), (
                    ("message", "this RUTH wants 'token SECRET' as the first line"),)))
                return
            serve_stream(self.live, lines, writer.send)

    def _authorised(self, first: str | TooLong) -> bool:
        assert self._token is not None
        if isinstance(first, TooLong) or not first.startswith("token "):
            return False
        return hmac.compare_digest(first[6:].strip().encode(), self._token.encode())


class FdLines:
    """``readline`` straight on a file descriptor, with a buffer of its own.

    Standard input is read by a daemon thread that is still blocked in a read when
    ``quit`` ends the program with the writer's end still open; were it ``sys.stdin.buffer``
    (a BufferedReader), that thread would hold the reader's lock at interpreter shutdown
    and Python would abort ("could not acquire lock for <stdin> at interpreter shutdown",
    exit -6) instead of exiting 0. ``os.read`` holds no Python lock.
    """

    def __init__(self, fd: int, chunk: int = 65536) -> None:
        self._fd, self._chunk = fd, chunk
        self._buffer = b""
        self._eof = False

    def readline(self, limit: int = -1) -> bytes:
        while b"\n" not in self._buffer and not self._eof and (
                limit < 0 or len(self._buffer) < limit):
            data = os.read(self._fd, self._chunk)
            self._buffer += data
            self._eof = not data
        end = self._buffer.find(b"\n") + 1 or len(self._buffer)
        if limit >= 0:
            end = min(end, limit)
        line, self._buffer = self._buffer[:end], self._buffer[end:]
        return line


def serve_stdin(live: LiveRuth, stdin: BinaryIO | FdLines | None = None,
                stdout: BinaryIO | None = None) -> tuple[LineWriter, threading.Event]:
    """Read stdin on a thread: the writer of its replies, and an event set at its end."""
    writer = LineWriter(stdout or sys.stdout.buffer)
    source = stdin or FdLines(sys.stdin.fileno())
    ended = threading.Event()

    def run() -> None:
        serve_stream(live, read_lines(source), writer.send)
        ended.set()

    threading.Thread(target=run, name="ruth-stdin", daemon=True).start()
    return writer, ended
