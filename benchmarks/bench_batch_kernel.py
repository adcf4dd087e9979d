"""Cost of one case-step of the batched RK4 kernel (gearnet.kernel.batch) against the scalar one
(issue 18, requirement 6): microseconds per case and step for B = 1, 2, 4, 8, 16 lanes beside the
scalar rk4_chunk on the same model, in one run; the cold compile of the batched kernel; the packed
(vector) instructions of its compiled loop.

Prints figures; it asserts nothing.

    python benchmarks/bench_batch_kernel.py [--steps N] [--no-compile]

--no-compile skips the cold compile and the instruction counts (a fresh process, a minute or more).
"""
from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import gearnet
from gearnet.kernel.batch import rk4_batch_chunk, stack_kernel_data
from gearnet.kernel.rk4 import rk4_chunk, rk4_scratch

ROOT = Path(__file__).resolve().parents[1]
MODELS = {"ren2015": ("assemblies/ren2015_wind_turbine.yaml", 1e-5),
          "nrel5mw": ("assemblies/nrel5mw_reference_gearbox.yaml", 2e-5)}
LANES = (1, 2, 4, 8, 16)
LIBM = ("sin", "cos", "pow", "exp", "log")


def best_of(fn, repeats=3):
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def states(model, B):
    """B start states: the static state with a small seeded disturbance each (distinct lanes)."""
    n = model.n_dofs
    y = np.repeat(model.initial_state()[:, None], B, axis=1)
    rng = np.random.default_rng(18)
    y[:n] += rng.normal(size=(n, B)) * 1e-7
    return np.ascontiguousarray(y)


def scalar_step(model, dt, steps):
    d = model.compiled.kernel
    y0 = states(model, 1)[:, 0].copy()
    out = np.zeros((1, y0.size))
    work, no_record = rk4_scratch(d, 0)
    limit = np.full(y0.size, np.inf)
    rk4_chunk(d, y0.copy(), 0.0, dt, 4, 10**9, 0, out, 0, limit, work, no_record)
    return best_of(lambda: rk4_chunk(d, y0.copy(), 0.0, dt, steps, 10**9, 0, out, 0, limit, work, no_record)) / steps


def batch_step(model, dt, steps, B):
    bd = stack_kernel_data([model.compiled.kernel] * B)
    y0 = states(model, B)
    m = y0.shape[0]
    out = np.zeros((1, m, B))
    work = np.zeros((5, m, B))
    limit = np.full((m, B), np.inf)

    def run(n):
        rk4_batch_chunk(bd, y0.copy(), 0.0, dt, n, 10**9, 0, out, 0, limit, work, np.zeros(B, dtype=np.int64),
                        np.full(B, -1, dtype=np.int64))
    run(4)
    return best_of(lambda: run(steps)) / (steps * B)


def packed_instructions():
    """Counts of packed double-precision instructions (xmm/ymm/zmm) and of libm calls in the compiled
    batched forces and RK4 loop (their largest signature)."""
    from gearnet.kernel.batch import rhs, rk4
    rows = []
    for name, fn in (("forces", rhs.forces), ("rk4 loop", rk4._rk4_batch)):
        asm = "\n".join(fn.inspect_asm().values())
        count = {w: len(re.findall(rf"\bv\w*pd\s+%{w}mm", asm)) for w in ("x", "y", "z")}
        fma = len(re.findall(r"\bvfn?m(add|sub)\w*pd\s+%[yz]mm", asm))
        gathers = len(re.findall(r"\bvgather\w*pd", asm))
        # a libm function's address is loaded (movabsq $sin, %rax) and called through the register
        calls = {f: len(re.findall(rf"(?:call\w*|movabsq)\s+\$?{f}\b", asm)) for f in LIBM}
        svml = len(re.findall(r"__svml_\w+", asm))
        rows.append((name, count, fma, gathers, calls, svml))
    return rows


def cold_compile():
    """The batched kernel's compile in a fresh process with an empty numba cache (the scalar kernel's
    compile, paid by loading the model first, excluded), and its instruction counts (numba inspects
    only what it compiled in the process, not what it loaded from its cache)."""
    code = ("import sys, time, numpy as np, gearnet\n"
            f"sys.path.insert(0, {str(ROOT / 'benchmarks')!r}); import bench_batch_kernel as bb\n"
            "from gearnet.kernel.batch import stack_kernel_data, rk4_batch_chunk\n"
            f"m = gearnet.load({str(ROOT / MODELS['ren2015'][0])!r}); y0 = m.initial_state()\n"
            "t = time.perf_counter()\n"
            "bd = stack_kernel_data([m.compiled.kernel] * 2); y = np.ascontiguousarray(np.stack([y0, y0], 1))\n"
            "rk4_batch_chunk(bd, y, 0.0, 1e-5, 1, 1, 0, np.zeros((1,) + y.shape), 0, np.full(y.shape, np.inf),\n"
            "                np.zeros((5,) + y.shape), np.zeros(2, dtype=np.int64), np.zeros(2, dtype=np.int64))\n"
            "print(f'cold compile of the batched kernel: {time.perf_counter() - t:.1f} s')\n"
            "for row in bb.packed_instructions(): print(bb.format_counts(*row))\n")
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    return done.stdout.strip()


def format_counts(name, count, fma, gathers, calls, svml):
    return (f"{name}: packed double instructions xmm {count['x']}, ymm {count['y']}, zmm {count['z']}; packed fma "
            f"{fma}; gathers {gathers}; libm calls {calls}; SVML calls {svml}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=1500, help="steps per timing (default 1500)")
    ap.add_argument("--no-compile", action="store_true", help="skip the cold-compile measurement")
    args = ap.parse_args(argv)
    print(f"{'model':10s} {'DOF':>4s} {'scalar us/step':>15s} " + " ".join(f"{'B=' + str(B):>9s}" for B in LANES)
          + "   (batched: us per case-step; speed-up over scalar in brackets)")
    for name, (source, dt) in MODELS.items():
        model = gearnet.load(ROOT / source)
        t_scalar = scalar_step(model, dt, args.steps)
        cells = []
        for B in LANES:
            t = batch_step(model, dt, max(50, args.steps // B), B)
            cells.append(f"{t * 1e6:6.2f} ({t_scalar / t:4.2f}x)")
        print(f"{name:10s} {model.n_dofs:4d} {t_scalar * 1e6:15.2f} " + " ".join(cells))
    if not args.no_compile:
        print(cold_compile())
    return 0


if __name__ == "__main__":
    sys.exit(main())
