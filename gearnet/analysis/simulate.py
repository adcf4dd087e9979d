"""Time integration: the compiled fixed-step RK4 (production) and scipy's adaptive solvers over
the same compiled right-hand side (reference). The run state lives here, apart from the model."""
from __future__ import annotations

import math
import time as wallclock

import numpy as np

from ..components.base import Connector
from ..kernel import dopri
from ..kernel.rhs import state_derivative
from ..kernel.rk4 import NOT_FINITE, OK, rk4_chunk, rk4_scratch
from ..kernel.rolling import rolling_channels_series
from ..output.declared import check_made
from ..output.results import Results
from ..physics.load_sharing import sharing_channels
from ..run_settings import DEFAULT_RTOL, MAX_STEPS
from . import power_flow

TRANSLATION_LIMIT = 1.0  # m: a gearbox body one metre off its seat has diverged
ROTATION_LIMIT = 1e4  # rad of deviation from the nominal rotation


def divergence_limits(cm, q=None) -> np.ndarray:
    """The |q| beyond which a run has diverged, per DOF (then inf for the velocities): 1 m of
    translation, 1e4 rad of deviation from the nominal rotation. A translation that turns with the
    drivetrain's free rotation (a planet's tangential DOF carries its carrier's r_c theta_c) may also
    go as far as that rotation does: a rotor whose phase wanders from its nominal rotation (above
    rated wind, where no speed controller holds its phase) has not diverged. The free rotations are
    the rigid-body modes of the tangent stiffness at q (the start state)."""
    names = cm.dof_names
    lim = np.array([ROTATION_LIMIT if n.endswith(".theta") else TRANSLATION_LIMIT for n in names])
    theta = np.array([n.endswith(".theta") for n in names])
    if q is not None and theta.any():
        from .static import rigid_body_modes, tangent_stiffness
        try:
            modes = rigid_body_modes(cm.M, tangent_stiffness(cm, np.asarray(q, float)[:len(names)]))
        except (ValueError, np.linalg.LinAlgError):
            modes = np.zeros((len(names), 0))
        for phi in modes.T:
            peak = np.abs(phi[theta]).max()
            if peak > 0:
                lim[~theta] = np.maximum(lim[~theta], TRANSLATION_LIMIT + ROTATION_LIMIT * np.abs(phi[~theta]) / peak)
    return np.concatenate([lim, np.full(len(names), np.inf)])


MAX_OUTPUT_BYTES = 8e9  # the array of output samples of a run held in memory
BLOCK_SAMPLES = 8192  # output samples per block of a streamed run: a few MB, a fraction of a second


class RK4Blocks:
    """Fixed-step RK4 from t0 to t_end as consecutive blocks of output samples, every output_dt (a
    multiple of dt): iterate for (times, Y) blocks of at most `block_samples` rows, the first row
    the start state. Memory is one block, whatever t_end. After the last block `status` is "ok" or
    why the run stopped (the block that ends with the offending sample is the last). While a block
    is held, `recorded` is what the kernel kept of its samples for the post-pass (make_results):
    {"rolling": the rolling bearings' channels (samples, bearings, 6)}, or None.

    progress(fraction, elapsed_s) is called after each stretch of steps."""

    def __init__(self, cm, y0, t_end, dt, output_dt=None, t0=0.0, progress=None, block_samples=BLOCK_SAMPLES):
        check_steps(t_end - t0, dt, output_dt or dt, len(y0), in_memory=False)
        self.cm, self.t0, self.dt, self.progress = cm, float(t0), float(dt), progress
        self.n_steps = int(round((t_end - t0) / dt))
        if self.n_steps < 1:
            raise ValueError("t_end must exceed the start time by at least one step")
        self.decimation = max(1, int(round((output_dt or dt) / dt)))
        self.n_samples = self.n_steps // self.decimation + 1  # the start state and one per output_dt
        self.block_samples = max(2, int(block_samples))
        self.y = np.array(y0, dtype=float)
        self.status = "ok"
        self.recorded = None

    def __iter__(self):
        cm, dt, dec = self.cm, self.dt, self.decimation
        width = len(self.y)
        out = np.empty((min(self.block_samples, self.n_samples), width))
        work, rec = rk4_scratch(cm.kernel, out.shape[0])
        limit = divergence_limits(cm, self.y)
        out[0], count, first, done = self.y, 1, 0, 0  # first: the run's sample index of out[0]
        last_step = (self.n_samples - 1) * dec  # steps past it give no output sample
        stretch = max(dec, min(out.shape[0] * dec, (self.n_steps // 200) // dec * dec))
        start = wallclock.perf_counter()
        while done < last_step:
            steps = min(stretch, (out.shape[0] - count) * dec, last_step - done)
            count, code, bad = rk4_chunk(cm.kernel, self.y, self.t0, dt, steps, dec, done, out, count, limit, work,
                                         rec)
            done += steps
            if code != OK:
                self.status = self._diverged(code, bad, first + count - 1)
                yield self._block(first, count, out, rec)
                return
            if self.progress is not None:
                self.progress(done / self.n_steps, wallclock.perf_counter() - start)
            if count == out.shape[0] and done < last_step:
                yield self._block(first, count, out, rec)
                first, count = first + count, 0
        if self.n_steps > last_step:  # the steps beyond the last output sample, as a run to t_end takes them
            rk4_chunk(cm.kernel, self.y, self.t0, dt, self.n_steps - last_step, self.n_steps + 1, done, out,
                      out.shape[0], limit, work, rec[:0])
            if self.progress is not None:
                self.progress(1.0, wallclock.perf_counter() - start)
        yield self._block(first, count, out, rec)

    def _block(self, first, count, out, rec):
        """(times, Y) of out[:count], and `recorded` for it: the kernel kept the bearings' channels of
        every sample but the last, whose next step is not in the block (computed here, as the
        post-pass would)."""
        times = self._times(first, count)
        self.recorded = None
        if rec.shape[0] and count:
            rec[count - 1] = 0.0
            rolling_channels_series(times[count - 1:], out[count - 1:count], self.cm.kernel, rec[count - 1:count])
            self.recorded = {"rolling": rec[:count]}
        return times, out[:count]

    def _times(self, first, count):
        return self.t0 + np.arange(first, first + count) * self.decimation * self.dt

    def _diverged(self, code, bad, sample):
        return diverged_message(self.cm.dof_names, self.t0 + sample * self.decimation * self.dt, code, bad)


def diverged_message(names, t, code, bad) -> str:
    """The status of a run that stopped at time t: the state entry `bad` (of [q, v]) not finite or
    beyond its limit (divergence_limits), as the kernel's status `code` says."""
    what = "is not finite" if code == NOT_FINITE else "ran away (beyond 1 m or 1e4 rad)"
    return f"diverged at t = {t:.6g} s: {names[bad % len(names)]}{'' if bad < len(names) else ' velocity'} {what}"


TABLEAUS = {"dopri5": dopri.dormand_prince, "tsit5": dopri.tsitouras5}  # the compiled error-controlled methods
ATOL_SCALE = 1e-5  # m and rad: the default atol is rtol times this (the dynamic motion's scale)


def absolute_tolerances(cm, rtol, atol=None) -> np.ndarray:
    """Per state entry: atol (default rtol * ATOL_SCALE) on displacements (m) and rotations (rad)
    alike, and atol * 2 pi f_max on their velocities (the velocity of a motion of amplitude atol at
    the highest mesh frequency, else 1 kHz)."""
    a = rtol * ATOL_SCALE if atol is None else float(atol)
    freqs = np.asarray(cm.kernel.mesh_freq, dtype=float)
    w = 2 * math.pi * (float(freqs.max()) if len(freqs) and freqs.max() > 0 else 1e3)
    n = len(cm.dof_names)
    return np.concatenate([np.full(n, a), np.full(n, a * w)])


class DopriBlocks:
    """The compiled error-controlled loop (gearnet.kernel.dopri; the pair: `method`, "dopri5" for
    Dormand-Prince 5(4), "tsit5" for Tsitouras 5(4), or a `tableau`) from t0 to the last output
    time, as RK4Blocks: (times, Y) blocks of output samples every output_dt (the continuous
    extension of the steps that hold them), the first row the start state; `status` after the last
    block; `stats` (steps, rejected steps, smallest and largest step, steps ended on a stiffness-wave
    breakpoint). rtol relative, atol absolute (absolute_tolerances)."""

    def __init__(self, cm, y0, t_end, output_dt, rtol=DEFAULT_RTOL, atol=None, t0=0.0, progress=None,
                 block_samples=BLOCK_SAMPLES, h_max=None, h0=None, tableau=None, method="dopri5"):
        check_steps(t_end - t0, output_dt, output_dt, len(y0), in_memory=False)
        if not (math.isfinite(rtol) and 1e-14 <= rtol < 1):
            raise ValueError(f"rtol must be in [1e-14, 1), got {rtol!r}")
        if atol is not None and not (math.isfinite(atol) and atol > 0):
            raise ValueError(f"atol must be a positive number, got {atol!r}")
        self.cm, self.t0, self.output_dt, self.progress = cm, float(t0), float(output_dt), progress
        self.n_samples = int(math.floor((t_end - t0) / output_dt + 1e-9)) + 1
        if self.n_samples < 2:
            raise ValueError("t_end must exceed the start time by at least one output interval")
        self.t_stop = self.t0 + (self.n_samples - 1) * self.output_dt
        self.rtol, self.atol = float(rtol), absolute_tolerances(cm, rtol, atol)
        self.h_max = float(h_max) if h_max else self.t_stop - self.t0
        self.h0 = float(h0) if h0 else 0.0  # 0: Hairer's starting step
        if tableau is None and method not in TABLEAUS:
            raise ValueError(f"method must be one of {', '.join(TABLEAUS)}, got {method!r}")
        self.method = method if tableau is None else "tableau"
        self.tableau = tableau or TABLEAUS[method]()
        self.block_samples = max(2, int(block_samples))
        self.y = np.array(y0, dtype=float)
        self.status = "ok"
        self.stats = {"steps": 0, "rejected": 0, "h_min": None, "h_max": None, "breakpoint_steps": 0}

    def __iter__(self):
        cm = self.cm
        width = len(self.y)
        A, b, e, c, P = (np.ascontiguousarray(x, dtype=float) for x in self.tableau)
        out = np.empty((min(self.block_samples, self.n_samples), width))
        work = np.zeros((A.shape[0] + 3, width))
        limit = divergence_limits(cm, self.y)
        state, stats = dopri.start_state(self.t0, self.h0)
        out[0], count, first = self.y, 1, 0
        span = self.t_stop - self.t0
        start = wallclock.perf_counter()
        try:
            while True:
                count, code, bad = dopri.dopri_chunk(
                    cm.kernel, self.y, state, stats, A, b, e, c, P, self.atol, self.rtol, self.t0, self.output_dt,
                    self.n_samples, self.t_stop, self.h_max, out, count, 20000, limit, work)
                if code != OK:
                    self.status = self._diverged(code, bad, first + count - 1, state)
                    yield self._times(first, count), out[:count]
                    return
                if self.progress is not None:
                    self.progress((state[dopri.S_T] - self.t0) / span, wallclock.perf_counter() - start)
                if state[dopri.S_NEXT_OUT] >= self.n_samples and state[dopri.S_PENDING] == 0.0:
                    break
                if count == out.shape[0]:
                    yield self._times(first, count), out
                    first, count = first + count, 0
            yield self._times(first, count), out[:count]
        finally:
            self.stats = pair_stats(stats)

    def _times(self, first, count):
        """The times of output samples first .. first + count - 1 (the last sample at t_stop exactly)."""
        t = self.t0 + np.arange(first, first + count) * self.output_dt
        if first + count == self.n_samples and count:
            t[-1] = self.t_stop
        return t

    def _diverged(self, code, bad, sample, state):
        return pair_diverged(self.cm.dof_names, code, bad, self.t0 + sample * self.output_dt, state[dopri.S_T])


def pair_stats(stats) -> dict:
    """The kernel's stats array of an error-controlled loop as a run's `integrator` record."""
    steps = int(stats[dopri.ST_STEPS])
    return {"steps": steps, "rejected": int(stats[dopri.ST_REJECTED]),
            "h_min": float(stats[dopri.ST_HMIN]) if steps else None,
            "h_max": float(stats[dopri.ST_HMAX]) if steps else None,
            "breakpoint_steps": int(stats[dopri.ST_BREAKPOINTS])}


def pair_diverged(names, code, bad, t_sample, t_now) -> str:
    """The status of an error-controlled run that stopped: at the output sample at t_sample, entry
    `bad` not finite or beyond its limit, or at t_now, the step below the rounding of t."""
    if code == dopri.STEP_TOO_SMALL:
        return f"diverged at t = {t_now:.6g} s: the step size fell below the rounding of t"
    what = "is not finite" if code == NOT_FINITE else "ran away (beyond 1 m or 1e4 rad)"
    return (f"diverged at t = {t_sample:.6g} s: {names[bad % len(names)]}"
            f"{'' if bad < len(names) else ' velocity'} {what}")


def run_dopri(cm, y0, t_end, output_dt, rtol=DEFAULT_RTOL, atol=None, t0=0.0, progress=None, **options):
    """(times, Y, status, stats): DopriBlocks with the whole output in memory."""
    check_steps(t_end - t0, output_dt, output_dt, len(y0))
    blocks = DopriBlocks(cm, y0, t_end, output_dt, rtol, atol, t0, progress, block_samples=int(MAX_OUTPUT_BYTES),
                         **options)
    times, Y = zip(*[(t, Yb.copy()) for t, Yb in blocks])
    return np.concatenate(times), np.concatenate(Y), blocks.status, blocks.stats


def run_rk4(cm, y0, t_end, dt, output_dt=None, t0=0.0, progress=None):
    """(times, Y, status): fixed-step RK4 from t0 to t_end, output every output_dt (a multiple of
    dt), the whole output in memory (RK4Blocks streams it)."""
    check_steps(t_end - t0, dt, output_dt or dt, len(y0))
    blocks = RK4Blocks(cm, y0, t_end, dt, output_dt, t0, progress, block_samples=int(MAX_OUTPUT_BYTES))
    times, Y = zip(*[(t, Yb.copy()) for t, Yb in blocks])
    return np.concatenate(times), np.concatenate(Y), blocks.status


def check_steps(span, dt, output_dt, width, in_memory=True):
    """ValueError, before any work, for a run whose step count, or output held in memory, would not
    fit (dt = 1e-300 s)."""
    for name, value in (("t_end", span), ("dt", dt), ("output_dt", output_dt)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a positive finite time, got {value!r}")
    if span / dt > MAX_STEPS:
        raise ValueError(f"t_end / dt = {span / dt:.3g} steps, over the limit of {MAX_STEPS:.0e}: raise dt")
    samples = span / max(output_dt, dt) + 1
    if in_memory and samples * width * 8 > MAX_OUTPUT_BYTES:
        raise ValueError(f"{samples:.3g} output samples of {width} values need {samples * width * 8 / 1e9:.3g} GB, "
                         f"over the limit of {MAX_OUTPUT_BYTES / 1e9:.0f} GB: raise output_dt")


def run_adaptive(cm, y0, t_end, output_dt, method="DOP853", t0=0.0, rtol=1e-8, atol=None):
    """(times, Y, status) from scipy's solve_ivp over the compiled right-hand side."""
    from scipy.integrate import solve_ivp  # imported when used: start-up (scipy.integrate loads scipy.optimize)
    d = cm.kernel
    n2 = len(y0)
    if atol is None:
        atol = 1e-12
    def fun(t, y):
        dy = np.empty(n2)
        state_derivative(t, y, d, dy)
        return dy
    check_steps(t_end - t0, output_dt, output_dt, n2)
    times = t0 + np.arange(int(math.floor((t_end - t0) / output_dt + 1e-9)) + 1) * output_dt
    sol = solve_ivp(fun, (t0, times[-1]), y0, method=method, t_eval=times, rtol=rtol, atol=atol)
    status = "ok" if sol.success else f"solver stopped: {sol.message}"
    return sol.t, sol.y.T.copy(), status


class AdaptiveBlock:
    """A scipy solve_ivp run (run_adaptive) as one block, for stream_run: its output is held whole."""

    def __init__(self, cm, y0, t_end, output_dt, **options):
        self.args, self.options, self.status = (cm, y0, t_end, output_dt), options, "ok"

    def __iter__(self):
        times, Y, self.status = run_adaptive(*self.args, **self.options)
        yield times, Y


def _rk4_loop(cm, y0, s, progress, block_samples):
    return RK4Blocks(cm, y0, s.t_end, s.dt, s.output_dt, progress=progress, block_samples=block_samples)


def _pair_loop(cm, y0, s, progress, block_samples):
    return DopriBlocks(cm, y0, s.t_end, s.output_dt, rtol=s.rtol, atol=s.atol, progress=progress, method=s.method,
                       block_samples=block_samples)


def _scipy_loop(cm, y0, s, progress, block_samples):
    return AdaptiveBlock(cm, y0, s.t_end, s.output_dt, method=s.method, rtol=s.rtol, atol=s.atol)


# The driver of each kind of method of gearnet.run_settings.METHODS: loop(cm, y0, settings, progress,
# block_samples) -> the run's blocks.
LOOPS = {"rk4": _rk4_loop, "pair": _pair_loop, "scipy": _scipy_loop}


def run_blocks(cm, y0, settings, progress=None, block_samples=BLOCK_SAMPLES):
    """The blocks of a run with resolved settings (gearnet.run_settings.RunSettings)."""
    return LOOPS[settings.entry.loop](cm, y0, settings, progress if settings.entry.streams else None, block_samples)


def make_results(cm, times, Y, status, meta, recorded=None) -> Results:
    """Results of a run's samples (the whole run or one block of it): the states, and the
    post-pass channels of every connector type and planetary stage, sample by sample. `recorded`:
    what the integrator kept of these samples, by kernel block (RK4Blocks.recorded), handed to
    that block's connector type."""
    n = len(cm.dof_names)
    q, v = Y[:, :n], Y[:, n:]
    mesh_names, force, dte = [], np.zeros((len(times), 0)), np.zeros((len(times), 0))
    support, support_dofs, channels = {}, {}, {}
    for name, (B, Kb, Cb) in cm.supports.items():
        qB, vB = q @ B.T, v @ B.T  # the connector's relative motion, once for its force and its channels
        support[name] = -qB @ Kb.T - vB @ Cb.T
        support_dofs[name] = list(cm.support_dofs[name])
        con = cm.linear.get(name)
        if con is not None and (type(con).derived_channels is not Connector.derived_channels
                                or any(s.field == "channels" for s in con.channel_specs())):
            own = con.derived_channels(qB, vB)
            check_made(con.type_name, [con], supports={name: support_dofs[name]}, channels=own)
            channels.update(own)
    for group in cm.groups.values():
        part = group.cls.post_pass(cm, group, times, Y, recorded=(recorded or {}).get(group.cls.kernel_block))
        check_made(group.cls.type_name, group.items, part.meshes[0] if part.meshes else (),
                   {k: v for k, (_, v) in (part.supports or {}).items()}, part.channels or {})
        if part.meshes is not None:
            mesh_names, force, dte = part.meshes
        for name, (values, dofs) in (part.supports or {}).items():
            support[name], support_dofs[name] = values, list(dofs)
        channels.update(part.channels or {})
    channels.update(sharing_channels(cm.sharing, mesh_names, force))  # each stage's K_gamma, sample by sample
    if len(times):  # a shaft's torque in the direction of power flow (a block of no samples needs no static solve)
        support = power_flow.present(cm, support)
    channels.update(load_channels(cm, times, v))
    return Results(time=np.asarray(times), dof_names=list(cm.dof_names), q=q.copy(), v=v.copy(),
                   channels=channels, mesh_names=list(mesh_names), mesh_force=force, mesh_dte=dte,
                   support_force=support, support_dofs=support_dofs, status=status, meta=dict(meta))


def load_channels(cm, times, v) -> dict:
    """Each load's torque at the output times ("loads.<name>", N m: its laws, LoweredLoads.channels)
    and the wind speed ("wind.speed")."""
    index = {name: i for i, name in enumerate(cm.dof_names)}
    return cm.loads.channels(times, lambda body: v[:, index[f"{body}.theta"]])
