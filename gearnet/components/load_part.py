"""A load as the kernel reads it (LoadPart), and the uniform time grids of its series.

Each load type of gearnet.components.loads lowers to a LoadPart at its body's nominal speed;
gearnet.assembly.lower_loads collects the parts for the kernel, the static solve and the Campbell
diagram (LoadPart.static_torque: the torque at rest, one definition for both).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

MAX_SERIES_SAMPLES = 10_000_000  # samples of a load's time series on its uniform grid


@dataclass(frozen=True)
class LoadPart:
    """A load as the kernel reads it, at its body's nominal speed."""

    mean: float  # mean torque, N m
    constant: float = 0.0  # N m
    series: tuple | None = None  # (t0, dt, values) on a uniform grid, N m
    speed_k: float | None = None  # k of -k w |w|
    power: float | None = None  # P of P / w, W (with a series: the series is added to it)
    wind: tuple | None = None  # (t, v) of the wind speed, for the post-pass

    def static_torque(self, speed: float, t: float = 0.0) -> float:
        """The torque at time t on a body turning steadily at `speed` (theta' = 0), N m: what the kernel
        applies for this part (constant + series(t) - k w|w| + P / w, gearnet.kernel.rhs), the load of
        the static solve at t = 0 and the held load of the Campbell diagram (one definition)."""
        torque = self.constant
        if self.series is not None:
            t0, dt, values = self.series
            torque += float(np.interp(t, t0 + dt * np.arange(len(values)), values))
        if self.speed_k is not None:
            torque -= self.speed_k * speed * abs(speed)
        if self.power is not None:
            torque += self.power / speed
        return float(torque)


def grid_samples(t, dt=None) -> float:
    """Samples of the uniform grid `uniform` puts (t, values) on (a float: it may be huge)."""
    t = np.asarray(t, float)
    dt = np.diff(t).min() if dt is None else dt
    return (t[-1] - t[0]) / dt + 1.0


def uniform(t, values, dt=None):
    """(t0, dt, values) of (t, values) resampled onto a uniform grid (the grid of t if it is one)
    of at most MAX_SERIES_SAMPLES samples (ValueError beyond)."""
    t = np.asarray(t, float)
    steps = np.diff(t)
    if dt is None:
        dt = steps.min()
    if np.allclose(steps, dt, rtol=1e-9, atol=0):
        return float(t[0]), float(dt), np.asarray(values, float)
    n = grid_samples(t, dt)
    if not n <= MAX_SERIES_SAMPLES:
        raise ValueError(f"uneven times resampled at their smallest step ({dt:g} s) need {n:.3g} samples, "
                         f"over the limit of {MAX_SERIES_SAMPLES:.0e}")
    grid = np.arange(t[0], t[-1] + 0.5 * dt, dt)
    return float(t[0]), float(dt), np.interp(grid, t, values)
