"""Schedule <-> JSON (docs/schedule-format.md). ``load(save(s)) == s`` for every schedule."""

from __future__ import annotations

import json
import math
from dataclasses import MISSING, asdict, fields
from pathlib import Path
from typing import Any

from ruth_engine.errors import ScheduleError
from ruth_engine.fileio import atomic_write_text
from ruth_engine.schedule.model import (FORMAT, VERSION, Action, CodedAction, Phone, Phrase,
                                        Schedule, Syllable, Tone, Viseme, Word)

_LISTS: dict[str, type[Any]] = {
    "words": Word, "syllables": Syllable, "phones": Phone, "tones": Tone,
    "phrases": Phrase, "visemes": Viseme, "actions": Action,
}
# Optional lists: written only when not empty, read as empty when absent.
CODED = "coded_actions"


def schedule_to_json(schedule: Schedule) -> str:
    """The schedule as JSON text, one list item per line."""
    head = {"format": FORMAT, "version": VERSION, "audio": schedule.audio,
            "duration": schedule.duration, "voice": schedule.voice}
    parts = [f"  {json.dumps(k)}: {json.dumps(v)}" for k, v in head.items()]
    for name in _LISTS:
        items = [_item_json(item) for item in getattr(schedule, name)]
        body = ",\n".join(f"    {i}" for i in items)
        parts.append(f"  {json.dumps(name)}: [\n{body}\n  ]" if items else f'  "{name}": []')
    if schedule.coded:
        body = ",\n".join(f"    {_item_json(item)}" for item in schedule.coded)
        parts.append(f"  {json.dumps(CODED)}: [\n{body}\n  ]")
    return "{\n" + ",\n".join(parts) + "\n}\n"


def _item_json(item: Any) -> str:
    data = asdict(item)
    if isinstance(item, Word):
        data["attrs"] = {name: value for name, value in item.attrs}
    return json.dumps(data, ensure_ascii=False)


def save_schedule(schedule: Schedule, path: str | Path) -> None:
    atomic_write_text(path, schedule_to_json(schedule))


def load_schedule(path: str | Path) -> Schedule:
    try:
        text = Path(path).read_text("utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ScheduleError(f"{path}: cannot read the schedule ({exc})") from exc
    return schedule_from_json(text, str(path))


def schedule_from_json(text: str, source: str = "<string>") -> Schedule:
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ScheduleError(f"{source}:{exc.lineno}:{exc.colno}: not valid JSON: {exc.msg}") from exc
    except RecursionError:
        raise ScheduleError(f"{source}: the JSON is nested too deeply for a schedule") from None
    except ValueError as exc:  # a number of 4301+ digits
        raise ScheduleError(f"{source}: not a number a schedule can hold ({exc})") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise ScheduleError(f"{source}: not a RUTH schedule (expected \"format\": \"{FORMAT}\")")
    if data.get("version") != VERSION or isinstance(data.get("version"), bool):
        raise ScheduleError(f"{source}: schedule version {data.get('version')!r} is not "
                            f"supported; expected {VERSION}")
    try:
        lists = {name: tuple(_item(cls, raw, name, i, source)
                             for i, raw in enumerate(_typed(data[name], (list,), name, source)))
                 for name, cls in _LISTS.items()}
        coded = tuple(_item(CodedAction, raw, CODED, i, source)
                      for i, raw in enumerate(_typed(data.get(CODED, []), (list,), CODED,
                                                     source)))
        schedule = Schedule(audio=_typed(data["audio"], (str,), "audio", source),
                            duration=_finite(data["duration"], "duration", source),
                            voice=_typed(data.get("voice"), (str, type(None)), "voice", source),
                            coded=coded, **lists)
    except KeyError as exc:
        raise ScheduleError(f"{source}: the schedule has no {exc.args[0]!r}") from exc
    _check_word_indices(schedule, source)
    return schedule


_WORD_FIELDS = {"syllables": ("word",), "phones": ("word",), "tones": ("word",),
                "phrases": ("first_word", "last_word"), "actions": ("first_word", "last_word")}


def _check_word_indices(schedule: Schedule, source: str) -> None:
    """Every ``word`` field must index ``words`` (null only where the format allows it)."""
    n = len(schedule.words)
    for name, keys in _WORD_FIELDS.items():
        for i, item in enumerate(getattr(schedule, name)):
            for key in keys:
                value = getattr(item, key)
                if value is not None and not 0 <= value < n:
                    raise ScheduleError(f"{source}: {name}[{i}].{key} = {value} is not the "
                                        f"index of a word (the schedule has {n} words)")


_TYPES: dict[str, tuple[type, ...]] = {
    "float": (int, float), "int": (int,), "str": (str,),
    "str | None": (str, type(None)), "int | None": (int, type(None)),
    "float | None": (int, float, type(None)),
}


def _field(value: Any, kind: str, field: str, source: str) -> Any:
    if kind == "float" or (kind == "float | None" and value is not None):
        return _finite(value, field, source)
    return _typed(value, _TYPES[kind], field, source)


def _item(cls: type[Any], raw: Any, name: str, index: int, source: str) -> Any:
    where = f"{source}: {name}[{index}]"
    if not isinstance(raw, dict):
        raise ScheduleError(f"{where}: expected an object")
    names = [f.name for f in fields(cls)]
    required = [f.name for f in fields(cls) if f.default is MISSING]
    missing = [n for n in required if n not in raw]
    unknown = [k for k in raw if k not in names]
    if missing or unknown:
        raise ScheduleError(f"{where}: missing {missing}, unknown {unknown}; expected {names}")
    values = dict(raw)
    for f in fields(cls):
        if f.name in values and str(f.type) in _TYPES:
            field = f"{name}[{index}].{f.name}"
            values[f.name] = _field(values[f.name], str(f.type), field, source)
    if cls is Word:
        values["attrs"] = _attrs(values["attrs"], where)
    return cls(**values)


def _attrs(attrs: Any, where: str) -> tuple[tuple[str, str | None], ...]:
    if not isinstance(attrs, dict) or not all(v is None or isinstance(v, str)
                                              for v in attrs.values()):
        raise ScheduleError(f"{where}: attrs must be an object of strings or nulls")
    return tuple((str(k), v) for k, v in attrs.items())


def _finite(value: Any, name: str, source: str) -> float:
    """A finite float: JSON allows integers too large for one, and Python's reader NaN."""
    try:
        number = float(_typed(value, (int, float), name, source))
    except OverflowError:
        number = math.inf
    if not math.isfinite(number):
        raise ScheduleError(f"{source}: {name} is not a finite number")
    return number


def _typed(value: Any, kind: tuple[type, ...], name: str, source: str) -> Any:
    if isinstance(value, bool) or not isinstance(value, kind):
        raise ScheduleError(f"{source}: {name} = {value!r} has the wrong type")
    return value
