"""A run streamed into sinks: blocks of states from the integrator become chunks of Results (the
post-pass channels of each block: mesh forces, transmission errors, bearing and shaft loads, load
torques, wind), cut to the selected output channels, and go to every sink as they are computed:
on one output thread per run (gearnet.output.background), beside the integration of the next
blocks. Memory is a few blocks, whatever the run's length.

    summary = stream_run(cm, info, meta, blocks, [sink])      # RunSummary: status, samples, times

`Collect` is the sink of an in-memory run (Model.simulate): it keeps the chunks and joins them.
"""
from __future__ import annotations

import time as wallclock
from dataclasses import dataclass, field

import numpy as np

from ..blas_threads import one_blas_thread  # the post-pass's small products: see there
from ..kernel.laws import apart_fraction
from ..output.background import OutputThread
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
    split: dict = field(default_factory=dict)  # CPU s of each part (stream_run): integration, post-pass, write, close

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


def stream_run(cm, info, meta, blocks, sinks, select=None, background=True) -> RunSummary:
    """Integrate through `blocks` (an iterable of (times, Y) with a `status` once exhausted:
    gearnet.analysis.simulate.RK4Blocks) into every sink: open, a chunk per block, close. `select`
    (Results chunk -> Results) cuts a chunk to the output channels. On any exception every sink is
    aborted and the error raised. meta["mesh_contact"] of the summary: ContactTally's figures.

    background: each block's post-pass, tally and writes run on one output thread per run
    (gearnet.output.background), a copy of the block queued while the integrator goes on; False
    (an in-memory run, one block): in this thread, without the copy. The summary's `split` holds the
    CPU seconds of each part, in the thread that ran it: integration, post-pass (with the tally and the cut
    to the output channels), each sink's writes and close (a sink's own threads not counted)."""
    if background:
        with one_blas_thread():
            return _stream(cm, info, meta, blocks, sinks, select, background)
    return _stream(cm, info, meta, blocks, sinks, select, background)


def _stream(cm, info, meta, blocks, sinks, select, background) -> RunSummary:
    started = wallclock.perf_counter()
    feed = _Feed(cm, info, meta, select, len(sinks))
    opened, closed, worker = [], [], None
    sink = None  # the sink being called: an OSError of its write names its path
    try:
        for sink in sinks:
            sink.open(info, meta)
            opened.append(sink)
        sink = None
        feed.sinks = opened
        worker = OutputThread(feed.handle) if background else None
        source = iter(blocks)
        while True:
            cpu = wallclock.thread_time()
            block = next(source, None)
            feed.split["integration"] += wallclock.thread_time() - cpu
            if block is None:
                break
            recorded = getattr(blocks, "recorded", None)  # what the kernel kept for the post-pass (RK4Blocks)
            if worker is None:
                feed.handle((*block, recorded))
            else:  # the integrator reuses its block: the thread gets a copy
                worker.put((block[0], np.array(block[1]),
                            None if recorded is None else {k: np.array(v) for k, v in recorded.items()}))
        if worker is not None:
            worker.finish()
        status = getattr(blocks, "status", "ok")
        summary_meta = dict(meta, mesh_contact=feed.tally.result(feed.mesh_names))
        if getattr(blocks, "stats", None) is not None:  # an error-controlled run: steps, rejected, h min/max
            summary_meta["integrator"] = dict(blocks.stats)
        for i, sink in enumerate(opened):
            cpu = wallclock.thread_time()
            closed.append(sink.close(status))
            feed.split["close"][i] = wallclock.thread_time() - cpu
    except BaseException as exc:
        if worker is not None:
            worker.stop()  # no write still running while the sinks abort
        for other in opened[len(closed):]:  # a sink that closed keeps its file
            other.abort()
        failed = feed.writing if feed.writing is not None else sink
        if failed is not None:
            raise_output_error(failed, exc)
        raise
    return RunSummary(status, feed.samples, feed.t_first, feed.t_last, wallclock.perf_counter() - started,
                      summary_meta, closed, feed.split)


class _Feed:
    """What each block becomes (on the output thread): its Results chunk (the post-pass), the
    contact tally, the cut to the output channels, a write to every sink; the run's counts."""

    def __init__(self, cm, info, meta, select, n_sinks):
        self.cm, self.info, self.meta, self.select = cm, info, meta, select
        self.tally = ContactTally(cm.kernel.mesh_backlash)
        self.sinks, self.writing = [], None  # writing: the sink being written (its errors name its path)
        self.samples, self.t_first, self.t_last, self.mesh_names = 0, 0.0, 0.0, []
        self.split = {"integration": 0.0, "post-pass": 0.0, "write": [0.0] * n_sinks, "close": [0.0] * n_sinks}

    def handle(self, block) -> None:
        times, Y, recorded = block
        cpu = wallclock.thread_time()
        chunk = make_results(self.cm, times, Y, "ok", self.meta, recorded)
        chunk.info = self.info
        self.mesh_names = chunk.mesh_names
        self.tally.add(chunk.mesh_dte)
        if self.select is not None:
            chunk = self.select(chunk)
        if len(times):
            self.t_first = float(times[0]) if self.samples == 0 else self.t_first
            self.t_last = float(times[-1])
            self.samples += len(times)
        self.split["post-pass"] += wallclock.thread_time() - cpu
        for i, sink in enumerate(self.sinks):
            self.writing = sink
            cpu = wallclock.thread_time()
            sink.write(chunk)
            self.split["write"][i] += wallclock.thread_time() - cpu
        self.writing = None
