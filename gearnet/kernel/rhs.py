"""The compiled right-hand side: M q'' = f(t, q, q'), reading only the flat arrays of KernelData.

No Python objects, dicts or allocation inside: `work` is the caller's scratch of length n.
Compiled without numba's reference counting (`_nrt=False`: nothing here allocates), and the force
sum with fused multiply-adds and reassociation allowed (never with the no-NaN/no-inf assumptions,
so that a diverging run is still seen as one).
"""
from __future__ import annotations

import math

import numba as nb

from .rolling import contact_force, contact_force_cs

TWO_PI = 2.0 * math.pi


@nb.njit(cache=True, inline="always", _nrt=False)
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
    for side in range(2):
        a = d.mesh_ro_amp[m, side]
        if a != 0.0:
            w = d.mesh_ro_w[m, side]
            arg = w * t + d.mesh_ro_phase[m, side]
            delta += a * math.cos(arg)
            ddelta -= a * w * math.sin(arg)
    er = d.mesh_er[m]
    if er != 0.0:
        arg = TWO_PI * tau + d.mesh_ephase[m]
        delta -= d.mesh_e0[m] + er * math.sin(arg)
        ddelta -= er * TWO_PI * f * math.cos(arg)
    else:
        delta -= d.mesh_e0[m]
    return delta, ddelta, k


@nb.njit(cache=True, inline="always", _nrt=False)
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


@nb.njit(cache=True, inline="always", _nrt=False)
def row_value(dof, w, b, c, x):
    s = 0.0
    for k in range(dof.shape[2]):
        s += w[b, c, k] * x[dof[b, c, k]]
    return s


@nb.njit(cache=True, inline="always", _nrt=False)
def series_value(d, k, t):
    """Linear interpolation of torque series k at t, held at its ends."""
    x = (t - d.ts_t0[k]) / d.ts_dt[k]
    last = d.ts_len[k] - 1
    if x <= 0.0:
        return d.ts_val[k, 0]
    if x >= last:
        return d.ts_val[k, last]
    i = int(x)
    fr = x - i
    return d.ts_val[k, i] * (1.0 - fr) + d.ts_val[k, i + 1] * fr


@nb.njit(cache=True, _nrt=False, fastmath={"contract", "arcp", "nsz", "reassoc"})
def forces(t, q, v, d, f):
    """Generalised force vector f(t, q, q') into f (length n), unbalance inertia excluded."""
    n = d.n
    for i in range(n):
        s = d.f_const[i]
        for p in range(d.kc_ptr[i], d.kc_ptr[i + 1]):
            j = d.kc_idx[p]
            s -= d.kc_val[p] * (q[j] if j < n else v[j - n])
        f[i] = s
    c = 1.0
    sn = 0.0
    for r in range(d.rot_rate.shape[0]):
        if r == 0 or d.rot_rate[r] != d.rot_rate[r - 1]:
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
    c0 = 1.0
    s0 = 0.0
    for b in range(d.rb_int.shape[0]):
        x = row_value(d.rb_row_dof, d.rb_row_w, b, 0, q)
        y = row_value(d.rb_row_dof, d.rb_row_w, b, 1, q)
        z = row_value(d.rb_row_dof, d.rb_row_w, b, 2, q)
        if b == 0 or d.rb_par[b, 5] != d.rb_par[b - 1, 5] or d.rb_par[b, 6] != d.rb_par[b - 1, 6]:
            ang = d.rb_par[b, 6] + d.rb_par[b, 5] * t  # a new cage: bearings of one cage share it
            c0 = math.cos(ang)
            s0 = math.sin(ang)
        Fx, Fy, Fz, nl = contact_force_cs(x, y, z, c0, s0, d.rb_par, d.rb_int, b)
        cr = d.rb_par[b, 7]
        Fx -= cr * row_value(d.rb_row_dof, d.rb_row_w, b, 0, v)
        Fy -= cr * row_value(d.rb_row_dof, d.rb_row_w, b, 1, v)
        Fz -= d.rb_par[b, 8] * row_value(d.rb_row_dof, d.rb_row_w, b, 2, v)
        for k in range(d.rb_row_dof.shape[2]):
            f[d.rb_row_dof[b, 0, k]] += Fx * d.rb_row_w[b, 0, k]
            f[d.rb_row_dof[b, 1, k]] += Fy * d.rb_row_w[b, 1, k]
            f[d.rb_row_dof[b, 2, k]] += Fz * d.rb_row_w[b, 2, k]
    for k in range(d.ts_dof.shape[0]):
        f[d.ts_dof[k]] += series_value(d, k, t)
    for k in range(d.sp_dof.shape[0]):
        w = d.sp_w[k] + v[d.sp_dof[k]]
        f[d.sp_dof[k]] -= d.sp_k[k] * w * abs(w)


@nb.njit(cache=True, _nrt=False, inline="always")
def acceleration(t, q, v, d, a):
    """a = M^-1 f; an unbalanced body (centroid at rho from its axis, seed eqs. 14-17) couples its
    x, y, theta through the 3x3 mass block [[m, 0, -m rho s], [0, m, m rho c], [., ., J + m rho^2]]
    and feels m rho phi'^2 (c, s) and its weight's moment -m g rho c, phi = Omega t + theta + phase."""
    forces(t, q, v, d, a)
    nu = d.ub_dof.shape[0]
    for u in range(nu):
        ix = d.ub_dof[u, 0]
        iy = d.ub_dof[u, 1]
        it = d.ub_dof[u, 2]
        m = d.ub_par[u, 0]
        J = d.ub_par[u, 1]
        mr = d.ub_par[u, 2]
        th = q[it] if it >= 0 else 0.0
        dth = v[it] if it >= 0 else 0.0
        phi = d.ub_par[u, 3] * t + th + d.ub_par[u, 4]
        c = math.cos(phi)
        s = math.sin(phi)
        w = d.ub_par[u, 3] + dth
        fx = a[ix] + mr * w * w * c
        fy = a[iy] + mr * w * w * s
        if it < 0:
            a[ix] = fx
            a[iy] = fy
            continue
        ft = a[it] - mr * d.ub_par[u, 5] * c
        # Eliminate x'' and y'' from the 3x3 block: J theta'' = f_t + rho s f_x - rho c f_y.
        # Written pre-multiplied by the diagonal mass, which the loop below divides out.
        tdd = (ft + mr * (s * fx - c * fy) / m) / J
        a[ix] = fx + mr * s * tdd
        a[iy] = fy - mr * c * tdd
        a[it] = J * tdd
    for i in range(d.n):
        a[i] *= d.inv_mass[i]


@nb.njit(cache=True, _nrt=False, inline="always")
def state_derivative(t, y, d, dy):
    """First-order form y = [q, v], dy = [v, a] (the integrator contract)."""
    n = d.n
    q = y[:n]
    v = y[n:]
    for i in range(n):
        dy[i] = v[i]
    acceleration(t, q, v, d, dy[n:])


@nb.njit(cache=True, _nrt=False)
def mesh_channels(t, q, v, d, force, deflection):
    """Per mesh: force F and dynamic transmission error delta (post-pass, same law as the RHS)."""
    for m in range(d.mesh_k.shape[0]):
        delta, ddelta, k = mesh_state(d, m, t, q, v)
        force[m] = mesh_force(d, m, delta, ddelta, k)
        deflection[m] = delta


@nb.njit(cache=True, _nrt=False)
def mesh_channels_series(times, Y, d, force, deflection):
    """mesh_channels at every output sample: Y (samples, 2n) -> force, deflection (samples, meshes)."""
    n = d.n
    for s in range(times.shape[0]):
        mesh_channels(times[s], Y[s, :n], Y[s, n:], d, force[s], deflection[s])


@nb.njit(cache=True, _nrt=False)
def rolling_channels_series(times, Y, d, out):
    """Per sample and rolling bearing: force on the inner race (Fx, Fy, Fz, contact + damping, in
    the bodies' frame) and the number of loaded elements. out (samples, bearings, 4)."""
    n = d.n
    for s in range(times.shape[0]):
        q = Y[s, :n]
        v = Y[s, n:]
        for b in range(d.rb_int.shape[0]):
            x = row_value(d.rb_row_dof, d.rb_row_w, b, 0, q)
            y = row_value(d.rb_row_dof, d.rb_row_w, b, 1, q)
            z = row_value(d.rb_row_dof, d.rb_row_w, b, 2, q)
            Fx, Fy, Fz, nl = contact_force(times[s], x, y, z, d.rb_par, d.rb_int, b)
            out[s, b, 0] = Fx - d.rb_par[b, 7] * row_value(d.rb_row_dof, d.rb_row_w, b, 0, v)
            out[s, b, 1] = Fy - d.rb_par[b, 7] * row_value(d.rb_row_dof, d.rb_row_w, b, 1, v)
            out[s, b, 2] = Fz - d.rb_par[b, 8] * row_value(d.rb_row_dof, d.rb_row_w, b, 2, v)
            out[s, b, 3] = nl
