"""`gearnet warmup [FILE ...]`: compile every kernel a run uses into numba's cache ahead of the first
run (gearnet.analysis.warmup), and print what was compiled and how long each took (nothing on a
warm cache). FILE: assemblies whose connector types need post-pass kernels of their own; the
default, the bundled gearbox, uses the meshes' and the rolling bearings'."""
from __future__ import annotations

from . import stages
from .console import seconds

DEFAULT = "ren2015_wind_turbine"


def add_parser(sub, common):
    s = sub.add_parser("warmup", parents=[common],
                       help="compile the kernels into numba's cache now, so that the first run does not wait")
    s.add_argument("files", nargs="*", metavar="FILE",
                   help=f"assemblies to warm up with (a path or a bundled name; default: {DEFAULT})")
    s.set_defaults(func=run)


def run(args):
    from ..analysis.warmup import compile_timings, warm_up
    con = stages.console_of(args)
    with compile_timings() as compiled:
        for path in args.files or [DEFAULT]:
            model = stages.load(con, path)
            with con.stage("compile"):
                warm_up(model)
    if not compiled:
        print("nothing to compile: every kernel was in numba's cache already")
        return 0
    width = max(len(name) for name, _ in compiled)
    for name, took in compiled:
        print(f"compiled {name:{width}s}  {seconds(took)}")
    print(f"{len(compiled)} kernels compiled in {seconds(sum(t for _, t in compiled))}, cached for the next runs")
    return 0
