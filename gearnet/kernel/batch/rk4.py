"""Fixed-step RK4 of a batch of B cases: gearnet.kernel.rk4.rk4_chunk's steps, output decimation and
divergence check, lane by lane, with the lanes the inner loop of every statement.

A lane that diverges is frozen: its state is no longer updated (its later output samples repeat
it), while its right-hand side is still evaluated with the others' (the lanes are independent: a
frozen lane changes nothing in the others). No allocation inside the loop: `tmp` and `live` come
from rk4_batch_chunk.
"""
from __future__ import annotations

import numba as nb
import numpy as np

from ..rk4 import NOT_FINITE, OK, RUNAWAY
from .rhs import JIT, NTMP, acceleration


@nb.njit(**JIT)
def _check_lane(y, limit, b):
    """gearnet.kernel.rk4._check of lane b."""
    worst, ratio = -1, 1.0
    for i in range(limit.shape[0]):
        if not np.isfinite(y[i, b]):
            return i
        r = abs(y[i, b]) / limit[i, b]
        if r > ratio:
            worst, ratio = i, r
    return worst


@nb.njit(**JIT)
def start_lanes(status, live):
    """live[b]: lane b is advanced (status OK); returns how many are."""
    n_live = 0
    for b in range(live.shape[0]):
        live[b] = status[b] == OK
        n_live += 1 if live[b] else 0
    return n_live


@nb.njit(**JIT)
def check_lanes(y, limit, live, status, bad):
    """Each live lane of y (2n, B) against its limits (_check_lane): a lane not finite or beyond
    them gets its status (NOT_FINITE, RUNAWAY) and offending index and leaves `live`. Returns how
    many left."""
    stopped = 0
    for b in range(live.shape[0]):
        if not live[b]:
            continue
        worst = _check_lane(y, limit, b)
        if worst >= 0:
            status[b] = NOT_FINITE if not np.isfinite(y[worst, b]) else RUNAWAY
            bad[b] = worst
            live[b] = False
            stopped += 1
    return stopped


@nb.njit(nogil=True, **JIT)  # as rk4_chunk: the lanes' output threads and a Dask worker's run beside it
def _rk4_batch(d, y, t0, dt, n_steps, decimation, step0, out_y, out_count, limit, work, status, bad, tmp, live):
    m = y.shape[0]
    n = m // 2
    B = y.shape[1]
    q = y[:n]
    v = y[n:]
    a1 = work[0, :n]
    a2 = work[1, :n]
    a3 = work[2, :n]
    a4 = work[3, :n]
    qs = work[4, :n]
    vs = work[4, n:]
    n_live = start_lanes(status, live)
    if n_live == 0:
        return out_count
    h2 = 0.5 * dt
    dt2_6 = dt * dt / 6.0
    dt_6 = dt / 6.0
    until_output = decimation - step0 % decimation
    for st in range(n_steps):
        t = t0 + (step0 + st) * dt
        acceleration(t, q, v, d, a1, tmp)
        for i in range(n):
            for b in range(B):
                qs[i, b] = q[i, b] + h2 * v[i, b]
                vs[i, b] = v[i, b] + h2 * a1[i, b]
        acceleration(t + h2, qs, vs, d, a2, tmp)
        for i in range(n):
            for b in range(B):
                qs[i, b] = q[i, b] + h2 * (v[i, b] + h2 * a1[i, b])
                vs[i, b] = v[i, b] + h2 * a2[i, b]
        acceleration(t + h2, qs, vs, d, a3, tmp)
        for i in range(n):
            for b in range(B):
                qs[i, b] = q[i, b] + dt * (v[i, b] + h2 * a2[i, b])
                vs[i, b] = v[i, b] + dt * a3[i, b]
        acceleration(t + dt, qs, vs, d, a4, tmp)
        for i in range(n):
            for b in range(B):
                qn = q[i, b] + (dt * v[i, b] + dt2_6 * (a1[i, b] + a2[i, b] + a3[i, b]))
                vn = v[i, b] + dt_6 * (a1[i, b] + 2.0 * (a2[i, b] + a3[i, b]) + a4[i, b])
                q[i, b] = qn if live[b] else q[i, b]
                v[i, b] = vn if live[b] else v[i, b]
        until_output -= 1
        if until_output == 0:
            until_output = decimation
            if out_count < out_y.shape[0]:
                for i in range(m):
                    for b in range(B):
                        out_y[out_count, i, b] = y[i, b]
                out_count += 1
            n_live -= check_lanes(y, limit, live, status, bad)
            if n_live == 0:
                return out_count
    return out_count


def rk4_batch_chunk(bd, y, t0, dt, n_steps, decimation, step0, out_y, out_count, limit, work, status, bad):
    """Advance the B states y (2n, B) in place as gearnet.kernel.rk4.rk4_chunk advances one (same
    steps, same output decimation counted from the run's start); out_y (n_out, 2n, B), limit (2n, B),
    work (5, 2n, B), status and bad (B,) int64. A lane whose state goes not finite or runs away gets
    status[b] (NOT_FINITE, RUNAWAY) and bad[b] (the offending index) and is frozen from then on (its
    later output samples repeat its last state); a lane entered with status != OK is not advanced.
    Returns the new out_count, when n_steps are done or every lane has stopped."""
    B = y.shape[1]
    check_arrays("rk4_batch_chunk", bd, B, (
        ("y", y, (2 * bd.n, B)), ("limit", limit, (2 * bd.n, B)), ("work", work, (5, 2 * bd.n, B)),
        ("out_y", out_y, (out_y.shape[0], 2 * bd.n, B)), ("status", status, (B,)), ("bad", bad, (B,))))
    tmp = np.zeros((NTMP, B))
    live = np.zeros(B, dtype=np.bool_)
    return int(_rk4_batch(bd, y, float(t0), float(dt), int(n_steps), int(decimation), int(step0), out_y,
                          int(out_count), limit, work, status, bad, tmp, live))


def check_arrays(caller, bd, lanes, arrays) -> None:
    """ValueError unless every (name, array, shape) of `arrays` is C-contiguous of its shape and the
    batch data has `lanes` lanes: the loops are compiled without bounds checks."""
    for name, a, shape in arrays:
        if a.shape != shape or not a.flags.c_contiguous:
            raise ValueError(f"{caller}: {name} must be C-contiguous of shape {shape}, got {a.shape}")
    if lanes != bd.lanes:
        raise ValueError(f"{caller}: y has {lanes} lanes, the batch data {bd.lanes}")
