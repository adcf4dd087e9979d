"""`gearnet sweep SWEEP.yaml [--scheduler ADDRESS] [--workers N] [--batch N] [-o TABLE.parquet] [--strict]`:
run the cases of a sweep file on Dask distributed (a local cluster by default) and write their table;
cases of the same run settings (rk4, dopri5, tsit5) are integrated in batches (gearnet.sweep.batch).

Exit codes: 0 the sweep ran: every case is a row, those that diverged or failed say why (their
count is printed; with --strict, 1 when there are any); 2 a problem in the sweep file or a case's
overrides, or a table that cannot be written (nothing is run), or the `sweep` extra is not
installed."""
from __future__ import annotations

from .common import UsageError


def add_parser(sub, common):
    s = sub.add_parser("sweep", parents=[common],
                       help="run the cases of a sweep file on Dask distributed, one table row per case")
    s.add_argument("file", help="sweep YAML (or a bundled sweep's name: ren2015_smoke, ren2015_seeds)")
    s.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="an existing Dask scheduler (tcp://host:8786, or a scheduler file); default: a local "
                        "cluster")
    s.add_argument("--workers", type=int, default=None, metavar="N",
                   help="worker processes of the local cluster (default: one per core)")
    s.add_argument("--batch", type=_batch, default=None, metavar="N",
                   help="integrate at most N cases together (cases of the same run settings, rk4, dopri5 or "
                        "tsit5; 1: every case alone; default: the sweep file's batch:, else 8, "
                        "gearnet.sweep.batch.DEFAULT_BATCH)")
    s.add_argument("-o", "--output", default=None, metavar="TABLE",
                   help="the table (Parquet; default <sweep stem>.parquet in the current folder); cases already "
                        "in it are skipped")
    s.add_argument("--strict", action="store_true",
                   help="exit 1 when a case diverged or failed (default: 0, their count printed)")
    s.set_defaults(func=run)


def _batch(text: str) -> int:
    """--batch N: a whole number of cases, at least 1."""
    import argparse
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number of cases, got {text!r}") from None
    if n < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1 (1: every case alone), got {n}")
    return n


def run(args):
    from ..sweep.deps import MissingDependency
    if args.workers is not None and args.workers < 1:
        raise UsageError("--workers: must be at least 1")
    if args.workers is not None and args.scheduler:
        raise UsageError("--workers sets the local cluster's size; with --scheduler the cluster's own workers run")
    if args.output and not str(args.output).endswith(".parquet"):
        raise UsageError(f"-o {args.output}: the table is a Parquet file (.parquet)")
    try:
        from ..sweep.run import run_sweep
        outcome = run_sweep(args.file, output=args.output, scheduler=args.scheduler, workers=args.workers,
                            batch=args.batch)
    except MissingDependency as exc:
        raise UsageError(str(exc)) from None
    t = outcome.totals
    print(f"table:   {outcome.table} ({outcome.cases} cases: {t['ok']} ok, {t['diverged']} diverged, {t['failed']} "
          f"failed; {outcome.skipped} done before, {outcome.ran} run now)")
    if not outcome.complete:
        print(f"{outcome.cases - t['ok']} of {outcome.cases} cases failed ({t['diverged']} diverged, "
              f"{t['failed']} failed); their rows say why (status, error)")
    if "cases" in outcome.seconds:
        hours = outcome.seconds["cases"] / 3600
        rate = f", {outcome.ran / hours:.0f} cases per hour" if hours > 0 else ""
        print(f"time:    {outcome.seconds['cases']:.1f} s for the cases ({outcome.seconds['cluster']:.1f} s to start "
              f"the cluster){rate}")
    return 1 if args.strict and not outcome.complete else 0
