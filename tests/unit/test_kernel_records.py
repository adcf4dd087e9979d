"""The rolling bearings' channels the RK4 loop keeps for the post-pass (gearnet.kernel.rk4 with
gearnet.kernel.rolling.apply; issue 18, requirement 4): the first stage of the step that starts from
an output sample computes the bearings' forces at that sample, so the post-pass takes them from
there instead of evaluating every bearing again.

Tolerance: 1e-12 of each bearing's largest force. The kernel evaluates the law inside the
right-hand side (inlined, fastmath) and the post-pass in its own loop (gearnet.kernel.rolling.
rolling_channels_series, the same flags): the compiler may fuse other products into FMAs, so the
two agree to round-off (measured 1.3e-16 on the Ren et al. gearbox), not to the bit. The loaded
elements are counts: equal exactly. The states do not depend on what is kept: bit for bit.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import gearnet
from gearnet.analysis.simulate import RK4Blocks, divergence_limits
from gearnet.analysis.stream import Collect
from gearnet.kernel.rk4 import rk4_chunk, rk4_scratch
from gearnet.kernel.rolling import RB_REC
from gearnet.kernel.rolling_tilt import RB_TILT

ROOT = Path(__file__).resolve().parents[2]
TOL = 1e-12  # of each bearing's largest force: round-off (module docstring)
DT, OUTPUT_DT = 1e-5, 5e-5
ROWS = 37  # output samples per block: blocks end mid-run, and the run's last block is short

# A shaft on a cylindrical roller bearing lowered with five rows (the shaft tilts) and a
# self-aligning spherical roller bearing lowered with three: both kinds of row in one block.
SHAFT = {"name": "shaft", "options": {"gravity": "on"},
         "bodies": {"shaft": {"type": "Inertia", "mass": "200 kg", "inertia": "2 kg*m^2",
                              "diametral_inertia": "8 kg*m^2", "length": "1 m",
                              "dofs": ["x", "y", "z", "rx", "ry", "theta"]}},
         "connectors": {
             "crb": {"type": "RollingBearing", "kind": "cylindrical_roller", "body": "shaft", "elements": 16,
                     "element_diameter": "30 mm", "pitch_diameter": "250 mm", "roller_length": "40 mm",
                     "clearance": "5 um", "at": "0.2 m"},
             "srb": {"type": "RollingBearing", "kind": "spherical_roller", "body": "shaft", "elements": 16,
                     "element_diameter": "30 mm", "pitch_diameter": "250 mm", "roller_length": "35 mm",
                     "contact_angle": "10 deg", "rows": 2, "at": "-0.2 m"}}}


@pytest.fixture(scope="module", params=["ren2015", "shaft"])
def case(request):
    """(model, start state): the bundled gearbox from its static state; the shaft from its static
    state with a push (0.02 m/s down, 0.05 rad/s of tilt), so that its bearings' loads move."""
    if request.param == "ren2015":
        model = gearnet.load(ROOT / "assemblies" / "ren2015_wind_turbine.yaml")
        return model, model.initial_state()
    model = gearnet.load(SHAFT)
    assert sorted(model.compiled.kernel.rb_int[:, RB_TILT]) == [0, 1]  # one of each kind of row
    y0 = model.initial_state().copy()
    n = model.n_dofs
    y0[n + model.dof_names.index("shaft.y")] = -0.02
    y0[n + model.dof_names.index("shaft.rx")] = 0.05
    return model, y0


def test_kept_channels_equal_the_post_pass(case):
    """Block by block (the first sample, each block's last, the run's last with steps after it):
    the post-pass given the kernel's channels equals the post-pass that computes them."""
    model, y0 = case
    cm = model.compiled
    group = cm.groups["RollingBearing"]
    blocks = RK4Blocks(cm, y0, 0.0101, DT, OUTPUT_DT, block_samples=ROWS)  # 203 samples, then one step more
    worst, samples = 0.0, 0
    for times, Y in blocks:
        kept = blocks.recorded["rolling"]
        assert kept.shape == (len(times), len(group.names), RB_REC)
        got = type(group.items[0]).post_pass(cm, group, times, Y, recorded=kept.copy())
        ref = type(group.items[0]).post_pass(cm, group, times, Y.copy())
        for name, (force, dofs) in ref.supports.items():
            assert got.supports[name][1] == dofs
            scale = np.abs(force).max(axis=0)
            assert scale.max() > 0
            worst = max(worst, float((np.abs(got.supports[name][0] - force).max(axis=0) / scale.max()).max()))
        for name, count in ref.channels.items():
            np.testing.assert_array_equal(got.channels[name], count, err_msg=name)
        samples += len(times)
    assert samples == 203 and blocks.status == "ok"
    assert worst <= TOL, worst


def test_the_kernel_keeps_every_sample_but_the_last(case):
    """rk4_chunk fills the rows of the samples whose next step it takes (the entry state's row
    among them) and leaves the last stored one to the caller; without rows it keeps nothing."""
    model, y0 = case
    d = model.compiled.kernel
    limit = divergence_limits(model.compiled, y0)
    out = np.empty((8, y0.size))
    work, kept = rk4_scratch(d, out.shape[0])
    kept[:] = np.nan
    y = y0.copy()
    out[0] = y
    count, status, _ = rk4_chunk(d, y, 0.0, DT, 35, 5, 0, out, 1, limit, work, kept)  # 7 samples stored
    assert (count, status) == (8, 0)
    assert np.isfinite(kept[:7]).all() and np.isnan(kept[7]).all()
    assert np.abs(kept[:7, :, :3]).max() > 0


def test_keeping_the_channels_leaves_the_states_bit_equal(case):
    model, y0 = case
    d = model.compiled.kernel
    limit = divergence_limits(model.compiled, y0)
    runs = []
    for rows in (21, 0):
        out = np.empty((21, y0.size))
        work, kept = rk4_scratch(d, rows)
        y = y0.copy()
        out[0] = y
        count, status, _ = rk4_chunk(d, y, 0.0, DT, 100, 5, 0, out, 1, limit, work, kept)
        assert (count, status) == (21, 0)
        runs.append(out.copy())
    np.testing.assert_array_equal(runs[0], runs[1])


def test_a_streamed_run_writes_each_blocks_own_channels():
    """The integrator reuses its block while the output thread writes the last: the thread's
    bearing loads are its block's, equal to the post-pass's from the written states."""
    model = gearnet.load(ROOT / "assemblies" / "ren2015_wind_turbine.yaml")
    cm = model.compiled
    group = cm.groups["RollingBearing"]
    sink = Collect()  # keeps each chunk the output thread wrote
    model.stream(0.0101, [sink], dt=DT, output_dt=OUTPUT_DT, method="rk4", channels=None, block_samples=ROWS)
    assert len(sink.chunks.items) == 6
    for chunk in sink.chunks.items:
        Y = np.hstack([chunk.q, chunk.v])
        ref = type(group.items[0]).post_pass(cm, group, chunk.time, Y)
        for name, (force, _) in ref.supports.items():
            np.testing.assert_allclose(chunk.support_force[name], force, rtol=0, atol=TOL * np.abs(force).max())
