"""A load as the kernel reads it (LoadPart: a sum of load laws), and the uniform time grids of its series.

Each load type of gearnet.components.loads lowers to a LoadPart at its body's nominal speed: its
mean torque and the laws (gearnet.components.load_laws) whose sum is its torque. The laws carry
everything else: the kernel blocks, the static torque (the static solve and the Campbell diagram's
held load) and the post-pass channel `loads.<name>`, one definition for all of them
(gearnet.assembly.lower_loads collects the parts).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .load_laws import SeriesLaw

MAX_SERIES_SAMPLES = 10_000_000  # samples of a load's time series on its uniform grid


@dataclass(frozen=True, eq=False)
class LoadPart:
    """A load at its body's nominal speed: the sum of its laws."""

    mean: float  # mean torque, N m
    laws: tuple = ()  # LoadLaw terms, summed in this order
    signals: tuple = ()  # (channel name, t, values): inputs the post-pass shows at its samples (the wind speed)

    def torque(self, w, t):
        """The sum of the laws' torques (N m) at body speed w = Omega + theta' and time t (scalars or
        arrays of samples): what the kernel's blocks apply for this part."""
        torque = 0.0
        for law in self.laws:
            torque = torque + law.torque(w, t)
        return torque

    def static_torque(self, speed: float, t: float = 0.0) -> float:
        """The torque at time t on a body turning steadily at `speed` (theta' = 0), N m: the load of
        the static solve at t = 0 and the held load of the Campbell diagram (one definition)."""
        return float(self.torque(speed, t))

    def channel(self, times, w) -> np.ndarray:
        """The torque at the output samples (times, body speeds w): the post-pass channel."""
        return np.array(np.broadcast_to(self.torque(w, times), np.shape(times)), dtype=float)

    @property
    def series(self) -> tuple | None:
        """(t0, dt, values) of the part's series law (its variation in time), None without one."""
        return next((law.grid for law in self.laws if isinstance(law, SeriesLaw)), None)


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
