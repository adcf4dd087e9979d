"""TorsionalCoupling (gearnet/components/coupling.py, gearnet/kernel/coupling.py) on its own and in
a drivetrain: schema, hand calculations of its stiffness, damping and free play, and the compiled
kernel against the reference oracle. Each test states its tolerance and where it comes from."""
from __future__ import annotations

import math

import numpy as np
import pytest

import gearnet
from gearnet.components.bodies import Inertia
from gearnet.components.coupling import TorsionalCoupling
from gearnet.errors import SpecErrors
from gearnet.kernel.rhs import forces, state_derivative
from gearnet.layout import Layout
from tests.oracle.reference import reference_acceleration

ROUND_OFF = 1e-9  # closed forms against dense solves of two or three DOFs: round-off only
K, JA, JB = 2.4e5, 0.7, 1.9  # N m/rad, kg m^2


def two_inertias(**coupling):
    return {
        "options": {"gravity": False},
        "bodies": {"gearbox_out": {"type": "Inertia", "inertia": JA}, "generator": {"type": "Inertia", "inertia": JB}},
        "connectors": {"coupling": {"type": "TorsionalCoupling", "between": ["gearbox_out", "generator"],
                                    "stiffness": f"{K} N*m/rad", **coupling}},
    }


# --------------------------------------------------------------------------- on its own

def test_built_on_its_own_with_units():
    c = TorsionalCoupling.build("c", {"between": ["a", "b"], "stiffness": "240 kN*m/rad", "dead_band": "0.5 deg",
                                      "damping": "35 N*m*s/rad"})
    assert (c.ports, c.stiffness, c.damping) == (("a", "b"), 2.4e5, 35.0)
    assert c.dead_band == pytest.approx(math.radians(0.5), rel=1e-15)
    a, b = Inertia.build("a", {"inertia": JA}), Inertia.build("b", {"inertia": JB})
    layout = Layout({"a": a, "b": b}, {"a": 10.0, "b": 10.0})
    assert c.speed_constraint(layout.bodies) == {"a": 1.0, "b": -1.0}
    assert c.check(layout.bodies) == []


@pytest.mark.parametrize("spec, key, message", [
    ({"between": ["a", "b"], "stiffness": -1.0}, "stiffness", "must be positive"),
    ({"between": ["a", "b"], "stiffness": 1e5, "stifness": 1.0}, "stifness", "did you mean 'stiffness'"),
    ({"between": ["a", "b"], "stiffness": 1e5, "dead_band": "-1 deg"}, "dead_band", "must not be negative"),
    ({"between": ["a", "ground"], "stiffness": 1e5}, "between", "'ground' is not a body"),
    ({"between": ["a"], "stiffness": 1e5}, "between", "needs between"),
])
def test_bad_values_are_located(spec, key, message):
    with pytest.raises(SpecErrors) as err:
        TorsionalCoupling.build("c", spec)
    assert any(e.key.endswith(key) and message in e.message for e in err.value.errors), str(err.value)


def test_damping_from_ratio():
    """c = 2 zeta sqrt(k J_a J_b / (J_a + J_b)) (docs/model.md section 8.6); exact arithmetic."""
    model = gearnet.load(two_inertias(damping_ratio=0.04))
    c = model.compiled.kernel.cp_par[0, 1]
    assert c == pytest.approx(2 * 0.04 * math.sqrt(K * JA * JB / (JA + JB)), rel=1e-15)


# --------------------------------------------------------------------------- in a drivetrain

def test_two_inertia_frequency():
    """f = sqrt(k (1/J_a + 1/J_b)) / 2 pi and one rigid-body mode. Tolerance ROUND_OFF."""
    f = gearnet.load(two_inertias(damping=0)).modes().frequency_hz
    assert f[0] == 0.0
    assert f[1] == pytest.approx(math.sqrt(K * (1 / JA + 1 / JB)) / (2 * math.pi), rel=ROUND_OFF)


def test_dead_band_torque_by_hand():
    """T = k (phi - b sign phi) + c phi' outside the free play, nothing (damping included) inside.
    Exact to round-off of a handful of operations."""
    b, c = math.radians(0.2), 50.0
    model = gearnet.load(two_inertias(dead_band=f"{b} rad", damping=f"{c} N*m*s/rad"))
    d, f = model.compiled.kernel, np.zeros(2)
    for phi, rate, torque in ((3 * b, 0.4, K * 2 * b + c * 0.4), (-3 * b, 0.4, -K * 2 * b + c * 0.4),
                              (0.5 * b, 0.4, 0.0), (-b, -2.0, 0.0)):
        forces(0.0, np.array([phi, 0.0]), np.array([rate, 0.0]), d, f)
        assert f == pytest.approx([-torque, torque], rel=1e-12, abs=1e-9)


def test_static_twist_with_free_play():
    """A torque T on the gearbox side, the generator held by a torsional support: the static twist is
    T / k + b (the free play taken up first). Tolerance 1e-9 (Newton's convergence)."""
    b, T = math.radians(0.3), 1.2e4
    doc = two_inertias(dead_band=f"{b} rad")
    doc["connectors"]["hold"] = {"type": "Bearing", "body": "generator", "stiffness": {"theta": "1e9 N*m/rad"}}
    doc["loads"] = {"drive": {"type": "Torque", "body": "gearbox_out", "value": f"{T} N*m"}}
    model = gearnet.load(doc)
    st = model.static()
    twist = st.q[0] - st.q[1]
    assert twist == pytest.approx(T / K + b, rel=1e-9)
    # the torque transmitted, positive in the direction of power flow (issue 15; was -T, on gearbox_out)
    assert st.support_force["coupling"][0] == pytest.approx(T, rel=1e-9)


def test_post_pass_channels():
    """The post-pass torque and twist equal the kernel law at each output sample (round-off); the
    torque is the one transmitted from the driven gearbox side to the generator (positive in the
    direction of power flow, issue 15: it was the torque on gearbox_out, of the other sign)."""
    b = math.radians(0.05)
    doc = two_inertias(dead_band=f"{b} rad", damping=10.0)
    doc["loads"] = {"drive": {"type": "Torque", "body": "gearbox_out", "value": "3 kN*m"},
                    "brake": {"type": "Torque", "body": "generator", "value": "-2 kN*m"}}
    model = gearnet.load(doc)
    res = model.simulate(0.05, dt=1e-5, method="rk4", output_dt=1e-3, initial="rest")
    twist = res.q[:, 0] - res.q[:, 1]
    rate = res.v[:, 0] - res.v[:, 1]
    outside = np.abs(twist) > b
    expected = np.where(outside, K * (twist - b * np.sign(twist)) + 10.0 * rate, 0.0)
    np.testing.assert_allclose(res.support_force["coupling"][:, 0], expected, rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(res.channels["coupling.twist"], twist, rtol=0, atol=0)
    assert res.support_dofs["coupling"] == ["theta"]


@pytest.mark.equivalence
def test_compiled_kernel_equals_reference():
    """state_derivative against the oracle (tests/oracle/reference.py) on random states inside and
    outside the free play, in a geared train: relative 1e-9 (the two paths sum the same terms in
    other orders)."""
    model = gearnet.load({
        "options": {"gravity": True},
        "speed": {"body": "pinion", "value": "600 rpm"},
        "bodies": {
            "pinion": {"type": "Gear", "teeth": 21, "module": "3 mm", "pressure_angle": "20 deg",
                       "face_width": "30 mm"},
            "wheel": {"type": "Gear", "teeth": 67, "module": "3 mm", "pressure_angle": "20 deg", "face_width": "30 mm"},
            "generator": {"type": "Inertia", "inertia": 0.8}},
        "connectors": {
            "mesh": {"type": "Mesh", "between": ["pinion", "wheel"], "varying_stiffness": "rectangular"},
            "coupling": {"type": "TorsionalCoupling", "between": ["wheel", "generator"], "stiffness": "5e4 N*m/rad",
                         "dead_band": "0.01 rad", "damping_ratio": 0.05},
            "b1": {"type": "Bearing", "body": "pinion", "stiffness": {"x": 1e9, "y": 1e9, "z": 1e9}},
            "b2": {"type": "Bearing", "body": "wheel", "stiffness": {"x": 1e9, "y": 1e9, "z": 1e9}}},
        "loads": {"drive": {"type": "Torque", "body": "pinion", "value": "100 N*m"},
                  "load": {"type": "Torque", "body": "generator", "value": "balance"}},
    })
    rng = np.random.default_rng(7)
    n = model.n_dofs
    dy = np.empty(2 * n)
    i_wheel, i_gen = model.dof_names.index("wheel.theta"), model.dof_names.index("generator.theta")
    for k in range(20):
        q, v = 1e-5 * rng.standard_normal(n), 1e-2 * rng.standard_normal(n)
        q[i_gen] = q[i_wheel] + (0.002 if k % 2 else 0.03) * rng.choice([-1, 1])  # inside / outside the play
        t = rng.uniform(0, 1)
        state_derivative(t, np.concatenate([q, v]), model.compiled.kernel, dy)
        a_ref = reference_acceleration(model, t, q, v)
        np.testing.assert_allclose(dy[n:], a_ref, rtol=1e-9, atol=1e-9 * np.abs(a_ref).max())
