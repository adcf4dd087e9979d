"""Min / mean / max of consecutive bins of a stream of samples: the display envelope of a long
time series, computed chunk by chunk (plain numpy; the .rrd sink logs it).

    env = BinEnvelope(bin_samples=120, width=3)
    for t, x in chunks:                  # t (n,), x (n, 3)
        bins = env.add(t, x)             # the bins completed so far: Bins(t, lo, mean, hi)
    last = env.finish()                  # the partial bin at the end, if any

A bin is `bin_samples` consecutive samples, counted from the first sample of the stream, so a
bin never depends on where the chunks were cut: the samples of a bin left open at the end of a
chunk are carried to the next (at most bin_samples - 1 rows held). A bin's time is the mean of
its samples' times (its centre for uniform output). NaN samples are left out of the bin's min,
max and mean; a bin of NaN only is NaN.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np


class Bins(NamedTuple):
    t: np.ndarray  # (b,) bin time, s
    lo: np.ndarray  # (b, width) minimum
    mean: np.ndarray  # (b, width)
    hi: np.ndarray  # (b, width) maximum

    def __len__(self):
        return self.t.size


class BinEnvelope:
    def __init__(self, bin_samples: int, width: int = 1):
        if int(bin_samples) < 1:
            raise ValueError(f"BinEnvelope: bin_samples must be >= 1, got {bin_samples!r}")
        self.bin_samples, self.width = int(bin_samples), int(width)
        self._t = np.empty(0)
        self._x = np.empty((0, self.width))

    @property
    def buffered(self) -> int:
        """Samples of the open bin held until it is complete (< bin_samples)."""
        return self._t.size

    def add(self, t, x) -> Bins:
        t = np.asarray(t, dtype=float).reshape(-1)
        x = np.asarray(x, dtype=float).reshape(t.size, self.width)
        if self._t.size:
            t, x = np.concatenate([self._t, t]), np.concatenate([self._x, x])
        full = t.size - t.size % self.bin_samples
        self._t, self._x = t[full:].copy(), x[full:].copy()  # copies: the caller's chunk is not held
        return _reduce(t[:full], x[:full], self.bin_samples)

    def finish(self) -> Bins:
        """The open bin (fewer samples), then nothing is held."""
        t, x = self._t, self._x
        self._t, self._x = np.empty(0), np.empty((0, self.width))
        return _reduce(t, x, max(1, t.size))


def _reduce(t, x, k) -> Bins:
    if t.size == 0:
        e = np.empty((0, x.shape[1]))
        return Bins(np.empty(0), e, e.copy(), e.copy())
    b = t.size // k
    xb = x.reshape(b, k, -1)
    finite = np.isfinite(xb)
    if finite.all():  # the usual case: the reductions of the samples themselves, without the masked copies
        return Bins(t.reshape(b, k).mean(axis=1), xb.min(axis=1), xb.sum(axis=1) / k, xb.max(axis=1))
    count = finite.sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        lo = np.where(finite, xb, np.inf).min(axis=1)
        hi = np.where(finite, xb, -np.inf).max(axis=1)
        mean = np.where(finite, xb, 0.0).sum(axis=1) / count
    empty = count == 0
    lo[empty] = hi[empty] = mean[empty] = np.nan
    return Bins(t.reshape(b, k).mean(axis=1), lo, mean, hi)
