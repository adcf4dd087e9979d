"""The compiled fixed-step RK4 against scipy's adaptive solvers over the same right-hand side,
the output decimation, and the divergence stop."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import gearnet

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def helical():
    return gearnet.load(ROOT / "assemblies/helical_pair.yaml")


def test_rk4_matches_dop853(helical):
    # The helical pair with its rectangular (smoothed) mesh stiffness and transmission error:
    # RK4 at dt = 1e-6 s (1400 steps per mesh period) and DOP853 at rtol 1e-12 agree to 1e-6 of the
    # dynamic response (measured 3.6e-7; halving dt further gains little: DOP853's own error).
    t_end, out = 0.01, 1e-4
    rk4 = helical.simulate(t_end, dt=1e-6, method="rk4", output_dt=out)
    ref = helical.simulate(t_end, output_dt=out, method="DOP853", rtol=1e-12, atol=1e-16)
    dyn = rk4.q - rk4.q[0]
    assert rk4.time.shape == ref.time.shape
    err = np.abs(rk4.q - ref.q).max() / np.abs(dyn).max()
    assert err < 1e-6, err


def test_rk4_converges_at_fourth_order(helical):
    # Halving dt divides the error against a fine run by about 2^4 = 16 (between 10 and 22).
    t_end, out = 0.005, 5e-4
    fine = helical.simulate(t_end, dt=1.25e-7, method="rk4", output_dt=out).q
    e1 = np.abs(helical.simulate(t_end, dt=4e-6, method="rk4", output_dt=out).q - fine).max()
    e2 = np.abs(helical.simulate(t_end, dt=2e-6, method="rk4", output_dt=out).q - fine).max()
    assert 10 < e1 / e2 < 22, e1 / e2


def test_output_decimation_takes_every_kth_step(helical):
    # output_dt = 10 dt: the samples are the states at every tenth step (to round-off: the chunks
    # of the two runs start at different times, t = t0 + s dt rounds differently).
    every = helical.simulate(0.002, dt=1e-5, method="rk4", output_dt=1e-5)
    tenth = helical.simulate(0.002, dt=1e-5, method="rk4", output_dt=1e-4)
    assert len(tenth.time) == 21
    np.testing.assert_allclose(tenth.q, every.q[::10], rtol=1e-12, atol=1e-12 * np.abs(every.q).max())
    np.testing.assert_allclose(tenth.time, every.time[::10], rtol=0, atol=1e-15)


def test_divergence_stops_with_time_and_dof(helical):
    # A step far beyond the stability limit of the 3 kHz mesh mode: the run stops, names the time
    # and the DOF, and keeps what it had computed.
    r = helical.simulate(0.01, dt=5e-4, method="rk4", output_dt=5e-4)
    assert r.status.startswith("diverged at t = ")
    assert any(name in r.status for name in helical.dof_names)
    assert 1 < len(r.time) < 21
