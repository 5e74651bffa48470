"""animate(): the whole schedule at a frame rate, every parameter in range, deterministic;
the lip constraints for p b m, f v, th and t d; the smile in the lip blend."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from animate_schedules import action, schedule, visemes
from ruth_engine.animate import (AnimationError, FaceTrack, animate, default_coarticulation,
                                 evaluate, frame_count, params_at)
from ruth_engine.face.params import DEFORMATIONS, PARAMETER_NAMES, FaceParams
from ruth_engine.schedule.model import Action, Schedule, Viseme
from ruth_engine.schedule.visemes import viseme_classes
from ruth_engine.vocab import JOG_CODES

COL = {name: i for i, name in enumerate(PARAMETER_NAMES)}
DEFORM = [COL[n] for n in DEFORMATIONS]
LEAD = 0.03


def test_frame_count_is_one_frame_per_interval_of_audio() -> None:
    assert frame_count(3.0, 30.0) == 90
    assert frame_count(4.26, 30.0) == 128
    assert frame_count(0.1, 30.0) == 3
    assert frame_count(0.0, 30.0) == 0


def test_face_track_shape_names_and_frames() -> None:
    s = schedule(visemes(("sil", 0.2), ("aa", 0.3), ("sil", 0.5)), duration=1.0)
    track = animate(s, 25.0)
    assert isinstance(track, FaceTrack)
    assert (track.t0, track.dt, track.names) == (0.0, 1.0 / 25.0, PARAMETER_NAMES)
    assert track.values.shape == (25, len(PARAMETER_NAMES)) and track.n_frames == 25
    assert track.time(10) == pytest.approx(0.4)
    frame = track.frame(10)
    assert isinstance(frame, FaceParams)
    assert frame.jaw == track.values[10, COL["jaw"]] == track.column("jaw")[10]
    with pytest.raises(ValueError):
        track.values[0, 0] = 1.0  # read-only
    with pytest.raises(IndexError, match="frame 25 outside 0..24"):
        track.frame(25)


def test_params_at_agrees_with_the_frames() -> None:
    s = schedule(visemes(("sil", 0.2), ("PP", 0.08), ("aa", 0.2), ("FF", 0.1), ("sil", 0.3)),
                 [action("jog", "D*", "baton", 0.3, 0.45, 0.45, 0.65),
                  action("brow", "1+2", "underliner", 0.1, 0.3, 0.5, 0.8, 0.8)])
    track = animate(s, 30.0)
    for i in (0, 7, 12, 20):
        still = params_at(s, i / 30.0)
        assert np.allclose([getattr(still, n) for n in PARAMETER_NAMES], track.values[i],
                           atol=1e-12)


def test_animation_is_deterministic() -> None:
    s = schedule(visemes(*[(c, 0.07) for c in viseme_classes()]),
                 [action("smile", "S", "underliner", 0.1, 0.4, 0.6, 0.9, 0.7)])
    a, b = animate(s, 60.0), animate(s, 60.0)
    assert np.array_equal(a.values, b.values)


def test_bad_frame_rates_and_times_are_refused() -> None:
    with pytest.raises(AnimationError, match="frame rate must be a positive number, not 0"):
        animate(schedule(), 0.0)
    with pytest.raises(AnimationError, match="time must be a finite number"):
        params_at(schedule(), float("nan"))


def test_unknown_viseme_class_is_refused() -> None:
    with pytest.raises(AnimationError, match="viseme 'XX' at 0.000 s has no coarticulation"):
        animate(schedule([Viseme("XX", "x", 0.0, 0.1)]), 30.0)


# -- the lips: constraints after blending -----------------------------------------------

def aa_x_aa(cls: str, duration: float, offset: float = 0.0) -> tuple[Schedule, float]:
    """sil aa X aa sil; returns the schedule and the mouth's (led) centre of X."""
    vis = visemes(("sil", 0.2 + offset), ("aa", 0.15), (cls, duration), ("aa", 0.15),
                  ("sil", 0.2))
    return schedule(vis), 0.35 + offset + duration / 2 - LEAD


@pytest.mark.parametrize("duration", [0.03, 0.06, 0.12])
def test_pp_closes_the_lips_at_the_centre_of_an_m_between_two_aas(duration: float) -> None:
    s, centre = aa_x_aa("PP", duration)
    p = params_at(s, centre)
    assert p.jaw <= 0.02 + 1e-9
    assert p.lower_corners >= 0.35 - 1e-9
    assert p.raise_upper == p.lower_lower == p.tuck_lower == p.tongue_out == 0.0
    # ... while the vowels either side open the jaw.
    assert params_at(s, 0.275 - LEAD).jaw > 0.4


@settings(max_examples=60, deadline=None)
@given(st.floats(0.02, 0.15), st.floats(0.0, 0.1))
def test_pp_closure_is_seen_in_a_frame_at_30_fps(duration: float, offset: float) -> None:
    """Closure held at least 40 ms, so at 30 fps at least one frame shows it sealed."""
    s, centre = aa_x_aa("PP", duration, offset)
    track = animate(s, 30.0)
    near = np.abs(track.times() - centre) <= 0.03
    assert np.min(track.column("jaw")[near]) <= 0.02 + 1e-9


def test_ff_tucks_the_lower_lip() -> None:
    s, centre = aa_x_aa("FF", 0.08)
    p = params_at(s, centre)
    assert p.tuck_lower >= 0.75 and p.jaw <= 0.12 + 1e-9


def test_th_puts_the_tongue_out() -> None:
    s, centre = aa_x_aa("TH", 0.025)  # a "dh" as short as Festival makes them
    assert params_at(s, centre).tongue_out >= 0.5
    track = animate(s, 30.0)
    assert np.max(track.column("tongue_out")) >= 0.5


def test_dd_raises_the_tongue() -> None:
    s, centre = aa_x_aa("DD", 0.06)
    assert params_at(s, centre).tongue_up >= 0.6


def test_rounding_is_anticipated_across_consonants() -> None:
    """s t r ou: the lips round during the consonants before the ou (a tongue consonant
    barely constrains the lips)."""
    rounded = schedule(visemes(("sil", 0.3), ("SS", 0.08), ("DD", 0.06), ("ou", 0.2),
                               ("sil", 0.3)))
    spread = schedule(visemes(("sil", 0.3), ("SS", 0.08), ("DD", 0.06), ("ih", 0.2),
                              ("sil", 0.3)))
    t = 0.34 - LEAD  # in the s
    assert params_at(rounded, t).round_upper > params_at(spread, t).round_upper + 0.15


def test_the_smile_spreads_the_lips_but_speech_closure_beats_it() -> None:
    smile = action("smile", "S", "underliner", 0.0, 0.1, 1.0, 1.1, intensity=1.0)
    vis = visemes(("sil", 0.2), ("ou", 0.15), ("PP", 0.06), ("ou", 0.15), ("sil", 0.3))
    plain, smiling = schedule(vis), schedule(vis, [smile])
    t_ou = 0.275 - LEAD
    assert params_at(smiling, t_ou).round_upper < params_at(plain, t_ou).round_upper - 0.1
    assert params_at(smiling, t_ou).stretch > params_at(plain, t_ou).stretch + 0.1
    closed = params_at(smiling, 0.38 - LEAD)
    assert closed.jaw <= 0.02 + 1e-9 and closed.lower_corners >= 0.35 - 1e-9
    # Without the smile taking part, the smile changes nothing of the lips.
    alone = dataclasses.replace(default_coarticulation(), smile=dataclasses.replace(
        default_coarticulation().smile, goals=()))
    assert params_at(smiling, t_ou, coarticulation=alone).round_upper == pytest.approx(
        params_at(plain, t_ou).round_upper)


# -- every parameter in range, for any schedule -----------------------------------------

times = st.floats(0.0, 3.0, allow_nan=False)


@st.composite
def random_visemes(draw: st.DrawFn) -> Viseme:
    a, b = sorted((draw(times), draw(times)))
    return Viseme(draw(st.sampled_from(viseme_classes())), "x", a, b)


LABELS = {"brow": ["1+2", "1+2*", "4", "4*"], "smile": ["S", "S*"], "blink": ["blink"],
          "jog": [*JOG_CODES, *(c + "*" for c in JOG_CODES)]}


@st.composite
def random_actions(draw: st.DrawFn) -> Action:
    channel = draw(st.sampled_from(sorted(LABELS)))
    label = draw(st.sampled_from(LABELS[channel]))
    kind = "blink" if channel == "blink" else ("baton" if label.endswith("*") else "underliner")
    start, peak_start, peak_end, end = sorted(draw(times) for _ in range(4))
    return Action(channel, label, kind, start, peak_start, peak_end, end,
                  draw(st.floats(0.0, 1.0)), 0, 0, draw(st.sampled_from(["smooth", "linear"])))


@settings(max_examples=150, deadline=None)
@given(st.lists(random_visemes(), max_size=25), st.lists(random_actions(), max_size=8),
       st.floats(0.0, 3.5), st.sampled_from([12.0, 24.0, 30.0, 60.0]))
def test_every_parameter_stays_in_range(vis: list[Viseme], acts: list[Action],
                                        duration: float, fps: float) -> None:
    s = schedule(vis, acts, duration)
    track = animate(s, fps)
    assert track.values.shape == (frame_count(duration, fps), len(PARAMETER_NAMES))
    assert np.all(np.isfinite(track.values))
    assert np.all(track.values[:, DEFORM] >= 0.0) and np.all(track.values[:, DEFORM] <= 1.0)
    head = track.values[:, [COL["head_pitch"], COL["head_yaw"], COL["head_roll"]]]
    assert np.all(np.abs(head) <= 8 * 15.0)  # at most the sum of the jogs present
    for i in range(0, track.n_frames, 7):
        track.frame(i)  # FaceParams checks every range itself
    assert np.array_equal(track.values, animate(s, fps).values)


def test_evaluate_takes_any_times_in_any_order() -> None:
    s = schedule(visemes(("sil", 0.2), ("aa", 0.2), ("sil", 0.2)))
    t = np.array([0.5, -1.0, 0.3, 100.0])
    out = evaluate(s, t)
    assert out.shape == (4, len(PARAMETER_NAMES))
    for i, ti in enumerate(t):
        assert np.allclose(out[i], evaluate(s, [ti])[0], atol=1e-12)
    assert np.all(out[:, DEFORM] >= 0.0) and np.all(out[:, DEFORM] <= 1.0)
