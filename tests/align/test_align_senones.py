"""The Gaussians shared between pocketsphinx's passes (align/senones.py): every pass over a
recording gets the senone scores it would have computed itself, so the alignment, the free
phone loop and the fit report are the same as when each pass evaluates the model itself."""

from __future__ import annotations

import ctypes
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from ruth_engine.align import senones
from ruth_engine.align.aligner import _pronouncer, fit_report, resample
from ruth_engine.align.edits import edit_words
from ruth_engine.align.lexicon import lookup
from ruth_engine.align.loop import _allphone, forget_loops, loop_alignment
from ruth_engine.align.sphinx import _decoder, sphinx_align
from ruth_engine.audio import read_audio
from ruth_engine.speech.festival import FestivalProcess

DATA = Path(__file__).resolve().parent.parent / "fixtures" / "recordings"
CASES = [("bobby.wav", "bobby ripped the ledger"), ("mary.wav", "mary rolled the barrel")]


def _audio(name: str) -> Any:
    samples, rate = read_audio(DATA / name)
    return resample(samples, rate)


@pytest.fixture
def hooked() -> Iterator[list[Any]]:
    decoders = [_allphone(), _decoder(True)]
    if not all(id(d) in senones._hooks for d in decoders):
        pytest.skip(f"pocketsphinx is not {senones.PINNED}: the passes are not shared")
    yield decoders
    senones.enable(True)
    forget_loops()


def _check(audio: Any, words: list[str], festival: FestivalProcess) -> Any:
    """As align_checked runs it: the loop, the transcript, the fit report."""
    forget_loops()
    pronounce = _pronouncer(lookup(edit_words(words), festival))
    loop = loop_alignment(audio)
    alignment = sphinx_align(audio, words, pronounce)
    return loop, alignment, fit_report(audio, words, pronounce, alignment, loop)


@pytest.mark.festival
@pytest.mark.parametrize("name, text", CASES)
def test_shared_gaussians_give_the_same_alignment_loop_and_report(
        name: str, text: str, festival: FestivalProcess, hooked: list[Any]) -> None:
    audio = _audio(name)
    senones.enable(False)
    alone = _check(audio, text.split(), festival)
    senones.enable(True)
    before = sum(h.replayed for h in senones._hooks.values())
    shared = _check(audio, text.split(), festival)
    assert sum(h.replayed for h in senones._hooks.values()) > before + 200  # it was used
    assert shared == alone
    assert shared[2].words and shared[1].frame_scores


@pytest.mark.festival
def test_every_frame_of_every_pass_gets_pocketsphinx_s_own_senone_scores(
        festival: FestivalProcess, hooked: list[Any], monkeypatch: pytest.MonkeyPatch) -> None:
    """Each replayed frame is also evaluated by pocketsphinx itself, with its own history;
    the scores of the senones the search asked for must be equal, to the bit."""
    compared: list[int] = []
    replay = senones._Hook.frame

    def both(self: Any, mgau: int, scores: int, active: int, n_active: int, feat: int,
             frame: int, compall: int) -> int:
        rec = self.recording
        if rec is None or rec.top is None or rec.failed:
            return int(replay(self, mgau, scores, active, n_active, feat, frame, compall))
        mine = (ctypes.c_int16 * len(self.sen2cb))()
        replay(self, mgau, ctypes.addressof(mine), active, n_active, feat, frame, compall)
        out = int(self.original(mgau, scores, active, n_active, feat, frame, compall))
        asked = np.cumsum(np.frombuffer(ctypes.string_at(active, n_active), np.uint8),
                          dtype=np.int64)
        theirs = np.ctypeslib.as_array((ctypes.c_int16 * len(self.sen2cb)).from_address(scores))
        compared.append(int((theirs[asked] != np.frombuffer(mine, np.int16)[asked]).sum()))
        return out

    monkeypatch.setattr(senones._Hook, "frame", both)
    _check(_audio("bobby.wav"), "bobby ripped the ledger".split(), festival)
    assert len(compared) > 500
    assert sum(compared) == 0


def test_codebooks_the_first_pass_did_not_evaluate_are_left_to_pocketsphinx() -> None:
    rng = np.random.default_rng(1)
    g = senones.Gaussians(rng.normal(size=(42, 3, 128, 13)).astype(np.float32),
                          np.full((42, 3, 128, 13), 5000.0, np.float32),
                          np.zeros((42, 3, 128), np.float32))
    features = rng.normal(size=(5, 3, 13)).astype(np.float32)
    streams = senones._streams(g)
    # The true top 4 of every codebook, by the C code's own arithmetic.
    every = np.broadcast_to(np.arange(128, dtype=np.int32), (5, 42, 3, 128))
    scores = senones.exact_scores(features, np.ascontiguousarray(every), streams)
    best = np.argsort(-scores.astype(np.int64), axis=-1, kind="stable")[..., :4]
    codeword = best.astype(np.int32)
    known = np.ones((5, 42), bool)
    known[2, 7] = False
    top = senones.top_densities(features, codeword, known, streams)
    assert top.unsure[2, 7]
    assert top.unsure.sum() == 1
    assert (top.score == np.take_along_axis(scores, codeword, -1)).all()
    wrong = codeword.copy()
    wrong[3, 9, 1] = wrong[3, 9, 1, ::-1]  # not best first: not the C code's order
    assert senones.top_densities(features, wrong, known, streams).unsure[3, 9]
