"""The workbench document file (``.ruthwb``): annotations, media and settings (Qt-free).

A readable, versioned JSON file (docs/workbench.md, "The document file"). The annotations
are RUTH markup, one word entry a line, as ``ruth_engine.markup.writer`` writes them: the
times come again from Festival or from aligning the recording. Media paths are stored
relative to the document's folder and given back absolute. Saves are atomic; a file that
cannot be read raises :class:`DocumentFileError` naming the file, the line and what was
expected, and nothing on disk is touched.
"""

from __future__ import annotations

import json
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NoReturn

from ruth_engine.bounds import MAX_TIME_S
from ruth_engine.errors import MarkupError, RuthError
from ruth_engine.fileio import atomic_write_text
from ruth_engine.markup.model import Markup
from ruth_engine.markup.reader import parse_markup
from ruth_engine.markup.writer import format_markup
from ruth_engine.speech.voices import DEFAULT_VOICE, VOICES
from ruth_engine.tiers.errors import TierError
from ruth_engine.tiers.model import Interval, IntervalTier, Point, PointTier, Tier, TierSet
from ruth_engine.tiers.template import available_templates

FORMAT = "ruth-workbench"
VERSION = 2  # 2: the tiers with their times ("tiers"); 1 (markup only) is still read
SUFFIX = ".ruthwb"
FESTIVAL, RECORDING = "festival", "recording"
MODES = (FESTIVAL, RECORDING)
DEFAULT_TEMPLATE = "ruth-coding"
MAX_DOCUMENT_CHARS = 50_000_000
MAX_OFFSET_S = MAX_TIME_S
MAX_PATH_CHARS = 4096
Setting = str | int | float | bool | None


class DocumentFileError(RuthError):
    """A workbench document that cannot be read: the file, the line (1-based, 0 if
    unknown) and what was expected there."""

    def __init__(self, source: str, line: int, message: str) -> None:
        self.source, self.line, self.message = source, line, message
        where = f"{source}:{line}" if line else source
        super().__init__(f"{where}: {message}")


@dataclass(frozen=True)
class Media:
    """Where the speech comes from and what goes with it; paths absolute (or None)."""

    mode: str = FESTIVAL
    voice: str = DEFAULT_VOICE
    recording: Path | None = None
    footage: Path | None = None
    footage_offset_s: float = 0.0  # footage time = media time + offset
    template: str = DEFAULT_TEMPLATE


@dataclass(frozen=True)
class WorkbenchFile:
    markup: Markup
    media: Media = Media()
    settings: dict[str, Setting] = field(default_factory=dict)
    recovery_of: Path | None = None  # only in recovery files: the file being edited
    # The tiers as the coder left them, every time and every tier (foreign ones too);
    # None in a version 1 file (then the times come from the speech again).
    tiers: TierSet | None = None
    coded: bool = False  # the tiers' times are the coder's (recording mode), not Festival's


# -- writing -----------------------------------------------------------------------------

def document_text(doc: WorkbenchFile, path: Path) -> str:
    """The JSON text of ``doc`` saved as ``path`` (media paths relative to its folder)."""
    base = path.resolve().parent
    m = doc.media
    data: dict[str, Any] = {
        "format": FORMAT, "version": VERSION, "mode": m.mode, "voice": m.voice,
        "template": m.template,
        "media": {"recording": _relative(m.recording, base), "footage": _relative(m.footage, base),
                  "footage_offset_s": m.footage_offset_s},
        "settings": dict(sorted(doc.settings.items())),
        "markup": format_markup(doc.markup).rstrip("\n").split("\n"),
    }
    if doc.recovery_of is not None:
        data["recovery_of"] = str(doc.recovery_of.resolve())
    if doc.tiers is not None:
        data["times"] = "coded" if doc.coded else "speech"
    text = json.dumps(data, indent=2, ensure_ascii=False)
    if doc.tiers is not None:  # one item a line: long codings stay readable and quick
        text = text[:-2] + ",\n  \"tiers\": " + _tiers_text(doc.tiers) + "\n}"
    return text + "\n"


def _tiers_text(tiers: TierSet) -> str:
    def dump(value: Any) -> str:
        return json.dumps(value, ensure_ascii=False)
    rows = []
    for t in tiers.tiers:
        kind = "interval" if isinstance(t, IntervalTier) else "point"
        items = ",\n".join("        " + dump([i.start, i.end, i.label] if isinstance(i, Interval)
                                             else [i.time, i.label]) for i in t.items)
        rows.append(f'      {{"name": {dump(t.name)}, "kind": "{kind}", "items": ['
                    + (f"\n{items}\n      ]}}" if items else "]}"))
    return (f'{{"xmin": {dump(tiers.xmin)}, "xmax": {dump(tiers.xmax)}, "tiers": [\n'
            + ",\n".join(rows) + "\n  ]}")


def tiers_json(tiers: TierSet) -> dict[str, Any]:
    """A tier set as JSON values: every time as Python writes the float (read back exactly)."""
    return {"xmin": tiers.xmin, "xmax": tiers.xmax, "tiers": [
        {"name": t.name, "kind": "interval" if isinstance(t, IntervalTier) else "point",
         "items": [[i.start, i.end, i.label] if isinstance(i, Interval) else [i.time, i.label]
                   for i in t.items]} for t in tiers.tiers]}


def save_document(doc: WorkbenchFile, path: str | Path) -> None:
    atomic_write_text(path, document_text(doc, Path(path)))


def _relative(path: Path | None, base: Path) -> str | None:
    if path is None:
        return None
    return os.path.relpath(path.resolve(), base).replace(os.sep, "/")


# -- reading -----------------------------------------------------------------------------

def load_document(path: str | Path) -> WorkbenchFile:
    source = Path(path)
    try:
        text = source.read_text("utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise DocumentFileError(str(source), 0, f"cannot read the file ({exc})") from exc
    return parse_document(text, str(source), source.resolve().parent)


def parse_document(text: str, source: str, base: Path) -> WorkbenchFile:
    """A document from its JSON ``text``; relative media paths are taken from ``base``."""
    data = _json(text, source)
    reader = _Reader(text, source)
    top = reader.table(data, "the document")
    if top.get("format") != FORMAT:
        reader.fail("format", f"expected \"format\": \"{FORMAT}\", found {top.get('format')!r}")
    version = top.get("version")
    if not isinstance(version, int) or isinstance(version, bool) or not 1 <= version <= VERSION:
        reader.fail("version", f"expected \"version\" {VERSION} (this workbench reads up to "
                    f"{VERSION}), found {version!r}")
    media = _media(top, reader, base)
    settings = reader.table(top.get("settings", {}), "settings")
    for key, value in settings.items():
        if not isinstance(value, (str, int, float, bool)) and value is not None:
            reader.fail(key, f"setting {key!r}: expected a string, number, true/false or "
                        f"null, found {type(value).__name__}")
    recovery_of = top.get("recovery_of")
    if isinstance(recovery_of, str) and ("\x00" in recovery_of or len(recovery_of) > MAX_PATH_CHARS):
        reader.fail("recovery_of", "\"recovery_of\": not a file name (a NUL character, or more "
                    f"than {MAX_PATH_CHARS} characters)")
    tiers = _tiers(top["tiers"], reader) if "tiers" in top else None
    times = reader.choice(top, "times", ("coded", "speech"), "speech")
    return WorkbenchFile(_markup(top, reader), media, dict(settings),
                         Path(recovery_of) if isinstance(recovery_of, str) else None,
                         tiers, times == "coded" and tiers is not None)


def _tiers(value: Any, reader: _Reader) -> TierSet:
    table = reader.table(value, "tiers")
    rows = table.get("tiers")
    if not isinstance(rows, list):
        reader.fail("tiers", "'tiers': expected {\"xmin\": ..., \"xmax\": ..., \"tiers\": [...]}")
    made: list[Tier] = []
    for n, row in enumerate(rows, 1):
        row = reader.table(row, f"tier {n}")
        name, kind, items = row.get("name"), row.get("kind"), row.get("items")
        if not isinstance(name, str) or kind not in ("interval", "point") \
                or not isinstance(items, list):
            reader.fail("tiers", f"tier {n}: expected {{\"name\": text, \"kind\": \"interval\" "
                        f"or \"point\", \"items\": [...]}}, found {row!r:.80}")
        try:
            made.append(_tier(name, kind, items))
        except (TypeError, ValueError, TierError) as exc:
            reader.fail("tiers", f"tier {n} ({name!r}): {exc}")
    try:
        return TierSet(_number(table.get("xmin")), _number(table.get("xmax")), tuple(made))
    except (TypeError, ValueError, TierError) as exc:
        reader.fail("tiers", f"'tiers': {exc}")


def _tier(name: str, kind: str, items: list[Any]) -> Tier:
    if kind == "interval":
        for item in items:
            if not (isinstance(item, list) and len(item) == 3 and isinstance(item[2], str)):
                raise ValueError(f"expected [start, end, \"label\"], found {item!r:.60}")
        return IntervalTier(name, tuple(Interval(_number(a), _number(b), c) for a, b, c in items))
    for item in items:
        if not (isinstance(item, list) and len(item) == 2 and isinstance(item[1], str)):
            raise ValueError(f"expected [time, \"label\"], found {item!r:.60}")
    return PointTier(name, tuple(Point(_number(a), b) for a, b in items))


def _number(value: Any) -> float:
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        raise ValueError(f"expected seconds (a number), found {value!r}")
    return float(value)


def _json(text: str, source: str) -> Any:
    """Strict JSON: NaN and Infinity refused, numbers and nesting bounded."""
    if len(text) > MAX_DOCUMENT_CHARS:
        raise DocumentFileError(source, 0, f"the file has {len(text)} characters; a "
                                f"{FORMAT} document has at most {MAX_DOCUMENT_CHARS}")

    def constant(name: str) -> Any:
        raise ValueError(f"{name} is not a number JSON allows")

    try:
        return json.loads(text, parse_constant=constant)
    except json.JSONDecodeError as exc:
        raise DocumentFileError(source, exc.lineno, f"not JSON: {exc.msg} at column "
                                f"{exc.colno}; expected a {FORMAT} document") from exc
    except RecursionError:
        raise DocumentFileError(source, 0, f"the JSON is nested too deeply; expected a {FORMAT} "
                                "document (a few levels)") from None
    except ValueError as exc:  # NaN/Infinity, or a number of 4301+ digits
        raise DocumentFileError(source, 0, f"not a number this workbench reads ({exc}); "
                                f"expected a {FORMAT} document") from None


def _media(top: dict[str, Any], reader: _Reader, base: Path) -> Media:
    mode = reader.choice(top, "mode", MODES, FESTIVAL)
    voice = reader.choice(top, "voice", tuple(sorted(VOICES)), DEFAULT_VOICE)
    template = top.get("template", DEFAULT_TEMPLATE)
    if not isinstance(template, str) or not template:
        reader.fail("template", f"expected a template name, found {template!r}")
    known = available_templates()
    if template not in known:
        reader.fail("template", f"\"template\": {template[:80]!r} is not a corpus template; "
                    f"expected one of {', '.join(known)} (a name, not a path)")
    media = reader.table(top.get("media", {}), "media")
    offset = media.get("footage_offset_s", 0.0)
    if not isinstance(offset, (int, float)) or isinstance(offset, bool) \
            or not -MAX_OFFSET_S <= offset <= MAX_OFFSET_S:
        reader.fail("footage_offset_s", f"expected seconds (a number), found {offset!r}; "
                    f"at most {MAX_OFFSET_S:g} s either way")
    found = Media(mode, voice, reader.path(media, "recording", base),
                  reader.path(media, "footage", base), float(offset), template)
    if found.mode == RECORDING and found.recording is None:
        reader.fail("mode", "mode \"recording\" needs media.recording (the audio file)")
    return found


def _markup(top: dict[str, Any], reader: _Reader) -> Markup:
    lines = top.get("markup")
    if isinstance(lines, str):
        lines = lines.split("\n")
    if not isinstance(lines, list) or not all(isinstance(s, str) for s in lines):
        reader.fail("markup", "expected \"markup\": a list of lines of RUTH markup")
    first = reader.line_of("markup")
    try:
        return parse_markup("\n".join(lines), reader.source)
    except MarkupError as exc:
        problem = exc.problems[0]
        raise DocumentFileError(reader.source, first + problem.line if first else 0,
                                f"markup line {problem.line}: {problem.message}"
                                + (f"; expected {', '.join(problem.expected)}"
                                   if problem.expected else "")) from exc


class _Reader:
    """Type checks that name the line of the key concerned."""

    def __init__(self, text: str, source: str) -> None:
        self.text, self.source = text, source

    def line_of(self, key: str) -> int:
        match = re.search(rf'"{re.escape(key)}"\s*:', self.text)
        return self.text.count("\n", 0, match.start()) + 1 if match else 0

    def fail(self, key: str, message: str) -> NoReturn:
        raise DocumentFileError(self.source, self.line_of(key), message)

    def table(self, value: Any, what: str) -> dict[str, Any]:
        if not isinstance(value, dict):
            self.fail(what, f"{what}: expected a JSON object {{...}}, found {type(value).__name__}")
        return value

    def choice(self, table: dict[str, Any], key: str, allowed: tuple[str, ...],
               default: str) -> str:
        value = table.get(key, default)
        if value not in allowed:
            self.fail(key, f"{key!r}: expected one of {', '.join(allowed)}, found {value!r}")
        return str(value)

    def path(self, table: dict[str, Any], key: str, base: Path) -> Path | None:
        value = table.get(key)
        if value is None:
            return None
        if not isinstance(value, str) or not value:
            self.fail(key, f"{key!r}: expected a file name (relative to the document) or "
                      f"null, found {value!r}")
        if "\x00" in value or len(value) > MAX_PATH_CHARS:
            self.fail(key, f"{key!r}: not a file name (a NUL character, or more than "
                      f"{MAX_PATH_CHARS} characters)")
        return (base / value).resolve()
