"""Modal damping ratios (gearnet/analysis/modal.py modal_damping) against hand calculations."""
from __future__ import annotations

import math

import numpy as np
import pytest

import gearnet

K, J1, J2, C = 2.5e5, 0.4, 1.7, 30.0


def test_two_inertia_shaft_damping_ratio():
    """zeta = c / (2 sqrt(k J_eq)), J_eq = J1 J2 / (J1 + J2), for the one elastic mode; the
    modal estimate is exact here (one mode, C proportional to K). Tolerance 1e-9 (round-off)."""
    model = gearnet.load({
        "bodies": {"a": {"type": "Inertia", "inertia": J1}, "b": {"type": "Inertia", "inertia": J2}},
        "connectors": {"s": {"type": "Shaft", "between": ["a", "b"], "stiffness": K, "damping": C}},
    })
    modes = model.modes()
    assert math.isnan(modes.damping_ratio[0])  # the rigid-body mode has none
    j_eq = J1 * J2 / (J1 + J2)
    assert modes.damping_ratio[1] == pytest.approx(C / (2 * math.sqrt(K * j_eq)), rel=1e-9)
    assert modes.to_json()["modes"][0]["damping_ratio"] is None


def test_mesh_damping_enters_the_modal_estimate():
    """A torsional spur mesh with its damping ratio 0.07 of the mesh's own two-inertia mode:
    zeta of that mode is 0.07 (c = 2 zeta sqrt(k m_e), docs/model.md section 2). Tolerance 1e-9."""
    gear = {"type": "Gear", "pressure_angle": "20 deg", "mass": 1.0, "dofs": ["theta"]}
    model = gearnet.load({
        "options": {"gravity": False},
        "bodies": {"g1": {**gear, "base_radius": "50 mm", "inertia": 0.01},
                   "g2": {**gear, "base_radius": "80 mm", "inertia": 0.03}},
        "connectors": {"m": {"type": "Mesh", "between": ["g1", "g2"], "stiffness": 3e8, "damping_ratio": 0.07,
                             "varying_stiffness": "constant"}},
    })
    assert model.modes().damping_ratio[1] == pytest.approx(0.07, rel=1e-9)


def test_modal_estimate_against_the_damped_eigenvalues():
    """Three inertias, two damped shafts: the modal estimate equals -Re(lambda) / |lambda| of the
    damped state-space eigenvalues to O(zeta^2) (light damping: zeta ~ 1e-3, tolerance 1e-3 relative)."""
    js, ks, cs = [0.5, 1.0, 2.0], [1e5, 3e5], [2.0, 5.0]
    model = gearnet.load({
        "bodies": {f"b{i}": {"type": "Inertia", "inertia": j} for i, j in enumerate(js)},
        "connectors": {f"s{i}": {"type": "Shaft", "between": [f"b{i}", f"b{i + 1}"], "stiffness": k, "damping": c}
                       for i, (k, c) in enumerate(zip(ks, cs))},
    })
    modes = model.modes()
    M, K = np.diag(js), model.compiled.K
    Cm = model.compiled.C
    A = np.block([[np.zeros((3, 3)), np.eye(3)], [-np.linalg.solve(M, K), -np.linalg.solve(M, Cm)]])
    lam = np.linalg.eigvals(A)
    lam = lam[lam.imag > 1.0]  # the elastic pairs (the rigid-body mode is at 0)
    exact = np.sort(-lam.real / np.abs(lam))
    np.testing.assert_allclose(np.sort(modes.damping_ratio[1:]), exact, rtol=1e-3)
