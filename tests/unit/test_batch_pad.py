"""Cases below and above rated in one batch (gearnet.kernel.batch.pad, issue 18 requirement 6): the
NREL 5 MW gearbox's generator is a speed law below rated, and its rotor holds constant power above, so their kernels
differ; padded with the entries that add nothing, each case's forces are its own to the bit, the
sweep groups them together, and a case's lane gives the same states in a mixed batch as in a batch
of its own kind (bit for bit: the batch arithmetic of a lane does not depend on its neighbours)."""
from __future__ import annotations

import numpy as np
import pytest
from conftest import ROOT

import gearnet
from gearnet.analysis.simulate_batch import BatchRK4Blocks
from gearnet.kernel.batch import BatchMismatch, pad_laws, stack_kernel_data
from gearnet.kernel.rhs import forces
from gearnet.sweep.batch import structure_digest

NREL = ROOT / "assemblies" / "nrel5mw_reference_gearbox.yaml"
SMOKE = ["loads.rotor_torque.wind.duration=60 s", "loads.rotor_torque.wind.window_start=0.5 s",
         "loads.rotor_torque.wind.window_end=1.5 s"]  # as sweeps/nrel5mw_dlc12_smoke.yaml sets them


@pytest.fixture(scope="module")
def below_above():
    return [gearnet.load(NREL, overrides=SMOKE + [f"loads.rotor_torque.wind.mean={v} m/s"]) for v in (6, 20)]


def test_below_and_above_rated_differ_in_their_laws_only(below_above):
    kernels = [m.compiled.kernel for m in below_above]
    with pytest.raises(BatchMismatch) as err:
        stack_kernel_data(kernels)
    assert err.value.array_name in ("sp_dof", "pw_dof")
    assert len(kernels[0].sp_dof) == 1 and len(kernels[1].sp_dof) == 0  # k w^2 below rated
    assert len(kernels[0].pw_dof) == 0 and len(kernels[1].pw_dof) == 1  # P / w above: the pitched rotor
    padded = pad_laws(kernels)
    stack_kernel_data(padded)  # one structure now
    assert structure_digest(kernels[0]) == structure_digest(kernels[1])
    for k in padded:
        assert len(k.sp_dof) == 1 and len(k.pw_dof) == 1


def test_a_padded_case_has_its_own_forces_to_the_bit(below_above):
    kernels = [m.compiled.kernel for m in below_above]
    rng = np.random.default_rng(3)
    for own, padded, model in zip(kernels, pad_laws(kernels), below_above):
        n = own.n
        y0 = model.initial_state()
        for t in (0.0, 0.37, 1.2):
            q = y0[:n] + 1e-6 * rng.standard_normal(n)
            v = y0[n:] + 1e-3 * rng.standard_normal(n)
            f_own, f_padded = np.empty(n), np.empty(n)
            forces(t, q, v, own, f_own)
            forces(t, q, v, padded, f_padded)
            assert np.array_equal(f_own, f_padded)


def test_equal_laws_or_two_laws_on_one_dof_are_left_alone(below_above):
    k = below_above[1].compiled.kernel
    assert all(a is b for a, b in zip(pad_laws([k, k])[0], k))
    twice = k._replace(pw_dof=np.array([k.pw_dof[0], k.pw_dof[0]]))  # two laws on one DOF: their order counts
    left = pad_laws([below_above[0].compiled.kernel, twice])
    assert np.array_equal(left[1].pw_dof, twice.pw_dof) and len(left[0].pw_dof) == 0
    assert structure_digest(twice) != structure_digest(below_above[0].compiled.kernel)


def _lanes(models, steps=60, dt=2e-5):
    batch = BatchRK4Blocks([m.compiled for m in models], [m.initial_state() for m in models], steps * dt, dt, 5 * dt)
    lanes = {}
    for blocks in batch:
        for b, (_, Y) in blocks.items():
            lanes.setdefault(b, []).append(Y.copy())
    assert batch.status == ["ok"] * len(models)
    return [np.concatenate(lanes[b]) for b in range(len(models))]


def test_a_lane_in_a_mixed_batch_equals_it_in_a_batch_of_its_own_kind(below_above):
    below, above = below_above
    mixed = _lanes([below, above])
    assert np.array_equal(mixed[0], _lanes([below])[0])
    assert np.array_equal(mixed[1], _lanes([above])[0])
    assert not np.array_equal(mixed[0], mixed[1])
