"""Hostile audio: non-finite samples are refused naming the file; stereo whose channels
cancel (right = -left) or differ (speech left, noise right) is made one by a rule that
keeps the speech, and the choice is reported."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import soundfile

from ruth_engine.audio import AudioError, read_audio, read_audio_noted

MARY = Path(__file__).resolve().parents[1] / "fixtures" / "recordings" / "mary.wav"


def _speech() -> tuple[np.ndarray, int]:
    samples, rate = soundfile.read(str(MARY), dtype="float32")
    return samples, rate


def _write(path: Path, frames: np.ndarray, rate: int, subtype: str = "FLOAT") -> Path:
    soundfile.write(str(path), frames, rate, subtype=subtype)
    return path


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
def test_non_finite_samples_are_refused_naming_the_file(tmp_path: Path, bad: float) -> None:
    samples, rate = _speech()
    samples = samples.copy()
    samples[1000:1010] = bad
    path = _write(tmp_path / "nan take.wav", samples, rate)
    with pytest.raises(AudioError, match=r"nan take\.wav: 10 samples are not finite"):
        read_audio(path)


def test_antiphase_stereo_takes_one_channel(tmp_path: Path) -> None:
    speech, rate = _speech()
    path = _write(tmp_path / "anti.wav", np.stack([speech, -speech], axis=1), rate)
    samples, _, note = read_audio_noted(path)
    assert np.allclose(np.abs(samples), np.abs(speech), atol=1e-6)
    assert note.startswith("channel ") and "most speech energy" in note


def test_speech_left_noise_right_takes_the_speech(tmp_path: Path) -> None:
    speech, rate = _speech()
    noise = np.random.default_rng(7).normal(0, 0.3, len(speech)).astype(np.float32)
    path = _write(tmp_path / "noisy.wav", np.stack([speech, noise], axis=1), rate)
    samples, _, note = read_audio_noted(path)
    assert np.array_equal(samples, speech)
    assert note.startswith("channel 1 of 2")
    flipped = _write(tmp_path / "flipped.wav", np.stack([noise, speech], axis=1), rate)
    assert read_audio_noted(flipped)[2].startswith("channel 2 of 2")


def test_ordinary_stereo_is_mixed_and_a_channel_can_be_asked_for(tmp_path: Path) -> None:
    speech, rate = _speech()
    path = _write(tmp_path / "stereo.wav", np.stack([speech, 0.8 * speech], axis=1), rate)
    samples, _, note = read_audio_noted(path)
    assert note == "the 2 channels mixed"
    assert np.allclose(samples, 0.9 * speech, atol=1e-6)
    second, _, asked = read_audio_noted(path, channel=2)
    assert np.allclose(second, 0.8 * speech, atol=1e-6) and asked == "channel 2 of 2 (as asked)"
    with pytest.raises(AudioError, match=r"stereo\.wav: --channel 3: the file has 2 channels"):
        read_audio(path, channel=3)


@pytest.mark.festival
def test_align_reports_the_channel_of_antiphase_stereo(tmp_path: Path) -> None:
    speech, rate = _speech()
    path = _write(tmp_path / "anti.wav", np.stack([speech, -speech], axis=1), rate, "PCM_16")
    run = subprocess.run([sys.executable, "-m", "ruth_engine", "align", str(path), "--text",
                          "Mary rolled the barrel", "-o", str(tmp_path / "out")],
                         capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert "channels: channel 1 of 2: it has the most speech energy" in run.stdout
    asked = subprocess.run([sys.executable, "-m", "ruth_engine", "align", str(path), "--text",
                            "Mary rolled the barrel", "-o", str(tmp_path / "out2"),
                            "--channel", "2"], capture_output=True, text=True, timeout=300)
    assert asked.returncode == 0, asked.stderr
    assert "channels: channel 2 of 2 (as asked)" in asked.stdout


def test_a_header_promising_billions_of_samples_is_refused_before_reading(
        tmp_path: Path) -> None:
    """A FLAC whose STREAMINFO says 2**36 - 1 samples: refused, not 256 GiB allocated."""
    speech, rate = _speech()
    path = tmp_path / "liar.flac"
    soundfile.write(str(path), speech[:4000], rate, format="FLAC")
    data = bytearray(path.read_bytes())
    data[21] |= 0x0F  # the 36-bit total-samples field of STREAMINFO, all ones
    data[22:26] = b"\xff\xff\xff\xff"
    path.write_bytes(bytes(data))
    with pytest.raises(AudioError, match=r"liar\.flac: the header promises 68719476735 samples"):
        read_audio(path)


@pytest.mark.festival
def test_a_recording_that_does_not_fit_is_named(tmp_path: Path) -> None:
    path = _write(tmp_path / "silent take.wav", np.zeros((16000, 2), np.float32), 16000)
    run = subprocess.run([sys.executable, "-m", "ruth_engine", "align", str(path), "--text",
                          "hello there", "-o", str(tmp_path / "out")], capture_output=True,
                         text=True, timeout=300)
    assert run.returncode == 2
    assert f"ruth: error: {path}: the transcript does not fit the recording" in run.stderr
    assert not (tmp_path / "out").exists()
