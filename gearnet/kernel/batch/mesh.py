"""Batched twin of gearnet.kernel.mesh: the meshes' deflection, k(t) and force, lane by lane.

Each statement of the scalar block becomes a loop over the lanes b (the innermost, contiguous index
of the state and of every f8 array); the per-mesh temporaries live in rows of `tmp` (B wide). The
contact test, the sharp wave's switch and the table's wrap-around are selects; the runout and the
transmission error are evaluated for every lane where any lane has them (a lane without adds a
zero: the same bits as the scalar kernel's skipped branch).
"""
from __future__ import annotations

import math

import numba as nb

from ..laws import dead_band, in_contact
from ..mesh import RECT_DOUBLE, RECT_SHARP, RECT_SINGLE, RECT_SWITCH, TWO_PI

R_DELTA, R_DDELTA, R_K, R_TAU, R_PHI, R_DPHI, R_F, R_FZ = range(8)  # rows of tmp
NTMP = 8


@nb.njit(cache=True, inline="always", _nrt=False)
def mesh_state(d, m, t, q, v, tmp):
    """tmp[R_DELTA], tmp[R_DDELTA], tmp[R_K] = delta, delta', k(t) of mesh m in every lane (tmp[R_TAU]: tau)."""
    B = q.shape[1]
    delta = tmp[R_DELTA]
    ddelta = tmp[R_DDELTA]
    k = tmp[R_K]
    tau = tmp[R_TAU]
    for b in range(B):
        delta[b] = 0.0
        ddelta[b] = 0.0
    for s in range(d.mesh_dof.shape[1]):
        j = d.mesh_dof[m, s]
        for b in range(B):
            w = d.mesh_w[m, s, b]
            delta[b] += w * q[j, b]
            ddelta[b] += w * v[j, b]
    npts = d.mesh_table.shape[1]
    for b in range(B):
        x = d.mesh_freq[m, b] * t - d.mesh_phase[m, b]
        x -= math.floor(x)
        tau[b] = x
    for b in range(B):
        x = tau[b] * npts
        i0 = min(int(x), npts - 1)
        fr = x - i0
        i1 = i0 + 1 if i0 + 1 < npts else 0
        table = d.mesh_k[m, b] * (d.mesh_table[m, i0, b] * (1.0 - fr) + d.mesh_table[m, i1, b] * fr)
        rect = d.mesh_k[m, b] * (d.mesh_rect[m, RECT_DOUBLE, b] if tau[b] < d.mesh_rect[m, RECT_SWITCH, b]
                                 else d.mesh_rect[m, RECT_SINGLE, b])
        k[b] = rect if d.mesh_rect[m, RECT_SHARP, b] != 0.0 else table
    for side in range(2):
        if _any_nonzero(d.mesh_ro_amp[m, side]):
            for b in range(B):
                a = d.mesh_ro_amp[m, side, b]
                w = d.mesh_ro_w[m, side, b]
                arg = w * t + d.mesh_ro_phase[m, side, b]
                delta[b] += a * math.cos(arg)
                ddelta[b] -= a * w * math.sin(arg)
    if _any_nonzero(d.mesh_er[m]):
        for b in range(B):
            er = d.mesh_er[m, b]
            arg = TWO_PI * tau[b] + d.mesh_ephase[m, b]
            delta[b] -= d.mesh_e0[m, b] + er * math.sin(arg)
            ddelta[b] -= er * TWO_PI * d.mesh_freq[m, b] * math.cos(arg)
    else:
        for b in range(B):
            delta[b] -= d.mesh_e0[m, b]


@nb.njit(cache=True, inline="always", _nrt=False)
def _any_nonzero(x):
    for b in range(x.shape[0]):
        if x[b] != 0.0:
            return True
    return False


@nb.njit(cache=True, inline="always", _nrt=False)
def mesh_total(d, m, q, v, tmp):
    """tmp[R_F], tmp[R_FZ] = the force of mesh m (its single row, or the sum of its slices) and the
    slices' moment sum z_s F_s (0 for a single row), from tmp[R_DELTA], tmp[R_DDELTA], tmp[R_K]."""
    B = q.shape[1]
    delta = tmp[R_DELTA]
    ddelta = tmp[R_DDELTA]
    k = tmp[R_K]
    F = tmp[R_F]
    Fz = tmp[R_FZ]
    ns = d.mesh_slices[m] if m < d.mesh_slices.shape[0] else 1
    if ns <= 1:
        for b in range(B):
            bl = d.mesh_backlash[m, b]
            x = delta[b]
            Fb = k[b] * dead_band(x, bl) + d.mesh_c[m, b] * ddelta[b]
            F[b] = Fb if in_contact(x, bl) != 0.0 else 0.0
            Fz[b] = 0.0
        return
    phi = tmp[R_PHI]
    dphi = tmp[R_DPHI]
    for b in range(B):
        phi[b] = 0.0
        dphi[b] = 0.0
        F[b] = 0.0
        Fz[b] = 0.0
    for s in range(d.mesh_tilt_dof.shape[1]):
        j = d.mesh_tilt_dof[m, s]
        for b in range(B):
            w = d.mesh_tilt_w[m, s, b]
            phi[b] += w * q[j, b]
            dphi[b] += w * v[j, b]
    share = 1.0 / ns
    for s in range(ns):
        for b in range(B):
            z = d.mesh_slice_z[m, s, b]
            x = delta[b] + z * phi[b]
            bl = d.mesh_backlash[m, b]
            Fs = share * (k[b] * dead_band(x, bl) + d.mesh_c[m, b] * (ddelta[b] + z * dphi[b]))
            Fs = Fs if in_contact(x, bl) != 0.0 else 0.0
            F[b] += Fs
            Fz[b] += z * Fs


@nb.njit(cache=True, inline="always", _nrt=False)
def apply(t, q, v, d, f, tmp):
    B = q.shape[1]
    F = tmp[R_F]
    Fz = tmp[R_FZ]
    for m in range(d.mesh_k.shape[0]):
        mesh_state(d, m, t, q, v, tmp)
        mesh_total(d, m, q, v, tmp)
        if d.mesh_slices.shape[0] > m and d.mesh_slices[m] > 1:
            for s in range(d.mesh_tilt_dof.shape[1]):
                j = d.mesh_tilt_dof[m, s]
                for b in range(B):
                    f[j, b] -= Fz[b] * d.mesh_tilt_w[m, s, b]
        for s in range(d.mesh_dof.shape[1]):
            j = d.mesh_dof[m, s]
            for b in range(B):
                f[j, b] -= F[b] * d.mesh_w[m, s, b]
