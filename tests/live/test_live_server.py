"""Local connections: each one's replies go back on it; loopback only unless remote is
allowed with a token; long lines refused; the headless process imports no Qt."""

from __future__ import annotations

import io
import json
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from ruth_engine.live.client import LiveClient, LiveClientError
from ruth_engine.live.commands import MAX_LINE_BYTES
from ruth_engine.live.server import ListenError, TooLong, parse_address, read_lines
from live_fixtures import play_line


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def test_only_loopback_unless_allowed() -> None:
    assert parse_address("127.0.0.1:7777", False) == ("127.0.0.1", 7777)
    assert parse_address("[::1]:7777", False) == ("::1", 7777)
    with pytest.raises(ListenError, match="only loopback addresses"):
        parse_address("0.0.0.0:7777", False)
    with pytest.raises(ListenError, match="expected HOST:PORT"):
        parse_address("7777", False)
    assert parse_address("0.0.0.0:7777", True) == ("0.0.0.0", 7777)


def test_remote_needs_a_token() -> None:
    done = subprocess.run([sys.executable, "-m", "ruth_engine", "live", "--headless",
                           "--listen", "0.0.0.0:0", "--allow-remote"], capture_output=True,
                          text=True, timeout=60, input="")
    assert done.returncode == 2 and "--allow-remote needs --token" in done.stderr


def test_long_lines_are_one_refusal_and_skipped() -> None:
    data = b"status\n" + b"x" * (MAX_LINE_BYTES * 2 + 5) + b"\nwait\n"
    lines = list(read_lines(io.BytesIO(data)))
    assert lines[0] == "status" and isinstance(lines[1], TooLong) and lines[2] == "wait"
    done = subprocess.run([sys.executable, "-m", "ruth_engine", "live", "--headless"],
                          input=data, capture_output=True, timeout=60)
    assert done.returncode == 0
    replies = [json.loads(line) for line in done.stdout.decode().splitlines()]
    refused = [r for r in replies if r["event"] == "error"]
    assert len(refused) == 1 and refused[0]["seq"] == 2 and refused[0]["command"] == "?"
    assert refused[0]["message"].startswith(f"line too long: {MAX_LINE_BYTES * 2 + 6} bytes")
    assert [r["command"] for r in replies if r["event"] == "finished"] == ["status", "wait"]


def test_tcp_and_unix_connections_get_their_own_replies(tmp_path: Path) -> None:
    port = free_port()
    sock = tmp_path / "ruth.sock"
    with LiveClient.start(["--listen", f"127.0.0.1:{port}", "--socket", str(sock),
                           "--token", "s3cret"]) as owner:
        tcp = LiveClient.connect(f"127.0.0.1:{port}", token="s3cret")
        unix = LiveClient.connect(str(sock), token="s3cret")
        a = tcp.send(play_line(tmp_path, "mm"))
        b = unix.send(play_line(tmp_path, "yeah"))
        assert tcp.wait_for(a, "finished").command == "play"
        assert unix.wait_for(b, "finished").command == "play"
        assert all(e.request_id != b for e in tcp.events(timeout_s=0.2))
        assert oct(sock.stat().st_mode & 0o777) == "0o600"
        intruder = LiveClient.connect(f"127.0.0.1:{port}", token="wrong")
        with pytest.raises(LiveClientError):
            intruder.send("status", timeout_s=3)
        tcp.close(), unix.close(), intruder.close()
        owner.wait_for(owner.send("quit"), "finished")
        assert owner.close() == 0


def test_headless_live_imports_no_qt() -> None:
    code = ("import sys; sys.modules['PySide6'] = None; sys.modules['pyqtgraph'] = None\n"
            "from ruth_engine.cli import main\n"
            "code = main(['live', '--headless'])\n"
            "assert not [m for m in sys.modules if m.startswith(('PySide6.', 'workbench'))]\n"
            "sys.exit(code)")
    done = subprocess.run([sys.executable, "-c", code], input="status\n", capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert '"state": "idle"' in done.stdout
