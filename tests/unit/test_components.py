"""Connector tests against hand calculations: torsional meshes and shafts, the helical mesh's
axial force, the gyroscopic split on a turning carrier.

Each test states its tolerance and where the tolerance comes from. Models are small Python dicts
passed to gearnet.load (the same layout as the YAML files); the published tables are in
tests/literature.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import spinning_planet

import gearnet

TWO_PI = 2 * math.pi
# Closed-form results compared with a dense eigen/linear solve of a handful of DOFs: the only
# error is round-off, amplified at most by the conditioning of the small problem.
ROUND_OFF = 1e-9


def spur_gear(base_radius, inertia, mass=1.0, dofs=("theta",)):
    return {"type": "Gear", "base_radius": base_radius, "pressure_angle": "20 deg",
            "mass": mass, "inertia": inertia, "dofs": list(dofs)}


# ----------------------------------------------------------------------------- torsion


def test_spur_mesh_torsional_frequency():
    """Two gears with theta only, one spur mesh: f = sqrt(k (rb1^2/J1 + rb2^2/J2)) / 2 pi, plus one
    rigid-body mode at 0 Hz. Tolerance ROUND_OFF (the 2-DOF eigenproblem is solved exactly)."""
    k, rb1, j1, rb2, j2 = 3e8, 0.05, 0.01, 0.08, 0.03
    model = gearnet.load({
        "options": {"gravity": False},
        "bodies": {"g1": spur_gear(f"{rb1} m", j1), "g2": spur_gear(f"{rb2} m", j2)},
        "connectors": {"mesh": {"type": "Mesh", "between": ["g1", "g2"], "stiffness": k, "damping": 0}},
    })
    f = model.modes().frequency_hz
    assert len(f) == 2
    assert f[0] == 0.0
    assert f[1] == pytest.approx(math.sqrt(k * (rb1**2 / j1 + rb2**2 / j2)) / TWO_PI, rel=ROUND_OFF)


def test_two_inertia_shaft_frequency():
    """Two inertias on a shaft: f = sqrt(k (1/J1 + 1/J2)) / 2 pi, plus the rigid-body mode.
    Tolerance ROUND_OFF."""
    k, j1, j2 = 2.5e5, 0.4, 1.7
    model = gearnet.load({
        "bodies": {"rotor": {"type": "Inertia", "inertia": j1}, "generator": {"type": "Inertia", "inertia": j2}},
        "connectors": {"shaft": {"type": "Shaft", "between": ["rotor", "generator"], "stiffness": k}},
    })
    f = model.modes().frequency_hz
    assert len(f) == 2
    assert f[0] == 0.0
    assert f[1] == pytest.approx(math.sqrt(k * (1 / j1 + 1 / j2)) / TWO_PI, rel=ROUND_OFF)


# ----------------------------------------------------------------------------- helical mesh


def helical_pair(hand1, torque):
    hand2 = {"right": "left", "left": "right"}[hand1]

    def gear(teeth, hand):
        return {"type": "Gear", "teeth": teeth, "module": "4 mm", "helix_angle": "15 deg", "hand": hand,
                "pressure_angle": "20 deg", "face_width": "40 mm"}
    bearing = {"stiffness": {"x": "2e9 N/m", "y": "2e9 N/m", "z": "1e9 N/m"}}
    return {
        "options": {"gravity": False},
        "speed": {"body": "g1", "value": "1000 rpm"},
        "bodies": {"g1": gear(23, hand1), "g2": gear(71, hand2)},
        "connectors": {"mesh": {"type": "Mesh", "between": ["g1", "g2"]},
                       "b1": {"type": "Bearing", "body": "g1", **bearing},
                       "b2": {"type": "Bearing", "body": "g2", **bearing}},
        "loads": {"drive": {"type": "Torque", "body": "g1", "value": f"{torque} N*m"},
                  "load": {"type": "Torque", "body": "g2", "value": "balance"}},
    }


@pytest.mark.parametrize("hand1, torque", [("right", 500.0), ("left", 500.0), ("right", -500.0)])
def test_helical_mesh_axial_force(hand1, torque):
    """Static torque T on gear 1 (counter-clockwise positive), balance on gear 2.

    Hand calculation: F_t = T / r_pitch1 at the pitch circle, axial F_a = F_t tan(beta); each gear's
    axial bearing reaction has magnitude F_a, the two equal and opposite. The direction follows
    the hand rule of gearnet/components/mesh.py: a right-hand driver with a counter-clockwise torque
    is pushed towards +z (so its bearing pulls it towards -z); a left hand or a clockwise torque
    reverses it. Tolerance ROUND_OFF: the static solution is linear (one Newton step), the only
    error is round-off.
    """
    model = gearnet.load(helical_pair(hand1, torque))
    static = model.static()
    r_pitch1 = 23 * 4e-3 / math.cos(math.radians(15)) / 2
    f_axial = abs(torque) / r_pitch1 * math.tan(math.radians(15))
    z1 = static.support_force["b1"][model.compiled.support_dofs["b1"].index("z")]
    z2 = static.support_force["b2"][model.compiled.support_dofs["b2"].index("z")]
    assert abs(z1) == pytest.approx(f_axial, rel=ROUND_OFF)
    assert z2 == pytest.approx(-z1, rel=ROUND_OFF)
    push_on_gear1 = (1 if hand1 == "right" else -1) * math.copysign(1.0, torque)  # +1: mesh pushes g1 to +z
    assert math.copysign(1.0, -z1) == push_on_gear1  # the bearing reaction opposes the mesh's push


# ----------------------------------------------------------------------------- rotating frames


def test_planet_gyroscopic_split():
    """A planet (x, y only) on an isotropic bearing k to a carrier turning at W: in the carrier
    frame m (q'' + 2 W J q' - W^2 q) + k q = 0, so with z = x + i y, (lambda + W)^2 = k / m:
    frequencies sqrt(k/m) - W and sqrt(k/m) + W.

    The sun, ring and meshes the stage block needs are decoupled (conftest.spinning_planet): they
    move the two frequencies by about 1e-8 relative, hence the tolerance 1e-6.
    """
    w, k, m = 100.0, 1e6, 1.0
    model = gearnet.load(spinning_planet(w, k, m))
    assert model.speeds["s.carrier"] == pytest.approx(w, rel=1e-12)
    f = model.modes().frequency_hz
    w0 = math.sqrt(k / m)
    for expected in ((w0 - w) / TWO_PI, (w0 + w) / TWO_PI):
        nearest = f[np.argmin(np.abs(f - expected))]
        assert nearest == pytest.approx(expected, rel=1e-6)
