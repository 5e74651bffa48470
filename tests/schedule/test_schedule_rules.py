"""Timing rules: the documented defaults, a user file laid over them, and errors that
name the file and the key."""

from __future__ import annotations

import tomllib
from dataclasses import replace
from pathlib import Path

import pytest

from ruth_engine.errors import RulesError
from ruth_engine.schedule.rules import (DEFAULT_RULES_TEXT, BatonRule, BlinkRule, Rules,
                                        UnderlinerRule, default_rules, load_rules,
                                        rules_from_table)

CHANNELS = ("brow", "smile", "jog")


def write(tmp_path: Path, text: str, name: str = "my-rules.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def error(tmp_path: Path, text: str) -> tuple[Path, str]:
    path = write(tmp_path, text)
    with pytest.raises(RulesError) as info:
        load_rules(path)
    return path, str(info.value)


# -- defaults -------------------------------------------------------------------------


def test_default_rules_load_every_channel() -> None:
    rules = default_rules()
    assert set(rules.underliners) == set(rules.batons) == set(CHANNELS)
    assert all(isinstance(r, UnderlinerRule) for r in rules.underliners.values())
    assert all(isinstance(r, BatonRule) for r in rules.batons.values())
    assert isinstance(rules.blink, BlinkRule)


def test_default_rules_are_the_documented_file() -> None:
    table = tomllib.loads(DEFAULT_RULES_TEXT)
    rules = default_rules()
    for channel in CHANNELS:
        for kind, rule in (("underliner", rules.underliners[channel]),
                           ("baton", rules.batons[channel])):
            for key, value in table[channel][kind].items():
                assert getattr(rule, key) == value, f"{channel}.{kind}.{key}"
    for key, value in table["blink"].items():
        assert getattr(rules.blink, key) == value


def test_default_values_are_in_range() -> None:
    rules = default_rules()
    every: list[UnderlinerRule | BatonRule | BlinkRule] = [
        *rules.underliners.values(), *rules.batons.values(), rules.blink]
    for rule in every:
        assert 0.0 < rule.intensity <= 1.0
        assert rule.shape in ("smooth", "linear")
    assert {r.peak for r in rules.batons.values()} <= {"vowel", "vowel_mid"}


def test_load_rules_without_a_file_is_the_default() -> None:
    assert load_rules() == default_rules()
    assert load_rules(None) == default_rules()


def test_numbers_are_floats() -> None:
    assert all(isinstance(v, float) for v in
               (default_rules().blink.intensity, default_rules().underliners["jog"].intensity))


# -- a user file ----------------------------------------------------------------------


def test_overriding_one_value_keeps_the_rest(tmp_path: Path) -> None:
    rules = load_rules(write(tmp_path, "[brow.underliner]\nlead = 0.3\n"))
    default = default_rules()
    brow = replace(default.underliners["brow"], lead=0.3)
    assert rules == Rules({**default.underliners, "brow": brow}, default.batons, default.blink)


def test_an_integer_is_a_number(tmp_path: Path) -> None:
    rules = load_rules(write(tmp_path, "[blink]\nintensity = 1\nopen = 0\n"))
    assert (rules.blink.intensity, rules.blink.open) == (1.0, 0.0)
    assert isinstance(rules.blink.open, float)


def test_overrides_in_several_tables(tmp_path: Path) -> None:
    text = ('[jog.baton]\npeak = "vowel"\n[smile.underliner]\nshape = "linear"\n'
            '[blink]\nclosed = 0.05\n')
    rules = load_rules(write(tmp_path, text))
    default = default_rules()
    assert rules.batons["jog"] == replace(default.batons["jog"], peak="vowel")
    assert rules.underliners["smile"] == replace(default.underliners["smile"], shape="linear")
    assert rules.blink == replace(default.blink, closed=0.05)
    assert rules.batons["brow"] == default.batons["brow"]


def test_dotted_keys_work_too(tmp_path: Path) -> None:
    rules = load_rules(write(tmp_path, "brow.baton.decay = 0.4\n"))
    assert rules.batons["brow"].decay == 0.4


def test_empty_file_is_the_default(tmp_path: Path) -> None:
    assert load_rules(write(tmp_path, "# nothing changed\n")) == default_rules()


def test_range_edges_are_accepted(tmp_path: Path) -> None:
    rules = load_rules(write(tmp_path, "[blink]\nintensity = 0.0\nclose = 5.0\n"))
    assert (rules.blink.intensity, rules.blink.close) == (0.0, 5.0)


def test_a_loaded_file_does_not_change_the_defaults(tmp_path: Path) -> None:
    load_rules(write(tmp_path, "[brow.underliner]\nlead = 0.3\n"))
    assert load_rules() == default_rules()
    assert default_rules().underliners["brow"].lead != 0.3


# -- errors ---------------------------------------------------------------------------


@pytest.mark.parametrize("text,key", [
    ("[nose]\nlength = 2\n", "nose"),
    ("[brow.wiggle]\nintensity = 1\n", "brow.wiggle"),
    ("[brow.underliner]\nspeed = 0.1\n", "brow.underliner.speed"),
    ("[blink]\nlead = 0.1\n", "blink.lead"),
    ("intensity = 0.5\n", "intensity"),
])
def test_unknown_key(tmp_path: Path, text: str, key: str) -> None:
    path, message = error(tmp_path, text)
    assert message.startswith(f"{path}: unknown rule {key!r}; expected one of ")


def test_unknown_key_lists_the_accepted_ones(tmp_path: Path) -> None:
    path, message = error(tmp_path, "[brow.baton]\npeek = 'vowel'\n")
    assert message == (f"{path}: unknown rule 'brow.baton.peek'; expected one of "
                       "intensity, peak, attack, decay, shape")


@pytest.mark.parametrize("text,key,shown", [
    ('[brow.underliner]\nlead = "fast"\n', "brow.underliner.lead", "'fast'"),
    ("[smile.baton]\nattack = true\n", "smile.baton.attack", "True"),
    ("[jog.underliner]\nintensity = [1]\n", "jog.underliner.intensity", "[1]"),
    ("[blink]\nopen = 1979-05-27\n", "blink.open", "datetime.date(1979, 5, 27)"),
    ("[blink]\nshape = 1\n", "blink.shape", "1"),
])
def test_wrong_type(tmp_path: Path, text: str, key: str, shown: str) -> None:
    path, message = error(tmp_path, text)
    assert message.startswith(f"{path}: {key} = {shown}; expected ")


@pytest.mark.parametrize("text,key,value,high", [
    ("[brow.baton]\nintensity = 1.5\n", "brow.baton.intensity", "1.5", "1"),
    ("[brow.baton]\nintensity = -0.1\n", "brow.baton.intensity", "-0.1", "1"),
    ("[jog.underliner]\nlead = -0.05\n", "jog.underliner.lead", "-0.05", "5"),
    ("[jog.underliner]\nlag = 6\n", "jog.underliner.lag", "6.0", "5"),
    ("[blink]\nclose = inf\n", "blink.close", "inf", "5"),
    ("[blink]\nclose = nan\n", "blink.close", "nan", "5"),
])
def test_out_of_range(tmp_path: Path, text: str, key: str, value: str, high: str) -> None:
    path, message = error(tmp_path, text)
    assert message == f"{path}: {key} = {value}; expected a number from 0 to {high}"


@pytest.mark.parametrize("text,key,value,choices", [
    ('[brow.baton]\nshape = "cubic"\n', "brow.baton.shape", "'cubic'", "smooth, linear"),
    ('[jog.baton]\npeak = "onset"\n', "jog.baton.peak", "'onset'", "vowel, vowel_mid"),
    ('[blink]\nshape = "Smooth"\n', "blink.shape", "'Smooth'", "smooth, linear"),
])
def test_bad_choice(tmp_path: Path, text: str, key: str, value: str, choices: str) -> None:
    path, message = error(tmp_path, text)
    assert message == f"{path}: {key} = {value}; expected one of {choices}"


@pytest.mark.parametrize("text,key", [
    ("brow = 3\n", "brow"),
    ("blink = 'fast'\n", "blink"),
    ("[brow]\nunderliner = 0.5\n", "brow.underliner"),
    ("smile.baton = [1, 2]\n", "smile.baton"),
])
def test_value_where_a_table_belongs(tmp_path: Path, text: str, key: str) -> None:
    path, message = error(tmp_path, text)
    assert message == f"{path}: {key!r} must be a table"


def test_table_where_a_value_belongs(tmp_path: Path) -> None:
    path, message = error(tmp_path, "[brow.underliner.lead]\nvalue = 0.1\n")
    assert message == f"{path}: brow.underliner.lead = {{'value': 0.1}}; expected a number"


@pytest.mark.parametrize("text", ["[brow.underliner\nlead = 0.1\n", "lead = \n",
                                  "[blink]\nclose = 0.1\nclose = 0.2\n", "= 3\n"])
def test_invalid_toml(tmp_path: Path, text: str) -> None:
    path, message = error(tmp_path, text)
    assert message.startswith(f"{path}: not valid TOML: ")
    assert "line" in message  # tomllib says where


def test_invalid_toml_says_where(tmp_path: Path) -> None:
    path, message = error(tmp_path, "[blink]\nclose = 0.1\nopen = ?\n")
    assert message.startswith(f"{path}: not valid TOML: ")
    assert "line 3" in message


def test_missing_file(tmp_path: Path) -> None:
    path = tmp_path / "absent.toml"
    with pytest.raises(RulesError) as info:
        load_rules(path)
    assert str(info.value).startswith(f"{path}: cannot read the rules file (")


def test_not_utf8(tmp_path: Path) -> None:
    path = tmp_path / "latin1.toml"
    path.write_bytes(b"# \xe9\n")
    with pytest.raises(RulesError) as info:
        load_rules(path)
    assert str(info.value).startswith(f"{path}: cannot read the rules file (")


def test_rules_from_table_names_its_source() -> None:
    table = tomllib.loads(DEFAULT_RULES_TEXT)
    table["smile"]["baton"]["decay"] = 9.0
    with pytest.raises(RulesError, match=r"^table\.toml: smile\.baton\.decay = 9\.0; "):
        rules_from_table(table, "table.toml")


def test_rules_from_table_with_a_value_left_out() -> None:
    table = tomllib.loads(DEFAULT_RULES_TEXT)
    del table["blink"]["open"]
    with pytest.raises(RulesError, match=r"^<rules>: blink\.open = None; expected a number$"):
        rules_from_table(table)
