"""The compiled error-controlled loop (gearnet.kernel.dopri) with both of its pairs, Dormand-Prince
5(4) (method "dopri5") and Tsitouras 5(4) ("tsit5"): the order on a linear oscillator, the dense
output (equal to the step's solution at theta = 1, O(h^5) inside a step), steps ending on the
switches of a sharp rectangular mesh stiffness against the exact piecewise solution, tolerance
proportionality, and agreement with the RK4 path."""
from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.linalg import expm

import gearnet
from gearnet.analysis.simulate import TABLEAUS, DopriBlocks, run_rk4
from gearnet.analysis.step_check import vibration_error
from gearnet.kernel import dopri
from gearnet.kernel.schema import kernel_data

pytestmark = pytest.mark.equivalence
ROOT = Path(__file__).resolve().parents[2]
OMEGA = 2 * np.pi * 50.0
METHODS = pytest.mark.parametrize("method", sorted(TABLEAUS))


def oscillator(k=OMEGA ** 2, f=0.0):
    """x'' = -k x + f, unit mass: a kernel with one DOF and its stiffness in the linear [K C]."""
    d = kernel_data(1, {"inv_mass": [1.0], "f_const": [f], "kc_ptr": [0, 1], "kc_idx": [0], "kc_val": [k]})
    return SimpleNamespace(kernel=d, dof_names=["x.x"])


def stepped_mesh(freq=40.0, switch=0.6, kd=1.5, ks=0.75, k=OMEGA ** 2, f=100.0):
    """x'' = -k(t) x + f: one mesh on the DOF with the sharp rectangular wave k(t) = k kd for
    tau = freq t mod 1 in [0, switch), k ks after (no table, no damping, no backlash)."""
    arrays = {"inv_mass": [1.0], "f_const": [f], "kc_ptr": [0, 0], "kc_idx": np.zeros(0, int),
              "kc_val": np.zeros(0), "mesh_dof": [[0]], "mesh_w": [[1.0]], "mesh_k": [k], "mesh_c": [0.0],
              "mesh_freq": [freq], "mesh_phase": [0.0], "mesh_table": np.ones((1, 2048)),
              "mesh_rect": [[1.0, switch, kd, ks, ]], "mesh_e0": [0.0], "mesh_er": [0.0], "mesh_ephase": [0.0],
              "mesh_backlash": [0.0], "mesh_ro_amp": np.zeros((1, 2)), "mesh_ro_w": np.zeros((1, 2)),
              "mesh_ro_phase": np.zeros((1, 2))}
    return SimpleNamespace(kernel=kernel_data(1, arrays), dof_names=["x.x"])


def exact_stepped(times, y0, freq=40.0, switch=0.6, kd=1.5, ks=0.75, k=OMEGA ** 2, f=100.0):
    """The exact solution of stepped_mesh: the affine flow of each constant piece, joined at the switches."""
    edges = sorted(set(np.concatenate([np.arange(0, times[-1] * freq + 2) / freq,
                                       (np.arange(0, times[-1] * freq + 2) + switch) / freq])))
    def flow(y, dt, kk):
        M = np.zeros((3, 3))
        M[0, 1], M[1, 0], M[1, 2] = 1.0, -kk, f
        return (expm(M * dt) @ np.array([y[0], y[1], 1.0]))[:2]
    out, y, t = [], np.array(y0, float), 0.0
    for tk in times:
        while True:
            nxt = min(e for e in edges if e > t + 1e-15)
            kk = k * (kd if (t * freq - np.floor(t * freq + 1e-9)) < switch - 1e-9 else ks)
            if nxt >= tk - 1e-15:
                y, t = flow(y, tk - t, kk), tk
                break
            y, t = flow(y, nxt - t, kk), nxt
        out.append(y.copy())
    return np.array(out)


def run(cm, y0, t_end, out_dt, **kw):
    blocks = DopriBlocks(cm, np.array(y0, float), t_end, out_dt, block_samples=10 ** 6, **kw)
    (times, Y), = list(blocks)
    assert blocks.status == "ok", blocks.status
    return times, Y, blocks.stats


@METHODS
def test_order_five_on_a_linear_oscillator(method):
    # Fixed steps (a tolerance no step fails, h0 = h_max = h): halving h divides the error
    # against cos(omega t) by about 2^5 = 32.
    cm, T = oscillator(), 0.1
    errs = []
    for h in (2e-4, 1e-4, 5e-5):
        times, Y, stats = run(cm, [1.0, 0.0], T, 1e-3, rtol=0.09, atol=1e3, h_max=h, h0=h, method=method)
        assert stats["rejected"] == 0 and stats["h_max"] == pytest.approx(h)
        errs.append(np.abs(Y[:, 0] - np.cos(OMEGA * times)).max())
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all((orders > 4.6) & (orders < 5.6)), orders


@METHODS
def test_dense_output_at_theta_one_is_the_steps_solution(method):
    # b_i(1) = b_i: the continuous extension ends on y + h sum b_i k_i, for any stages.
    A, b, e, c, P = TABLEAUS[method]()
    assert np.abs(P.sum(axis=1) - b).max() < 1e-14
    rng = np.random.default_rng(1)
    K, yold, h = rng.normal(size=(7, 5)), rng.normal(size=5), 0.37
    out = np.empty(5)
    dopri._dense(yold, K, P, 7, 5, h, 1.0, out)
    assert np.abs(out - (yold + h * b @ K)).max() < 1e-14


@METHODS
def test_dense_output_meets_the_order_four_conditions(method):
    # The continuous extension b(theta) against the eight rooted trees of order <= 4, at any theta
    # (a check of the coefficients that no particular right-hand side can hide).
    A, b, e, c, P = TABLEAUS[method]()
    for th in np.linspace(0.05, 1.0, 20):
        w = P @ th ** np.arange(1, P.shape[1] + 1)
        conditions = [(w.sum(), th), (w @ c, th ** 2 / 2), (w @ c ** 2, th ** 3 / 3), (w @ (A @ c), th ** 3 / 6),
                      (w @ c ** 3, th ** 4 / 4), (w @ (c * (A @ c)), th ** 4 / 8), (w @ (A @ c ** 2), th ** 4 / 12),
                      (w @ (A @ (A @ c)), th ** 4 / 24)]
        for got, want in conditions:
            assert got == pytest.approx(want, abs=1e-13)


@METHODS
def test_dense_output_error_inside_one_step_is_order_five(method):
    # One step of h from the exact state, output at theta = 1/4, 1/2, 3/4: the 4th-order
    # continuous extension's local error falls at least as h^5 (32 times per halving; on this
    # linear oscillator both extensions meet the 5th-order linear condition too: h^6).
    cm = oscillator()
    errs = []
    for h in (8e-4, 4e-4, 2e-4):
        times, Y, stats = run(cm, [1.0, 0.0], h, h / 4, rtol=0.09, atol=1e3, h_max=h, h0=h, method=method)
        assert stats["steps"] == 1 and len(times) == 5
        errs.append(np.abs(Y[1:-1, 0] - np.cos(OMEGA * times[1:-1])).max())
    orders = np.log2(np.array(errs[:-1]) / np.array(errs[1:]))
    assert np.all((orders > 4.6) & (orders < 6.4)), orders


@METHODS
def test_dense_output_between_steps(method):
    # Output samples inside long steps come from the 4th-order continuous extension.
    cm = oscillator()
    times, Y, stats = run(cm, [1.0, 0.0], 0.05, 2e-5, rtol=1e-8, method=method)
    assert stats["h_max"] > 1e-4  # several samples per step
    assert np.abs(Y[:, 0] - np.cos(OMEGA * times)).max() < 1e-6


@METHODS
def test_breakpoint_aligned_rectangular_wave_matches_the_piecewise_exact_solution(method):
    # A mesh stiffness step (k doubles between single and double contact): steps end on every
    # switch, and the solution matches the exact piecewise one to near the tolerance.
    cm, T = stepped_mesh(), 0.1
    y0 = [100.0 / (OMEGA ** 2), 0.0]
    times, Y, stats = run(cm, y0, T, 1e-3, rtol=1e-10, atol=1e-14, method=method)
    ref = exact_stepped(times, y0)
    scale = np.abs(ref[:, 0] - ref[:, 0].mean()).max()
    assert np.abs(Y[:, 0] - ref[:, 0]).max() < 1e-7 * scale
    assert stats["breakpoint_steps"] == 7  # two switches per 40 Hz cycle in (0, 0.1 s), the last at t_end


@METHODS
def test_tolerance_proportionality_with_the_sharp_wave(method):
    # The global error falls with the tolerance as a 5th-order method with local error control
    # predicts (about proportionally: err ~ tol^p/(p+1) .. tol): the jumps do not cost the order.
    cm, T = stepped_mesh(), 0.1
    y0 = [100.0 / (OMEGA ** 2), 0.0]
    errs = []
    for rtol in (1e-5, 1e-7, 1e-9):
        times, Y, _ = run(cm, y0, T, 1e-3, rtol=rtol, atol=rtol * 1e-4, method=method)
        errs.append(np.abs(Y[:, 0] - exact_stepped(times, y0)[:, 0]).max())
    slopes = np.log10(np.array(errs[:-1]) / np.array(errs[1:])) / 2
    assert np.all((slopes > 0.7) & (slopes < 1.3)), (errs, slopes)


@pytest.fixture(scope="module")
def gearbox_rk4():
    m = gearnet.load(ROOT / "assemblies/ren2015_wind_turbine.yaml")
    _, Yr, status = run_rk4(m.compiled, m.initial_state(), 0.02, 2.5e-6, 1e-4)
    assert status == "ok"
    return m, Yr


@METHODS
def test_equal_to_rk4_on_the_bundled_gearbox(method, gearbox_rk4):
    # dopri5 at rtol 1e-7 and RK4 at dt = 2.5e-6 s (0.0005 % over 0.2 s) agree to within the
    # tolerance's error (0.02 %: bench_accuracy measures 0.006 % at 1e-7) over the vibration.
    m, Yr = gearbox_rk4
    y0, T, out = m.initial_state(), 0.02, 1e-4
    times, Y, stats = run(m.compiled, y0, T, out, rtol=1e-7, method=method)
    n = m.n_dofs
    assert len(times) == len(Yr)
    err, _ = vibration_error(Y[:, :n], Yr[:, :n], m.dof_names)
    assert err < 2e-4, err
    assert stats["steps"] > 0 and stats["h_min"] <= stats["h_max"]


@METHODS
def test_model_simulate_reports_its_steps(method):
    m = gearnet.load(ROOT / "assemblies/helical_pair.yaml")
    r = m.simulate(0.005, output_dt=1e-4, method=method, rtol=1e-6)
    assert r.meta["method"] == method
    assert r.status == "ok" and len(r.time) == 51
    steps = r.meta["integrator"]
    assert steps["steps"] > 0 and steps["rejected"] >= 0 and 0 < steps["h_min"] <= steps["h_max"]
