"""The wind climate of a turbine's life: how many hours it spends at each mean wind speed.

IEC 61400-1 (ed. 3, 6.3.1.1 and table 1) takes the 10-minute mean wind speed at hub height as
Rayleigh distributed, P(V < v) = 1 - exp(-pi/4 (v / V_ave)^2), with the annual mean V_ave = 0.2
V_ref of the turbine class (I: V_ref 50 m/s, V_ave 10 m/s; II: 42.5, 8.5; III: 37.5, 7.5). A site
may give a Weibull distribution instead, P(V < v) = 1 - exp(-(v / C)^k) (k = 2 and C = 2 V_ave /
sqrt(pi) is the Rayleigh case).

A load-case set simulates a few mean wind speeds (bins, e.g. 4, 6, ..., 24 m/s); each stands for
the interval around it, from midway to its neighbours, the first and last bins reaching half a bin
width beyond their speeds (IEC 61400-1 7.4.1 / 61400-4: bins of at most 2 m/s from cut-in to
cut-out). Hours outside the simulated range (below cut-in, above cut-out: the turbine idles or is
parked) are not counted, and the fraction of the life they take is reported.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

HOURS_PER_YEAR = 8766.0  # 365.25 days
CLASS_V_AVE = {"I": 10.0, "II": 8.5, "III": 7.5}  # m/s, 0.2 V_ref (IEC 61400-1 ed. 3 table 1)
# Physical ranges: the windiest sites on record have annual means near 20 m/s; measured Weibull
# shapes of 10-minute means lie between about 1 and 4.
MAX_ANNUAL_MEAN = 25.0  # m/s
MAX_SCALE = 30.0  # m/s, the Weibull scale C (1.13 V_ave for k = 2)
SHAPE_RANGE = (0.5, 10.0)


@dataclass(frozen=True)
class WindClimate:
    """A Weibull distribution of the 10-minute mean wind speed (shape k, scale C in m/s)."""

    shape: float
    scale: float

    @classmethod
    def iec_class(cls, turbine_class: str) -> "WindClimate":
        key = str(turbine_class).upper()
        if key not in CLASS_V_AVE:
            raise ValueError(f"IEC turbine class {turbine_class!r}: one of {', '.join(CLASS_V_AVE)}")
        return cls.rayleigh(CLASS_V_AVE[key])

    @classmethod
    def rayleigh(cls, annual_mean: float) -> "WindClimate":
        if not 0 < annual_mean <= MAX_ANNUAL_MEAN:
            raise ValueError(f"annual mean wind speed must be > 0 and <= {MAX_ANNUAL_MEAN:g} m/s, got {annual_mean!r}")
        return cls(2.0, 2.0 * annual_mean / math.sqrt(math.pi))

    @classmethod
    def weibull(cls, shape: float, scale: float) -> "WindClimate":
        if not SHAPE_RANGE[0] <= shape <= SHAPE_RANGE[1]:
            raise ValueError(f"Weibull shape k must be from {SHAPE_RANGE[0]:g} to {SHAPE_RANGE[1]:g}, got {shape!r}")
        if not 0 < scale <= MAX_SCALE:
            raise ValueError(f"Weibull scale C must be > 0 and <= {MAX_SCALE:g} m/s, got {scale!r}")
        return cls(float(shape), float(scale))

    @property
    def annual_mean(self) -> float:
        return self.scale * math.gamma(1.0 + 1.0 / self.shape)

    def cdf(self, v):
        v = np.maximum(np.asarray(v, dtype=float), 0.0)
        return 1.0 - np.exp(-(v / self.scale) ** self.shape)

    def bin_probabilities(self, speeds) -> tuple:
        """(edges, probabilities) of the bins around the distinct mean speeds (sorted): edges
        midway between neighbours, half a bin width beyond the ends."""
        v = np.unique(np.asarray(speeds, dtype=float))
        if v.size == 0:
            raise ValueError("no mean wind speeds")
        if v.size == 1:
            edges = np.array([v[0] - 1.0, v[0] + 1.0])  # one bin: 2 m/s wide, the IEC maximum
        else:
            mid = 0.5 * (v[1:] + v[:-1])
            edges = np.concatenate([[v[0] - (mid[0] - v[0])], mid, [v[-1] + (v[-1] - mid[-1])]])
        edges = np.maximum(edges, 0.0)
        return edges, np.diff(self.cdf(edges))


def life_hours(climate: WindClimate, speeds, years: float) -> dict:
    """{mean speed: hours of the life in its bin} for the distinct `speeds`, and the share of the
    life outside every bin under key None."""
    edges, prob = climate.bin_probabilities(speeds)
    total = years * HOURS_PER_YEAR
    out = {float(v): float(p * total) for v, p in zip(np.unique(np.asarray(speeds, dtype=float)), prob)}
    out[None] = float(1.0 - prob.sum())
    return out
