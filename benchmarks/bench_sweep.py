"""Sweep throughput batched against unbatched (issue 18, requirement 7): the NREL 5 MW DLC 1.2 smoke
sweep (sweeps/nrel5mw_dlc12_smoke.yaml) through `gearnet.sweep.run_sweep` with --batch 1 (every
case alone) and each --batch value, on a local cluster whose workers have loaded the kernels
first. Prints the cases per core-hour of each (from the first case submitted to the last row
written, times the workers), their ratio to unbatched (target 2.5 at equal accuracy), and the
largest difference of any case's statistics between the batched and the unbatched table. Asserts
nothing.

    python benchmarks/bench_sweep.py [--batch 2 4 8] [--t-end 1.5] [--seeds 2] [--workers 1] [--repeats 2]
                                     [--method rk4|dopri5|tsit5] [--rtol R]

--t-end shortens the cases (the wind's window follows it; the first third is left out of the
statistics); --seeds more seeds per wind bin make more cases (the smoke sweep has 2: 6 cases).
"""
from __future__ import annotations

import argparse
import logging
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SMOKE = ROOT / "sweeps" / "nrel5mw_dlc12_smoke.yaml"
MACHINE = {"wall_time", "cpu_time", "rtf", "worker", "load_time", "warmup_time", "total_time", "finished", "traceback"}


def warm(method="rk4"):
    """On a worker: import gearnet and load (or compile) the kernels, the batched one of `method`
    too, as a sweep's first task does."""
    import gearnet
    from gearnet.sweep import batch, task
    model = gearnet.load(ROOT / "assemblies" / "nrel5mw_reference_gearbox.yaml")
    task._warm(model)
    batch.warm_batch(model, method)
    return os.getpid()


def sweep_file(folder: Path, t_end: float, seeds: int, method: str = "rk4", rtol: float | None = None) -> Path:
    """The smoke sweep with its cases t_end long, `seeds` seeds per bin, and `method` (an
    error-controlled pair: no dt, rtol if given)."""
    import yaml
    doc = yaml.safe_load(SMOKE.read_text())
    if method != "rk4":
        doc["run"].pop("dt", None)
        doc["run"]["method"] = method
        if rtol is not None:
            doc["run"]["rtol"] = rtol
    doc["base"] = str((SMOKE.parent / doc["base"]).resolve())
    doc["set"]["loads.rotor_torque.wind.window_start"] = f"{t_end / 3:g} s"
    doc["set"]["loads.rotor_torque.wind.window_end"] = f"{t_end:g} s"
    doc["grid"]["loads.rotor_torque.wind.seed"] = list(range(1, seeds + 1))
    doc["run"]["t_end"] = f"{t_end:g} s"
    doc["analysis"]["skip"] = f"{t_end / 3:g} s"
    path = folder / "smoke.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def one(client, address, sweep, batch, workers, out_dir, tag):
    from gearnet.sweep.run import run_sweep
    outcome = run_sweep(sweep, output=out_dir / f"{tag}.parquet", scheduler=address, batch=batch,
                        stream=open(os.devnull, "w"))
    df = outcome.frame()
    assert (df["status"] == "ok").all(), df[["status", "error"]]
    seconds = outcome.seconds["cases"]
    return {"batch": batch, "cases": outcome.ran, "seconds": seconds,
            "per_core_hour": 3600 * outcome.ran / (seconds * workers), "load": os.getloadavg()[0], "frame": df}


def largest_difference(a, b, skip=()):
    """(difference relative to the largest value of its unit in the table, column, case) of the
    statistic that differs most between two tables of the same cases, and the number of numbers
    compared. Of its unit's scale, not its own: a DOF that carries no load (a carrier's axial
    velocity of 1e-20 m/s) has statistics that are rounding noise, whose difference is noise too."""
    import numpy as np
    from pandas.api.types import is_bool_dtype, is_numeric_dtype
    units = b.attrs.get("gearnet", {}).get("units", {})
    columns = [c for c in b.columns if c not in MACHINE and is_numeric_dtype(b[c]) and not is_bool_dtype(b[c])
               and not c.endswith(tuple(skip))]

    def unit(c):
        return units.get(c, units.get(c.rsplit(".", 1)[0], f"column {c}"))

    def values(df, c):
        return df[c].to_numpy(float, na_value=np.nan)

    scale = {}
    for c in columns:
        y = np.abs(values(b, c))
        if np.isfinite(y).any():
            scale[unit(c)] = max(scale.get(unit(c), 0.0), float(np.nanmax(y[np.isfinite(y)])))
    worst, compared = (0.0, "", None), 0
    for c in columns:
        x, y = values(a, c), values(b, c)
        both = np.isfinite(x) & np.isfinite(y)
        compared += int(both.sum())
        rel = np.abs(x - y)[both] / max(scale.get(unit(c), 0.0), 1e-300)
        if rel.size and rel.max() > worst[0]:
            worst = (float(rel.max()), c, int(a["case"].to_numpy()[both][rel.argmax()]))
    return worst, compared


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--batch", type=int, nargs="+", default=[2, 4, 8], help="batch sizes to compare with 1")
    ap.add_argument("--t-end", type=float, default=1.5, help="simulated seconds per case (the smoke sweep's 1.5)")
    ap.add_argument("--seeds", type=int, default=2, help="seeds per wind bin (3 bins; the smoke sweep's 2)")
    ap.add_argument("--workers", type=int, default=1, help="worker processes of the local cluster")
    ap.add_argument("--method", default="rk4", choices=["rk4", "dopri5", "tsit5"], help="the cases' method (rk4 "
                                                                                        "at the smoke sweep's dt)")
    ap.add_argument("--rtol", type=float, default=None, help="an error-controlled method's rtol (its default)")
    ap.add_argument("--repeats", type=int, default=2, help="best of this many runs of each, alternated (the machine "
                                                           "is shared)")
    args = ap.parse_args(argv)
    from distributed import Client, LocalCluster
    sizes = [1] + [b for b in args.batch if b > 1]
    with tempfile.TemporaryDirectory() as tmp, \
            LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                         silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        tmp = Path(tmp)
        sweep = sweep_file(tmp, args.t_end, args.seeds, args.method, args.rtol)
        t = time.perf_counter()
        client.run(warm, args.method)
        warmed = time.perf_counter() - t
        runs = {b: [] for b in sizes}
        for k in range(args.repeats):
            for b in sizes:
                runs[b].append(one(client, cluster.scheduler_address, sweep, b, args.workers, tmp, f"b{b}-{k}"))
    best = {b: max(runs[b], key=lambda r: r["per_core_hour"]) for b in sizes}
    base = best[1]
    cases = base["cases"]
    how = "rk4 dt 2e-5 s" if args.method == "rk4" else f"{args.method} rtol {args.rtol or 'default'}"
    print(f"{cases} cases of {args.t_end:g} s of the NREL 5 MW DLC 1.2 smoke sweep ({how}, output every "
          f"0.5 ms), {args.workers} worker process{'es' if args.workers > 1 else ''}, {os.cpu_count()} cores; "
          f"kernels loaded on the workers in {warmed:.1f} s; best of {args.repeats}")
    print(f"{'batch':>5s} {'cases/core-h':>12s} {'vs 1':>6s} {'cases (s)':>10s} {'load':>5s} "
          f"{'largest difference of a statistic from batch 1':s}")
    for b in sizes:
        r = best[b]
        if b == 1:
            diff = "-"
        else:
            (rel, column, case), n = largest_difference(r["frame"], base["frame"])
            diff = f"{rel:.3g} of its unit's scale ({column}, case {case}; {n} numbers compared)" if column else \
                f"0 ({n} numbers compared: bit-equal)"
            (rel, column, case), n = largest_difference(r["frame"], base["frame"], skip=(".cycles",))
            if column:  # a rainflow count of the smallest cycles moves with any change of the steps
                diff += f"; without cycle counts {rel:.3g} ({column}, case {case})"
        print(f"{b:5d} {r['per_core_hour']:12.0f} {r['per_core_hour'] / base['per_core_hour']:6.2f} "
              f"{r['seconds']:10.1f} {r['load']:5.1f} {diff}")
    print("cases/core-h: cases over the worker-seconds from the first case submitted to the last row written "
          "(model builds, integration, statistics); vs 1: against every case alone (target: 2.5); load: the "
          "machine's 1-minute load average after the run (other processes take cores too)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
