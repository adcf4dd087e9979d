"""Compiled fixed-step RK4 with output decimation: memory grows with output samples, not steps.

The loop is run in chunks so that the caller can show progress; the state lives in `y` and is
advanced in place. No allocation inside the loop.
"""
from __future__ import annotations

import numba as nb
import numpy as np

from .rhs import acceleration, state_derivative

OK = 0
NOT_FINITE = 1
RUNAWAY = 2


@nb.njit(cache=True, _nrt=False)
def _check(y, limit):
    """-1 if y is finite and within `limit`, else the index of the worst offender: the first entry
    that is not finite, else the one furthest beyond its limit (largest |y| / limit)."""
    worst, ratio = -1, 1.0
    for i in range(limit.shape[0]):
        if not np.isfinite(y[i]):
            return i
        r = abs(y[i]) / limit[i]
        if r > ratio:
            worst, ratio = i, r
    return worst


@nb.njit(cache=True, _nrt=False, nogil=True)
def rk4_chunk(d, y, t0, dt, n_steps, decimation, step0, out_y, out_count, limit, work):
    """Advance y = [q, v] by n_steps steps of dt, from step step0 of a run that started at t0;
    store y every `decimation` steps (counted from the run's start) into out_y[out_count:], while
    there is room. Time is t0 + step * dt, so a run split into chunks of any size takes the same
    steps to the last bit.

    Classical RK4 written for the second-order form q' = v, v' = a(t, q, v): the q-slopes of the
    stages are the stages' velocities, so only accelerations are evaluated and stored,
        q+ = q + dt v + dt^2 / 6 (a1 + a2 + a3),   v+ = v + dt / 6 (a1 + 2 a2 + 2 a3 + a4),
    the same scheme as RK4 on [q, v] up to rounding.

    Returns (new out_count, status, offending index); status OK, NOT_FINITE or RUNAWAY.
    work: (5, 2n) scratch.
    """
    m = y.shape[0]
    n = m // 2
    q = y[:n]
    v = y[n:]
    a1 = work[0, :n]
    a2 = work[1, :n]
    a3 = work[2, :n]
    a4 = work[3, :n]
    qs = work[4, :n]
    vs = work[4, n:]
    h2 = 0.5 * dt
    dt2_6 = dt * dt / 6.0
    dt_6 = dt / 6.0
    until_output = decimation - step0 % decimation  # steps to the next output sample
    for s in range(n_steps):
        t = t0 + (step0 + s) * dt
        acceleration(t, q, v, d, a1)
        for i in range(n):
            qs[i] = q[i] + h2 * v[i]
            vs[i] = v[i] + h2 * a1[i]
        acceleration(t + h2, qs, vs, d, a2)
        for i in range(n):
            qs[i] = q[i] + h2 * (v[i] + h2 * a1[i])
            vs[i] = v[i] + h2 * a2[i]
        acceleration(t + h2, qs, vs, d, a3)
        for i in range(n):
            qs[i] = q[i] + dt * (v[i] + h2 * a2[i])
            vs[i] = v[i] + dt * a3[i]
        acceleration(t + dt, qs, vs, d, a4)
        for i in range(n):
            q[i] += dt * v[i] + dt2_6 * (a1[i] + a2[i] + a3[i])
            v[i] += dt_6 * (a1[i] + 2.0 * (a2[i] + a3[i]) + a4[i])
        until_output -= 1
        if until_output == 0:
            until_output = decimation
            bad = _check(y, limit)
            if out_count < out_y.shape[0]:
                for i in range(m):
                    out_y[out_count, i] = y[i]
                out_count += 1
            if bad >= 0:
                status = NOT_FINITE if not np.isfinite(y[bad]) else RUNAWAY
                return out_count, status, bad
    return out_count, OK, -1


@nb.njit(cache=True, _nrt=False)
def rhs_loop(d, y, t, n, dy):
    """n right-hand-side evaluations (benchmark: the cost without Python call overhead)."""
    for _ in range(n):
        state_derivative(t, y, d, dy)
