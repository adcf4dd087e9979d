"""The Python driver of a batch (gearnet.analysis.simulate_batch, issue 18 requirements 6 and 8):
B cases integrated together give each case the blocks, results and status of its single run (to
rounding: the batched kernel sums a state's forces in another order than the single one; padded to
whole vectors, a case is bit-equal in batches of any size); a
lane that diverges or whose sink fails ends alone; models that cannot share a kernel are refused
naming the key."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import gearnet
from gearnet.analysis.simulate import RK4Blocks
from gearnet.analysis.simulate_batch import BatchRK4Blocks, CasesDiffer, stream_batch
from gearnet.analysis.stream import Collect
from gearnet.kernel.batch import BatchMismatch
from gearnet.run_settings import resolve_run_settings

ROOT = Path(__file__).resolve().parents[2]
PAIR = ROOT / "assemblies" / "helical_pair.yaml"
DT, OUTPUT_DT = 2e-5, 4e-5
# gear 4 at 0.2 kg: its bearing's mode is beyond rk4's stability limit at DT, so the case runs away
# at 0.36 ms (sample 9 of OUTPUT_DT), in the third block of 4 samples
UNSTABLE = ["bodies.gear4.mass=0.2 kg"]
# Of an entry's range over the run: the rounding of the batched kernel's reassociated sums (1e-13
# measured over 50 ms of these cases) with room for its growth, far below rk4's own error (its
# step error at DT is ~1e-6 of the motion here, tests/equivalence/test_integrators.py).
ROUNDING = 1e-9


def pair(*overrides):
    return gearnet.load(PAIR, overrides=list(overrides))


@pytest.fixture(scope="module")
def models():
    return [pair(), pair("loads.input.value=60 kN*m"), pair(*UNSTABLE), pair("connectors.mesh34.damping_ratio=0.08")]


def single_blocks(model, t_end, block_samples):
    blocks = RK4Blocks(model.compiled, model.initial_state(), t_end, DT, OUTPUT_DT, block_samples=block_samples)
    return [(t.copy(), Y.copy()) for t, Y in blocks], blocks.status


def test_each_lane_gets_the_blocks_and_status_of_its_single_run(models):
    t_end, rows = 2e-3 + DT, 4  # a step past the last output sample: RK4Blocks' tail steps
    batch = BatchRK4Blocks([m.compiled for m in models], [m.initial_state() for m in models], t_end, DT, OUTPUT_DT,
                           block_samples=rows)
    lanes = [[] for _ in models]
    for blocks in batch:
        for b, (t, Y) in blocks.items():
            lanes[b].append((t.copy(), Y.copy()))
    for b, model in enumerate(models):
        expected, status = single_blocks(model, t_end, rows)
        assert batch.status[b] == status
        assert [len(t) for t, _ in lanes[b]] == [len(t) for t, _ in expected]  # the same chunking
        span = np.ptp(np.concatenate([Y for _, Y in expected]), axis=0)
        for (t, Y), (t1, Y1) in zip(lanes[b], expected):
            assert np.array_equal(t, t1)
            assert (np.abs(Y - Y1) <= ROUNDING * span).all()
    assert batch.status[2] == "diverged at t = 0.00036 s: gear4.y ran away (beyond 1 m or 1e4 rad)"
    assert [s for i, s in enumerate(batch.status) if i != 2] == ["ok"] * 3
    assert [len(t) for t, _ in lanes[2]] == [4, 4, 2]  # the start and nine samples, the last the offending one
    assert sum(len(t) for t, _ in lanes[0]) == 51
    for others in ([], [3], [3, 1, 2, 1, 3]):  # in batches of 1, 2 and 6: bit for bit the same (LANE_PAD)
        chosen = [models[0]] + [models[k] for k in others]
        again = BatchRK4Blocks([m.compiled for m in chosen], [m.initial_state() for m in chosen], t_end, DT,
                               OUTPUT_DT, block_samples=rows)
        first = [Y.copy() for blocks in again for b, (_, Y) in blocks.items() if b == 0]
        assert len(first) == len(lanes[0]) and all(np.array_equal(Y, Y1) for Y, (_, Y1) in zip(first, lanes[0]))


def close(got, want):
    """Equal within ROUNDING of each column's range over the run (NaN where the other is NaN)."""
    got, want = np.asarray(got, dtype=float), np.asarray(want, dtype=float)
    assert got.shape == want.shape and (np.isnan(got) == np.isnan(want)).all()
    span = np.nanmax(want, axis=0) - np.nanmin(want, axis=0) if want.size else 0.0
    assert (np.nan_to_num(np.abs(got - want)) <= ROUNDING * span).all()


def test_the_streamed_results_equal_the_single_runs_and_a_failing_lane_ends_alone(models):
    settings = resolve_run_settings(None, {"t_end": 2e-3, "dt": DT, "output_dt": OUTPUT_DT, "method": "rk4"})

    class Broken(Collect):
        def write(self, chunk):
            raise RuntimeError("the disk is full")

    sinks = [[Collect()], [Collect()], [Collect()], [Broken()]]
    out = stream_batch(models, sinks, settings, channels=None, block_samples=8)
    assert isinstance(out[3], RuntimeError) and "the disk is full" in str(out[3])
    for b in (0, 1, 2):
        alone = models[b].stream(settings.t_end, [Collect()], channels=None, settings=settings, block_samples=8)
        got, want = out[b].closed[0], alone.closed[0]
        assert out[b].status == alone.status and out[b].samples == alone.samples
        assert np.array_equal(got.time, want.time)
        close(got.q, want.q)
        close(got.mesh_force, want.mesh_force)
        assert got.channels.keys() == want.channels.keys() and got.support_force.keys() == want.support_force.keys()
        for name in want.channels:
            close(got.channels[name], want.channels[name])
        for name in want.support_force:
            close(got.support_force[name], want.support_force[name])
    assert out[2].status.startswith("diverged at t = 0.00036 s") and out[0].status == out[1].status == "ok"


def test_models_that_cannot_share_a_kernel_are_refused_with_the_key(models, tmp_path):
    other = pair("connectors.mesh34.slices=3", "loads.input.value=70 kN*m")
    settings = resolve_run_settings(None, {"t_end": 1e-3, "dt": DT, "output_dt": OUTPUT_DT, "method": "rk4"})
    with pytest.raises(CasesDiffer) as exc:
        stream_batch([models[0], other], [[Collect()], [Collect()]], settings)
    # the mesh's slices, not the load (a value the lanes may differ in), named first
    assert str(exc.value).startswith("connectors.mesh34.slices: 3 in case 1, absent in case 0: they cannot share a "
                                     "batched kernel (kernel array mesh_slices: ")
    assert exc.value.key == "connectors.mesh34.slices" and exc.value.array_name == "mesh_slices"
    sliced = tmp_path / "sliced.yaml"  # written in a file: located there
    text = PAIR.read_text().replace("varying_stiffness: rectangular", "varying_stiffness: rectangular\n    slices: 3")
    sliced.write_text(text)
    line = next(i for i, t in enumerate(text.splitlines(), start=1) if "slices: 3" in t)
    with pytest.raises(CasesDiffer) as exc:
        stream_batch([models[0], gearnet.load(sliced)], [[Collect()], [Collect()]], settings, labels=["base", "sliced"])
    assert str(exc.value).startswith(f"{sliced}:{line}: connectors.mesh34.slices: 3 in sliced, absent in base: ")
    with pytest.raises(BatchMismatch):  # the kernel's own error, below the driver
        BatchRK4Blocks([models[0].compiled, other.compiled], [models[0].initial_state(), other.initial_state()],
                       1e-3, DT)
    with pytest.raises(ValueError, match="a batch runs one of the methods dopri5, tsit5, rk4, not RK45"):
        stream_batch(models[:2], [[Collect()], [Collect()]], resolve_run_settings(None, {"t_end": 1e-3,
                                                                                         "method": "RK45"}))
