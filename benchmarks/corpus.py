"""Corpus throughput: `ruth batch` items per minute, one process against pools and Dask.

A corpus of N items (default 40; ``--quick``: 8; the three recordings of
tests/fixtures/recordings, each with its transcript, repeated under new names) is aligned
and rendered as video (what ``ruth batch --video`` does to an item, ``process_item``;
``--no-video``: aligned only) four ways, each into a fresh output folder:

- baseline: the items one after another in this process (``process_item`` in a loop,
  after one untimed item that loads pocketsphinx, starts Festival and makes the GL
  context);
- a local process pool of 1 and of 2 workers (``ruth batch --jobs 1|2``);
- a distributed.LocalCluster of two worker processes (``ruth batch --cluster local
  --jobs 2``), its start-up and the Festival check of each worker included.

The pools and the cluster run through ``ruth_engine.executor.run_tasks``, the path of
``ruth batch --cluster`` and ``ruth stimuli``, with each item's task wrapped to note in
the worker when it started and ended and in which process: the timeline. From it, for
each way: the start-up (run start to the first item's start: processes, imports, the
cluster, the worker check), an item's time inside its worker (the first item of each
worker process apart: it loads the models), how busy the workers were, and the gap a
worker waits between two items (what the executor costs per item).

Printed: wall time, items per minute and the ratio to the baseline for each way, then the
timeline's numbers, then the cluster path's costs next to Festival's own time for one
utterance: the LocalCluster's start-up, Dask's round trip per task (empty tasks through
the same cluster), the dispatch gap, and (cluster run - pool run at the same worker
count) / N. Festival's own time: a warm ``synthesize`` of an item's transcript on a
running Festival child.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import resource
import shutil
import statistics
import sys
import tempfile
import time
from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from ruth_engine.batch import Item, Outcome, discover, fingerprint, process_item  # noqa: E402

DATA = ROOT / "tests" / "fixtures" / "recordings"
RECORDINGS = [("bobby.wav", "Bobby ripped the ledger."), ("mary.wav", "Mary rolled the barrel."),
              ("damon_set_test.wav", "Damon fried the omelet.")]
BASELINE = "one process, one after another (baseline)"
Task = tuple[Item, str, Path, bool, None, None, None]


@dataclass(frozen=True)
class Span:
    """One item in its worker: which process, when it started and ended (wall clock)."""

    pid: int
    start: float
    end: float
    cpu_s: float  # CPU time of the worker process (all its threads) during the item
    faults: int  # minor page faults of the worker process during the item


@dataclass(frozen=True)
class Run:
    wall_s: float
    spans: tuple[Span, ...]
    started: float  # wall clock at the run's start
    workers: int
    cpu_s: float  # CPU time of this process and of the worker processes it reaped
    warm: bool = False  # the processes had run an item before the run (the baseline)


def cpu_now() -> float:
    """This process's CPU time and that of its reaped children (pool or cluster workers
    and, through them, their Festival children)."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


def timed_item(task: Task) -> tuple[Outcome, Span]:
    """The item's task as ``ruth batch`` runs it, noting its span in the worker."""
    before, cpu, start = resource.getrusage(resource.RUSAGE_SELF), time.process_time(), time.time()
    outcome = process_item(*task)
    end, cpu = time.time(), time.process_time() - cpu
    faults = resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before.ru_minflt
    return outcome, Span(os.getpid(), start, end, cpu, faults)


def build_corpus(folder: Path, n: int) -> None:
    folder.mkdir(parents=True)
    for i in range(n):
        wav, text = RECORDINGS[i % len(RECORDINGS)]
        shutil.copy(DATA / wav, folder / f"item{i + 1:03d}.wav")
        (folder / f"item{i + 1:03d}.txt").write_text(text + "\n")


def tasks_of(corpus: Path, out: Path, video: bool) -> list[Task]:
    items, _ = discover(corpus)
    out.mkdir(parents=True)
    return [(Item(i.name, i.audio.resolve(), i.annotation.resolve()),
             fingerprint(i, video, None), out.resolve(), video, None, None, None) for i in items]


def sequential(corpus: Path, out: Path, video: bool) -> Run:
    tasks = tasks_of(corpus, out, video)
    warm = out / "warm-up"
    # pocketsphinx, Festival, the GL context: loaded untimed
    process_item(tasks[0][0], "warm-up", warm, video, None)
    shutil.rmtree(warm)
    started, t0, cpu = time.time(), time.perf_counter(), cpu_now()
    spans = []
    for task in tasks:
        outcome, span = timed_item(task)
        if outcome.status != "done":
            raise SystemExit(f"{outcome.name}: {outcome.message}")
        spans.append(span)
    return Run(time.perf_counter() - t0, tuple(spans), started, 1, cpu_now() - cpu, warm=True)


def executed(corpus: Path, out: Path, video: bool, jobs: int, cluster: str | None) -> Run:
    from ruth_engine.executor import run_tasks, worker_can_run

    tasks = tasks_of(corpus, out, video)
    check = partial(worker_can_run, (), (str(corpus.resolve()), str(out.resolve())))
    started, t0, cpu = time.time(), time.perf_counter(), cpu_now()
    spans = []
    for end in run_tasks(timed_item, tasks, jobs, cluster, check):
        if end.result is None or end.result[0].status != "done":
            raise SystemExit(f"{jobs} {cluster}: {end.error or end.result}")
        spans.append(end.result[1])
    return Run(time.perf_counter() - t0, tuple(spans), started, jobs, cpu_now() - cpu)


def timeline(run: Run) -> dict[str, float]:
    """Start-up, item times (cold and warm), how busy the workers were, the gap per item."""
    spans = sorted(run.spans, key=lambda s: s.start)
    warm, cold, gaps, cpu, faults = [], [], [], [], []
    for pid in {s.pid for s in spans}:  # one thread per process: its items one by one
        own = [s for s in spans if s.pid == pid]
        if not run.warm:
            cold.append(own[0].end - own[0].start)
            own_warm = own[1:]
        else:
            own_warm = own
        warm += [s.end - s.start for s in own_warm]
        cpu += [s.cpu_s for s in own_warm]
        faults += [s.faults for s in own_warm]
        gaps += [b.start - a.end for a, b in zip(own, own[1:])]
    return {
        "startup_s": spans[0].start - run.started,
        "item_warm_s": statistics.median(warm) if warm else float("nan"),
        "item_cold_s": statistics.mean(cold) if cold else float("nan"),
        "busy": sum(s.end - s.start for s in spans) / (run.workers * run.wall_s),
        "gap_s": statistics.median(gaps) if gaps else float("nan"),
        "item_cpu_s": statistics.median(cpu) if cpu else float("nan"),
        "item_faults": statistics.median(faults) if faults else float("nan"),
        "processes": len({s.pid for s in spans}),
    }


def _empty(i: int) -> int:
    return i


def cluster_overheads(corpus: Path, out: Path, empty_tasks: int) -> dict[str, float]:
    """LocalCluster start-up (with the worker check) and Dask's round trip per task, with
    the settings ``--cluster local`` uses."""
    from distributed import Client

    from ruth_engine.executor import check_workers, local_cluster, worker_can_run

    started = time.perf_counter()
    with local_cluster(2) as cluster, Client(cluster) as client:
        check_workers(client, partial(worker_can_run, (), (str(corpus), str(out))))
        startup = time.perf_counter() - started
        started = time.perf_counter()
        client.gather(client.map(_empty, range(empty_tasks), pure=False))
        per_task = (time.perf_counter() - started) / empty_tasks
    return {"startup_s": startup, "task_round_trip_s": per_task}


def festival_time(repeat: int = 5) -> float:
    from ruth_engine.annotate import annotate
    from ruth_engine.speech.festival import FestivalProcess
    from ruth_engine.speech.synthesize import synthesize

    markups = [annotate(text) for _, text in RECORDINGS]  # accents by the paper's rules
    with FestivalProcess() as festival:
        synthesize(markups[0], "kal", festival)  # start and load the voice: untimed
        times = []
        for _ in range(repeat):
            for markup in markups:
                started = time.perf_counter()
                synthesize(markup, "kal", festival)
                times.append(time.perf_counter() - started)
    return statistics.median(times)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--items", type=int, default=None, metavar="N",
                        help="items in the corpus (default 40; 8 with --quick)")
    parser.add_argument("--quick", action="store_true",
                        help="a cheap run: 8 items, 50 empty tasks (about a fifth of the "
                        "time; the ratios are rougher)")
    parser.add_argument("--no-video", action="store_true",
                        help="align only (default: align and render each item's video.mp4, "
                        "640x480 at 30 fps, as `ruth batch --video`)")
    parser.add_argument("--json", metavar="FILE", help="also write the numbers to FILE")
    args = parser.parse_args(argv)
    n = args.items or (8 if args.quick else 40)
    empty_tasks = 50 if args.quick else 200
    video = not args.no_video
    with tempfile.TemporaryDirectory(prefix="ruth-bench-corpus-") as tmp:
        root = Path(tmp)
        corpus = root / "corpus"
        build_corpus(corpus, n)
        loads = [os.getloadavg()[0]]
        runs: dict[str, Run] = {}
        runs[BASELINE] = sequential(corpus, root / "seq", video)
        for name, jobs, cluster in (("local pool, 1 worker", 1, None),
                                    ("local pool, 2 workers", 2, None),
                                    ("LocalCluster, 2 workers", 2, "local")):
            loads.append(os.getloadavg()[0])
            runs[name] = executed(corpus, root / name.replace(" ", "").replace(",", "-"),
                                  video, jobs, cluster)
        overheads = cluster_overheads(corpus, root, empty_tasks)
        festival_s = festival_time()
        loads.append(os.getloadavg()[0])
    lines = report(n, video, runs, overheads, festival_s, empty_tasks, min(loads), max(loads))
    print("\n".join(lines))
    if args.json:
        Path(args.json).write_text(json.dumps({
            "items": n, "video": video, "load": [min(loads), max(loads)],
            "runs": {k: {"wall_s": r.wall_s, "cpu_s": r.cpu_s, **timeline(r)}
                     for k, r in runs.items()},
            "festival_s": festival_s, **overheads}, indent=1))
    return 0


def report(n: int, video: bool, runs: dict[str, Run], overheads: dict[str, float],
           festival_s: float, empty_tasks: int, load_lo: float, load_hi: float) -> list[str]:
    base = runs[BASELINE].wall_s
    work = "alignment and 640x480 video" if video else "alignment"
    out = [f"RUTH corpus benchmark: {n} `ruth batch` items ({work} of 1.2-1.9 s recordings), "
           f"{os.cpu_count()} cores, load average {load_lo:.1f} to {load_hi:.1f} during the run"
           + (" (loaded: read the ratios, not the seconds)" if load_hi > 1.5 else ""),
           "",
           f"  {'way':44} {'wall s':>8} {'items/min':>10} {'vs baseline':>12} "
           f"{'CPU s/item':>11} {'vs baseline':>12}"]
    base_cpu = runs[BASELINE].cpu_s
    for name, run in runs.items():
        out.append(f"  {name:44} {run.wall_s:8.2f} {60 * n / run.wall_s:10.1f} "
                   f"{base / run.wall_s:11.2f}x {run.cpu_s / n:11.2f} "
                   f"{run.cpu_s / base_cpu:11.2f}x")
    out.append("  (CPU s/item: the run's CPU time, this process and every worker process, "
               "per item; the baseline's Festival child is not in it)")
    out += ["", "timeline (from each item's start and end in its worker):",
            f"  {'way':44} {'start-up s':>10} {'1st item s':>10} {'item s':>8} {'busy':>6} "
            f"{'gap ms':>7} {'cpu s':>6} {'faults':>7}"]
    lines = {name: timeline(run) for name, run in runs.items()}
    for name, t in lines.items():
        cold = "-" if name == BASELINE else f"{t['item_cold_s']:.2f}"
        out.append(f"  {name:44} {t['startup_s']:10.2f} {cold:>10} {t['item_warm_s']:8.2f} "
                   f"{100 * t['busy']:5.0f}% {1000 * t['gap_s']:7.1f} {t['item_cpu_s']:6.2f} "
                   f"{t['item_faults']:7.0f}")
    out.append("  (start-up: run start to the first item's start; 1st item: each worker "
               "process's first, which loads the models; item: the median of the others; "
               "busy: item time / (workers x wall); gap: a worker's wait between two items; "
               "cpu: the CPU time of the item's process, all its threads, during an item; "
               "faults: its minor page faults during an item; medians)")
    pool, dask = runs["local pool, 2 workers"], runs["LocalCluster, 2 workers"]
    per_item = (dask.wall_s - pool.wall_s) / n
    per_item_cpu = (dask.cpu_s - pool.cpu_s) / n
    gap = lines["LocalCluster, 2 workers"]["gap_s"]
    out += ["", "cluster path overhead, next to Festival's own time for one utterance "
            f"({1000 * festival_s:.0f} ms, warm kal synthesize):",
            f"  LocalCluster start-up (2 workers, Festival check): "
            f"{overheads['startup_s']:.2f} s once per run",
            f"  Dask round trip per task ({empty_tasks} empty tasks): "
            f"{1000 * overheads['task_round_trip_s']:.1f} ms = "
            f"{overheads['task_round_trip_s'] / festival_s:.2f}x Festival",
            f"  a worker's gap between two items: {1000 * gap:.1f} ms = "
            f"{gap / festival_s:.2f}x Festival",
            f"  (LocalCluster run - pool run, 2 workers) / N: {1000 * per_item:.0f} ms = "
            f"{per_item / festival_s:.2f}x Festival (start-up spread over {n} items; "
            f"item time in the worker: {lines['LocalCluster, 2 workers']['item_warm_s']:.2f} s "
            f"on the cluster, {lines['local pool, 2 workers']['item_warm_s']:.2f} s in the pool)",
            f"  (LocalCluster CPU - pool CPU, 2 workers) / N: {1000 * per_item_cpu:.0f} ms = "
            f"{per_item_cpu / festival_s:.2f}x Festival (the cluster's start-up, the driver's "
            "scheduler and nannies, the workers' event loops)"]
    return out


if __name__ == "__main__":
    sys.exit(main())
