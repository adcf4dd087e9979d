"""Compiled error-controlled explicit Runge-Kutta loop (Dormand-Prince 5(4), method "dopri5", or
Tsitouras 5(4), method "tsit5") with dense
output at the output times, breakpoints and the same divergence checks as the RK4 loop.

The pair is given as a tableau (A, b, e = b - b_hat, c, P: dense output y(t + theta h) =
y + h sum_i k_i sum_j P[i, j] theta^(j+1)); the last stage must be the FSAL one (A[s-1] = b).
Step control: the Hairer-Wanner RMS norm of the error scaled by atol_i + rtol max(|y|, |y+|) and
a PI controller. Steps end exactly on the breakpoints of gearnet.kernel.mesh.next_breakpoint (the
switches of the sharp rectangular stiffness wave, known in advance from each mesh's frequency and
phase); a stage that would be evaluated on a breakpoint is evaluated a few rounding units inside
the step, so that every stage of a step sees the same side of the jump and the order is kept.

`state` (carried between calls): see the S_* indices; `stats`: steps, rejected, hmin, hmax.
`work` ((s + 3), 2n): the stages k_i, then y_old, the stage state, the scratch of y_new.
No allocation inside.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from .mesh import next_breakpoint
from .rhs import state_derivative
from .rk4 import NOT_FINITE, OK, RUNAWAY, _check

STEP_TOO_SMALL = 3
# state entries
S_T, S_H, S_ERR_OLD, S_NEXT_OUT, S_PENDING, S_T_PREV, S_H_PREV, S_FSAL, S_AT_BP = range(9)
N_STATE = 9
# stats entries
ST_STEPS, ST_REJECTED, ST_HMIN, ST_HMAX, ST_BREAKPOINTS = range(5)
N_STATS = 5

SAFETY, FAC_MIN, FAC_MAX = 0.9, 0.2, 10.0
BETA = 0.04  # PI controller: h+ = h * SAFETY * err^-(1/5 - 0.75 BETA) * err_old^BETA (Hairer II.4)
ORDER_LOW = 4  # the embedded method's order


def dormand_prince():
    """(A, b, e, c, P) of Dormand-Prince 5(4) with its 4th-order continuous extension (Hairer,
    Norsett & Wanner I, II.6; the same coefficients as scipy's RK45)."""
    A = np.zeros((7, 7))
    A[1, :1] = [1 / 5]
    A[2, :2] = [3 / 40, 9 / 40]
    A[3, :3] = [44 / 45, -56 / 15, 32 / 9]
    A[4, :4] = [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729]
    A[5, :5] = [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656]
    b = np.array([35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0])
    A[6, :] = b
    bhat = np.array([5179 / 57600, 0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40])
    c = np.array([0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1, 1])
    P = np.array([
        [1, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
        [0, 0, 0, 0],
        [0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799],
        [0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
        [0, 127303824393 / 49829197408, -318862633887 / 49829197408, 701980252875 / 199316789632],
        [0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
        [0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423]])
    return A, b, b - bhat, c, P


def tsitouras5():
    """(A, b, e, c, P) of Tsitouras 5(4) (Ch. Tsitouras, Runge-Kutta pairs of order 5(4) satisfying
    only the first column simplifying assumption, Comput. Math. Appl. 62, 2011) with its 4th-order
    continuous extension b_i(theta) (the paper's polynomials, expanded; the same coefficients as
    OrdinaryDiffEq.jl's Tsit5). b_i(1) = b_i to rounding (tests/equivalence/test_dopri.py)."""
    A = np.zeros((7, 7))
    A[1, :1] = [0.161]
    A[2, :2] = [-0.008480655492356989, 0.335480655492357]
    A[3, :3] = [2.897153057105493, -6.359448489975075, 4.3622954328695815]
    A[4, :4] = [5.325864828439257, -11.748883564062828, 7.4955393428898365, -0.09249506636175525]
    A[5, :5] = [5.86145544294642, -12.92096931784711, 8.159367898576159, -0.071584973281401, -0.028269050394068383]
    b = np.array([0.09646076681806523, 0.01, 0.4798896504144996, 1.379008574103742, -3.290069515436081,
                  2.324710524099774, 0.0])
    A[6, :] = b
    e = -np.array([0.0017800110522257773, 0.0008164344596567463, -0.007880878010261994, 0.1447110071732629,
                   -0.5823571654525552, 0.45808210592918686, -0.015151515151515152])
    c = np.array([0, 0.161, 0.327, 0.9, 0.9800255409045097, 1, 1])
    P = np.array([
        [1.0, -2.763706197274826, 2.9132554618219126, -1.0530884977290216],
        [0.0, 0.13169999999999998, -0.2234, 0.1017],
        [0.0, 3.9302962368947516, -5.941033872131505, 2.490627285651253],
        [0.0, -12.411077166933676, 30.33818863028232, -16.548102889244902],
        [0.0, 37.50931341651104, -88.1789048947664, 47.37952196281928],
        [0.0, -27.896526289197286, 65.09189467479366, -34.87065786149661],
        [0.0, 1.5, -4.0, 2.5]])
    return A, b, e, c, P


@nb.njit(cache=True, _nrt=False)
def _dense(yold, K, P, s, m, h, theta, out):
    """out = y(t_old + theta h) from the continuous extension."""
    deg = P.shape[1]
    for i in range(m):
        out[i] = yold[i]
    for st in range(s):
        w = 0.0
        th = theta
        for j in range(deg):
            w += P[st, j] * th
            th *= theta
        if w != 0.0:
            hw = h * w
            for i in range(m):
                out[i] += hw * K[st, i]


@nb.njit(cache=True, _nrt=False)
def _first_step(d, y, t, f0, atol, rtol, order, y1, f1):
    """Hairer's starting step (II.4): from the scales of y and y' and one explicit Euler probe."""
    m = y.shape[0]
    d0 = 0.0
    d1 = 0.0
    for i in range(m):
        sc = atol[i] + rtol * abs(y[i])
        d0 += (y[i] / sc) ** 2
        d1 += (f0[i] / sc) ** 2
    d0 = math.sqrt(d0 / m)
    d1 = math.sqrt(d1 / m)
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    for i in range(m):
        y1[i] = y[i] + h0 * f0[i]
    state_derivative(t + h0, y1, d, f1)
    d2 = 0.0
    for i in range(m):
        sc = atol[i] + rtol * abs(y[i])
        d2 += ((f1[i] - f0[i]) / sc) ** 2
    d2 = math.sqrt(d2 / m) / h0
    if max(d1, d2) <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** (1.0 / (order + 1))
    return min(100 * h0, h1)


@nb.njit(cache=True, _nrt=False, nogil=True)
def dopri_chunk(d, y, state, stats, A, b, e, c, P, atol, rtol, t0, out_dt, n_out, t_stop, h_max,
                out_y, out_count, max_steps, limit, work):
    """Advance y with error control until the output buffer out_y is full, the last output sample
    (index n_out - 1, at t0 + (n_out - 1) out_dt = t_stop) is written, or max_steps steps are
    accepted. Output sample k is at t0 + k out_dt, from the continuous extension of the step that
    holds it, checked for divergence as the RK4 loop checks its samples.

    Returns (new out_count, status, offending index): OK, NOT_FINITE, RUNAWAY or STEP_TOO_SMALL.
    """
    s = A.shape[0]
    m = y.shape[0]
    K = work[:s]
    yold = work[s]
    ys = work[s + 1]
    ynew = work[s + 2]
    eps = 2.220446049250313e-16
    steps = 0
    while True:
        # the output samples inside the last accepted step
        if state[S_PENDING] != 0.0:
            tp = state[S_T_PREV]
            hp = state[S_H_PREV]
            while state[S_NEXT_OUT] < n_out:
                k = int(state[S_NEXT_OUT])
                tk = t0 + k * out_dt if k < n_out - 1 else t_stop
                if tk > state[S_T]:
                    break
                if out_count >= out_y.shape[0]:
                    return out_count, OK, -1
                row = out_y[out_count]
                if tk == state[S_T]:
                    for i in range(m):
                        row[i] = y[i]
                else:
                    _dense(yold, K, P, s, m, hp, (tk - tp) / hp, row)
                out_count += 1
                state[S_NEXT_OUT] = k + 1
                bad = _check(row, limit)
                if bad >= 0:
                    status = NOT_FINITE if not np.isfinite(row[bad]) else RUNAWAY
                    return out_count, status, bad
            state[S_PENDING] = 0.0
        if state[S_NEXT_OUT] >= n_out or steps >= max_steps:
            return out_count, OK, -1
        # one accepted step
        t = state[S_T]
        if state[S_FSAL] == 2.0:
            for i in range(m):
                K[0, i] = K[s - 1, i]
            state[S_FSAL] = 1.0
        elif state[S_FSAL] == 0.0:
            tt = t
            if state[S_AT_BP] != 0.0:
                tt = t + 64.0 * eps * (abs(t) + 1.0)
            state_derivative(tt, y, d, K[0])
            state[S_FSAL] = 1.0
        if state[S_H] <= 0.0:
            state[S_H] = min(h_max, _first_step(d, y, t, K[0], atol, rtol, ORDER_LOW, ys, ynew))
        h = state[S_H]
        margin = 64.0 * eps * (abs(t) + 1.0)
        tb = next_breakpoint(d, t + 2.0 * margin)
        bp = True
        if tb >= t_stop:
            tb = t_stop
            bp = False
        while True:
            if h > h_max:
                h = h_max
            ends = False
            if t + 1.01 * h >= tb:
                h = tb - t
                ends = True
            if h < 16.0 * margin:
                # the breakpoint grid is finer than the rounding of t, or the step collapsed
                return out_count, STEP_TOO_SMALL, -1
            for st in range(1, s):
                for i in range(m):
                    acc = 0.0
                    for j in range(st):
                        a = A[st, j]
                        if a != 0.0:
                            acc += a * K[j, i]
                    ys[i] = y[i] + h * acc
                ts = t + c[st] * h
                if ends and c[st] == 1.0:
                    ts = tb - margin
                state_derivative(ts, ys, d, K[st])
            # ys holds the FSAL stage's state = y_new (A[s-1] = b)
            err = 0.0
            for i in range(m):
                ei = 0.0
                for j in range(s):
                    ei += e[j] * K[j, i]
                sc = atol[i] + rtol * max(abs(y[i]), abs(ys[i]))
                r = h * ei / sc
                err += r * r
            err = math.sqrt(err / m)
            if err <= 1.0:
                break
            # rejected (err may be NaN: the largest cut)
            stats[ST_REJECTED] += 1
            if err != err:
                fac = FAC_MIN
            else:
                fac = max(FAC_MIN, SAFETY * err ** (-1.0 / (ORDER_LOW + 1)))
            h *= min(1.0, fac)
        # accepted
        for i in range(m):
            yold[i] = y[i]
            y[i] = ys[i]
        accepted(state, stats, t, h, tb, ends, bp, err)
        steps += 1


@nb.njit(cache=True, inline="always", _nrt=False)
def accepted(state, stats, t, h, tb, ends, bp, err):
    """The state and stats after a step from t of h (ending on tb if `ends`, a breakpoint if `bp`)
    accepted at error norm err, and the PI controller's next step (this loop's and the batched one's)."""
    # K[s-1] is f(t+h, y_new): the next step's first stage (copied when it starts, after the
    # dense output of this step's samples) unless the step ended on a breakpoint
    state[S_T_PREV] = t
    state[S_H_PREV] = h
    state[S_T] = tb if ends else t + h
    state[S_PENDING] = 1.0
    state[S_FSAL] = 0.0 if (ends and bp) else 2.0
    state[S_AT_BP] = 1.0 if (ends and bp) else 0.0
    stats[ST_STEPS] += 1
    if ends and bp:
        stats[ST_BREAKPOINTS] += 1
    if h < stats[ST_HMIN]:
        stats[ST_HMIN] = h
    if h > stats[ST_HMAX]:
        stats[ST_HMAX] = h
    # PI controller
    errc = max(err, 1e-10)
    fac = SAFETY * errc ** (-(1.0 / (ORDER_LOW + 1)) + 0.75 * BETA) * state[S_ERR_OLD] ** BETA
    fac = min(FAC_MAX, max(FAC_MIN, fac))
    state[S_ERR_OLD] = errc
    hn = h * fac
    if ends and bp:
        hn = max(hn, state[S_H])  # the step was cut to the breakpoint, not by the error
    state[S_H] = hn


def start_state(t0, h0=0.0) -> tuple:
    """(state, stats) of a run's start at t0 with a first step h0 (0: Hairer's starting step)."""
    state = np.zeros(N_STATE)
    state[S_T], state[S_ERR_OLD], state[S_NEXT_OUT], state[S_H] = t0, 1e-4, 1.0, h0
    state[S_AT_BP] = 1.0  # the start may lie on a switch: its first stage inside the step
    stats = np.zeros(N_STATS)
    stats[ST_HMIN] = math.inf
    return state, stats
