"""The load duration distribution (LDD) of a torque, whole or streamed in chunks: the algorithm of
gearnet.analysis.fatigue (whose sink applies it to a run's shaft torques). numpy; SI in and out
(time s, torque N m, speed rad/s).

    LoadDuration(max_bins=128).add(time, torque, speed) ... .result() -> LoadDurationDistribution
    load_duration(time, torque, speed, max_bins=128) -> LoadDurationDistribution
        .edges (N m), .levels (bin centres, N m), .time (s), .revolutions (1), .bin_width (N m)

Convention:

- The LDD of a torque: each interval between consecutive samples counts at the level of its
  mean torque, its duration towards "time at level" and |omega| dt / (2 pi) (the mean of its
  ends' |omega|) towards "revolutions at level", as IEC 61400-4:2012 uses a load duration
  distribution for gear rating (time or revolutions per torque bin). Over a window the times sum
  to its duration and the revolutions to the trapezoidal integral of |omega| / (2 pi).
  omega is the shaft speed the caller gives (gearnet.analysis.fatigue: see there).
  Bins: width 2^k N m anchored at 0, the smallest width whose bins from the window's lowest to
  its highest level number at most `max_bins` (default 128, so 65 to 128 bins unless the torque
  is constant to 1e-10). The width grows as the levels spread (adjacent bins merge in pairs,
  exactly, as the edges are aligned), so a stream of chunks gives the bins of the whole window
  without knowing its range up front.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

DEFAULT_LDD_BINS = 128
FINEST_BIN = 2.0 ** -40  # of the largest |level|: the LDD width of a constant torque


@dataclass(frozen=True)
class LoadDurationDistribution:
    """Time and revolutions at each torque level: bins [edges[i], edges[i+1])."""

    edges: np.ndarray  # N m
    time: np.ndarray  # s
    revolutions: np.ndarray  # 1
    bin_width: float  # N m
    unit: str = "N m"

    @property
    def levels(self) -> np.ndarray:
        """The bins' centres (N m)."""
        return 0.5 * (self.edges[:-1] + self.edges[1:])


def _bin_width(low: float, high: float, max_bins: int) -> float:
    """The smallest width 2^k whose bins, anchored at 0, cover [low, high] in at most max_bins."""
    scale = max(abs(low), abs(high))
    if scale == 0.0:
        return 1.0
    k = max(math.floor(math.log2(scale * FINEST_BIN)), -1000)
    if high > low:
        k = max(k, math.floor(math.log2((high - low) / max_bins)))
    width = 2.0 ** k
    while math.floor(high / width) - math.floor(low / width) + 1 > max_bins:
        width *= 2.0
    return width


class LoadDuration:
    """The load duration distribution of one torque, fed in chunks (the module's convention)."""

    def __init__(self, max_bins: int = DEFAULT_LDD_BINS):
        if int(max_bins) < 1:
            raise ValueError(f"LoadDuration: max_bins must be >= 1, got {max_bins!r}")
        self.max_bins = int(max_bins)
        self.width = None
        self.first = 0  # bin index of time[0]
        self.time = np.zeros(0)
        self.revolutions = np.zeros(0)
        self.low, self.high = math.inf, -math.inf
        self._previous = None  # the last finite sample: (t, torque, |omega|)

    def add(self, time, torque, speed) -> None:
        t = np.asarray(time, dtype=float).ravel()
        torque = np.asarray(torque, dtype=float).ravel()
        omega = np.abs(np.broadcast_to(np.asarray(speed, dtype=float), t.shape))
        finite = np.isfinite(t) & np.isfinite(torque) & np.isfinite(omega)
        t, torque, omega = t[finite], torque[finite], omega[finite]
        if self._previous is not None:
            p = self._previous
            t, torque, omega = np.r_[p[0], t], np.r_[p[1], torque], np.r_[p[2], omega]
        if t.size == 0:
            return
        self._previous = (t[-1], torque[-1], omega[-1])
        if t.size < 2:
            return
        dt = np.diff(t)
        level = 0.5 * (torque[1:] + torque[:-1])
        revolutions = 0.5 * (omega[1:] + omega[:-1]) * dt / (2.0 * math.pi)
        self.low, self.high = min(self.low, float(level.min())), max(self.high, float(level.max()))
        width = _bin_width(self.low, self.high, self.max_bins)
        if self.width is None:
            self.width = width
        elif width > self.width:
            self._merge(width)
        index = np.floor(level / self.width).astype(np.int64)
        lo = int(index.min()) if self.time.size == 0 else min(self.first, int(index.min()))
        hi = int(index.max()) if self.time.size == 0 else max(self.first + self.time.size - 1, int(index.max()))
        size = hi - lo + 1
        self.time = self._placed(self.time, lo, size) + np.bincount(index - lo, weights=dt, minlength=size)
        self.revolutions = (self._placed(self.revolutions, lo, size)
                            + np.bincount(index - lo, weights=revolutions, minlength=size))
        self.first = lo

    def _placed(self, values, lo: int, size: int) -> np.ndarray:
        out = np.zeros(size)
        out[self.first - lo:self.first - lo + values.size] = values
        return out

    def _merge(self, width: float) -> None:
        """Widen the bins to `width` (a power of two times the current width): pairs merge exactly."""
        factor = int(round(width / self.width))
        if self.time.size:
            index = np.arange(self.first, self.first + self.time.size) // factor
            first = int(index[0])
            self.time = np.bincount(index - first, weights=self.time)
            self.revolutions = np.bincount(index - first, weights=self.revolutions)
            self.first = first
        self.width = width

    def result(self) -> LoadDurationDistribution:
        width = self.width if self.width is not None else 1.0
        edges = (self.first + np.arange(self.time.size + 1)) * width if self.time.size else np.zeros(0)
        return LoadDurationDistribution(edges, self.time.copy(), self.revolutions.copy(), float(width))


def load_duration(time, torque, speed, max_bins: int = DEFAULT_LDD_BINS) -> LoadDurationDistribution:
    """The load duration distribution of a whole torque series (speed rad/s: an array or a number)."""
    acc = LoadDuration(max_bins)
    acc.add(time, torque, speed)
    return acc.result()
