"""read_audio: every format coders bring, and clear errors for broken files."""

from __future__ import annotations

from pathlib import Path

import av
import numpy as np
import pytest
import soundfile

from ruth_engine.audio import AudioError, read_audio

RATE = 16000


def _tone(seconds: float = 0.5, rate: int = RATE) -> np.ndarray:
    t = np.arange(int(seconds * rate)) / rate
    return (0.5 * np.sin(2 * np.pi * 220.0 * t)).astype(np.float32)


@pytest.mark.parametrize("name,fmt,subtype", [
    ("a.wav", "WAV", "PCM_16"), ("a.wav", "WAV", "PCM_24"), ("a.wav", "WAV", "PCM_32"),
    ("a.wav", "WAV", "FLOAT"), ("a.flac", "FLAC", "PCM_16"), ("a.ogg", "OGG", "VORBIS"),
])
def test_soundfile_formats_read_back(tmp_path: Path, name: str, fmt: str, subtype: str) -> None:
    tone = _tone()
    soundfile.write(tmp_path / name, tone, RATE, format=fmt, subtype=subtype)
    samples, rate = read_audio(tmp_path / name)
    assert rate == RATE and samples.dtype == np.float32 and samples.ndim == 1
    assert len(samples) == len(tone)
    tolerance = 0.05 if subtype == "VORBIS" else 1e-3
    assert np.max(np.abs(samples - tone)) < tolerance


def test_stereo_is_mixed_to_mono(tmp_path: Path) -> None:
    tone = _tone()
    soundfile.write(tmp_path / "s.wav", np.stack([tone, tone], axis=1), RATE)
    samples, _ = read_audio(tmp_path / "s.wav")
    assert samples.ndim == 1 and np.allclose(samples, tone, atol=1e-3)


def _write_av(path: Path, container_format: str, with_video: bool) -> None:
    tone = _tone(1.0)
    with av.open(str(path), mode="w", format=container_format) as out:
        if with_video:
            video = out.add_stream("libx264", rate=10)
            video.width, video.height, video.pix_fmt = 64, 48, "yuv420p"
        audio = out.add_stream("aac", rate=RATE)
        audio.layout = "mono"
        for start in range(0, len(tone), 1024):
            frame = av.AudioFrame.from_ndarray(tone[None, start:start + 1024], format="flt",
                                               layout="mono")
            frame.sample_rate = RATE
            for packet in audio.encode(frame):
                out.mux(packet)
        for packet in audio.encode(None):
            out.mux(packet)
        if with_video:
            for _ in range(10):
                image = av.VideoFrame.from_ndarray(np.zeros((48, 64, 3), np.uint8), format="rgb24")
                for packet in video.encode(image):
                    out.mux(packet)
            for packet in video.encode(None):
                out.mux(packet)


@pytest.mark.parametrize("name,with_video", [("a.m4a", False), ("a.mp4", True)])
def test_pyav_reads_m4a_and_the_soundtrack_of_a_video(tmp_path: Path, name: str,
                                                      with_video: bool) -> None:
    _write_av(tmp_path / name, "mp4", with_video)
    samples, rate = read_audio(tmp_path / name)
    assert rate == RATE
    assert abs(len(samples) / rate - 1.0) < 0.1
    assert 0.2 < float(np.sqrt(np.mean(samples ** 2))) < 0.5  # the tone's RMS is 0.35


def test_truncated_wav_is_a_clear_error(tmp_path: Path) -> None:
    soundfile.write(tmp_path / "whole.wav", _tone(), RATE, subtype="PCM_16")
    data = (tmp_path / "whole.wav").read_bytes()
    (tmp_path / "cut.wav").write_bytes(data[: len(data) // 2])
    with pytest.raises(AudioError, match=r"cut\.wav: the WAV file is truncated: its data "
                                         r"chunk promises 16000 bytes but only 7978 are there"):
        read_audio(tmp_path / "cut.wav")


def test_missing_and_corrupt_files_name_the_file(tmp_path: Path) -> None:
    with pytest.raises(AudioError, match=r"nothing\.wav: no such audio file"):
        read_audio(tmp_path / "nothing.wav")
    (tmp_path / "junk.wav").write_bytes(b"this is not a wave file at all")
    with pytest.raises(AudioError, match=r"junk\.wav: cannot read the audio"):
        read_audio(tmp_path / "junk.wav")
    (tmp_path / "junk.mp3").write_bytes(b"\x00" * 100)
    with pytest.raises(AudioError, match=r"junk\.mp3: "):
        read_audio(tmp_path / "junk.mp3")
