"""Campbell diagram (gearnet.design.campbell) against hand calculations: a planet on a turning
carrier follows sqrt(k/m) -/+ Omega over the whole grid, a crossing equals the analytic one, the
margin to the operating range, the speed grid, held loads and the recording.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import spinning_planet

import gearnet
from gearnet.design.campbell import RPM, campbell, excitation_lines, held_loads, operating_margin, speed_grid

TWO_PI = 2 * math.pi
W0 = 1000.0  # rad/s: sqrt(k/m) of the planet on its bearing
ROUND_OFF = 1e-9



@pytest.fixture(scope="module")
def planet_diagram():
    """0 .. 5000 rpm (0 .. 0.52 sqrt(k/m)) in 250 rpm steps."""
    return campbell(gearnet.load(spinning_planet()), speed_grid(0, 5000, 250))


def branch(diagram, analytic_hz) -> int:
    """The tracked mode nearest the analytic branch at the second speed (the first is degenerate)."""
    return int(np.argmin(np.abs(diagram.frequency_hz[1] - analytic_hz[1])))


def test_gyroscopic_split_across_the_range(planet_diagram):
    """Two tracked modes follow (sqrt(k/m) - W) / 2 pi and (sqrt(k/m) + W) / 2 pi at every speed
    of the grid, each one mode throughout (the tracking keeps the branch). Tolerance 1e-6: the
    decoupled sun, ring and meshes move them by about 1e-8 (spinning_planet)."""
    w = planet_diagram.speed_rpm * RPM
    for analytic in ((W0 - w) / TWO_PI, (W0 + w) / TWO_PI):
        k = branch(planet_diagram, analytic)
        np.testing.assert_allclose(planet_diagram.frequency_hz[:, k], analytic, rtol=1e-6)
        assert planet_diagram.mode_label(k).startswith("s.planet1 ")


def test_crossing_of_the_backward_branch(planet_diagram):
    """The backward branch (W0 - W) / 2 pi meets the carrier's shaft line W / 2 pi at W = W0 / 2.
    Both are linear in the speed, so the interpolated crossing is exact up to the 1e-8 of the
    decoupled parts: tolerance 1e-6 relative on the speed and the frequency."""
    w = planet_diagram.speed_rpm * RPM
    k = branch(planet_diagram, (W0 - w) / TWO_PI)
    line = next(ln for ln in planet_diagram.lines if "s.carrier.shaft" in (ln.name, *ln.same))
    assert line.order == pytest.approx(1.0, rel=ROUND_OFF)
    number = planet_diagram.mode_number(k)
    found = [c for c in planet_diagram.crossings if c.mode == number and c.excitation == line.name]
    assert len(found) == 1
    assert found[0].speed_rpm == pytest.approx(W0 / 2 / RPM, rel=1e-6)
    assert found[0].frequency_hz == pytest.approx(W0 / 2 / TWO_PI, rel=1e-6)


def test_crossing_of_a_constant_mode():
    """Two inertias on a shaft: one mode f0 = sqrt(k (1/J1 + 1/J2)) / 2 pi at every speed, crossed
    by the shaft line n / 60 at n = 60 f0 rpm, and by nothing else. Both linear in n: the
    interpolated crossing is exact, tolerance ROUND_OFF."""
    k, j1, j2 = 2.5e5, 0.4, 1.7
    f0 = math.sqrt(k * (1 / j1 + 1 / j2)) / TWO_PI
    model = gearnet.load({
        "bodies": {"rotor": {"type": "Inertia", "inertia": j1}, "generator": {"type": "Inertia", "inertia": j2}},
        "connectors": {"shaft": {"type": "Shaft", "between": ["rotor", "generator"], "stiffness": k}},
        "speed": {"body": "rotor", "value": "1000 rpm"},
    })
    diagram = campbell(model, speed_grid(0, 10000, 300))
    np.testing.assert_allclose(diagram.frequency_hz[:, 0], f0, rtol=ROUND_OFF)
    assert len(diagram.lines) == 1  # the two shaft speeds are one order: one line
    assert {diagram.lines[0].name, *diagram.lines[0].same} == {"rotor.shaft", "generator.shaft"}
    assert len(diagram.crossings) == 1
    c = diagram.crossings[0]
    assert c.speed_rpm == pytest.approx(60 * f0, rel=ROUND_OFF)
    assert c.frequency_hz == pytest.approx(f0, rel=ROUND_OFF)
    assert c.margin_percent == pytest.approx(100 * (60 * f0 - 1000) / 1000, rel=ROUND_OFF)
    assert diagram.operating_rpm == pytest.approx((1000, 1000), rel=ROUND_OFF)


def test_operating_margin():
    """% of the nearer bound, > 0 outside, < 0 inside, 0 on a bound; a bound of 0 takes the other
    as its reference. Exact arithmetic: tolerance ROUND_OFF."""
    assert operating_margin(8, 10, 20) == pytest.approx(20, rel=ROUND_OFF)
    assert operating_margin(25, 10, 20) == pytest.approx(25, rel=ROUND_OFF)
    assert operating_margin(12, 10, 20) == pytest.approx(-20, rel=ROUND_OFF)
    assert operating_margin(18, 10, 20) == pytest.approx(-10, rel=ROUND_OFF)
    assert operating_margin(10, 10, 20) == 0
    assert operating_margin(2, 0, 20) == pytest.approx(-10, rel=ROUND_OFF)


def test_speed_grid():
    """The grid includes MAX when the step lands on it; bad grids are ValueErrors naming the problem."""
    np.testing.assert_allclose(speed_grid(0, 25, 0.5), np.arange(51) * 0.5, rtol=0, atol=1e-12)
    assert len(speed_grid(0, 1, 0.3)) == 4
    for bad, word in (((0, 10, 0), "step"), ((5, 5, 1), "MAX"), ((0, 1e5, 1e-3), "at most"),
                      ((0, 1e9, 1e3), "within"), ((0, 1e5, 1e-300), "at most")):
        with pytest.raises(ValueError, match=word):
            speed_grid(*bad)


def test_held_loads_reproduce_the_operating_modes():
    """Held loads at the file's own speed are the static solve's loads: the diagram at that speed
    equals Model.modes() (same equations, same order: tolerance ROUND_OFF), and 0 rpm is defined
    for a wind torque (P / Omega is not)."""
    model = gearnet.load("ren2015_wind_turbine")
    rated = model.spec.input_speed[1] / RPM
    held = held_loads(model)
    assert set(held) == set(model.spec.loads)
    diagram = campbell(model, [0.0, rated])
    np.testing.assert_allclose(np.sort(diagram.frequency_hz[1]), model.modes().frequency_hz[1:], rtol=ROUND_OFF)
    assert np.all(diagram.frequency_hz[0] > 0)


def test_loads_at_each_speed_name_the_speed():
    """loads='speed' lowers the wind torque at 0 rpm, where P / Omega is undefined: one ValueError
    naming the speed."""
    model = gearnet.load("ren2015_wind_turbine")
    with pytest.raises(ValueError, match=r"^at 0 rpm: .*wind torque"):
        campbell(model, [0.0, 17.0], loads="speed")


def test_excitation_lines():
    """Mesh frequencies get harmonics 1..H, other frequencies one line; one order is one line (the
    others in `same`); a zero line (a fixed ring) is dropped; order = f / (|n| / 60). Tolerance
    ROUND_OFF."""
    speeds = np.array([0.0, 30.0, 60.0])
    characteristic = [{"a.mesh": 20 * n / 60, "b.shaft": n / 60, "c.shaft": n / 60, "ring.shaft": 0.0,
                       "d.cage": 0.4 * n / 60} for n in speeds]
    lines = excitation_lines(characteristic, speeds, harmonics=3)
    assert [(ln.name, ln.harmonic) for ln in lines] == [("d.cage", 1), ("b.shaft", 1), ("a.mesh x1", 1),
                                                       ("a.mesh x2", 2), ("a.mesh x3", 3)]
    assert lines[1].same == ("c.shaft",)
    np.testing.assert_allclose([ln.order for ln in lines], [0.4, 1, 20, 40, 60], rtol=ROUND_OFF)
    np.testing.assert_allclose(lines[3].frequency_hz, 40 * speeds / 60, rtol=ROUND_OFF)
