"""Sound output: the paper's sound thread, a QThread whose timer keeps a
:class:`workbench.pulse.PulseSink` fed in 20 ms units through
:class:`workbench.sound.SoundPlayer`; its :class:`PlayedTime` is the animation clock's time
source, so the face follows the sound actually played (written less the server's latency).

Why PulseAudio's own API and not QAudioSink: see ``workbench/pulse.py`` (QAudioSink's count
ran 0.25 s ahead of the sound heard). With no sound server, :func:`make_sound_output`
returns None and playback runs on the system clock.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt
from PySide6.QtCore import QObject, Qt, QThread, QTimer, Signal, Slot

from workbench.pulse import PulseSink, PulseUnavailable
from workbench.sound import PlayedTime, SoundPlayer

TICK_MS = 5  # how often the sound thread tops up the sink


def sound_server_present() -> bool:
    """Whether a PulseAudio (or PipeWire-Pulse) server is there to talk to, asked before
    connecting: libpulse would otherwise try to start a server of its own."""
    server = os.environ.get("PULSE_SERVER")
    if server:
        return not server.startswith("unix:") or Path(server[5:]).exists()
    runtime = os.environ.get("XDG_RUNTIME_DIR") or f"/run/user/{os.getuid()}"
    return (Path(runtime) / "pulse" / "native").exists()


@dataclass(frozen=True)
class PlayRequest:
    """The GUI thread's message to the sound thread: play this run."""

    run: int
    samples: npt.NDArray[np.float32]  # (n_samples,)
    rate: int
    start: float
    end: float
    loop: bool


class _SoundWorker(QObject):
    """Lives on the sound thread: owns the sink and the timer that feeds it."""

    def __init__(self, played: PlayedTime) -> None:
        super().__init__()
        self._played = played
        self._sink: PulseSink | None = None
        self._player: SoundPlayer | None = None
        self._timer: QTimer | None = None

    @Slot(object)
    def play(self, request: object) -> None:
        assert isinstance(request, PlayRequest)
        run, samples, rate, start, end, loop = (request.run, request.samples, request.rate,
                                                request.start, request.end, request.loop)
        if self._player is None:
            self._sink = PulseSink()
            self._player = SoundPlayer(self._sink, self._played)
            self._timer = QTimer(self)
            self._timer.setTimerType(Qt.TimerType.PreciseTimer)
            self._timer.setInterval(TICK_MS)
            self._timer.timeout.connect(self._tick)
        self._player.play(run, samples, rate, start, end, loop)
        assert self._timer is not None
        self._timer.start()

    @Slot()
    def stop(self) -> None:
        if self._player is not None:
            self._player.stop()
        if self._timer is not None:
            self._timer.stop()

    @Slot()
    def close(self) -> None:
        self.stop()
        if self._sink is not None:
            self._sink.close()
        QThread.currentThread().quit()

    def _tick(self) -> None:
        assert self._player is not None and self._timer is not None
        self._player.tick()
        if not self._player.playing:
            self._timer.stop()


class SoundOutput(QObject):
    """The GUI thread's handle on the sound thread. ``played`` is the clock's time source."""

    _play = Signal(object)
    _stop = Signal()
    _close = Signal()

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.played = PlayedTime()
        self._thread = QThread()
        self._thread.setObjectName("RUTH sound")
        self._worker = _SoundWorker(self.played)
        self._worker.moveToThread(self._thread)
        self._play.connect(self._worker.play)
        self._stop.connect(self._worker.stop)
        self._close.connect(self._worker.close)
        self._thread.start()

    def play(self, samples: npt.NDArray[np.float32], sample_rate_hz: int, start: float,
             end: float, loop: bool = False) -> None:
        """Start the sound now; the played time holds until the sink takes it."""
        run = self.played.new_run()
        self._play.emit(PlayRequest(run, samples, sample_rate_hz, start, end, loop))

    def stop(self) -> None:
        self.played.end_run()
        self._stop.emit()

    def close(self) -> None:
        if self._thread.isRunning():
            self.played.end_run()
            self._close.emit()
            self._thread.wait(2000)


def make_sound_output(parent: QObject | None = None) -> SoundOutput | None:
    """The sound output, or None where there is no sound device (system clock then)."""
    if not sound_server_present():
        return None
    try:
        probe = PulseSink()
        probe.begin(16000)
        probe.close()
    except PulseUnavailable:
        return None
    return SoundOutput(parent)
