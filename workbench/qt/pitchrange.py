"""Pitch settings per document, as Praat's Pitch ▸ Pitch settings: the floor and ceiling of
the pitch track shown (Praat's autocorrelation method). Saved in the document's settings
(``pitch_floor_hz``, ``pitch_ceiling_hz`` in the .ruthwb); the track is computed again off
the GUI thread when they change or a new sound comes.
"""

from __future__ import annotations

from collections.abc import Mapping
from concurrent.futures import Future, ThreadPoolExecutor

import numpy as np
import numpy.typing as npt
from PySide6.QtCore import QObject, Signal
from PySide6.QtWidgets import (QDialog, QDialogButtonBox, QDoubleSpinBox, QFormLayout, QLabel,
                               QWidget)

from workbench.sampled import PITCH_CEILING_HZ, PITCH_FLOOR_HZ, Sampled, pitch_track

FLOOR_KEY, CEILING_KEY = "pitch_floor_hz", "pitch_ceiling_hz"
LIMITS_HZ = (20.0, 2000.0)


def pitch_range(settings: Mapping[str, object]) -> tuple[float, float]:
    """The document's (floor, ceiling), Praat's defaults where it sets none or a bad pair."""
    floor, ceiling = settings.get(FLOOR_KEY), settings.get(CEILING_KEY)
    lo = float(floor) if isinstance(floor, (int, float)) and not isinstance(floor, bool) \
        else PITCH_FLOOR_HZ
    hi = float(ceiling) if isinstance(ceiling, (int, float)) and not isinstance(ceiling, bool) \
        else PITCH_CEILING_HZ
    if not LIMITS_HZ[0] <= lo < hi <= LIMITS_HZ[1]:
        return PITCH_FLOOR_HZ, PITCH_CEILING_HZ
    return lo, hi


def track_in_range(samples: npt.NDArray[np.float32], rate: int, floor: float,
                   ceiling: float) -> Sampled:
    return pitch_track(samples, rate, floor, ceiling)


class PitchTracker(QObject):
    """Computes a sound's pitch track in a range on a worker thread; ``ready`` brings it
    to the GUI thread, for the newest request only."""

    ready = Signal(object)  # Sampled

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="ruth-pitch")
        self._wanted = 0
        self._delivered = 0
        self._arrived = 0  # the newest ticket whose track reached the GUI thread
        self.ready.connect(self._took)  # (queued from the worker, before the views' slots)

    def compute(self, samples: npt.NDArray[np.float32], rate: int, floor: float,
                ceiling: float) -> None:
        self._wanted += 1
        ticket = self._wanted
        future: Future[Sampled] = self._worker.submit(track_in_range, samples.copy(), rate,
                                                       floor, ceiling)
        future.add_done_callback(lambda f: self._deliver(ticket, f))

    @property
    def pending(self) -> bool:
        """Whether a track asked for has not come yet (a screenshot waits for it)."""
        return 0 < self._wanted != self._arrived

    def _took(self, _: object) -> None:
        self._arrived = self._delivered

    def _deliver(self, ticket: int, future: Future[Sampled]) -> None:
        if ticket != self._wanted or future.cancelled() or future.exception() is not None:
            if future.exception() is not None and ticket == self._wanted:
                self._wanted = self._arrived = 0  # failed: nothing to wait for
            return
        try:
            self._delivered = ticket
            self.ready.emit(future.result())
        except RuntimeError:  # deleted with its window
            pass

    def close(self) -> None:
        self._wanted = -1
        self._worker.shutdown(wait=True, cancel_futures=True)


class PitchSettingsDialog(QDialog):
    def __init__(self, floor: float, ceiling: float, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setWindowTitle("Pitch settings")
        self.floor, self.ceiling = QDoubleSpinBox(), QDoubleSpinBox()
        for box, value in ((self.floor, floor), (self.ceiling, ceiling)):
            box.setRange(*LIMITS_HZ)
            box.setDecimals(0)
            box.setSuffix(" Hz")
            box.setValue(value)
        form = QFormLayout(self)
        form.addRow(QLabel("Praat's autocorrelation method; the track shown and saved with "
                           "the document"))
        form.addRow("Pitch floor", self.floor)
        form.addRow("Pitch ceiling", self.ceiling)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok
                                   | QDialogButtonBox.StandardButton.Cancel)
        buttons.accepted.connect(self.accept)
        buttons.rejected.connect(self.reject)
        form.addRow(buttons)

    def values(self) -> tuple[float, float]:
        return self.floor.value(), self.ceiling.value()
