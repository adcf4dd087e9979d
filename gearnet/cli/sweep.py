"""`gearnet sweep SWEEP.yaml [--scheduler ADDRESS] [--workers N] [-o TABLE.parquet]`: run the cases
of a sweep file on Dask distributed (a local cluster by default) and write their table.

Exit codes: 0 every case ok; 1 some case diverged or failed (the table says why, the other cases
completed); 2 a problem in the sweep file or a case's overrides (nothing is run), or the `sweep`
extra is not installed."""
from __future__ import annotations

import sys

from .common import UsageError


def add_parser(sub, common):
    s = sub.add_parser("sweep", parents=[common], help="run the cases of a sweep file on Dask distributed, one table row per case")
    s.add_argument("file", help="sweep YAML (or a bundled sweep's name: ren2015_smoke, ren2015_seeds)")
    s.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="an existing Dask scheduler (tcp://host:8786, or a scheduler file); default: a local "
                        "cluster")
    s.add_argument("--workers", type=int, default=None, metavar="N",
                   help="worker processes of the local cluster (default: one per core)")
    s.add_argument("-o", "--output", default=None, metavar="TABLE",
                   help="the table (Parquet; default <sweep stem>.parquet in the current folder); cases already "
                        "in it are skipped")
    s.set_defaults(func=run)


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
        outcome = run_sweep(args.file, output=args.output, scheduler=args.scheduler, workers=args.workers)
    except MissingDependency as exc:
        raise UsageError(str(exc)) from None
    t = outcome.totals
    print(f"table:   {outcome.table} ({outcome.cases} cases: {t['ok']} ok, {t['diverged']} diverged, {t['failed']} "
          f"failed; {outcome.skipped} done before, {outcome.ran} run now)")
    if "cases" in outcome.seconds:
        hours = outcome.seconds["cases"] / 3600
        rate = f", {outcome.ran / hours:.0f} cases per hour" if hours > 0 else ""
        print(f"time:    {outcome.seconds['cases']:.1f} s for the cases ({outcome.seconds['cluster']:.1f} s to start "
              f"the cluster){rate}")
    if not outcome.complete:
        print(f"gearnet sweep: {outcome.cases - t['ok']} of {outcome.cases} cases did not complete; their rows say "
              f"why (status, error)", file=sys.stderr)
        return 1
    return 0
