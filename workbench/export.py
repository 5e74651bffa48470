"""Video export, Qt-free: the document's animation with its speech as H.264 + AAC
(``ruth_engine.render.video``), optionally side by side with the original footage,
decoded by PyAV at the schedule's frame rate with the footage offset.

It renders through a standalone EGL context of its own, made current on the calling
thread and released at the end: run it off the GUI thread (an EGL context current on the
GUI thread breaks the QOpenGLWidget's), and on any thread, whatever else is current
elsewhere. A cancel (the
``cancelled`` callback turning true) stops it between frames and leaves no file.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path

import av
import moderngl
import numpy as np
import numpy.typing as npt
import soundfile

from ruth_engine.render.offscreen import GLUnavailable
from ruth_engine.render.renderer import HeadRenderer
from ruth_engine.render.video import Progress, VideoError, VideoInfo, render_video
from ruth_engine.schedule.model import Schedule


class ExportCancelled(Exception):
    """The export was cancelled; nothing was written."""


@dataclass(frozen=True)
class ExportJob:
    schedule: Schedule
    samples: npt.NDArray[np.float32]  # (n_samples,) mono, -1..1
    sample_rate_hz: int
    out_path: Path
    size: tuple[int, int] = (640, 480)  # of the face; side by side doubles the width
    fps: int = 30
    footage: Path | None = None  # side by side when given
    footage_offset: float = 0.0  # footage seconds at document time 0


class FootageFrames:
    """The footage frame on screen at ``i / fps + offset`` seconds, fitted into ``size`` on
    black (black before the footage starts and after it ends), for i = 0, 1, 2, ..."""

    def __init__(self, path: Path, fps: int, offset: float, size: tuple[int, int]) -> None:
        self.fps, self.offset, self.size = fps, offset, size
        self._container = av.open(str(path))
        self._frames = self._decoded()
        self._current: tuple[float, av.VideoFrame] | None = None
        self._next = next(self._frames, None)
        self._end = float(self._container.duration or 0) / av.time_base

    def _decoded(self) -> Iterator[tuple[float, av.VideoFrame]]:
        for frame in self._container.decode(video=0):
            if frame.time is not None:
                yield float(frame.time), frame

    def frame(self, i: int) -> npt.NDArray[np.uint8]:
        """(h, w, 3) for output frame ``i``; asked for in increasing order."""
        t = i / self.fps + self.offset
        while self._next is not None and self._next[0] <= t + 1e-6:
            self._current, self._next = self._next, next(self._frames, None)
        w, h = self.size
        if self._current is None or t < 0 or (self._end and t >= self._end):
            return np.zeros((h, w, 3), np.uint8)
        return _fitted(self._current[1], self.size)

    def close(self) -> None:
        self._container.close()


def _fitted(frame: av.VideoFrame, size: tuple[int, int]) -> npt.NDArray[np.uint8]:
    w, h = size
    scale = min(w / frame.width, h / frame.height)
    fw, fh = max(2, round(frame.width * scale)), max(2, round(frame.height * scale))
    image = frame.reformat(width=fw, height=fh, format="rgb24").to_ndarray()  # (fh, fw, 3)
    out = np.zeros((h, w, 3), np.uint8)
    y, x = (h - fh) // 2, (w - fw) // 2
    out[y:y + fh, x:x + fw] = image
    return out


def side_by_side(footage: FootageFrames) -> Callable[[int, npt.NDArray[np.uint8]], npt.NDArray[np.uint8]]:
    """The face on the left, the footage on the right."""
    def compose(i: int, face: npt.NDArray[np.uint8]) -> npt.NDArray[np.uint8]:
        return np.ascontiguousarray(np.hstack([face, footage.frame(i)]))
    return compose


def export_video(job: ExportJob, progress: Progress | None = None,
                 cancelled: Callable[[], bool] | None = None) -> VideoInfo:
    """Write ``job.out_path``; raise :class:`ExportCancelled` when cancelled (no file then)."""
    def step(done: int, total: int) -> None:
        if cancelled is not None and cancelled():
            raise ExportCancelled(f"{job.out_path}: export cancelled at frame {done} of {total}")
        if progress is not None:
            progress(done, total)

    footage: FootageFrames | None = None
    ctx = _context()
    try:
        if job.footage is not None:
            footage = FootageFrames(job.footage, job.fps, job.footage_offset, job.size)
        with tempfile.TemporaryDirectory(prefix="ruth-export-") as tmp:
            wav = Path(tmp) / "speech.wav"
            soundfile.write(str(wav), job.samples, job.sample_rate_hz)
            return render_video(job.schedule, wav, job.out_path, size=job.size, fps=job.fps,
                                progress=step, renderer=HeadRenderer(ctx),
                                compose=side_by_side(footage) if footage is not None else None)
    except av.error.FFmpegError as exc:
        raise VideoError(f"{job.footage}: cannot read the footage ({exc})") from exc
    finally:
        if footage is not None:
            footage.close()
        ctx.release()


def _context() -> moderngl.Context:
    try:
        return moderngl.create_standalone_context(backend="egl")  # type: ignore[arg-type]
    except Exception as exc:  # moderngl raises plain Exception for a missing EGL
        raise GLUnavailable(f"cannot create a headless OpenGL context for the export ({exc})") from exc
