"""Sound output: the paper's sound thread, a QThread whose timer keeps the engine's sink
(``ruth_engine.live.output.open_sink``: PulseAudio, else PortAudio) fed in 20 ms units
through :class:`ruth_engine.live.sound.SoundPlayer`; its :class:`PlayedTime` is the
animation clock's time source, so the face follows the sound actually played (written
less the server's latency).

Why PulseAudio's own API and not QAudioSink: see ``ruth_engine/live/pulse.py``
(QAudioSink's count ran 0.25 s ahead of the sound heard). With no sound device,
:func:`make_sound_output` returns None and playback runs on the system clock.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from PySide6.QtCore import QObject, Qt, QThread, QTimer, Signal, Slot

from ruth_engine.live.output import OpenedSink, open_sink, sound_server_present
from ruth_engine.live.sound import PlayedTime, Sink, SoundPlayer

TICK_MS = 5  # how often the sound thread tops up the sink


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

    def __init__(self, played: PlayedTime, sink: Sink) -> None:
        super().__init__()
        self._played = played
        self._opened_sink = sink
        self._sink: Sink | None = None
        self._player: SoundPlayer | None = None
        self._timer: QTimer | None = None

    @Slot(object)
    def play(self, request: object) -> None:
        assert isinstance(request, PlayRequest)
        run, samples, rate, start, end, loop = (request.run, request.samples, request.rate,
                                                request.start, request.end, request.loop)
        if self._player is None:
            self._sink = self._opened_sink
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
        close = getattr(self._opened_sink, "close", None)
        if callable(close):
            close()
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

    def __init__(self, opened: OpenedSink, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.backend, self.detail = opened.backend, opened.detail  # "pulse" or "portaudio"
        self.played = PlayedTime()
        self._thread = QThread()
        self._thread.setObjectName("RUTH sound")
        self._worker = _SoundWorker(self.played, opened.sink)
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
    opened = open_sink()
    return None if opened is None else SoundOutput(opened, parent)


__all__ = ["PlayRequest", "SoundOutput", "make_sound_output", "sound_server_present"]
