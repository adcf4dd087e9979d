"""Real-time factor of the wind turbine gearbox (simulated seconds per wall-clock second, one
core) at the default step, with the compiled RK4 and with scipy's solve_ivp over the same
compiled right-hand side. Prints figures; asserts nothing. Target: >= 1 at dt = 1e-5 s.

    python benchmarks/bench_realtime.py [--t-end 2]
"""
from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

os.environ.setdefault("NUMBA_NUM_THREADS", "1")

import gearnet  # noqa: E402
from gearnet.analysis.simulate import run_rk4  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def best_of(fn, repeats):
    best = float("inf")
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--model", default=str(ROOT / "assemblies/ren2015_wind_turbine.yaml"))
    ap.add_argument("--t-end", type=float, default=2.0, help="simulated seconds for the RK4 run")
    ap.add_argument("--ivp-t-end", type=float, default=0.05, help="simulated seconds for solve_ivp")
    ap.add_argument("--repeats", type=int, default=3, help="best of this many RK4 runs (the machine is shared)")
    args = ap.parse_args(argv)
    model = gearnet.load(args.model)
    dt = model.spec.run.get("dt", 1e-5)
    output_dt = model.spec.run.get("output_dt", 1e-4)
    model.simulate(10 * dt, dt=dt, method="rk4", output_dt=dt)  # compile / load the kernels from the cache
    rows = []
    y0 = model.initial_state()
    rows.append((f"compiled RK4, dt = {dt:g} s (integration)", args.t_end,
                 best_of(lambda: run_rk4(model.compiled, y0, args.t_end, dt, output_dt), args.repeats)))
    rows.append(("  + post-pass channels (simulate())", args.t_end,
                 best_of(lambda: model.simulate(args.t_end, dt=dt, method="rk4", output_dt=output_dt), args.repeats)))
    for method in ("DOP853", "Radau"):
        wall = best_of(lambda method=method: model.simulate(args.ivp_t_end, output_dt=output_dt, method=method,
                                                            rtol=1e-6, atol=1e-9), 1)
        rows.append((f"solve_ivp {method} (rtol 1e-6)", args.ivp_t_end, wall))
    print(f"{model.name}: {model.n_dofs} DOF, {len(model.compiled.meshes.names)} meshes, "
          f"{len(model.compiled.rolling)} rolling bearings "
          f"({int((model.compiled.kernel.rb_int[:, 0] * model.compiled.kernel.rb_int[:, 1]).sum())} elements)")
    print(f"{'integrator':44s} {'simulated (s)':>13s} {'wall (s)':>9s} {'real-time factor':>17s}")
    for name, sim, wall in rows:
        print(f"{name:44s} {sim:13.3f} {wall:9.2f} {sim / wall:17.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
