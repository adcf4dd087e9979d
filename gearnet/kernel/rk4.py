"""Compiled fixed-step RK4 with output decimation: memory grows with output samples, not steps.

The loop is run in chunks so that the caller can show progress; the state lives in `y` and is
advanced in place. No allocation inside the loop.
"""
from __future__ import annotations

import numba as nb
import numpy as np

from .rhs import state_derivative

OK = 0
NOT_FINITE = 1
RUNAWAY = 2


@nb.njit(cache=True, _nrt=False)
def _check(y, limit):
    """-1 if y is finite and within `limit`, else the index of the first offending entry."""
    for i in range(limit.shape[0]):
        if not np.isfinite(y[i]) or abs(y[i]) > limit[i]:
            return i
    return -1


@nb.njit(cache=True, _nrt=False)
def rk4_chunk(d, y, t0, dt, n_steps, decimation, step0, out_y, out_count, limit, work):
    """Advance y from t0 by n_steps steps of dt; store y every `decimation` steps (counted from
    the run's start, step0 steps done before this chunk) into out_y[out_count:].

    Returns (new out_count, status, offending index); status OK, NOT_FINITE or RUNAWAY.
    work: (5, 2n) scratch.
    """
    m = y.shape[0]
    k1 = work[0]
    k2 = work[1]
    k3 = work[2]
    k4 = work[3]
    ys = work[4]
    h2 = 0.5 * dt
    c6 = dt / 6.0
    until_output = decimation - step0 % decimation  # steps to the next output sample
    for s in range(n_steps):
        t = t0 + s * dt
        state_derivative(t, y, d, k1)
        for i in range(m):
            ys[i] = y[i] + h2 * k1[i]
        state_derivative(t + h2, ys, d, k2)
        for i in range(m):
            ys[i] = y[i] + h2 * k2[i]
        state_derivative(t + h2, ys, d, k3)
        for i in range(m):
            ys[i] = y[i] + dt * k3[i]
        state_derivative(t + dt, ys, d, k4)
        for i in range(m):
            y[i] += c6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i])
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
