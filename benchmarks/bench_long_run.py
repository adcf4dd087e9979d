"""Long runs: what each output costs beside the run (issue 18), and peak memory (issue 9). Prints
figures; asserts nothing.

    python benchmarks/bench_long_run.py [--t-end 3 6] [-o none analyses zarr npz parquet rrd] [--repeat N] [--float32]
    python benchmarks/bench_long_run.py --memory [--t-end 20 600] [-o rrd] [--channels PATTERN ...]

Cost (the default): the bundled gearbox (assemblies/ren2015_wind_turbine.yaml: rk4 at dt 1e-5 s,
an output sample every 5e-5 s, 20,000 samples and 121 channels per simulated second) run in this
process through Model.stream as `gearnet run -o run.<suffix>` streams it, with the channels of a
600 s run (all but the velocities: gearnet.output.selection), for each --t-end: once with no output
("none": the integration and the post-pass), once with the run's design loads and Welch spectra
streamed beside it ("analyses": the .rrd sink's fatigue (DEL), bearing life (L10) and Welch
accumulators as sinks of their own), then once per output. The .rrd sink is made to take its
long-run path (short_max_samples lowered), the path of every run over 20 s and so of a 600 s case,
with the envelope bins of a 600 s case (max_bins scaled to the length: bins of 120 samples). The
design loads and spectra see the whole run (a 600 s case skips its first second, spectrum_skip).

Writing is per block (gearnet.analysis.stream: a block's post-pass and writes on one output
thread), so a run's cost is a cost per simulated second, the same at any length, plus what the
sinks' close costs once (a recording's detail window, spectra and blueprint; a file's move into
place). The table shows the two: `ratio/s` is the streamed part's wall time with the output over
the same without (per simulated second: compare it between the lengths), `close s` the close, and
`600 s` the ratio of a 600 s case, (600 x streamed + close) / (600 x streamed without). Each
output's run has a run without output just before and just after it, and is compared with their
mean; with --repeat, the medians of the ratios are shown (this machine is shared: one run's wall
time varies by tens of per cent, and drifts within a minute). `cpu/s`
is the process's CPU seconds per simulated second (the output's own threads included): the cost
on a machine with no free core. The split is CPU seconds per simulated second in the thread that
ran each part (RunSummary.split): integration, post-pass, each streamed analysis, writing.

Memory (--memory): `gearnet run ... --t-end T -o <tmp>/run.<suffix> --no-check-step` per --t-end,
each in a fresh process, the wind series as long as the run (the assembly's own is 120 s): the
child's peak resident set (getrusage RUSAGE_CHILDREN ru_maxrss, the maximum so far, so the runs go
in increasing --t-end), the whole command's wall time and the output's size. The streaming target
(issue 9): peak memory that does not grow with --t-end, under 1 GB for 600 s; a 600 s .rrd under 1 GB.
"""
from __future__ import annotations

import argparse
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ASSEMBLY = ROOT / "assemblies" / "ren2015_wind_turbine.yaml"
WIND_SERIES = 120.0  # s of the assembly's own wind series
LONG_CASE = 600.0  # s: the case whose channels and ratio the cost mode reports
OUTPUTS = ("none", "analyses", "zarr", "npz", "parquet", "rrd")
ANALYSED_FROM = 0.0  # s: the design loads and spectra see the whole run, as they see 599 s of a 600 s case


def size_mb(path: Path) -> float:
    if path.is_dir():
        return sum(f.stat().st_size for f in path.rglob("*") if f.is_file()) / 1e6
    return path.stat().st_size / 1e6 if path.exists() else float("nan")


# --- cost ------------------------------------------------------------------------------------

class Timed:
    """A sink's contract forwarded, its open and close timed (wall s)."""

    def __init__(self, inner):
        self.inner, self.path, self.opening, self.closing = inner, getattr(inner, "path", None), 0.0, 0.0

    def open(self, info, meta):
        t = time.perf_counter()
        self.inner.open(info, meta)
        self.opening = time.perf_counter() - t

    def write(self, chunk):
        self.inner.write(chunk)

    def close(self, status):
        t = time.perf_counter()
        try:
            return self.inner.close(status)
        finally:
            self.closing = time.perf_counter() - t

    def abort(self):
        self.inner.abort()


class Welch:
    """The .rrd long run's Welch spectra (gearnet.sinks.rrd.long_run.StreamSpectra) as a sink."""

    def __init__(self, skip):
        self.path, self.skip, self.spectra = None, skip, None

    def open(self, info, meta):
        from gearnet.sinks.rrd.long_run import expected_samples
        self.info, self.meta, self.expected = info, meta, expected_samples(meta)

    def write(self, chunk):
        if self.spectra is None:
            from gearnet.sinks.rrd.long_run import StreamSpectra
            dt = float(self.meta["output_dt"])
            self.spectra = StreamSpectra(self.info, chunk, float(chunk.time[0]), dt, self.skip, "given", self.expected)
        self.spectra.add(chunk)

    def close(self, status):
        return self.spectra

    def abort(self):
        pass


def sinks_of(kind, model, folder: Path, t_end: float, float32: bool):
    """(labels, sinks) of one run of the cost mode."""
    if kind == "none":
        return [], []
    if kind == "analyses":
        from gearnet.analysis.case_loads import design_load_sinks
        from gearnet.output.model_info import ModelInfo
        design = design_load_sinks(ModelInfo.from_model(model), ANALYSED_FROM)
        return [type(s).__name__.replace("Sink", "") for s in design] + ["Welch"], [*design, Welch(ANALYSED_FROM)]
    from gearnet.sinks import sink_for
    path = folder / f"run.{kind}"
    options = {}
    if kind == "rrd":  # the long-run path, with the envelope bins of a 600 s run (long_run.MAX_BINS over 600 s)
        from gearnet.sinks.rrd.long_run import MAX_BINS
        options = {"short_max_samples": 1000, "max_bins": max(1, round(MAX_BINS * t_end / LONG_CASE)),
                   "spectra_skip": ANALYSED_FROM}
    if float32 and kind == "zarr":
        options["precision"] = "float32"
    return [kind], [Timed(sink_for(path, **options))]


def cost_once(model, kind, t_end, channels, folder, float32) -> dict:
    labels, sinks = sinks_of(kind, model, folder, t_end, float32)
    settings = model.run_settings(t_end)
    wall, cpu = time.perf_counter(), time.process_time()
    summary = model.stream(t_end, sinks, channels=channels, settings=settings)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    fixed = sum(s.opening + s.closing for s in sinks if isinstance(s, Timed))
    out = sinks[0].path if sinks and isinstance(sinks[0], Timed) else None
    row = {"kind": kind, "t_end": t_end, "status": summary.status, "wall": wall, "cpu": cpu, "fixed": fixed,
           "streamed": wall - fixed, "split": getattr(summary, "split", None) or {}, "labels": labels,
           "size_mb": size_mb(out) if out is not None else float("nan")}
    if out is not None:
        shutil.rmtree(out) if out.is_dir() else out.unlink(missing_ok=True)
    return row


def bracketed(model, kinds, t_end, channels, folder, float32) -> list:
    """One repetition: a run with no output before and after each output's run (none, zarr, none,
    npz, none, ...), each output against the mean of the two beside it (this machine's speed drifts
    by tens of per cent within a minute: a baseline taken once drifts away from the later runs)."""
    without = [cost_once(model, "none", t_end, channels, folder, float32)]
    rows = []
    for kind in (k for k in kinds if k != "none"):
        row = cost_once(model, kind, t_end, channels, folder, float32)
        without.append(cost_once(model, "none", t_end, channels, folder, float32))
        row["none"] = {key: (without[-2][key] + without[-1][key]) / 2 for key in ("streamed", "cpu")}
        rows.append(row)
    if "none" in kinds:
        for r in without:
            r["none"] = {key: sum(w[key] for w in without) / len(without) for key in ("streamed", "cpu")}
        rows.insert(0, median_row(without, key="streamed"))
    return rows


def median_row(rows, key="ratio") -> dict:
    """The repetition with the median `key` (its other figures with it)."""
    rows = sorted(rows, key=lambda r: r[key])
    return rows[len(rows) // 2]


def cost(args) -> int:
    import gearnet
    from gearnet.output.selection import run_channels
    model = gearnet.load(ASSEMBLY)
    channels = run_channels(None, model.spec.outputs, LONG_CASE)
    kinds = [k for k in OUTPUTS if k in (args.output or OUTPUTS)]
    print(f"{ASSEMBLY.name}: rk4 dt 1e-5 s, output every 5e-5 s, the channels of a {LONG_CASE:g} s run "
          f"({' '.join(channels)}), in this process" + (", .zarr in float32" if args.float32 else ""))
    with tempfile.TemporaryDirectory(prefix="gearnet-bench-") as tmp:
        for kind in kinds:  # the first call of each sink's code, and the kernels from the cache, not timed
            cost_once(model, kind, 0.2, channels, Path(tmp), args.float32)
        runs = [bracketed(model, kinds, t_end, channels, Path(tmp), args.float32)
                for t_end in args.t_end for _ in range(args.repeat)]
    for rep in runs:
        for r in rep:
            none = r["none"]
            r["ratio"] = r["streamed"] / none["streamed"] if none else float("nan")
            r["cpu_ratio"] = r["cpu"] / none["cpu"] if none else float("nan")
            r["est"] = ((r["streamed"] + r["fixed"] * r["t_end"] / LONG_CASE) / none["streamed"] if none
                        else float("nan"))
    rows = [median_row([r for rep in runs for r in rep if r["kind"] == kind and r["t_end"] == t_end])
            for t_end in args.t_end for kind in kinds]
    print(f"\n{'output':>9} {'t_end s':>8} {'wall s':>7} {'close s':>8} {'ratio/s':>8} {'cpu/s':>6} "
          f"{'cpu ratio':>9} {'600 s':>6} {'MB/s':>6}  status"
          + (f"  (medians of {args.repeat})" if args.repeat > 1 else ""))
    for r in rows:
        print(f"{r['kind']:>9} {r['t_end']:8g} {r['wall']:7.1f} {r['fixed']:8.2f} {r['ratio']:8.3f} "
              f"{r['cpu'] / r['t_end']:6.2f} {r['cpu_ratio']:9.3f} {r['est']:6.3f} "
              f"{r['size_mb'] / r['t_end']:6.1f}  {r['status']}")
    print("\nsplit, CPU s per simulated s in the thread that ran it (% of the integration):")
    for r in (r for r in rows if r["split"]):  # (a gearnet before RunSummary.split has none)
        s, T = r["split"], r["t_end"]
        integ = s["integration"]
        parts = [("post-pass", s["post-pass"])] + list(zip(r["labels"], s["write"]))
        text = "  ".join(f"{name} {v / T:.3f} ({100 * v / integ:.1f} %)" for name, v in parts)
        print(f"  {r['kind']:>9} {T:g} s: integration {integ / T:.3f}  {text}")
    for T in args.t_end:
        a = next((r for r in rows if r["kind"] == "analyses" and r["t_end"] == T), None)
        if a is not None and a["split"]:
            s = a["split"]
            total = s["post-pass"] + sum(s["write"])
            print(f"  {T:g} s: post-pass and streamed analyses together {100 * total / s['integration']:.1f} % "
                  f"of the integration (target 10 %)")
    return 0


# --- memory ----------------------------------------------------------------------------------

def run_once(t_end: float, suffix: str, folder: Path, channels) -> dict:
    out = folder / f"run_{t_end:g}s.{suffix}"
    cmd = [sys.executable, "-m", "gearnet.cli", "run", str(ASSEMBLY), "--t-end", f"{t_end:g} s", "-o", str(out),
           "--no-check-step", "--quiet"]
    if t_end > WIND_SERIES:
        cmd += ["--set", f"loads.rotor_torque.wind.duration={t_end:g} s"]
    for c in channels or []:
        cmd += ["--channels", c]
    start = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - start
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024  # kB -> MB (Linux)
    row = {"t_end": t_end, "rc": done.returncode, "wall": wall, "peak_mb": peak,
           "size_mb": size_mb(out) if out.exists() else float("nan")}
    if done.returncode != 0:
        row["error"] = (done.stderr or done.stdout).strip().splitlines()[-1:]
    if out.is_dir():
        shutil.rmtree(out)
    elif out.exists():
        out.unlink()
    return row


def memory(args) -> int:
    suffix = (args.output[0] if args.output else "rrd").lstrip(".")
    # warm numba's cache once, so that no run below pays the compile
    subprocess.run([sys.executable, "-m", "gearnet.cli", "run", str(ASSEMBLY), "--t-end", "0.01 s", "--quiet",
                    "--no-check-step", "-o", os.devnull + ".npz"], capture_output=True)
    print(f"gearnet run {ASSEMBLY.name}, default outputs, -o run.{suffix}; one process per run")
    print(f"{'t_end s':>8} {'wall s':>8} {'RTF':>6} {'peak RSS MB':>12} {'output MB':>10}  status")
    with tempfile.TemporaryDirectory(prefix="gearnet-bench-") as tmp:
        for t_end in sorted(args.t_end):
            r = run_once(t_end, suffix, Path(tmp), args.channels)
            status = "ok" if r["rc"] == 0 else f"rc {r['rc']}: {r.get('error')}"
            print(f"{t_end:8g} {r['wall']:8.1f} {t_end / r['wall']:6.2f} {r['peak_mb']:12.0f} {r['size_mb']:10.1f}  "
                  f"{status}", flush=True)
    return 0


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, nargs="+", default=None,
                    help="run lengths, s (default: 3 6; --memory: 20 600)")
    ap.add_argument("-o", "--output", nargs="+", default=None,
                    help=f"outputs: {', '.join(OUTPUTS)} (default: all; --memory: one suffix, rrd)")
    ap.add_argument("--repeat", type=int, default=1, help="runs of each output per length, side by side (medians)")
    ap.add_argument("--float32", action="store_true", help="the .zarr store in float32 (outputs.precision)")
    ap.add_argument("--memory", action="store_true", help="peak memory of `gearnet run` per --t-end, one process each")
    ap.add_argument("--channels", action="append", default=None, help="--memory: as gearnet run --channels")
    args = ap.parse_args(argv)
    args.output = [o.lstrip(".") for o in args.output] if args.output else None
    if args.memory:
        args.t_end = args.t_end or [20.0, 600.0]
        return memory(args)
    args.t_end = sorted(args.t_end or [3.0, 6.0])
    return cost(args)


if __name__ == "__main__":
    raise SystemExit(main())
