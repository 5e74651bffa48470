"""Video export: the animation with its speech, side by side with the footage at its
offset, a cancel that leaves no file, and the window's progress dialog (the export off
the GUI thread)."""

from __future__ import annotations

from pathlib import Path

import av
import numpy as np
import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QImage
from PySide6.QtWidgets import QPushButton

from workbench.export import ExportCancelled, ExportJob, FootageFrames, export_video
from workbench.qt.build import Workbench
from test_workbench_footage import FPS, frame_index, make_counter_video
from workbench_fakes import EXAMPLE, RATE_HZ, golden_schedule, voiced_samples

SIZE = (160, 120)


def job(out: Path, footage: Path | None = None, offset: float = 0.0) -> ExportJob:
    schedule = golden_schedule()
    return ExportJob(schedule, voiced_samples(schedule), RATE_HZ, out, size=SIZE, fps=FPS,
                     footage=footage, footage_offset=offset)


def decoded(path: Path) -> list[np.ndarray]:
    with av.open(str(path)) as container:
        return [f.to_ndarray(format="rgb24") for f in container.decode(video=0)]


def as_qimage(rgb: np.ndarray) -> QImage:
    rgb = np.ascontiguousarray(rgb)
    return QImage(rgb.data, rgb.shape[1], rgb.shape[0], 3 * rgb.shape[1],
                  QImage.Format.Format_RGB888).copy()


@pytest.fixture
def counter_video(tmp_path: Path) -> Path:
    return make_counter_video(tmp_path / "counter.mp4", frames=200)


def test_the_export_has_every_frame_and_the_speech(tmp_path: Path) -> None:
    out = tmp_path / "face.mp4"
    seen: list[tuple[int, int]] = []
    info = export_video(job(out), progress=lambda done, total: seen.append((done, total)))
    frames = decoded(out)
    assert len(frames) == info.frames == seen[-1][0] == seen[-1][1]
    assert frames[0].shape == (SIZE[1], SIZE[0], 3)
    with av.open(str(out)) as container:
        assert container.streams.audio[0].codec_context.name == "aac"
    assert info.audio_seconds == pytest.approx(info.video_seconds, abs=0.05)


def test_side_by_side_the_footage_is_at_its_offset(tmp_path: Path, counter_video: Path) -> None:
    out = tmp_path / "both.mp4"
    export_video(job(out, counter_video, offset=0.5))
    frames = decoded(out)
    assert frames[0].shape == (SIZE[1], 2 * SIZE[0], 3)
    face = frames[40][:, : SIZE[0]]
    assert face.std() > 10  # the face on the left
    for k in (0, 17, 40, 90):
        footage = as_qimage(frames[k][:, SIZE[0]:])
        assert frame_index(footage) == round(k + 0.5 * FPS), k  # footage frame k + 15


def test_footage_before_its_start_is_black(counter_video: Path) -> None:
    frames = FootageFrames(counter_video, FPS, -1.0, SIZE)
    try:
        assert frames.frame(0).max() == 0  # 1 s before the footage begins
        assert frame_index(as_qimage(frames.frame(45))) == 15
    finally:
        frames.close()


def test_cancel_leaves_no_file(tmp_path: Path) -> None:
    out = tmp_path / "cancelled.mp4"
    done: list[int] = []
    with pytest.raises(ExportCancelled, match="export cancelled at frame 11 of 128"):
        export_video(job(out), progress=lambda d, _: done.append(d),
                     cancelled=lambda: len(done) >= 10)
    assert list(tmp_path.iterdir()) == []  # neither the file nor its .part


@pytest.mark.usefixtures("qapp")
def test_the_window_exports_beside_the_footage_with_a_dialog(workbench: Workbench, qtbot,  # type: ignore[no-untyped-def]
                                                             tmp_path: Path, counter_video: Path) -> None:
    with qtbot.waitSignal(workbench.qdoc.loaded, timeout=10000):
        workbench.session.open(EXAMPLE)
    workbench.window.set_footage(counter_video, 0.25)
    out = tmp_path / "window.mp4"
    export = workbench.window.export_video(out)
    assert export is not None and export.dialog.isVisible()
    with qtbot.waitSignal(export.finished, timeout=60000) as blocker:
        pass
    assert blocker.args[0] is True, blocker.args
    assert export.frames_done == 128
    assert "exported 128 frames" in workbench.window.statusBar().currentMessage()
    assert decoded(out)[0].shape == (480, 1280, 3)
    with qtbot.waitSignal(workbench.window.viewport.painted, timeout=5000):
        workbench.window.viewport.update()  # the GL viewport still works: no EGL context here


@pytest.mark.usefixtures("qapp")
def test_cancelling_the_dialog_stops_the_export(workbench: Workbench, qtbot,  # type: ignore[no-untyped-def]
                                                tmp_path: Path) -> None:
    with qtbot.waitSignal(workbench.qdoc.loaded, timeout=10000):
        workbench.session.open(EXAMPLE)
    out = tmp_path / "cancelled.mp4"
    export = workbench.window.export_video(out)
    assert export is not None
    button = export.dialog.findChild(QPushButton)
    assert button.text() == "Cancel"
    with qtbot.waitSignal(export.finished, timeout=30000) as blocker:
        qtbot.mouseClick(button, Qt.MouseButton.LeftButton)
    assert blocker.args == [False, "export cancelled; no file written"]
    assert not export.dialog.isVisible()
    assert list(tmp_path.iterdir()) == []
