"""Cost of one right-hand-side evaluation and of one RK4 step (issue: core performance).

Prints figures; it asserts nothing. Targets on a 2-core machine: under 2 us per right-hand side
for Lin & Parker, and an RK4 step costing no more than 4.5 right-hand sides; the six-DOF gearbox
row (issue 16): the right-hand side per DOF of the tilting gearbox within 1.5 times the paper
gearbox's per DOF.

    python benchmarks/bench_kernel.py
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
import yaml

import gearnet
from gearnet.kernel.rk4 import rhs_loop, rk4_chunk, rk4_scratch

ROOT = Path(__file__).resolve().parents[1]
MODELS = ["assemblies/lin_parker_1999.yaml", "assemblies/three_stage_linear.yaml",
          "assemblies/ren2015_wind_turbine.yaml"]
PAPER = "assemblies/ren2015_wind_turbine.yaml"
SIX = ["x", "y", "z", "rx", "ry", "theta"]
# The parallel stages' gears as shafts that tilt: (length, the outboard seat's axial position,
# its radial stiffness). Each keeps the paper's rolling bearing at its reference plane (the gear's
# face centre), which now sees the gear's tilt (five rows), and gains a linear outboard seat, so
# that the mesh's axial-force moment and the seat's lever hold its tilts. Assumed: 2 MW-class
# shafts of 0.5-0.8 m, roller-bearing seats of 0.5-1 GN/m.
TILTING_GEARS = {"gear1": ("0.8 m", "0.3 m", "1e9 N/m"), "gear2": ("0.6 m", "0.25 m", "1e9 N/m"),
                 "gear3": ("0.6 m", "-0.25 m", "1e9 N/m"), "gear4": ("0.5 m", "0.2 m", "5e8 N/m")}


def tilting_gearbox() -> dict:
    """The paper gearbox with its parallel-stage gears tilting (x, y, z, rx, ry, theta), each on
    two bearings: the paper's rolling bearing at the gear and a located outboard seat."""
    doc = yaml.safe_load((ROOT / PAPER).read_text())
    doc["name"] = "ren2015_tilting"
    for gear, (length, at, k) in TILTING_GEARS.items():
        doc["bodies"][gear].update(dofs=SIX, length=length)
        doc["connectors"][f"{gear}_outboard"] = {"type": "Bearing", "body": gear, "at": at,
                                                 "stiffness": {"x": k, "y": k}, "damping": {"x": "2e4 N*s/m",
                                                                                           "y": "2e4 N*s/m"}}
    return doc


def best_of(fn, repeats=5):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def bench(source, n_calls=200_000):
    model = gearnet.load(source if isinstance(source, dict) else ROOT / source)
    d = model.compiled.kernel
    y = model.initial_state()
    y[: model.n_dofs] += np.random.default_rng(0).normal(size=model.n_dofs) * 1e-7
    dy = np.zeros_like(y)
    out = np.zeros((1, y.size))
    work, no_record = rk4_scratch(d, 0)
    limit = np.full(y.size, np.inf)
    rhs_loop(d, y, 0.0, 10, dy)  # compile / load from cache
    rk4_chunk(d, y.copy(), 0.0, 1e-6, 10, 10**9, 0, out, 0, limit, work, no_record)
    t_rhs = best_of(lambda: rhs_loop(d, y, 0.123, n_calls, dy)) / n_calls
    t_step = best_of(lambda: rk4_chunk(d, y.copy(), 0.0, 1e-6, n_calls // 4, 10**9, 0, out, 0, limit,
                                       work, no_record)) / (n_calls // 4)
    return model, t_rhs, t_step


def main():
    print(f"{'model':24s} {'DOF':>4s} {'meshes':>6s} {'RHS (us)':>9s} {'RK4 step (us)':>14s} {'step / RHS':>10s} "
          f"{'RHS / DOF (ns)':>14s}")
    per_dof = {}
    for source in [*MODELS, tilting_gearbox()]:
        model, t_rhs, t_step = bench(source)
        per_dof[source if isinstance(source, str) else "tilting"] = t_rhs / model.n_dofs
        print(f"{model.name:24s} {model.n_dofs:4d} {len(model.compiled.meshes.names):6d} "
              f"{t_rhs * 1e6:9.3f} {t_step * 1e6:14.3f} {t_step / t_rhs:10.2f} {t_rhs / model.n_dofs * 1e9:14.2f}")
    print(f"six-DOF gearbox: RHS per DOF {per_dof['tilting'] * 1e9:.2f} ns against the paper gearbox's "
          f"{per_dof[PAPER] * 1e9:.2f} ns ({per_dof['tilting'] / per_dof[PAPER]:.2f} times; issue 16's bound: 1.5)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
