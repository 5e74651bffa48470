"""``ruth stimuli DESIGN.toml -o DIR``: every item in every condition, a manifest, lists.

The design is read and checked whole before anything renders. Stimuli already finished
(state file present, fingerprint and checksum matching) are kept; the rest run as one
task per item (ruth_engine.executor: local processes or a Dask cluster). Then
DIR/manifest.csv lists every finished stimulus (an mp4 video, or a web page's folder)
once, and, when every stimulus exists, DIR/lists/list-NN.csv holds the Latin-square
presentation lists.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from functools import partial
from pathlib import Path

from ruth_engine import __version__
from ruth_engine.executor import run_tasks
from ruth_engine.fileio import atomic_write_text
from ruth_engine.stimuli.design import FACTOR_LEVELS, Condition, Design, Item
from ruth_engine.stimuli.latin import latin_square_lists
from ruth_engine.stimuli.load import load_design
from ruth_engine.stimuli.render import (
    ItemTask, Job, Rendered, render_item, sha256_of, state_path, stimuli_worker_check)

FORMAT_VERSION = 1
MANIFEST = "manifest.csv"
LISTS = "lists"
REPORT = "stimuli-report.json"
MANIFEST_COLUMNS = ("item", "condition", "file", "duration_s", "sha256")

Progress = Callable[[int, int], None]


@dataclass(frozen=True)
class StimuliOutcome:
    design: Design
    rendered: int  # videos made by this run
    skipped: int  # finished before, inputs unchanged
    failures: tuple[tuple[str, str], ...]  # (item, what went wrong)
    lists: int  # list files written (0 when videos are missing)
    same: tuple[tuple[str, tuple[str, ...]], ...] = ()  # (item, conditions alike in bytes)


def run_stimuli(design_path: Path, out: Path, jobs: int = 0, cluster: str | None = None,
                progress: Progress | None = None) -> StimuliOutcome:
    design = load_design(design_path)  # refuses a bad design before anything renders
    web = any(c.level("output") == "web" for c in design.conditions)
    if web:  # three.js missing here: refused before anything renders
        from ruth_engine.export.web import three_dir

        three_dir()
    out = out.resolve()
    out.mkdir(parents=True, exist_ok=True)
    conditions = design.conditions
    finished: dict[str, Rendered] = {}
    tasks: list[ItemTask] = []
    for item in design.items:
        todo = []
        for condition in conditions:
            file = condition.file(item.name)
            key = fingerprint(design, item, condition)
            kept = _finished(out, file, key)
            if kept is not None:
                finished[file] = kept
            else:
                todo.append(Job(condition, file, key))
        if todo:
            tasks.append(ItemTask(item, out, tuple(todo), design.size, design.fps))
    skipped = len(finished)
    synthesised = any(not item.is_recording for item in design.items)
    inputs = tuple(sorted({str(p.parent) for item in design.items for p in item.inputs}))
    check = partial(stimuli_worker_check, design.voices if synthesised else (),
                    (*inputs, str(out)), web)
    failures = []
    for end in run_tasks(render_item, tasks, jobs, cluster, check, progress):
        if end.result is None:
            failures.append((end.task.item.name, end.error))
            continue
        finished.update((r.file, r) for r in end.result.rendered)
        if end.result.error:
            failures.append((end.result.item, end.result.error))
    write_manifest(out, design, finished)
    complete = len(finished) == len(design.items) * len(conditions)
    n_lists = write_lists(out, design, finished) if complete and design.lists else 0
    failures.sort()
    same = same_stimuli(finished[c.file(i.name)] for i in design.items for c in conditions
                        if c.file(i.name) in finished)
    atomic_write_text(out / REPORT, json.dumps({
        "design": str(design.path), "videos": len(design.items) * len(conditions),
        "finished": len(finished), "rendered": len(finished) - skipped, "skipped": skipped,
        "failures": [{"item": i, "message": m} for i, m in failures],
        "same": [{"item": i, "conditions": list(c)} for i, c in same]}, indent=1) + "\n")
    return StimuliOutcome(design, len(finished) - skipped, skipped, tuple(failures), n_lists,
                          same)


def same_stimuli(records: Iterable[Rendered]) -> tuple[tuple[str, tuple[str, ...]], ...]:
    """Each item's conditions whose stimuli are the same bytes: a factor that changes
    nothing for that item (``brow = ["on", "off"]`` on an item with no brow actions, say),
    which a perception study should know before it shows them as different."""
    groups: dict[tuple[str, str], list[str]] = {}
    for record in records:
        groups.setdefault((record.item, record.sha256), []).append(record.condition)
    return tuple((item, tuple(names)) for (item, _), names in groups.items()
                 if len(names) > 1)


def fingerprint(design: Design, item: Item, condition: Condition) -> str:
    """What one video depends on: the item's bytes, every level, the size and rate."""
    digest = hashlib.sha256(f"ruth-stimuli v{FORMAT_VERSION} ruth {__version__} "
                            f"{design.size} {design.fps}".encode())
    for factor in FACTOR_LEVELS:
        digest.update(f" {factor}={condition.level(factor)}".encode())
    for path in item.inputs:
        digest.update(f" {path.name} ".encode())
        digest.update(sha256_of(path).encode())
    if condition.level("output") == "web":  # the page's own files and three.js go in it
        from ruth_engine.export.web import PAGE_DIR, three_dir

        for path in (PAGE_DIR, three_dir() / "package.json"):
            digest.update(f" {path.name} {sha256_of(path)}".encode())
    return digest.hexdigest()


def _finished(out: Path, file: str, key: str) -> Rendered | None:
    """The stimulus's record if it is finished with these inputs and its bytes are intact."""
    try:
        record = Rendered(**json.loads(state_path(out, file).read_text("utf-8")))
    except (OSError, ValueError, TypeError):
        return None
    if record.key != key or record.file != file or not (out / file).exists():
        return None
    return record if sha256_of(out / file) == record.sha256 else None


def write_manifest(out: Path, design: Design, finished: dict[str, Rendered]) -> None:
    """DIR/manifest.csv: one row per finished stimulus, in design order."""
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow([*MANIFEST_COLUMNS, *(f.name for f in design.factors)])
    for item in design.items:
        for condition in design.conditions:
            record = finished.get(condition.file(item.name))
            if record is not None:
                writer.writerow([record.item, record.condition, record.file,
                                 f"{record.duration_s:.3f}", record.sha256,
                                 *(condition.level(f.name) for f in design.factors)])
    atomic_write_text(out / MANIFEST, text.getvalue())


def write_lists(out: Path, design: Design, finished: dict[str, Rendered]) -> int:
    """DIR/lists/list-NN.csv, one per condition: the Latin square in presentation order."""
    assert design.lists is not None
    conditions = design.conditions
    lists = latin_square_lists(len(design.items), len(conditions), design.lists.seed)
    folder = out / LISTS
    folder.mkdir(exist_ok=True)
    for old in folder.glob("list-*.csv"):  # a design with other conditions ran here before
        old.unlink()
    width = max(2, len(str(len(lists))))
    for number, slots in enumerate(lists, start=1):
        text = io.StringIO()
        writer = csv.writer(text, lineterminator="\n")
        writer.writerow(["position", "item", "condition", "file",
                         *(f.name for f in design.factors)])
        for position, (i, c) in enumerate(slots, start=1):
            item, condition = design.items[i], conditions[c]
            file = condition.file(item.name)
            writer.writerow([position, item.name, condition.name, finished[file].file,
                             *(condition.level(f.name) for f in design.factors)])
        atomic_write_text(folder / f"list-{number:0{width}d}.csv", text.getvalue())
    return len(lists)

