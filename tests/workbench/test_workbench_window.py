"""The main window under Xvfb (xcb): its parts, the GL viewport, scrubbing, stale replies,
playback on a fake clock, zoom and scroll."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtGui import QImage

from workbench.qt.build import Workbench, build_workbench
from workbench.qt.viewport import DisplayViewport
from workbench_fakes import EXAMPLE, close_workbench, FakeSynthesiser, figure6_markup
from fake_time import FakeTime

pytestmark = pytest.mark.usefixtures("qapp")


def pixels(image: QImage) -> np.ndarray:
    """(h, w, 3) uint8 of a QImage."""
    rgb = image.convertToFormat(QImage.Format.Format_RGB888)
    h, w = rgb.height(), rgb.width()
    data = np.frombuffer(rgb.constBits(), np.uint8, count=rgb.bytesPerLine() * h)
    return data.reshape(h, rgb.bytesPerLine())[:, : 3 * w].reshape(h, w, 3).copy()


def open_example(wb: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    with qtbot.waitSignal(wb.qdoc.loaded, timeout=10000):
        wb.session.open(EXAMPLE)


def fresh_frame(wb: Workbench, qtbot) -> np.ndarray:  # type: ignore[no-untyped-def]
    with qtbot.waitSignal(wb.window.viewport.painted, timeout=5000):
        wb.window.viewport.update()
    return pixels(wb.window.viewport.frame())


def test_the_window_has_every_part(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    w = workbench.window
    assert isinstance(w.viewport, DisplayViewport)
    assert w.viewport.isVisible() and w.timeline.isVisible()
    assert len(w.timeline.wave_curve.getData()[0]) == len(workbench.document.loaded.samples)  # type: ignore[union-attr]
    # synthesised speech's pitch is tracked off the GUI thread, after the face is shown
    assert workbench.document.loaded.pitch_deferred  # type: ignore[union-attr]
    qtbot.waitUntil(lambda: w.timeline.pitch_curve.getData()[1] is not None
                    and np.isfinite(w.timeline.pitch_curve.getData()[1]).sum() > 50, timeout=20000)
    ticks = w.timeline.tiers.getAxis("left")._tickLevels[0]
    assert [name for _, name in ticks] == [t.name for t in workbench.document.template.tiers]
    assert w.windowTitle().replace("[*]", "") == "figure6.ruth — RUTH Workbench"  # [*]: unsaved
    assert "8 words, 3 phrases, 4 actions" in w.statusBar().currentMessage()
    assert "(kal)" not in w.statusBar().currentMessage()  # the fake voice said it
    assert '(far ((register "HL")' in w.markup_text.toPlainText()


def test_the_busy_bar_shows_only_a_request_that_takes_a_while(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    from workbench.qt.window import BUSY_BAR_AFTER_MS

    doc, bar = workbench.document, workbench.window.busy_bar
    doc.new_request()  # answered at once (as Festival answers an edit): no bar flickers
    doc.cancel_requests()
    qtbot.wait(BUSY_BAR_AFTER_MS + 100)
    assert not bar.isVisible()
    doc.new_request()  # still unanswered after a while: the bar says so
    qtbot.waitUntil(bar.isVisible, timeout=5000)
    doc.cancel_requests()
    assert not bar.isVisible()


def test_the_viewport_paints_a_face(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    frame = fresh_frame(workbench, qtbot)
    h, w, _ = frame.shape
    assert h > 100 and w > 100 and frame.std() > 10  # not blank
    centre = frame[int(h * 0.35):int(h * 0.65), int(w * 0.4):int(w * 0.6)].reshape(-1, 3)
    r, g, b = (centre[:, i].astype(int) for i in range(3))
    skin = (r > 150) & (r > g + 15) & (g > b + 10)
    assert skin.mean() > 0.5, "the middle of the viewport is not face-coloured"


def test_scrubbing_shows_the_face_at_that_instant(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    doc = workbench.document
    brow = next(a for a in doc.loaded.schedule.actions if a.channel == "brow")  # type: ignore[union-attr]
    doc.set_cursor(brow.start - 0.1)
    rest, rest_params = fresh_frame(workbench, qtbot), workbench.window.viewport.params
    doc.set_cursor((brow.peak_start + brow.peak_end) / 2)
    peak, peak_params = fresh_frame(workbench, qtbot), workbench.window.viewport.params
    assert peak_params.brow_inner > 0.5 > rest_params.brow_inner
    h = rest.shape[0]
    brows = slice(int(h * 0.15), int(h * 0.45))  # the forehead and brows
    assert np.abs(peak[brows].astype(int) - rest[brows].astype(int)).mean() > 1.0
    assert workbench.window.face_table.item(0, 0).text() == f"{peak_params.brow_inner:+.3f}"


def test_clicking_the_timeline_moves_the_cursor_and_dragging_selects(
        workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    tl, doc = workbench.window.timeline, workbench.document
    tl.wave.vb.clicked.emit(1.25)
    assert doc.cursor == 1.25 and tl.cursors[2].value() == 1.25
    tl.tiers.vb.dragged.emit(2.0, 1.0, True)
    assert doc.selection == (1.0, 2.0) and all(r.isVisible() for r in tl.regions)
    assert "selection 1.000–2.000 s" in workbench.window.time_label.text()
    tl.cursors[1].setValue(3.0)  # dragging the cursor line in the pitch plot
    assert doc.cursor == 3.0


def test_zoom_and_scroll_move_every_plot_together(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    tl, doc = workbench.window.timeline, workbench.document
    doc.set_cursor(2.0)
    tl.zoom(0.25)
    lo, hi = tl.visible_range()
    assert hi - lo == pytest.approx(doc.duration / 4, rel=1e-3) and lo < 2.0 < hi
    tl.scrollbar.setValue(0)
    assert tl.visible_range()[0] == pytest.approx(0.0, abs=1e-3)
    assert tl.tiers.vb.viewRange()[0] == pytest.approx(list(tl.visible_range()), abs=1e-6)
    tl.zoom_all()
    assert tl.visible_range() == pytest.approx((0.0, doc.duration), abs=1e-3)


def test_a_stale_worker_result_never_replaces_a_newer_one(
        workbench: Workbench, fake_synth: FakeSynthesiser, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    doc, session = workbench.document, workbench.session
    shown = doc.loaded
    fake_synth.hold()
    session.resynthesise()
    assert fake_synth.started.acquire(timeout=10)
    newer = figure6_markup()
    doc.set_markup(newer)
    session.resynthesise()
    assert doc.loaded is shown  # the previous result stays on screen meanwhile
    with qtbot.waitSignal(workbench.qdoc.loaded, timeout=10000) as blocker:
        fake_synth.release()
    assert blocker.args[0].markup is newer and doc.loaded.markup is newer  # type: ignore[union-attr]
    assert not doc.busy


def test_playback_follows_the_clock_and_stops_at_the_end(qtbot, fake_synth) -> None:  # type: ignore[no-untyped-def]
    fake = FakeTime()
    wb = build_workbench(synthesiser=fake_synth, sync=True, time_source=fake)
    try:
        wb.session.open(EXAMPLE)
        doc, pb = wb.document, wb.playback
        doc.set_cursor(1.0)
        pb.play()
        assert pb.playing
        fake.t += 0.5
        pb.tick()
        assert doc.cursor == pytest.approx(1.5)
        assert wb.window.viewport.params == doc.face_at(1.5)
        fake.t += 10.0
        pb.tick()
        assert doc.cursor == pytest.approx(doc.duration) and not pb.playing
    finally:
        close_workbench(wb)


def test_play_selection_loops_and_a_click_stops_it(qtbot, fake_synth) -> None:  # type: ignore[no-untyped-def]
    fake = FakeTime()
    wb = build_workbench(synthesiser=fake_synth, sync=True, time_source=fake)
    try:
        wb.session.open(EXAMPLE)
        doc, pb = wb.document, wb.playback
        doc.set_selection((1.0, 2.0))
        wb.window.actions_by_name["loop"].setChecked(True)
        wb.window.actions_by_name["play_selection"].trigger()
        # the editing window is a client of the pipeline ruth live runs: its span is the
        # request playing there, on that pipeline's clock
        status = pb.live.status()
        assert status["state"] == "playing" and status["clock"] == "system"
        fake.t += 2.5
        pb.tick()
        assert doc.cursor == pytest.approx(1.5) and pb.playing
        wb.window.timeline.wave.vb.clicked.emit(3.0)
        assert not pb.playing and doc.cursor == 3.0
        qtbot.waitUntil(lambda: pb.live.status()["state"] == "idle", timeout=5000)
        assert doc.cursor == 3.0
    finally:
        close_workbench(wb)


def test_playback_redraws_the_viewport_on_the_timer(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    open_example(workbench, qtbot)
    viewport = workbench.window.viewport
    before = viewport.frames_painted
    workbench.playback.play()
    qtbot.waitUntil(lambda: viewport.frames_painted >= before + 10, timeout=5000)
    workbench.playback.stop()
    assert workbench.document.cursor > 0.0



def test_real_mouse_click_and_drag_on_the_waveform(workbench: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    from PySide6.QtCore import QPoint, QPointF, Qt
    from PySide6.QtTest import QTest

    open_example(workbench, qtbot)
    tl, doc = workbench.window.timeline, workbench.document
    view = tl.graphics
    qtbot.waitUntil(lambda: tl.wave.vb.width() > 100)

    def pixel(t: float) -> QPoint:
        ylo, yhi = tl.wave.vb.viewRange()[1]
        return view.mapFromScene(tl.wave.vb.mapViewToScene(QPointF(t, (ylo + yhi) / 2)))
    QTest.mouseClick(view.viewport(), Qt.MouseButton.LeftButton, pos=pixel(1.0))
    assert doc.cursor == pytest.approx(1.0, abs=0.02)
    a, b = pixel(1.5), pixel(2.5)
    QTest.mousePress(view.viewport(), Qt.MouseButton.LeftButton, pos=a)
    for k in range(1, 11):
        QTest.mouseMove(view.viewport(), a + (b - a) * (k / 10))
    QTest.mouseRelease(view.viewport(), Qt.MouseButton.LeftButton, pos=b)
    assert doc.selection == pytest.approx((1.5, 2.5), abs=0.05)
    assert doc.cursor == pytest.approx(1.5, abs=0.05)
