"""A run's channels over the analysed window: the statistics of a sweep's table.

The channels and their names are the run's catalogue (gearnet.output.channels), `time` aside: what a
sweep's `outputs.channels` patterns select (fnmatch globs, "!" to leave out, in order) and what
the table's columns `<channel>.mean`, `.std`, `.min`, `.max`, `.rms` are named by:
`gear4.theta`, `gear4.theta.velocity`, `mesh34.force`, `mesh34.dte`, `gear1_bearing.Fx`,
`main_shaft.T`, `loads.rotor_torque`, `wind.speed`, ... (no velocities when the run recorded none).

The statistics are accumulated block by block (RunningStats), so that a stream of chunks gives the
same figures as the whole window at once.
"""
from __future__ import annotations

import math

import numpy as np

from ..input.suggest import did_you_mean
from ..output.channels import TIME, Layout, select, unmatched
from ..output.sink import Sink

STATS = ("mean", "std", "min", "max", "rms")


def channel_series(results) -> dict:
    """{name: (samples, unit)} of every channel of a run but time, in catalogue order."""
    return {c.name: (c.of(results), c.unit) for c in Layout.of(results).channels if c.name != TIME}


def unmatched_hints(names, patterns) -> list:
    """[(pattern, " (did you mean 'x'?)" or "")] of the patterns that match none of `names`."""
    return [(p, did_you_mean(p.removeprefix("!"), names)) for p in unmatched(names, patterns)]


class RunningStats:
    """Count, mean, sum of squared deviations (Chan et al.'s parallel update), sum of squares,
    minimum and maximum of one channel, block by block."""

    def __init__(self):
        self.n, self.mean, self.m2, self.sumsq = 0, 0.0, 0.0, 0.0
        self.min, self.max = math.inf, -math.inf

    def add(self, x) -> None:
        x = np.asarray(x, dtype=float)
        n = x.size
        if n == 0:
            return
        mean = float(x.mean())
        m2 = float(np.square(x - mean).sum())
        total = self.n + n
        delta = mean - self.mean
        self.mean += delta * n / total
        self.m2 += m2 + delta * delta * self.n * n / total
        self.n = total
        self.sumsq += float(np.square(x).sum())
        self.min = min(self.min, float(x.min()))
        self.max = max(self.max, float(x.max()))

    def result(self) -> dict:
        if self.n == 0:
            return {s: math.nan for s in STATS}
        return {"mean": self.mean, "std": math.sqrt(max(self.m2, 0.0) / self.n), "min": self.min,
                "max": self.max, "rms": math.sqrt(self.sumsq / self.n)}


class WindowStats(Sink):
    """A sink of a run's statistics over the analysed window (t >= t_from) of the channels the
    patterns select, chunk by chunk: close() gives (columns {'<channel>.<stat>': value}, units
    {channel: unit}, samples, unmatched_hints). A pattern that matches nothing is left out (another
    case may have that channel) and reported in the hints."""

    def __init__(self, t_from: float, patterns):
        self.path, self.t_from, self.patterns = None, float(t_from), list(patterns)

    def open(self, info, meta: dict) -> None:
        self.names, self.acc, self.units, self.samples, self.hints = None, {}, {}, 0, []

    def write(self, chunk) -> None:
        series = channel_series(chunk)
        if self.names is None:
            self.names = select(series, self.patterns, strict=False)
            self.acc = {name: RunningStats() for name in self.names}
            self.units = {name: series[name][1] for name in self.names}
            self.hints = unmatched_hints(list(series), self.patterns)
        keep = np.asarray(chunk.time) >= self.t_from - 1e-12
        for name in self.names:
            self.acc[name].add(np.asarray(series[name][0])[keep])
        self.samples += int(keep.sum())

    def close(self, status: str) -> tuple:
        columns = {f"{name}.{s}": v for name in self.names or [] for s, v in self.acc[name].result().items()}
        return columns, dict(self.units), self.samples, list(self.hints)

    def abort(self) -> None:
        self.acc = {}


def window_stats(results, t_from: float, patterns) -> tuple:
    """WindowStats of whole Results: (columns, units, samples, unmatched_hints)."""
    stats = WindowStats(t_from, patterns)
    stats.open(results.info, results.meta)
    stats.write(results)
    return stats.close(results.status)
