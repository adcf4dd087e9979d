"""The .rrd sink on a long run: wall time, peak memory and file size.

    python benchmarks/bench_rrd_long.py --seconds 600 [--out /tmp/long.rrd] [--keep]

Runs the bundled gearbox (assemblies/ren2015_wind_turbine.yaml) once for --base seconds with
model.simulate (dt 1e-5 s, output every 5e-5 s), drops its start-up (--skip), and feeds the
steady part to gearnet.sinks.rrd.RrdSink again and again with shifted times, as consecutive
chunks of --chunk samples, until --seconds of output: the sink sees what a streaming driver
would give it (meta with t_end, t0, dt, output_dt; chunk.v None), without needing that driver.
The joins between repeats are small jumps of a steady signal; the spectra see the repeat period.

Prints the wall time of the sink alone, the peak RSS of the process (resource.getrusage
ru_maxrss) before and after the sink ran, the sink's largest buffered sample counts and the
file size. Run once for 60 s and once for 600 s: the peak RSS must not grow with --seconds.
"""
from __future__ import annotations

import argparse
import os
import resource
import sys
import time
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

import gearnet  # noqa: E402
from gearnet.sinks.rrd import RrdSink  # noqa: E402

DT, OUTPUT_DT = 1e-5, 5e-5


def rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0  # KiB on Linux


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=600.0, help="output seconds fed to the sink")
    ap.add_argument("--base", type=float, default=3.0, help="seconds simulated once")
    ap.add_argument("--skip", type=float, default=1.0, help="start-up dropped from the repeated part")
    ap.add_argument("--chunk", type=int, default=4000, help="samples per chunk")
    ap.add_argument("--out", default="/tmp/gearnet_bench_long.rrd")
    ap.add_argument("--keep", action="store_true", help="keep the .rrd (for rerun rrd verify, the viewer)")
    a = ap.parse_args(argv)

    m = gearnet.load(ROOT / "assemblies" / "ren2015_wind_turbine.yaml")
    t0 = time.perf_counter()
    r = m.simulate(a.base, dt=DT, method="rk4", output_dt=OUTPUT_DT)
    print(f"simulate {a.base:g} s: {time.perf_counter() - t0:.1f} s, {r.q.shape[1]} DOFs", flush=True)
    i0 = int(round(a.skip / OUTPUT_DT))
    steady = r.samples(i0, len(r.time) - 1)  # the last sample would repeat the next block's first
    period = len(steady.time)
    total = int(round(a.seconds / OUTPUT_DT)) + 1
    meta = dict(r.meta, t0=0.0, t_end=(total - 1) * OUTPUT_DT)
    base_rss = rss_mb()

    sink = RrdSink(a.out)
    most = {}
    t0 = time.perf_counter()
    sink.open(r.info, meta)
    done = 0
    while done < total:
        k = done % period
        n = min(a.chunk, period - k, total - done)
        part = steady.samples(k, k + n)
        times = (done + np.arange(n)) * OUTPUT_DT  # consecutive output times
        sink.write(replace(part, time=times, v=None))
        done += n
        for key, v in sink.buffered.items():
            most[key] = max(most.get(key, 0), v)
        if done % 2_000_000 < n:
            print(f"  {done * OUTPUT_DT:7.1f} s fed, {time.perf_counter() - t0:6.1f} s, peak RSS {rss_mb():.0f} MB",
                  flush=True)
    path = sink.close(r.status)
    wall = time.perf_counter() - t0
    size = path.stat().st_size / 1e6
    print(f"{a.seconds:g} s of output ({total} samples, chunks of {a.chunk}): sink {wall:.1f} s, "
          f"peak RSS {rss_mb():.0f} MB (before the sink {base_rss:.0f} MB), buffered at most {most}, "
          f"file {size:.1f} MB: {path}")
    if not a.keep:
        os.unlink(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
