"""Error-controlled explicit Runge-Kutta of a batch of B cases: gearnet.kernel.dopri.dopri_chunk's
pairs (dopri5, tsit5), dense output, breakpoints and divergence checks, with one step size for
the batch and the lanes the inner loop of every statement.

One step size: a step is accepted when every live lane's error norm (the scalar loop's
Hairer-Wanner RMS norm, with the lane's own atol and rtol) is at most 1, the batch's norm being the
largest of them; the PI controller runs on that norm. So each case meets its tolerance, with the
steps of its most demanding lane. Breakpoints (the switches of the sharp stiffness wave) are those
of every lane: cases whose mesh frequencies and phases are the same share them, others add theirs.

A lane that diverges is frozen, as in the batched RK4 loop (gearnet.kernel.batch.rk4): it leaves
the norm, its state is no longer updated and its later output samples repeat it. A lane whose
error stays above 1 while the step shrinks below the rounding of t stops with STEP_TOO_SMALL
(as it would alone), and the others take the step again. The loop returns as soon as a lane stops,
so that its caller ends that lane's output at the sample where the scalar loop would.

`state` and `stats` are the scalar loop's (gearnet.kernel.dopri S_*, ST_*), shared by the lanes;
`work` (s + 3, 2n, B): the stages, y_old, the stage state, the first step's scratch. No allocation.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from ..dopri import (
    FAC_MIN,
    N_STATE,
    N_STATS,
    ORDER_LOW,
    S_AT_BP,
    S_FSAL,
    S_H,
    S_H_PREV,
    S_NEXT_OUT,
    S_PENDING,
    S_T,
    S_T_PREV,
    SAFETY,
    ST_REJECTED,
    STEP_TOO_SMALL,
    accepted,
)
from ..mesh import RECT_SHARP, RECT_SWITCH
from .rhs import JIT, NTMP, acceleration
from .rk4 import check_arrays, check_lanes, start_lanes

EPS = 2.220446049250313e-16


@nb.njit(**JIT)  # not inlined: the loop and its first step call one compiled copy (compile time)
def _derivative(t, y, d, k, tmp):
    """k = [v; a] of every lane (gearnet.kernel.rhs.state_derivative, batched)."""
    n = d.n
    B = y.shape[1]
    for i in range(n):
        for b in range(B):
            k[i, b] = y[n + i, b]
    acceleration(t, y[:n], y[n:], d, k[n:], tmp)


@nb.njit(**JIT)
def next_breakpoint(d, t):
    """The first contact change after t (strictly) of any mesh with the sharp wave in any lane
    (gearnet.kernel.mesh.next_breakpoint of each lane, the earliest); inf when there is none."""
    best = math.inf
    B = d.mesh_freq.shape[1] if d.mesh_freq.ndim == 2 else 0
    for m in range(d.mesh_freq.shape[0]):
        for b in range(B):
            if d.mesh_rect[m, RECT_SHARP, b] == 0.0:
                continue
            f = d.mesh_freq[m, b]
            if f <= 0.0:
                continue
            phase = d.mesh_phase[m, b]
            n = math.floor(f * t - phase)
            sw = d.mesh_rect[m, RECT_SWITCH, b]
            for cand in (n + sw, n + 1.0, n + 1.0 + sw, n + 2.0):  # the first instant after t
                tc = (cand + phase) / f
                if tc > t:
                    if tc < best:
                        best = tc
                    break
    return best


@nb.njit(**JIT)
def _dense(yold, y, K, P, s, h, theta, live, out):
    """out = each live lane's y(t_old + theta h) from the continuous extension; a frozen lane's y."""
    m = yold.shape[0]
    B = yold.shape[1]
    deg = P.shape[1]
    for i in range(m):
        for b in range(B):
            out[i, b] = yold[i, b] if live[b] else y[i, b]
    for st in range(s):
        w = 0.0
        th = theta
        for j in range(deg):
            w += P[st, j] * th
            th *= theta
        if w != 0.0:
            hw = h * w
            for i in range(m):
                for b in range(B):
                    out[i, b] += hw * K[st, i, b] if live[b] else 0.0


@nb.njit(**JIT)
def _first_step(d, y, t, f0, atol, rtol, live, y1, f1, tmp):
    """gearnet.kernel.dopri._first_step of every live lane, with one Euler probe (the smallest
    lane's h0): the smallest lane's step."""
    m = y.shape[0]
    B = y.shape[1]
    h0 = math.inf
    for b in range(B):
        if not live[b]:
            continue
        d0 = 0.0
        d1 = 0.0
        for i in range(m):
            sc = atol[i, b] + rtol * abs(y[i, b])
            d0 += (y[i, b] / sc) ** 2
            d1 += (f0[i, b] / sc) ** 2
        d0 = math.sqrt(d0 / m)
        d1 = math.sqrt(d1 / m)
        hb = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
        if hb < h0:  # a lane that is not finite (NaN) does not set it
            h0 = hb
    for i in range(m):
        for b in range(B):
            y1[i, b] = y[i, b] + h0 * f0[i, b]
    _derivative(t + h0, y1, d, f1, tmp)
    h = math.inf
    for b in range(B):
        if not live[b]:
            continue
        d1 = 0.0
        d2 = 0.0
        for i in range(m):
            sc = atol[i, b] + rtol * abs(y[i, b])
            d1 += (f0[i, b] / sc) ** 2
            d2 += ((f1[i, b] - f0[i, b]) / sc) ** 2
        d1 = math.sqrt(d1 / m)
        d2 = math.sqrt(d2 / m) / h0
        if max(d1, d2) <= 1e-15:
            h1 = max(1e-6, h0 * 1e-3)
        else:
            h1 = (0.01 / max(d1, d2)) ** (1.0 / (ORDER_LOW + 1))
        hb = min(100 * h0, h1)
        if hb < h:
            h = hb
    return h


@nb.njit(nogil=True, **JIT)  # as _rk4_batch: the lanes' output threads run beside it
def _dopri_batch(d, y, state, stats, A, e, c, P, atol, rtol, t0, out_dt, n_out, t_stop, h_max, out_y, out_count,
                 max_steps, limit, work, status, bad, tmp, live, lane_err):
    s = A.shape[0]
    m = y.shape[0]
    B = y.shape[1]
    K = work[:s]
    yold = work[s]
    ys = work[s + 1]
    scratch = work[s + 2]
    if start_lanes(status, live) == 0:
        return out_count
    steps = 0
    while True:
        if state[S_PENDING] != 0.0:  # the output samples inside the last accepted step
            tp = state[S_T_PREV]
            hp = state[S_H_PREV]
            while state[S_NEXT_OUT] < n_out:
                k = int(state[S_NEXT_OUT])
                tk = t0 + k * out_dt if k < n_out - 1 else t_stop
                if tk > state[S_T]:
                    break
                if out_count >= out_y.shape[0]:
                    return out_count
                row = out_y[out_count]
                if tk == state[S_T]:
                    for i in range(m):
                        for b in range(B):
                            row[i, b] = y[i, b]
                else:
                    _dense(yold, y, K, P, s, hp, (tk - tp) / hp, live, row)
                out_count += 1
                state[S_NEXT_OUT] = k + 1
                if check_lanes(row, limit, live, status, bad):
                    return out_count  # the lane stops at this sample, as alone
            state[S_PENDING] = 0.0
        if state[S_NEXT_OUT] >= n_out or steps >= max_steps:
            return out_count
        t = state[S_T]
        if state[S_FSAL] == 2.0:
            for i in range(m):
                for b in range(B):
                    K[0, i, b] = K[s - 1, i, b]
            state[S_FSAL] = 1.0
        elif state[S_FSAL] == 0.0:
            tt = t
            if state[S_AT_BP] != 0.0:
                tt = t + 64.0 * EPS * (abs(t) + 1.0)
            _derivative(tt, y, d, K[0], tmp)
            state[S_FSAL] = 1.0
        if state[S_H] <= 0.0:
            state[S_H] = min(h_max, _first_step(d, y, t, K[0], atol, rtol, live, ys, scratch, tmp))
        h = state[S_H]
        margin = 64.0 * EPS * (abs(t) + 1.0)
        tb = next_breakpoint(d, t + 2.0 * margin)
        bp = True
        if tb >= t_stop:
            tb = t_stop
            bp = False
        rejected = False
        while True:
            if h > h_max:
                h = h_max
            ends = False
            if t + 1.01 * h >= tb:
                h = tb - t
                ends = True
            if h < 16.0 * margin:
                # the lanes that cannot meet their tolerance stop (all, when the breakpoint grid is
                # finer than the rounding of t); the others take the step again from its start
                for b in range(B):
                    if live[b] and (not rejected or not lane_err[b] <= 1.0):
                        status[b] = STEP_TOO_SMALL
                        bad[b] = -1
                return out_count
            for st in range(1, s):
                for i in range(m):
                    for b in range(B):
                        ys[i, b] = 0.0
                    for j in range(st):
                        a = A[st, j]
                        if a != 0.0:
                            for b in range(B):
                                ys[i, b] += a * K[j, i, b]
                    for b in range(B):
                        ys[i, b] = y[i, b] + h * ys[i, b]
                ts = t + c[st] * h
                if ends and c[st] == 1.0:
                    ts = tb - margin
                _derivative(ts, ys, d, K[st], tmp)
            # ys holds the FSAL stage's state = y_new (A[s-1] = b)
            for b in range(B):
                lane_err[b] = 0.0
            for i in range(m):
                for b in range(B):
                    ei = 0.0
                    for j in range(s):
                        ei += e[j] * K[j, i, b]
                    sc = atol[i, b] + rtol * max(abs(y[i, b]), abs(ys[i, b]))
                    r = h * ei / sc
                    lane_err[b] += r * r
            err = 0.0
            for b in range(B):
                lane_err[b] = math.sqrt(lane_err[b] / m)
                if live[b] and err == err and not lane_err[b] <= err:  # a NaN stays: the largest cut
                    err = lane_err[b]
            if err <= 1.0:
                break
            rejected = True
            stats[ST_REJECTED] += 1
            if err != err:
                fac = FAC_MIN
            else:
                fac = max(FAC_MIN, SAFETY * err ** (-1.0 / (ORDER_LOW + 1)))
            h *= min(1.0, fac)
        for i in range(m):
            for b in range(B):
                yold[i, b] = y[i, b]
                y[i, b] = ys[i, b] if live[b] else y[i, b]
        accepted(state, stats, t, h, tb, ends, bp, err)
        steps += 1


def dopri_batch_chunk(bd, y, state, stats, tableau, atol, rtol, t0, out_dt, n_out, t_stop, h_max, out_y, out_count,
                      limit, work, status, bad, max_steps=20000):
    """Advance the B states y (2n, B) in place as gearnet.kernel.dopri.dopri_chunk advances one,
    with one step size (module docstring): until out_y (rows, 2n, B) is full, the last output
    sample is written, max_steps steps are taken, or a lane stops (status[b] NOT_FINITE, RUNAWAY
    with bad[b] its offending index, or STEP_TOO_SMALL). tableau (A, b, e, c, P); atol and limit
    (2n, B); work (s + 3, 2n, B); state (N_STATE,), stats (N_STATS,). A lane entered with
    status != OK is frozen. Returns the new out_count."""
    A, _, e, c, P = (np.ascontiguousarray(x, dtype=float) for x in tableau)
    B, width, s = y.shape[1], 2 * bd.n, A.shape[0]
    check_arrays("dopri_batch_chunk", bd, B, (
        ("y", y, (width, B)), ("atol", atol, (width, B)), ("limit", limit, (width, B)),
        ("work", work, (s + 3, width, B)), ("out_y", out_y, (out_y.shape[0], width, B)), ("status", status, (B,)),
        ("bad", bad, (B,)), ("state", state, (N_STATE,)), ("stats", stats, (N_STATS,))))
    tmp = np.zeros((NTMP, B))
    live = np.zeros(B, dtype=np.bool_)
    lane_err = np.zeros(B)
    return int(_dopri_batch(bd, y, state, stats, A, e, c, P, atol, float(rtol), float(t0), float(out_dt), int(n_out),
                            float(t_stop), float(h_max), out_y, int(out_count), int(max_steps), limit, work, status,
                            bad, tmp, live, lane_err))
