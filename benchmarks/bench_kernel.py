"""Cost of one right-hand-side evaluation and of one RK4 step (issue: core performance).

Prints figures; it asserts nothing. Targets on a 2-core machine: under 2 us per right-hand side
for Lin & Parker, and an RK4 step costing no more than 4.5 right-hand sides.

    python benchmarks/bench_kernel.py
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

import gearnet
from gearnet.kernel.rk4 import rhs_loop, rk4_chunk

ROOT = Path(__file__).resolve().parents[1]
MODELS = ["assemblies/lin_parker_1999.yaml", "assemblies/three_stage_linear.yaml",
          "assemblies/ren2015_wind_turbine.yaml"]


def best_of(fn, repeats=5):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def bench(path, n_calls=200_000):
    model = gearnet.load(ROOT / path)
    d = model.compiled.kernel
    y = model.initial_state()
    y[: model.n_dofs] += np.random.default_rng(0).normal(size=model.n_dofs) * 1e-7
    dy = np.zeros_like(y)
    out = np.zeros((1, y.size))
    work = np.zeros((5, y.size))
    limit = np.full(y.size, np.inf)
    rhs_loop(d, y, 0.0, 10, dy)  # compile / load from cache
    rk4_chunk(d, y.copy(), 0.0, 1e-6, 10, 10**9, 0, out, 0, limit, work)
    t_rhs = best_of(lambda: rhs_loop(d, y, 0.123, n_calls, dy)) / n_calls
    t_step = best_of(lambda: rk4_chunk(d, y.copy(), 0.0, 1e-6, n_calls // 4, 10**9, 0, out, 0, limit,
                                       work)) / (n_calls // 4)
    return model, t_rhs, t_step


def main():
    print(f"{'model':24s} {'DOF':>4s} {'meshes':>6s} {'RHS (us)':>9s} {'RK4 step (us)':>14s} {'step / RHS':>10s}")
    for path in MODELS:
        model, t_rhs, t_step = bench(path)
        print(f"{model.name:24s} {model.n_dofs:4d} {len(model.compiled.meshes.names):6d} "
              f"{t_rhs * 1e6:9.3f} {t_step * 1e6:14.3f} {t_step / t_rhs:10.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
