"""The whole run as the close-time parts of the recording read it (spectra, orbits, schematic,
graph, run summary): its model metadata, its samples, the analysed window and each body's DOF
columns."""
from __future__ import annotations

import math

import numpy as np

from ...analysis.peak_labels import LabelCandidates
from ...analysis.window import first_sample, startup_skip
from ...output.model_info import STAGELESS_GROUP
from .style import entity, ns_times


def body_columns(dof_names) -> dict:
    """{body: [(dof type, column)]} in results order."""
    out = {}
    for j, name in enumerate(dof_names):
        body, dof = name.rsplit(".", 1)
        out.setdefault(body, []).append((dof, j))
    return out


def place(info, body) -> tuple:
    """(group, short name) of a body: its stage and its name in it, else "shafts"."""
    b = info.body(body)
    return (b.group, b.short) if b is not None else (STAGELESS_GROUP, body)


class Context:
    def __init__(self, info, results, skip=None):
        self.info, self.r = info, results
        t = np.asarray(results.time, dtype=float)
        if t.ndim != 1 or t.size < 1 or results.q.shape[0] != t.size:
            raise ValueError("write_recording: results.time and results.q do not match")
        self.t, self.n = t, t.size
        self.times = ns_times(t)
        duration = float(t[-1] - t[0])
        if skip is None:  # the analysed window the report uses (gearnet.analysis.window)
            self.skip, self.skip_source = startup_skip(info.run.get("spectrum_skip"), t[0], t[-1])
        else:
            self.skip, self.skip_source = float(skip), "given"
        if not (self.skip >= 0 and math.isfinite(self.skip)):
            raise ValueError(f"write_recording: spectra_skip must be >= 0 s, got {skip!r}")
        step = np.diff(t)
        self.dt = duration / (self.n - 1) if self.n > 1 else 0.0
        self.uniform = self.n > 1 and self.dt > 0 and np.allclose(step, self.dt, rtol=1e-6, atol=0.0)
        self.i0 = first_sample(t, self.skip)  # the report's window too
        self.skip_note = ""
        if self.i0 >= self.n:  # e.g. a run that stopped early: keep everything, and say so
            self.skip_note = f" (spectra_skip {self.skip:g} s is not shorter than the run: nothing skipped)"
            self.i0, self.skip = 0, 0.0
        self.body_dofs = body_columns(results.dof_names)
        self.characteristic = {k: v for k, v in info.characteristic_frequencies.items() if abs(v) > 1e-9}
        self.candidates = LabelCandidates.for_model(info)  # the report's label candidates too
        self._split = None  # DOF mean motion and vibration, computed once (dofs.split_columns)

    def body(self, name):
        return self.info.body(name)

    def place(self, body) -> tuple:
        return place(self.info, body)

    def path(self, *parts) -> str:
        return entity(*parts)

    def xy_columns(self, body):
        """(x column, y column) of a body with planar DOFs, else None."""
        d = dict(self.body_dofs.get(body, []))
        return (d["x"], d["y"]) if "x" in d and "y" in d else None

    def spectrum_targets(self) -> list:
        """Sun, planets and external gears, in spec order."""
        return [b.name for b in self.info.bodies if b.is_gear and not b.internal]
