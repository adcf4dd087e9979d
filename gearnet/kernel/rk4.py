"""Compiled fixed-step RK4 with output decimation: memory grows with output samples, not steps.

The loop is run in chunks so that the caller can show progress; the state lives in `y` and is
advanced in place. No allocation inside the loop.
"""
from __future__ import annotations

import numba as nb
import numpy as np

from .rhs import acceleration, state_derivative
from .rolling import RB_REC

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
def rk4_chunk(d, y, t0, dt, n_steps, decimation, step0, out_y, out_count, limit, work, out_rec):
    """Advance y = [q, v] by n_steps steps of dt, from step step0 of a run that started at t0;
    store y every `decimation` steps (counted from the run's start) into out_y[out_count:], while
    there is room. Time is t0 + step * dt, so a run split into chunks of any size takes the same
    steps to the last bit.

    out_rec (rows of out_y, bearings, RB_REC), or no rows: the rolling bearings' channels of each
    stored sample, kept from the first stage of the step that starts from it (the forces at that
    sample, computed once for the integration and the output). A sample whose next step is not
    taken in this block (the block's last) is left for the caller; out_y[out_count - 1] on entry is
    recorded by this call's first step.

    Classical RK4 written for the second-order form q' = v, v' = a(t, q, v): the q-slopes of the
    stages are the stages' velocities, so only accelerations are evaluated and stored,
        q+ = q + dt v + dt^2 / 6 (a1 + a2 + a3),   v+ = v + dt / 6 (a1 + 2 a2 + 2 a3 + a4),
    the same scheme as RK4 on [q, v] up to rounding.

    Returns (new out_count, status, offending index); status OK, NOT_FINITE or RUNAWAY.
    work: (5, n + max(n, bearings * RB_REC)) scratch (rk4_scratch).
    """
    m = y.shape[0]
    n = m // 2
    q = y[:n]
    v = y[n:]
    nrb = d.rb_int.shape[0]
    nrec = nrb * RB_REC
    records = (out_rec.shape[0] > 0 and nrb > 0 and out_rec.shape[1] == nrb and out_rec.shape[2] == RB_REC
               and work.shape[1] >= n + nrec)
    a1 = work[0, :n + nrec] if records else work[0, :n]  # room after the forces: rolling.apply keeps its channels
    a2 = work[1, :n]
    a3 = work[2, :n]
    a4 = work[3, :n]
    qs = work[4, :n]
    vs = work[4, n:2 * n]
    h2 = 0.5 * dt
    dt2_6 = dt * dt / 6.0
    dt_6 = dt / 6.0
    until_output = decimation - step0 % decimation  # steps to the next output sample
    pending = records and 0 < out_count <= out_rec.shape[0] and until_output == decimation  # y is out_y[out_count - 1]
    for s in range(n_steps):
        t = t0 + (step0 + s) * dt
        acceleration(t, q, v, d, a1)
        if pending:
            for b in range(nrb):
                for k in range(RB_REC):
                    out_rec[out_count - 1, b, k] = a1[n + RB_REC * b + k]
            pending = False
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
                pending = records and out_count <= out_rec.shape[0]
            if bad >= 0:
                status = NOT_FINITE if not np.isfinite(y[bad]) else RUNAWAY
                return out_count, status, bad
    return out_count, OK, -1


def rk4_scratch(d, rows):
    """(work, out_rec) for rk4_chunk: its scratch, and room for the rolling bearings' channels of
    `rows` samples (no rows: nothing recorded)."""
    nrb = d.rb_int.shape[0]
    return np.zeros((5, d.n + max(d.n, nrb * RB_REC))), np.zeros((rows if nrb else 0, nrb, RB_REC))


@nb.njit(cache=True, _nrt=False)
def rhs_loop(d, y, t, n, dy):
    """n right-hand-side evaluations (benchmark: the cost without Python call overhead)."""
    for _ in range(n):
        state_derivative(t, y, d, dy)
