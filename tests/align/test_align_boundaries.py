"""The corrections of pocketsphinx's boundaries (ruth_engine/align/boundaries.py), on
constructed alignments and sounds (their effect on real speech: benchmarks/align.py)."""

from __future__ import annotations

import numpy as np
import pytest

from ruth_engine.align.boundaries import FRAME_CENTRE_S, corrected, frame_centred, onsets_refined
from ruth_engine.align.sphinx import SphinxAlignment, SphinxPhone, SphinxWord

RATE = 16000


def alignment(phones: list[tuple[str, float, float, int | None]]) -> SphinxAlignment:
    sp = tuple(SphinxPhone(p, a, b, w) for p, a, b, w in phones)
    index = sorted({w for *_, w in phones if w is not None})
    words = tuple(SphinxWord(i, min(p.start for p in sp if p.word == i),
                             max(p.end for p in sp if p.word == i), 0, 1) for i in index)
    return SphinxAlignment(words, sp, 0.0, True)


def test_frame_centre_is_half_window_less_half_frame() -> None:
    assert FRAME_CENTRE_S == pytest.approx(0.025625 / 2 - 0.005, abs=1e-6)


def test_frame_centred_moves_inner_times_and_keeps_the_clamped_ends() -> None:
    a = alignment([("pau", 0.0, 0.1, None), ("b", 0.1, 0.2, 0), ("iy", 0.2, 0.5, 0)])
    out = frame_centred(a, 0.5)
    assert [(p.start, p.end) for p in out.phones] == [
        (0.0, pytest.approx(0.1 + FRAME_CENTRE_S)),
        (pytest.approx(0.1 + FRAME_CENTRE_S), pytest.approx(0.2 + FRAME_CENTRE_S)),
        (pytest.approx(0.2 + FRAME_CENTRE_S), 0.5)]
    assert out.words[0].start == pytest.approx(0.1 + FRAME_CENTRE_S)
    assert out.words[0].end == 0.5


def test_onset_after_a_pause_moves_to_the_burst() -> None:
    rng = np.random.default_rng(1)
    samples = np.zeros(RATE, dtype=np.float32)
    samples += rng.normal(0, 1e-3, RATE).astype(np.float32)
    samples[int(0.30 * RATE):int(0.6 * RATE)] += rng.normal(0, 0.2, int(0.3 * RATE)).astype(np.float32)
    # pocketsphinx stretched the first phone back 50 ms into the silence
    a = alignment([("pau", 0.0, 0.25, None), ("s", 0.25, 0.45, 0), ("iy", 0.45, 0.6, 0),
                   ("pau", 0.6, 1.0, None)])
    out = onsets_refined(a, samples)
    assert out.phones[1].start == pytest.approx(0.30, abs=0.006)
    assert out.phones[0].end == out.phones[1].start
    assert out.words[0].start == out.phones[1].start
    assert out.phones[2] == a.phones[2]  # a boundary between spoken phones stays


def test_digital_silence_before_the_noise_floor_is_not_an_onset() -> None:
    """As between the parts of a long recording: digital zeros, then the recording's own
    noise floor, then the burst; the onset is the burst, not where the noise begins."""
    rng = np.random.default_rng(4)
    samples = rng.normal(0, 3e-3, RATE).astype(np.float32)
    samples[:int(0.2 * RATE)] = 0.0
    samples[int(0.33 * RATE):int(0.6 * RATE)] += rng.normal(0, 0.2, int(0.27 * RATE)).astype(np.float32)
    a = alignment([("pau", 0.0, 0.15, None), ("b", 0.15, 0.4, 0), ("iy", 0.4, 0.6, 0),
                   ("pau", 0.6, 1.0, None)])
    assert onsets_refined(a, samples).phones[1].start == pytest.approx(0.33, abs=0.006)


def test_onset_in_flat_noise_stays() -> None:
    samples = np.random.default_rng(2).normal(0, 0.1, RATE).astype(np.float32)
    a = alignment([("pau", 0.0, 0.25, None), ("s", 0.25, 0.45, 0), ("pau", 0.45, 1.0, None)])
    out = onsets_refined(a, samples)
    assert abs(out.phones[1].start - 0.25) < 0.08  # within reach, never past a neighbour
    assert out.phones[1].start < out.phones[1].end


def test_corrected_keeps_phones_tiling_and_positive() -> None:
    samples = np.random.default_rng(3).normal(0, 0.05, RATE // 2).astype(np.float32)
    a = alignment([("k", 0.0, 0.03, 0), ("ae", 0.03, 0.49, 0), ("t", 0.49, 0.5, 0)])
    out = corrected(a, samples, 0.5)
    assert all(p.end > p.start for p in out.phones)
    assert all(x.end == y.start for x, y in zip(out.phones, out.phones[1:]))
    assert out.phones[-1].end == 0.5
