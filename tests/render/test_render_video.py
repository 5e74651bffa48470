"""Stills and video of a real schedule (Figure 6 through Festival), as `ruth` makes them."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import av
import numpy as np
import pytest

from ruth_engine.animate.track import params_at
from ruth_engine.schedule.io import load_schedule
from ruth_engine.schedule.model import Schedule

try:
    from ruth_engine.render.offscreen import GLUnavailable, Offscreen, standalone_context
    from ruth_engine.render.video import render_video

    standalone_context()
    GL_REASON = ""
except (ImportError, GLUnavailable) as exc:  # pragma: no cover - depends on the machine
    GL_REASON = f"no OpenGL context: {exc}"

pytestmark = [pytest.mark.festival,
              pytest.mark.skipif(bool(GL_REASON), reason=GL_REASON or "GL available")]

FIGURE6 = Path(__file__).resolve().parents[2] / "examples" / "figure6.ruth"
SIZE = (160, 120)


def ruth(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "ruth_engine", *args], capture_output=True,
                          text=True, timeout=300)


@pytest.fixture(scope="module")
def synthesized(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("fig6")
    result = ruth("synth", str(FIGURE6), "-o", str(out))
    assert result.returncode == 0, result.stderr
    return out / "schedule.json"


@pytest.fixture(scope="module")
def schedule(synthesized: Path) -> Schedule:
    return load_schedule(synthesized)


def _action(schedule: Schedule, label: str) -> tuple[float, float, float, float]:
    a = next(a for a in schedule.actions if a.label == label)
    return a.start, a.peak_start, a.peak_end, a.end


def _changed(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.abs(a.astype(np.int16) - b.astype(np.int16)).max(axis=-1) > 24


def test_video_has_one_frame_per_frame_interval_and_equal_streams(synthesized: Path,
                                                                  schedule: Schedule,
                                                                  tmp_path: Path) -> None:
    video = tmp_path / "fig6.mp4"
    result = ruth("render", str(synthesized), "-o", str(video), "--size", "160x120",
                  "--fps", "15")
    assert result.returncode == 0, result.stderr
    assert "rendering: " in result.stderr  # the progress report
    expected_frames = math.ceil(schedule.duration * 15 - 1e-9)
    with av.open(str(video)) as container:
        v = container.streams.video[0]
        a = container.streams.audio[0]
        assert v.codec_context.name == "h264" and a.codec_context.name == "aac"
        assert (v.width, v.height) == SIZE
        frames = sum(1 for _ in container.decode(video=0))
        v_seconds = float(v.duration * v.time_base)
        a_seconds = float(a.duration * a.time_base)
    assert frames == expected_frames
    assert v_seconds == pytest.approx(expected_frames / 15, abs=1e-3)
    assert abs(v_seconds - a_seconds) <= 1 / 15
    assert v_seconds >= schedule.duration - 1e-6


def test_an_interrupted_render_leaves_nothing(schedule: Schedule, synthesized: Path,
                                              tmp_path: Path) -> None:
    video = tmp_path / "v.mp4"

    def interrupt(done: int, total: int) -> None:
        if done == 3:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        render_video(schedule, synthesized.parent / schedule.audio, video, size=SIZE, fps=10,
                     progress=interrupt)
    assert list(tmp_path.iterdir()) == []
    assert _encoder_threads() == []  # the encoder thread ended with the render


def test_render_into_a_missing_folder_is_a_clear_error(synthesized: Path, tmp_path: Path) -> None:
    result = ruth("render", str(synthesized), "-o", str(tmp_path / "nope" / "v.mp4"),
                  "--size", "160x120")
    assert result.returncode != 0
    assert "Traceback" not in result.stderr and "nope" in result.stderr


def test_still_changes_the_brow_region_at_a_brow_peak(schedule: Schedule) -> None:
    off = Offscreen(SIZE)
    _, peak_start, peak_end, _ = _action(schedule, "1+2")
    params = params_at(schedule, 0.5 * (peak_start + peak_end))
    assert params.brow_inner > 0.5 and params.brow_outer > 0.5
    unraised = params.with_values(brow_inner=0.0, brow_outer=0.0)
    diff = _changed(off.image(unraised), off.image(params))
    rows = np.nonzero(diff.any(axis=1))[0]
    assert diff.sum() > 20  # the brows moved ...
    assert rows.max() < SIZE[1] * 0.45  # ... and nothing below the eyes did


def test_still_moves_the_whole_head_under_a_jog(schedule: Schedule) -> None:
    off = Offscreen(SIZE)
    _, peak_start, peak_end, _ = _action(schedule, "TR")
    before = params_at(schedule, 0.0)
    during = params_at(schedule, 0.5 * (peak_start + peak_end))
    assert abs(during.head_roll) > 3 and during.head_pitch > 1
    calm = before.with_values(**{n: 0.0 for n in ("jaw", "stretch", "round_upper")})
    tilted = calm.with_values(head_roll=during.head_roll, head_pitch=during.head_pitch)
    diff = _changed(off.image(calm), off.image(tilted))
    top, bottom = diff[: SIZE[1] // 4], diff[SIZE[1] * 7 // 8:]
    assert top.mean() > 0.03  # the top of the head moved
    assert bottom.mean() < top.mean() / 3  # the shoulders barely


def test_still_command_writes_a_png_and_refuses_a_time_outside(synthesized: Path,
                                                               tmp_path: Path) -> None:
    png = tmp_path / "s.png"
    ok = ruth("still", str(synthesized), "--at", "1.9", "-o", str(png), "--size", "160x120")
    assert ok.returncode == 0, ok.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    duration = json.loads(synthesized.read_text())["duration"]
    bad = ruth("still", str(synthesized), "--at", str(duration + 5), "-o", str(tmp_path / "x.png"))
    assert bad.returncode == 2 and "outside the schedule's audio" in bad.stderr
    assert not (tmp_path / "x.png").exists()


def test_animation_settings_files_change_the_still(synthesized: Path, schedule: Schedule,
                                                   tmp_path: Path) -> None:
    """`--jogs FILE` lays the user's head movements over the defaults."""
    _, peak, _, _ = _action(schedule, "D*")
    strong = tmp_path / "jogs.toml"
    strong.write_text("[codes.D]\nbaton = 20.0\n")
    shots = {}
    for name, extra in (("default", []), ("strong", ["--jogs", str(strong)])):
        png = tmp_path / f"{name}.png"
        result = ruth("still", str(synthesized), "--at", f"{peak:.3f}", "-o", str(png),
                      "--size", "160x120", *extra)
        assert result.returncode == 0, result.stderr
        shots[name] = png.read_bytes()
    assert shots["default"] != shots["strong"]
    bad = tmp_path / "bad.toml"
    bad.write_text("[codes.D]\nbaton = \"lots\"\n")
    result = ruth("still", str(synthesized), "--at", f"{peak:.3f}", "-o",
                  str(tmp_path / "x.png"), "--jogs", str(bad))
    assert result.returncode == 2
    assert "bad.toml" in result.stderr and "codes.D.baton" in result.stderr


def _encoder_threads() -> list[str]:
    import threading

    return [t.name for t in threading.enumerate() if t.name == "ruth-video-encoder"]


def test_the_frames_encoded_are_the_frames_rendered(schedule: Schedule, synthesized: Path,
                                                    tmp_path: Path) -> None:
    """Render and encode overlap on two threads; every frame still shows its own time."""
    from ruth_engine.animate.track import animate

    video = tmp_path / "v.mp4"
    info = render_video(schedule, synthesized.parent / schedule.audio, video, size=SIZE, fps=10)
    track = animate(schedule, 10)
    off = Offscreen(SIZE)
    with av.open(str(video)) as container:
        decoded = [f.to_ndarray(format="rgb24") for f in container.decode(video=0)]
    assert len(decoded) == info.frames == track.values.shape[0]
    for i in (0, info.frames // 3, info.frames // 2, info.frames - 1):
        expected = off.image(track.frame(i)).astype(np.int16)
        error = np.abs(decoded[i].astype(np.int16) - expected)
        assert error.mean() < 3.0, f"frame {i}"  # H.264 at crf 18: small, even error
        if i > 0:  # and not the previous frame's picture (the buffers are reused)
            other = off.image(track.frame(i - 1)).astype(np.int16)
            if np.abs(other - expected).mean() > 1.0:
                assert error.mean() < np.abs(decoded[i].astype(np.int16) - other).mean()
    off.release()
    assert _encoder_threads() == []


def test_composed_frames_are_encoded_at_their_own_size(schedule: Schedule, synthesized: Path,
                                                       tmp_path: Path) -> None:
    video = tmp_path / "wide.mp4"
    seen: list[int] = []

    def beside(i: int, face: np.ndarray) -> np.ndarray:
        seen.append(i)
        return np.concatenate([face, np.full_like(face, 200)], axis=1)

    render_video(schedule, synthesized.parent / schedule.audio, video, size=SIZE, fps=10,
                 compose=beside)
    with av.open(str(video)) as container:
        frames = [f.to_ndarray(format="rgb24") for f in container.decode(video=0)]
    assert frames[0].shape == (SIZE[1], 2 * SIZE[0], 3)
    assert seen == list(range(len(frames)))
    assert abs(frames[len(frames) // 2][:, SIZE[0]:].astype(int) - 200).mean() < 4


def test_an_encoder_failure_is_raised_and_leaves_nothing(schedule: Schedule, synthesized: Path,
                                                         tmp_path: Path) -> None:
    """A frame the encoder cannot take (four channels) fails the render on its thread;
    the error reaches the caller, no file is left and the thread is gone."""
    video = tmp_path / "v.mp4"

    def bad(i: int, face: np.ndarray) -> np.ndarray:
        return face if i < 5 else np.dstack([face, face[..., :1]])

    with pytest.raises(ValueError):
        render_video(schedule, synthesized.parent / schedule.audio, video, size=SIZE, fps=10,
                     compose=bad)
    assert list(tmp_path.iterdir()) == []
    assert _encoder_threads() == []
