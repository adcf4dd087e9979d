"""Output sinks for results: files meant for viewers.

`write_recording(model, results, path)` writes a Rerun .rrd (gearnet.sinks.rerun_sink). rerun is
imported only when a sink is used, so `import gearnet` stays free of it.
"""
from __future__ import annotations

__all__ = ["write_recording"]


def __getattr__(name):
    if name == "write_recording":
        from .rerun_sink import write_recording
        return write_recording
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
