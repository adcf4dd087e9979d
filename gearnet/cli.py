"""Command line: `gearnet info|modes|run|report|wind`.

Imports stay light at module level (argparse, json, math, sys): the model, numpy and the unit
registry are imported inside the commands so that `gearnet --help` does not pay for them.

Exit codes: 0 ok, 1 a run that diverged or stopped early (its results are still saved),
2 a problem with the input (spec errors, missing file, bad unit or option), 130 interrupted.
"""
from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

from .report.text import table

METHODS = ("rk4", "DOP853", "Radau", "RK45", "LSODA")
RESULT_SUFFIXES = (".rrd", ".npz")


class UsageError(Exception):
    """A bad command-line value: reported on one line, exit 2."""


# --- helpers -----------------------------------------------------------------------------------

def _si(value, quantity, option):
    """A command-line number with an optional unit, in SI; UsageError naming the option."""
    from .input.units import UnitError, to_si
    try:
        return to_si(value, quantity)
    except UnitError as exc:
        raise UsageError(f"{option}: {exc}") from None


def _positive(value, quantity, option):
    v = _si(value, quantity, option)
    if not v > 0:
        raise UsageError(f"{option}: must be positive, got {value!r}")
    return v


def _load(path):
    from . import model
    return model.load(path)


def _clean(x, scale):
    """0 for values that are round-off next to `scale` (a fixed member's -4e-14 rad/s)."""
    return 0.0 if abs(x) <= 1e-9 * max(scale, 1e-300) else x


def _g(x, digits=6):
    return f"{x:.{digits}g}"


def _progress_bar(stream):
    """A progress(fraction, elapsed_s) callback drawing one self-overwriting line on `stream`."""
    width = 30

    def progress(fraction, elapsed):
        fraction = min(max(fraction, 0.0), 1.0)
        filled = int(round(width * fraction))
        eta = elapsed * (1 - fraction) / fraction if fraction > 0 else float("nan")
        eta_txt = f"{eta:6.1f} s left" if math.isfinite(eta) else ""
        stream.write(f"\r[{'#' * filled}{'.' * (width - filled)}] {100 * fraction:5.1f}%  "
                     f"{elapsed:6.1f} s  {eta_txt:<14}")
        stream.flush()

    return progress


# --- info ----------------------------------------------------------------------------------------

def _speeds(m):
    scale = max((abs(w) for w in m.speeds.values()), default=0.0)
    return {b: _clean(w, scale) for b, w in m.speeds.items()}


def _info_data(m, path):
    speeds = _speeds(m)
    cm = m.compiled
    bodies = m.spec.bodies
    dofs = []
    for name in m.dof_names:
        body, d = name.rsplit(".", 1)
        i = len(dofs)
        dofs.append({"index": i, "name": name, "body": body, "type": d,
                     "mass" if d != "theta" else "inertia": float(cm.M[i, i]),
                     "frame": bodies[body].frame or "inertial"})
    cf = m.characteristic_frequencies()
    return {
        "model": m.name,
        "file": str(path),
        "description": m.spec.description,
        "n_dofs": m.n_dofs,
        "dofs": list(m.dof_names),
        "dof_table": dofs,
        "input_speed": (None if m.spec.input_speed is None else
                        {"body": m.spec.input_speed[0], "rpm": m.spec.input_speed[1] * 60 / (2 * math.pi)}),
        "speeds_rpm": {b: w * 60 / (2 * math.pi) for b, w in speeds.items()},
        "speeds_hz": {b: w / (2 * math.pi) for b, w in speeds.items()},
        "meshes": {n: {"frequency_hz": float(f)} for n, f in zip(cm.meshes.names, cm.meshes.freq)},
        "loads_nm": {n: float(t) for n, t in cm.torques.items()},
        "characteristic_frequencies": cf,
    }


def cmd_info(args):
    m = _load(args.file)
    data = _info_data(m, args.file)
    if args.json:
        print(json.dumps(data, indent=2))
        return 0
    out = [f"{data['model']}  ({args.file})"]
    if data["description"]:
        out.append(data["description"])
    out += ["", f"Degrees of freedom: {data['n_dofs']}"]
    rows = []
    for d in data["dof_table"]:
        if d["type"] == "theta":
            value, unit = d["inertia"], "kg m^2"
        else:
            value, unit = d["mass"], "kg"
        rows.append([d["index"], d["name"], _g(value), unit, d["frame"]])
    out.append(table(["#", "DOF", "mass/inertia", "unit", "frame"], rows, "rlrll"))

    out.append("")
    if data["input_speed"] is None:
        out.append("Nominal speeds: at rest (no input speed given)")
    else:
        sp = data["input_speed"]
        out.append(f"Nominal speeds (input: {sp['body']} at {_g(sp['rpm'])} rpm)")
        rows = [[b, f"{data['speeds_rpm'][b]:.4f}", f"{data['speeds_hz'][b]:.4f}"] for b in data["speeds_rpm"]]
        out.append(table(["body", "rpm", "Hz"], rows))

    out.append("")
    if data["meshes"]:
        out.append("Mesh frequencies")
        rows, no_teeth = [], False
        for n, v in data["meshes"].items():
            gear = m.spec.bodies[m.spec.connectors[n].gear_i]
            if data["input_speed"] is not None and not getattr(gear, "teeth", 0):
                rows.append([n, "n/a *"])
                no_teeth = True
            else:
                rows.append([n, f"{v['frequency_hz']:.4f}"])
        out.append(table(["mesh", "Hz"], rows))
        if data["input_speed"] is None:
            out.append("(0 Hz at rest)")
        if no_teeth:
            out.append("* tooth count not given (base_radius only): no mesh frequency")
    else:
        out.append("Mesh frequencies: no meshes")

    out.append("")
    if data["loads_nm"]:
        out.append("Loads")
        rows = [[n, m.spec.loads[n].body, _g(t)] for n, t in data["loads_nm"].items()]
        out.append(table(["load", "body", "N m"], rows, "llr"))
    else:
        out.append("Loads: none")
    print("\n".join(out))
    return 0


# --- modes ---------------------------------------------------------------------------------------

def cmd_modes(args):
    if args.count is not None and args.count < 1:
        raise UsageError("--count: must be at least 1")
    m = _load(args.file)
    modes = m.modes()
    data = modes.to_json()
    data = {"model": m.name, **data}
    if args.count is not None:
        data["modes"] = data["modes"][:args.count]
    if args.json:
        print(json.dumps(data, indent=2))
        return 0
    rows = []
    for mode in data["modes"]:
        e = mode["energy_by_dof_type"]
        dom = mode["dominant_body"]
        rows.append([mode["index"], f"{mode['frequency_hz']:.2f}", dom,
                     f"{100 * mode['energy_by_body'][dom]:.0f}",
                     *(f"{100 * e[k]:.1f}" for k in ("x", "y", "z", "theta"))])
    total = len(modes.frequency_hz)
    shown = len(rows)
    print(f"{m.name}: {shown} of {total} modes (linearised at the static operating point)")
    print(table(["#", "f (Hz)", "dominant body", "body %", "x %", "y %", "z %", "theta %"], rows,
                 "rrlrrrrr"))
    return 0


# --- run -----------------------------------------------------------------------------------------

def cmd_run(args):
    out = Path(args.output) if args.output else Path.cwd() / (Path(args.file).stem + ".rrd")
    if out.suffix.lower() not in RESULT_SUFFIXES:
        raise UsageError(f"-o {out}: unsupported results format {out.suffix or '(no suffix)'!r}; "
                         f"use {' or '.join(RESULT_SUFFIXES)}")
    if not out.parent.is_dir():
        raise UsageError(f"-o {out}: folder {out.parent} does not exist")
    m = _load(args.file)
    defaults = m.spec.run  # the assembly's `run:` section, SI
    t_end = _positive(args.t_end, "time", "--t-end") if args.t_end else defaults["t_end"]
    dt = _positive(args.dt, "time", "--dt") if args.dt else defaults["dt"]
    output_dt = _positive(args.output_dt, "time", "--output-dt") if args.output_dt else defaults["output_dt"]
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

    m = _load(args.file)
    progress = _progress_bar(sys.stderr) if (args.method == "rk4" and sys.stderr.isatty()) else None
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
    if out.suffix.lower() == ".rrd":
        from .sinks.rerun_sink import write_recording
        write_recording(m, res, out)
    else:
        res.save(out)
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


def cmd_report(args):
    from .report import main_report
    t_end = _positive(args.t_end, "time", "--t-end") if args.t_end else None
    print(main_report(args.file, results_path=args.results, t_end=t_end))
    return 0


# --- wind ----------------------------------------------------------------------------------------

def cmd_wind(args):
    mean = _positive(args.mean, "speed", "--mean")
    intensity = None if args.intensity is None else _si(args.intensity, "dimensionless", "--intensity")
    if intensity is not None and not intensity >= 0:
        raise UsageError(f"--intensity: must not be negative, got {args.intensity!r}")
    hub = _positive(args.hub_height, "length", "--hub-height")
    duration = _positive(args.duration, "time", "--duration")
    dt = _positive(args.dt, "time", "--dt")
    if dt > duration:
        raise UsageError(f"--dt ({dt:g} s) must not exceed --duration ({duration:g} s)")
    out = Path(args.output)
    if not out.parent.is_dir():
        raise UsageError(f"-o {out}: folder {out.parent} does not exist")
    try:
        from .physics import wind
    except ImportError as exc:
        raise UsageError(f"wind generation is not available in this build ({exc})") from None
    t, v = wind.generate_wind(mean, duration, dt, turbulence_class=args.turbulence_class, intensity=intensity,
                              hub_height=hub, order=args.order, seed=args.seed)
    from .input.series import write_wind_csv
    write_wind_csv(out, t, v)
    import numpy as np
    v = np.asarray(v, dtype=float)
    print(f"wrote {out}: {len(v)} samples over {duration:g} s (dt {dt:g} s), "
          f"mean {v.mean():.4g} m/s, std {v.std():.4g} m/s, TI {v.std() / v.mean():.3g}")
    return 0


# --- entry point ---------------------------------------------------------------------------------

def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="gearnet", description="Vibration dynamics of geared drivetrains.")
    p.add_argument("--debug", action="store_true", help="show the full traceback on errors")
    sub = p.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True

    s = sub.add_parser("info", help="DOFs, nominal speeds, mesh frequencies and loads of a model")
    s.add_argument("file", help="drivetrain YAML")
    s.add_argument("--json", action="store_true", help="print one JSON object")
    s.set_defaults(func=cmd_info)

    s = sub.add_parser("modes", help="natural frequencies and modal energy")
    s.add_argument("file", help="drivetrain YAML")
    s.add_argument("--json", action="store_true", help="print one JSON object")
    s.add_argument("--count", type=int, default=None, metavar="N", help="show the first N modes")
    s.set_defaults(func=cmd_modes)

    s = sub.add_parser("run", help="simulate from the static equilibrium and save the results")
    s.add_argument("file", help="drivetrain YAML")
    s.add_argument("--t-end", default=None, metavar="T",
                   help="end time (default: the assembly's run.t_end, else 1 s; units allowed: '50 ms')")
    s.add_argument("--dt", default=None, metavar="DT", help="rk4 step (default: run.dt, else 1e-5 s)")
    s.add_argument("--output-dt", default=None, metavar="DT",
                   help="output interval (default: run.output_dt, else 1e-4 s; a multiple of --dt for rk4)")
    s.add_argument("--method", choices=METHODS, default="rk4",
                   help="rk4 (compiled fixed step) or a scipy solve_ivp method")
    s.add_argument("-o", "--output", default=None, metavar="PATH",
                   help="results file: .rrd (Rerun recording, the default <yaml stem>.rrd in the current folder) or .npz")
    s.set_defaults(func=cmd_run)

    s = sub.add_parser("report", help="compare a model's run with its published reference values and findings")
    s.add_argument("file", help="drivetrain YAML with a `reference:` section")
    s.add_argument("--results", default=None, metavar="NPZ", help="use saved results instead of simulating")
    s.add_argument("--t-end", default=None, metavar="T", help="simulated time (default: the assembly's run.t_end)")
    s.set_defaults(func=cmd_report)

    s = sub.add_parser("wind", help="turbulent wind speed time series to CSV")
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
    s.set_defaults(func=cmd_wind)
    return p


def main(argv=None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, or argparse's own usage error (exit 2)
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    from .errors import SpecError, SpecErrors
    prog = f"gearnet {args.command}"
    try:
        return args.func(args)
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130
    except (SpecError, SpecErrors) as exc:
        if args.debug:
            raise
        print(str(exc), file=sys.stderr)
        return 2
    except UsageError as exc:
        if args.debug:
            raise
        print(f"{prog}: error: {exc}", file=sys.stderr)
        return 2
    except (OSError, ValueError) as exc:
        # A file that cannot be read or written, or a model the analyses reject (unstable, ...).
        if args.debug:
            raise
        where = f"{args.file}: " if getattr(args, "file", None) else ""
        print(f"{prog}: error: {where}{exc}".replace("\n", " "), file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
