"""The mapping tables of docs/interchange.md are the modules' tables; and a schedule fresh from
the real Festival goes through every exporter (the validator checks its .glb)."""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st

from ruth_engine.export.arkit import MAPPING
from ruth_engine.export.bml import JOG_LEXEMES
from ruth_engine.export.mouth_cues import SHAPES, mouth_cues
from ruth_engine.schedule.model import Schedule, Viseme
from ruth_engine.vocab import ACTION_CODES, Channel

ROOT = Path(__file__).resolve().parents[2]
DOC = (ROOT / "docs" / "interchange.md").read_text("utf-8")


def section(title: str) -> str:
    start = DOC.index(title)
    end = DOC.find("\n## ", start + 1)
    return DOC[start:end if end > 0 else None]


def test_arkit_table_in_the_docs_is_the_mapping() -> None:
    rows = re.findall(r"^\| `(\w+)` \| (.+?) \|$", section("## ARKit blendshapes"), re.M)
    documented = {name: text for name, text in rows}
    assert set(documented) == set(MAPPING)
    for name, terms in MAPPING.items():
        for param, _ in terms:
            assert f"`{param}`" in documented[name], name


def test_jog_lexeme_table_covers_every_jog_code() -> None:
    assert set(JOG_LEXEMES) == set(ACTION_CODES[Channel.JOG])
    text = section("## BML 1.0")
    for code, lexeme in JOG_LEXEMES.items():
        assert re.search(rf"\| {re.escape(code)} \| {lexeme} \|", text), code


def test_every_viseme_class_has_a_documented_shape() -> None:
    text = section("## Mouth cues")
    for cls in SHAPES:
        assert f"`{cls}`" in text, cls


visemes = st.lists(st.tuples(st.sampled_from(sorted(SHAPES)), st.floats(0.001, 0.3)), max_size=30)


@settings(max_examples=200, deadline=None)
@given(visemes, st.floats(0.0, 0.5))
def test_cues_always_tile_the_speech(items: list[tuple[str, float]], lead: float) -> None:
    t, vs = lead, []
    for cls, length in items:
        vs.append(Viseme(cls, "m" if cls == "PP" else "x", t, t + length))
        t += length
    s = Schedule("a.wav", t + 0.1, (), (), (), (), (), tuple(vs), ())
    cues = mouth_cues(s)
    assert cues[0].start == 0.0 and cues[-1].end == pytest.approx(s.duration)
    assert all(a.end == b.start for a, b in zip(cues, cues[1:]))
    assert sum(c.value == "A" for c in cues) == sum(v.viseme == "PP" for v in vs)


@pytest.mark.festival
def test_fresh_festival_schedule_through_every_exporter(tmp_path: Path, node: str) -> None:
    import sys

    run = [sys.executable, "-m", "ruth_engine"]
    out = tmp_path / "fig6"
    subprocess.run([*run, "synth", str(ROOT / "examples" / "figure6.ruth"), "-o", str(out),
                    "--voice", "slt"], check=True, capture_output=True, timeout=300)
    schedule = out / "schedule.json"
    for fmt, name in (("gltf", "f.glb"), ("arkit", "f.csv"), ("mouth-cues", "f.json"),
                      ("bml", "f.xml"), ("web", "web")):
        done = subprocess.run([*run, "export", fmt, str(schedule), "-o", str(tmp_path / name)],
                              capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
    report = json.loads(subprocess.run([node, str(ROOT / "tools" / "node" / "validate-gltf.mjs"),
                                        str(tmp_path / "f.glb")], capture_output=True, text=True,
                                       check=True).stdout)
    assert report["issues"]["numErrors"] == 0
    cues = json.loads((tmp_path / "f.json").read_text())["mouthCues"]
    duration = json.loads(schedule.read_text())["duration"]
    assert cues[-1]["end"] == round(duration, 3)
    assert (tmp_path / "web" / "ruth.glb").read_bytes() == (tmp_path / "f.glb").read_bytes()
