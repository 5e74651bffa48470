"""Footage and video export from the File menu: the footage the document names is shown,
its offset is saved with the document, and a video can be exported."""

from __future__ import annotations

from pathlib import Path

import av
import pytest

from workbench import files
from workbench.docfile import load_document
from workbench.qt.menus import FileActions
from workbench_fakes import EXAMPLE
from test_workbench_footage import make_counter_video


@pytest.fixture
def file_actions(workbench) -> FileActions:  # type: ignore[no-untyped-def]
    actions = FileActions(workbench.window, workbench.session, workbench.qdoc)
    yield actions  # type: ignore[misc]
    actions.close()


def test_the_menu_has_footage_and_video_export(file_actions) -> None:  # type: ignore[no-untyped-def]
    assert "open_footage" in file_actions.actions
    assert file_actions.actions["export_video"].shortcut().toString() == "Ctrl+E"


def test_footage_set_on_the_session_shows_and_its_offset_is_saved(  # type: ignore[no-untyped-def]
        workbench, file_actions, qtbot, tmp_path: Path) -> None:
    with qtbot.waitSignal(workbench.qdoc.busy, check_params_cb=lambda b: not b, timeout=10000):
        workbench.session.open(EXAMPLE)
    video = make_counter_video(tmp_path / "take.mp4")
    files.set_footage(workbench.session, video, 0.5)
    window = workbench.window
    assert window.footage.path == video.resolve()
    assert window.footage_panel.offset.value() == pytest.approx(0.5)
    window.footage_panel.offset.setValue(1.25)  # the coder adjusts the offset
    assert workbench.session.media.footage_offset_s == pytest.approx(1.25)
    assert window.footage.offset == pytest.approx(1.25)
    assert file_actions.save_as(tmp_path / "doc")
    saved = load_document(tmp_path / "doc.ruthwb")
    assert saved.media.footage == video.resolve()
    assert saved.media.footage_offset_s == pytest.approx(1.25)


def test_a_video_recording_is_its_own_footage() -> None:
    from workbench.docfile import Media

    assert files.shown_footage(Media(recording=Path("/x/take.mov"))) == Path("/x/take.mov")
    assert files.shown_footage(Media(recording=Path("/x/take.wav"))) is None
    assert files.shown_footage(Media(recording=Path("/x/a.mov"), footage=Path("/x/b.mp4"))) \
        == Path("/x/b.mp4")


def test_export_video_writes_the_animation_with_speech(  # type: ignore[no-untyped-def]
        workbench, file_actions, qtbot, tmp_path: Path, monkeypatch) -> None:
    with qtbot.waitSignal(workbench.qdoc.busy, check_params_cb=lambda b: not b, timeout=10000):
        workbench.session.open(EXAMPLE)
    out = tmp_path / "face"
    monkeypatch.setattr("workbench.qt.settings.QFileDialog.getSaveFileName",
                        lambda *a, **k: (str(out), "Video (*.mp4)"))
    file_actions.actions["export_video"].trigger()
    export = workbench.window.video_export
    assert export is not None
    qtbot.waitUntil(lambda: (tmp_path / "face.mp4").exists(), timeout=120000)
    with av.open(str(tmp_path / "face.mp4")) as container:
        assert {s.type for s in container.streams} == {"video", "audio"}
