"""Eliza's rules, reflections and accent strategies; its markup always valid; 'bye' ends it."""

from __future__ import annotations

import argparse
import io

import pytest

from ruth_engine.apps.cli import run_eliza
from ruth_engine.apps.eliza import RULES, Eliza, Template, command_for, realise
from ruth_engine.live.commands import Synthesize, parse_command
from ruth_engine.markup.validate import check_markup


def accents(markup: object) -> list[tuple[str, str | None]]:
    return [(w.text, w.value("accent")) for w in markup.words]  # type: ignore[attr-defined]


def test_the_users_words_are_copied_back_reflected() -> None:
    response = Eliza(seed=0).respond("Well, I need my old bicycle back")
    words = [w.text for w in response.words]
    assert words[-4:] == ["your", "old", "bicycle", "back"]


def test_copy_strategies_none_final_all() -> None:
    copied = "your old bicycle"
    def on_copy(strategy: str) -> list[str | None]:
        markup = realise(Template("Why do you need {}?", strategy), copied)
        return [a for _, a in accents(markup)[-3:]]
    assert on_copy("none") == [None, None, None]
    assert on_copy("final") == [None, None, "H*"]
    assert on_copy("all") == [None, "H*", "H*"]


def test_brows_and_head_and_the_tune_of_a_question() -> None:
    markup = realise(Template("Do you often feel {}?", "final", brow="1+2", jog="D*"), "tired")
    assert markup.words[0].value("brow") == "1+2" and markup.words[-1].has("brow")
    assert markup.words[-1].value("tone") == "H-H%"  # a yes-no question rises
    first_accented = next(w for w in markup.words if w.value("accent"))
    assert first_accented.value("jog") == "D*"
    wh = realise(Template("Why do you need {}?"), "sleep")
    assert wh.words[-1].value("tone") == "L-L%"


@pytest.mark.parametrize("line", ["hello", "I need a holiday", "I am sad", "I'm tired",
                                  "because it rains", "can you help me", "my dog barks at 3 cats",
                                  "you are a machine", "yes", "no", "sorry", "xyzzy", "!!!",
                                  "I think I can't", "I feel, well, odd; really."])
def test_every_response_is_valid_markup_and_a_valid_command(line: str) -> None:
    eliza = Eliza(seed=2)
    for _ in range(4):  # the templates of each rule
        markup = eliza.respond(line)
        assert check_markup(markup) == []
        command = parse_command(command_for(markup))
        assert isinstance(command, Synthesize) and command.markup == markup


def test_every_template_realises() -> None:
    for rule in RULES:
        for template in rule.templates:
            assert check_markup(realise(template, "my little green car")) == []


def test_bye_ends_it_and_each_command_is_printed(capsys: pytest.CaptureFixture[str]) -> None:
    args = argparse.Namespace(seed=1, connect=None, token=None, start=False)
    code = run_eliza(args, io.StringIO("I need help\nbye\nnever read\n"))
    out, err = capsys.readouterr()
    assert code == 0
    commands = out.splitlines()
    assert len(commands) == 3 and all(c.startswith("synthesize ((") for c in commands)
    assert "eliza: " + commands[1] in err and "ELIZA: Goodbye" in err
