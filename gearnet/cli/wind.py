"""`gearnet wind --mean V --class A|B|C --hub-height H --duration T --dt DT --seed S -o CSV`:
a turbulent wind speed series that realises its bin (gearnet.physics.wind_realisation)."""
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
    s.add_argument("--order", type=int, default=None, metavar="P", help="AR order of --model ar (default: automatic)")
    s.add_argument("--model", choices=("kaimal", "ar"), default="kaimal",
                   help="kaimal: spectral synthesis (IEC / TurbSim practice, default); "
                        "ar: the AR process of Ren et al. (2015)")
    s.add_argument("--window-start", default="0 s", metavar="T0",
                   help="start of the analysed window, where the mean is exactly --mean (default 0 s)")
    s.add_argument("--window-end", default=None, metavar="T1", help="end of the analysed window (default: --duration)")
    s.add_argument("-o", "--output", required=True, metavar="PATH", help="CSV to write")
    s.set_defaults(func=run)


OPTION_OF_KEY = {"mean": "--mean", "class": "--class", "intensity": "--intensity", "hub_height": "--hub-height",
                 "duration": "--duration", "dt": "--dt", "seed": "--seed", "order": "--order", "model": "--model",
                 "window_start": "--window-start", "window_end": "--window-end"}


def run(args):
    mean = positive(args.mean, "speed", "--mean")
    intensity = None if args.intensity is None else positive(args.intensity, "dimensionless", "--intensity")
    hub = positive(args.hub_height, "length", "--hub-height")
    duration = positive(args.duration, "time", "--duration")
    dt = positive(args.dt, "time", "--dt")
    if dt > duration:
        raise UsageError(f"--dt ({dt:g} s) must not exceed --duration ({duration:g} s)")
    w0 = si(args.window_start, "time", "--window-start")
    w1 = duration if args.window_end is None else positive(args.window_end, "time", "--window-end")
    out = Path(args.output)
    check_target(out, "-o")  # the folder takes a file (OutputError, exit 2), before any work
    try:
        from ..physics import wind_realisation as wind
    except ImportError as exc:
        raise UsageError(f"wind generation is not available in this build ({exc})") from None
    from .stages import console_of
    con = console_of(args)
    try:
        with con.stage("generate wind", shown=False):
            t, v = wind.realise_wind(mean, duration, dt, turbulence_class=args.turbulence_class, intensity=intensity,
                                     hub_height=hub, order=args.order, seed=args.seed, model=args.model,
                                     window=(w0, w1))
    except wind.WindError as exc:
        raise UsageError(f"{OPTION_OF_KEY.get(exc.key, exc.key)}: {exc.message}") from None
    from ..input.series import write_wind_csv
    try:
        write_wind_csv(out, t, v)
    except OSError as exc:  # a full disk: one line naming the option and path
        raise output_error(out, exc, "-o") from exc
    if con.quiet:
        return 0
    mean_w = wind.time_average(t, v, w0, w1)
    print(f"wrote {out}: {len(v)} samples over {duration:g} s (dt {dt:g} s, {args.model}), "
          f"mean {mean_w:.6g} m/s over {w0:g} - {w1:g} s, std {v.std():.4g} m/s, TI {v.std() / mean_w:.3g}")
    return 0
