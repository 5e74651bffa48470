"""A PulseAudio server with one null sink, run as a plain process: a paced audio device on
a machine with no sound card. Shared by the sound tests and benchmarks/workbench.py."""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path


class NullSinkError(RuntimeError):
    """The server did not start."""


@contextmanager
def null_sink(sink: str, start_timeout_s: float = 15.0) -> Iterator[dict[str, str]]:
    """Start the server; yield the environment that points clients at it; stop it."""
    folder = Path(tempfile.mkdtemp(prefix="ruth-pa-"))  # short: a socket path has 108 bytes
    socket = folder / "native"
    env = dict(os.environ, HOME=str(folder), PULSE_RUNTIME_PATH=str(folder / "run"),
               PULSE_STATE_PATH=str(folder / "state"), PULSE_SERVER=f"unix:{socket}")
    server = subprocess.Popen(
        ["pulseaudio", "-n", "--daemonize=no", "--exit-idle-time=-1", "--use-pid-file=no",
         "--disable-shm=yes", "-L", f"module-native-protocol-unix socket={socket} auth-anonymous=1",
         "-L", f"module-null-sink sink_name={sink}"],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + start_timeout_s
        while subprocess.run(["pactl", "info"], env=env, capture_output=True).returncode != 0:
            if server.poll() is not None or time.monotonic() > deadline:
                raise NullSinkError(f"pulseaudio did not start (exit status {server.poll()})")
            time.sleep(0.1)
        yield env
    finally:
        server.terminate()
        server.wait(10)
        shutil.rmtree(folder, ignore_errors=True)
