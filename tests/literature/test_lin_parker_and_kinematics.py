"""Literature tier: the assembled model against published tables.

- Lin & Parker (1999), J. Vib. Acoust. 121:316: the natural frequencies of their example planetary
  stage (docs/model.md section 7), 3, 4 and 5 planets.
- Ren et al. (2015): the gearbox's nominal speeds and characteristic frequencies, from its teeth
  counts and 17 rpm (docs/model.md section 5), to the digits published.
"""
from __future__ import annotations

import math
from decimal import Decimal

import numpy as np
import pytest

import gearnet

from conftest import LIN_PARKER_YAML, SEED_YAML, write_yaml

TWO_PI = 2 * math.pi

# ----------------------------------------------------------------------------- Lin & Parker (1999)

# docs/model.md section 7, published to 0.1 Hz; the test tolerance is 0.1 % (their rounding is 1e-4 at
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
    """docs/model.md section 5 table from Model.characteristic_frequencies and the nominal speeds, each to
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


