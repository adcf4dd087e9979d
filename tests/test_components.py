"""Component tests against hand calculations and published numbers.

Each test states its tolerance and where the tolerance comes from. Models are small Python dicts
passed to gearnet.load (the same layout as the YAML files), except the Lin & Parker stage
(assemblies/lin_parker_1999.yaml) and the seed gearbox (tests/models/seed_kinematics.yaml).
"""
from __future__ import annotations

import math
from decimal import Decimal

import numpy as np
import pytest

import gearnet

from conftest import LIN_PARKER_YAML, SEED_YAML, write_yaml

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

    The stage block needs a sun, a ring and meshes: they are made heavy and stiffly supported, and
    the meshes 1e-3 N/m (1e-9 of k); the carrier inertia is 1e6 kg m^2 so that its free rotation
    adds r_c^2 m / J_c = 1e-8 to the planet's tangential compliance. These couplings move the two
    frequencies by about 1e-8 relative, hence the tolerance 1e-6.
    """
    w, k, m = 100.0, 1e6, 1.0
    stiff = {"x": "1e14 N/m", "y": "1e14 N/m"}
    heavy = {"mass": 1e3, "inertia": 1e3, "pressure_angle": "20 deg"}
    model = gearnet.load({
        "options": {"gravity": False, "dofs": ["x", "y", "theta"]},
        "speed": {"body": "s.carrier", "value": f"{w} rad/s"},
        "stages": {"s": {
            "planets": 1,
            "sun": {**heavy, "base_radius": "40 mm"},
            "ring": {**heavy, "base_radius": "150 mm"},
            "planet": {"mass": m, "inertia": 1e-3, "base_radius": "50 mm", "pressure_angle": "20 deg",
                       "dofs": ["x", "y"]},
            "carrier": {"mass": 1e3, "inertia": 1e6, "radius": "100 mm"},
            "sun_mesh": {"stiffness": "1e-3 N/m", "damping": 0},
            "ring_mesh": {"stiffness": "1e-3 N/m", "damping": 0},
            "planet_bearing": {"stiffness": {"x": k, "y": k}},
            "sun_support": {"stiffness": stiff},
            "carrier_support": {"stiffness": stiff},
            "ring_support": {"stiffness": {**stiff, "theta": "1e14 N*m/rad"}},
        }},
    })
    assert model.speeds["s.carrier"] == pytest.approx(w, rel=1e-12)
    f = model.modes().frequency_hz
    w0 = math.sqrt(k / m)
    for expected in ((w0 - w) / TWO_PI, (w0 + w) / TWO_PI):
        nearest = f[np.argmin(np.abs(f - expected))]
        assert nearest == pytest.approx(expected, rel=1e-6)


# ----------------------------------------------------------------------------- Lin & Parker (1999)

# MODEL.md section 7, published to 0.1 Hz; the test tolerance is 0.1 % (their rounding is 1e-4 at
# 743 Hz; the rest of the margin covers their own numerical solution).
LP_ROTATIONAL = [0.0, 1475.7, 1930.3, 2658.3, 7462.8, 11775.3]
LP_TRANSLATIONAL = [743.2, 1102.4, 1896.0, 2276.4, 6986.3, 9647.9]
LP_PLANET = [1808.2, 5963.8, 6981.7]
LP_REL = 1e-3


def test_lin_parker_three_planets(lin_parker_modes):
    """All 18 frequencies of the 3-planet stage: rotational once, translational twice, each to 0.1 %."""
    expected = np.sort(LP_ROTATIONAL + 2 * LP_TRANSLATIONAL)
    f = np.sort(lin_parker_modes.frequency_hz)
    assert len(f) == len(expected)
    assert f[0] == 0.0  # the rigid-body mode
    np.testing.assert_allclose(f[1:], expected[1:], rtol=LP_REL)


@pytest.mark.parametrize("planets", [4, 5])
def test_lin_parker_planet_modes(tmp_path, planets):
    """4 and 5 planets: 1808.2, 5963.8, 6981.7 Hz, each N - 3 times (0.1 %), and these are planet
    modes: the sun, ring and carrier do not move (kinetic-energy share below 1e-12, round-off)."""
    text = LIN_PARKER_YAML.read_text()
    assert text.count("planets: 3") == 1
    model = gearnet.load(write_yaml(tmp_path, "lin_parker.yaml", text.replace("planets: 3", f"planets: {planets}")))
    modes = model.modes()
    f = modes.frequency_hz
    for expected in LP_PLANET:
        near = np.nonzero(np.abs(f - expected) <= LP_REL * expected)[0]
        assert len(near) == planets - 3, (expected, f[near])
        for k in near:
            share = modes.energy_by_body(k)
            central = sum(share[f"stage1.{b}"] for b in ("sun", "ring", "carrier"))
            assert central < 1e-12


# ----------------------------------------------------------------------------- seed kinematics


def assert_rounds_to(value: float, published: str):
    """value agrees with a published number to the digits written: within half a unit of its last digit."""
    half_unit = 0.5 * 10.0 ** Decimal(published).as_tuple().exponent
    assert abs(value - float(published)) <= half_unit, (value, published)


def test_seed_kinematics():
    """MODEL.md section 5 table from Model.characteristic_frequencies and the nominal speeds, each to
    the digits given (half a unit in the last digit)."""
    model = gearnet.load(SEED_YAML)
    freq = model.characteristic_frequencies()
    hz = {name: w / TWO_PI for name, w in model.speeds.items()}
    assert freq["stage1.carrier.shaft"] == pytest.approx(abs(hz["stage1.carrier"]), rel=1e-15)

    assert_rounds_to(freq["stage1.carrier.shaft"], "0.2833")
    assert abs(hz["stage1.ring"]) < 1e-12  # held
    planetary = [f for name, f in freq.items() if name.startswith("stage1.") and name.endswith(".mesh")]
    assert len(planetary) == 6
    for f in planetary:  # the sun-planet and ring-planet meshes share z_r f_c
        assert f == pytest.approx(planetary[0], rel=1e-12)
        assert_rounds_to(f, "34.85")
    assert hz["gear1"] == pytest.approx(hz["stage1.sun"], rel=1e-12)
    assert_rounds_to(freq["gear1.shaft"], "1.574")
    assert_rounds_to(freq["intermediate_mesh.mesh"], "163.70")
    assert hz["gear3"] == pytest.approx(hz["gear2"], rel=1e-12)
    assert_rounds_to(freq["gear2.shaft"], "7.118")
    assert_rounds_to(freq["high_speed_mesh.mesh"], "697.5")
    assert_rounds_to(freq["gear4.shaft"], "27.90")
    assert_rounds_to(freq["gear4.shaft"] / freq["stage1.carrier.shaft"], "98.47")
    # Senses (every rotation counter-clockwise positive): the sun turns with the carrier, each
    # external mesh reverses the sense.
    assert hz["stage1.carrier"] > 0 and hz["stage1.sun"] > 0 and hz["gear2"] < 0 and hz["gear4"] > 0


