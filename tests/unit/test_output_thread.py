"""A run's output thread (gearnet/output/background.py, used by gearnet.analysis.stream.stream_run):
the items handled in order, at most `depth` queued, a handler's error raised in the caller's thread
(by put or finish), stop() dropping what waits; a streamed run's files equal to those of a run
written in this thread; a sink that fails on the thread aborts every sink and the error names it;
the summary's split of the run's work."""
from __future__ import annotations

import threading
from pathlib import Path

import numpy as np
import pytest

import gearnet
from gearnet.analysis.stream import Collect
from gearnet.output.background import OutputThread

ROOT = Path(__file__).resolve().parents[2]
THREE_STAGE = ROOT / "assemblies" / "three_stage_linear.yaml"


def test_items_are_handled_in_order_and_the_queue_is_bounded():
    seen, gate, most = [], threading.Event(), [0]
    worker = OutputThread(lambda i: (gate.wait(), seen.append(i)), depth=2)
    done = threading.Thread(target=lambda: [worker.put(i) for i in range(6)])
    done.start()
    for _ in range(50):
        most[0] = max(most[0], worker.items.qsize())
        done.join(0.01)
    assert done.is_alive() and most[0] <= 2  # the producer waits: 2 queued, 1 being handled
    gate.set()
    done.join()
    worker.finish()
    assert seen == list(range(6)) and not worker.thread.is_alive()


def test_an_error_of_the_handler_is_raised_in_the_caller():
    def handle(i):
        if i == 1:
            raise KeyError("no such channel")
    worker = OutputThread(handle)
    worker.put(0)
    worker.put(1)
    with pytest.raises(KeyError, match="no such channel"):
        for i in range(2, 100):  # a put after the failure raises it, or finish does
            worker.put(i)
        worker.finish()
    worker.stop()
    assert not worker.thread.is_alive()


def test_stop_drops_what_waits():
    seen, gate = [], threading.Event()
    worker = OutputThread(lambda i: (gate.wait(), seen.append(i)), depth=3)
    for i in range(3):
        worker.put(i)
    threading.Timer(0.05, gate.set).start()
    worker.stop()
    assert len(seen) <= 1 and not worker.thread.is_alive()


@pytest.fixture(scope="module")
def model():
    return gearnet.load(THREE_STAGE)


def test_a_streamed_run_equals_one_written_in_this_thread(model):
    settings = model.run_settings(0.03, dt=1e-5, output_dt=1e-4, method="rk4")
    kept = model.stream(None, [Collect()], channels=None, settings=settings, block_samples=37).closed[0]
    whole = model.simulate(settings=settings)
    assert np.array_equal(kept.time, whole.time) and np.array_equal(kept.q, whole.q)
    assert np.array_equal(kept.mesh_force, whole.mesh_force)
    assert all(np.array_equal(kept.support_force[k], f) for k, f in whole.support_force.items())


class Failing(Collect):
    def __init__(self, after):
        super().__init__()
        self.after, self.aborted = after, False

    def write(self, chunk):
        if self.chunks.n >= self.after:
            raise RuntimeError("the disk is gone")
        super().write(chunk)

    def abort(self):
        self.aborted = True
        super().abort()


def test_a_sink_failing_on_the_thread_aborts_every_sink(model):
    settings = model.run_settings(0.03, dt=1e-5, output_dt=1e-4, method="rk4")
    good, bad = Failing(10**9), Failing(50)
    with pytest.raises(RuntimeError, match="the disk is gone"):
        model.stream(None, [good, bad], channels=None, settings=settings, block_samples=37)
    assert good.aborted and bad.aborted


def test_the_summary_splits_the_work(model):
    settings = model.run_settings(0.02, dt=1e-5, output_dt=1e-4, method="rk4")
    split = model.stream(None, [Collect(), Collect()], channels=None, settings=settings, block_samples=50).split
    assert set(split) == {"integration", "post-pass", "write", "close"}
    assert len(split["write"]) == len(split["close"]) == 2


def blas_threads() -> list:
    from threadpoolctl import threadpool_info
    return [p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"]


class BlasSeen(Collect):
    """Records BLAS's thread count at each write (on the output thread)."""

    def __init__(self):
        super().__init__()
        self.seen = []

    def write(self, chunk):
        self.seen.append(blas_threads())
        super().write(chunk)


def test_blas_is_on_one_thread_while_a_run_streams_and_restored_after(model):
    from gearnet.blas_threads import one_blas_thread
    before = blas_threads()
    sink = BlasSeen()
    settings = model.run_settings(0.01, dt=1e-5, output_dt=1e-4, method="rk4")
    model.stream(None, [sink], channels=None, settings=settings, block_samples=30)
    assert sink.seen and all(s == [1] * len(before) for s in sink.seen)
    assert blas_threads() == before
    # runs that overlap (the lanes of a batch, on threads): the last to end lifts the limit
    first, second = one_blas_thread(), one_blas_thread()
    first.__enter__()
    second.__enter__()
    first.__exit__(None, None, None)
    assert blas_threads() == [1] * len(before)
    second.__exit__(None, None, None)
    assert blas_threads() == before
