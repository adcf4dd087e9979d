"""The error-controlled pairs in a batch (gearnet.kernel.batch.dopri, gearnet.analysis.batch_dopri;
issue 18, requirements 6 and 8): one step size for the batch, the error norm the largest of its
lanes', the breakpoints of every lane; each case within its method's tolerance of its exact
solution, as its run alone is; a lane that fails stops alone.

Tolerances, measured on the helical pair over 5 ms at rtol 1e-6 (dopri5): a run alone deviates from
the reference (dopri5 at rtol 1e-10) by 2e-6 to 4.2e-5 of each entry's range over the run (the
largest, an angular velocity or gear 4's axial motion), and a run whose steps differ (a start
perturbed at rounding level: the accelerations at the static equilibrium are rounding noise, and
they set the first step) by up to 1.3e-4. A batched lane's steps are those of its batch (measured:
1.5e-6 to 3.5e-5): TOLERANCE is ten times the largest.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import gearnet
from gearnet.analysis.batch_dopri import BatchDopriBlocks
from gearnet.analysis.simulate import DopriBlocks, divergence_limits
from gearnet.analysis.simulate_batch import stream_batch
from gearnet.analysis.stream import Collect
from gearnet.kernel import dopri
from gearnet.kernel.batch.dopri import dopri_batch_chunk, next_breakpoint
from gearnet.kernel.mesh import next_breakpoint as next_breakpoint_alone
from gearnet.kernel.rk4 import OK, RUNAWAY
from gearnet.run_settings import resolve_run_settings

ROOT = Path(__file__).resolve().parents[2]
PAIR = ROOT / "assemblies" / "helical_pair.yaml"
T_END, OUTPUT_DT, RTOL = 5e-3, 4e-5, 1e-6
TOLERANCE = 1.3e-3  # of an entry's range over the run (module docstring)
# "fast" the most demanding (530 steps alone, 365-426 the others); "sharp" the sharp wave: breakpoints
CASES = {"base": [], "load": ["loads.input.value=60 kN*m"], "fast": ["speed.value=1500 rpm"],
         "sharp": ["connectors.mesh34.edge=sharp"]}


@pytest.fixture(scope="module")
def models():
    return {k: gearnet.load(PAIR, overrides=o) for k, o in CASES.items()}


def alone(model, rtol=RTOL):
    blocks = DopriBlocks(model.compiled, model.initial_state(), T_END, OUTPUT_DT, rtol=rtol)
    Y = np.concatenate([y.copy() for _, y in blocks])
    return Y, blocks.status, blocks.stats


@pytest.fixture(scope="module")
def references(models):
    return {k: alone(m, 1e-10)[0] for k, m in models.items()}


def batched(models, rows=16, y0s=None):
    blocks = BatchDopriBlocks([m.compiled for m in models], y0s or [m.initial_state() for m in models], T_END,
                              OUTPUT_DT, rtol=RTOL, block_samples=rows)
    lanes = [[] for _ in models]
    for out in blocks:
        for b, (t, Y) in out.items():
            lanes[b].append((t.copy(), Y.copy()))
    return lanes, blocks


def deviation(Y, reference) -> float:
    span = np.ptp(reference, axis=0)
    return float((np.abs(Y - reference) / np.where(span > 0, span, 1.0)).max())


def test_each_lane_is_within_its_tolerance_and_the_steps_are_its_most_demanding_lanes(models, references):
    names = list(models)
    lanes, blocks = batched([models[k] for k in names])
    assert blocks.status == ["ok"] * len(names)
    for b, k in enumerate(names):
        Y = np.concatenate([y for _, y in lanes[b]])
        Ya, status, _ = alone(models[k])
        assert Y.shape == Ya.shape == references[k].shape and status == "ok"
        assert deviation(Ya, references[k]) < TOLERANCE / 10  # the run alone (module docstring)
        assert deviation(Y, references[k]) < TOLERANCE
        times = np.concatenate([t for t, _ in lanes[b]])
        assert np.array_equal(times, np.concatenate([t for t, _ in DopriBlocks(
            models[k].compiled, models[k].initial_state(), T_END, OUTPUT_DT, rtol=RTOL, block_samples=16)]))
    # every lane's error within its tolerance at each step: at least as many steps as the most demanding
    # lane alone (a few per cent fewer may come of another step sequence), the sharp lane's breakpoints
    most = max(alone(m)[2]["steps"] for m in models.values())
    assert blocks.stats["steps"] >= 0.95 * most
    assert blocks.stats["breakpoint_steps"] == alone(models["sharp"])[2]["breakpoint_steps"] > 0
    assert [len(t) for t, _ in lanes[0]] == [16] * 7 + [14]  # blocks of 16 rows, as DopriBlocks chunks them


def test_the_breakpoints_are_the_earliest_of_every_lane(models):
    from gearnet.kernel.batch import stack_kernel_data
    sharp = [models["sharp"], gearnet.load(PAIR, overrides=CASES["sharp"] + ["speed.value=600 rpm"]), models["base"]]
    kernels = [m.compiled.kernel for m in sharp]
    data = stack_kernel_data(kernels)
    for t in np.random.default_rng(5).uniform(0.0, 0.05, 200):
        assert next_breakpoint(data, t) == min(next_breakpoint_alone(k, t) for k in kernels)
    assert next_breakpoint(stack_kernel_data([models["base"].compiled.kernel]), 0.01) == math.inf


def test_a_lane_that_fails_stops_alone(models, references):
    """A start that is not finite: its error norm is NaN, its steps collapse and it stops there as it
    would alone (the step below the rounding of t); the other lanes go on, within their tolerance."""
    base = models["base"]
    bad = base.initial_state().copy()
    bad[3] = np.nan
    starts = [base.initial_state(), bad, models["load"].initial_state()]
    lanes, blocks = batched([base, base, models["load"]], y0s=starts)
    _, status, _ = alone_with_start(base, bad)
    assert blocks.status[1] == status == "diverged at t = 0 s: the step size fell below the rounding of t"
    assert [len(t) for t, _ in lanes[1]] == [1]  # its start sample only
    assert blocks.status[0] == blocks.status[2] == "ok"
    assert deviation(np.concatenate([y for _, y in lanes[0]]), references["base"]) < TOLERANCE
    assert deviation(np.concatenate([y for _, y in lanes[2]]), references["load"]) < TOLERANCE


def alone_with_start(model, y0):
    blocks = DopriBlocks(model.compiled, y0, T_END, OUTPUT_DT, rtol=RTOL)
    return [y.copy() for _, y in blocks], blocks.status, blocks.stats


def test_the_kernel_stops_a_lane_at_its_first_sample_beyond_its_limits(models):
    """The loop returns as the lane stops, the offending sample written; the other lane goes on."""
    m = models["base"]
    blocks = BatchDopriBlocks([m.compiled, m.compiled], [m.initial_state()] * 2, T_END, OUTPUT_DT, rtol=RTOL)
    y = blocks.y.copy()
    P, width = blocks.padded, y.shape[0]
    limit = np.ascontiguousarray(np.stack([divergence_limits(m.compiled, y[:, 0])] * P, axis=1))
    limit[:, 1] = 1e-30  # lane 1: any motion runs away
    state, stats = dopri.start_state(0.0)
    out = np.empty((50, width, P))
    out[0] = y
    work = np.zeros((blocks.tableau[0].shape[0] + 3, width, P))
    status, bad = np.array([OK, OK] + [99] * (P - 2)), np.full(P, -1)
    count = dopri_batch_chunk(blocks.data, y, state, stats, blocks.tableau, blocks.atol, RTOL, 0.0, OUTPUT_DT,
                              blocks.n_samples, blocks.t_stop, blocks.h_max, out, 1, limit, work, status, bad)
    assert count == 2 and status[1] == RUNAWAY and bad[1] >= 0 and status[0] == OK
    assert np.abs(out[1, :, 1]).max() > 0 and np.array_equal(out[1, :, 0], out[1, :, 1])
    count = dopri_batch_chunk(blocks.data, y, state, stats, blocks.tableau, blocks.atol, RTOL, 0.0, OUTPUT_DT,
                              blocks.n_samples, blocks.t_stop, blocks.h_max, out, count, limit, work, status, bad)
    assert count == out.shape[0] and status[0] == OK  # lane 0 on to a full buffer
    assert (out[2:count, :, 1] == out[2, :, 1]).all()  # lane 1 frozen: its state repeated
    shape = r"dopri_batch_chunk: work must be C-contiguous of shape \(10, 16, 4\), got \(9, 16, 4\)"
    with pytest.raises(ValueError, match=shape):  # compiled without bounds checks: refused before
        dopri_batch_chunk(blocks.data, y, state, stats, blocks.tableau, blocks.atol, RTOL, 0.0, OUTPUT_DT,
                          blocks.n_samples, blocks.t_stop, blocks.h_max, out, 0, limit, work[:9], status, bad)


def test_stream_batch_runs_the_pairs_with_their_step_statistics(models, references):
    settings = resolve_run_settings(None, {"t_end": T_END, "output_dt": OUTPUT_DT, "method": "tsit5", "rtol": RTOL})
    cases = [models["base"], models["fast"]]
    out = stream_batch(cases, [[Collect()], [Collect()]], settings, channels=None)
    for summary, model in zip(out, cases):
        single = model.stream(settings.t_end, [Collect()], channels=None, settings=settings)
        assert summary.status == single.status == "ok" and summary.samples == single.samples
        assert summary.meta["integrator"] == out[0].meta["integrator"]  # the batch's steps, shared
        assert summary.meta["integrator"]["steps"] >= 0.95 * single.meta["integrator"]["steps"]
        got, want = summary.closed[0], single.closed[0]
        assert np.array_equal(got.time, want.time)
        span = np.ptp(want.q, axis=0)
        assert (np.abs(got.q - want.q) <= 2 * TOLERANCE * np.where(span > 0, span, 1.0)).all()
