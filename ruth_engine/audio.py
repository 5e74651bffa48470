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

MAX_RATE_HZ = 768_000
MAX_CHANNELS = 64
MAX_SAMPLES = 600_000_000  # 2.4 GB of float32
SOUNDFILE_SUFFIXES = frozenset({".wav", ".wave", ".flac", ".ogg", ".oga", ".aiff", ".aif"})


class AudioError(RuthError):
    """An audio file that is missing, truncated, corrupt or holds no sound."""


def read_audio(path: str | Path, channel: int | None = None) -> tuple[npt.NDArray[np.float32], int]:
    """The recording at ``path`` as ``(samples, sample_rate_hz)``; samples (n,) mono, -1..1.

    Several channels become one by :func:`choose_channel` (``channel``: 1-based, that one).
    """
    samples, rate, _ = read_audio_noted(path, channel)
    return samples, rate


def read_audio_noted(path: str | Path, channel: int | None = None
                     ) -> tuple[npt.NDArray[np.float32], int, str]:
    """:func:`read_audio`, and how the channels were made one ("" for a mono file)."""
    import numpy as np

    source = Path(path)
    if not source.is_file():
        raise AudioError(f"{source}: no such audio file")
    if source.suffix.lower() in SOUNDFILE_SUFFIXES:
        frames, rate = _read_soundfile(source)
    else:
        frames, rate = _read_av(source)
    if frames.size == 0:
        raise AudioError(f"{source}: the file holds no audio samples")
    if not np.isfinite(frames).all():
        bad = int(np.count_nonzero(~np.isfinite(frames)))
        raise AudioError(f"{source}: {bad} samples are not finite numbers (NaN or infinity); "
                         "expected audio samples from -1 to 1")
    if channel is not None and not 1 <= channel <= frames.shape[1]:
        raise AudioError(f"{source}: --channel {channel}: the file has {frames.shape[1]} "
                         f"channel{'s' if frames.shape[1] != 1 else ''}")
    samples, note = choose_channel(frames, rate, channel)
    return np.ascontiguousarray(samples, dtype=np.float32), rate, note


def choose_channel(frames: npt.NDArray[np.float32], rate: int, channel: int | None = None
                   ) -> tuple[npt.NDArray[np.float32], str]:
    """One channel of ``frames`` (n, channels), and a note saying which and why.

    ``channel`` (1-based) is taken as asked. Otherwise the channels are mixed, unless the
    mix keeps less than half the speech energy of the best channel (antiphase channels
    cancel; speech on one channel and noise on the other drown each other): then that
    channel is taken alone. Speech energy: the energy of the 20 ms frames 10 dB or more
    above the channel's own floor (its 10th-percentile frame), so steady noise has none.
    """
    count = frames.shape[1]
    if count == 1:
        return frames[:, 0], ""
    if channel is not None:
        return frames[:, channel - 1], f"channel {channel} of {count} (as asked)"
    mix = frames.mean(axis=1)
    energies = [speech_energy(frames[:, k], rate) for k in range(count)]
    best = max(range(count), key=lambda k: energies[k])
    if energies[best] > 0 and speech_energy(mix, rate) < 0.5 * energies[best]:
        return frames[:, best], (f"channel {best + 1} of {count}: it has the most speech "
                                 "energy and mixing the channels would lose most of it "
                                 "(use --channel N to choose)")
    return mix, f"the {count} channels mixed"


def speech_energy(samples: npt.NDArray[np.float32], rate: int) -> float:
    import numpy as np

    frame = max(1, rate // 50)
    n = len(samples) // frame
    if n == 0:
        return float(np.sum(np.square(samples, dtype=np.float64)))
    power = np.mean(np.square(samples[:n * frame].reshape(n, frame), dtype=np.float64), axis=1)
    floor = float(np.percentile(power, 10))
    return float(np.sum(power[power >= 10.0 * max(floor, 1e-12)]))


def _read_soundfile(path: Path) -> tuple[npt.NDArray[np.float32], int]:
    import numpy as np
    import soundfile

    try:
        info = soundfile.info(str(path))
        _check_header(path, info)
        data, rate = soundfile.read(str(path), dtype="float32", always_2d=True)
    except (soundfile.LibsndfileError, RuntimeError, OSError) as exc:
        raise AudioError(f"{path}: cannot read the audio ({exc})") from exc
    if info.frames > 0 and data.shape[0] < info.frames:  # libsndfile pads nothing: say so
        raise AudioError(f"{path}: the file is truncated: its header promises {info.frames} "
                         f"samples but only {data.shape[0]} are there")
    _check_wav_size(path, info)
    return np.asarray(data, dtype=np.float32), int(rate)


def _check_header(path: Path, info: Any) -> None:
    """Bounds on what a header promises, before anything is allocated for it."""
    if not 1 <= info.samplerate <= MAX_RATE_HZ:
        raise AudioError(f"{path}: a sample rate of {info.samplerate} Hz; expected 1 to "
                         f"{MAX_RATE_HZ} Hz")
    if not 1 <= info.channels <= MAX_CHANNELS:
        raise AudioError(f"{path}: {info.channels} channels; expected 1 to {MAX_CHANNELS}")
    if info.frames * info.channels > MAX_SAMPLES:
        raise AudioError(f"{path}: the header promises {info.frames} samples of "
                         f"{info.channels} channels; at most {MAX_SAMPLES} samples are read "
                         "(about 10 hours of 16 kHz mono)")
    if info.format == "WAV" and info.frames > path.stat().st_size:  # >= 1 byte per frame
        raise AudioError(f"{path}: the header promises {info.frames} samples but the file "
                         f"has only {path.stat().st_size} bytes")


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
            # planar float, every channel kept: choose_channel makes them one
            resampler = av.AudioResampler(format="fltp")
            chunks: list[npt.NDArray[np.float32]] = []
            rate = 0
            count = 0
            for frame in container.decode(stream):
                rate = frame.sample_rate
                count += frame.samples * max(1, len(frame.layout.channels))
                if count > MAX_SAMPLES:
                    raise AudioError(f"{path}: more than {MAX_SAMPLES} samples; that many are "
                                     "not read (about 10 hours of 16 kHz mono)")
                for out in resampler.resample(frame):
                    chunks.append(np.asarray(out.to_ndarray(), dtype=np.float32).T)
            for out in resampler.resample(None):
                chunks.append(np.asarray(out.to_ndarray(), dtype=np.float32).T)
    except AudioError:
        raise
    except (av.FFmpegError, OSError, ValueError) as exc:
        raise AudioError(f"{path}: cannot read the audio ({exc})") from exc
    if not chunks:
        raise AudioError(f"{path}: the file holds no audio samples")
    if len({c.shape[1] for c in chunks}) > 1:
        raise AudioError(f"{path}: the number of channels changes within the sound track")
    return np.concatenate(chunks).astype(np.float32), int(rate)  # (n, channels)
