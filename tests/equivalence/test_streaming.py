"""A streamed run (Model.stream: blocks of samples, post-pass per block, into sinks) against the
run held in memory, and its memory against the run's length (issue 9, requirement 10).

Exact equality, no tolerance: the kernel takes its time from the run's step count (t0 + k dt),
so blocks of any size take the same steps, and the post-pass is sample by sample.
"""
from __future__ import annotations

import tracemalloc

import numpy as np
import pytest
from conftest import ROOT

import gearnet
from gearnet.analysis.stream import Collect
from gearnet.output.sink import Sink

BUNDLED = ROOT / "assemblies" / "ren2015_wind_turbine.yaml"
DT, OUTPUT_DT = 1e-5, 5e-5


@pytest.fixture(scope="module")
def model():
    m = gearnet.load(BUNDLED)
    m.simulate(10 * DT, dt=DT, method="rk4", output_dt=DT)  # kernels loaded once
    return m


def same_results(a, b):
    assert np.array_equal(a.time, b.time)
    assert a.dof_names == b.dof_names and a.mesh_names == b.mesh_names
    for key in ("q", "v", "mesh_force", "mesh_dte"):
        assert np.array_equal(getattr(a, key), getattr(b, key)), key
    assert list(a.support_force) == list(b.support_force) and list(a.channels) == list(b.channels)
    for name in a.support_force:
        assert np.array_equal(a.support_force[name], b.support_force[name]), name
    for name in a.channels:
        assert np.array_equal(a.channels[name], b.channels[name]), name


def test_a_streamed_run_equals_the_run_in_memory_sample_for_sample(model, tmp_path):
    whole = model.simulate(0.2, dt=DT, method="rk4", output_dt=OUTPUT_DT)
    store = tmp_path / "run.zarr"
    from gearnet.sinks import sink_for
    summary = model.stream(0.2, [Collect(), sink_for(store)], dt=DT, method="rk4", output_dt=OUTPUT_DT, channels=None,
                           block_samples=777)  # 4001 samples: five full blocks and a part
    assert summary.status == "ok" and summary.samples == len(whole.time) == 4001
    same_results(whole, summary.closed[0])
    same_results(whole, gearnet.open(store))
    assert summary.meta["mesh_contact"] == whole.meta["mesh_contact"]


def test_an_output_interval_that_does_not_divide_the_run(model):
    # 0.10004 s: 10004 steps, output every 5 steps; the last 4 steps give no sample, as before streaming
    whole = model.simulate(0.10004, dt=DT, method="rk4", output_dt=OUTPUT_DT)
    parts = model.stream(0.10004, [Collect()], dt=DT, method="rk4", output_dt=OUTPUT_DT, channels=None,
                         block_samples=64)
    assert len(whole.time) == 2001 and whole.time[-1] == pytest.approx(0.1, rel=1e-12)
    same_results(whole, parts.closed[0])


class Count(Sink):
    """Counts the samples and forgets them."""

    def __init__(self):
        self.path, self.n = None, 0

    def open(self, info, meta):
        self.n = 0

    def write(self, chunk):
        self.n += len(chunk.time)

    def close(self, status):
        return self.n

    def abort(self):
        pass


def traced_peak(run) -> int:
    tracemalloc.start()
    try:
        run()
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def test_the_memory_of_a_streamed_run_does_not_grow_with_its_length(model):
    # Four times the run, the same peak (Python and numpy allocations, tracemalloc) within 20 % and
    # 1 MB: one block at a time. The run held in memory, measured the same way, grows with it: the
    # measurement sees growth when there is some.
    def streamed(t_end):
        return traced_peak(lambda: model.stream(t_end, [Count()], dt=DT, method="rk4", output_dt=OUTPUT_DT,
                                                channels=None, block_samples=200))

    def in_memory(t_end):
        return traced_peak(lambda: model.simulate(t_end, dt=DT, method="rk4", output_dt=OUTPUT_DT))

    short, long = streamed(0.05), streamed(0.2)
    assert long < 1.2 * short + 1e6, (short, long)
    assert in_memory(0.2) > 3 * in_memory(0.05)
