"""Literature tier: the assembled model against published tables.

- Lin & Parker (1999), J. Vib. Acoust. 121:316: the natural frequencies of their example planetary
  stage (docs/model.md section 7), 3, 4 and 5 planets; 6 planets, the count they computed on radii
  where five fit (a lumped model: a warning, not an error), by the mode structure they prove.
- Ren et al. (2015): the gearbox's nominal speeds and characteristic frequencies, from its teeth
  counts and 17 rpm (docs/model.md section 5), to the digits published.
"""
from __future__ import annotations

import math
from decimal import Decimal

import numpy as np
import pytest
from conftest import LIN_PARKER_YAML, ROOT, SEED_YAML, run_cli, write_yaml

import gearnet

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


def _multiplicities(f, rel=1e-6):
    """The distinct frequencies of `f` (sorted) and how many times each occurs (within rel)."""
    groups = []
    for x in np.sort(f):
        if groups and abs(x - groups[-1][0]) <= rel * max(x, 1.0):
            groups[-1][1] += 1
        else:
            groups.append([x, 1])
    return [g[0] for g in groups], [g[1] for g in groups]


def test_lin_parker_six_planets_assemble_with_a_warning_and_have_their_modes(capsys):
    """Issue 15: six planets of 100.3 mm outer diameter on an 88.4 mm carrier radius overlap (five
    fit), but Lin & Parker computed N = 6 on this lumped stage (no teeth counts): it assembles, with
    one located warning. Their structure for N equally spaced planets (Lin & Parker 1999, sections
    3-5): 3 (N + 3) = 27 modes, 6 rotational (single), 6 translational pairs, and 3 planet-mode
    frequencies each N - 3 = 3 times, at the published 1808.2, 5963.8, 6981.7 Hz (planet modes do
    not depend on N; 0.1 %, as above). Degeneracy tolerance 1e-6 relative (round-off of the
    eigensolver, far below the closest distinct pair's spacing)."""
    six = "stages.stage1.planets=6"
    code, out, err = run_cli(capsys, "info", LIN_PARKER_YAML, "--set", six)
    assert code == 0, err
    (line,) = err.splitlines()
    assert line.startswith("--set stages.stage1.planets: warning: planets 1 and 2 overlap"), line
    assert "at most 5 such planets fit" in line and "no teeth counts" in line

    model = gearnet.load(LIN_PARKER_YAML, overrides=[six])
    assert len(model.spec.warnings) == 1
    modes = model.modes()
    f = modes.frequency_hz
    assert len(f) == 27
    values, counts = _multiplicities(f)
    assert sorted(counts) == [1] * 6 + [2] * 6 + [3] * 3, list(zip(values, counts))
    planet = [v for v, c in zip(values, counts) if c == 3]
    np.testing.assert_allclose(planet, LP_PLANET, rtol=LP_REL)
    planet_modes = [k for k, x in enumerate(f) if any(abs(x - p) <= 1e-6 * p for p in planet)]
    assert len(planet_modes) == 9
    for k in planet_modes:  # the sun, ring and carrier do not move (round-off)
        share = modes.energy_by_body(k)
        assert sum(share[f"stage1.{b}"] for b in ("sun", "ring", "carrier")) < 1e-12


def test_overlapping_planets_with_teeth_counts_are_an_error():
    """Teeth counts make the geometry real: six planets of the bundled gearbox (150 / 6 teeth
    assemble) overlap on its carrier, an error that says how many fit."""
    with pytest.raises(gearnet.SpecErrors, match=r"planets 1 and 2 overlap: .* \(at most 4 such planets fit"):
        gearnet.load(ROOT / "assemblies" / "ren2015_wind_turbine.yaml", overrides=["stages.stage1.planets=6"])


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


