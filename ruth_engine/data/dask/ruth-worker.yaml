# Dask settings for workers that run RUTH items, the ones `--cluster local` sets itself
# (ruth_engine/executor.py, WORKER_CONFIG; docs/corpus-scale.md says why). For workers
# started by hand: DASK_CONFIG=<this folder> dask worker tcp://SCHEDULER:8786 ...
distributed:
  worker:
    profile:
      enabled: false  # a statistical profiler sampling every 10 ms takes the GIL
    memory:
      monitor-interval: 1s
  admin:
    tick:
      interval: 1s
    system-monitor:
      interval: 2s
  nanny:
    pre-spawn-environ:
      # unset: the nanny's 65536 turns off glibc's adaptive mmap threshold, and every
      # frame-sized array is then mapped and unmapped afresh
      MALLOC_TRIM_THRESHOLD_: null
