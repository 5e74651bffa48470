"""`--cluster`: a distributed.LocalCluster, and `dask scheduler` + `dask worker` started by
hand on loopback as a user would on a cluster; a worker killed mid-run; a worker that
cannot run Festival refused. Everything runs the real engine (Festival, aligner, video)."""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "stimuli"))
from stimuli_support import SMALL_DESIGN, check_stimuli, make_design  # noqa: E402

pytestmark = pytest.mark.festival

RECORDINGS = Path(__file__).resolve().parents[1] / "fixtures" / "recordings"
DASK = Path(sys.executable).parent / "dask"
ITEMS = ["bobby", "rec"]
CONDITIONS = ["brow-on", "brow-off"]


def ruth(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "ruth_engine", *args], capture_output=True,
                          text=True, timeout=600)


@pytest.fixture()
def corpus(tmp_path: Path) -> Path:
    root = tmp_path / "corpus"
    root.mkdir()
    shutil.copy(RECORDINGS / "bobby.wav", root / "bobby.wav")
    (root / "bobby.txt").write_text("Bobby ripped the ledger\n")
    shutil.copy(RECORDINGS / "mary.wav", root / "mary.wav")
    (root / "mary.txt").write_text("Mary rolled the barrel\n")
    shutil.copy(RECORDINGS / "mary.wav", root / "wrong.wav")
    (root / "wrong.txt").write_text("Bobby ripped the ledger\n")  # not what it says
    return root


def check_batch(out: Path) -> None:
    report = {o["name"]: o["status"] for o in json.loads((out / "batch-report.json").read_text())}
    assert report == {"bobby": "done", "mary": "done", "wrong": "failed"}
    assert json.loads((out / "bobby" / "schedule.json").read_text())["audio"] == "bobby.wav"


def test_a_local_cluster_of_two_workers(corpus: Path, tmp_path: Path) -> None:
    design = make_design(tmp_path / "design", SMALL_DESIGN)
    # The same design through the local pool, for its bytes, alongside the cluster runs
    # (it works while their LocalClusters start).
    pool = subprocess.Popen([sys.executable, "-m", "ruth_engine", "stimuli", str(design),
                             "-o", str(tmp_path / "pool"), "--jobs", "2"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        out = tmp_path / "batch"
        batch = ruth("batch", str(corpus), "-o", str(out), "--cluster", "local", "--jobs", "2")
        stimuli = ruth("stimuli", str(design), "-o", str(tmp_path / "stimuli"), "--cluster",
                       "local", "--jobs", "2")
    finally:
        _, pool_stderr = pool.communicate(timeout=600)
    assert batch.returncode == 1, batch.stderr  # "wrong" fails, the rest are done
    assert "2 done, 0 skipped (finished before), 1 failed" in batch.stdout
    assert "does not fit the recording" in batch.stderr
    check_batch(out)

    assert stimuli.returncode == 0, stimuli.stderr
    check_stimuli(tmp_path / "stimuli", ITEMS, CONDITIONS)
    assert pool.returncode == 0, pool_stderr
    assert (tmp_path / "pool" / "manifest.csv").read_bytes() == \
        (tmp_path / "stimuli" / "manifest.csv").read_bytes()  # the same bytes


# -- a scheduler and workers started by hand -----------------------------------------------

class Cluster:
    def __init__(self, tmp: Path) -> None:
        self.tmp = tmp
        self.port = _free_port()
        self.address = f"tcp://127.0.0.1:{self.port}"
        self.processes: list[subprocess.Popen[bytes]] = []
        self.workers: dict[str, subprocess.Popen[bytes]] = {}

    def start_scheduler(self) -> None:
        self._spawn("scheduler", [str(DASK), "scheduler", "--host", "127.0.0.1", "--port",
                                  str(self.port), "--no-dashboard"], dict(os.environ))
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            with socket.socket() as probe:
                if probe.connect_ex(("127.0.0.1", self.port)) == 0:
                    return
            time.sleep(0.2)
        raise AssertionError(f"no scheduler on port {self.port}: {self.log('scheduler')}")

    def start_worker(self, name: str, env: dict[str, str] | None = None) -> Path:
        """A worker of its own process (no nanny), with a temporary folder of its own."""
        tmpdir = self.tmp / f"tmp-{name}"
        shutil.rmtree(tmpdir, ignore_errors=True)  # a killed worker's leftovers
        tmpdir.mkdir()
        environment = dict(env or os.environ, TMPDIR=str(tmpdir))
        self.workers[name] = self._spawn(name, [
            str(DASK), "worker", self.address, "--host", "127.0.0.1", "--name", name,
            "--nthreads", "1", "--no-nanny", "--no-dashboard"], environment)
        return tmpdir

    def wait_for_workers(self, n: int) -> None:
        from distributed import Client

        with Client(self.address, timeout=60) as client:
            client.wait_for_workers(n, timeout=120)

    def kill_worker(self, name: str) -> None:
        """SIGKILL, as a node dies: the worker and its children (Festival) at once."""
        os.killpg(self.workers[name].pid, signal.SIGKILL)

    def stop_worker(self, name: str) -> None:
        process = self.workers.pop(name)
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGTERM)
        process.wait(timeout=30)

    def ensure(self, names: set[str]) -> None:
        """The scheduler's workers are exactly those named: a worker a test killed or
        added is stopped (and the scheduler has seen it go), a missing one started."""
        for name in [n for n, p in self.workers.items() if n not in names or p.poll() is not None]:
            self.stop_worker(name)
        self.wait_for_exactly(set(self.workers))
        for name in names - set(self.workers):
            self.start_worker(name)
        self.wait_for_exactly(names)

    def wait_for_exactly(self, names: set[str]) -> None:
        from distributed import Client

        with Client(self.address, timeout=60) as client:
            deadline = time.monotonic() + 120
            while {w["name"] for w in client.scheduler_info()["workers"].values()} != names:
                assert time.monotonic() < deadline, self.log("scheduler")
                time.sleep(0.1)

    def _spawn(self, name: str, command: list[str], env: dict[str, str]) -> subprocess.Popen[bytes]:
        log = (self.tmp / f"{name}.log").open("wb")
        process = subprocess.Popen(command, stdout=log, stderr=subprocess.STDOUT, env=env,
                                   start_new_session=True)
        self.processes.append(process)
        return process

    def log(self, name: str) -> str:
        return (self.tmp / f"{name}.log").read_text(errors="replace")[-3000:]

    def stop(self) -> None:
        for process in reversed(self.processes):
            if process.poll() is None:
                os.killpg(process.pid, signal.SIGTERM)
        for process in self.processes:
            try:
                process.wait(timeout=5)
            except subprocess.TimeoutExpired:
                os.killpg(process.pid, signal.SIGKILL)
                process.wait()


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port: int = s.getsockname()[1]
        return port


@pytest.fixture(scope="module")
def started_cluster(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Cluster]:
    """One scheduler for the module's tests: starting it and the workers was most of
    such a test's time."""
    started = Cluster(tmp_path_factory.mktemp("cluster"))
    try:
        started.start_scheduler()
        yield started
    finally:
        started.stop()


@pytest.fixture()
def cluster(started_cluster: Cluster) -> Cluster:
    """The scheduler with exactly two live workers, w1 and w2, each test's start: the
    workers a test before it left, or fresh ones where it killed or added one."""
    started_cluster.ensure({"w1", "w2"})
    return started_cluster


def test_a_scheduler_and_workers_started_by_hand(cluster: Cluster, corpus: Path,
                                                 tmp_path: Path) -> None:
    out = tmp_path / "batch"
    batch = ruth("batch", str(corpus), "-o", str(out), "--cluster", cluster.address)
    assert batch.returncode == 1, batch.stderr + cluster.log("w1")
    assert "2 done, 0 skipped (finished before), 1 failed" in batch.stdout
    check_batch(out)

    design = make_design(tmp_path / "design", SMALL_DESIGN)
    stimuli = ruth("stimuli", str(design), "-o", str(tmp_path / "stimuli"), "--cluster",
                   cluster.address)
    assert stimuli.returncode == 0, stimuli.stderr
    rows = check_stimuli(tmp_path / "stimuli", ITEMS, CONDITIONS)
    (tmp_path / "stimuli" / "rec" / "brow-off.mp4").unlink()  # resumed from what is finished
    again = ruth("stimuli", str(design), "-o", str(tmp_path / "stimuli"), "--cluster",
                 cluster.address)
    assert "1 rendered, 3 kept (finished before)" in again.stdout, again.stderr
    assert check_stimuli(tmp_path / "stimuli", ITEMS, CONDITIONS) == rows


def test_a_worker_without_festival_is_refused(cluster: Cluster, corpus: Path,
                                              tmp_path: Path) -> None:
    cluster.start_worker("no-festival", env=dict(os.environ, PATH=str(tmp_path / "empty")))
    cluster.wait_for_exactly({"w1", "w2", "no-festival"})
    out = tmp_path / "batch"
    result = ruth("batch", str(corpus), "-o", str(out), "--cluster", cluster.address)
    assert result.returncode == 1
    assert "1 of 3 Dask workers cannot run this" in result.stderr
    assert "Festival is not installed" in result.stderr
    assert not any(p.is_dir() for p in out.iterdir())  # refused before any item ran


def test_a_worker_running_other_code_of_the_same_version_is_refused(
        cluster: Cluster, corpus: Path, tmp_path: Path) -> None:
    import ruth_engine

    other = tmp_path / "other-clone"
    shutil.copytree(Path(ruth_engine.__file__).parent, other / "ruth_engine", symlinks=True,
                    ignore=shutil.ignore_patterns("__pycache__"))
    with (other / "ruth_engine" / "executor.py").open("a") as source:
        source.write("\n# another checkout, the same version\n")
    cluster.start_worker("other", env=dict(os.environ, PYTHONPATH=str(other)))
    cluster.wait_for_exactly({"w1", "w2", "other"})
    out = tmp_path / "batch"
    result = ruth("batch", str(corpus), "-o", str(out), "--cluster", cluster.address)
    assert result.returncode == 1, result.stderr
    assert "1 of 3 Dask workers cannot run this" in result.stderr
    assert f"runs other ruth {ruth_engine.__version__} code (from {other / 'ruth_engine'})" \
        in result.stderr, cluster.log("other")
    assert not any(p.is_dir() for p in out.iterdir())  # refused before any item ran


def test_a_worker_killed_mid_run(cluster: Cluster, tmp_path: Path) -> None:
    victim_tmp = cluster.tmp / "tmp-w2"
    assert not any(victim_tmp.glob("ruth-stimuli-*"))
    design = make_design(tmp_path / "design", SMALL_DESIGN)
    out = tmp_path / "stimuli"
    run = subprocess.Popen([sys.executable, "-m", "ruth_engine", "stimuli", str(design), "-o",
                            str(out), "--cluster", cluster.address],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 300
    # The victim is in the middle of an item while its temporary folder holds one.
    while not any(victim_tmp.glob("ruth-stimuli-*")):
        assert run.poll() is None, run.communicate()
        assert time.monotonic() < deadline, cluster.log("w2")
        time.sleep(0.05)
    cluster.kill_worker("w2")
    stdout, stderr = run.communicate(timeout=300)
    assert run.returncode == 0, stderr  # its items were retried on the survivor
    assert "4 rendered" in stdout
    check_stimuli(out, ITEMS, CONDITIONS)
    assert not list(out.rglob("*.part")), "a half-written file was left behind"


def test_no_scheduler_there(tmp_path: Path, corpus: Path,
                            monkeypatch: pytest.MonkeyPatch) -> None:
    from ruth_engine import executor
    from ruth_engine.batch import run_batch

    monkeypatch.setattr(executor, "CONNECT_TIMEOUT_S", 2.0)
    address = f"tcp://127.0.0.1:{_free_port()}"
    with pytest.raises(executor.ClusterError, match=f"cannot reach the Dask scheduler at "
                       f"{address}"):
        run_batch(corpus, tmp_path / "out", cluster=address)
