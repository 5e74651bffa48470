"""The spectrogram row of the timeline, as in Praat's Sound editor: the broad-band
spectrogram in grey (black loud), intensity (yellow, its own dB axis on the right) and
formants (red dots) as toggles.

Computed off the GUI thread (one worker, parselmouth) and cached per recording and
settings; the result comes back to the GUI thread by a queued signal, and a result for a
sound no longer shown is dropped.
"""

from __future__ import annotations

from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass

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
    formants: Formants
    intensity: Track


def analyse(samples: npt.NDArray[np.float32], rate: int,
            settings: SpectrogramSettings) -> Analysis:
    return Analysis(spectrogram(samples, rate, settings), formants(samples, rate),
                    intensity_track(samples, rate))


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
        self.formant_dots.setVisible(on)

    @property
    def intensity_shown(self) -> bool:
        return bool(self.intensity_curve.isVisible())

    @property
    def formants_shown(self) -> bool:
        return bool(self.formant_dots.isVisible())

    # -- data -------------------------------------------------------------------------

    def show(self, samples: npt.NDArray[np.float32], rate: int) -> None:
        """Show the analysis of this sound: at once when cached, else when computed."""
        key = (id(samples), rate, self.settings)
        self._wanted = key
        if key in self._cache:
            self._draw(self._cache[key])
            self._settled = key
            return
        future: Future[Analysis] = self._worker.submit(analyse, samples.copy(), rate,
                                                        self.settings)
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
