"""The real Festival: the persistent child, its failures, and what it says."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pytest

from ruth_engine.errors import FestivalError, MarkupError
from ruth_engine.markup.reader import parse_markup
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.speech.readback import parse_reply
from ruth_engine.speech.synthesize import synthesize

pytestmark = pytest.mark.festival

SENTENCE = '((the ()) (odds ((accent "H*"))) (are ()) (long ((accent "H*") (tone "L-L%"))))'


def test_one_process_serves_many_requests(festival: FestivalProcess) -> None:
    first = synthesize(parse_markup(SENTENCE), festival=festival)
    pid = festival._proc.pid if festival._proc else None
    second = synthesize(parse_markup(SENTENCE), festival=festival)
    assert festival._proc is not None and festival._proc.pid == pid
    assert first.utterance == second.utterance
    assert np.array_equal(first.samples, second.samples)


def test_timing_and_wave_agree(festival: FestivalProcess) -> None:
    speech = synthesize(parse_markup(SENTENCE), festival=festival)
    u = speech.utterance
    assert [w.text for w in u.words] == ["the", "odds", "are", "long"]
    assert u.duration == pytest.approx(len(speech.samples) / speech.sample_rate_hz)
    assert u.phones[0].phone == "pau" and u.phones[0].word is None
    times = [p.start for p in u.phones] + [u.phones[-1].end]
    assert times == sorted(times)
    assert u.phones[-1].end <= u.duration + 1e-6
    assert [e.label for e in u.events] == ["H*", "H*", "L-L%"]
    assert u.words[-1].break_index == 4
    assert float(np.max(np.abs(speech.samples))) <= 0.91


def test_accent_on_the_stressed_second_syllable(festival: FestivalProcess) -> None:
    """Festival 2.5 drops such accents (defect 2); the RUTH layer must not."""
    markup = parse_markup('((another ((accent "H*"))) (day ((accent "H*") (tone "L-L%"))))')
    u = synthesize(markup, festival=festival).utterance
    syllables = u.syllables_of(0)
    accented = u.accented_syllable(0)
    assert accented == syllables[1]
    assert u.syllables[accented].stress == 1


def test_dense_markup_does_not_abort(festival: FestivalProcess) -> None:
    """Defect 4: targets out of order. Every word accented and phrased."""
    words = "we saw a big red dog run up to us".split()
    body = " ".join(f'({w} ((accent "L*+H") (tone "H-")))' for w in words[:-1])
    markup = parse_markup(f'({body} ({words[-1]} ((accent "H+!H*") (tone "L-L%"))))')
    speech = synthesize(markup, festival=festival)
    assert len(speech.utterance.words) == len(words)
    times = [t.time for t in speech.utterance.targets]
    assert times == sorted(times)


@pytest.mark.parametrize("voice", ["kal", "ked", "slt"])
def test_every_voice_speaks(festival: FestivalProcess, voice: str) -> None:
    speech = synthesize(parse_markup(SENTENCE), voice, festival=festival)
    assert speech.voice == voice
    assert len(speech.utterance.words) == 4
    assert float(np.sqrt(np.mean(speech.samples ** 2))) > 0.01


def test_a_word_festival_cannot_say_is_an_error(festival: FestivalProcess) -> None:
    markup = parse_markup("((far ()) (\"'''\" ((accent \"H*\") (tone \"L-L%\"))))", "odd.ruth")
    with pytest.raises(MarkupError, match="odd.ruth:1:12: word cannot be spoken"):
        synthesize(markup, festival=festival)


@pytest.mark.parametrize("word, phones", [
    ("cat's", ["k", "ae", "t", "s"]), ("John's", ["jh", "aa", "n", "z"]),
    ("Pam's", ["p", "ae", "m", "z"]), ("o'clock", ["ax", "k", "l", "aa", "k"]),
    ("ma'am", ["m", "aa", "m"]), ("didn't", ["d", "ih", "d", "n", "t"]),
    ("he's", ["hh", "iy", "z"])])
def test_words_with_apostrophes_are_said(festival: FestivalProcess, word: str,
                                         phones: list[str]) -> None:
    """A possessive (or o'clock, ma'am) that the lexicon lacks used to stop utt.synth
    ("wrong type of argument to get_c_val"): it is said without the apostrophe, as the
    plural; a contraction the lexicon has (didn't, he's) is said as it is."""
    said = parse_markup(f'((the ()) ("{word}" ((accent "H*") (tone "L-L%"))))')
    u = synthesize(said, festival=festival).utterance
    assert [w.text for w in u.words] == ["the", word]
    assert [p.phone for p in u.phones if p.word == 1] == phones


def test_missing_festival_is_a_clear_error() -> None:
    with FestivalProcess(executable="festival-is-not-here") as process:
        with pytest.raises(FestivalError, match="Festival is not installed.*make setup"):
            process.request("(ruth_synth)")


def test_a_hung_festival_is_stopped_and_replaced() -> None:
    with FestivalProcess() as process:
        with pytest.raises(FestivalError, match="did not answer within 1 s and was stopped"):
            process.request("(while t nil)", timeout_s=1.0)
        assert not process.running
        speech = synthesize(parse_markup(SENTENCE), festival=process)
        assert len(speech.utterance.words) == 4


def test_a_dead_festival_is_reported_and_replaced() -> None:
    with FestivalProcess() as process:
        synthesize(parse_markup(SENTENCE), festival=process)
        assert process._proc is not None
        process._proc.kill()
        process._proc.wait()
        # The next request notices and starts a fresh process.
        speech = synthesize(parse_markup(SENTENCE), festival=process)
        assert len(speech.utterance.words) == 4
        with pytest.raises(FestivalError, match="Festival died"):
            process.request("(quit)")
        assert len(synthesize(parse_markup(SENTENCE), festival=process).utterance.words) == 4


def test_a_scheme_error_in_a_request_is_reported(festival: FestivalProcess) -> None:
    reply = festival.request("(car 1)")
    assert reply == []
    deadline = time.monotonic() + 2.0
    while "wrong type of argument to car" not in festival.stderr_tail():
        assert time.monotonic() < deadline, festival.stderr_tail()
        time.sleep(0.01)
    with pytest.raises(FestivalError, match="could not synthesise"):
        parse_reply(reply)
    assert festival.running


def test_a_request_sent_now_is_read_later_and_a_later_reply_passes_over_an_unread_one(
        festival: FestivalProcess) -> None:
    first = festival.send('(format t "RUTH\\t%s\\tSAID\\tone\\n" ruth_id)')
    second = festival.send('(format t "RUTH\\t%s\\tSAID\\ttwo\\n" ruth_id)')
    assert festival.reply(second) == [["SAID", "two"]]  # the first's answer passed over
    third = festival.send('(format t "RUTH\\t%s\\tSAID\\tthree\\n" ruth_id)')
    assert festival.reply(third) == [["SAID", "three"]]
    assert first.request_id != second.request_id


def test_a_reply_to_a_request_sent_to_a_child_since_stopped_is_an_error() -> None:
    with FestivalProcess() as process:
        ticket = process.send("(+ 1 2)")
        process.close()
        with pytest.raises(FestivalError, match="stopped after the request was sent"):
            process.reply(ticket)


def test_the_synthesiser_sends_now_and_a_newer_request_passes_the_older_over() -> None:
    from ruth_engine.live.synthesiser import FestivalSynthesiser

    synth = FestivalSynthesiser("kal")
    try:
        older = synth.send(parse_markup(SENTENCE))
        newer = synth.send(parse_markup('((long ((accent "H*") (tone "L-L%"))))'))
        assert older is not None and newer is not None
        speech = newer()
        assert [w.text for w in speech.utterance.words] == ["long"]
        with pytest.raises(FestivalError, match="passed over"):
            older()
        from ruth_engine.speech import scratch

        assert scratch._shared is not None  # the older one's speech file went too
        assert not list(Path(scratch._shared.name).glob("*-speech.wav"))
        assert synth(parse_markup(SENTENCE)).utterance == synthesize(
            parse_markup(SENTENCE), festival=synth._process()).utterance  # still in step
    finally:
        synth.close()
