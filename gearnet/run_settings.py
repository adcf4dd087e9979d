"""Run settings: the registry of integrator methods and the one resolver of a run's settings
(t_end, dt, output_dt, method, rtol, atol), used by `gearnet run`, `gearnet report`, Model.simulate
/ stream and the sweeps alike. Light at import (no numpy): the command line builds its options here.

Precedence: the caller's overrides (command-line options, keyword arguments, a sweep case's `run:`),
then the assembly's `run:` section, then the defaults below. A setting the chosen method does not
take (dt with an error-controlled method; rtol or atol with rk4) is refused when it is given where
the method is chosen or above; given only below (the file's dt, the method switched by an option)
it is not used, and RunSettings.notes says so. Never silently ignored.

Physical ranges (each with its reason):
- t_end in (0, 1e5] s: a day of simulated time is beyond any run of this model;
- dt in [1e-9, 0.1] s: below 1e-9 s t + dt rounds (t in s, 16 digits) over a long run; above
  0.1 s no gear mesh period is resolved;
- output_dt in [1e-9, 100] s, and t_end / output_dt >= 1: a run writes its start and at least
  one more sample (the default 1e-4 s, for rk4 the nearest whole number of steps dt, at least one);
- rtol in [1e-12, 1e-2]: below 1e-12 the error estimate is rounding (a step's error near 1e-16
  per step, scipy refuses under 100 eps); above 1 % the results are not fit to compare (the rk4
  step check warns from 1 %);
- atol in [1e-20, 1e-7] m (and rad): above rtol_max * ATOL_SCALE (1e-2 * 10 um) the absolute part
  would loosen the control on the vibration's own scale (tens of um) past 1 %; below 1e-20 m no
  displacement means anything and the error norm's (error / atol)^2 nears overflow at a zero state
  (atol 1e-320 divided by zero); a scipy reference run takes 1e-16;
- t_end / dt (rk4) and t_end / output_dt at most MAX_STEPS, checked before any work.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

MAX_STEPS = 1e12  # steps (or output samples) of one run
DEFAULT_METHOD = "dopri5"  # cheaper than rk4 at 0.1 % (benchmarks/bench_accuracy.py, docs/performance.md)
DEFAULT_RTOL = 1e-5  # the compiled pairs: about 0.04 % worst relative RMS error over 0.2 s of the gearbox
SCIPY_RTOL, SCIPY_ATOL = 1e-8, 1e-12  # scipy's solve_ivp reference runs
DEFAULTS = {"t_end": 1.0, "dt": 1e-5, "output_dt": 1e-4}  # s
RANGES = {  # (lowest, highest, unit) of every number
    "t_end": (0.0, 1e5, "s"), "dt": (1e-9, 0.1, "s"), "output_dt": (1e-9, 100.0, "s"),
    "rtol": (1e-12, 1e-2, ""), "atol": (1e-20, 1e-7, "m"),
}
WARM_UP = {"rk4": dict(t_end=1e-4, dt=1e-5, output_dt=1e-5), "dopri5": dict(t_end=1e-4, output_dt=1e-5)}  # s: a
# 10-sample run of each compiled loop, which compiles its kernels (or loads numba's cache)
KEYS = ("t_end", "dt", "output_dt", "method", "rtol", "atol")


@dataclass(frozen=True)
class Method:
    """One integrator. Its `loop` names the driver that runs it (gearnet.analysis.simulate.LOOPS:
    an iterable of (times, Y) blocks with a `status`, gearnet.analysis.stream), so that this
    registry stays light and below the analysis that imports the compiled kernels."""

    name: str
    summary: str
    adaptive: bool  # error-controlled: chooses its own steps from rtol and atol, takes no dt
    streams: bool  # gearnet's compiled loop: blocks as it goes, reports progress (else held whole)
    default_rtol: float | None
    default_atol: float | None  # None: the loop's own (rtol * ATOL_SCALE, velocities scaled)
    loop: str  # "rk4", "pair" (a compiled embedded pair) or "scipy" (solve_ivp)

    @property
    def takes_dt(self) -> bool:
        return not self.adaptive


METHODS = {m.name: m for m in (
    Method("dopri5", "compiled error-controlled Dormand-Prince 5(4), steps ending on the mesh waves' switches",
           True, True, DEFAULT_RTOL, None, "pair"),
    Method("tsit5", "the same loop with the Tsitouras 5(4) pair", True, True, DEFAULT_RTOL, None, "pair"),
    Method("rk4", "compiled fixed-step classical Runge-Kutta, step dt", False, True, None, None, "rk4"),
    *(Method(name, f"scipy solve_ivp {name} over the compiled right-hand side (a reference; output held whole)",
             True, False, SCIPY_RTOL, SCIPY_ATOL, "scipy") for name in ("DOP853", "Radau", "RK45", "LSODA")),
)}


FIXED_STEP = next(m.name for m in METHODS.values() if m.takes_dt)  # the method a message offers for a step dt
# The methods whose loop has a batched twin (gearnet.analysis.simulate_batch): cases of one structure
# integrated together, one step size for every lane (a sweep's --batch).
BATCHED_METHODS = tuple(m.name for m in METHODS.values() if m.loop in ("rk4", "pair"))


def warm_up_runs(method: str | None = None) -> dict:
    """{method: WARM_UP settings} of the warm-up runs that compile the loop which runs `method` (the
    pair's loop serves dopri5 and tsit5 alike; a scipy method has none): a run compiles only what
    it uses. None: every compiled loop."""
    if method is None:
        return dict(WARM_UP)
    loop = METHODS[method].loop
    return {name: given for name, given in WARM_UP.items() if METHODS[name].loop == loop}


class RunSettingsError(ValueError):
    """A run setting out of range or not taken by the method, named by its option or argument."""


@dataclass(frozen=True)
class RunSettings:
    t_end: float
    dt: float | None  # None: the method chooses its steps
    output_dt: float
    method: str
    rtol: float | None  # None with rk4
    atol: float | None  # None: the method's default
    # key -> where its value came from ("--dt", "a.yaml:3: run.dt", "default")
    sources: dict = field(default_factory=dict)
    notes: tuple = ()  # settings given but not used (a file's dt when an option chose an adaptive method)

    @property
    def entry(self) -> Method:
        return METHODS[self.method]

    def as_dict(self) -> dict:
        """t_end, dt, output_dt, method (and rtol, atol for an adaptive method): plain data."""
        out = {"t_end": self.t_end, "dt": self.dt, "output_dt": self.output_dt, "method": self.method}
        if self.entry.adaptive:
            out.update(rtol=self.rtol, atol=self.atol)
        return out


class _Layer:
    """One source of settings: values, and how to name (or locate) each in a message."""

    def __init__(self, rank, values, where=None, labels=None, default_label="{}="):
        self.rank = rank
        self.values = {k: v for k, v in (values or {}).items() if k in KEYS and v is not None}
        self.where, self.labels, self.default_label = where or {}, labels or {}, default_label

    def name(self, key):
        return self.labels.get(key, self.default_label.format(key))

    def label(self, key):
        """The name with where it is written: "a.yaml:12: run.dt", "--dt"."""
        if key in self.where:
            file, line, name = self.where[key]
            return f"{file}:{line}: {name}"
        return self.name(key)

    def error(self, key, message):
        if key in self.where:
            from .errors import SpecError
            return SpecError(message, *self.where[key])
        return RunSettingsError(f"{self.label(key)}: {message}")


_DEFAULT = _Layer(9, {**DEFAULTS, "method": DEFAULT_METHOD}, labels={}, default_label="default {}")


def resolve_run_settings(file_run=None, overrides=None, *, file_where=None, labels=None,
                         override_where=None) -> RunSettings:
    """The settings of one run. file_run: the assembly's `run:` values (SI; None: not given),
    file_where: {key: (file, line, key)} of them; overrides: {key: value} (SI; None: not given),
    named in messages by labels ({"dt": "--dt"}, else "dt=") or located by override_where.
    SpecError for a located value, else RunSettingsError (a ValueError), one line naming it."""
    layers = [_Layer(0, overrides, override_where, labels), _Layer(1, file_run, file_where, default_label="run.{}"),
              _DEFAULT]

    def pick(key):
        return next(((lay.values[key], lay) for lay in layers if key in lay.values), (None, None))

    chosen = {k: pick(k) for k in KEYS}
    method, m_layer = chosen["method"]
    if method not in METHODS:
        raise m_layer.error("method", f"{method!r} is not one of {', '.join(METHODS)}")
    entry = METHODS[method]
    for key in ("t_end", "dt", "output_dt", "rtol", "atol"):
        value, lay = chosen[key]
        if lay is not None and lay is not _DEFAULT:
            chosen[key] = (_in_range(key, value, lay), lay)
    notes = []
    unused = ("dt",) if entry.adaptive else ("rtol", "atol")
    for key in unused:
        value, lay = chosen[key]
        if lay is None or lay is _DEFAULT:
            continue
        if lay.rank <= m_layer.rank:
            raise lay.error(key, _not_taken(key, method, lay, m_layer))
        notes.append(f"{lay.label(key)} ({value:g}) not used: {m_layer.name('method')} {method} "
                     f"{'chooses its own steps' if key == 'dt' else 'takes a fixed step dt'}")
        chosen[key] = (None, None)
    t_end, dt, output_dt = (chosen[k][0] for k in ("t_end", "dt", "output_dt"))
    rtol, atol = chosen["rtol"][0], chosen["atol"][0]
    if entry.adaptive:
        rtol = entry.default_rtol if rtol is None else rtol
        atol = entry.default_atol if atol is None else atol
        dt = None
    else:
        rtol = atol = None
        if chosen["output_dt"][1] is _DEFAULT:  # the default interval, as a whole number of steps
            output_dt = dt * max(1, round(output_dt / dt))

    def blame(*keys):  # the value given with the highest precedence
        return min(((chosen[k][1] or _DEFAULT).rank, i, k) for i, k in enumerate(keys))[2]

    def fail(message, *keys):
        key = blame(*keys)
        raise (chosen[key][1] or _DEFAULT).error(key, message)

    if t_end < output_dt * (1 - 1e-9):
        fail(f"t_end ({t_end:g} s) is shorter than one output_dt ({output_dt:g} s): the run would write its start "
             f"alone; a run writes at least 2 samples", "t_end", "output_dt")
    if t_end / output_dt > MAX_STEPS:
        fail(f"t_end / output_dt = {t_end / output_dt:.3g} samples, over the limit of {MAX_STEPS:.0e}",
             "output_dt", "t_end")
    if dt is not None:
        if t_end / dt > MAX_STEPS:
            fail(f"t_end / dt = {t_end / dt:.3g} steps, over the limit of {MAX_STEPS:.0e}: raise dt", "dt", "t_end")
        ratio = output_dt / dt
        if output_dt < dt * (1 - 1e-9) or abs(ratio - round(ratio)) > 1e-6 * ratio:
            fail(f"output_dt ({output_dt:g} s) must be a multiple of dt ({dt:g} s) for {method}", "output_dt",
                 "dt")
    sources = {k: "default" if chosen[k][1] in (None, _DEFAULT) else chosen[k][1].label(k) for k in KEYS}
    return RunSettings(float(t_end), None if dt is None else float(dt), float(output_dt), method, rtol, atol,
                       sources, tuple(notes))


def _in_range(key, value, lay):
    lo, hi, unit = RANGES[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise lay.error(key, f"{value!r} is not a number")
    value = float(value)
    if not math.isfinite(value) or value < lo or value > hi or (lo == 0 and value <= 0):
        low = "> 0" if lo == 0 else f">= {lo:g}"
        raise lay.error(key, f"{value:g}{' ' + unit if unit else ''} is out of range: must be {low} and <= {hi:g}"
                             f"{' ' + unit if unit else ''}")
    return value


def _not_taken(key, method, lay, m_layer) -> str:
    """Why `key` is refused with `method`, naming the settings to use in `lay`'s own terms."""
    via = " (the default method)" if m_layer is _DEFAULT else ""
    if key == "dt":
        return (f"{method}{via} chooses its own steps and takes no dt: set its accuracy with "
                f"{lay.name('rtol')}/{lay.name('atol')}, or a fixed step with {_choose(lay, FIXED_STEP)}")
    return f"{method} takes a fixed step dt, not {key}: give dt, or choose {_choose(lay, DEFAULT_METHOD)}"


def _choose(lay, method) -> str:
    """How `lay` chooses a method: "--method rk4", "run.method: rk4", 'method="rk4"'."""
    if "method" in lay.labels:
        return f"{lay.labels['method']} {method}"
    if lay.rank == 1 or lay.where:
        return f"run.method: {method}"
    return f'method="{method}"'
