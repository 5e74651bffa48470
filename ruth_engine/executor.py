"""Where a run's tasks execute: a local process pool, or a Dask cluster.

``ruth batch`` and ``ruth stimuli`` hand :func:`run_tasks` one task per item and get
each item's result back as soon as it is finished, in the order they finish. Without a
cluster the tasks run in a pool of local processes (``spawn``: each starts clean, with
no Festival pipes or GL state inherited). With ``cluster="local"`` they run on a
``distributed.LocalCluster`` of worker processes on this machine; with an address
(``tcp://host:8786``) on the workers of that Dask scheduler. Dask retries a task whose
worker died on another worker (up to the scheduler's ``allowed-failures``, then it is
reported as failed); a task that raises is reported as failed and the rest go on.

Before a cluster run, :func:`run_tasks` has every worker run ``check`` (e.g. "can
Festival speak here, can this worker see the corpus?") and refuses the run, naming the
workers, where any cannot. Dask is imported only for a cluster run (the ``cluster``
extra); docs/corpus-scale.md describes setting up workers.
"""

from __future__ import annotations

import functools
import hashlib
import logging
import multiprocessing
import os
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from contextlib import ExitStack
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from ruth_engine import __version__
from ruth_engine.errors import RuthError
from ruth_engine.lifetime import die_with_parent

T = TypeVar("T")
R = TypeVar("R")
Progress = Callable[[int, int], None]  # (tasks finished, tasks in all)
# Run on each worker before any task: "" where the worker is fit, else what is wrong.
WorkerCheck = Callable[[], str]
LOCAL = "local"
CONNECT_TIMEOUT_S = 20.0
WORKERS_TIMEOUT_S = 60.0
# Dask's own housekeeping, made rarer: every wake-up of a worker's event loop takes the
# GIL from the task's thread, and on a busy machine each hand-over waits for the OS to
# schedule a thread again. With Dask's defaults (a 20 ms tick, a profiler sampling every
# 10 ms, monitors every 0.1-0.5 s) a LocalCluster ran items at half the pool's speed on
# 2 loaded cores. And a nanny starts its worker with MALLOC_TRIM_THRESHOLD_=65536, which
# turns off glibc's adaptive mmap threshold: every frame-sized numpy array is then mapped
# and unmapped afresh, and an item took 3.8 times the pool's page faults and about 25 %
# more time; unset (None), the worker's malloc is the pool's (docs/corpus-scale.md).
WORKER_CONFIG: dict[str, Any] = {
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "1s",
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.worker.memory.monitor-interval": "1s",
    "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
}


class ClusterError(RuthError):
    """No cluster to run on: the scheduler cannot be reached, has no workers, Dask is not
    installed, or a worker cannot run the tasks (the message names each such worker)."""


@dataclass(frozen=True)
class Finished(Generic[T, R]):
    """One task's end: its result, or (``result`` None) the error that ended it."""

    task: T
    result: R | None
    error: str = ""


def run_tasks(fn: Callable[[T], R], tasks: Sequence[T], jobs: int = 0,
              cluster: str | None = None, check: WorkerCheck | None = None,
              progress: Progress | None = None) -> Iterator[Finished[T, R]]:
    """Run ``fn(task)`` for every task and yield each outcome as it finishes.

    ``jobs``: local processes (0: one per core), or the workers of ``cluster="local"``.
    ``fn`` and ``check`` must be module-level functions (they are pickled by name) and
    their tasks and results picklable. Raises :class:`ClusterError` before running
    anything if there is no cluster to run on.
    """
    if not tasks:
        return
    if cluster is None:
        outcomes = _run_pool(fn, tasks, jobs)
    else:
        outcomes = _run_dask(fn, tasks, jobs, cluster, check)
    for done, outcome in enumerate(outcomes, start=1):
        yield outcome
        if progress is not None:
            progress(done, len(tasks))


def _run_pool(fn: Callable[[T], R], tasks: Sequence[T], jobs: int) -> Iterator[Finished[T, R]]:
    workers = max(1, min(jobs or os.cpu_count() or 1, len(tasks)))
    context = multiprocessing.get_context("spawn")
    # workers die with their parent: a killed run leaves none behind (ruth_engine.lifetime)
    with ProcessPoolExecutor(max_workers=workers, mp_context=context,
                             initializer=die_with_parent, initargs=(os.getpid(),)) as pool:
        futures: dict[Future[R], T] = {pool.submit(fn, task): task for task in tasks}
        for future in as_completed(futures):
            task = futures[future]
            try:
                yield Finished(task, future.result())
            except Exception as exc:  # a task that raised, or a worker that died
                yield Finished(task, None, f"{type(exc).__name__}: {exc}")


def _run_dask(fn: Callable[[T], R], tasks: Sequence[T], jobs: int, cluster: str,
              check: WorkerCheck | None) -> Iterator[Finished[T, R]]:
    try:
        import distributed as dask_distributed
    except ImportError as exc:
        raise ClusterError(f"--cluster needs Dask: pip install 'ruth-workbench[cluster]' "
                           f"(dask and distributed) ({exc})") from exc
    distributed: Any = dask_distributed  # partly typed: its calls are checked at run time
    with ExitStack() as stack:
        client = stack.enter_context(_client(distributed, cluster, jobs))
        check_workers(client, check)
        futures = {client.submit(fn, task, pure=False): task for task in tasks}
        try:
            for future in distributed.as_completed(futures):
                task = futures[future]
                if future.status == "finished":
                    yield Finished(task, future.result())
                elif future.status == "error":
                    yield Finished(task, None, _describe(future.exception()))
                else:
                    yield Finished(task, None, f"{future.status}: the scheduler or its "
                                   "workers went away")
        finally:
            client.cancel(list(futures))


def _client(distributed: Any, cluster: str, jobs: int) -> Any:
    if cluster == LOCAL:
        local = local_cluster(jobs or os.cpu_count() or 1)
        return _OwnedClient(distributed.Client(local), local)
    if "://" not in cluster:
        raise ClusterError(f"--cluster {cluster!r}: expected 'local' or a Dask scheduler's "
                           "address such as tcp://127.0.0.1:8786")
    try:
        client = distributed.Client(cluster, timeout=CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError) as exc:
        raise ClusterError(f"cannot reach the Dask scheduler at {cluster} ({exc}); start one "
                           "with `dask scheduler` and workers with `dask worker ADDRESS` "
                           "(docs/corpus-scale.md)") from exc
    try:
        client.wait_for_workers(1, timeout=WORKERS_TIMEOUT_S)
    except (OSError, TimeoutError) as exc:
        client.close()
        raise ClusterError(f"the Dask scheduler at {cluster} has no workers (waited "
                           f"{WORKERS_TIMEOUT_S:.0f} s); start some with `dask worker "
                           f"{cluster}`") from exc
    return _OwnedClient(client, None)


def local_cluster(n_workers: int) -> Any:
    """``--cluster local``: a LocalCluster of ``n_workers`` processes, one thread each, on
    127.0.0.1, with WORKER_CONFIG's settings."""
    import dask
    import distributed as dask_distributed

    distributed: Any = dask_distributed  # partly typed, as in _run_dask
    # silence_logs: Dask's own log lines (a heartbeat racing the shutdown, say) stay
    # off the user's terminal; the tasks' failures come back as results.
    with dask.config.set(WORKER_CONFIG):
        return distributed.LocalCluster(n_workers=n_workers, threads_per_worker=1,
                                        processes=True, host="127.0.0.1",
                                        dashboard_address=None, silence_logs=logging.CRITICAL)


class _OwnedClient:
    """A client (and the LocalCluster it made) closed together."""

    def __init__(self, client: Any, local: Any) -> None:
        self.client, self.local = client, local

    def __enter__(self) -> Any:
        return self.client

    def __exit__(self, *exc: object) -> None:
        self.client.close()
        if self.local is not None:
            self.local.close()


def check_workers(client: Any, check: WorkerCheck | None) -> None:
    """Refuse the run where a worker cannot run it: another version of RUTH or other
    RUTH code, or ``check`` (Festival, the shared folders) failing there. Names each unfit
    worker."""
    replies: dict[str, Any] = client.run(_worker_check, __version__, check, code_digest(),
                                         on_error="return")
    if not replies:
        raise ClusterError("the Dask cluster has no workers")
    # An exception in place of a message: the worker could not even run the check (its
    # RUTH lacks a function the check names, or takes other arguments): other code.
    unfit = {address: message if isinstance(message, str) else
             f"cannot run this RUTH's check ({type(message).__name__}: {message}): it runs "
             "other RUTH code" for address, message in sorted(replies.items()) if message}
    if unfit:
        lines = "\n".join(f"  {address}: {message}" for address, message in unfit.items())
        raise ClusterError(f"{len(unfit)} of {len(replies)} Dask workers cannot run this "
                           f"(set each one up as docs/corpus-scale.md says):\n{lines}")


def _worker_check(version: str, check: WorkerCheck | None, code: str = "") -> str:
    if version != __version__:
        return f"runs ruth {__version__}, this command ruth {version}"
    if code and code != code_digest():
        import ruth_engine

        return (f"runs other ruth {version} code (from {os.path.dirname(ruth_engine.__file__)}): "
                "start it from the clone that submits, or install one release everywhere")
    try:
        return check() if check is not None else ""
    except Exception as exc:  # anything that stops the check is what is wrong there
        return f"{type(exc).__name__}: {exc}"


@functools.cache
def code_digest() -> str:
    """SHA-256 over ruth_engine's Python files (names and bytes): the same on installs of
    one release, from a wheel or a clone, and different on another checkout of the same
    version, whose functions a task pickled by name would not find, or find changed."""
    root = os.path.dirname(os.path.abspath(__file__))
    digest = hashlib.sha256()
    for folder, subfolders, files in os.walk(root):  # top-down: sorting subfolders orders it
        subfolders[:] = sorted(d for d in subfolders if d != "__pycache__")
        for name in sorted(f for f in files if f.endswith(".py")):
            path = os.path.join(folder, name)
            digest.update(os.path.relpath(path, root).encode("utf-8") + b"\0")
            with open(path, "rb") as handle:
                digest.update(handle.read())
    return digest.hexdigest()


def _describe(exc: BaseException | None) -> str:
    name = type(exc).__name__
    if name == "KilledWorker":  # every worker that tried it died
        return f"its worker died on every try (Dask KilledWorker: {exc})"
    return f"{name}: {exc}"


def worker_can_run(voices: Sequence[str], paths: Sequence[Any]) -> str:
    """The check a RUTH run makes on each worker: it sees ``paths`` (the inputs and the
    output folder, which must be on a file system every worker shares) and Festival
    says a word there in each of ``voices`` (the default voice where none is named: the
    aligner needs Festival's lexicon). "" where all is well, else what is wrong. The
    check speaks through the process's shared Festival, which the worker's tasks then
    find started, with the voices loaded."""
    from ruth_engine.markup.model import Attribute, Markup, Word
    from ruth_engine.speech.synthesize import shared_festival, synthesize
    from ruth_engine.speech.voices import DEFAULT_VOICE

    unseen = [str(p) for p in paths if not os.path.exists(p)]
    if unseen:
        return (f"cannot see {', '.join(unseen)} (inputs and output must lie on a file "
                "system every worker shares, at the same path)")
    probe = Markup((Word("hello", (Attribute("accent", "H*"), Attribute("tone", "L-L%"))),),
                   source="<worker check>")
    festival = shared_festival()
    for voice in voices or (DEFAULT_VOICE,):
        try:
            synthesize(probe, voice, festival)
        except RuthError as exc:
            return f"Festival cannot speak with voice {voice} here: {exc}"
    return ""
