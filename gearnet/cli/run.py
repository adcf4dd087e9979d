"""`gearnet run FILE [--t-end T] [--dt DT] [--output-dt DT] [--method M] [-o PATH]`: simulate from
the static equilibrium and write the results through the sink of the output's suffix
(gearnet.sinks: .rrd Rerun recording, .npz arrays)."""
from __future__ import annotations

import sys
import time
from pathlib import Path

from .common import UsageError, load_model, positive, progress_bar
from .common import add_set_option  # --set KEY=VALUE (gearnet.input.overrides)

METHODS = ("rk4", "DOP853", "Radau", "RK45", "LSODA")
DEFAULT_SUFFIX = ".rrd"


def add_parser(sub):
    from ..sinks import SUFFIXES
    s = sub.add_parser("run", help="simulate from the static equilibrium and save the results")
    s.add_argument("file", help="drivetrain YAML")
    s.add_argument("--t-end", default=None, metavar="T",
                   help="end time (default: the assembly's run.t_end, else 1 s; units allowed: '50 ms')")
    s.add_argument("--dt", default=None, metavar="DT", help="rk4 step (default: run.dt, else 1e-5 s)")
    s.add_argument("--output-dt", default=None, metavar="DT",
                   help="output interval (default: run.output_dt, else 1e-4 s; a multiple of --dt for rk4)")
    add_set_option(s)
    s.add_argument("--method", choices=METHODS, default="rk4",
                   help="rk4 (compiled fixed step) or a scipy solve_ivp method")
    s.add_argument("-o", "--output", default=None, metavar="PATH",
                   help=f"results file, its format by suffix: {' or '.join(SUFFIXES)} (.rrd: Rerun recording, "
                        f"the default <yaml stem>{DEFAULT_SUFFIX} in the current folder; .npz: arrays)")
    s.set_defaults(func=run)


def _output_sink(args):
    """The sink of -o, checked (suffix, folder) before any work."""
    from ..sinks import sink_for
    out = Path(args.output) if args.output else Path.cwd() / (Path(args.file).stem + DEFAULT_SUFFIX)
    try:
        sink = sink_for(out)
    except ValueError as exc:
        raise UsageError(f"-o {out}: {exc}") from None
    if not out.parent.is_dir():
        raise UsageError(f"-o {out}: folder {out.parent} does not exist")
    return sink


def _settings(args, defaults):
    """(t_end, dt, output_dt) in s from the options, else the assembly's `run:` section."""
    t_end = positive(args.t_end, "time", "--t-end") if args.t_end else defaults["t_end"]
    dt = positive(args.dt, "time", "--dt") if args.dt else defaults["dt"]
    output_dt = positive(args.output_dt, "time", "--output-dt") if args.output_dt else defaults["output_dt"]
    if args.method == "rk4":
        if output_dt < dt * (1 - 1e-9):
            raise UsageError(f"--output-dt ({output_dt:g} s) must not be smaller than --dt ({dt:g} s)")
        ratio = output_dt / dt
        if abs(ratio - round(ratio)) > 1e-6 * ratio:
            raise UsageError(f"--output-dt ({output_dt:g} s) must be a multiple of --dt ({dt:g} s) for rk4")
        if t_end < dt:
            raise UsageError(f"--t-end ({t_end:g} s) must be at least one step --dt ({dt:g} s)")
    elif t_end < output_dt:
        raise UsageError(f"--t-end ({t_end:g} s) must be at least one --output-dt ({output_dt:g} s)")
    return t_end, dt, output_dt


def run(args):
    from ..sinks.base import write_all
    sink = _output_sink(args)
    out = sink.path
    m = load_model(args.file, args.set)
    t_end, dt, output_dt = _settings(args, m.spec.run)
    progress = progress_bar(sys.stderr) if (args.method == "rk4" and sys.stderr.isatty()) else None
    start = time.perf_counter()
    m.simulate(10 * dt, dt=dt, output_dt=dt, method="rk4")  # compile (or load) the kernels first
    compile_time = time.perf_counter() - start
    start = time.perf_counter()
    try:
        res = m.simulate(t_end, dt=dt, output_dt=output_dt, method=args.method, progress=progress)
    finally:
        if progress is not None:
            sys.stderr.write("\n")
            sys.stderr.flush()
    wall = time.perf_counter() - start
    write_all(sink, res)
    simulated = float(res.time[-1] - res.time[0]) if len(res.time) else 0.0
    rtf = simulated / wall if wall > 0 else float("inf")
    print(f"model:            {m.name} ({m.n_dofs} DOFs)")
    print(f"method:           {args.method}" + (f", dt {dt:g} s" if args.method == "rk4" else ""))
    print(f"simulated time:   {simulated:.6g} s of {t_end:.6g} s")
    print(f"wall time:        {wall:.3f} s (and {compile_time:.2f} s to compile or load the kernels)")
    print(f"real-time factor: {rtf:.3g} (simulated s per wall s)")
    print(f"output samples:   {len(res.time)} (every {output_dt:g} s)")
    print(f"status:           {res.status}")
    print(f"saved:            {out}")
    if res.status != "ok":
        print(f"gearnet run: {res.status}; the results up to then are saved in {out}", file=sys.stderr)
    return 0 if res.status == "ok" else 1
