"""``ruth live``'s ``bml`` command: a BML 1.0 block on one line, read by the BML importer,
refused by element with line and column, then spoken and animated as ``synthesize`` is;
driven over stdin of ``ruth live --headless`` with the real Festival."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from ruth_engine.export.bml import export_bml
from ruth_engine.live.commands import CommandError, Synthesize, parse_command
from ruth_engine.schedule.io import load_schedule

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "interchange"
NS = "http://www.bml-initiative.org/bml/bml-1.0"
# BML as another tool writes it: words and sync points, no ToBI.
PLAIN = (f'<bml xmlns="{NS}" id="b1"><speech id="sp"><text><sync id="t0"/>mangoes '
         '<sync id="t1"/>ripen <sync id="t2"/>quickly<sync id="t3"/></text></speech>'
         '<faceLexeme id="f1" lexeme="RAISE_BROWS" start="sp:t0" end="sp:t3"/>'
         '<head id="h1" lexeme="NOD" start="sp:t1" end="sp:t2-0.01"/></bml>')
REFUSED = (f'<bml xmlns="{NS}" id="b2"><speech id="sp"><text><sync id="t0"/>hello '
           '<sync id="t1"/>there</text></speech>'
           '<gesture id="g1" lexeme="BEAT" start="sp:t0" end="sp:t1"/>'
           '<faceLexeme id="f2" lexeme="RAISE_BROWS" start="2.0" end="sp:t1"/></bml>')


def test_plain_bml_becomes_markup_with_prosody_by_rule() -> None:
    command = parse_command("bml " + PLAIN)
    assert isinstance(command, Synthesize)
    words = command.markup.words
    assert [w.text for w in words] == ["mangoes", "ripen", "quickly"]
    assert words[0].value("brow") == "1+2" and words[2].get("brow") is not None
    assert words[1].value("jog") == "D*" and words[1].value("accent") == "H*"
    assert words[2].value("tone") == "L-L%"
    assert any("no phrase tones" in w for w in command.warnings)
    assert any("jog baton" in w for w in command.warnings)


def test_ruths_own_bml_comes_back_with_its_prosody() -> None:
    schedule = load_schedule(FIXTURES / "mixed.schedule.json")
    line = "bml " + export_bml(schedule).decode("utf-8").replace("\n", " ")
    command = parse_command(line)
    assert isinstance(command, Synthesize)
    assert [w.text for w in command.markup.words] == [w.text for w in schedule.words]
    assert not any("no phrase tones" in w for w in command.warnings)
    tones = [w.value("tone") for w in command.markup.words if w.get("tone")]
    assert tones == [t.label for t in schedule.tones if t.label.endswith(("-", "%"))][:len(tones)]


def test_refusals_are_by_element_with_line_and_column_in_the_bml() -> None:
    with pytest.raises(CommandError) as bad:
        parse_command("bml " + REFUSED)
    assert bad.value.line == 1 and bad.value.column == REFUSED.index("<gesture") + 1
    assert '<gesture lexeme="BEAT">: RUTH cannot express' in bad.value.message
    assert "start='2.0'" in bad.value.message  # every refused element is listed
    with pytest.raises(CommandError) as cut:
        parse_command(f'bml <bml xmlns="{NS}"><speech')
    assert "not well-formed XML" in cut.value.message and cut.value.line == 1
    with pytest.raises(CommandError, match="refused"):
        parse_command('bml <!DOCTYPE bml [<!ENTITY a "aaaa">]><bml>&a;</bml>')


@pytest.mark.festival
def test_bml_over_stdin_is_spoken_and_animated_and_a_refusal_goes_on(tmp_path: Path) -> None:
    saved = tmp_path / "saved"
    lines = "\n".join(["bml " + REFUSED, "bml " + PLAIN, f"save {saved}",
                       'synthesize ((far ((accent "H*"))) (away ((accent "H*") (tone "L-L%"))))',
                       "quit"]) + "\n"
    done = subprocess.run([sys.executable, "-m", "ruth_engine", "live", "--headless"],
                          input=lines.encode(), capture_output=True, timeout=120)
    assert done.returncode == 0, done.stderr.decode()
    events = [json.loads(line) for line in done.stdout.decode().splitlines()]
    error = next(e for e in events if e["id"] == 1)
    assert error["event"] == "error" and error["command"] == "bml"
    assert error["line"] == 1 and error["column"] == REFUSED.index("<gesture") + 1
    assert "<gesture" in error["message"]
    queued = next(e for e in events if e["id"] == 2 and e["event"] == "queued")
    assert any("no phrase tones" in w for w in queued["warnings"])
    started = next(e for e in events if e["id"] == 2 and e["event"] == "started")
    assert started["duration"] > 0.5
    assert [e["id"] for e in events if e["event"] == "finished"] == [2, 4, 5]
    assert next(e for e in events if e["event"] == "saved")["of"] == 2
    schedule = load_schedule(saved / "schedule.json")
    assert [w.text for w in schedule.words] == ["mangoes", "ripen", "quickly"]
    actions = {(a.channel, a.label, a.kind) for a in schedule.actions}
    assert ("brow", "1+2", "underliner") in actions and ("jog", "D*", "baton") in actions
    nod = next(a for a in schedule.actions if a.channel == "jog")
    ripen = schedule.words[1]
    assert ripen.start <= nod.peak_start <= ripen.end + 0.3
    assert "(brow" in (saved / "utterance.ruth").read_text()


def test_scheme_in_a_bml_word_never_reaches_festival_unquoted() -> None:
    from ruth_engine.speech.spoken import spoken_words

    hostile = (f'<bml xmlns="{NS}" id="b3"><speech id="sp"><text><sync id="t0"/>hello '
               '<sync id="t1"/>")(system "touch pwned")(" <sync id="t2"/>there<sync id="t3"/>'
               '</text></speech></bml>')
    command = parse_command("bml " + hostile)
    assert isinstance(command, Synthesize)
    assert any(w.text == '")(system' for w in command.markup.words)  # a word, not Scheme
    with pytest.raises(Exception, match="cannot be spoken|not a word|spoken"):
        spoken_words(command.markup)  # and refused before Festival sees it


def test_punctuated_bml_text_gets_prosody_at_its_commas_and_stops() -> None:
    text = (f'<bml xmlns="{NS}" id="b4"><speech id="sp"><text><sync id="t0"/>Well, '
            '<sync id="t1"/>mangoes <sync id="t2"/>ripen <sync id="t3"/>quickly.'
            '<sync id="t4"/></text></speech></bml>')
    command = parse_command("bml " + text)
    assert isinstance(command, Synthesize)
    assert [w.text for w in command.markup.words] == ["Well,", "mangoes", "ripen", "quickly."]
    assert command.markup.words[0].value("tone") == "L-"
    assert command.markup.words[3].value("tone") == "L-L%"
