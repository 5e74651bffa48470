"""BML 1.0 out: one speech with a sync point before every word; every behaviour's sync
attributes resolve to those points and land on RUTH's times. And BML in: the subset RUTH can
express comes back as markup; the rest is refused by element and line."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import defusedxml.ElementTree as ET
import pytest

from ruth_engine.export.bml import BML_NS, export_bml
from ruth_engine.export.errors import ImportRefused
from ruth_engine.importers.bml import import_bml
from ruth_engine.markup.reader import read_markup
from ruth_engine.markup.validate import phrase_spans, validate
from ruth_engine.schedule.model import Schedule

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "interchange"
NS = {"b": BML_NS}
SYNC_ATTRS = ("start", "ready", "attackPeak", "strokeStart", "stroke", "strokeEnd", "relax", "end")
TIME_OF = {"start": "start", "attackPeak": "peak_start", "strokeStart": "peak_start",
           "relax": "peak_end", "strokeEnd": "peak_end", "end": "end"}
REF = re.compile(r"^(\w+):(\w+)(?:([+-])(\d+\.\d+))?$")


def resolve(schedule: Schedule, root: object) -> dict[str, float]:
    """Every sync point of the speech: its id -> time."""
    speech = root.find("b:speech", NS)  # type: ignore[attr-defined]
    ids = [s.get("id") for s in speech.find("b:text", NS).findall("b:sync", NS)]
    times = [w.start for w in schedule.words] + [schedule.words[-1].end]
    assert len(ids) == len(times)
    return {f"{speech.get('id')}:{i}": t for i, t in zip(ids, times)}


def test_one_speech_with_a_sync_before_every_word(schedule: Schedule) -> None:
    root = ET.fromstring(export_bml(schedule))
    assert root.tag == f"{{{BML_NS}}}bml"
    speeches = root.findall("b:speech", NS)
    assert len(speeches) == 1
    text = speeches[0].find("b:text", NS)
    syncs = text.findall("b:sync", NS)
    words = [((s.tail or "").strip()) for s in syncs]
    assert words[:-1] == [w.text for w in schedule.words] and words[-1] == ""


def test_every_sync_reference_resolves_to_ruths_times(schedule: Schedule) -> None:
    root = ET.fromstring(export_bml(schedule))
    points = resolve(schedule, root)
    behaviours = [e for e in root if e.tag != f"{{{BML_NS}}}speech"]
    assert len(behaviours) == len(schedule.actions)
    kinds = {e.tag.split("}")[1] for e in behaviours}
    assert kinds == {"faceLexeme", "faceFacs", "head"}
    checked = 0
    for e, action in zip(behaviours, schedule.actions):
        for attr in SYNC_ATTRS:
            ref = e.get(attr)
            if ref is None:
                continue
            m = REF.match(ref)
            assert m, ref
            base = f"{m.group(1)}:{m.group(2)}"
            assert base in points, f"{e.get('id')} {attr}={ref} does not resolve"
            t = points[base] + (float(m.group(4)) * (1 if m.group(3) == "+" else -1) if m.group(3) else 0.0)
            want = ((action.peak_start + action.peak_end) / 2 if attr == "stroke"
                    else getattr(action, TIME_OF[attr]))
            assert t == pytest.approx(want, abs=0.0006), (e.get("id"), attr)
            checked += 1
    assert checked >= 4 * len(behaviours)


def test_lexemes_for_brows_smile_blink_and_nod(schedule: Schedule) -> None:
    root = ET.fromstring(export_bml(schedule))
    lexemes = {e.get("lexeme") or f"AU{e.get('au')}" for e in root if e.get("id") != "s1"}
    assert {"RAISE_BROWS", "LOWER_BROWS", "RAISE_MOUTH_CORNERS", "AU45", "NOD"} <= lexemes


def test_round_trip_to_markup(schedule: Schedule) -> None:
    markup, warnings = import_bml(export_bml(schedule))
    validate(markup)
    assert warnings == []
    original = read_markup(FIXTURES / "mixed.ruth")
    assert [w.text for w in markup.words] == [w.text for w in original.words]
    for got, want in zip(markup.words, original.words):
        for name in ("accent", "tone", "register", "blink"):
            assert got.get(name) == want.get(name), (got.text, name)
        for name in ("brow", "jog"):
            assert got.value(name) == want.value(name) or not str(want.value(name)).endswith("*")
    assert phrase_spans(markup) == phrase_spans(original)
    # the smile underliner opens where the schedule says it spans: its whole phrase
    assert markup.words[0].value("smile") == "S" and markup.words[4].get("smile") is not None


HOSTILE = b"""<?xml version="1.0"?>
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="b1">
  <speech id="sp"><text><sync id="a"/>hello <sync id="b"/>there</text></speech>
  <gesture id="g1" lexeme="BEAT" start="sp:a" end="sp:b"/>
  <faceLexeme id="f1" lexeme="RAISE_BROWS" start="2.0" end="sp:b"/>
  <faceLexeme id="f2" lexeme="WIDEN_EYES" start="sp:a" end="sp:b"/>
  <head id="h1" lexeme="NOD" start="g1:stroke" end="sp:b"/>
  <faceLexeme id="f3" lexeme="RAISE_BROWS" attackPeak="sp:a+0.1" end="sp:b"/>
</bml>
"""


def test_what_ruth_cannot_express_is_refused_by_element_and_line() -> None:
    with pytest.raises(ImportRefused) as caught:
        import_bml(HOSTILE, "hostile.bml")
    lines = str(caught.value).splitlines()
    assert len(lines) == 4
    assert lines[0].startswith("hostile.bml:4: <gesture lexeme=\"BEAT\">: RUTH cannot express")
    assert lines[1].startswith("hostile.bml:5: <faceLexeme> start='2.0': RUTH can only tie")
    assert lines[2].startswith("hostile.bml:6: <faceLexeme lexeme=\"WIDEN_EYES\">")
    assert lines[3].startswith("hostile.bml:7: <head> start='g1:stroke'")


def test_plain_bml_from_another_tool_becomes_markup() -> None:
    plain = b"""<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" id="b1">
      <speech id="sp"><text><sync id="t0"/>I <sync id="t1"/>really <sync id="t2"/>mean
        <sync id="t3"/>it<sync id="t4"/></text></speech>
      <faceLexeme id="f1" lexeme="RAISE_BROWS" start="sp:t1" attackPeak="sp:t1+0.05"
                  relax="sp:t3" end="sp:t4"/>
      <head id="h1" lexeme="NOD" start="sp:t2" stroke="sp:t2+0.1" end="sp:t3-0.02"/>
      <faceFacs id="b" au="45" start="sp:t3" attackPeak="sp:t3+0.05" end="sp:t4"/>
    </bml>"""
    markup, warnings = import_bml(plain, "plain.bml")
    assert [w.text for w in markup.words] == ["I", "really", "mean", "it"]
    assert markup.words[1].value("brow") == "1+2" and markup.words[3].get("brow") is not None
    assert markup.words[2].value("jog") == "D*"
    assert markup.words[3].get("blink") is not None
    assert any("H*" in w for w in warnings)  # the baton's word got an accent


def test_entities_are_refused() -> None:
    bomb = (b'<?xml version="1.0"?><!DOCTYPE bml [<!ENTITY a "aaaaaaaaaa">'
            b'<!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">]>'
            b'<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0">&b;</bml>')
    with pytest.raises(ImportRefused, match="bomb.bml: refused"):
        import_bml(bomb, "bomb.bml")
    with pytest.raises(ImportRefused, match="not well-formed XML"):
        import_bml(b"<bml", "cut.bml")


def test_cli_export_then_import(tmp_path: Path) -> None:
    out = tmp_path / "ruth.xml"
    run = [sys.executable, "-m", "ruth_engine"]
    subprocess.run([*run, "export", "bml", str(FIXTURES / "mixed.schedule.json"), "-o", str(out)],
                   check=True, capture_output=True)
    done = subprocess.run([*run, "import-bml", str(out), "-o", str(tmp_path / "back.ruth")],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert read_markup(tmp_path / "back.ruth").words[3].value("brow") == "4*"
    bad = tmp_path / "bad.xml"
    bad.write_bytes(HOSTILE)
    done = subprocess.run([*run, "import-bml", str(bad)], capture_output=True, text=True)
    assert done.returncode == 2 and "bad.xml:4: <gesture" in done.stderr
