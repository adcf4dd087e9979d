"""A run's channels by name, and their statistics over the analysed window.

Channel names (what `outputs.channels` patterns match, fnmatch style, and the table's columns
`<channel>.mean`, `.std`, `.min`, `.max`, `.rms`):

- `<dof>`: a DOF's displacement (`gear4.theta` rad, `stage1.sun.x` m);
  `<dof>.velocity` its velocity (m/s, rad/s);
- `<mesh>.force` (N) and `<mesh>.dte` (the dynamic transmission error, m) of every gear mesh;
- `<connector>.fx`, `.fy`, `.fz` (N) and `.torque` (N m): the force of a bearing, support or
  shaft on its first body (a shaft's `.torque` is its torque);
- the other channels as the run names them: `loads.<load>` (N m), `wind.speed` (m/s),
  `<rolling bearing>.loaded_elements`, `<coupling>.twist` (rad).

The statistics are accumulated block by block (RunningStats), so that a stream of chunks gives the
same figures as the whole window at once.
"""
from __future__ import annotations

import fnmatch
import math

import numpy as np

STATS = ("mean", "std", "min", "max", "rms")
SUPPORT_NAMES = {"x": "fx", "y": "fy", "z": "fz", "theta": "torque"}


def channel_series(results) -> dict:
    """{name: (samples, unit)} of every channel of a run, in a fixed order."""
    out = {}
    for i, name in enumerate(results.dof_names):
        out[name] = (results.q[:, i], "rad" if name.endswith(".theta") else "m")
    for i, name in enumerate(results.dof_names):
        out[f"{name}.velocity"] = (results.v[:, i], "rad/s" if name.endswith(".theta") else "m/s")
    for m, name in enumerate(results.mesh_names):
        out[f"{name}.force"] = (results.mesh_force[:, m], "N")
        out[f"{name}.dte"] = (results.mesh_dte[:, m], "m")
    for name, force in results.support_force.items():
        for k, dof in enumerate(results.support_dofs.get(name, [])):
            out[f"{name}.{SUPPORT_NAMES.get(dof, dof)}"] = (force[:, k], "N*m" if dof == "theta" else "N")
    for name, values in results.channels.items():
        out[name] = (values, _unit(name))
    return out


def _unit(name: str) -> str:
    if name.startswith("loads."):
        return "N*m"
    if name == "wind.speed":
        return "m/s"
    if name.endswith(".twist"):
        return "rad"
    return ""


def channel_names_hint() -> str:
    return ("channels are named like gear4.theta, gear4.theta.velocity, mesh34.force, mesh34.dte, "
            "gear1_bearing.fx, main_shaft.torque, loads.rotor_torque, wind.speed")


def select(names, patterns) -> list:
    """The names that match any pattern, in their own order."""
    return [n for n in names if any(fnmatch.fnmatchcase(n, p) for p in patterns)]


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


def window_stats(results, t_from: float, patterns) -> tuple:
    """({'<channel>.<stat>': value}, {channel: unit}, samples) over the samples at t >= t_from of
    the channels the patterns select."""
    series = channel_series(results)
    names = select(series, patterns)
    keep = np.asarray(results.time) >= t_from - 1e-12
    columns, units = {}, {}
    for name in names:
        values, unit = series[name]
        acc = RunningStats()
        acc.add(np.asarray(values)[keep])
        columns.update({f"{name}.{s}": v for s, v in acc.result().items()})
        units[name] = unit
    return columns, units, int(keep.sum())
