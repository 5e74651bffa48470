"""A schedule as H.264 video with its speech as AAC audio, in sync (PyAV, no system ffmpeg).

The video has one frame per 1/fps of audio (frame i shows time i/fps) and the audio is
padded with silence to the video's length, so both streams last equally long. The file
is written beside its destination and renamed into place: an error or an interrupt
leaves nothing half-written behind.

Rendering and encoding overlap: the calling thread (which owns the GL context) draws each
frame and reads it back into one of a few reused buffers; an encoder thread turns the
buffers into H.264 (PyAV's encoder releases the GIL), through a bounded queue, so neither
waits for the other beyond the queue's depth.
"""

from __future__ import annotations

import os
import queue
import threading
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import av
import numpy as np
import numpy.typing as npt

from ruth_engine.animate.gaze import Gaze
from ruth_engine.animate.settings import Coarticulation, Jogs
from ruth_engine.animate.track import FaceTrack, animate
from ruth_engine.audio import read_audio
from ruth_engine.errors import RuthError
from ruth_engine.render.offscreen import Offscreen
from ruth_engine.render.renderer import HeadRenderer
from ruth_engine.schedule.model import Schedule

Progress = Callable[[int, int], None]  # (frames done, frames in all)
# (frame index, the face (h, w, 3) uint8) -> the frame to encode (H, W, 3) uint8, W and H
# even and the same for every frame: e.g. the face side by side with other footage.
Compose = Callable[[int, npt.NDArray[np.uint8]], npt.NDArray[np.uint8]]
AUDIO_CHUNK = 1024  # samples per AAC frame
# Frames in flight between the renderer and the encoder: enough to ride out the encoder's
# uneven pace (x264 look-ahead), few enough to bound memory (each frame w*h*3 bytes).
QUEUE_FRAMES = 4
# Visually lossless for faces (crf <= 20; lower is better).
X264_OPTIONS = {"preset": "veryfast", "crf": "18"}


class VideoError(RuthError):
    """The video could not be made: a missing output folder, or the encoder failed
    (unreadable audio is the AudioError of ruth_engine.audio)."""


@dataclass(frozen=True)
class VideoInfo:
    path: Path
    frames: int
    fps: int
    video_seconds: float
    audio_seconds: float


def render_video(schedule: Schedule, audio_path: str | Path, out_path: str | Path,
                 size: tuple[int, int] = (640, 480), fps: int = 30, view: str = "front",
                 supersample: int = 1, progress: Progress | None = None,
                 coarticulation: Coarticulation | None = None,
                 jogs: Jogs | None = None, compose: Compose | None = None,
                 renderer: HeadRenderer | None = None, gaze: Gaze | None = None) -> VideoInfo:
    """Render every frame of ``schedule`` with its audio into ``out_path`` (.mp4);
    ``coarticulation``, ``jogs`` and ``gaze`` replace the default animation settings; ``compose``
    turns each rendered face into the frame encoded; ``renderer`` replaces the shared
    standalone one (a thread of its own needs a context of its own). An exception from
    ``progress`` or ``compose`` (a cancel) stops the render and leaves no file."""
    if size[0] % 2 or size[1] % 2:
        raise VideoError(f"H.264 needs an even width and height, not {size[0]}x{size[1]}")
    out = Path(out_path)
    if not out.parent.is_dir():
        raise VideoError(f"{out}: the folder {out.parent} does not exist")
    samples, rate = read_audio(audio_path)
    track = animate(schedule, fps, coarticulation=coarticulation, jogs=jogs, gaze=gaze)
    n_frames = track.values.shape[0]
    video_seconds = n_frames / fps
    samples = _fit(samples, round(video_seconds * rate))
    part = out.with_name(f".{out.name}.part")
    try:
        try:
            _encode(part, track, samples, rate, size, fps, view, supersample, progress, compose,
                    renderer)
        except av.error.FFmpegError as exc:
            raise VideoError(f"{out}: the video encoder failed ({exc})") from exc
        os.replace(part, out)
    except BaseException:
        part.unlink(missing_ok=True)
        raise
    return VideoInfo(out, n_frames, fps, video_seconds, len(samples) / rate)


def _fit(samples: npt.NDArray[np.float32], n: int) -> npt.NDArray[np.float32]:
    """Pad with silence (or trim) to exactly n samples."""
    if len(samples) >= n:
        return samples[:n]
    return np.concatenate([samples, np.zeros(n - len(samples), np.float32)])


def _encode(path: Path, track: FaceTrack, samples: npt.NDArray[np.float32], rate: int,
            size: tuple[int, int], fps: int, view: str, supersample: int,
            progress: Progress | None, compose: Compose | None = None,
            renderer: HeadRenderer | None = None) -> None:
    n_frames = track.values.shape[0]
    offscreen = Offscreen(size, supersample, renderer)
    try:
        with av.open(str(path), mode="w", format="mp4") as container:
            video = container.add_stream("libx264", rate=fps)
            video.width, video.height = size
            video.pix_fmt = "yuv420p"
            video.options = dict(X264_OPTIONS)
            audio = container.add_stream("aac", rate=rate)
            audio.layout = "mono"
            encoder = _Encoder(container, video)
            try:
                for i in range(n_frames):
                    buffer = encoder.free_buffer(offscreen.size)
                    image = offscreen.image_into(buffer, track.frame(i), view)
                    if compose is not None:
                        image = compose(i, image)
                        if i == 0:
                            video.height, video.width = image.shape[:2]
                    encoder.put(image, buffer)
                    if progress is not None:
                        progress(i + 1, n_frames)
                encoder.finish()
            finally:
                encoder.stop()
            _encode_audio(container, audio, samples, rate)
    finally:
        offscreen.release()


class _Encoder:
    """A thread that encodes and muxes the video frames put to it, in order.

    Buffers circulate: the renderer takes a free one, fills it and puts it; the encoder
    gives it back once its pixels are copied into the encoder's frame. An error on the
    thread is raised again in the renderer's thread at its next call.
    """

    def __init__(self, container: av.container.OutputContainer,
                 stream: av.video.stream.VideoStream) -> None:
        self.container, self.stream = container, stream
        # (the frame to encode, the buffer to give back once it is copied), None: the end
        self.todo: queue.Queue[tuple[npt.NDArray[np.uint8], npt.NDArray[np.uint8]] | None] = \
            queue.Queue(QUEUE_FRAMES)
        self.free: queue.Queue[npt.NDArray[np.uint8]] = queue.Queue()
        self.made = 0
        self.error: BaseException | None = None
        self.stopping = threading.Event()
        self.thread = threading.Thread(target=self._run, name="ruth-video-encoder", daemon=True)
        self.thread.start()

    def free_buffer(self, size: tuple[int, int]) -> npt.NDArray[np.uint8]:
        """A (h, w, 3) buffer the encoder is done with, or a new one (at most the queue's
        depth + 2 are ever made)."""
        self._check()
        try:
            return self.free.get_nowait()
        except queue.Empty:
            self.made += 1
            return np.empty((size[1], size[0], 3), np.uint8)

    def put(self, image: npt.NDArray[np.uint8], buffer: npt.NDArray[np.uint8]) -> None:
        """Encode ``image``; ``buffer`` (from :meth:`free_buffer`; ``image`` or what it was
        made from) is reused once ``image`` is copied."""
        while True:
            self._check()
            try:
                self.todo.put((image, buffer), timeout=0.1)
                return
            except queue.Full:
                continue

    def finish(self) -> None:
        """Flush the encoder and wait for the last packet to be muxed."""
        self.put_end()
        self.thread.join()
        self._check()

    def put_end(self) -> None:
        while self.thread.is_alive():
            try:
                self.todo.put(None, timeout=0.1)
                return
            except queue.Full:
                continue

    def stop(self) -> None:
        """End the thread whatever happened (a cancel, an error): drop what is queued."""
        if not self.thread.is_alive():
            return
        self.stopping.set()
        self.put_end()
        self.thread.join()

    def _check(self) -> None:
        if self.error is not None:
            raise self.error

    def _run(self) -> None:
        try:
            while (item := self.todo.get()) is not None:
                if self.stopping.is_set():
                    continue
                image, buffer = item
                frame = av.VideoFrame.from_ndarray(image, format="rgb24")
                self.free.put(buffer)
                self.container.mux(self.stream.encode(frame))
            if not self.stopping.is_set():
                self.container.mux(self.stream.encode(None))
        except BaseException as exc:  # raised again on the renderer's thread
            self.error = exc


def _encode_audio(container: av.container.OutputContainer, stream: av.audio.AudioStream,
                  samples: npt.NDArray[np.float32], rate: int) -> None:
    for start in range(0, len(samples), AUDIO_CHUNK):
        chunk = samples[start:start + AUDIO_CHUNK].reshape(1, -1)
        frame = av.AudioFrame.from_ndarray(chunk, format="flt", layout="mono")
        frame.sample_rate = rate
        frame.pts = start
        frame.time_base = Fraction(1, rate)
        container.mux(stream.encode(frame))
    container.mux(stream.encode(None))
