"""Recording mode in the window: the Festival | Recording switch on the same annotations,
and an edit shown by the viewport soon after, on the recording (no re-alignment)."""

from __future__ import annotations

import time

import pytest
from PySide6.QtCore import Qt

from workbench import files
from workbench.qt.menus import FileActions
from workbench_fakes import EXAMPLE
from recording_fakes import FakeAligner, recording_wav


@pytest.fixture
def recording_bench(workbench, tmp_path):  # type: ignore[no-untyped-def]
    workbench.session.aligner = FakeAligner()
    actions = FileActions(workbench.window, workbench.session, workbench.qdoc)
    yield workbench, actions, recording_wav(tmp_path)
    actions.close()


def idle(qtbot, wb):  # type: ignore[no-untyped-def]
    return qtbot.waitSignal(wb.qdoc.busy, check_params_cb=lambda busy: not busy, timeout=10000)


def test_the_switch_compares_festival_and_the_recording(recording_bench, qtbot) -> None:  # type: ignore[no-untyped-def]
    wb, actions, wav = recording_bench
    with idle(qtbot, wb):
        wb.session.open(EXAMPLE)
    assert wb.document.loaded.schedule.voice == "fake"
    with idle(qtbot, wb):
        files.attach_recording(wb.session, wav)
    assert actions.actions["mode_recording"].isChecked()
    recorded = wb.document.loaded
    assert recorded.schedule.audio == "take1.wav" and recorded.schedule.voice is None
    button = actions.actions["mode_festival"].associatedObjects()[-1]
    with idle(qtbot, wb):
        qtbot.mouseClick(button, Qt.MouseButton.LeftButton)
    assert wb.document.loaded.schedule.voice == "fake" and wb.session.media.mode == "festival"
    with idle(qtbot, wb):
        actions.actions["mode_recording"].trigger()
    assert wb.document.loaded.samples is recorded.samples  # the same recording, not re-read
    assert wb.session.aligner.calls == 1


def test_an_edit_reaches_the_viewport_without_aligning_again(recording_bench, qtbot) -> None:  # type: ignore[no-untyped-def]
    wb, actions, wav = recording_bench
    with idle(qtbot, wb):
        files.open_recording(wb.session, wav, files.read_transcript(EXAMPLE)[0])
    wb.document.set_cursor(1.9)
    before = wb.document.face_at(1.9)
    qtbot.wait(200)
    edit = files.with_attribute(wb.document.markup, 2, "brow", "4")
    edit = files.with_attribute(edit, 5, "brow", None)
    edit = files.with_attribute(edit, 3, "brow", None)
    times: dict[str, float] = {}
    wb.qdoc.loaded.connect(lambda _l: times.setdefault("loaded", time.perf_counter()))
    # the viewport paints the new face as soon as it has it (it may do so while the loaded
    # signal is still being handed round): a paint counts once the document's face is new
    wb.window.viewport.painted.connect(
        lambda: wb.document.face_at(1.9) != before
        and times.setdefault("painted", time.perf_counter()))
    started = time.perf_counter()
    wb.session.resynthesise(edit)
    qtbot.waitUntil(lambda: "painted" in times, timeout=2000)
    assert wb.document.face_at(1.9) != before
    took = times["painted"] - started
    print(f"edit -> schedule shown {1000 * (times['loaded'] - started):.0f} ms, "
          f"-> viewport frame {1000 * took:.0f} ms")
    # The job itself takes a few ms (test_workbench_recording.py holds it to 100 ms); the
    # rest is the views redrawing. Here only a gross regression fails.
    assert took < 0.3, f"{took * 1000:.0f} ms from the edit to the viewport's frame"
    assert wb.session.aligner.calls == 1
