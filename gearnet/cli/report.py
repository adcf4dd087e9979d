"""`gearnet report FILE [--results NPZ] [--t-end T]`: a run against the model's published
reference values and findings."""
from __future__ import annotations

from .common import positive
from .common import add_set_option  # --set KEY=VALUE (gearnet.input.overrides)


def add_parser(sub):
    s = sub.add_parser("report", help="compare a model's run with its published reference values and findings")
    s.add_argument("file", help="drivetrain YAML with a `reference:` section")
    add_set_option(s)
    s.add_argument("--results", default=None, metavar="NPZ", help="use saved results instead of simulating")
    s.add_argument("--t-end", default=None, metavar="T", help="simulated time (default: the assembly's run.t_end)")
    s.set_defaults(func=run)


def run(args):
    from ..report import main_report
    t_end = positive(args.t_end, "time", "--t-end") if args.t_end else None
    print(main_report(args.file, results_path=args.results, t_end=t_end, overrides=args.set))
    return 0
