"""Literature tier: the Campbell diagram of the Lin & Parker (1999) stage at zero speed gives their
published natural frequencies (docs/model.md section 7), and turning the carrier splits each
translational pair into forward and backward whirl.

The stage is driven through its carrier (the ring held by its torsional support), as in
tests/conftest.py's lin_parker_turning, but without damping or gravity (Lin & Parker's table is
undamped, planar, at rest).
"""
from __future__ import annotations

import numpy as np
import pytest
from conftest import LIN_PARKER_YAML, read_yaml
from test_lin_parker_and_kinematics import LP_REL, LP_ROTATIONAL, LP_TRANSLATIONAL

import gearnet
from gearnet.design.campbell import campbell, speed_grid


@pytest.fixture(scope="module")
def diagram():
    doc = read_yaml(LIN_PARKER_YAML)
    doc["speed"] = {"body": "stage1.carrier", "value": "0 rpm"}
    return campbell(gearnet.load(doc), speed_grid(0, 3000, 500))


def test_zero_speed_gives_the_published_frequencies(diagram):
    """The first grid point (0 rpm): all 17 elastic frequencies of the 3-planet stage, rotational
    once, translational twice, to 0.1 % (the tolerance of the Lin & Parker test: their table's
    rounding and their own numerical solution); the rigid-body mode is left out of the diagram."""
    expected = np.sort(LP_ROTATIONAL[1:] + 2 * LP_TRANSLATIONAL)
    assert diagram.speed_rpm[0] == 0.0
    assert diagram.rigid_modes == 1
    np.testing.assert_allclose(np.sort(diagram.frequency_hz[0]), expected, rtol=LP_REL)


def test_turning_carrier_splits_the_translational_pairs(diagram):
    """At 3000 rpm (50 Hz of carrier) the lowest translational pair (743.2 Hz at rest) is two
    modes, forward and backward whirl in the carrier frame, at most 2 x 50 Hz apart (to first order
    the split is 2 Omega times the mode's gyroscopic share, at most 1; measured 92.8 Hz). A
    qualitative check (Lin & Parker publish no speed dependence): the split exceeds 1 Hz, far
    above the round-off of a degenerate pair (below 1e-6 of 743 Hz at rest), and stays under 100 Hz."""
    at_rest = np.sort(diagram.frequency_hz[0])
    turning = np.sort(diagram.frequency_hz[-1])
    pair_at_rest = at_rest[np.abs(at_rest - 743.2) <= LP_REL * 743.2]
    assert len(pair_at_rest) == 2 and abs(pair_at_rest[1] - pair_at_rest[0]) < 1e-6 * 743.2
    lowest = turning[:2]
    assert 1.0 < lowest[1] - lowest[0] < 100.0
