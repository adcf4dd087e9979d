"""The wind climate of a life (gearnet/physics/wind_climate.py) against IEC 61400-1 ed. 3: the
Rayleigh distribution of the 10-minute mean, P(V < v) = 1 - exp(-pi/4 (v / V_ave)^2), V_ave = 0.2
V_ref of the class (table 1). Exact formulas: tolerances are rounding (1e-12)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from gearnet.physics.wind_climate import HOURS_PER_YEAR, WindClimate, life_hours


def test_the_iec_classes_are_rayleigh_with_their_annual_means():
    for cls, v_ave in (("I", 10.0), ("II", 8.5), ("III", 7.5)):
        c = WindClimate.iec_class(cls)
        assert c.shape == 2.0 and c.annual_mean == pytest.approx(v_ave, rel=1e-12)
        assert float(c.cdf(v_ave)) == pytest.approx(1 - math.exp(-math.pi / 4), rel=1e-12)
        assert float(c.cdf(2 * v_ave)) == pytest.approx(1 - math.exp(-math.pi), rel=1e-12)
    with pytest.raises(ValueError, match="one of I, II, III"):
        WindClimate.iec_class("IV")


def test_bins_reach_midway_and_half_a_bin_beyond_the_ends():
    c = WindClimate.rayleigh(8.5)
    edges, prob = c.bin_probabilities([8, 4, 6, 6])  # repeated and unsorted: seeds of one bin
    assert np.allclose(edges, [3, 5, 7, 9])
    assert np.allclose(prob, np.diff(c.cdf([3, 5, 7, 9])), rtol=1e-12)


def test_life_hours_add_up_with_the_share_outside_the_bins():
    c = WindClimate.weibull(2.2, 9.0)
    hours = life_hours(c, np.arange(4, 26, 2), 20)
    inside = sum(h for v, h in hours.items() if v is not None)
    assert inside + hours[None] * 20 * HOURS_PER_YEAR == pytest.approx(20 * HOURS_PER_YEAR, rel=1e-12)
    assert hours[None] == pytest.approx(float(c.cdf(3.0) + 1 - c.cdf(25.0)), rel=1e-9)


def test_a_climate_outside_the_physical_range_is_refused():
    # the windiest sites have annual means near 20 m/s; measured Weibull shapes are about 1 to 4
    for bad in (0.0, -8.0, math.nan, math.inf, 26.0):
        with pytest.raises(ValueError, match="annual mean wind speed must be > 0 and <= 25 m/s"):
            WindClimate.rayleigh(bad)
    for k in (0.0, 0.4, 11.0, math.nan, math.inf):
        with pytest.raises(ValueError, match="shape k must be from 0.5 to 10"):
            WindClimate.weibull(k, 9.0)
    for c in (0.0, -1.0, 31.0, math.nan, math.inf):
        with pytest.raises(ValueError, match="scale C must be > 0 and <= 30 m/s"):
            WindClimate.weibull(2.0, c)
    assert WindClimate.weibull(10.0, 30.0).annual_mean == pytest.approx(30.0 * math.gamma(1.1), rel=1e-12)
