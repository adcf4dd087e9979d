"""Energy of an undamped, unforced model with tilts under the compiled RK4 (issue 16, requirement 12).

The model: a spinning helical gear (x, y, z, rx, ry, theta) on two located bearings, its face off
its reference plane, meshing with a tilting pinion on two located bearings (x, y, z, rx, ry; no
theta, so that nothing is a free rigid-body motion). Mesh stiffness constant, no damping, no
transmission error, no gravity, no load: the total energy

    E = 1/2 v^T M v + 1/2 q^T K q + 1/2 k_m (W q)^2

is conserved by the exact motion, since M and K + k_m W^T W are symmetric and the gyroscopic
matrix G is skew (v^T G v = 0: the spin's terms do no work).

What RK4 does to it (the law the test checks): on a conservative linear system y' = A y the
modes are orthogonal in the energy's inner product (P A + A^T P = 0, P = diag(K_total, M)), and
one step multiplies a mode of frequency w by R(i w h), R(z) = 1 + z + z^2/2 + z^3/6 + z^4/24, so
|R(i theta)|^2 = 1 - theta^6 / 72 + theta^8 / 576. Over a fixed time T = N h the energy decays by
N theta^6 / 72 = T w^6 h^5 / 72 per mode: the drift scales as h^5 (the state's global error is
O(h^4), but its leading part is a phase error, orthogonal to the energy's gradient), so halving
h divides it by 32, not 16. The next term of |R|^2 and the decay's own size lower each mode's
ratio below 32, the more the faster the mode (1.3 % for the fastest here, theta_max = 0.25).
The drift never exceeds 1 - |R(i w_max h)|^(2N) of E (each mode decays no faster than the
fastest, |R| falling with theta below sqrt 6) and never grows E.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

import gearnet
from gearnet.components.mesh import Mesh
from gearnet.kernel.rhs import forces
from gearnet.kernel.rk4 import rk4_chunk, rk4_scratch

SIX = ["x", "y", "z", "rx", "ry", "theta"]
SPIN_RPM = 3000.0


def _bearing(body, at, k="1e7 N/m", axial=None):
    stiff = {"x": k, "y": k}
    if axial:
        stiff["z"] = axial
    return {"type": "Bearing", "body": body, "stiffness": stiff, "at": at}


def tilting_pair(spin_rpm=SPIN_RPM) -> dict:
    common = {"module": "5 mm", "pressure_angle": "20 deg", "helix_angle": "15 deg", "face_width": "80 mm"}
    gear = {"type": "Gear", "teeth": 40, "hand": "right", **common, "mass": "50 kg", "inertia": "2 kg*m^2",
            "diametral_inertia": "1 kg*m^2", "length": "0.5 m", "at": "0.1 m", "dofs": SIX}
    pinion = {"type": "Gear", "teeth": 23, "hand": "left", **common, "mass": "20 kg", "inertia": "0.3 kg*m^2",
              "diametral_inertia": "0.4 kg*m^2", "length": "0.3 m", "at": "-0.05 m",
              "dofs": ["x", "y", "z", "rx", "ry"]}
    mesh = {"type": "Mesh", "between": ["gear", "pinion"], "stiffness": "1e9 N/m", "damping": "0 N*s/m",
            "varying_stiffness": "constant", "flank": 1}
    connectors = {"mesh": mesh,
                  "gear_left": _bearing("gear", "-0.2 m", axial="1e8 N/m"), "gear_right": _bearing("gear", "0.2 m"),
                  "pinion_left": _bearing("pinion", "-0.12 m", "2e7 N/m", axial="1e8 N/m"),
                  "pinion_right": _bearing("pinion", "0.12 m", "2e7 N/m")}
    return {"name": "tilting_pair", "options": {"gravity": False},
            "speed": {"body": "gear", "value": f"{spin_rpm} rpm"},
            "bodies": {"gear": gear, "pinion": pinion}, "connectors": connectors}


def total_stiffness(model):
    cm = model.compiled
    return cm.K + Mesh.contact_stiffness(cm, cm.groups["Mesh"])


def energy(model, Y):
    """E of each state row y = [q, v] of Y."""
    n = model.n_dofs
    M, Kt = model.compiled.M, total_stiffness(model)
    q, v = Y[:, :n], Y[:, n:]
    return 0.5 * np.einsum("ti,ij,tj->t", v, M, v) + 0.5 * np.einsum("ti,ij,tj->t", q, Kt, q)


def state_matrix(model):
    n = model.n_dofs
    M_inv = np.linalg.inv(model.compiled.M)
    return np.block([[np.zeros((n, n)), np.eye(n)],
                     [-M_inv @ total_stiffness(model), -M_inv @ model.compiled.G]])


def initial_state(model):
    rng = np.random.default_rng(16)
    n = model.n_dofs
    return np.r_[rng.normal(size=n) * 1e-6, rng.normal(size=n) * 1e-3]


def run_rk4(model, y0, dt, n_steps, every):
    """States every `every` steps (the first row: y0) of the compiled RK4 loop."""
    y = y0.copy()
    out = np.zeros((n_steps // every, y.size))
    work, no_record = rk4_scratch(model.compiled.kernel, 0)
    limit = np.full(y.size, np.inf)
    count, status, _ = rk4_chunk(model.compiled.kernel, y, 0.0, dt, n_steps, every, 0, out, 0, limit, work, no_record)
    assert status == 0 and count == out.shape[0]
    return np.vstack([y0, out])


def rk4_decay(theta, n_steps):
    """1 - |R(i theta)|^(2 N): the energy RK4 takes from a mode in N steps, |R|^2 = 1 - theta^6/72 + theta^8/576."""
    return -math.expm1(n_steps * math.log1p(-theta**6 / 72 + theta**8 / 576))


@pytest.fixture(scope="module")
def model():
    return gearnet.load(tilting_pair())


def test_the_model_is_the_conservative_gyroscopic_system_the_energy_is_of(model):
    """The compiled forces are -K_total q - G v (no hidden term that could do work); G is skew and
    large (the spin couples the tilts), K_total symmetric, M diagonal and positive."""
    cm = model.compiled
    G, Kt = cm.G, total_stiffness(model)
    assert np.array_equal(G, -G.T) and np.allclose(Kt, Kt.T, rtol=0, atol=1e-9 * abs(Kt).max())
    irx, iry = model.layout.dof("gear", "rx"), model.layout.dof("gear", "ry")
    assert G[irx, iry] == pytest.approx(2.0 * SPIN_RPM * math.pi / 30, rel=1e-12)  # J_p Omega
    assert np.all(np.diag(cm.M) > 0) and np.count_nonzero(cm.M - np.diag(np.diag(cm.M))) == 0
    y = initial_state(model)
    n = model.n_dofs
    f = np.zeros(n)
    forces(0.37, y[:n], y[n:], cm.kernel, f)
    expect = -Kt @ y[:n] - G @ y[n:]
    assert np.abs(f - expect).max() <= 1e-12 * np.abs(expect).max()
    # the spin splits the whirl: the frequencies with and without it differ
    still = gearnet.load(tilting_pair(spin_rpm=0.0))
    w_spin = np.sort(np.abs(np.linalg.eigvals(state_matrix(model)).imag))
    w_still = np.sort(np.abs(np.linalg.eigvals(state_matrix(still)).imag))
    assert np.abs(w_spin / w_still - 1).max() > 0.05


@pytest.mark.parametrize("spin_rpm", [0.0, SPIN_RPM])
def test_rk4_energy_drift_is_the_integrators_and_scales_as_dt_to_the_fifth(spin_rpm):
    """Over T = 0.08 s at h and h / 2 (theta_max = w_max h = 0.25 and 0.125): the energy falls by no
    more than the fastest mode's RK4 decay 1 - |R(i w_max h)|^(2N) and never rises (beyond 1e-12 of
    rounding); it follows the exact RK4 map R(hA)^N of the linear system to 1e-6 of the drift; the
    drift ratio lies between the modes' own ratios (the fastest's and the slowest's), within 2 % of
    32. With the spin the same holds: the gyroscopic terms do no work (only RK4's decay, with the
    spinning system's frequencies, is seen)."""
    model = gearnet.load(tilting_pair(spin_rpm))
    A = state_matrix(model)
    w_max = np.abs(np.linalg.eigvals(A).imag).max()
    T, theta_max = 0.08, 0.25
    y0 = initial_state(model)
    e0 = energy(model, y0[None, :])[0]
    drifts, steps = [], []
    n_coarse = 8 * math.ceil(T * w_max / theta_max / 8)  # whole output intervals: the last row is step N
    for n_steps in (n_coarse, 2 * n_coarse):
        h = T / n_steps
        Y = run_rk4(model, y0, h, n_steps, n_steps // 8)
        E = energy(model, Y)
        drift = (E[-1] - e0) / e0
        bound = rk4_decay(w_max * h, n_steps)
        assert np.all(np.diff(E) <= 1e-12 * e0), "the energy grew"
        assert -bound <= drift < 0, f"drift {drift:.3e} beyond the bound {bound:.3e}"
        step = np.eye(A.shape[0]) + sum(np.linalg.matrix_power(h * A, p) / math.factorial(p) for p in range(1, 5))
        y_map = np.linalg.matrix_power(step, n_steps) @ y0
        exact = (energy(model, y_map[None, :])[0] - e0) / e0
        assert drift == pytest.approx(exact, rel=1e-6)
        drifts.append(drift)
        steps.append((h, n_steps))
    # each mode's ratio decay(w h, N) / decay(w h / 2, 2 N) falls from 32 (w -> 0) as w grows; the
    # measured ratio, a weighted mean of the modes', lies between the fastest's and the slowest's
    (h, n), (_, n2) = steps
    w = np.abs(np.linalg.eigvals(A).imag)
    per_mode = [rk4_decay(wk * h, n) / rk4_decay(wk * h / 2, n2) for wk in w if wk > 0]
    ratio = drifts[0] / drifts[1]
    assert min(per_mode) * (1 - 1e-9) <= ratio <= max(per_mode) * (1 + 1e-9) <= 32.0
    assert ratio == pytest.approx(32.0, rel=0.02)  # the h^5 law; 16 (h^4) is far outside
