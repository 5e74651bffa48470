"""The Dask settings shipped for hand-started workers are those `--cluster local` sets."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import dask.config

import ruth_engine
from ruth_engine.executor import WORKER_CONFIG

SHIPPED = Path(ruth_engine.__file__).parent / "data" / "dask"


def test_the_shipped_worker_config_is_the_local_clusters() -> None:
    shipped = dask.config.collect([str(SHIPPED)], env={})
    for key, value in WORKER_CONFIG.items():
        assert dask.config.get(key, default="<unset>", config=shipped) == value, key
    assert dask.config.get("distributed.nanny.pre-spawn-environ", config=shipped) == {
        "MALLOC_TRIM_THRESHOLD_": None}


def test_a_nanny_given_it_starts_workers_without_the_trim_threshold() -> None:
    """As `DASK_CONFIG=... dask worker` reads it: merged over Dask's own defaults."""
    environ = subprocess.run(
        [sys.executable, "-c", "from distributed.nanny import _get_env_variables as g; "
         "print(sorted(g('distributed.nanny.pre-spawn-environ')))"],
        env=dict(os.environ, DASK_CONFIG=str(SHIPPED)), capture_output=True, text=True,
        check=True).stdout
    assert "OMP_NUM_THREADS" in environ  # Dask's defaults are still there
    assert "MALLOC_TRIM_THRESHOLD_" not in environ
