"""``ruth batch``: a corpus of recordings with annotations -> aligned schedules (and video).

Every recording in CORPUS_DIR (any depth) with an annotation of the same name beside it
(``.ruth`` markup, ``.eaf``, ``.TextGrid`` or a plain ``.txt`` transcript) becomes
OUT_DIR/<name>/ with the files ``ruth align`` writes, and ``video.mp4`` with ``--video``.
Items run in parallel, one process each (Festival and the aligner are per process). A
failed item is reported and the rest go on. Each finished item leaves a marker holding
a fingerprint of its inputs, so a second run skips it until an input changes.
"""

from __future__ import annotations

import hashlib
import json
import multiprocessing
import os
from collections.abc import Callable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from dataclasses import asdict, dataclass, replace
from pathlib import Path

from ruth_engine.errors import CorpusError, RuthError
from ruth_engine.fileio import OutputPathError, atomic_write_text, write_files
from ruth_engine.lifetime import die_with_parent
from ruth_engine.markup.model import Markup

AUDIO_SUFFIXES = (".wav", ".flac", ".ogg", ".aif", ".aiff", ".mp3", ".m4a", ".mp4", ".mov",
                  ".mkv", ".webm")
# The annotation taken when a recording has several, best first.
ANNOTATION_SUFFIXES = (".ruth", ".eaf", ".textgrid", ".txt")
MARKER = ".ruth-batch.json"
REPORT = "batch-report.json"
VIDEO_NAME = "video.mp4"
FORMAT_VERSION = 2  # 2: codings keep their times, schedules carry coded_actions
CODING_SUFFIXES = (".eaf", ".textgrid")

Progress = Callable[[int, int], None]


@dataclass(frozen=True)
class Item:
    name: str  # the recording's path below the corpus, without suffix ("speaker1/take3")
    audio: Path
    annotation: Path


@dataclass(frozen=True)
class Outcome:
    name: str
    status: str  # "done", "skipped" (finished before, inputs unchanged) or "failed"
    message: str = ""
    output: str = ""  # the item's output folder (below OUT_DIR), "" if it has none


def discover(corpus: Path) -> tuple[list[Item], list[Outcome]]:
    """The items of a corpus, and an outcome for each recording without an annotation or
    whose output would collide with another's (both refused, before anything runs)."""
    items, refused = _discover(corpus)
    items, colliding = refuse_collisions(items)
    return items, refused + colliding


def refuse_collisions(items: list[Item]) -> tuple[list[Item], list[Outcome]]:
    """Items that would write the same output (``take.wav`` and ``take.flac`` both into
    OUT/take/, or an item's folder where another writes a file), each refused with a
    message naming every input concerned; the others are kept."""
    claims: dict[str, list[Item]] = {}
    for item in items:
        claims.setdefault(item.name, []).append(item)
    taken = {REPORT: "the batch report"}  # paths below OUT that are files
    for item in items:
        taken |= {f"{item.name}/{name}": f"a file of {item.audio}" for name in _files_of(item)}
    refused: dict[Path, str] = {}
    for name, group in claims.items():
        if len(group) > 1:
            inputs = ", ".join(str(i.audio) for i in group)
            for item in group:
                refused[item.audio] = (f"{inputs} would all be written to {name}/: rename "
                                       "all but one (nothing was run for them)")
            continue
        parts = name.split("/")
        clash = next((p for p in ("/".join(parts[:n]) for n in range(1, len(parts) + 1))
                      if p in taken), None)
        if clash is not None:
            refused[group[0].audio] = (f"{group[0].audio}: its output folder {name}/ would "
                                       f"take the place of {taken[clash]} ({clash}): rename "
                                       "it (nothing was run for it)")
    kept = [i for i in items if i.audio not in refused]
    # named with their suffixes, so that the report has each input once ("take.wav", "take.flac")
    outcomes = [Outcome(i.name + i.audio.suffix, "failed", refused[i.audio]) for i in items
                if i.audio in refused]
    return kept, outcomes


def _files_of(item: Item) -> tuple[str, ...]:
    """The names of the files an item writes into its folder."""
    from ruth_engine.align.command import RESERVED, SCHEDULE_NAME
    from ruth_engine.audio import SOUNDFILE_SUFFIXES
    from ruth_engine.pitch import TRACKS_NAME

    audio = item.audio.name if (item.audio.suffix.lower() in SOUNDFILE_SUFFIXES
                                and item.audio.name not in RESERVED) else item.audio.stem + ".wav"
    return (audio, SCHEDULE_NAME, TRACKS_NAME, VIDEO_NAME, MARKER)


def _discover(corpus: Path) -> tuple[list[Item], list[Outcome]]:
    if not corpus.is_dir():
        raise CorpusError(f"{corpus}: no such corpus folder")
    items, orphans = [], []
    for audio in sorted(p for p in corpus.rglob("*") if p.suffix.lower() in AUDIO_SUFFIXES):
        name = audio.relative_to(corpus).with_suffix("").as_posix()
        annotation = _annotation_of(audio)
        if annotation is None:
            orphans.append(Outcome(name, "failed", f"{audio}: no annotation beside it "
                                   f"(expected one of {', '.join(ANNOTATION_SUFFIXES)})"))
        else:
            items.append(Item(name, audio, annotation))
    return items, orphans


def _annotation_of(audio: Path) -> Path | None:
    siblings = {p.suffix.lower(): p for p in audio.parent.glob(audio.stem + ".*")
                if p.stem == audio.stem}
    return next((siblings[s] for s in ANNOTATION_SUFFIXES if s in siblings), None)


def fingerprint(item: Item, video: bool, rules: Path | None, language: str | None = None) -> str:
    """What an item's output depends on: its inputs' bytes and the options."""
    options = f"v{FORMAT_VERSION} video={video}" + (f" language={language}" if language else "")
    digest = hashlib.sha256(options.encode())
    for path in (item.audio, item.annotation, rules):
        if path is not None:
            digest.update(path.name.encode())
            with path.open("rb") as handle:
                for block in iter(lambda: handle.read(1 << 20), b""):
                    digest.update(block)
    return digest.hexdigest()


def is_finished(out: Path, item: Item, key: str) -> bool:
    try:
        marker = json.loads((out / item.name / MARKER).read_text("utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(marker, dict) and marker.get("fingerprint") == key


def run_batch(corpus: Path, out: Path, jobs: int = 0, video: bool = False,
              rules: Path | None = None, progress: Progress | None = None,
              language: str | None = None, cluster: str | None = None,
              channel: int | None = None) -> list[Outcome]:
    """Process every unfinished item; write OUT/batch-report.json; return every outcome.

    ``language``: an eSpeak language name for Praat's aligner (None: English, pocketsphinx).
    ``cluster``: "local" or a Dask scheduler's address (ruth_engine.executor); None: a
    local process pool. ``channel``: the channel of multichannel recordings to use (1-based;
    default chosen)."""
    items, outcomes = discover(corpus)
    if not items and not outcomes:
        raise CorpusError(f"{corpus}: no recordings found (looked for {', '.join(AUDIO_SUFFIXES)})")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OutputPathError(exc.errno, f"cannot make the output folder {out} "
                              f"({exc.strerror})") from None
    todo = []
    for item in items:
        key = fingerprint(item, video, rules, language) + (f"-channel{channel}" if channel else "")
        if is_finished(out, item, key):
            outcomes.append(Outcome(item.name, "skipped", "finished before; inputs unchanged",
                                    item.name))
        else:
            todo.append((item, key))
    if cluster is not None:
        run = _run_on_cluster(todo, out, jobs, video, rules, progress, cluster, corpus, language, channel)
    else:
        run = _run_all(todo, out, jobs, video, rules, progress, language, channel)
    for outcome in run:
        outcomes.append(outcome)
    outcomes.sort(key=lambda o: o.name)
    atomic_write_text(out / REPORT, json.dumps([asdict(o) for o in outcomes], indent=1) + "\n")
    return outcomes


def _run_all(todo: list[tuple[Item, str]], out: Path, jobs: int, video: bool,
             rules: Path | None, progress: Progress | None,
             language: str | None = None, channel: int | None = None) -> Iterator[Outcome]:
    if not todo:
        return
    workers = max(1, min(jobs or os.cpu_count() or 1, len(todo)))
    # "spawn": each worker starts clean (no Festival pipes or GL state inherited).
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=workers, mp_context=context,
                             initializer=die_with_parent, initargs=(os.getpid(),)) as pool:
        futures: dict[Future[Outcome], Item] = {
            pool.submit(process_item, item, key, out, video, rules, language, channel): item
            for item, key in todo}
        for done, future in enumerate(as_completed(futures), start=1):
            item = futures[future]
            try:
                yield future.result()
            except Exception as exc:  # a worker that died: report it, go on
                yield Outcome(item.name, "failed", f"{type(exc).__name__}: {exc}")
            if progress is not None:
                progress(done, len(todo))


def _run_on_cluster(todo: list[tuple[Item, str]], out: Path, jobs: int, video: bool,
                    rules: Path | None, progress: Progress | None, cluster: str,
                    corpus: Path, language: str | None = None,
                    channel: int | None = None) -> Iterator[Outcome]:
    from functools import partial

    from ruth_engine.executor import run_tasks, worker_can_run

    # Workers run elsewhere, in folders of their own: every path absolute.
    out, rules = out.resolve(), rules.resolve() if rules is not None else None
    tasks = [(Item(item.name, item.audio.resolve(), item.annotation.resolve()), key, out,
              video, rules, language, channel) for item, key in todo]
    check = partial(worker_can_run, (), (corpus.resolve(), out))
    for finished in run_tasks(_process_task, tasks, jobs, cluster, check, progress):
        yield finished.result or Outcome(finished.task[0].name, "failed", finished.error)


def _process_task(task: tuple[Item, str, Path, bool, Path | None, str | None, int | None]
                  ) -> Outcome:
    return process_item(*task)


def process_item(item: Item, key: str, out: Path, video: bool, rules: Path | None,
                 language: str | None = None, channel: int | None = None) -> Outcome:
    """Align one item and write its folder; any RuthError or OSError becomes a failure.
    A done item's message says how a multichannel recording was made one."""
    notes: list[str] = []
    try:
        _process(item, key, out / item.name, video, rules, language, channel, notes)
    except (RuthError, OSError) as exc:
        return Outcome(item.name, "failed", str(exc))
    return Outcome(item.name, "done", "; ".join(notes), output=item.name)


def _process(item: Item, key: str, folder: Path, video: bool, rules: Path | None,
             language: str | None = None, channel: int | None = None,
             notes: list[str] | None = None) -> None:
    from ruth_engine.align.command import AlignOptions, aligned_files
    from ruth_engine.schedule.rules import load_rules

    (folder / MARKER).unlink(missing_ok=True)
    if item.annotation.suffix.lower() in CODING_SUFFIXES:  # a coding: its times are kept
        from ruth_engine.align.coding_files import coded_files

        files, schedule, _ = coded_files(item.audio, item.annotation, load_rules(rules), folder)
    else:
        markup, plain = read_annotation(item.annotation)
        files, schedule, _ = aligned_files(item.audio, markup, plain, load_rules(rules),
                                           AlignOptions(language=language, channel=channel),
                                           notes)
    write_files(folder, files)
    if video:
        from ruth_engine.render.video import render_video

        render_video(schedule, folder / schedule.audio, folder / VIDEO_NAME)
    atomic_write_text(folder / MARKER, json.dumps({"fingerprint": key, "audio": str(item.audio),
                                                   "annotation": str(item.annotation)}) + "\n")


def read_annotation(path: Path) -> tuple[Markup, bool]:
    """The markup of an annotation file, and whether it is a bare transcript (no prosody)."""
    from ruth_engine.align.text import text_markup
    from ruth_engine.markup.reader import read_markup
    from ruth_engine.markup.validate import validate

    suffix = path.suffix.lower()
    if suffix == ".txt":
        try:
            return text_markup(path.read_text("utf-8"), str(path)), True
        except UnicodeDecodeError as exc:
            raise CorpusError(f"{path}: the transcript is not UTF-8 text ({exc})") from exc
    if suffix == ".ruth":
        markup = read_markup(path)
    else:
        markup = _tiers_markup(path)
        if not any(w.has("accent") or w.has("tone") for w in markup.words):
            return text_markup(" ".join(w.text for w in markup.words), str(path)), True
    validate(markup)
    return markup, False


def _tiers_markup(path: Path) -> Markup:
    from ruth_engine.tiers.convert import tiers_to_markup
    from ruth_engine.tiers.eaf import load_eaf
    from ruth_engine.tiers.textgrid import load_textgrid

    from ruth_engine.tiers.errors import TierError, TierFormatError

    tierset = load_eaf(path) if path.suffix.lower() == ".eaf" else load_textgrid(path)
    try:  # problems of the tiers' content are named by the file they came from
        return replace(tiers_to_markup(tierset), source=str(path))
    except TierFormatError:
        raise
    except TierError as exc:
        raise TierFormatError(str(path), str(exc)) from exc


def export_finished(out: Path, outcomes: list[Outcome], formats: list[str],
                    fps: float = 30.0) -> list[Outcome]:
    """``ruth batch --export``: each done or skipped item's schedule written in each format
    (OUT/<name>/ruth.glb, ruth.csv, ruth.json, ruth.xml, web/); the failures, as outcomes
    named ``<name> (<format>)``. Exports are quick next to alignment, so they run here, after
    the items, whatever executor aligned them."""
    from ruth_engine.export.command import ExportRequest, default_output, write_export

    failures = []
    for outcome in outcomes:
        if outcome.status == "failed":
            continue
        folder = out / outcome.name
        for fmt in formats:
            request = ExportRequest(fmt, folder / "schedule.json", default_output(fmt, folder), fps)
            try:
                write_export(request)
            except (RuthError, OSError) as exc:
                failures.append(Outcome(f"{outcome.name} ({fmt})", "failed", str(exc)))
    if failures:
        report = sorted([*outcomes, *failures], key=lambda o: o.name)
        atomic_write_text(out / REPORT, json.dumps([asdict(o) for o in report], indent=1) + "\n")
    return failures


def measured_of(out: Path, name: str, corpus: Path | None) -> Path | None:
    """An item's measured tracks, if it has any: OUT/<name>/measured.json (beside its schedule,
    where ``ruth import-openface CSV OUT/<name>/schedule.json`` writes them), else
    CORPUS/<name>.measured.json (beside its recording and coding)."""
    places = [out / name / "measured.json"]
    if corpus is not None:
        places.append(corpus / f"{name}.measured.json")
    for path in places:
        if path.is_file():
            return path
    return None


def write_comparison(out: Path, outcomes: list[Outcome], corpus: Path | None = None) -> list[str]:
    """``--compare``: OUT/comparison.csv, every coded facial action of the corpus's finished
    items against the rules' prediction (with the measured columns where an item has
    measured tracks, ``measured_of``), and OUT/comparison-summary.csv; the lines to print."""
    from ruth_engine.compare import (COMPARISON_NAME, comparison_files, rows_of, summary_lines,
                                     with_measured)
    from ruth_engine.importers.openface import load_measured
    from ruth_engine.schedule.io import load_schedule

    rows = []
    measured_items = []
    for outcome in outcomes:
        path = out / outcome.name / "schedule.json"
        if outcome.status != "failed" and path.is_file():
            item_rows = rows_of(outcome.name, load_schedule(path))
            measured = measured_of(out, outcome.name, corpus)
            if measured is not None:
                item_rows = with_measured(item_rows, load_measured(measured))
                measured_items.append(f"measured: {outcome.name}: {measured}")
            rows += item_rows
    write_files(out, comparison_files(rows, measured=bool(measured_items)))
    return measured_items + summary_lines(rows) + [
        f"comparison: {out / COMPARISON_NAME} ({len(rows)} coded actions)"]
