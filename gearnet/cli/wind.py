"""`gearnet wind --mean V --class A|B|C --hub-height H --duration T --dt DT --seed S -o CSV`:
a turbulent wind speed series."""
from __future__ import annotations

from pathlib import Path

from ..files import check_target, output_error
from .common import UsageError, positive, si


def add_parser(sub, common):
    s = sub.add_parser("wind", parents=[common], help="turbulent wind speed time series to CSV")
    s.add_argument("--mean", required=True, metavar="V", help="mean wind speed at hub height ('11 m/s')")
    s.add_argument("--class", dest="turbulence_class", required=True, choices=("A", "B", "C"),
                   help="IEC 61400-1 turbulence class")
    s.add_argument("--intensity", default=None, metavar="I", help="turbulence intensity, overrides the class ('12%%')")
    s.add_argument("--hub-height", required=True, metavar="H", help="hub height ('90 m')")
    s.add_argument("--duration", required=True, metavar="T", help="length of the series ('600 s')")
    s.add_argument("--dt", required=True, metavar="DT", help="sample interval ('0.05 s')")
    s.add_argument("--seed", required=True, type=int, metavar="S", help="random seed")
    s.add_argument("--order", type=int, default=None, metavar="P", help="filter order (default: the generator's)")
    s.add_argument("-o", "--output", required=True, metavar="PATH", help="CSV to write")
    s.set_defaults(func=run)


def run(args):
    mean = positive(args.mean, "speed", "--mean")
    intensity = None if args.intensity is None else si(args.intensity, "dimensionless", "--intensity")
    if intensity is not None and not intensity >= 0:
        raise UsageError(f"--intensity: must not be negative, got {args.intensity!r}")
    hub = positive(args.hub_height, "length", "--hub-height")
    duration = positive(args.duration, "time", "--duration")
    dt = positive(args.dt, "time", "--dt")
    if dt > duration:
        raise UsageError(f"--dt ({dt:g} s) must not exceed --duration ({duration:g} s)")
    out = Path(args.output)
    check_target(out, "-o")  # the folder takes a file (OutputError, exit 2), before any work
    try:
        from ..physics import wind
    except ImportError as exc:
        raise UsageError(f"wind generation is not available in this build ({exc})") from None
    from .stages import console_of
    con = console_of(args)
    with con.stage("generate wind", shown=False):
        t, v = wind.generate_wind(mean, duration, dt, turbulence_class=args.turbulence_class, intensity=intensity,
                                  hub_height=hub, order=args.order, seed=args.seed)
    from ..input.series import write_wind_csv
    try:
        write_wind_csv(out, t, v)
    except OSError as exc:  # a full disk: one line naming the option and path
        raise output_error(out, exc, "-o") from exc
    if con.quiet:
        return 0
    import numpy as np
    v = np.asarray(v, dtype=float)
    print(f"wrote {out}: {len(v)} samples over {duration:g} s (dt {dt:g} s), "
          f"mean {v.mean():.4g} m/s, std {v.std():.4g} m/s, TI {v.std() / v.mean():.3g}")
    return 0
