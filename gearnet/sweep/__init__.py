"""Sweeps: many cases of one assembly, run on Dask distributed (`gearnet sweep SWEEP.yaml`).

Modules: spec (the sweep file), case (a case's resolved inputs and hash), task (one case on a
worker: simulate, reduce to a row), channels (channel names and their statistics), run (the
driver: the cluster, the tasks, the rows as they complete), progress (the progress line), table
(the Parquet table; `gearnet.open_sweep`), deps (the optional dependencies).

Importing this package imports neither dask nor pandas; running a sweep needs the `sweep` extra
(`pip install 'gearnet[sweep]'`: dask[distributed], pandas, pyarrow).
"""
from __future__ import annotations

__all__ = ["load_sweep", "open_sweep", "run_sweep"]


def __getattr__(name):
    if name == "run_sweep":
        from .run import run_sweep
        return run_sweep
    if name == "load_sweep":
        from .spec import load_sweep
        return load_sweep
    if name == "open_sweep":
        from .table import open_sweep
        return open_sweep
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
