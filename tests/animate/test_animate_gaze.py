"""The eyes (issue 12): they hold the viewer through head jogs (vestibulo-ocular
counter-rotation), shift fixation at phrase boundaries with small saccades between, all
deterministic from a seed and switchable off; the lids follow vertical gaze."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from animate_schedules import action, schedule, visemes

from ruth_engine.animate import AnimationConfigError, animate, default_gaze, load_gaze
from ruth_engine.animate.gaze import plan
from ruth_engine.face import FaceParams, load_head
from ruth_engine.face.deform import deform, lid_groups
from ruth_engine.face.model import Part
from ruth_engine.schedule.model import Phrase

FIXED = dataclasses.replace(default_gaze(), idle=False)
MODEL = load_head()


def with_phrases(s, *spans: tuple[float, float]):  # type: ignore[no-untyped-def]
    return dataclasses.replace(s, phrases=tuple(Phrase(a, b, 0, 0, "H") for a, b in spans))


def talking(duration: float = 6.0):  # type: ignore[no-untyped-def]
    vis = visemes(("sil", 0.3), *((c, 0.12) for c in ("aa", "PP", "ih", "DD") * 10), ("sil", 0.5))
    return with_phrases(schedule(vis, duration=duration), (0.3, 2.7), (3.0, 5.1))


FIELD_IRIS = 5  # ruth_engine.face.model.FIELD_NAMES: degrees inside the iris edge


def pupil_directions(params: FaceParams) -> list[np.ndarray]:
    """Unit vectors from each eye's (moved) centre to its pupil's pole."""
    pos, _ = deform(MODEL, params)
    out = []
    for e in range(2):
        sel = np.nonzero(MODEL.eye_index == e)[0]
        pole = sel[np.argmax(MODEL.fields[sel, FIELD_IRIS])]
        d = pos[pole] - pos[sel].mean(axis=0)  # the centre moves with the head
        out.append(d / np.linalg.norm(d))
    return out


def angle(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.degrees(np.arccos(np.clip(a @ b, -1.0, 1.0))))


@pytest.mark.parametrize("code", ["D", "U", "L", "R", "DL", "TR"])
def test_the_gaze_holds_the_viewer_through_a_jog(code: str) -> None:
    jog = action("jog", code, "underliner", 0.2, 0.6, 1.4, 1.8, intensity=1.0)
    s = schedule(visemes(("sil", 2.0)), [jog])
    moved = animate(s, 30.0, gaze=FIXED).frame(30)  # at the jog's peak
    still = animate(s, 30.0, gaze=dataclasses.replace(FIXED, vor_gain=0.0)).frame(30)
    assert abs(moved.head_pitch) + abs(moved.head_yaw) > 4.0
    ahead = pupil_directions(FaceParams())
    held, turned = pupil_directions(moved), pupil_directions(still)
    for e in range(2):
        assert angle(held[e], ahead[e]) < 1.0, code  # the eyes still look at the viewer
        assert angle(turned[e], ahead[e]) > 3.0  # without the reflex they turn with the head


def test_fixed_gaze_is_still_and_idle_gaze_moves() -> None:
    s = talking()
    fixed = animate(s, 30.0, gaze=FIXED)
    assert not fixed.column("eye_yaw").any() and not fixed.column("eye_pitch").any()
    idle = animate(s, 30.0)
    yaw, pitch = idle.column("eye_yaw"), idle.column("eye_pitch")
    assert np.abs(yaw).max() > 0.3 and np.abs(pitch).max() > 0.3
    settings = default_gaze()
    assert np.abs(yaw).max() <= settings.max_yaw and np.abs(pitch).max() <= settings.max_pitch


def test_the_idle_gaze_is_deterministic_from_its_seed() -> None:
    s = talking()
    a = animate(s, 30.0).values
    b = animate(s, 30.0).values
    np.testing.assert_array_equal(a, b)
    other = animate(s, 30.0, gaze=dataclasses.replace(default_gaze(), seed=7)).values
    assert not np.array_equal(a, other)
    # the plan is drawn per schedule, so any frames give the same eyes
    fine = animate(s, 60.0)
    np.testing.assert_allclose(fine.values[::2, [15, 16]], a[:, [15, 16]], atol=1e-9)


def test_fixation_shifts_at_phrase_boundaries() -> None:
    gaze = dataclasses.replace(default_gaze(), avert_probability=1.0, amplitude_sd=0.0)
    s = talking()
    track = animate(s, 100.0, gaze=gaze)
    t = track.times()
    size = np.hypot(track.column("eye_yaw"), track.column("eye_pitch"))
    for start, end in ((0.3, 2.7), (3.0, 5.1)):
        away = (t > start + 0.1) & (t < start + gaze.return_at * (end - start) - 0.05)
        back = (t > start + gaze.return_at * (end - start) + 0.1) & (t < end)
        assert size[away].min() >= gaze.avert_min - 1e-9
        assert size[away].max() <= gaze.avert_max + 1e-9
        assert size[back].max() < 1e-9
    assert size[t < 0.3].max() < 1e-9  # before speech: at the viewer


def test_saccades_are_quick_and_small() -> None:
    p = plan(talking(20.0), default_gaze())
    assert len(p.time) > 8
    assert np.all(np.diff(p.time) >= 0)
    assert p.duration.max() < 0.025 + 0.0025 * 20 + 1e-9
    g = default_gaze()
    jumps = np.diff(p.time)
    micro = np.hypot(np.diff(p.yaw), np.diff(p.pitch))
    assert jumps.max() <= g.interval_max + 1e-9
    assert np.median(micro) < 15.0


def test_the_lids_follow_vertical_gaze() -> None:
    base, _ = deform(MODEL, FaceParams())
    for e, idx, upper in lid_groups(MODEL):
        c = MODEL.eye_centres[e]
        front = idx[base[idx, 2] > c[2] + 0.08]
        for pitch in (-15.0, 15.0):
            pos, _ = deform(MODEL, FaceParams(eye_pitch=pitch))
            rise = pos[front, 1].mean() - base[front, 1].mean()
            assert np.sign(rise) == np.sign(pitch)  # looking up lifts the lids, down lowers them
            r = np.linalg.norm(pos[idx] - c, axis=1)
            np.testing.assert_allclose(r, np.linalg.norm(base[idx] - c, axis=1), atol=1e-5)
    assert sum(upper for _, _, upper in lid_groups(MODEL)) == 2
    assert all(MODEL.part[idx].max() == Part.LID for _, idx, _ in lid_groups(MODEL))


def test_a_bad_gaze_file_names_the_key(tmp_path: Path) -> None:
    bad = tmp_path / "g.toml"
    bad.write_text("[gaze]\nseed = -1\n", "utf-8")
    with pytest.raises(AnimationConfigError, match="gaze.seed"):
        load_gaze(bad)
    bad.write_text("[saccades]\ninterval_min = 3.0\ninterval_max = 1.0\n", "utf-8")
    with pytest.raises(AnimationConfigError, match="saccades.interval_max"):
        load_gaze(bad)
    bad.write_text("[vor]\ngian = 1.0\n", "utf-8")
    with pytest.raises(AnimationConfigError, match="vor.gian"):
        load_gaze(bad)
    assert not load_gaze(None, idle=False).idle


def test_a_schedule_claiming_an_endless_duration_plans_a_bounded_gaze() -> None:
    """A schedule file may say any finite duration (1e308 s): the saccades are planned over
    a day at most, quickly, and the eyes hold the viewer after it."""
    import time
    from dataclasses import replace as _replace
    from pathlib import Path

    from ruth_engine.animate.gaze import PLAN_HORIZON_S, default_gaze, plan
    from ruth_engine.schedule.io import load_schedule

    golden = Path(__file__).resolve().parents[1] / "golden" / "schedule" / "figure6.kal.schedule.json"
    endless = _replace(load_schedule(golden), duration=1e308)
    started = time.process_time()
    saccades = plan(endless, default_gaze())
    assert time.process_time() - started < 5.0
    assert len(saccades.time) and saccades.time.max() < PLAN_HORIZON_S


def test_a_phrase_claiming_to_start_before_time_began_plans_a_bounded_gaze() -> None:
    """A phrase at -1e308 s (the fuzzer's): the plan stays inside the audio, and ends."""
    from dataclasses import replace as _replace
    from pathlib import Path

    from ruth_engine.animate.gaze import default_gaze, plan
    from ruth_engine.schedule.io import load_schedule

    golden = Path(__file__).resolve().parents[1] / "golden" / "schedule" / "figure6.kal.schedule.json"
    schedule = load_schedule(golden)
    phrases = list(schedule.phrases)
    phrases[-1] = _replace(phrases[-1], start=-1e308)
    saccades = plan(_replace(schedule, phrases=tuple(phrases)), default_gaze())
    assert len(saccades.time) and 0.0 <= saccades.time.min() and \
        saccades.time.max() < schedule.duration
