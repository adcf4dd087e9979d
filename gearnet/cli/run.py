"""`gearnet run FILE [--t-end T] [--dt DT] [--output-dt DT] [--method M] [-o PATH]
[--channels PATTERN ...] [--check-step | --no-check-step] [--velocities]`: simulate from the
static equilibrium and stream the results, block by block as they are computed, through the sink
of the output's suffix (gearnet.sinks: .rrd Rerun recording, .npz arrays, .csv and .parquet
tables, .zarr a Zarr store): memory does not grow with --t-end. --channels (else the assembly's
outputs.channels, else the defaults of gearnet.output.selection) chooses what is written. The settings
resolve as everywhere (gearnet.run_settings): the options, else the assembly's `run:`, else the
defaults (dopri5, rtol 1e-5); --dt is rk4's step, refused with an error-controlled method.

Before integrating with rk4, the step is checked (gearnet.analysis.step_check: a short window at
dt, dt/2 and dt/4) when that costs at most 15 % of the run; a step whose estimated error
exceeds 1 % gets a warning with the step to use. --check-step prints the estimate and exits
without the run; --no-check-step skips it.
"""
from __future__ import annotations

import hashlib
from pathlib import Path

from ..run_settings import DEFAULT_METHOD, DEFAULT_RTOL, METHODS
from . import stages
from .common import UsageError, add_set_option, positive  # --set KEY=VALUE (gearnet.input.overrides)
from .console import seconds

OPTIONS = {"t_end": "--t-end", "dt": "--dt", "output_dt": "--output-dt", "method": "--method", "rtol": "--rtol",
           "atol": "--atol"}
DEFAULT_SUFFIX = ".rrd"
TABLE_SUFFIXES = (".csv", ".parquet")


def add_parser(sub, common):
    from ..sinks import SUFFIXES
    s = sub.add_parser("run", parents=[common], help="simulate from the static equilibrium and save the results")
    s.add_argument("file", help="drivetrain YAML")
    s.add_argument("--t-end", default=None, metavar="T",
                   help="end time (default: the assembly's run.t_end, else 1 s; units allowed: '50 ms')")
    s.add_argument("--dt", default=None, metavar="DT",
                   help="rk4 step (default: run.dt, else 1e-5 s); refused with an error-controlled method, which "
                        "takes --rtol and --atol")
    s.add_argument("--output-dt", default=None, metavar="DT",
                   help="output interval (default: run.output_dt, else 1e-4 s; a multiple of --dt for rk4)")
    add_set_option(s)
    s.add_argument("--method", choices=list(METHODS), default=None,
                   help=f"integrator (default: run.method, else {DEFAULT_METHOD}): " +
                        "; ".join(f"{m.name}: {m.summary}" for m in METHODS.values()).replace("%", "%%"))
    s.add_argument("--rtol", default=None, metavar="R",
                   help=f"relative tolerance of an error-controlled method, 1e-12 to 1e-2 (default: run.rtol, else "
                        f"{DEFAULT_RTOL:g}; scipy's 1e-8)")
    s.add_argument("--atol", default=None, metavar="A",
                   help="dopri5/tsit5 absolute tolerance on displacements (m) and rotations (rad), velocities scaled "
                        "by 2 pi times the highest mesh frequency, 1e-20 to 1e-7 m "
                        "(default: run.atol, else rtol * 1e-5 m)")
    s.add_argument("-o", "--output", default=None, metavar="PATH",
                   help=f"results file, its format by suffix: {', '.join(SUFFIXES)} (.rrd: Rerun recording, "
                        f"the default <yaml stem>{DEFAULT_SUFFIX} in the current folder, <yaml stem>.set-<hash>"
                        f"{DEFAULT_SUFFIX} with --set; .npz: arrays; "
                        f".csv, .parquet: one column per channel, with gearnet[export]; .zarr: a chunked store, "
                        f"streamed, which xarray.open_zarr opens, with gearnet[store])")
    check = s.add_mutually_exclusive_group()
    check.add_argument("--check-step", action="store_true",
                       help="estimate the error of the rk4 step (a short window at dt, dt/2, dt/4), print it and "
                            "exit without the run")
    check.add_argument("--no-check-step", action="store_true",
                       help="skip the step check (by default it runs when it costs at most 15 %% of the run)")
    s.add_argument("--channels", action="append", default=None, metavar="PATTERN",
                   help="write only the channels matching these name patterns (repeatable, or comma-separated; "
                        "'!' takes out: --channels '*,!*.velocity'; default: the assembly's outputs.channels, else "
                        "every channel, but no velocities for runs over 60 s)")
    s.add_argument("--velocities", action="store_true",
                   help="also write each DOF's velocity in a table (.csv and .parquet; "
                        "the other outputs hold the velocities the channels select)")
    s.set_defaults(func=run)


def default_output(file, overrides=()) -> Path:
    """The output without -o: <yaml stem>.rrd in the current folder; with --set,
    <stem>.set-<8 hex digits>.rrd, the digits a hash of the overrides in their order (the same
    overrides, the same file; other ones never replace it)."""
    stem = Path(file).stem
    if overrides:
        stem += ".set-" + hashlib.sha256("\n".join(overrides).encode()).hexdigest()[:8]
    return Path.cwd() / (stem + DEFAULT_SUFFIX)


def _output_sink(args):
    """The sink of -o, checked (suffix, folder, its libraries) before any work."""
    from ..sinks import sink_for
    out = Path(args.output) if args.output else default_output(args.file, args.set)
    args.replaces = out.exists()  # said in the summary: an older output is replaced
    options = {}
    if args.velocities:
        if out.suffix.lower() not in TABLE_SUFFIXES:
            raise UsageError(f"--velocities: for {' and '.join(TABLE_SUFFIXES)} outputs (-o {out})")
        options["velocities"] = True
    try:
        sink = sink_for(out, **options)
    except (ValueError, ImportError) as exc:  # an unknown suffix; a missing optional dependency
        raise UsageError(f"-o {out}: {exc}") from None
    sink.option = "-o"  # named in its errors: a failed write (a full disk) is "-o PATH: ..." (exit 2)
    sink.check()  # the folder takes a file (OutputError, exit 2), before any work
    return sink


def _precision(con, sink, precision) -> None:
    """The assembly's outputs.precision to the sink of -o: a .zarr store's; other outputs are
    float64 (said once when float32 was asked for)."""
    if sink is None or precision == "float64":
        return
    if hasattr(sink, "precision"):
        sink.precision = precision
    else:
        con.warn(f"outputs.precision {precision}: for .zarr stores; -o {sink.path.name} is written in float64")


def _settings(args, m):
    """The run's settings (gearnet.run_settings): the options, else the assembly's `run:` section,
    else the defaults; UsageError naming a bad option."""
    from ..run_settings import RunSettingsError
    quantities = {"t_end": "time", "dt": "time", "output_dt": "time", "rtol": "dimensionless", "atol": "length"}
    given = {k: positive(getattr(args, k), q, OPTIONS[k]) if getattr(args, k) else None for k, q in quantities.items()}
    given["method"] = args.method
    try:
        return m.run_settings(**given, labels=OPTIONS)
    except RunSettingsError as exc:
        raise UsageError(str(exc)) from None


def step_check(con, m, t_end, dt, output_dt, explicit):
    """The step check (gearnet.analysis.step_check), or None when it is not cheap and not asked for."""
    from ..analysis import step_check as sc
    window = sc.window_for(m.compiled.meshes.freq, None if explicit else t_end)
    cost = sc.relative_cost(window, t_end)
    if not explicit and cost > sc.CHEAP:
        con.detail(f"step check skipped: it would cost {100 * cost:.0f} % of this short run (--check-step runs it)")
        return None
    with con.stage("step check") as st:
        y0 = m.initial_state()
        check = sc.check_step(m.compiled, y0, dt, output_dt, window, follow=False)
        if check.diverged:  # the stability limit of the highest natural frequency, and (if asked) an estimate there
            omega = _omega_max(m)
            check = sc.check_step(m.compiled, y0, dt, output_dt, window, omega_max=omega, follow=explicit)
        st.update(note=f"dt {dt:g} s diverges" if check.diverged else
                  f"estimated error {sc.percent(check.error)} at dt {dt:g} s")
    for line in check.lines():
        con.detail(line)
    return check


def _omega_max(m):
    """The highest natural frequency, rad/s (None if the modal analysis fails)."""
    import math
    try:
        return 2 * math.pi * float(max(m.modes().frequency_hz))
    except (ValueError, ArithmeticError):
        return None


def run(args):
    con = stages.console_of(args)
    sink = None if args.check_step else _output_sink(args)
    m = stages.load(con, args.file, overrides=args.set, runs=True)
    if args.method is None and args.check_step:
        args.method = "rk4"  # the step check is rk4's
    if args.check_step and args.method != "rk4":
        raise UsageError(f"--check-step: checks the rk4 step, not --method {args.method}")
    settings = _settings(args, m)
    args.method, t_end, dt, output_dt = settings.method, settings.t_end, settings.dt, settings.output_dt
    for note in settings.notes:
        con.warn(note)
    asked = [p.strip() for arg in args.channels or [] for p in arg.split(",") if p.strip()]
    from ..output.selection import run_channels
    channels = run_channels(asked, m.spec.outputs, t_end)
    try:
        m.output_selection(channels)
    except KeyError as exc:
        raise UsageError(f"--channels: {exc.args[0]}") from None
    _precision(con, sink, m.spec.outputs.get("precision") or "float64")
    stages.static_solve(con, m)
    compile_time = stages.compile_kernels(con, m, args.method)
    if args.method == "rk4" and not args.no_check_step:
        check = step_check(con, m, t_end, dt, output_dt, args.check_step)
        if args.check_step:
            print("\n".join(check.lines()))
            return 0
        if check is not None and not check.ok:
            con.warn(f"the step is too coarse for this model: {check.summary()}")
    run, wall = stages.stream(con, m, settings, [sink], channels)
    out = run.closed[0]
    simulated = run.simulated
    rtf = simulated / wall if wall > 0 else float("inf")
    if not con.quiet:
        print(f"model:            {m.name} ({m.n_dofs} DOFs)")
        print(f"method:           {args.method}" + (f", dt {dt:g} s" if dt is not None else "") +
              (f", rtol {settings.rtol:g}" if settings.rtol is not None else "") +
              (f", atol {settings.atol:g} m" if settings.atol is not None else ""))
        steps = run.meta.get("integrator")
        if steps:
            print(f"steps:            {steps['steps']} ({steps['rejected']} rejected, "
                  f"{steps['breakpoint_steps']} ending on a stiffness switch), step {steps['h_min'] or 0:.3g} s "
                  f"to {steps['h_max'] or 0:.3g} s")
        print(f"simulated time:   {simulated:.6g} s of {t_end:.6g} s")
        print(f"wall time:        {seconds(wall)} integrating and writing (and {compile_time:.2f} s to compile "
              f"or load the kernels)")
        print(f"real-time factor: {rtf:.3g} (simulated s per wall s)")
        print(f"output samples:   {run.samples} (every {output_dt:g} s)")
        print(f"channels:         {_channels_line(channels)}")
        print(f"status:           {run.status}")
        if args.set:
            print(f"overrides:        {_one_line(' '.join(args.set))}")
        print(f"saved:            {out}" + (" (replaced the older file)" if getattr(args, "replaces", False) else ""))
    if run.status != "ok":
        con.line(f"gearnet run: {run.status}; the results up to then are saved in {out}")
    return 0 if run.status == "ok" else 1


def _one_line(text, limit=200) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _channels_line(patterns) -> str:
    return "all" if patterns is None else " ".join(patterns)
