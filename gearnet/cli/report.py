"""`gearnet report FILE [--results NPZ] [--t-end T] [--design-life Y] [--rainflow RAINFLOW.parquet]
[--figures DIR [--figure NAMES]]`: a run against the model's published reference values and findings.
Saved results must be of the model itself (its name and DOFs); each stage (load, static solve,
compile, integrate, post-pass, report analysis) shows on stderr, the report goes to stdout. The
bearing lives are against --design-life years of continuous operation (default 20); --rainflow
writes the run's rainflow counts (each load's range-mean matrix over the report's analysed window,
gearnet.design.life_outputs); --figures draws its spectra, design loads and bearing lives
(gearnet.figures) after it."""
from __future__ import annotations

from pathlib import Path

from . import figures, stages
from .common import UsageError, add_set_option, positive  # --set KEY=VALUE (gearnet.input.overrides)


def add_parser(sub, common):
    s = sub.add_parser("report", parents=[common],
                       help="compare a model's run with its published reference values and findings")
    s.add_argument("file", help="drivetrain YAML with a `reference:` section")
    add_set_option(s)
    s.add_argument("--results", default=None, metavar="NPZ",
                   help="use saved results (.npz of this model) instead of simulating")
    s.add_argument("--t-end", default=None, metavar="T",
                   help="simulated time (default: the assembly's run.t_end, else 1 s)")
    s.add_argument("--design-life", default="20", metavar="Y",
                   help="design life of the bearings in years of continuous operation (default 20)")
    s.add_argument("--rainflow", default=None, metavar="RAINFLOW.parquet",
                   help="the run's rainflow counts (range-mean matrices over the analysed window) as Parquet")
    figures.add_options(s, "report")
    s.set_defaults(func=run)


def _years(text) -> float:
    """--design-life in years: a number above 0 and at most 100 (gearnet.design.lifetime.MAX_YEARS)."""
    from ..design.lifetime import MAX_YEARS
    try:
        years = float(text)
    except ValueError:
        raise UsageError(f"--design-life: {text!r} is not a number of years") from None
    if not 0 < years <= MAX_YEARS:
        raise UsageError(f"--design-life: must be > 0 and at most {MAX_YEARS:g} years, got {text!r}")
    return years


def read_results(path):
    """Results from an .npz; UsageError (one line) for a missing or foreign file."""
    from ..output.results import Results
    p = Path(path)
    if not p.is_file():
        raise UsageError(f"--results {path}: no such file")
    try:
        return Results.load(p)
    except Exception as exc:  # noqa: BLE001 - numpy, zipfile, json and key errors alike
        raise UsageError(f"--results {path}: not a gearnet results file ({type(exc).__name__}: "
                         f"{' '.join(str(exc).split())[:200]})") from None


def run(args):
    from ..output.results import ResultsMismatch
    from ..report import build_report
    con = stages.console_of(args)
    t_end = positive(args.t_end, "time", "--t-end") if args.t_end else None
    years = _years(args.design_life)
    if args.results and t_end is not None:
        raise UsageError("--t-end: not with --results (the saved results have their own length)")
    if args.rainflow:
        if not str(args.rainflow).endswith(".parquet"):
            raise UsageError(f"--rainflow {args.rainflow}: expected a .parquet file")
        from ..files import check_target
        check_target(args.rainflow, "--rainflow")  # the folder takes the file (OutputError), before any work
    asked = figures.check(args, "report")  # the folder and the names, before any work
    if args.results:  # a missing or foreign file is found before any work
        with con.stage("read results", shown=False):
            results = read_results(args.results)
    m = stages.load(con, args.file, overrides=args.set, runs=True)
    if not (getattr(m.spec, "reference", None) or {}):
        raise UsageError(f"{args.file}: model {m.name!r} has no `reference:` section to report against")
    if args.results:
        try:
            results.check_model(m.name, m.dof_names, args.results)
        except ResultsMismatch as exc:
            raise UsageError(f"--results {exc}") from None
    else:
        from ..run_settings import RunSettingsError
        try:  # the assembly's run section (its method too: where the report's figures were calibrated)
            settings = m.run_settings(t_end=t_end, labels={"t_end": "--t-end"})
        except RunSettingsError as exc:
            raise UsageError(str(exc)) from None
        stages.static_solve(con, m)
        stages.compile_kernels(con, m, settings.method)
        results, _ = stages.simulate(con, m, settings)
    with con.stage("report analysis"):
        report = build_report(m, results, design_years=years)
        text = report.to_text()
    print(text)
    if args.rainflow:
        write_run_rainflow(results, report.window["t_start"], args.rainflow)
        con.detail(f"wrote {args.rainflow}")
    from ..figures import report_figures
    figures.write(con, report_figures, args, asked, report)
    return 0


def write_run_rainflow(results, t_from, path):
    """The run's range-mean matrices over t >= t_from (the report's window) as gearnet life --rainflow's table,
    N_ref the window's 1 Hz equivalent; a file that cannot be written is an OutputError naming --rainflow."""
    from ..analysis.fatigue import fatigue_of
    from ..design.life_outputs import write_rainflow_table
    from ..files import output_error
    fatigue = fatigue_of(results, t_from=t_from, matrix=True)
    counting = (f"ASTM E1049-85 rainflow counting (5.4.4, the residue's ranges as half cycles) of the run's "
                f"analysed window, {fatigue.t_start:g} .. {fatigue.t_end:g} s; N_ref: {fatigue.n_ref_rule}")
    try:
        return write_rainflow_table({n: c.matrix for n, c in fatigue.channels.items()},
                                    {n: c.unit for n, c in fatigue.channels.items()}, fatigue.n_ref, path, counting,
                                    {"t_start": fatigue.t_start, "t_end": fatigue.t_end})
    except OSError as exc:
        raise output_error(path, exc, "--rainflow") from None
