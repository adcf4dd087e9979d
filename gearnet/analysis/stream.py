"""A run streamed into sinks: blocks of states from the integrator become chunks of Results (the
post-pass channels of each block: mesh forces, transmission errors, bearing and shaft loads, load
torques, wind), cut to the selected output channels, and go to every sink as they are computed.
Memory is one block, whatever the run's length.

    summary = stream_run(cm, info, meta, blocks, [sink])      # RunSummary: status, samples, times

`Collect` is the sink of an in-memory run (Model.simulate): it keeps the chunks and joins them.
"""
from __future__ import annotations

import time as wallclock
from dataclasses import dataclass, field

import numpy as np

from ..kernel.laws import apart_fraction
from ..output.results import Results
from ..output.sink import Chunks, Sink, raise_output_error
from .simulate import make_results


@dataclass
class RunSummary:
    """What a streamed run leaves besides its sinks' files."""

    status: str
    samples: int
    t_first: float
    t_last: float
    wall: float  # s of integration, post-pass and writing
    meta: dict = field(default_factory=dict)
    closed: list = field(default_factory=list)  # what each sink's close returned (paths; Collect: the Results)

    @property
    def simulated(self) -> float:
        return self.t_last - self.t_first if self.samples else 0.0


class ContactTally:
    """Per mesh, over the whole run: the fraction of output samples with the teeth apart (inside
    the dead band of the backlash law) and in back-side contact (delta < -b), block by block."""

    def __init__(self, backlash):
        self.backlash = np.asarray(backlash, dtype=float)
        self.n = 0
        self.apart = np.zeros(len(self.backlash))
        self.back = np.zeros(len(self.backlash))

    def add(self, mesh_dte) -> None:
        if mesh_dte is None or not len(mesh_dte):
            return
        n = len(mesh_dte)
        for m, b in enumerate(self.backlash):
            delta = np.ascontiguousarray(mesh_dte[:, m])
            self.apart[m] += n * float(apart_fraction(delta, float(b)))
            self.back[m] += float(np.count_nonzero(delta < -b))
        self.n += n

    def result(self, mesh_names) -> dict:
        n = max(self.n, 1)
        return {name: {"separated": float(self.apart[m] / n), "back_side": float(self.back[m] / n)}
                for m, name in enumerate(mesh_names)}


class Collect(Sink):
    """The in-memory sink: every chunk kept, joined at close (a run's chunks are its own arrays:
    the post-pass copies the states out of the integrator's reused block)."""

    def __init__(self):
        self.path = None

    def open(self, info, meta: dict) -> None:
        self.info, self.meta, self.chunks = info, dict(meta or {}), Chunks()

    def write(self, chunk: Results) -> None:
        self.chunks.add(chunk)

    def close(self, status: str) -> Results:  # the Results, not a path: nothing is written
        return self.chunks.joined(self.info, self.meta, status)

    def abort(self) -> None:
        self.chunks = Chunks()


def stream_run(cm, info, meta, blocks, sinks, select=None) -> RunSummary:
    """Integrate through `blocks` (an iterable of (times, Y) with a `status` once exhausted:
    gearnet.analysis.simulate.RK4Blocks) into every sink: open, a chunk per block, close. `select`
    (Results chunk -> Results) cuts a chunk to the output channels. On any exception every sink is
    aborted and the error raised. meta["mesh_contact"] of the summary: ContactTally's figures."""
    started = wallclock.perf_counter()
    tally = ContactTally(cm.kernel.mesh_backlash)
    opened, closed, samples, t_first, t_last, mesh_names = [], [], 0, 0.0, 0.0, []
    sink = None  # the sink being called: an OSError of its write names its path
    try:
        for sink in sinks:
            sink.open(info, meta)
            opened.append(sink)
        sink = None
        for times, Y in blocks:
            chunk = make_results(cm, times, Y, "ok", meta)
            chunk.info = info
            mesh_names = chunk.mesh_names
            tally.add(chunk.mesh_dte)
            if select is not None:
                chunk = select(chunk)
            if len(times):
                t_first = float(times[0]) if samples == 0 else t_first
                t_last = float(times[-1])
                samples += len(times)
            for sink in opened:
                sink.write(chunk)
            sink = None
        status = getattr(blocks, "status", "ok")
        summary_meta = dict(meta, mesh_contact=tally.result(mesh_names))
        if getattr(blocks, "stats", None) is not None:  # an error-controlled run: steps, rejected, h min/max
            summary_meta["integrator"] = dict(blocks.stats)
        for sink in opened:
            closed.append(sink.close(status))
    except BaseException as exc:
        for other in opened[len(closed):]:  # a sink that closed keeps its file
            other.abort()
        if sink is not None:
            raise_output_error(sink, exc)
        raise
    return RunSummary(status, samples, t_first, t_last, wallclock.perf_counter() - started, summary_meta, closed)
