"""A long recording aligns in parts cut at pauses (align/chunks.py), and bad input is
refused naming the file, the word and the reason."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
import soundfile

from ruth_engine.align import AlignmentError, align
from ruth_engine.align.aligner import resample
from ruth_engine.align.chunks import LONG_S, PART_S, pause_cuts, plan, words_in_part
from ruth_engine.audio import read_audio
from ruth_engine.speech.festival import FestivalProcess

pytestmark = pytest.mark.festival

DATA = Path(__file__).resolve().parent.parent / "fixtures" / "recordings"
CLIPS = [("bobby.wav", "bobby ripped the ledger"), ("mary.wav", "mary rolled the barrel"),
         ("damon_set_test.wav", "damon fried the omelet")]


def _long(seconds: float, path: Path) -> tuple[list[str], list[tuple[int, float]]]:
    """The fixtures one after another with pauses of 0.4-1.0 s: the words, and for each
    clip its index in CLIPS and its start time."""
    rng = np.random.default_rng(0)
    pieces, words, starts, at = [], [], [], 0.0
    while at < seconds:
        k = len(starts) % len(CLIPS)
        samples = resample(*read_audio(DATA / CLIPS[k][0]))
        starts.append((k, at))
        pause = np.zeros(int(16000 * rng.uniform(0.4, 1.0)), np.float32)
        pieces += [samples, pause]
        words += CLIPS[k][1].split()
        at += (len(samples) + len(pause)) / 16000
    soundfile.write(path, np.concatenate(pieces), 16000, subtype="PCM_16")
    return words, starts


def test_pauses_are_found_and_parts_cut_there(tmp_path: Path) -> None:
    _, starts = _long(70.0, tmp_path / "long.wav")
    samples, _ = read_audio(tmp_path / "long.wav")
    cuts = pause_cuts(samples)
    clip_starts = [int(at * 16000) for _, at in starts[1:]]
    # Every gap between two clips holds a cut, and every cut lies in such a gap.
    assert all(any(0 < s - c < 16000 for c in cuts) for s in clip_starts)
    parts = plan(samples, 30.0)
    assert len(parts) == 3 and parts[0][0] == 0 and parts[-1][1] == len(samples)
    assert all(a[1] == b[0] for a, b in zip(parts, parts[1:]))
    assert all(e - s <= 30 * 16000 for s, e in parts[:-1])


def test_a_long_recording_aligns_in_parts_like_its_pieces(tmp_path: Path,
                                                         festival: FestivalProcess,
                                                         monkeypatch: pytest.MonkeyPatch) -> None:
    """The parts' machinery at a fifth of its scale (a recording over 12 s in parts of 6 s,
    instead of over 60 s in parts of 30 s: the same four or so parts, the same code, a
    fifth of the audio to align; the real sizes' cuts are checked above)."""
    import ruth_engine.align.aligner as aligner

    monkeypatch.setattr(aligner, "LONG_S", LONG_S / 5)
    monkeypatch.setattr(aligner, "plan", lambda samples: plan(samples, PART_S / 5))
    counted: list[int] = []  # the parts' word counts: proof the parts are what aligned

    def counting(*args: Any) -> int:
        counted.append(words_in_part(*args))
        return counted[-1]
    monkeypatch.setattr(aligner, "words_in_part", counting)
    words, starts = _long(75.0 / 5, tmp_path / "long.wav")
    assert len(plan(read_audio(tmp_path / "long.wav")[0], PART_S / 5)) >= 3
    alone = {k: align(DATA / wav, text.split(), festival) for k, (wav, text) in enumerate(CLIPS)}
    utterance = align(tmp_path / "long.wav", words, festival)
    assert [w.text for w in utterance.words] == words
    assert len(counted) >= 2 and sum(counted) < len(words)  # all parts but the last counted
    expected = [round(at + w.start, 3) for k, at in starts for w in alone[k].words]
    errors = [abs(w.start - e) for w, e in zip(utterance.words, expected)]
    assert max(errors) <= 0.05, max(errors)
    assert utterance.phones[-1].end == utterance.duration
    # The same recording with a word changed in its second part is refused, the word named.
    wrong = list(words)
    wrong[len(words) // 2] = "table" if wrong[len(words) // 2] != "table" else "chair"
    with pytest.raises(AlignmentError, match=r"long\.wav.*word \d+ 'table' at \d+\.\d\d-"):
        align(tmp_path / "long.wav", wrong, festival)


def test_bad_input_names_the_file_the_word_and_the_reason(tmp_path: Path,
                                                          festival: FestivalProcess) -> None:
    with pytest.raises(AlignmentError, match=r"bobby\.wav: the transcript does not fit the "
                       r"recording: pocketsphinx found no way to say its 12 words in 1\.19 s"):
        align(DATA / "bobby.wav", ("bobby ripped the ledger " * 3).split(), festival)
    with pytest.raises(AlignmentError, match=r"bobby\.wav: the transcript has no words"):
        align(DATA / "bobby.wav", [], festival)
