"""No markup can make Festival evaluate Scheme of its choosing (Festival has `system`)."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ruth_engine.errors import MarkupError
from ruth_engine.markup.reader import parse_markup
from ruth_engine.speech.festival import FestivalProcess
from ruth_engine.speech.scheme import scheme_string, scheme_word_list
from ruth_engine.speech.synthesize import synthesize
from ruth_engine.speech.voices import get_voice

pytestmark = pytest.mark.festival


def _payload(marker: Path) -> str:
    return f'(system "touch {marker}")'


def _breakout(marker: Path) -> str:
    """Closes the string, the word list and the ruth_synth call, then runs a command:
    it does run when spliced into a request unescaped (see the control test below)."""
    return f'x"))) {_payload(marker)} (quote (("y'


def _escaped(text: str) -> str:
    return text.replace("\\", "\\\\").replace('"', '\\"')


def _attack_markups(marker: Path) -> list[str]:
    cmd = _payload(marker)
    breakout = _escaped(_breakout(marker))
    return [
        f'(("{breakout}" ((accent "H*") (tone "L-L%"))))',  # the word
        f'((far ((accent "{breakout}") (tone "L-L%"))))',  # a checked value
        f'((far ((accent "H*") (tone "L-L%") (pos "{breakout}"))))',  # passed-through pos
        f'((far ((accent "H*") (tone "L-L%") (note "{breakout}"))))',  # an open attribute
        f'((far ((accent "H*") (tone "L-L%") ("{_escaped(cmd)}" "x"))))',  # attribute name
        f'((far ((accent "H*") (tone "L-L%") (jog "{breakout}"))))',
    ]


def test_hostile_markup_never_runs_a_command(tmp_path: Path, festival: FestivalProcess) -> None:
    marker = tmp_path / "pwned"
    for text in _attack_markups(marker):
        try:
            synthesize(parse_markup(text), festival=festival)
        except MarkupError:
            pass  # refused: also fine
        assert not marker.exists(), text


def test_quoted_hostile_words_reach_festival_as_data(tmp_path: Path,
                                                     festival: FestivalProcess) -> None:
    """Bypass the speech layer's word check: the quoting alone must hold."""
    marker = tmp_path / "pwned"
    for word in [_breakout(marker), f'") {_payload(marker)} ("', f"\\\") {_payload(marker)} (\\\"",
                 f"'{_payload(marker)}", f"`,{_payload(marker)}", f"#.{_payload(marker)}"]:
        _send_raw_word(festival, word, tmp_path)
        assert not marker.exists(), word


def test_control_the_breakout_runs_when_not_escaped(tmp_path: Path,
                                                  festival: FestivalProcess) -> None:
    """Proves the payloads above are real: spliced in raw, the command runs."""
    marker = tmp_path / "pwned"
    call = (f"(ruth_synth \"kal\" 146.0 61.0 \"{tmp_path / 'x.wav'}\" "
            f"'((\"{_breakout(marker)}\" ((accent \"H*\"))) (\"far\" ((tone \"L-L%\")))))")
    festival.request(call)
    assert marker.exists()


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(st.text(st.sampled_from(list('()"\\;\'`,#. system touch')), max_size=60))
def test_fuzzed_words_never_run_a_command(tmp_path: Path, festival: FestivalProcess,
                                          noise: str) -> None:
    marker = tmp_path / "pwned"
    _send_raw_word(festival, noise + _breakout(marker) + noise, tmp_path)
    assert not marker.exists()


def _send_raw_word(festival: FestivalProcess, word: str, folder: Path) -> None:
    voice = get_voice("kal")
    call = (f"(ruth_synth {scheme_string(voice.name)} 146.0 61.0 "
            f"{scheme_string(str(folder / 'x.wav'))} "
            f"{scheme_word_list([(word, [('accent', 'H*')]), ('far', [('tone', 'L-L%')])])})")
    festival.request(call)
    assert festival.running
