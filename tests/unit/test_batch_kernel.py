"""The batched kernel (gearnet.kernel.batch, issue 18 requirement 6): B cases of one model in one
state array (2n, B) give, lane by lane, the runs of the scalar kernel (gearnet.kernel.rk4.rk4_chunk).

Models that exercise every block: the bundled Ren et al. (2015) turbine (meshes with transmission
error, three-row rolling bearings of one and two rows, unbalance, gravity seen from turning carrier
frames, a wind torque series), the NREL 5 MW gearbox (a constant-power law, thirteen meshes), and two
small ones made here: a helical pair on bending beam shafts (the consistent mass's Cholesky factor,
a mesh in slices with backlash, the sharp rectangular stiffness wave and runout) and a tilting shaft
on a cylindrical roller and a tapered roller pair (the five-row block), with unbalance, gravity, a
torsional coupling with free play to a generator with a speed law. Lanes differ in loads, speeds
and wind seeds.

Tolerance: LANE_RTOL of each state entry's largest magnitude over the run (0 means bit-equal).
"""
from __future__ import annotations

import numpy as np
import pytest
import yaml
from conftest import ROOT

import gearnet
from gearnet.analysis.simulate import divergence_limits
from gearnet.kernel.batch import BatchMismatch, rk4_batch_chunk, stack_kernel_data
from gearnet.kernel.rk4 import NOT_FINITE, OK, RUNAWAY, rk4_chunk, rk4_scratch

# The batched kernel evaluates the scalar kernel's formulas in the same order, lane by lane, but both
# force sums are compiled with reassociation allowed (gearnet.kernel.flags.FASTMATH): the compiler sums
# a stiffness row or a bearing's elements in an order of its choosing, not the same in the scalar
# code (vectorised along the row) and the batched one (vectorised across the lanes). One force
# evaluation differs by round-off (measured up to 2e-14 of the largest force: the beam model's CSR
# rows, the five-row bearings' sums), which 120 steps grow to about 1e-12 of a state entry's range;
# the bound leaves a factor of 1000 for that growth and none for a wrong term.
LANE_RTOL = 1e-9
STEPS = 120  # per model: a few mesh periods of the fastest mesh at the models' own steps
DECIMATION = 7  # output every 7 steps: chunks of 50 and 70 steps do not end on output samples
CHUNKS = (50, 70)


def beams_pair():
    """A helical pair on beam shafts (consistent mass), its mesh in 3 slices with backlash, the sharp
    rectangular wave and a runout of gear 3."""
    doc = yaml.safe_load((ROOT / "tests/models/helical_pair_on_beams.yaml").read_text())
    doc["connectors"]["mesh34"].update(slices=3, backlash="20 um", varying_stiffness="rectangular", edge="sharp")
    doc["bodies"]["gear3"]["runout"] = "3 um"
    return doc


def tilting_shaft():
    """A shaft that tilts (x, y, z, rx, ry, theta) on a cylindrical roller bearing and a tapered
    roller pair (five rows each), unbalanced, under gravity, coupled with free play to a generator
    whose torque is a speed law (balanced)."""
    body = {"type": "Inertia", "mass": "200 kg", "inertia": "2 kg*m^2", "diametral_inertia": "8 kg*m^2",
            "length": "1 m", "dofs": ["x", "y", "z", "rx", "ry", "theta"], "eccentricity": "50 um"}
    crb = {"type": "RollingBearing", "kind": "cylindrical_roller", "body": "shaft", "elements": 16, "at": "-0.4 m",
           "element_diameter": "30 mm", "pitch_diameter": "250 mm", "roller_length": "40 mm", "clearance": "5 um"}
    trb = {"type": "RollingBearing", "kind": "tapered_roller", "body": "shaft", "elements": 18, "at": "0.4 m",
           "element_diameter": "28 mm", "pitch_diameter": "240 mm", "roller_length": "35 mm",
           "contact_angle": "15 deg", "rows": 2, "row_spacing": "80 mm", "axial_clearance": "-10 um"}
    coupling = {"type": "TorsionalCoupling", "between": ["shaft", "gen"], "stiffness": "2e5 N*m/rad",
                "damping": "50 N*m*s/rad", "dead_band": "0.01 deg"}
    return {"name": "tilting_shaft", "options": {"gravity": "on"}, "speed": {"body": "shaft", "value": "600 rpm"},
            "bodies": {"shaft": body, "gen": {"type": "Inertia", "inertia": "1 kg*m^2"}},
            "connectors": {"crb": crb, "trb": trb, "cp": coupling},
            "loads": {"in": {"type": "Torque", "body": "shaft", "value": "300 N*m", "sense": "driving"},
                      "g": {"type": "GeneratorTorque", "body": "gen", "k": "balance"}}}


WIND_REN = "loads.rotor_torque.wind"
# model -> (source, dt, the overrides of each lane). The NREL 5 MW's lanes stay at or above rated wind,
# where its generator is a constant-power law (below, a speed law: another structure).
MODELS = {
    "ren2015": (ROOT / "assemblies/ren2015_wind_turbine.yaml", 1e-5, [
        {}, {f"{WIND_REN}.mean": "10 m/s", f"{WIND_REN}.seed": 3, "speed.value": "15 rpm"},
        {f"{WIND_REN}.mean": "14 m/s", f"{WIND_REN}.seed": 7, "speed.value": "19 rpm"}]),
    "nrel5mw": (ROOT / "assemblies/nrel5mw_reference_gearbox.yaml", 2e-5, [
        {}, {f"{WIND_REN}.mean": "13 m/s", f"{WIND_REN}.seed": 11}, {f"{WIND_REN}.mean": "16 m/s"}]),
    "beams": (beams_pair, 1e-5, [
        {}, {"loads.input.value": "5 kN*m", "speed.value": "300 rpm"}, {"loads.input.value": "80 kN*m"}]),
    "tilting_shaft": (tilting_shaft, 2e-5, [
        {}, {"loads.in.value": "800 N*m", "speed.value": "900 rpm"}, {"speed.value": "300 rpm"}]),
}


def _lane_state(model, seed):
    """The static state with a small seeded disturbance of the displacements and velocities."""
    y = model.initial_state()
    n = model.n_dofs
    rng = np.random.default_rng(seed)
    y[:n] += rng.normal(size=n) * 1e-7
    y[n:] += rng.normal(size=n) * 1e-4
    return y


@pytest.fixture(scope="module", params=list(MODELS))
def case(request):
    source, dt, lanes = MODELS[request.param]
    models = [gearnet.load(source() if callable(source) else source, overrides=o) for o in lanes]
    kernels = [m.compiled.kernel for m in models]
    y0 = np.stack([_lane_state(m, 18 + b) for b, m in enumerate(models)], axis=1)
    limit = np.stack([divergence_limits(m.compiled, y0[: m.n_dofs, b]) for b, m in enumerate(models)], axis=1)
    return request.param, models, kernels, dt, y0, limit


def single_run(kernel, y0, dt, limit, n_out):
    """The scalar kernel's run of STEPS steps in CHUNKS: (y, out, count, status, bad)."""
    y = y0.copy()
    out = np.full((n_out, y.size), np.nan)
    work, no_record = rk4_scratch(kernel, 0)
    count, done, status, bad = 0, 0, OK, -1
    for steps in CHUNKS:
        count, status, bad = rk4_chunk(kernel, y, 0.0, dt, steps, DECIMATION, done, out, count, limit, work, no_record)
        done += steps
        if status != OK:
            break
    return y, out, count, status, bad


def batch_run(bd, y0, dt, limit, n_out, status=None):
    y = np.ascontiguousarray(y0.copy())
    B = y.shape[1]
    out = np.full((n_out, y.shape[0], B), np.nan)
    work = np.zeros((5, y.shape[0], B))
    lim = np.ascontiguousarray(limit)
    status = np.zeros(B, dtype=np.int64) if status is None else status
    bad = np.full(B, -1, dtype=np.int64)
    count, done = 0, 0
    for steps in CHUNKS:
        count = rk4_batch_chunk(bd, y, 0.0, dt, steps, DECIMATION, done, out, count, lim, work, status, bad)
        done += steps
    return y, out, count, status, bad


def assert_lane_equal(got, want, scale):
    """|got - want| <= LANE_RTOL * scale, entry by entry (scale: the entry's range over the run)."""
    err = np.abs(got - want)
    assert np.all(err <= LANE_RTOL * scale), f"worst {np.max(err / np.where(scale > 0, scale, 1.0)):.3g} of its range"


def test_stacked_data_has_the_cases_as_last_axis(case):
    name, models, kernels, dt, y0, limit = case
    bd = stack_kernel_data(kernels)
    assert bd.lanes == len(kernels) and bd.n == kernels[0].n
    for field in kernels[0]._fields[1:]:
        a, k0 = getattr(bd, field), getattr(kernels[0], field)
        assert a.flags.c_contiguous
        if k0.dtype == np.int64:
            assert a.shape == k0.shape
        else:
            assert a.shape == k0.shape + (len(kernels),)
            for b, k in enumerate(kernels):
                np.testing.assert_array_equal(a[..., b], getattr(k, field))


def test_lanes_differ(case):
    """The lanes are different cases: their values (loads, speeds, wind) differ."""
    name, models, kernels, dt, y0, limit = case
    for k in kernels[1:]:
        assert any(not np.array_equal(getattr(k, f), getattr(kernels[0], f)) for f in kernels[0]._fields[1:])


def test_batch_equals_the_single_runs(case):
    name, models, kernels, dt, y0, limit = case
    n_out = sum(CHUNKS) // DECIMATION + 1
    y, out, count, status, bad = batch_run(stack_kernel_data(kernels), y0, dt, limit, n_out)
    assert np.all(status == OK) and np.all(bad == -1)
    for b, k in enumerate(kernels):
        ys, outs, counts, st, _ = single_run(k, y0[:, b], dt, limit[:, b], n_out)
        assert st == OK and count == counts == sum(CHUNKS) // DECIMATION
        scale = np.abs(outs[:counts]).max(axis=0)
        assert_lane_equal(y[:, b], ys, scale)
        assert_lane_equal(out[:count, :, b], outs[:counts], scale)
        # the run moved: a test of equal runs that stood still would prove nothing
        assert np.abs(outs[counts - 1] - y0[:, b]).max() > 0


def test_a_diverging_lane_stops_alone(case):
    """Lane 1's masses are made absurd (1e-12 of its own): its run is not finite or runs away; it gets
    that status and offending index at the single run's sample, its state is frozen there (later
    samples repeat it), and the other lanes are still their single runs."""
    name, models, kernels, dt, y0, limit = case
    kernels = list(kernels)
    k1 = kernels[1]
    kernels[1] = k1._replace(inv_mass=k1.inv_mass * 1e12, mc_diag=k1.mc_diag * 1e-6)
    n_out = sum(CHUNKS) // DECIMATION + 1
    y, out, count, status, bad = batch_run(stack_kernel_data(kernels), y0, dt, limit, n_out)
    assert count == sum(CHUNKS) // DECIMATION
    ys, outs, counts, st, worst = single_run(kernels[1], y0[:, 1], dt, limit[:, 1], n_out)
    assert st in (NOT_FINITE, RUNAWAY) and counts < count
    assert status[1] == st and bad[1] == worst
    # the diverging run's values are not compared: its growth (to 1e280 by the first sample)
    # amplifies the round-off of LANE_RTOL without bound
    np.testing.assert_array_equal(out[counts - 1, :, 1], y[:, 1])  # frozen at the offending sample
    np.testing.assert_array_equal(out[counts:count, :, 1], np.broadcast_to(y[:, 1], (count - counts, ys.size)))
    for b in (0, 2):
        ys, outs, counts, st, _ = single_run(kernels[b], y0[:, b], dt, limit[:, b], n_out)
        assert status[b] == OK and bad[b] == -1 and st == OK
        scale = np.abs(outs[:counts]).max(axis=0)
        assert_lane_equal(y[:, b], ys, scale)
        assert_lane_equal(out[:count, :, b], outs[:counts], scale)


def test_a_lane_entered_stopped_is_not_advanced(case):
    name, models, kernels, dt, y0, limit = case
    n_out = sum(CHUNKS) // DECIMATION + 1
    status = np.array([OK, RUNAWAY, OK], dtype=np.int64)
    y, out, count, status, bad = batch_run(stack_kernel_data(kernels), y0, dt, limit, n_out, status)
    assert list(status) == [OK, RUNAWAY, OK] and bad[1] == -1
    np.testing.assert_array_equal(y[:, 1], y0[:, 1])
    np.testing.assert_array_equal(out[:count, :, 1], np.broadcast_to(y0[:, 1], (count, y0.shape[0])))


def test_every_lane_stopped_returns_at_once(case):
    name, models, kernels, dt, y0, limit = case
    y = np.ascontiguousarray(y0.copy())
    B = y.shape[1]
    out = np.zeros((3, y.shape[0], B))
    status = np.full(B, NOT_FINITE, dtype=np.int64)
    lim = np.ascontiguousarray(limit)
    count = rk4_batch_chunk(stack_kernel_data(kernels), y, 0.0, dt, 20, 1, 0, out, 1, lim,
                            np.zeros((5, y.shape[0], B)), status, np.full(B, -1, dtype=np.int64))
    assert count == 1 and np.array_equal(y, y0)


def test_different_structure_names_the_array(case):
    name, models, kernels, dt, y0, limit = case
    k = kernels[0]
    with pytest.raises(BatchMismatch, match="kernel array n:") as e:
        stack_kernel_data([k, k._replace(n=k.n + 1)])
    assert e.value.array_name == "n" and isinstance(e.value, ValueError)
    with pytest.raises(BatchMismatch, match="kernel array kc_idx: case 2 differs from case 0 at index") as e:
        stack_kernel_data([k, k, k._replace(kc_idx=k.kc_idx[::-1].copy())])
    assert e.value.array_name == "kc_idx"
    with pytest.raises(BatchMismatch, match=r"kernel array ts_val: case 1 has shape") as e:
        stack_kernel_data([k, k._replace(ts_val=np.zeros((k.ts_val.shape[0], k.ts_val.shape[1] + 1)))])
    assert e.value.array_name == "ts_val"


def test_models_of_different_structure_are_refused():
    """Two models of one gearbox whose mesh is cut in different numbers of slices."""
    a = gearnet.load(beams_pair()).compiled.kernel
    doc = beams_pair()
    doc["connectors"]["mesh34"]["slices"] = 2
    b = gearnet.load(doc).compiled.kernel
    with pytest.raises(BatchMismatch) as e:
        stack_kernel_data([a, b])
    assert e.value.array_name == "mesh_slices"


def test_every_block_has_its_batched_twin_in_the_generated_forces():
    """Each module of gearnet.kernel.schema.BLOCKS has a module of the same name in gearnet.kernel.batch
    with an `apply`, and the batched forces (generated from BLOCKS) call every one, in BLOCKS order."""
    import importlib

    from gearnet.kernel.batch import rhs as brhs
    from gearnet.kernel.schema import BLOCKS
    names = [b.__name__.rsplit(".", 1)[1] for b in BLOCKS]
    for name in names:
        twin = importlib.import_module(f"gearnet.kernel.batch.{name}")
        assert callable(getattr(twin, "apply", None)), name
    calls = [line.split("# ")[1] for line in brhs.FORCES_SOURCE.splitlines() if "_block_" in line]
    assert calls == [f"gearnet.kernel.batch.{name}" for name in names]


def test_the_batched_loop_releases_the_gil_as_the_scalar_one_does():
    """The loop must not hold the GIL while it integrates: a batch's lanes run their post-pass,
    analyses and writes on output threads of their own (gearnet.analysis.stream), and a Dask
    worker's own threads (heartbeats, transfers) must keep running; one chunk of a 600 s NREL 5 MW
    case's batch is 150,000 steps (a 200th of the run), about 6 s at 8 lanes. Measured, 8 lanes: a Python
    thread beside the loop counted 0.02 million increments per second with the GIL held, 11.6
    million without."""
    from gearnet.kernel.batch import rk4 as batch_rk4
    assert rk4_chunk.targetoptions.get("nogil") is True
    assert batch_rk4._rk4_batch.targetoptions.get("nogil") is True
