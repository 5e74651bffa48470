"""The command language: each command read, every bad line refused with where and why."""

from __future__ import annotations

from pathlib import Path

import pytest

from ruth_engine.live.commands import (MAX_LINE_BYTES, Canned, CommandError, Interrupt, Play,
                                       Quit, Save, Status, Synthesize, Wait, parse_command)


def test_each_command() -> None:
    synth = parse_command('synthesize ((hello ((accent "H*") (tone "L-L%"))))')
    assert isinstance(synth, Synthesize) and synth.markup.words[0].text == "hello"
    assert parse_command("canned out/fig6") == Canned(Path("out/fig6"))
    assert parse_command("play 'my sounds/mm.wav' t.json") == Play(Path("my sounds/mm.wav"),
                                                                   Path("t.json"))
    assert parse_command("save  /tmp/x ") == Save(Path("/tmp/x"))
    assert [parse_command(w) for w in ("interrupt", "WAIT", "status", "quit")] == [
        Interrupt(), Wait(), Status(), Quit()]


def test_say_takes_an_accent_strategy() -> None:
    text = "say Tell me about your old spacecraft, please --accents all"
    say = parse_command(text)
    assert isinstance(say, Synthesize)
    assert [w.text for w in say.markup.words if w.value("accent")] == [
        "Tell", "old", "spacecraft", "please"]
    final = parse_command("say Tell me about your old spacecraft --accents final")
    assert isinstance(final, Synthesize)
    assert [w.text for w in final.markup.words if w.value("accent")] == ["spacecraft"]
    with pytest.raises(CommandError, match="--accents takes one of new, none, final, all, "
                       "not 'some'") as bad:
        parse_command("say hello --accents some")
    assert bad.value.column == 21


def test_bad_markup_says_line_and_column_within_the_markup() -> None:
    markup = '((far ((accent "H*"))) (away ((accent "H*") (tone "Q-"))))'
    with pytest.raises(CommandError) as bad:
        parse_command("synthesize " + markup)
    assert bad.value.line == 1 and bad.value.column == markup.index("(tone") + 1
    assert "unknown tone" in bad.value.message and "Q-" in bad.value.message
    with pytest.raises(CommandError, match="unclosed list"):
        parse_command('synthesize ((far ((accent "H*"))')


@pytest.mark.parametrize("line, message, column", [
    ("", "empty line", 1),
    ("dance now", "unknown command 'dance'", 1),
    ("   jump", "unknown command 'jump'", 4),
    ("interrupt now", "'interrupt' takes no arguments", 11),
    ("play one.wav", "expected play AUDIO SCHEDULE (2 paths", 6),
    ("canned 'open", "canned DIR: No closing quotation", 8),
    ("synthesize", "'synthesize' needs RUTH markup", 1),
    ("bml", "'bml' needs a BML 1.0 <bml> block", 1),
    ("bml <bml/>", "expected a <bml> element of namespace", 1),
])
def test_bad_lines(line: str, message: str, column: int) -> None:
    with pytest.raises(CommandError) as bad:
        parse_command(line)
    assert message in bad.value.message and bad.value.column == column


def test_scheme_in_a_word_never_reaches_festival_unquoted() -> None:
    # The markup reader keeps it a word; the speech layer refuses it before Festival.
    from ruth_engine.speech.spoken import spoken_words

    command = parse_command('synthesize (("\\") (system \\"touch pwned\\") (\\"" ((accent "H*") '
                            '(tone "L-L%"))))')
    assert isinstance(command, Synthesize)
    with pytest.raises(Exception, match="cannot be spoken|not a word|spoken"):
        spoken_words(command.markup)
    assert MAX_LINE_BYTES == 64 * 1024
