"""Real sound: a PulseAudio null sink, started here as a plain process, is a paced device
with no sound card. The workbench's sound output plays a tone into it (in a process of
its own, pointed at this server), ``parec`` records the sink's monitor, and the animation
clock must run at the rate of the sound played. Rates, not start times: the null sink
takes 0.3-2 s to start flowing."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import threading
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest

from null_sink import NullSinkError, null_sink

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
SINK = "ruth_null"
RATE = 16000


@pytest.fixture
def pulse_server() -> Iterator[dict[str, str]]:
    """A PulseAudio server with one null sink; the environment that points clients at it."""
    if shutil.which("pulseaudio") is None or shutil.which("parec") is None:
        reason = "pulseaudio or parec is not installed (Debian: pulseaudio pulseaudio-utils; make setup installs them)"
        print(reason)
        pytest.skip(reason)
    try:
        with null_sink(SINK) as env:
            yield env
    except NullSinkError as exc:
        pytest.fail(str(exc))


def play_and_record(env: dict[str, str], *args: str) -> tuple[np.ndarray, np.ndarray]:
    """(rows of (system time, played, clock), the recorded sound as float samples)."""
    recorder = subprocess.Popen(
        ["parec", "-d", f"{SINK}.monitor", "--rate", str(RATE), "--channels", "1",
         "--format", "s16le", "--raw", "--latency-msec", "20"],
        env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
    raw = bytearray()
    flowing = threading.Event()

    def read() -> None:
        assert recorder.stdout is not None
        while chunk := recorder.stdout.read1(4096):
            raw.extend(chunk)
            if len(raw) >= 3200:  # the recorder too takes a while to start: wait for it
                flowing.set()
    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    try:
        assert flowing.wait(15), "parec recorded nothing"
        probe = subprocess.run([sys.executable, str(HERE / "audio_probe.py"), *args], env=env,
                               capture_output=True, text=True, timeout=60, cwd=ROOT)
    finally:
        recorder.terminate()
        recorder.wait(10)
        reader.join(10)
    assert probe.returncode == 0, probe.stderr
    result = json.loads(probe.stdout)
    assert "error" not in result, result
    return np.array(result["rows"]), np.frombuffer(bytes(raw), "<i2").astype(np.float32) / 32768


def loud_seconds(recorded: np.ndarray) -> float:
    """How long the recording is not silent (10 ms windows)."""
    windows = recorded[: len(recorded) // 160 * 160].reshape(-1, 160)
    return float((np.abs(windows).max(axis=1) > 0.05).sum() * 0.01)


def test_the_clock_runs_at_the_rate_of_the_sound_played(pulse_server: dict[str, str]) -> None:
    rows, recorded = play_and_record(pulse_server, "--seconds", "3", "--hz", "220")
    wall, played, clock = rows.T
    flowing = (played > 0.2) & (played < 2.8)
    rate = np.polyfit(wall[flowing], clock[flowing], 1)[0]
    print(f"clock rate against the system clock while the sound flows: {rate:.4f}")
    assert rate == pytest.approx(1.0, abs=0.02)
    assert np.allclose(clock, np.minimum(played, 3.0), atol=1e-3)  # the clock is the sound's time
    assert clock[-1] == 3.0
    # what was heard: the whole tone, 3 s of it, at 220 Hz, in the time the clock took
    heard = loud_seconds(recorded)
    took = wall[np.argmax(clock >= 3.0)] - wall[np.argmax(clock > 0.0)]
    print(f"the clock went from 0 to 3 s in {took:.3f} s; the recording has {heard:.2f} s of tone")
    assert heard == pytest.approx(3.0, abs=0.03)
    assert took == pytest.approx(heard, abs=1 / 30)  # within a frame
    first = int(np.argmax(np.abs(recorded) > 0.05))
    spectrum = np.abs(np.fft.rfft(recorded[first:first + RATE * 2]))
    assert np.fft.rfftfreq(RATE * 2, 1 / RATE)[spectrum.argmax()] == pytest.approx(220, abs=2)


def test_stop_silences_the_sound_at_once(pulse_server: dict[str, str]) -> None:
    rows, recorded = play_and_record(pulse_server, "--seconds", "4", "--stop-after", "1.0")
    heard = loud_seconds(recorded)
    print(f"stopped after {rows[-1, 1]:.3f} s played; the recording has {heard:.2f} s of tone")
    assert rows[-1, 2] == pytest.approx(1.0, abs=0.05)  # the clock stopped there
    assert rows[-1, 2] - 0.05 <= heard <= rows[-1, 2] + 0.1  # heard just what the clock says
