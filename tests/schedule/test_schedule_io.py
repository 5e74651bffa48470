"""Schedule <-> JSON: round trips (Figure 6 from Festival, and Hypothesis over any
schedule), the golden Figure 6 schedule, errors that name the file and the field, and
atomic saving.

Set UPDATE_GOLDEN=1 to rewrite the golden schedule; on a mismatch the actual schedule is
written beside it (``.actual.json``) for diffing.
"""

from __future__ import annotations

import io
import json
import os
import shutil
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ruth_engine.errors import ScheduleError
from ruth_engine.markup.reader import read_markup
from ruth_engine.schedule.derive import derive_schedule
from ruth_engine.schedule.io import load_schedule, save_schedule, schedule_from_json, schedule_to_json
from ruth_engine.schedule.model import (Action, Phone, Phrase, Schedule, Syllable, Tone, Viseme,
                                        Word)

ROOT = Path(__file__).parents[2]
FIGURE6 = ROOT / "examples" / "figure6.ruth"
GOLDEN = Path(__file__).parents[1] / "golden" / "schedule"
GOLDEN_FILE = GOLDEN / "figure6.kal.schedule.json"
ACTUAL_FILE = GOLDEN / "figure6.kal.schedule.actual.json"
TIME_TOLERANCE = 1e-6

needs_festival = pytest.mark.skipif(shutil.which("festival") is None,
                                    reason="Festival is not installed (`make setup` installs it)")


def figure6_schedule() -> Schedule:
    from ruth_engine.speech.synthesize import synthesize

    markup = read_markup(FIGURE6)
    speech = synthesize(markup, "kal")
    return derive_schedule(markup, speech.utterance, "speech.wav", voice=speech.voice)


def small_schedule() -> Schedule:
    """One of every item, by hand: the base that the error tests break."""
    return Schedule(
        audio="speech.wav", duration=1.5,
        words=(Word("hi", 0.2, 0.6, (("accent", "H*"), ("tone", "L-L%"), ("blink", None))),),
        syllables=(Syllable(0, 0.2, 0.6, 1, "H*", 0.45),),
        phones=(Phone("pau", 0.0, 0.2, None), Phone("hh", 0.2, 0.3, 0), Phone("ay", 0.3, 0.6, 0)),
        tones=(Tone("H*", 0.45, 0), Tone("L-L%", 0.6, 0)),
        phrases=(Phrase(0.2, 0.6, 0, 0, "H"),),
        visemes=(Viseme("sil", "pau", 0.0, 0.2), Viseme("aa", "hh", 0.2, 0.3),
                 Viseme("aa", "ay", 0.3, 0.45), Viseme("ih", "ay", 0.45, 0.6)),
        actions=(Action("blink", "blink", "blink", 0.53, 0.6, 0.63, 0.8, 1.0, 0, 0),),
        voice="kal",
    )


def small_data() -> dict[str, Any]:
    data: dict[str, Any] = json.loads(schedule_to_json(small_schedule()))
    return data


# -- round trips ----------------------------------------------------------------------


def test_small_schedule_round_trips_through_a_file(tmp_path: Path) -> None:
    path = tmp_path / "s.json"
    save_schedule(small_schedule(), path)
    assert load_schedule(path) == small_schedule()


def test_json_holds_the_documented_fields() -> None:
    data = small_data()
    assert (data["format"], data["version"], data["audio"], data["duration"]) \
        == ("ruth-schedule", 1, "speech.wav", 1.5)
    assert data["words"][0] == {"text": "hi", "start": 0.2, "end": 0.6,
                                "attrs": {"accent": "H*", "tone": "L-L%", "blink": None}}
    assert data["syllables"][0]["accent"] == "H*" and data["phones"][0]["word"] is None
    assert set(data["actions"][0]) >= {"channel", "label", "kind", "start", "peak_start",
                                       "peak_end", "end", "intensity"}


def test_missing_shape_takes_its_default() -> None:
    data = small_data()
    del data["actions"][0]["shape"]
    assert schedule_from_json(json.dumps(data)) == small_schedule()


def test_integer_times_load_as_floats() -> None:
    data = small_data()
    data["duration"] = 2
    data["words"][0]["start"] = 0
    schedule = schedule_from_json(json.dumps(data))
    assert isinstance(schedule.duration, float) and isinstance(schedule.words[0].start, float)


@pytest.mark.festival
@needs_festival
def test_figure6_round_trips(tmp_path: Path) -> None:
    schedule = figure6_schedule()
    path = tmp_path / "schedule.json"
    save_schedule(schedule, path)
    assert load_schedule(path) == schedule
    assert schedule_from_json(schedule_to_json(schedule)) == schedule


_text = st.text()
_finite = st.one_of(st.floats(allow_nan=False, allow_infinity=False),
                    st.sampled_from([0.0, -0.0, 1e-300, 5e-324, 1e300, 1.7976931348623157e308]))
_maybe_text = st.none() | _text
_attrs = st.dictionaries(_text, _maybe_text, max_size=5).map(lambda d: tuple(d.items()))


@st.composite
def schedules(draw: st.DrawFn) -> Schedule:
    """Any schedule whose word fields index its words (loading checks that)."""
    words = draw(st.lists(st.builds(Word, _text, _finite, _finite, _attrs), min_size=1,
                          max_size=4).map(tuple))
    index = st.integers(min_value=0, max_value=len(words) - 1)
    return Schedule(
        audio=draw(_text),
        duration=draw(_finite),
        words=words,
        syllables=draw(st.lists(st.builds(Syllable, index, _finite, _finite, st.integers(0, 1),
                                          _maybe_text, _finite), max_size=4).map(tuple)),
        phones=draw(st.lists(st.builds(Phone, _text, _finite, _finite, st.none() | index),
                             max_size=4).map(tuple)),
        tones=draw(st.lists(st.builds(Tone, _text, _finite, index), max_size=3).map(tuple)),
        phrases=draw(st.lists(st.builds(Phrase, _finite, _finite, index, index, _text),
                              max_size=3).map(tuple)),
        visemes=draw(st.lists(st.builds(Viseme, _text, _text, _finite, _finite),
                              max_size=4).map(tuple)),
        actions=draw(st.lists(st.builds(Action, _text, _text, _text, _finite, _finite, _finite,
                                        _finite, _finite, index, index, _text),
                              max_size=3).map(tuple)),
        voice=draw(_maybe_text),
    )


@settings(max_examples=100, deadline=None)
@given(schedules())
def test_any_schedule_round_trips_through_json(schedule: Schedule) -> None:
    assert schedule_from_json(schedule_to_json(schedule)) == schedule


@settings(max_examples=50, deadline=None)
@given(schedules())
def test_any_schedule_round_trips_through_a_file(tmp_path_factory: pytest.TempPathFactory,
                                                 schedule: Schedule) -> None:
    path = tmp_path_factory.mktemp("rt") / "s.json"
    save_schedule(schedule, path)
    assert load_schedule(path) == schedule


# -- golden ---------------------------------------------------------------------------


def differences(expected: Any, actual: Any, where: str = "") -> list[str]:
    """Where two JSON values differ; numbers (not bools) within TIME_TOLERANCE agree."""
    if isinstance(expected, dict) and isinstance(actual, dict):
        if list(expected) != list(actual):
            return [f"{where}: keys {list(expected)} != {list(actual)}"]
        return [d for k in expected for d in differences(expected[k], actual[k], f"{where}.{k}")]
    if isinstance(expected, list) and isinstance(actual, list):
        if len(expected) != len(actual):
            return [f"{where}: {len(expected)} items != {len(actual)}"]
        return [d for i, (e, a) in enumerate(zip(expected, actual))
                for d in differences(e, a, f"{where}[{i}]")]
    numbers = (int, float)
    if (isinstance(expected, numbers) and isinstance(actual, numbers)
            and not isinstance(expected, bool) and not isinstance(actual, bool)):
        return [] if abs(expected - actual) <= TIME_TOLERANCE else [f"{where}: {expected} != {actual}"]
    return [] if expected == actual and type(expected) is type(actual) \
        else [f"{where}: {expected!r} != {actual!r}"]


@pytest.mark.festival
@needs_festival
def test_figure6_matches_the_golden_schedule() -> None:
    actual_text = schedule_to_json(figure6_schedule())
    if os.environ.get("UPDATE_GOLDEN") == "1":
        GOLDEN_FILE.write_text(actual_text, encoding="utf-8")
    expected = json.loads(GOLDEN_FILE.read_text(encoding="utf-8"))
    found = differences(expected, json.loads(actual_text))
    if found:
        ACTUAL_FILE.write_text(actual_text, encoding="utf-8")
    else:
        ACTUAL_FILE.unlink(missing_ok=True)
    assert not found, f"schedule differs from {GOLDEN_FILE.name} (see {ACTUAL_FILE}):\n" \
        + "\n".join(found[:20])


def test_golden_schedule_loads() -> None:
    schedule = load_schedule(GOLDEN_FILE)
    assert (schedule.voice, schedule.audio) == ("kal", "speech.wav")
    assert [(p.first_word, p.last_word, p.register) for p in schedule.phrases] \
        == [(0, 1, "HL"), (2, 5, "HL-H"), (6, 7, "L")]
    assert sorted(a.label for a in schedule.actions) == ["1+2", "D*", "TR", "U*"]


def test_differences_sees_a_change() -> None:
    data = small_data()
    changed = json.loads(json.dumps(data))
    changed["words"][0]["start"] += 2 * TIME_TOLERANCE
    changed["phones"][1]["phone"] = "h"
    assert differences(data, data) == []
    assert differences(data, changed) == [".words[0].start: 0.2 != 0.200002",
                                          ".phones[1].phone: 'hh' != 'h'"]


# -- errors ---------------------------------------------------------------------------


def load_text(tmp_path: Path, text: str) -> tuple[Path, str]:
    path = tmp_path / "broken.schedule.json"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(ScheduleError) as info:
        load_schedule(path)
    return path, str(info.value)


def load_data(tmp_path: Path, data: Any) -> tuple[Path, str]:
    return load_text(tmp_path, json.dumps(data))


def test_malformed_json(tmp_path: Path) -> None:
    text = schedule_to_json(small_schedule()).replace('"audio": "speech.wav",', '"audio": ,')
    path, message = load_text(tmp_path, text)
    assert message.startswith(f"{path}:4:12: ")
    assert "not valid JSON: Expecting value" in message


def test_empty_file(tmp_path: Path) -> None:
    path, message = load_text(tmp_path, "")
    assert message == f"{path}:1:1: not valid JSON: Expecting value"


def test_unreadable_file(tmp_path: Path) -> None:
    path = tmp_path / "none.json"
    with pytest.raises(ScheduleError, match="cannot read the schedule") as info:
        load_schedule(path)
    assert str(info.value).startswith(f"{path}: ")


def test_not_utf8(tmp_path: Path) -> None:
    path = tmp_path / "latin1.json"
    path.write_bytes(b'{"audio": "\xe9"}')
    with pytest.raises(ScheduleError, match="cannot read the schedule") as info:
        load_schedule(path)
    assert str(path) in str(info.value)


@pytest.mark.parametrize("data", [[], "ruth-schedule", {"version": 1},
                                  {**small_data(), "format": "ruth-schedul"}])
def test_wrong_format(tmp_path: Path, data: Any) -> None:
    path, message = load_data(tmp_path, data)
    assert message == f'{path}: not a RUTH schedule (expected "format": "ruth-schedule")'


@pytest.mark.parametrize("version", [2, 0, "1", None, True])
def test_wrong_version(tmp_path: Path, version: Any) -> None:
    data = small_data()
    data["version"] = version
    path, message = load_data(tmp_path, data)
    assert message == f"{path}: schedule version {version!r} is not supported; expected 1"


def test_missing_version(tmp_path: Path) -> None:
    data = small_data()
    del data["version"]
    path, message = load_data(tmp_path, data)
    assert message == f"{path}: schedule version None is not supported; expected 1"


@pytest.mark.parametrize("field", ["audio", "duration", "words", "syllables", "phones", "tones",
                                   "phrases", "visemes", "actions"])
def test_missing_top_level_field(tmp_path: Path, field: str) -> None:
    data = small_data()
    del data[field]
    path, message = load_data(tmp_path, data)
    assert message == f"{path}: the schedule has no {field!r}"


@pytest.mark.parametrize("items,field", [("words", "start"), ("words", "attrs"),
                                         ("syllables", "vowel_mid"), ("phones", "word"),
                                         ("tones", "label"), ("phrases", "register"),
                                         ("visemes", "viseme"), ("actions", "peak_end")])
def test_missing_item_field(tmp_path: Path, items: str, field: str) -> None:
    data = small_data()
    del data[items][0][field]
    path, message = load_data(tmp_path, data)
    assert message.startswith(f"{path}: {items}[0]: missing [{field!r}], unknown []; expected [")


def test_unknown_item_field(tmp_path: Path) -> None:
    data = small_data()
    data["phones"][2]["stress"] = 1
    path, message = load_data(tmp_path, data)
    assert message.startswith(f"{path}: phones[2]: missing [], unknown ['stress']")


@pytest.mark.parametrize("items,index,field,value", [
    ("words", 0, "start", "0.2"),
    ("words", 0, "text", 3),
    ("syllables", 0, "stress", 1.0),
    ("syllables", 0, "stress", True),
    ("syllables", 0, "accent", 1),
    ("phones", 1, "word", "0"),
    ("phones", 2, "end", None),
    ("tones", 1, "time", [0.6]),
    ("phrases", 0, "first_word", 0.0),
    ("visemes", 3, "start", {}),
    ("actions", 0, "intensity", False),
])
def test_wrong_item_type(tmp_path: Path, items: str, index: int, field: str, value: Any) -> None:
    data = small_data()
    data[items][index][field] = value
    path, message = load_data(tmp_path, data)
    assert message == f"{path}: {items}[{index}].{field} = {value!r} has the wrong type"


@pytest.mark.parametrize("field,value", [("audio", 1), ("audio", None), ("duration", "1.5"),
                                         ("duration", None), ("duration", True),
                                         ("voice", 5), ("voice", ["kal"]),
                                         ("words", 5), ("phones", None), ("actions", {})])
def test_wrong_top_level_type(tmp_path: Path, field: str, value: Any) -> None:
    data = small_data()
    data[field] = value
    path, message = load_data(tmp_path, data)
    assert message == f"{path}: {field} = {value!r} has the wrong type"


@pytest.mark.parametrize("value", [3, "x", None, ["hi"]])
def test_item_not_an_object(tmp_path: Path, value: Any) -> None:
    data = small_data()
    data["tones"][1] = value
    path, message = load_data(tmp_path, data)
    assert message == f"{path}: tones[1]: expected an object"


@pytest.mark.parametrize("attrs", [["accent", "H*"], {"accent": 1}, {"accent": ["H*"]}])
def test_wrong_attrs(tmp_path: Path, attrs: Any) -> None:
    data = small_data()
    data["words"][0]["attrs"] = attrs
    path, message = load_data(tmp_path, data)
    assert message == f"{path}: words[0]: attrs must be an object of strings or nulls"


@pytest.mark.parametrize("literal", ["NaN", "Infinity", "-Infinity", "1" + "0" * 400])
def test_non_finite_number(tmp_path: Path, literal: str) -> None:
    text = schedule_to_json(small_schedule()).replace('"duration": 1.5', f'"duration": {literal}')
    path, message = load_text(tmp_path, text)
    assert message == f"{path}: duration is not a finite number"
    text = schedule_to_json(small_schedule()).replace('"vowel_mid": 0.45', f'"vowel_mid": {literal}')
    path, message = load_text(tmp_path, text)
    assert message == f"{path}: syllables[0].vowel_mid is not a finite number"


def test_error_without_a_file_names_the_source() -> None:
    with pytest.raises(ScheduleError, match=r"^mine\.json: the schedule has no 'audio'$"):
        data = small_data()
        del data["audio"]
        schedule_from_json(json.dumps(data), "mine.json")
    with pytest.raises(ScheduleError, match=r"^<string>:1:1: not valid JSON"):
        schedule_from_json("?")


# -- atomic save ----------------------------------------------------------------------


def leftovers(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def test_failed_fsync_leaves_nothing(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    def broken_fsync(fd: int) -> None:
        raise OSError(28, "No space left on device")

    monkeypatch.setattr("ruth_engine.fileio.os.fsync", broken_fsync)
    with pytest.raises(OSError, match="No space left"):
        save_schedule(small_schedule(), tmp_path / "schedule.json")
    assert leftovers(tmp_path) == []


class _HalfWriter(io.FileIO):
    """Writes half of what it is given, then fails, as a full disk would."""

    def write(self, data: Any) -> int:
        super().write(bytes(data)[: len(data) // 2])
        super().flush()
        raise OSError(28, "No space left on device")


def test_failure_mid_write_leaves_nothing(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    seen: list[str] = []
    real_fdopen = os.fdopen

    def half_fdopen(fd: int, mode: str = "r", *args: Any, **kwargs: Any) -> Any:
        seen.extend(leftovers(tmp_path))  # the .part file exists while it is written
        if "w" in mode:
            return _HalfWriter(fd, "w")
        return real_fdopen(fd, mode, *args, **kwargs)

    monkeypatch.setattr("ruth_engine.fileio.os.fdopen", half_fdopen)
    with pytest.raises(OSError, match="No space left"):
        save_schedule(small_schedule(), tmp_path / "schedule.json")
    assert len(seen) == 1 and seen[0].endswith(".part")
    assert leftovers(tmp_path) == []


def test_failed_save_keeps_the_old_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "schedule.json"
    save_schedule(small_schedule(), path)
    before = path.read_bytes()

    def broken_replace(src: str, dst: str) -> None:
        raise OSError(5, "Input/output error")

    monkeypatch.setattr("ruth_engine.fileio.os.replace", broken_replace)
    with pytest.raises(OSError, match="Input/output error"):
        save_schedule(Schedule("other.wav", 9.0, (), (), (), (), (), (), ()), path)
    assert path.read_bytes() == before
    assert leftovers(tmp_path) == ["schedule.json"]


def test_interrupt_mid_write_leaves_nothing(tmp_path: Path,
                                           monkeypatch: pytest.MonkeyPatch) -> None:
    def interrupted(fd: int) -> None:
        raise KeyboardInterrupt

    monkeypatch.setattr("ruth_engine.fileio.os.fsync", interrupted)
    with pytest.raises(KeyboardInterrupt):
        save_schedule(small_schedule(), tmp_path / "schedule.json")
    assert leftovers(tmp_path) == []


def test_word_index_out_of_range_is_refused() -> None:
    from ruth_engine.errors import ScheduleError as _ScheduleError
    from ruth_engine.schedule.io import schedule_from_json as _from_json

    text = ('{"format": "ruth-schedule", "version": 1, "audio": "a.wav", "duration": 1.0, '
            '"words": [{"text": "far", "start": 0.0, "end": 0.5, "attrs": {}}], '
            '"syllables": [], "phones": [{"phone": "f", "start": 0.0, "end": 0.1, "word": 3}], '
            '"tones": [], "phrases": [], "visemes": [], "actions": []}')
    with pytest.raises(_ScheduleError, match=r"x.json: phones\[0\].word = 3 is not the index "
                                             r"of a word \(the schedule has 1 words\)"):
        _from_json(text, "x.json")
