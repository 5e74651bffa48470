"""The dominance maths (Cohen and Massaro 1993) and the blend, without any renderer."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from animate_schedules import schedule, visemes
from ruth_engine.animate import default_coarticulation, evaluate
from ruth_engine.animate.coarticulation import dominance, mouth, segments
from ruth_engine.face.params import PARAMETER_NAMES, SPEECH_DEFORMATIONS
from ruth_engine.schedule.visemes import viseme_classes

SPEECH = [PARAMETER_NAMES.index(n) for n in SPEECH_DEFORMATIONS]
LEAD = 0.03


def test_dominance_peaks_at_the_segment_centre() -> None:
    t = np.linspace(0.0, 1.0, 1001)
    for plateau in (0.0, 0.5, 1.0):
        d = dominance(t, 0.4, 0.6, alpha=0.8, theta_anticipatory=12.0, theta_carryover=30.0,
                      plateau=plateau)
        assert d.max() == pytest.approx(0.8)
        assert d[500] == pytest.approx(0.8)  # t = 0.5, the centre
        assert np.all(d <= 0.8 + 1e-12) and np.all(d > 0.0)


def test_dominance_is_alpha_inside_the_plateau_and_falls_off_outside() -> None:
    d = dominance([0.40, 0.45, 0.60, 0.70, 0.80], 0.4, 0.6, alpha=0.5, theta_anticipatory=10.0,
                  theta_carryover=10.0, plateau=1.0)
    assert d[:3] == pytest.approx([0.5, 0.5, 0.5])
    assert d[3] == pytest.approx(0.5 * np.exp(-1.0))  # 0.1 s after the end at 10/s
    assert d[4] == pytest.approx(0.5 * np.exp(-2.0))


def test_original_cohen_massaro_distance_from_the_centre_with_exponent() -> None:
    d = dominance([0.5, 0.7], 0.4, 0.6, alpha=1.0, theta_anticipatory=20.0,
                  theta_carryover=20.0, c=2.0, plateau=0.0)
    assert d == pytest.approx([1.0, np.exp(-20.0 * 0.2 ** 2)])


def test_dominance_is_symmetric_when_the_rates_are_equal() -> None:
    x = np.linspace(0.0, 0.5, 51)
    for plateau in (0.0, 1.0):
        before = dominance(0.5 - x, 0.45, 0.55, 0.7, 15.0, 15.0, plateau=plateau)
        after = dominance(0.5 + x, 0.45, 0.55, 0.7, 15.0, 15.0, plateau=plateau)
        assert before == pytest.approx(after, rel=1e-12)


def test_anticipatory_and_carryover_rates_act_on_their_sides() -> None:
    before, after = dominance([0.3, 0.8], 0.4, 0.6, 1.0, theta_anticipatory=6.0,
                              theta_carryover=30.0)
    assert before == pytest.approx(np.exp(-0.6))
    assert after == pytest.approx(np.exp(-6.0))


def test_a_long_segment_reaches_its_goals() -> None:
    model = default_coarticulation()
    s = schedule(visemes(("sil", 0.3), ("aa", 0.5), ("sil", 0.3)))
    jaw = evaluate(s, [0.55 - LEAD], coarticulation=model)[0, PARAMETER_NAMES.index("jaw")]
    # A weighted average never quite reaches its goal while neighbours dominate (the notes).
    assert jaw == pytest.approx(model.visemes["aa"].goals[0], abs=0.05)


def test_the_mouth_closes_in_a_long_pause_and_at_rest() -> None:
    s = schedule(visemes(("aa", 0.2), ("sil", 0.8), ("aa", 0.2)))
    values = evaluate(s, [0.6], coarticulation=default_coarticulation())[0, SPEECH]
    assert np.all(values < 0.02)
    assert np.all(evaluate(schedule(), [0.0, 0.5])[:, SPEECH] == 0.0)  # no visemes at all


def test_blend_is_a_weighted_average_of_the_goals() -> None:
    model = dataclasses.replace(default_coarticulation(), constraints=())
    s = visemes(("aa", 0.1), ("ou", 0.1), ("E", 0.1))
    t = np.linspace(-0.5, 1.0, 301)
    out = mouth(t, segments(s, model), np.zeros_like(t), model)
    goals = np.array([model.visemes[c].goals for c in ("aa", "ou", "E")])
    assert np.all(out >= goals.min(axis=0) - 1e-12) and np.all(out <= goals.max(axis=0) + 1e-12)


def test_without_constraints_a_short_m_between_vowels_misses_closure() -> None:
    """The known weakness of the average (WSCG 2002): the hard constraint is what closes."""
    vis = visemes(("sil", 0.2), ("aa", 0.15), ("PP", 0.06), ("aa", 0.15), ("sil", 0.2))
    centre = 0.38 - LEAD
    loose = dataclasses.replace(default_coarticulation(), constraints=())
    jaw = PARAMETER_NAMES.index("jaw")
    assert evaluate(schedule(vis), [centre], coarticulation=loose)[0, jaw] > 0.1
    assert evaluate(schedule(vis), [centre])[0, jaw] <= 0.02 + 1e-9


# -- continuity -------------------------------------------------------------------------

classes = st.sampled_from(viseme_classes())
spans = st.lists(st.tuples(classes, st.floats(0.005, 0.3)), min_size=1, max_size=12)


@settings(max_examples=60, deadline=None)
@given(spans)
def test_no_jumps_between_frames_at_1000_fps(pairs: list[tuple[str, float]]) -> None:
    """Sampled at 1 kHz, no speech deformation moves more than 0.06 between frames, across
    every segment boundary and constraint window. The fastest movement allowed is a constraint
    fading in (smoothstep over 30 ms: at most 1.5 / 0.03 s times the gap it closes, under 0.05
    a millisecond); a step between goals would jump up to 0.9."""
    s = schedule(visemes(("sil", 0.2), *pairs, ("sil", 0.2)))
    t = np.arange(0.0, s.duration, 0.001)
    values = evaluate(s, t)[:, SPEECH]
    assert np.max(np.abs(np.diff(values, axis=0))) < 0.06


def test_continuous_at_each_segment_boundary() -> None:
    vis = visemes(("sil", 0.1), ("PP", 0.05), ("aa", 0.08), ("FF", 0.06), ("ou", 0.1),
                  ("TH", 0.03), ("ih", 0.1), ("sil", 0.1))
    s = schedule(vis)
    for v in vis[1:]:
        edge = v.start - LEAD
        a, b = evaluate(s, [edge - 1e-7, edge + 1e-7])[:, SPEECH]
        assert np.max(np.abs(a - b)) < 1e-4, v
