"""Output sinks for results, found by file suffix.

    from gearnet.sinks import write_results, sink_for, SUFFIXES
    write_results(results, "run.rrd")    # Rerun recording (gearnet.sinks.rrd)
    write_results(results, "run.npz")    # plain arrays, read back with Results.load (gearnet.sinks.npz)
    write_results(results, "run.csv")    # a table, one column per channel, units in the header
    write_results(results, "run.parquet", velocities=True)  # the same with units in the metadata (pyarrow)
    write_results(results, "run.zarr")   # a Zarr store, streamed (gearnet.sinks.zarr; gearnet[store])

A sink takes Results alone: everything beyond the samples comes from `results.info`
(gearnet.output.model_info.ModelInfo). The contract (open, write chunks, close atomically, abort) is
gearnet.output.sink.Sink; a sink class registers itself for its suffix when it is defined. The
modules of the built-in sinks are imported only when a sink is asked for, so that `import gearnet`
stays free of rerun, zarr, xarray and pyarrow; a sink whose optional dependency is missing raises
ImportError saying which extra to install.
"""
from __future__ import annotations

import importlib
from pathlib import Path

# suffix -> module that defines (and so registers) its sink class
SINK_MODULES = {".rrd": "gearnet.sinks.rrd.recording", ".npz": "gearnet.sinks.npz", ".csv": "gearnet.sinks.csv",
                ".parquet": "gearnet.sinks.parquet", ".zarr": "gearnet.sinks.zarr"}
SUFFIXES = tuple(SINK_MODULES)

__all__ = ["SUFFIXES", "sink_for", "write_results", "write_recording"]


def sink_class(suffix: str):
    """The Sink subclass registered for a suffix (".rrd"); ValueError naming the supported ones."""
    from ..output.sink import REGISTRY
    key = suffix.lower()
    if key not in REGISTRY and key in SINK_MODULES:
        importlib.import_module(SINK_MODULES[key])
    if key not in REGISTRY:
        supported = [*SUFFIXES, *(s for s in REGISTRY if s not in SUFFIXES)]
        raise ValueError(f"unsupported results format {suffix or '(no suffix)'!r}; use {' or '.join(supported)}")
    return REGISTRY[key]


def sink_for(path, **options):
    """A sink writing `path`, chosen by its suffix; options go to the sink class."""
    return sink_class(Path(path).suffix)(path, **options)


def write_results(results, path, **options) -> Path:
    """Write whole Results to `path` through the sink of its suffix: open, write, close."""
    from ..output.sink import write_all
    return write_all(sink_for(path, **options), results)


def __getattr__(name):
    if name == "write_recording":
        from .rrd.recording import write_recording
        return write_recording
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
