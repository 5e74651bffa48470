"""The footage beside the viewport (QtMultimedia through a QVideoSink): a test video whose
frames carry their own index in white blocks must show the frame at cursor + offset,
scrubbing and playing, within a frame."""

from __future__ import annotations

from pathlib import Path

import av
import numpy as np
import pytest
from PySide6.QtGui import QImage

from workbench.qt.build import Workbench
from workbench_fakes import EXAMPLE

pytestmark = pytest.mark.usefixtures("qapp")

FPS = 30
SIZE = (320, 240)
BITS = 8  # the frame index, one 40-pixel column a bit, white = 1


def counter_frame(i: int) -> np.ndarray:
    w, h = SIZE
    image = np.zeros((h, w, 3), np.uint8)  # (h, w, 3)
    for b in range(BITS):
        if (i >> b) & 1:
            image[: h // 2, b * 40:(b + 1) * 40] = 255
    image[h // 2:, :, 2] = 160  # a blue lower half, to see it in screenshots
    return image


def make_counter_video(path: Path, frames: int = 180) -> Path:
    with av.open(str(path), "w") as container:
        stream = container.add_stream("libx264", rate=FPS)
        stream.width, stream.height = SIZE
        stream.pix_fmt = "yuv420p"
        stream.options = {"preset": "veryfast", "g": str(FPS)}
        for i in range(frames):
            container.mux(stream.encode(av.VideoFrame.from_ndarray(counter_frame(i), format="rgb24")))
        container.mux(stream.encode(None))
    return path


def frame_index(image: QImage) -> int:
    rgb = image.convertToFormat(QImage.Format.Format_RGB888)
    h, w = rgb.height(), rgb.width()
    data = np.frombuffer(rgb.constBits(), np.uint8, count=rgb.bytesPerLine() * h)
    row = data.reshape(h, rgb.bytesPerLine())[h // 4, : 3 * w].reshape(w, 3)
    scale = w / SIZE[0]
    return sum(1 << b for b in range(BITS) if row[int((b * 40 + 20) * scale)].mean() > 128)


@pytest.fixture
def counter_video(tmp_path: Path) -> Path:
    return make_counter_video(tmp_path / "counter.mp4")


def open_example(wb: Workbench, qtbot) -> None:  # type: ignore[no-untyped-def]
    with qtbot.waitSignal(wb.qdoc.loaded, timeout=10000):
        wb.session.open(EXAMPLE)


def test_the_made_video_says_its_frame_numbers(counter_video: Path) -> None:
    with av.open(str(counter_video)) as container:
        for i, frame in enumerate(container.decode(video=0)):
            rgb = frame.to_ndarray(format="rgb24")
            image = QImage(rgb.data, rgb.shape[1], rgb.shape[0], 3 * rgb.shape[1],
                           QImage.Format.Format_RGB888)
            assert frame_index(image) == i


def test_scrubbing_shows_the_frame_at_cursor_plus_offset(workbench: Workbench, qtbot,  # type: ignore[no-untyped-def]
                                                         counter_video: Path) -> None:
    open_example(workbench, qtbot)
    window, doc = workbench.window, workbench.document
    with qtbot.waitSignal(window.footage.frame_shown, timeout=5000):
        window.set_footage(counter_video, offset=0.5)
    assert window.footage_panel.isVisible()
    assert window.footage_panel.offset.value() == 0.5
    for cursor in (1.0, 2.37, 0.2, 3.1):
        with qtbot.waitSignal(window.footage.frame_shown, timeout=5000):
            doc.set_cursor(cursor)
        qtbot.waitUntil(lambda: window.footage.shown_at is not None
                        and abs(window.footage.shown_at - (cursor + 0.5)) <= 1 / FPS + 1e-3,
                        timeout=3000)
        assert abs(frame_index(window.footage.image) / FPS - (cursor + 0.5)) <= 1 / FPS + 1e-3
    window.footage_panel.offset.setValue(1.25)  # the spin box moves the footage
    qtbot.waitUntil(lambda: abs(frame_index(window.footage.image) - (3.1 + 1.25) * FPS) <= 1,
                    timeout=3000)


def test_playing_the_footage_follows_the_clock(workbench: Workbench, qtbot,  # type: ignore[no-untyped-def]
                                               counter_video: Path) -> None:
    open_example(workbench, qtbot)
    window, playback = workbench.window, workbench.playback
    with qtbot.waitSignal(window.footage.frame_shown, timeout=5000):
        window.set_footage(counter_video, offset=0.3)
    strays: list[float] = []  # seconds, the frame's start less the footage time wanted
    off_by: list[int] = []  # frames, the frame shown less the one that should be

    def check(_: float) -> None:
        if playback.playing and workbench.document.cursor > 0.5:
            wanted = playback.clock.now() + 0.3
            shown = frame_index(window.footage.image)
            strays.append(shown / FPS - wanted)
            off_by.append(shown - int(wanted * FPS))
    window.footage.frame_shown.connect(check)
    workbench.document.set_cursor(0.0)
    seeks = window.footage.seeks
    playback.play()
    qtbot.waitUntil(lambda: workbench.document.cursor > 2.5, timeout=8000)
    playback.stop()
    strays_ms = np.round(np.array(strays) * 1000)
    print(f"footage frame start minus clock as each frame came (ms): {strays_ms.tolist()}")
    print(f"frames off: {off_by}")
    assert len(strays) > 40  # about 30 frames a second
    # within a frame, but for a moment now and then when the GUI thread was busy elsewhere
    # (the frame then comes late to this check, and to the screen)
    within = np.mean([abs(n) <= 1 for n in off_by])
    assert within >= 0.9 and max(abs(n) for n in off_by) <= 4, off_by
    assert np.median(np.abs(strays)) < 1 / FPS
    assert window.footage.seeks - seeks < 10  # it played, not seeked frame by frame
