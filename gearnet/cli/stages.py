"""The stages that `run` and `report` share, each shown on the console (gearnet.cli.console):
load, static solve, compile, step check, integrate (and write, as the run streams), close the outputs.

Compiling on first use is announced (COMPILE_MESSAGE) when numba starts to compile, whatever the
command (the load compiles the tables' helpers, the first run the
right-hand side and the RK4 loop): `announce_compiles` listens to numba's "numba:compile" event,
which numba raises only on a cache miss, after it has looked up its own index (the signature,
the source file's stamp, the CPU). That is more robust than guessing from the cache files
(their names and index format are numba's, gearnet.kernel drops stale ones, and a read-only
install caches in a user folder instead); numba has it from 0.53 on (gearnet needs 0.59). A warm
start (cached kernels) stays silent: what is printed follows what numba does, not the time it took.
"""
from __future__ import annotations

import os
import time
from contextlib import contextmanager

from .console import Console, seconds

# Measured: the CPU seconds of each numba compile of a cold `gearnet run
# assemblies/ren2015_wind_turbine.yaml` (rk4, NUMBA_CACHE_DIR empty) on a 2-core AMD EPYC machine at
# a load average of 4.5 (numba 0.68, 2026-12-24): forces 21.1 (at the load's static solve),
# rolling_channels_series 9.6, rk4_chunk 8.0, mesh_channels_series 4.6, the rainflow counting 0.7,
# the rest 0.6: 44.6 s of one core (its wall time 2.2 times that on the busy machine). A dopri5 run
# compiles dopri_chunk instead of rk4_chunk (about 14 s). `gearnet warmup` prints each kernel's
# time where it runs. A run compiles the post-pass kernels in a second process beside its loop
# (gearnet.cli.compile_helper): measured on a quiet 2-core machine (2026-12-24, the same run),
# the load with its static solve 25.7 s and the loop 7.8 s of wall time, 33.5 s in all (53.2 s
# without the helper). The message states the figures; it never depends on this machine's speed.
COMPILE_SECONDS = 45
COMPILE_WALL_SECONDS = 35
COMPILE_MESSAGE = (f"compiling kernels, first run only: about {COMPILE_SECONDS} s of CPU, {COMPILE_WALL_SECONDS} s "
                   "on two free cores (longer on a busy machine; `gearnet warmup` compiles them ahead)")


def console_of(args) -> Console:
    """The command's console (set by gearnet.cli.main), or a default one."""
    con = getattr(args, "console", None)
    return con if con is not None else Console()


def load(con: Console, path, shown=True, overrides=None, runs=False):
    """The model at `path`. `runs`: the command goes on to run it, so a first compile also starts
    the helper that compiles the post-pass kernels beside it (gearnet.cli.compile_helper)."""
    from .common import load_model
    if runs:
        con.compile_helper = (path, tuple(overrides or ()))
    with con.stage("load", shown=shown) as st:
        model = load_model(path, overrides)
        st.update(note=f"{model.name}, {model.n_dofs} DOFs")
    for warning in model.spec.warnings:  # file:line: key: warning: ... (shown under --quiet too)
        con.line(str(warning))
    con.detail(f"model file: {model.spec.file}")
    return model


def static_solve(con: Console, model):
    with con.stage("static solve") as st:
        result = model.static()
        imbalance = getattr(result, "load_imbalance", 0.0)
        if con.verbose or imbalance > 1e-3:
            st.update(note=f"load imbalance {imbalance:.2g}")
    return result


@contextmanager
def announce_compiles(con: Console):
    """While inside: the first numba compile prints COMPILE_MESSAGE (once). Sets con.compile_events."""
    from numba.core import event

    class Announce(event.Listener):
        said = False

        def on_start(self, ev):
            if not self.said:
                self.said = True
                con.info(COMPILE_MESSAGE)
                helper = getattr(con, "compile_helper", None)
                if helper is not None:
                    from . import compile_helper
                    compile_helper.start(*helper)

        def on_end(self, ev):
            pass

    con.compile_events = True
    listener = Announce()
    event.register("numba:compile", listener)
    try:
        yield
    finally:
        event.unregister("numba:compile", listener)


def compile_kernels(con: Console, model, method=None) -> float:
    """Warm the compiled kernels up (compile, or load numba's cache) with a 10-sample run of the
    compiled loop that runs `method` (None: of each loop), whatever the run's own settings (its
    length or step); seconds."""
    from ..run_settings import resolve_run_settings, warm_up_runs
    from . import compile_helper
    start = time.perf_counter()
    with con.stage("compile", shown=False):
        compile_helper.wait()  # a first run's post-pass kernels, compiled beside the load's
        for warm, given in warm_up_runs(method).items():
            model.simulate(settings=resolve_run_settings(None, {**given, "method": warm}))
    took = time.perf_counter() - start
    where = os.environ.get("NUMBA_CACHE_DIR") or "gearnet/kernel/__pycache__"
    con.detail(f"kernels ready in {seconds(took)} (compiled by numba on first use, then cached in {where})")
    return took


def _two_stages(con: Console, first: str, second: str, call, note):
    """call(progress) shown as stage `first` with its fraction, then as stage `second` once the
    fraction reaches 1; the stage shown last gets note(result). (result, the first stage's seconds)."""
    stage = con.stage(first).__enter__()
    current = [stage]

    def progress(fraction, elapsed):
        stage.update(fraction)
        if fraction >= 1 and current[0] is stage:
            stage.__exit__(None, None, None)
            current[0] = con.stage(second).__enter__()

    try:
        result = call(progress)
    except BaseException as exc:
        current[0].__exit__(type(exc), exc, exc.__traceback__)
        raise
    current[0].update(note=note(result))
    current[0].__exit__(None, None, None)
    return result, stage.elapsed


def _simulated(simulated, status) -> str:
    return f"{simulated:.6g} s simulated" + ("" if status == "ok" else ", stopped early")


def simulate(con: Console, model, settings):
    """model.simulate in two stages: integrate (with its fraction), then the post-pass channels."""
    def call(progress):
        return model.simulate(settings=settings, progress=progress)

    def note(r):
        return _simulated(float(r.time[-1] - r.time[0]) if len(r.time) else 0.0, r.status)

    return _two_stages(con, "integrate", "post-pass", call, note)


def stream(con: Console, model, settings, sinks, channels):
    """model.stream into the sinks in two stages: "integrate" (integration, post-pass and writing,
    block by block, with its fraction), then "write ..." (the sinks' close: a recording's spectra
    and blueprint, a file's move into place)."""
    suffix = sinks[0].path.suffix.lower() if sinks and sinks[0].path is not None else ""

    def call(progress):
        return model.stream(settings.t_end, sinks, channels=channels, progress=progress, settings=settings)

    def note(summary):
        text = _simulated(summary.simulated, summary.status)
        return text + "".join(f", {path}" for path in summary.closed) if con.verbose else text

    return _two_stages(con, "integrate", "write recording" if suffix == ".rrd" else f"write {suffix.lstrip('.')}",
                       call, note)
