"""A live RUTH with a real sound device: a PulseAudio null sink (a plain process, paced like
a sound card), the sound recorded from its monitor by ``parec``. The clock is the sound
heard: what was recorded lasts as long as the clock says was played, and an interrupt
silences it (a 30 ms fade) as the clock stops."""

from __future__ import annotations

import importlib.util
import random
import shutil
import subprocess
import threading
import time
from collections.abc import Iterator
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import soundfile

from ruth_engine.apps.acknowledgements import load_acknowledgements
from ruth_engine.apps.feedback import feedback_schedule
from ruth_engine.live.engine import LiveRuth
from ruth_engine.live.output import SoundThread, open_sink
from ruth_engine.schedule.io import save_schedule
from test_live_engine import Replies, no_festival

SINK, RATE = "ruth_live_null", 16000
_spec = importlib.util.spec_from_file_location(
    "null_sink", Path(__file__).resolve().parents[1] / "workbench" / "null_sink.py")
assert _spec is not None and _spec.loader is not None
null_sink_module: Any = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(null_sink_module)


@pytest.fixture
def pulse(monkeypatch: pytest.MonkeyPatch) -> Iterator[dict[str, str]]:
    if shutil.which("pulseaudio") is None or shutil.which("parec") is None:
        pytest.skip("pulseaudio or parec is not installed (make setup installs them)")
    with null_sink_module.null_sink(SINK) as env:
        for name in ("HOME", "PULSE_RUNTIME_PATH", "PULSE_STATE_PATH", "PULSE_SERVER"):
            monkeypatch.setenv(name, env[name])
        yield env


class Recorder:
    def __init__(self, env: dict[str, str]) -> None:
        self.raw = bytearray()
        self.flowing = threading.Event()
        self.proc = subprocess.Popen(
            ["parec", "-d", f"{SINK}.monitor", "--rate", str(RATE), "--channels", "1",
             "--format", "s16le", "--raw", "--latency-msec", "20"],
            env=env, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL)
        self.thread = threading.Thread(target=self._read, daemon=True)
        self.thread.start()

    def _read(self) -> None:
        assert self.proc.stdout is not None
        while chunk := self.proc.stdout.read1(4096):
            self.raw.extend(chunk)
            if len(self.raw) >= 3200:
                self.flowing.set()

    def stop(self) -> np.ndarray:
        self.proc.terminate()
        self.proc.wait(10)
        self.thread.join(10)
        return np.frombuffer(bytes(self.raw), "<i2").astype(np.float32) / 32768


def loud_seconds(recorded: np.ndarray) -> float:
    windows = recorded[: len(recorded) // 160 * 160].reshape(-1, 160)
    return float((np.abs(windows).max(axis=1) > 0.05).sum() * 0.01)


def tone_play_line(folder: Path, seconds: float) -> str:
    t = np.arange(int(seconds * RATE)) / RATE
    soundfile.write(folder / "tone.wav", (0.5 * np.sin(2 * np.pi * 220 * t)).astype(np.float32),
                    RATE, subtype="PCM_16")
    sound = load_acknowledgements()[0]
    schedule = replace(feedback_schedule(sound, random.Random(0), "tone.wav"), duration=seconds)
    save_schedule(schedule, folder / "tone.json")
    return f"play {folder / 'tone.wav'} {folder / 'tone.json'}"


def wait_until(condition: Any, timeout_s: float) -> None:
    deadline = time.monotonic() + timeout_s
    while not condition():
        assert time.monotonic() < deadline, "timed out"
        time.sleep(0.01)


def test_the_clock_is_the_sound_heard_and_interrupt_silences_it(pulse: dict[str, str],
                                                               tmp_path: Path) -> None:
    recorder = Recorder(pulse)
    assert recorder.flowing.wait(15), "parec recorded nothing"
    opened = open_sink()
    assert opened is not None and opened.backend == "pulse"
    live = LiveRuth(synthesiser=no_festival, sound=SoundThread(opened))  # type: ignore[arg-type]
    replies = Replies()
    try:
        assert live.status()["sound"] == "pulse" and live.status()["clock"] == "sound"
        mark = len(recorder.raw)
        whole = live.submit(tone_play_line(tmp_path, 1.5), replies)
        wait_until(lambda: live.status()["state"] == "idle", 20)
        assert abs(replies.next(whole, "finished").t - 1.5) < 1e-3
        time.sleep(0.3)
        heard_whole = loud_seconds(np.frombuffer(bytes(recorder.raw[mark:]), "<i2") / 32768)
        assert abs(heard_whole - 1.5) < 0.08, heard_whole  # all of it, and no more

        mark = len(recorder.raw)
        cut = live.submit(tone_play_line(tmp_path, 4.0), replies)
        wait_until(lambda: live.status()["playing"] == cut and live.clock.now() >= 1.0, 20)
        sent = time.monotonic()
        live.submit("interrupt", replies)
        stopped = replies.next(cut, "interrupted")
        assert time.monotonic() - sent < 0.1
        time.sleep(0.4)
        heard = loud_seconds(np.frombuffer(bytes(recorder.raw[mark:]), "<i2") / 32768)
        played = stopped.get("played")
        assert 0.95 < played < 1.2
        assert played - 0.05 < heard < played + 0.08, (heard, played)  # silent as it stopped
    finally:
        recorder.stop()
        live.close()
