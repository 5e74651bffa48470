"""Reading recorded speech: any audio file, or the soundtrack of a video, as mono float32.

soundfile (libsndfile) reads WAV of any bit depth, FLAC and OGG; everything else (MP3,
M4A/AAC, the soundtrack of an MP4 or MKV) goes through PyAV (FFmpeg).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

from ruth_engine.errors import RuthError

if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt

SOUNDFILE_SUFFIXES = frozenset({".wav", ".wave", ".flac", ".ogg", ".oga", ".aiff", ".aif"})


class AudioError(RuthError):
    """An audio file that is missing, truncated, corrupt or holds no sound."""


def read_audio(path: str | Path) -> tuple[npt.NDArray[np.float32], int]:
    """The recording at ``path`` as ``(samples, sample_rate_hz)``; samples (n,) mono, -1..1."""
    source = Path(path)
    if not source.is_file():
        raise AudioError(f"{source}: no such audio file")
    if source.suffix.lower() in SOUNDFILE_SUFFIXES:
        samples, rate = _read_soundfile(source)
    else:
        samples, rate = _read_av(source)
    if samples.size == 0:
        raise AudioError(f"{source}: the file holds no audio samples")
    return samples, rate


def _read_soundfile(path: Path) -> tuple[npt.NDArray[np.float32], int]:
    import numpy as np
    import soundfile

    try:
        info = soundfile.info(str(path))
        data, rate = soundfile.read(str(path), dtype="float32", always_2d=True)
    except (soundfile.LibsndfileError, RuntimeError, OSError) as exc:
        raise AudioError(f"{path}: cannot read the audio ({exc})") from exc
    if info.frames > 0 and data.shape[0] < info.frames:  # libsndfile pads nothing: say so
        raise AudioError(f"{path}: the file is truncated: its header promises {info.frames} "
                         f"samples but only {data.shape[0]} are there")
    _check_wav_size(path, info)
    return np.ascontiguousarray(data.mean(axis=1), dtype=np.float32), int(rate)


def _check_wav_size(path: Path, info: Any) -> None:
    """libsndfile reads a WAV cut short without complaint: compare its data chunk's size."""
    if info.format != "WAV":
        return
    with path.open("rb") as handle:
        head = handle.read(1 << 16)
    at = _data_chunk(head)
    if at < 0:
        return  # an unusual layout libsndfile understood: trust it
    promised = int.from_bytes(head[at + 4:at + 8], "little")
    present = path.stat().st_size - (at + 8)
    if promised not in (0, 0xFFFFFFFF) and present < promised:
        raise AudioError(f"{path}: the WAV file is truncated: its data chunk promises "
                         f"{promised} bytes but only {present} are there")


def _data_chunk(head: bytes) -> int:
    """Offset of the ``data`` chunk header, walking the RIFF chunks; -1 if not found."""
    at = 12
    while at + 8 <= len(head):
        size = int.from_bytes(head[at + 4:at + 8], "little")
        if head[at:at + 4] == b"data":
            return at
        at += 8 + size + (size & 1)
    return -1


def _read_av(path: Path) -> tuple[npt.NDArray[np.float32], int]:
    import av
    import numpy as np

    try:
        with av.open(str(path)) as container:
            if not container.streams.audio:
                raise AudioError(f"{path}: the file has no sound track")
            stream = container.streams.audio[0]
            resampler = av.AudioResampler(format="flt", layout="mono")
            chunks: list[npt.NDArray[np.float32]] = []
            rate = 0
            for frame in container.decode(stream):
                rate = frame.sample_rate
                for out in resampler.resample(frame):
                    chunks.append(np.asarray(out.to_ndarray(), dtype=np.float32).reshape(-1))
            for out in resampler.resample(None):
                chunks.append(np.asarray(out.to_ndarray(), dtype=np.float32).reshape(-1))
    except AudioError:
        raise
    except (av.FFmpegError, OSError, ValueError) as exc:
        raise AudioError(f"{path}: cannot read the audio ({exc})") from exc
    if not chunks:
        raise AudioError(f"{path}: the file holds no audio samples")
    return np.concatenate(chunks).astype(np.float32), int(rate)
