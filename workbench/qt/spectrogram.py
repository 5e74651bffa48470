"""The spectrogram row of the timeline, as in Praat's Sound editor: the broad-band
spectrogram in grey (black loud), intensity (yellow, its own dB axis on the right) and
formants (red dots) as toggles (the formants tracked only once shown).

Computed off the GUI thread (one worker, parselmouth) and cached per recording and
settings; the result comes back to the GUI thread by a queued signal, and a result for a
sound no longer shown is dropped.
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
import numpy.typing as npt
import pyqtgraph as pg
from PySide6.QtCore import QObject, QRectF, Signal
from PySide6.QtGui import QColor

from ruth_engine.pitch import Track, intensity_track
from ruth_engine.spectrogram import (Formants, Spectrogram, SpectrogramSettings, formants,
                                     spectrogram)

INTENSITY = QColor(230, 190, 0)
FORMANT = QColor(220, 30, 30)
INTENSITY_RANGE_DB = (30.0, 90.0)  # Praat's default view range
Key = tuple[int, int, SpectrogramSettings]


@dataclass(frozen=True)
class Analysis:
    spectrogram: Spectrogram
    intensity: Track
    formants: Formants | None = None  # None: not tracked (they are hidden until asked for)


def analyse(samples: npt.NDArray[np.float32], rate: int, settings: SpectrogramSettings,
            with_formants: bool = False) -> Analysis:
    # Formants are twice the spectrogram's time (Praat's Burg, 40 ms for Figure 6's 4 s),
    # on the worker while a new sound's face and rows are drawn: tracked only when shown.
    return Analysis(spectrogram(samples, rate, settings), intensity_track(samples, rate),
                    formants(samples, rate) if with_formants else None)


def with_formants_of(analysis: Analysis, samples: npt.NDArray[np.float32],
                     rate: int) -> Analysis:
    """``analysis`` with the formants of its sound tracked."""
    return replace(analysis, formants=formants(samples, rate))


def grey_lut() -> npt.NDArray[np.uint8]:
    """0 white .. 1 black, as Praat paints a spectrogram."""
    ramp = np.linspace(255, 0, 256).astype(np.uint8)
    return np.stack([ramp, ramp, ramp], axis=1)


class SpectrogramRow(QObject):
    """Draws into ``plot`` (x: seconds, y: Hz) whatever sound :meth:`show` is given."""

    ready = Signal(object, object)  # key, Analysis (from the worker thread)
    computed = Signal()  # a new analysis is drawn (tests wait on it)

    def __init__(self, plot: pg.PlotItem, settings: SpectrogramSettings = SpectrogramSettings(),
                 parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.plot = plot
        self.settings = settings
        self.image = pg.ImageItem(axisOrder="row-major")
        self.image.setLookupTable(grey_lut())
        self.image.setZValue(-20)
        plot.addItem(self.image)
        self.formant_dots = pg.ScatterPlotItem(size=3, pen=None, brush=pg.mkBrush(FORMANT))
        plot.addItem(self.formant_dots)
        self.intensity_view = pg.ViewBox(enableMouse=False)
        self.intensity_curve = pg.PlotDataItem(pen=pg.mkPen(INTENSITY, width=2))
        self._link_intensity_axis()
        self.plot.setYRange(0, settings.max_hz, padding=0)
        self._cache: dict[Key, Analysis] = {}
        self._wanted: Key | None = None
        self._settled: Key | None = None  # the last sound whose analysis came (or failed)
        self._sound: tuple[npt.NDArray[np.float32], int] | None = None  # the wanted one's
        self._formants_on = False
        self._worker = ThreadPoolExecutor(max_workers=1, thread_name_prefix="ruth-spectrogram")
        self.ready.connect(self._arrived)
        self.show_intensity(False)
        self.show_formants(False)

    def _link_intensity_axis(self) -> None:
        axis = self.plot.getAxis("right")
        self.plot.showAxis("right")
        self.plot.scene().addItem(self.intensity_view)
        axis.linkToView(self.intensity_view)
        axis.setLabel("dB")
        self.intensity_view.setXLink(self.plot)
        self.intensity_view.addItem(self.intensity_curve)
        self.intensity_view.setYRange(*INTENSITY_RANGE_DB, padding=0)
        self.plot.vb.sigResized.connect(self._fit_intensity_view)

    def _fit_intensity_view(self) -> None:
        self.intensity_view.setGeometry(self.plot.vb.sceneBoundingRect())

    # -- toggles ----------------------------------------------------------------------

    def show_intensity(self, on: bool) -> None:
        self.intensity_curve.setVisible(on)
        self.plot.getAxis("right").setVisible(on)

    def show_formants(self, on: bool) -> None:
        """Show the formants (tracked now where the sound shown has none yet: ``computed``
        says when they are drawn)."""
        self._formants_on = on
        self.formant_dots.setVisible(on)
        key, sound = self._wanted, self._sound
        shown = self._cache.get(key) if key is not None else None
        if on and key is not None and shown is not None and shown.formants is None \
                and sound is not None:
            self._submit(key, with_formants_of, shown, sound[0].copy(), sound[1])

    @property
    def intensity_shown(self) -> bool:
        return bool(self.intensity_curve.isVisible())

    @property
    def formants_shown(self) -> bool:
        return self._formants_on

    # -- data -------------------------------------------------------------------------

    def show(self, samples: npt.NDArray[np.float32], rate: int) -> None:
        """Show the analysis of this sound: at once when cached, else when computed."""
        key = (id(samples), rate, self.settings)
        self._wanted, self._sound = key, (samples, rate)
        cached = self._cache.get(key)
        if cached is not None:
            self._draw(cached)
            self._settled = key
            if self._formants_on and cached.formants is None:
                self._submit(key, with_formants_of, cached, samples.copy(), rate)
            return
        self._submit(key, analyse, samples.copy(), rate, self.settings, self._formants_on)

    def _submit(self, key: Key, work: Callable[..., Analysis], *args: Any) -> None:
        future: Future[Analysis] = self._worker.submit(work, *args)
        future.add_done_callback(lambda f: self._deliver(key, f))

    @property
    def pending(self) -> bool:
        """Whether the sound shown last has its analysis still to come (or to be drawn)."""
        return self._wanted is not None and self._settled != self._wanted

    def _deliver(self, key: Key, future: Future[Analysis]) -> None:
        failed = future.cancelled() or future.exception() is not None
        try:  # (None: a sound Praat cannot analyse shows no spectrogram)
            self.ready.emit(key, None if failed else future.result())
        except RuntimeError:  # the row was deleted with its window meanwhile
            pass

    def _arrived(self, key: Key, analysis: Analysis | None) -> None:
        if analysis is None:
            if key == self._wanted:
                self._settled = key
            return
        self._cache = {key: analysis} | {k: v for k, v in self._cache.items() if k != key}
        while len(self._cache) > 4:  # a few recent sounds: undo/redo and mode switches
            self._cache.pop(next(reversed(self._cache)))
        if key == self._wanted:
            self._draw(analysis)
            self._settled = key
            self.computed.emit()

    def _draw(self, analysis: Analysis) -> None:
        grid = analysis.spectrogram
        if grid.db.size:
            self.image.setImage(grid.shown(), levels=(0.0, 1.0), autoLevels=False)
            height = grid.df * grid.db.shape[0]
            self.image.setRect(QRectF(grid.t0, grid.f0 - 0.5 * grid.df, grid.duration, height))
        else:
            self.image.clear()
        if analysis.formants is None:
            self.formant_dots.setData([], [])
        else:
            hz = analysis.formants.hz
            times = np.repeat(analysis.formants.times(), hz.shape[1])
            flat = hz.reshape(-1)
            keep = np.isfinite(flat) & (flat <= self.settings.max_hz)
            self.formant_dots.setData(times[keep], flat[keep])
        track = analysis.intensity
        values = np.asarray(track.values, dtype=np.float64)
        self.intensity_curve.setData(track.times(), np.where(values > 0, values, np.nan),
                                     connect="finite")

    def close(self) -> None:
        self._wanted = None
        self._worker.shutdown(wait=True, cancel_futures=True)
