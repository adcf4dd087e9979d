"""The compiled right-hand side: M q'' = f(t, q, q'), reading only the flat arrays of KernelData.

No Python objects, dicts or allocation inside: `work` is the caller's scratch of length n.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

TWO_PI = 2.0 * math.pi


@nb.njit(cache=True, inline="always")
def mesh_state(d, m, t, q, v):
    """(delta, delta', k(t)) of mesh m."""
    delta = 0.0
    ddelta = 0.0
    for s in range(d.mesh_dof.shape[1]):
        j = d.mesh_dof[m, s]
        w = d.mesh_w[m, s]
        delta += w * q[j]
        ddelta += w * v[j]
    f = d.mesh_freq[m]
    tau = f * t - d.mesh_phase[m]
    tau -= math.floor(tau)
    npts = d.mesh_table.shape[1]
    x = tau * npts
    i0 = int(x)
    if i0 >= npts:
        i0 = npts - 1
    fr = x - i0
    i1 = i0 + 1 if i0 + 1 < npts else 0
    k = d.mesh_k[m] * (d.mesh_table[m, i0] * (1.0 - fr) + d.mesh_table[m, i1] * fr)
    er = d.mesh_er[m]
    if er != 0.0:
        arg = TWO_PI * tau + d.mesh_ephase[m]
        delta -= d.mesh_e0[m] + er * math.sin(arg)
        ddelta -= er * TWO_PI * f * math.cos(arg)
    else:
        delta -= d.mesh_e0[m]
    return delta, ddelta, k


@nb.njit(cache=True, inline="always")
def mesh_force(d, m, delta, ddelta, k):
    """F = k g(delta) + c delta'; no force (and no damping) while the teeth are apart."""
    b = d.mesh_backlash[m]
    if b == 0.0:
        return k * delta + d.mesh_c[m] * ddelta
    if delta > b:
        return k * (delta - b) + d.mesh_c[m] * ddelta
    if delta < -b:
        return k * (delta + b) + d.mesh_c[m] * ddelta
    return 0.0


@nb.njit(cache=True)
def forces(t, q, v, d, f):
    """Generalised force vector f(t, q, q') into f (length n)."""
    n = d.n
    for i in range(n):
        s = d.f_const[i]
        for p in range(d.kc_ptr[i], d.kc_ptr[i + 1]):
            j = d.kc_idx[p]
            s -= d.kc_val[p] * (q[j] if j < n else v[j - n])
        f[i] = s
    for r in range(d.rot_rate.shape[0]):
        a = d.rot_rate[r] * t
        c = math.cos(a)
        sn = math.sin(a)
        fx = d.rot_f0[r, 0]
        fy = d.rot_f0[r, 1]
        f[d.rot_dof[r, 0]] += c * fx + sn * fy
        f[d.rot_dof[r, 1]] += -sn * fx + c * fy
    for m in range(d.mesh_k.shape[0]):
        delta, ddelta, k = mesh_state(d, m, t, q, v)
        F = mesh_force(d, m, delta, ddelta, k)
        for s in range(d.mesh_dof.shape[1]):
            f[d.mesh_dof[m, s]] -= F * d.mesh_w[m, s]


@nb.njit(cache=True)
def acceleration(t, q, v, d, a):
    forces(t, q, v, d, a)
    for i in range(d.n):
        a[i] *= d.inv_mass[i]


@nb.njit(cache=True)
def state_derivative(t, y, d, dy):
    """First-order form y = [q, v], dy = [v, a] (the integrator contract)."""
    n = d.n
    q = y[:n]
    v = y[n:]
    for i in range(n):
        dy[i] = v[i]
    acceleration(t, q, v, d, dy[n:])


@nb.njit(cache=True)
def mesh_channels(t, q, v, d, force, deflection):
    """Per mesh: force F and dynamic transmission error delta (post-pass, same law as the RHS)."""
    for m in range(d.mesh_k.shape[0]):
        delta, ddelta, k = mesh_state(d, m, t, q, v)
        force[m] = mesh_force(d, m, delta, ddelta, k)
        deflection[m] = delta


@nb.njit(cache=True)
def mesh_channels_series(times, Y, d, force, deflection):
    """mesh_channels at every output sample: Y (samples, 2n) -> force, deflection (samples, meshes)."""
    n = d.n
    for s in range(times.shape[0]):
        mesh_channels(times[s], Y[s, :n], Y[s, n:], d, force[s], deflection[s])
