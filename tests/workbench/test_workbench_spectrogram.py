"""The spectrogram row: Praat's analysis, off the GUI thread, drawn on the time axis."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ruth_engine.audio import read_audio
from ruth_engine.spectrogram import SpectrogramSettings, formants, spectrogram
from workbench.qt.build import Workbench
from workbench_fakes import EXAMPLE

pytestmark = pytest.mark.usefixtures("qapp")
RECORDINGS = Path(__file__).resolve().parents[1] / "fixtures" / "recordings"


def test_the_spectrogram_is_praats() -> None:
    """A 1 kHz tone: the loudest band at 1 kHz, Praat's grid on the sound's time span."""
    rate = 16000
    t = np.arange(rate) / rate
    tone = (0.5 * np.sin(2 * np.pi * 1000 * t)).astype(np.float32)
    grid = spectrogram(tone, rate)
    loudest = grid.f0 + grid.df * int(np.argmax(grid.db.mean(axis=1)))
    assert loudest == pytest.approx(1000, abs=grid.df)
    assert grid.t0 >= 0 and grid.t0 + grid.duration == pytest.approx(1.0, abs=0.01)
    shown = grid.shown()
    assert shown.max() == 1.0 and shown.min() == 0.0
    assert spectrogram(tone[:40], rate).db.size == 0  # too short: empty, no error
    narrow = spectrogram(tone[::2].copy(), 8000, SpectrogramSettings(max_hz=8000))
    assert narrow.f0 + narrow.df * narrow.db.shape[0] <= 4000 + narrow.df  # up to Nyquist


def test_formants_of_a_vowel_are_where_praat_finds_them() -> None:
    samples, rate = read_audio(RECORDINGS / "mary.wav")
    found = formants(samples, rate)
    f1, f2 = np.nanmedian(found.hz[:, 0]), np.nanmedian(found.hz[:, 1])
    assert 250 < f1 < 1000 < f2 < 2500  # an adult voice
    assert found.times()[0] == pytest.approx(found.t0)


def test_the_row_draws_the_open_sound_off_the_gui_thread(
        workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    tl = workbench.window.timeline
    assert not tl.spectrogram.pending  # no sound yet
    with qtbot.waitSignal(tl.spectrogram.computed, timeout=30000):
        with qtbot.waitSignal(workbench.qdoc.loaded, timeout=10000):
            workbench.session.open(EXAMPLE)
        workbench.window.after_face.run_pending()  # the new sound, asked for at once
        assert tl.spectrogram.pending  # (what --screenshot waits for)
    assert not tl.spectrogram.pending
    image = tl.spectrogram.image.image
    assert image is not None and image.shape[0] > 50 and image.shape[1] > 100
    rect = tl.spectrogram.image.mapRectToParent(tl.spectrogram.image.boundingRect())
    duration = workbench.document.duration
    assert rect.left() == pytest.approx(0.0, abs=0.02)
    assert rect.right() == pytest.approx(duration, abs=0.02)  # on the sound's time axis
    assert float(image.std()) > 0.05  # speech, not a blank
    assert not tl.spectrogram.formants_shown and not tl.spectrogram.intensity_shown
    assert len(tl.spectrogram.formant_dots.data) == 0  # hidden: not even tracked
    with qtbot.waitSignal(tl.spectrogram.computed, timeout=30000):
        tl.spectrogram.show_formants(True)  # tracked now, off the GUI thread
    tl.spectrogram.show_intensity(True)
    assert len(tl.spectrogram.formant_dots.data) > 50
    xs, ys = tl.spectrogram.intensity_curve.getData()
    assert np.nanmax(ys) > 50  # dB
    assert tl.spectrum.vb.viewRange()[0] == pytest.approx(tl.wave.vb.viewRange()[0])
    tl.show_spectrogram(False)
    assert not tl.spectrum.isVisible()


def test_pitch_settings_are_the_documents(workbench: Workbench, qtbot, tmp_path) -> None:  # type: ignore[no-untyped-def]
    """A ceiling under the speaker's F0 leaves the track without those frames; the range is
    kept in the document's settings and comes back with it."""
    from workbench import files
    from workbench.docfile import load_document
    from workbench.qt.mainmenus import set_pitch_settings
    from workbench.qt.pitchrange import CEILING_KEY, FLOOR_KEY

    tl = workbench.window.timeline
    # synthesised speech: its pitch is tracked off the GUI thread once the speech is shown
    with qtbot.waitSignals([workbench.qdoc.loaded, tl.pitch_tracker.ready], timeout=20000):
        workbench.session.open(EXAMPLE)
    before = tl.pitch_curve.getData()[1]
    voiced = before[np.isfinite(before)]
    assert len(voiced) > 50 and np.median(voiced) > 90
    with qtbot.waitSignal(tl.pitch_tracker.ready, timeout=20000):
        set_pitch_settings(workbench.session, tl, 60.0, 90.0)
    after = tl.pitch_curve.getData()[1]
    assert np.nanmax(after) <= 90.0 + 1e-6 and np.isfinite(after).sum() < len(voiced)
    path = tmp_path / "doc.ruthwb"
    files.save(workbench.session, path)
    saved = load_document(path).settings
    assert (saved[FLOOR_KEY], saved[CEILING_KEY]) == (60.0, 90.0)
