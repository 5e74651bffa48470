"""Playback in the window (Xvfb, a fake clock): the face comes from the display process
on its own schedule, the cursor is an overlay that does not redraw the plots, the face
table follows at a low rate, and the status bar counts the frames."""

from __future__ import annotations

from collections.abc import Iterator

import pytest
from PySide6.QtWidgets import QApplication

from workbench.qt.build import Workbench, build_workbench
from workbench.qt.viewport import DisplayViewport
from workbench_fakes import EXAMPLE, FakeSynthesiser, close_workbench
from fake_time import FakeTime

pytestmark = pytest.mark.usefixtures("qapp")


@pytest.fixture
def playing(qtbot, fake_synth: FakeSynthesiser) -> Iterator[tuple[Workbench, FakeTime]]:  # type: ignore[no-untyped-def]
    fake = FakeTime()
    wb = build_workbench(synthesiser=fake_synth, sync=True, time_source=fake)
    wb.window.resize(1400, 900)
    wb.window.show()
    qtbot.waitExposed(wb.window)
    wb.session.open(EXAMPLE)
    try:
        yield wb, fake
    finally:
        close_workbench(wb)


def test_the_face_follows_the_clock_on_its_own_schedule(playing, qtbot) -> None:  # type: ignore[no-untyped-def]
    wb, fake = playing
    viewport = wb.window.viewport
    assert isinstance(viewport, DisplayViewport)
    wb.document.set_cursor(1.0)
    qtbot.waitUntil(lambda: viewport.shown_time == 1.0, timeout=10000)
    wb.playback.play()
    fake.t += 0.5  # no tick: the frames follow the clock, not the cursor
    qtbot.waitUntil(lambda: viewport.shown_time == pytest.approx(1.5), timeout=10000)
    painted = viewport.frames_painted
    qtbot.waitUntil(lambda: viewport.frames_painted >= painted + 3, timeout=10000)
    exact = wb.document.face_at(1.5)
    assert viewport.shown_params.brow_inner == pytest.approx(exact.brow_inner, abs=0.015)
    assert viewport.shown_params.jaw == pytest.approx(exact.jaw, abs=0.015)
    pixels = viewport.frame()
    assert pixels.width() == viewport.width() and not pixels.isNull()
    fake.t += 100.0
    wb.playback.tick()  # past the end: stops, and the face is the one at the end
    assert not wb.playback.playing
    qtbot.waitUntil(lambda: viewport.shown_time == pytest.approx(wb.document.duration), timeout=10000)
    assert viewport.stats.shown >= 4
    assert "shown" in wb.window.frames_label.text() and "dropped" in wb.window.frames_label.text()


def test_the_cursor_moves_over_the_plots_without_drawing_them_again(playing, qtbot) -> None:  # type: ignore[no-untyped-def]
    wb, fake = playing
    tl = wb.window.timeline
    wb.document.set_cursor(1.0)
    # the window settled first: the pitch track (off the GUI thread) and the layout held for
    # the face are in the plots (each a change of their data, which does take a new picture)
    qtbot.waitUntil(lambda: not tl.pitch_tracker.pending and not wb.window.after_face.waiting,
                    timeout=10000)
    QApplication.processEvents()
    wb.playback.play()
    # the changes play made (the cursor lines hidden) reach the overlay as one retake, a
    # zero-time timer later: let it run (on a loaded machine it came during the ticks below)
    qtbot.wait(100)
    assert tl.overlay.active and tl.overlay.isVisible()
    assert not any(line.isVisible() for line in tl.cursors)
    taken = tl.overlay.snapshots
    xs = []
    for _ in range(5):
        fake.t += 0.2
        wb.playback.tick()
        QApplication.processEvents()
        xs.append(tl.overlay._x)
    assert xs == sorted(xs) and len(set(xs)) == 5  # it moved right, tick after tick
    assert tl.overlay.snapshots == taken  # the plots were not drawn again for it
    tl.zoom(0.25)  # a new range: the picture of the plots is taken again
    qtbot.waitUntil(lambda: tl.overlay.snapshots > taken, timeout=5000)
    wb.playback.stop()
    assert not tl.overlay.isVisible()
    assert all(line.isVisible() and line.value() == wb.document.cursor for line in tl.cursors)


def test_the_face_table_follows_at_a_low_rate_while_playing(playing, qtbot) -> None:  # type: ignore[no-untyped-def]
    wb, fake = playing
    table, doc = wb.window.face_table, wb.document
    brow = next(a for a in doc.loaded.schedule.actions if a.channel == "brow")  # type: ignore[union-attr]
    doc.set_cursor(brow.start - 0.2)
    before = table.item(0, 0).text()
    wb.playback.play()
    fake.t += 0.2 + (brow.peak_start - brow.start)
    wb.playback.tick()
    assert table.item(0, 0).text() == before  # not every frame
    wb.window._slow_refresh()  # what its timer does, a few times a second
    assert table.item(0, 0).text() == f"{doc.face_at(doc.cursor).brow_inner:+.3f}" != before
    wb.playback.stop()


def test_the_face_at_a_placed_cursor_is_painted_before_the_views_after_it_redraw(  # type: ignore[no-untyped-def]
        playing, qtbot, monkeypatch) -> None:
    from workbench.qt import viewport as viewport_module

    wb, _ = playing
    viewport = wb.window.viewport
    assert isinstance(viewport, DisplayViewport)
    wb.document.set_cursor(1.0)
    qtbot.waitUntil(lambda: viewport.shown_time == 1.0, timeout=10000)  # (and it is ready)
    monkeypatch.setattr(viewport_module, "STILL_WAIT_S", 30.0)  # however slow the machine
    seen: list[float] = []
    wb.qdoc.cursor.connect(lambda _t: seen.append(viewport.shown_time))  # after the viewport
    wb.document.set_cursor(2.0)
    assert seen == [2.0]
    assert viewport.shown_params == wb.document.face_at(2.0)
    assert not viewport.face_on_its_way
