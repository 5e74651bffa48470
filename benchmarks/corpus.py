"""Corpus throughput: `ruth batch` items per minute, one process against pools and Dask.

A corpus of N items (default 40: the three recordings of tests/fixtures/recordings, each
with its transcript, repeated under new names) is aligned and rendered as video (``ruth
batch --video``; ``--no-video``: aligned only) four ways, each into a fresh output folder:

- baseline: the items one after another in this process (``process_item`` in a loop,
  after one untimed item that loads pocketsphinx, starts Festival and makes the GL
  context);
- ``run_batch(jobs=1)`` and ``run_batch(jobs=2)``: today's local process pool;
- ``run_batch(cluster="local", jobs=2)``: a distributed.LocalCluster of two worker
  processes, its start-up and the Festival check of each worker included.

Printed: wall time, items per minute and the speed-up over the baseline for each; and the
cluster path's overhead per item next to Festival's own time for one utterance: the
LocalCluster's start-up (cluster, client, worker check), Dask's round trip per task (200
empty tasks through the same cluster), and (cluster run - pool run at the same worker
count) / N. Festival's own time: a warm ``synthesize`` of an item's transcript on a running
Festival child (what one Festival run costs).
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import shutil
import statistics
import sys
import tempfile
import time
from functools import partial
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from ruth_engine.batch import discover, fingerprint, process_item, run_batch  # noqa: E402

DATA = ROOT / "tests" / "fixtures" / "recordings"
RECORDINGS = [("bobby.wav", "Bobby ripped the ledger."), ("mary.wav", "Mary rolled the barrel."),
              ("damon_set_test.wav", "Damon fried the omelet.")]
EMPTY_TASKS = 200


def build_corpus(folder: Path, n: int) -> None:
    folder.mkdir(parents=True)
    for i in range(n):
        wav, text = RECORDINGS[i % len(RECORDINGS)]
        shutil.copy(DATA / wav, folder / f"item{i + 1:03d}.wav")
        (folder / f"item{i + 1:03d}.txt").write_text(text + "\n")


def sequential(corpus: Path, out: Path, video: bool) -> float:
    items, _ = discover(corpus)
    warm = out / "warm-up"
    # pocketsphinx, Festival, the GL context: loaded untimed
    process_item(items[0], "warm-up", warm, video, None)
    shutil.rmtree(warm)
    started = time.perf_counter()
    for item in items:
        outcome = process_item(item, fingerprint(item, video, None), out, video, None)
        if outcome.status != "done":
            raise SystemExit(f"{item.name}: {outcome.message}")
    return time.perf_counter() - started


def batch(corpus: Path, out: Path, **options: Any) -> float:
    started = time.perf_counter()
    outcomes = run_batch(corpus, out, **options)
    took = time.perf_counter() - started
    failed = [o for o in outcomes if o.status != "done"]
    if failed:
        raise SystemExit(f"{options}: {failed[0].name}: {failed[0].message}")
    return took


def _empty(i: int) -> int:
    return i


def cluster_overheads(corpus: Path, out: Path) -> dict[str, float]:
    """LocalCluster start-up (with the worker check) and Dask's round trip per task."""
    import dask
    from distributed import Client, LocalCluster

    from ruth_engine.executor import WORKER_CONFIG, check_workers, worker_can_run

    started = time.perf_counter()
    with dask.config.set(WORKER_CONFIG), LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
            dashboard_address=None, silence_logs=logging.CRITICAL) as cluster, \
            Client(cluster) as client:
        check_workers(client, partial(worker_can_run, (), (str(corpus), str(out))))
        startup = time.perf_counter() - started
        started = time.perf_counter()
        futures = client.map(_empty, range(EMPTY_TASKS), pure=False)
        client.gather(futures)
        per_task = (time.perf_counter() - started) / EMPTY_TASKS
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


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--items", type=int, default=40, metavar="N",
                        help="items in the corpus (default 40)")
    parser.add_argument("--no-video", action="store_true",
                        help="align only (default: align and render each item's video.mp4, "
                        "640x480 at 30 fps, as `ruth batch --video`)")
    parser.add_argument("--json", metavar="FILE", help="also write the numbers to FILE")
    args = parser.parse_args(argv)
    n, video = args.items, not args.no_video
    with tempfile.TemporaryDirectory(prefix="ruth-bench-corpus-") as tmp:
        root = Path(tmp)
        corpus = root / "corpus"
        build_corpus(corpus, n)
        load = os.getloadavg()[0]
        runs = {
            "one process, one after another (baseline)": sequential(corpus, root / "seq", video),
            "local pool, 1 worker": batch(corpus, root / "pool1", jobs=1, video=video),
            "local pool, 2 workers": batch(corpus, root / "pool2", jobs=2, video=video),
            "LocalCluster, 2 workers": batch(corpus, root / "dask2", jobs=2, video=video,
                                             cluster="local"),
        }
        overheads = cluster_overheads(corpus, root)
        festival_s = festival_time()
        load = max(load, os.getloadavg()[0])
    base = runs["one process, one after another (baseline)"]
    work = "alignment and video" if video else "alignment"
    print(f"RUTH corpus benchmark: {n} `ruth batch` items ({work} of 1.2-1.9 s recordings), "
          f"{os.cpu_count()} cores, load average up to {load:.1f}")
    print(f"  {'':44} {'wall s':>8} {'items/min':>10} {'speed-up':>9}")
    for name, seconds in runs.items():
        print(f"  {name:44} {seconds:8.2f} {60 * n / seconds:10.1f} {base / seconds:8.2f}x")
    per_item_cluster = (runs["LocalCluster, 2 workers"] - runs["local pool, 2 workers"]) / n
    print(f"  per item in the baseline: {1000 * base / n:.0f} ms")
    print("cluster path overhead, next to Festival's own time for one utterance "
          f"({1000 * festival_s:.0f} ms, warm kal synthesize):")
    print(f"  LocalCluster start-up (2 workers, Festival check): {overheads['startup_s']:.2f} s "
          "once per run")
    print(f"  Dask round trip per task ({EMPTY_TASKS} empty tasks): "
          f"{1000 * overheads['task_round_trip_s']:.1f} ms = "
          f"{overheads['task_round_trip_s'] / festival_s:.2f} x Festival")
    print(f"  (LocalCluster run - pool run, 2 workers) / N: {1000 * per_item_cluster:.0f} ms = "
          f"{per_item_cluster / festival_s:.2f} x Festival (start-up spread over {n} items)")
    if args.json:
        Path(args.json).write_text(json.dumps({
            "items": n, "video": video, "load": load, "runs_s": runs, "festival_s": festival_s,
            **overheads, "cluster_minus_pool_per_item_s": per_item_cluster}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
