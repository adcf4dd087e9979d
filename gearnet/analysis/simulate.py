"""Time integration: the compiled fixed-step RK4 (production) and scipy's adaptive solvers over
the same compiled right-hand side (reference). The run state lives here, apart from the model."""
from __future__ import annotations

import math
import time as wallclock

import numpy as np
from scipy.integrate import solve_ivp

from ..kernel.laws import apart_fraction
from ..kernel.rhs import state_derivative
from ..kernel.rk4 import NOT_FINITE, OK, rk4_chunk
from ..results import Results

TRANSLATION_LIMIT = 1.0  # m: a gearbox body one metre off its seat has diverged
ROTATION_LIMIT = 1e4  # rad of deviation from the nominal rotation


def divergence_limits(dof_names) -> np.ndarray:
    lim = [ROTATION_LIMIT if n.endswith(".theta") else TRANSLATION_LIMIT for n in dof_names]
    return np.array(lim + [np.inf] * len(lim))


MAX_STEPS = 1e12  # steps of one run
MAX_OUTPUT_BYTES = 8e9  # the array of output samples


def run_rk4(cm, y0, t_end, dt, output_dt=None, t0=0.0, progress=None):
    """(times, Y, status): fixed-step RK4 from t0 to t_end, output every output_dt (a multiple of dt)."""
    _check_steps(t_end - t0, dt, output_dt or dt, len(y0))
    n_steps = int(round((t_end - t0) / dt))
    if n_steps < 1:
        raise ValueError("t_end must exceed the start time by at least one step")
    decimation = max(1, int(round((output_dt or dt) / dt)))
    n_out = n_steps // decimation + 1
    out = np.empty((n_out, len(y0)))
    out[0] = y0
    y = np.array(y0, dtype=float)
    work = np.zeros((5, len(y0)))
    limit = divergence_limits(cm.dof_names)
    chunk = max(decimation, (n_steps // 200) // decimation * decimation)
    done, count, status = 0, 1, ""
    start = wallclock.perf_counter()
    while done < n_steps:
        steps = min(chunk, n_steps - done)
        count, code, bad = rk4_chunk(cm.kernel, y, t0 + done * dt, dt, steps, decimation, done, out, count,
                                     limit, work)
        done += steps
        if code != OK:
            t_bad = t0 + (count - 1) * decimation * dt
            what = "is not finite" if code == NOT_FINITE else "ran away (beyond 1 m or 1e4 rad)"
            status = f"diverged at t = {t_bad:.6g} s: {cm.dof_names[bad % len(cm.dof_names)]}" \
                     f"{'' if bad < len(cm.dof_names) else ' velocity'} {what}"
            break
        if progress is not None:
            progress(done / n_steps, wallclock.perf_counter() - start)
    times = t0 + np.arange(count) * decimation * dt
    return times, out[:count], status or "ok"


def _check_steps(span, dt, output_dt, width):
    """ValueError, before any work, for a run whose step count or output would not fit (dt = 1e-300 s)."""
    for name, value in (("t_end", span), ("dt", dt), ("output_dt", output_dt)):
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f"{name} must be a positive finite time, got {value!r}")
    if span / dt > MAX_STEPS:
        raise ValueError(f"t_end / dt = {span / dt:.3g} steps, over the limit of {MAX_STEPS:.0e}: raise dt")
    samples = span / max(output_dt, dt) + 1
    if samples * width * 8 > MAX_OUTPUT_BYTES:
        raise ValueError(f"{samples:.3g} output samples of {width} values need {samples * width * 8 / 1e9:.3g} GB, "
                         f"over the limit of {MAX_OUTPUT_BYTES / 1e9:.0f} GB: raise output_dt")


def run_adaptive(cm, y0, t_end, output_dt, method="DOP853", t0=0.0, rtol=1e-8, atol=None):
    """(times, Y, status) from scipy's solve_ivp over the compiled right-hand side."""
    d = cm.kernel
    n2 = len(y0)
    if atol is None:
        atol = 1e-12
    def fun(t, y):
        dy = np.empty(n2)
        state_derivative(t, y, d, dy)
        return dy
    _check_steps(t_end - t0, output_dt, output_dt, n2)
    times = t0 + np.arange(int(math.floor((t_end - t0) / output_dt + 1e-9)) + 1) * output_dt
    sol = solve_ivp(fun, (t0, times[-1]), y0, method=method, t_eval=times, rtol=rtol, atol=atol)
    status = "ok" if sol.success else f"solver stopped: {sol.message}"
    return sol.t, sol.y.T.copy(), status


def make_results(cm, times, Y, status, meta) -> Results:
    """Results of a run: the states, and the post-pass channels of every connector type."""
    n = len(cm.dof_names)
    q, v = Y[:, :n], Y[:, n:]
    mesh_names, force, dte = [], np.zeros((len(times), 0)), np.zeros((len(times), 0))
    support, support_dofs, channels = {}, {}, {}
    for name, (B, Kb, Cb) in cm.supports.items():
        support[name] = -(q @ B.T) @ Kb.T - (v @ B.T) @ Cb.T
        support_dofs[name] = list(cm.support_dofs[name])
    for group in cm.groups.values():
        part = group.cls.post_pass(cm, group, times, Y)
        if part.meshes is not None:
            mesh_names, force, dte = part.meshes
        for name, (values, dofs) in (part.supports or {}).items():
            support[name], support_dofs[name] = values, list(dofs)
        channels.update(part.channels or {})
    channels.update(load_channels(cm, times, v))
    results = Results(time=np.asarray(times), dof_names=list(cm.dof_names), q=q.copy(), v=v.copy(),
                      channels=channels, mesh_names=list(mesh_names), mesh_force=force, mesh_dte=dte,
                      support_force=support, support_dofs=support_dofs, status=status, meta=dict(meta))
    results.meta["mesh_contact"] = contact_loss(results, cm.kernel.mesh_backlash)
    return results


def load_channels(cm, times, v) -> dict:
    """Each load's torque at the output times ("loads.<name>", N m) and the wind speed ("wind.speed")."""
    out = {}
    index = {name: i for i, name in enumerate(cm.dof_names)}
    for name, law in cm.loads.channels.items():
        kind = law[0]
        if kind == "constant":
            out[f"loads.{name}"] = np.full(len(times), law[1])
        elif kind == "series":
            _, t0, dt, vals = law
            out[f"loads.{name}"] = np.interp(times, t0 + dt * np.arange(len(vals)), vals)
        else:
            _, k, w0, body = law
            w = w0 + v[:, index[f"{body}.theta"]]
            out[f"loads.{name}"] = -k * w * np.abs(w)
    if cm.loads.wind is not None:
        t, speed = cm.loads.wind
        out["wind.speed"] = np.interp(times, t, speed)
    return out


def contact_loss(results: Results, backlash) -> dict:
    """Per mesh: fraction of the output samples with the teeth apart (inside the dead band of the
    backlash law) and in back-side contact (delta < -b)."""
    out = {}
    for m, name in enumerate(results.mesh_names):
        b = backlash[m]
        delta = results.mesh_dte[:, m]
        out[name] = {"separated": float(apart_fraction(np.ascontiguousarray(delta), float(b))),
                     "back_side": float(np.mean(delta < -b))}
    return out
