"""Sweep throughput with 1 and 2 workers (target on this 2-core machine: 2 workers at least 1.8
times the cases per hour of one), and what a full IEC load-case set costs in core-hours at the
measured real-time factor. Prints figures (the best of --repeats runs of each configuration);
asserts nothing.

    python benchmarks/bench_sweep.py [--cases 8] [--t-end 2] [--workers 1 2] [--repeats 2]

Each configuration runs the same cases (the bundled gearbox with the outputs of
sweeps/ren2015_seeds.yaml, one turbulence seed per case) through `gearnet.sweep.run_sweep` on a
local cluster whose worker processes have imported gearnet and loaded the kernels first
(`warm`); "cases per hour" counts from the first case submitted to the last row written. The
cold figure adds the start of the cluster and of each worker (what `gearnet sweep` pays once per
sweep, a few seconds).
"""
from __future__ import annotations

import argparse
import logging
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SWEEP = """\
name: bench
base: {base}
set: {{loads.rotor_torque.wind.duration: {duration} s}}
grid:
  loads.rotor_torque.wind.seed: {seeds}
run: {{t_end: {t_end} s, dt: 1e-5 s, output_dt: 5e-4 s, method: rk4}}
outputs:
  channels: ["*.theta", "*.force", "*.F[xyz]", "*.T", "loads.*", "wind.speed"]
analysis: {{skip: {skip} s}}
"""


def warm():
    """On a worker: import gearnet and load (or compile) the kernels, as a sweep's first case does."""
    import gearnet
    from gearnet.sweep import task
    model = gearnet.load(ROOT / "assemblies" / "ren2015_wind_turbine.yaml")
    task._warm(model, 1e-5)
    return os.getpid()


BARE = """
import pickle, sys, time
from gearnet.sweep.task import run_case, _warm
import gearnet
_warm(gearnet.load(sys.argv[2]), 1e-5)
payloads = pickle.load(open(sys.argv[1], "rb"))
print("ready", flush=True)
sys.stdin.readline()
for p in payloads:
    run_case(p)
"""


ONE_THREAD = {"OMP_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}  # as Dask's nanny


def bare(sweep_file, processes, out_dir):
    """The machine's own ceiling: the same cases split over plain processes started and warmed
    first (no Dask, no table), each running its share with run_case."""
    import pickle
    import subprocess

    from gearnet.sweep.case import resolve_cases
    from gearnet.sweep.spec import load_sweep
    spec = load_sweep(sweep_file)
    payloads = [c.payload(spec, None) for c in resolve_cases(spec)]
    procs = []
    for k in range(processes):
        share = out_dir / f"bare{processes}-{k}.pkl"
        share.write_bytes(pickle.dumps(payloads[k::processes]))
        procs.append(subprocess.Popen([sys.executable, "-c", BARE, str(share), str(ROOT / "assemblies" /
                                       "ren2015_wind_turbine.yaml")], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                      text=True, env={**os.environ, **ONE_THREAD}))
    for p in procs:
        assert p.stdout.readline().strip() == "ready"
    t = time.perf_counter()
    for p in procs:
        p.stdin.write("go\n")
        p.stdin.flush()
    for p in procs:
        p.communicate()
    return 3600 * len(payloads) / (time.perf_counter() - t)


def one(sweep_file, workers, out_dir, tag):
    from distributed import Client, LocalCluster

    from gearnet.sweep.run import run_sweep
    t0 = time.perf_counter()
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                      silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        client.run(warm)
        started = time.perf_counter() - t0
        cpu1 = _cpu()
        outcome = run_sweep(sweep_file, output=out_dir / f"{tag}.parquet", scheduler=cluster.scheduler_address,
                            stream=open(os.devnull, "w"))
        driver = _cpu() - cpu1
    load = os.getloadavg()[0]
    df = outcome.frame()
    assert (df["status"] == "ok").all(), df[["status", "error"]]
    cases = outcome.seconds["cases"]
    return {"workers": workers, "cases": outcome.ran, "seconds": cases, "per_hour": 3600 * outcome.ran / cases,
            "cold_seconds": cases + started, "rtf": statistics.median(df["rtf"]),
            "cpu_rtf": statistics.median(df["simulated_time"] / df["cpu_time"]),
            "case_seconds": statistics.median(df["total_time"]),
            "busy": df["total_time"].sum() / (workers * cases), "load": load,
            "driver": driver / outcome.seconds["total"]}


def _cpu() -> float:
    """CPU seconds of this process (the driver: the client, and the local cluster's scheduler)."""
    import resource
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", type=int, default=8)
    ap.add_argument("--t-end", type=float, default=2.0, help="simulated seconds per case")
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--iec-cases", type=int, default=300, help="cases of a full IEC set, for the cost estimate")
    ap.add_argument("--repeats", type=int, default=2, help="best of this many runs of each configuration, "
                                                           "alternated (the machine is shared)")
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        sweep = tmp / "bench.yaml"
        sweep.write_text(SWEEP.format(base=ROOT / "assemblies" / "ren2015_wind_turbine.yaml",
                                      duration=max(args.t_end, 1.0) + 1, seeds=list(range(1, args.cases + 1)),
                                      t_end=args.t_end, skip=args.t_end / 4))
        runs = {n: [] for n in args.workers}
        for k in range(args.repeats):
            for n in args.workers:
                runs[n].append(one(sweep, n, tmp, f"w{n}-{k}"))
        rows = [max(runs[n], key=lambda r: r["per_hour"]) for n in args.workers]
        ceiling = {n: max(bare(sweep, n, tmp) for _ in range(args.repeats)) for n in args.workers}
    print(f"{args.cases} cases of {args.t_end:g} s of the Ren et al. (2015) gearbox (dt 1e-5 s, output every 0.5 ms), "
          f"{os.cpu_count()} cores")
    print(f"{'workers':>7s} {'cases/h':>9s} {'vs 1':>6s} {'cases (s)':>10s} {'cold (s)':>9s} {'case (s)':>9s} "
          f"{'RTF':>6s} {'CPU RTF':>7s} {'busy':>5s} {'driver':>6s} {'load':>5s} {'bare/h':>7s} {'vs 1':>5s}")
    base = rows[0]["per_hour"]
    for r in rows:
        print(f"{r['workers']:7d} {r['per_hour']:9.0f} {r['per_hour'] / base:6.2f} {r['seconds']:10.1f} "
              f"{r['cold_seconds']:9.1f} {r['case_seconds']:9.2f} {r['rtf']:6.2f} {r['cpu_rtf']:7.2f} {r['busy']:5.0%} "
              f"{r['driver']:6.1%} {r['load']:5.1f} {ceiling[r['workers']]:7.0f} "
              f"{ceiling[r['workers']] / ceiling[rows[0]['workers']]:5.2f}")
    print("case (s): median time of a case on its worker (load, simulate, statistics); RTF: median real-time factor "
          "of the integration (CPU RTF: per CPU second of its process); busy: the workers' share of the time spent in "
          "cases; driver: the CPU the driver process (client and scheduler) took, per second; load: the machine's "
          "1-minute load average after the run (other processes take cores too); bare/h: the same cases in plain "
          "processes started first, without Dask (the machine's ceiling)")
    rtf = rows[0]["cpu_rtf"]
    core_hours = args.iec_cases * 600 / rtf / 3600
    print(f"a full IEC set of {args.iec_cases} cases of 600 s at the real-time factor {rtf:.2f} per core (CPU time): "
          f"{core_hours:.0f} core-hours ({core_hours / args.iec_cases * 60:.1f} core-minutes per case)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
