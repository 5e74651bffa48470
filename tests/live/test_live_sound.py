"""The sound thread's interrupt (a fade, not a click), the PortAudio sink's clock rule, and
the backend choice."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from ruth_engine.live.output import OpenedSink, SoundThread, open_sink
from ruth_engine.live.portaudio import PortAudioSink
from ruth_engine.live.sound import PlayedTime, SoundPlayer


class FakeSink:
    def __init__(self) -> None:
        self.data = bytearray()
        self.begins = 0
        self.processed = 0.0

    def begin(self, sample_rate_hz: int) -> None:
        self.begins += 1
        self.rate = sample_rate_hz

    def end(self) -> None:
        pass

    def bytes_free(self) -> int:  # holds 0.1 s at 8 kHz until the test empties it
        return max(0, 1600 - len(self.data))

    def write(self, data: bytes) -> int:
        self.data += data
        return len(data)

    def processed_seconds(self) -> float:
        return self.processed

    def drained(self) -> bool:
        return True


def test_fade_out_continues_from_the_point_heard_down_to_silence() -> None:
    rate = 8000
    tone = (0.5 * np.sin(2 * np.pi * 217 * np.arange(rate) / rate)).astype(np.float32)
    now = [0.0]
    sink, played = FakeSink(), PlayedTime(lambda: now[0])
    player = SoundPlayer(sink, played, monotonic=lambda: now[0])
    player.play(played.new_run(), tone, rate, 0.0, 1.0)
    sink.processed = 0.01  # the sink's count starts 10 ms ahead of what is heard
    player.tick()
    now[0], sink.processed = 0.25, 0.26
    sink.data.clear()
    player.fade_out(0.03)  # heard: 0.26 - 0.01 = 0.25 s, sample 2000
    samples = np.frombuffer(bytes(sink.data), "<i2").astype(np.float32) / 32767
    fade = samples[:240]
    assert sink.begins == 2  # what the sink held was dropped
    expected = tone[2000:2240] * np.linspace(1, 0, 240)
    assert np.allclose(fade, expected, atol=2e-4)
    assert np.all(samples[240:] == 0.0)


def test_portaudio_clock_is_the_sound_heard_not_written(monkeypatch: pytest.MonkeyPatch) -> None:
    class FakeStream:
        def __init__(self, **kwargs: object) -> None:
            self.callback = kwargs["callback"]

        def start(self) -> None: ...
        def stop(self) -> None: ...
        def close(self) -> None: ...

    fake = SimpleNamespace(RawOutputStream=FakeStream,
                           query_devices=lambda kind: {"name": "fake out"})
    monkeypatch.setattr("ruth_engine.live.portaudio._sounddevice", lambda: fake)
    sink = PortAudioSink()
    sink.begin(1000)
    assert sink.write(bytes(2 * 100)) == 200 and sink.processed_seconds() == 0.0
    out = bytearray(2 * 64)
    stream = sink._stream
    stream.callback(out, 64, SimpleNamespace(currentTime=10.0, outputBufferDacTime=10.05), None)
    assert sink.processed_seconds() == pytest.approx(0.064 - 0.05)
    assert not sink.drained()
    stream.callback(out, 64, SimpleNamespace(currentTime=10.064, outputBufferDacTime=10.114), None)
    assert sink.processed_seconds() == pytest.approx(0.1 - 0.05)
    assert out[72:] == bytes(56)  # silence after the last 36 samples
    stream.callback(out, 64, SimpleNamespace(currentTime=10.2, outputBufferDacTime=10.25), None)
    assert sink.drained()


def test_sound_thread_on_a_fake_sink_reports_its_backend() -> None:
    sink = FakeSink()
    thread = SoundThread(OpenedSink(sink, "fake", "test"))
    try:
        assert thread.backend == "fake"
        thread.play(np.zeros(800, np.float32), 8000, 0.0, 0.1)
        thread.stop()
    finally:
        thread.close()
    assert open_sink(()) is None
    with pytest.raises(ValueError, match="unknown sound backend"):
        open_sink(("alsa",))


def test_a_device_that_plays_nothing_never_hangs_the_queue(tmp_path: object) -> None:
    from pathlib import Path

    from live_fixtures import play_line
    from ruth_engine.live.engine import STALL_SECONDS, LiveRuth
    from test_live_engine import Replies, no_festival

    class DeadSink(FakeSink):
        def bytes_free(self) -> int:
            return 0  # takes nothing, plays nothing

        def drained(self) -> bool:
            return False

    live = LiveRuth(synthesiser=no_festival,  # type: ignore[arg-type]
                    sound=SoundThread(OpenedSink(DeadSink(), "dead", "test")))
    replies = Replies()
    try:
        rid = live.submit(play_line(Path(str(tmp_path)), "mm"), replies)
        start = replies.next(rid, "started")
        done = replies.next(rid, "finished", timeout=STALL_SECONDS + 5)
        assert done.get("clock") == "system: the sound stalled"
        assert done.wall - start.wall < STALL_SECONDS + start.get("duration") + 0.5
        assert live.status()["clock"] == "sound"  # the next utterance tries the sound again
    finally:
        live.close()
