"""Design files: read into frozen values; every bad design refused with file and line."""

from __future__ import annotations

import dataclasses
import shutil
from pathlib import Path

import pytest

from ruth_engine.stimuli.design import Condition, DesignError
from ruth_engine.stimuli.load import load_design

RECORDINGS = Path(__file__).resolve().parents[1] / "fixtures" / "recordings"
GOOD = """((Bobby ((accent "H*") (brow "1+2") (jog "D*")))
 (ripped ((accent "H*") (tone "L-")))
 (the ())
 (ledger ((accent "L+H*") (tone "L-L%") (brow) (blink))))
"""
BAD = """((Bobby ((accent "H**")))
 (ripped ((tone "L-L%"))))
"""


@pytest.fixture()
def folder(tmp_path: Path) -> Path:
    for name in "abcd":
        (tmp_path / f"{name}.ruth").write_text(GOOD)
    (tmp_path / "bad.ruth").write_text(BAD)
    shutil.copy(RECORDINGS / "mary.wav", tmp_path / "mary.wav")
    shutil.copy(RECORDINGS / "mary.TextGrid", tmp_path / "mary.TextGrid")
    shutil.copy(RECORDINGS / "bobby.wav", tmp_path / "bobby.wav")
    shutil.copy(RECORDINGS.parent / "stimuli" / "bobby.TextGrid", tmp_path / "bobby.TextGrid")
    return tmp_path


def design(folder: Path, text: str) -> Path:
    path = folder / "design.toml"
    path.write_text(text)
    return path


def refusal(folder: Path, text: str) -> list[str]:
    with pytest.raises(DesignError) as caught:
        load_design(design(folder, text))
    return [f"{p.line}: {p.message}" for p in caught.value.problems]


def test_the_minimal_design_of_the_issue(folder: Path) -> None:
    loaded = load_design(design(folder, """items = ["a.ruth", "b.ruth", "c.ruth", "d.ruth"]
[factors]
brow = ["on", "off"]
jog = ["on", "off"]
[lists]
scheme = "latin-square"
seed = 1
"""))
    assert [i.name for i in loaded.items] == ["a", "b", "c", "d"]
    assert loaded.items[0].markup == folder / "a.ruth"
    assert [c.name for c in loaded.conditions] == [
        "brow-on_jog-on", "brow-on_jog-off", "brow-off_jog-on", "brow-off_jog-off"]
    assert loaded.conditions[2].channels_off == {"brow"}
    assert loaded.conditions[2].level("view") == "front"  # a factor not named: its default
    assert loaded.lists is not None and loaded.lists.seed == 1
    with pytest.raises(dataclasses.FrozenInstanceError):
        loaded.items[0].name = "x"  # type: ignore[misc]


def test_recordings_with_codings_and_every_factor(folder: Path) -> None:
    loaded = load_design(design(folder, """items = [
    { audio = "bobby.wav", coding = "bobby.TextGrid", name = "m" }]
[factors]
smile = ["off"]
blink = ["on", "off"]
timing = ["rule", "coded"]
view = ["front", "three-quarter"]
output = ["mp4"]
[render]
size = "320x240"
fps = 25
"""))
    assert loaded.items[0].is_recording and loaded.items[0].has_coding
    assert len(loaded.conditions) == 8
    assert loaded.conditions[0] == Condition((("smile", "off"), ("blink", "on"),
                                              ("timing", "rule"), ("view", "front"),
                                              ("output", "mp4")))
    assert (loaded.size, loaded.fps) == ((320, 240), 25)


def test_unknown_factor_and_level_are_refused_with_their_lines(folder: Path) -> None:
    problems = refusal(folder, """items = ["a.ruth", "b.ruth"]

[factors]
brow = ["on", "off"]
eyebrows = ["on", "off"]
jog = ["on",
       "sideways"]
view = ["front", "back"]
""")
    assert problems[0].startswith("5: unknown factor 'eyebrows'")
    assert problems[1].startswith("7: factor 'jog' has no level 'sideways'")
    assert problems[2].startswith("8: factor 'view' has no level 'back'")


def test_an_item_that_does_not_check_is_refused_with_the_design_line(folder: Path) -> None:
    problems = refusal(folder, """items = [
  "a.ruth",
  "bad.ruth",
  "missing.ruth",
]
""")
    assert problems[0].startswith("3: item 'bad' does not check: ")  # sorted by line
    assert "bad.ruth:1:" in problems[0]  # the item's own problem, with its own line
    assert problems[1].startswith("4: no such file: ")


def test_output_mp4_and_web_and_the_files_they_go_to(folder: Path) -> None:
    loaded = load_design(design(folder, 'items = ["a.ruth"]\n[factors]\noutput = ["mp4", "web"]\n'))
    assert [c.file("a") for c in loaded.conditions] == ["a/output-mp4.mp4", "a/output-web"]
    problems = refusal(folder, 'items = ["a.ruth"]\n[factors]\noutput = ["mp4", "gif"]\n')
    assert problems[0].startswith("3: factor 'output' has no level 'gif'")


def test_web_output_is_refused_with_a_view_other_than_front(folder: Path) -> None:
    problems = refusal(folder, """items = ["a.ruth"]
[factors]
view = ["front", "profile"]
output = ["web", "mp4"]
""")
    assert problems == [problems[0]]
    assert problems[0].startswith("3: the web page shows RUTH's front view only, so "
                                  "`output = \"web\"` (line 4)")


def test_coded_timing_needs_a_coding_and_voice_a_synthesised_item(folder: Path) -> None:
    problems = refusal(folder, """items = ["a.ruth",
  { audio = "bobby.wav", coding = "bobby.TextGrid", name = "mary" }]
[factors]
timing = ["rule", "coded"]
voice = ["kal", "slt"]
""")
    assert problems[0].startswith("1: item 'a' has no coding with times")
    assert problems[1].startswith("2: item 'mary' is a recording")


def test_a_latin_square_that_cannot_balance_is_refused(folder: Path) -> None:
    problems = refusal(folder, """# three items, four conditions
items = ["a.ruth", "b.ruth", "c.ruth"]
[factors]
brow = ["on", "off"]
jog = ["on", "off"]
[lists]
seed = 3
""")
    assert problems == ["2: a Latin square over 4 conditions needs a multiple of 4 items, "
                        "and the design has 3: add items, or drop [lists]"]


def test_other_mistakes(folder: Path) -> None:
    problems = refusal(folder, """items = ["a.ruth", "a.ruth"]
colour = "blue"
[lists]
scheme = "random"
[render]
size = "641x480"
""")
    assert problems[0].startswith("1: two items are called 'a'")
    assert problems[1].startswith("2: unknown key 'colour'")
    assert problems[2].startswith("4: unknown list scheme 'random'")
    assert problems[3].startswith("6: size must be")


def test_toml_syntax_errors_carry_line_and_column(folder: Path) -> None:
    with pytest.raises(DesignError) as caught:
        load_design(design(folder, 'items = ["a.ruth"]\n[factors]\nbrow = ["on", \n'))
    problem = caught.value.problems[0]
    assert problem.source.endswith("design.toml") and problem.line == 3
    assert "not valid TOML" in problem.message
    with pytest.raises(DesignError) as caught:
        load_design(design(folder, 'items = ["a.ruth"]\n[factors]\nbrow = [on, off]\n'))
    assert (caught.value.problems[0].line, caught.value.problems[0].column) == (3, 9)


def test_coded_timing_needs_facial_actions_in_the_coding(folder: Path) -> None:
    problems = refusal(folder, """items = [{ audio = "mary.wav", coding = "mary.TextGrid" }]
factors = { timing = ["rule", "coded"] }
""")
    assert problems == ["1: item 'mary': its coding holds no facial actions (brow, smile, jog, "
                        "blinks tiers), so `timing = coded` would show none (factor timing, "
                        "line 2)"]


def test_conditions_alike_in_bytes_are_found_per_item() -> None:
    from ruth_engine.stimuli.render import Rendered
    from ruth_engine.stimuli.run import same_stimuli

    def record(item: str, condition: str, sha256: str) -> Rendered:
        return Rendered(item, condition, f"{item}/{condition}.mp4", 1.0, sha256, "key")

    records = [record("a", "brow-on", "1"), record("a", "brow-off", "2"),
               record("b", "brow-on", "3"), record("b", "brow-off", "3"),
               record("c", "brow-on", "2")]  # another item's bytes: not the same stimulus
    assert same_stimuli(records) == (("b", ("brow-on", "brow-off")),)
    assert same_stimuli([]) == ()
