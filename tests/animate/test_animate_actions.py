"""Action templates (the paper's Figure 5), brows, smile, blink and Figure 8's jogs."""

from __future__ import annotations

import numpy as np
import pytest

from animate_schedules import action, schedule, visemes
from ruth_engine.animate import AnimationError, animate, default_jogs, evaluate, params_at
from ruth_engine.animate.actions import template
from ruth_engine.face.params import PARAMETER_NAMES
from ruth_engine.schedule.model import Action
from ruth_engine.vocab import JOG_CODES

COL = {name: i for i, name in enumerate(PARAMETER_NAMES)}


def test_template_rises_holds_and_falls() -> None:
    a = action("brow", "1+2", "underliner", 1.0, 2.0, 3.0, 5.0, intensity=0.8)
    t = np.array([0.0, 0.999, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 5.001, 9.0])
    v = template(t, [a])[:, 0]
    def smooth(u: float) -> float:
        return u * u * (3 - 2 * u)
    expected = [0, 0, 0, 0.8 * smooth(0.25), 0.4, 0.8, 0.8, 0.8, 0.4, 0, 0, 0]
    assert v == pytest.approx(expected)


def test_linear_template() -> None:
    a = action("smile", "S", "underliner", 0.0, 1.0, 1.0, 3.0, intensity=0.5, shape="linear")
    assert template(np.array([0.25, 1.0, 2.5]), [a])[:, 0] == pytest.approx([0.125, 0.5, 0.125])


def test_zero_length_ramps_are_steps() -> None:
    a = action("brow", "4", "underliner", 1.0, 1.0, 2.0, 2.0, intensity=0.6)
    assert template(np.array([0.99, 1.0, 1.5, 2.0, 2.01]), [a])[:, 0] == pytest.approx(
        [0.0, 0.6, 0.6, 0.6, 0.0])


def test_brow_underliner_raises_both_brows_at_intensity_over_its_peak_only() -> None:
    a = action("brow", "1+2", "underliner", 0.5, 0.8, 1.6, 2.0, intensity=0.8)
    s = schedule(actions=[a], duration=3.0)
    track = animate(s, 100.0)
    t = track.times()
    for name in ("brow_inner", "brow_outer"):
        v = track.column(name)
        peak = (t >= 0.8) & (t <= 1.6)
        assert v[peak] == pytest.approx(0.8)
        assert np.all(v[(t < 0.5) | (t > 2.0)] == 0.0)
        assert np.all(v[(t > 0.5) & (t < 2.0)] > 0.0)
    assert np.all(track.column("frown") == 0.0)


def test_frown_smile_and_blink_drive_their_deformations() -> None:
    acts = [action("brow", "4*", "baton", 0.1, 0.2, 0.3, 0.4, 0.9),
            action("smile", "S", "underliner", 0.5, 0.7, 0.9, 1.2, 0.7),
            action("blink", "blink", "blink", 1.3, 1.37, 1.4, 1.57, 1.0)]
    s = schedule(actions=acts, duration=2.0)
    assert params_at(s, 0.25).frown == pytest.approx(0.9)
    assert params_at(s, 0.8).smile == pytest.approx(0.7)
    assert params_at(s, 1.38).blink == pytest.approx(1.0)
    assert params_at(s, 1.0).frown == 0.0 and params_at(s, 1.0).blink == 0.0


def test_overlapping_actions_on_one_deformation_take_the_maximum() -> None:
    under = action("brow", "1+2", "underliner", 0.0, 0.5, 2.0, 2.5, intensity=0.8)
    baton = action("brow", "1+2*", "baton", 0.8, 1.0, 1.1, 1.4, intensity=0.9)
    s = schedule(actions=[under, baton], duration=3.0)
    assert params_at(s, 1.05).brow_inner == pytest.approx(0.9)
    assert params_at(s, 1.6).brow_inner == pytest.approx(0.8)


def test_d_baton_nods_down_at_its_peak_then_returns_to_rest() -> None:
    nod = action("jog", "D*", "baton", 1.0, 1.15, 1.15, 1.35, intensity=1.0)
    s = schedule(visemes(("sil", 2.0)), [nod])
    size = default_jogs().codes["D"].baton
    assert 3.0 <= size <= 5.0
    assert params_at(s, 1.15).head_pitch == pytest.approx(size)
    for t in (0.5, 0.99, 1.36, 1.8):
        p = params_at(s, t)
        assert (p.head_pitch, p.head_yaw, p.head_roll) == (0.0, 0.0, 0.0)


def test_tr_underliner_tilts_counterclockwise_and_nods_down() -> None:
    tr = action("jog", "TR", "underliner", 0.0, 0.3, 1.0, 1.4, intensity=1.0)
    s = schedule(actions=[tr], duration=2.0)
    p = params_at(s, 0.6)
    move = default_jogs().codes["TR"]
    assert p.head_roll > 5.0 and p.head_pitch > 3.0  # top of the head to the model's right
    assert p.head_roll == pytest.approx(dict(move.direction)["head_roll"] * move.underliner)
    assert params_at(s, 1.5).head_roll == 0.0


def test_jog_intensity_scales_the_movement() -> None:
    half = action("jog", "L", "underliner", 0.0, 0.2, 0.8, 1.0, intensity=0.5)
    p = params_at(schedule(actions=[half], duration=1.0), 0.5)
    assert p.head_yaw == pytest.approx(0.5 * default_jogs().codes["L"].underliner)


SIGNS = {  # code: expected sign of (pitch, yaw, roll, forward, side); POSE's conventions
    "D": (1, 0, 0, 0, 0), "U": (-1, 0, 0, 0, 0), "F": (0, 0, 0, 1, 0), "B": (0, 0, 0, -1, 0),
    "R": (0, -1, 0, 0, 0), "L": (0, 1, 0, 0, 0), "J": (0, 0, -1, 0, 0), "C": (0, 0, 1, 0, 0),
    "DR": (1, -1, 0, 0, 0), "UR": (-1, -1, 0, 0, 0), "DL": (1, 1, 0, 0, 0),
    "UL": (-1, 1, 0, 0, 0), "TL": (1, 0, -1, 0, 0), "TR": (1, 0, 1, 0, 0),
}
POSE = ("head_pitch", "head_yaw", "head_roll", "head_forward", "head_side")


@pytest.mark.parametrize("code", list(JOG_CODES))
def test_every_figure8_code_moves_its_way_as_baton_and_underliner(code: str) -> None:
    acts = [action("jog", code, "underliner", 0.0, 0.2, 0.6, 0.8),
            action("jog", code + "*", "baton", 1.0, 1.15, 1.15, 1.35)]
    s = schedule(actions=acts, duration=2.0)
    held, brief = evaluate(s, [0.4, 1.15])[:, [COL[n] for n in POSE]]
    assert tuple(int(np.sign(x)) for x in held) == SIGNS[code]
    assert tuple(int(np.sign(x)) for x in brief) == SIGNS[code]
    # Batons are brief and small, underliners held and larger, in the same direction.
    assert np.max(np.abs(brief)) < np.max(np.abs(held))
    assert np.allclose(brief / np.max(np.abs(brief)), held / np.max(np.abs(held)))


def test_rotation_sizes_follow_the_literature() -> None:
    for code, move in default_jogs().codes.items():
        if code in ("F", "B"):
            continue
        assert 3.0 <= move.baton <= 5.0, code
        assert 6.0 <= move.underliner <= 15.0, code


def test_a_baton_nod_rides_on_a_held_turn() -> None:
    turn = action("jog", "R", "underliner", 0.0, 0.3, 1.5, 2.0)
    nod = action("jog", "D*", "baton", 0.6, 0.75, 0.75, 0.95)
    p = params_at(schedule(actions=[turn, nod], duration=2.0), 0.75)
    jogs = default_jogs()
    assert p.head_yaw == pytest.approx(-jogs.codes["R"].underliner)
    assert p.head_pitch == pytest.approx(jogs.codes["D"].baton)


@pytest.mark.parametrize("act, message", [
    (action("jog", "X*", "baton", 0.0, 0.1, 0.1, 0.2),
     "jog action 'X*' at 0.000 s: unknown code; expected one of D, U, F"),
    (action("brow", "5", "underliner", 0.0, 0.1, 0.1, 0.2),
     "brow action '5' at 0.000 s: unknown code; expected one of 1+2, 4"),
    (action("wink", "W", "baton", 0.0, 0.1, 0.1, 0.2),
     "wink action 'W' at 0.000 s: unknown code; expected one of (none: unknown channel)"),
])
def test_unknown_action_codes_are_refused(act: Action, message: str) -> None:
    with pytest.raises(AnimationError) as info:
        animate(schedule(actions=[act], duration=1.0), 30.0)
    assert message in str(info.value)
