"""Kernel block of the gear meshes (docs/model.md section 2): deflection, k(t), force, post-pass.

    delta = W q + runout - e(t),   F = k(t) g(delta) + c delta'   (no damping while apart)

applied as -F W^T on the generalised forces. A mesh in n slices (gearnet.components.mesh_slices)
is n rows of the same mesh, W + z_s D (D: the misalignment row, z_s: the slice centres across the
face), each with k(t) / n and c / n, the same transmission error and backlash, and its own contact:

    delta_s = delta + z_s phi,  phi = D q,  F_s = (k(t) / n) g(delta_s) + (c / n) delta_s'

applied as -(sum F_s) W^T - (sum z_s F_s) D^T; the mesh's force is sum F_s. A model built without
the slice arrays (mesh_slices empty) has one row per mesh. Arrays (nmesh meshes, rows padded to `slots`):
"""
from __future__ import annotations

import math

import numba as nb

from .arrays import Array
from .laws import dead_band, in_contact

TWO_PI = 2.0 * math.pi
TABLE_POINTS = 2048  # samples of k(tau) / k_mean over one mesh cycle
SIDE_I, SIDE_J = 0, 1  # columns of the runout arrays: gear i, gear j
RECT_SHARP, RECT_SWITCH, RECT_DOUBLE, RECT_SINGLE = range(4)  # columns of mesh_rect
RECT_NPAR = 4

ARRAYS = (
    Array("mesh_dof", "i8", ("nmesh", "slots"), "DOF indices of the deflection row W"),
    Array("mesh_w", "f8", ("nmesh", "slots"), "coefficients of W (delta = sum w q[dof])"),
    Array("mesh_k", "f8", ("nmesh",), "mean stiffness, N/m"),
    Array("mesh_c", "f8", ("nmesh",), "damping, N s/m"),
    Array("mesh_freq", "f8", ("nmesh",), "mesh frequency, Hz"),
    Array("mesh_phase", "f8", ("nmesh",), "mesh-cycle lag in [0, 1), cycles (planet phasing)"),
    Array("mesh_table", "f8", ("nmesh", TABLE_POINTS), "k(tau) / k_mean, tau = i / TABLE_POINTS"),
    Array("mesh_rect", "f8", ("nmesh", RECT_NPAR),
          "sharp rectangular wave: columns RECT_SHARP (1: k from the wave, not the table), RECT_SWITCH "
          "(tau of the double-to-single switch, eps - 1), RECT_DOUBLE, RECT_SINGLE (k / k_mean)"),
    Array("mesh_e0", "f8", ("nmesh",), "mean transmission error e0, m"),
    Array("mesh_er", "f8", ("nmesh",), "transmission-error amplitude e_r, m"),
    Array("mesh_ephase", "f8", ("nmesh",), "transmission-error phase, rad"),
    Array("mesh_backlash", "f8", ("nmesh",), "backlash b of g(x), m"),
    Array("mesh_ro_amp", "f8", ("nmesh", 2), "runout of gear i, j along n (signed), m: delta += a cos(w t + p)"),
    Array("mesh_ro_w", "f8", ("nmesh", 2), "runout angular rate relative to the frame, rad/s"),
    Array("mesh_ro_phase", "f8", ("nmesh", 2), "runout phase, rad"),
    Array("mesh_slices", "i8", ("nmesh",), "slices n across the face (1: the single row W)"),
    Array("mesh_slice_z", "f8", ("nmesh", "max_slices"), "slice centres z_s from the face centre, m"),
    Array("mesh_tilt_dof", "i8", ("nmesh", "tilt_slots"), "DOF indices of the misalignment row D (phi = D q)"),
    Array("mesh_tilt_w", "f8", ("nmesh", "tilt_slots"), "coefficients of D, rad per unit DOF"),
)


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
    if d.mesh_rect[m, RECT_SHARP] != 0.0:
        # the true rectangular wave: double contact for tau in [0, eps - 1), single for the rest
        if tau < d.mesh_rect[m, RECT_SWITCH]:
            k = d.mesh_k[m] * d.mesh_rect[m, RECT_DOUBLE]
        else:
            k = d.mesh_k[m] * d.mesh_rect[m, RECT_SINGLE]
    else:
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


@nb.njit(cache=True, _nrt=False)
def next_breakpoint(d, t):
    """The first contact change after t (strictly) of any mesh with the sharp rectangular wave:
    tau = f t - phase crosses an integer (single to double contact) or an integer + (eps - 1)
    (double to single); the mesh frequency is the nominal one, so the instants are known in
    advance. inf when no mesh has a sharp wave."""
    best = math.inf
    for m in range(d.mesh_k.shape[0]):
        if d.mesh_rect[m, RECT_SHARP] == 0.0:
            continue
        f = d.mesh_freq[m]
        if f <= 0.0:
            continue
        x = f * t - d.mesh_phase[m]
        n = math.floor(x)
        sw = d.mesh_rect[m, RECT_SWITCH]
        tb = math.inf
        for cand in (n + sw, n + 1.0, n + 1.0 + sw, n + 2.0):  # the first instant after t
            tc = (cand + d.mesh_phase[m]) / f
            if tc > t:
                tb = tc
                break
        if tb < best:
            best = tb
    return best


@nb.njit(cache=True, inline="always", _nrt=False)
def mesh_force(d, m, delta, ddelta, k):
    """F = k g(delta) + c delta'; no force (and no damping) while the teeth are apart."""
    b = d.mesh_backlash[m]
    if in_contact(delta, b) == 0.0:
        return 0.0
    return k * dead_band(delta, b) + d.mesh_c[m] * ddelta


@nb.njit(cache=True, inline="always", _nrt=False)
def n_slices(d, m):
    """The slices of mesh m: 1 where the model has no slice arrays."""
    return d.mesh_slices[m] if m < d.mesh_slices.shape[0] else 1


@nb.njit(cache=True, inline="always", _nrt=False)
def misalignment(d, m, q, v):
    """(phi, phi') = D q, D v of mesh m: the rate at which the deflection changes across the face."""
    phi = 0.0
    dphi = 0.0
    for s in range(d.mesh_tilt_dof.shape[1]):
        j = d.mesh_tilt_dof[m, s]
        w = d.mesh_tilt_w[m, s]
        phi += w * q[j]
        dphi += w * v[j]
    return phi, dphi


@nb.njit(cache=True, inline="always", _nrt=False)
def slice_force(d, m, s, delta, ddelta, k, phi, dphi):
    """F_s = (k / n) g(delta + z_s phi) + (c / n) (delta' + z_s phi') of slice s; 0 while apart."""
    share = 1.0 / d.mesh_slices[m]
    z = d.mesh_slice_z[m, s]
    x = delta + z * phi
    b = d.mesh_backlash[m]
    if in_contact(x, b) == 0.0:
        return 0.0
    return share * (k * dead_band(x, b) + d.mesh_c[m] * (ddelta + z * dphi))


@nb.njit(cache=True, inline="always", _nrt=False)
def mesh_total(d, m, delta, ddelta, k, q, v):
    """(F, sum z_s F_s) of mesh m: the force of its single row, or the sum of its slices and their
    moment about the face centre (0 for a single row)."""
    if n_slices(d, m) <= 1:
        return mesh_force(d, m, delta, ddelta, k), 0.0
    phi, dphi = misalignment(d, m, q, v)
    F = 0.0
    Fz = 0.0
    for s in range(d.mesh_slices[m]):
        Fs = slice_force(d, m, s, delta, ddelta, k, phi, dphi)
        F += Fs
        Fz += d.mesh_slice_z[m, s] * Fs
    return F, Fz


@nb.njit(cache=True, inline="always", _nrt=False)
def apply(t, q, v, d, f):
    for m in range(d.mesh_k.shape[0]):
        delta, ddelta, k = mesh_state(d, m, t, q, v)
        F, Fz = mesh_total(d, m, delta, ddelta, k, q, v)
        if Fz != 0.0:
            for s in range(d.mesh_tilt_dof.shape[1]):
                f[d.mesh_tilt_dof[m, s]] -= Fz * d.mesh_tilt_w[m, s]
        for s in range(d.mesh_dof.shape[1]):
            f[d.mesh_dof[m, s]] -= F * d.mesh_w[m, s]


@nb.njit(cache=True, _nrt=False)
def mesh_channels(t, q, v, d, force, deflection):
    """Per mesh: force F (the sum of its slices) and dynamic transmission error delta (at the face
    centre) (post-pass, same law as the RHS)."""
    for m in range(d.mesh_k.shape[0]):
        delta, ddelta, k = mesh_state(d, m, t, q, v)
        force[m] = mesh_total(d, m, delta, ddelta, k, q, v)[0]
        deflection[m] = delta


@nb.njit(cache=True, _nrt=False)
def face_load_series(times, Y, d, factor):
    """K_Hbeta = max_s F_s / (sum_s F_s / n) of each mesh in slices at every output sample (samples,
    meshes); left as it is (NaN from the caller) where the mesh has one slice or carries no load."""
    n = d.n
    for i in range(times.shape[0]):
        q = Y[i, :n]
        v = Y[i, n:]
        for m in range(d.mesh_k.shape[0]):
            ns = n_slices(d, m)
            if ns <= 1:
                continue
            delta, ddelta, k = mesh_state(d, m, times[i], q, v)
            phi, dphi = misalignment(d, m, q, v)
            total = 0.0
            top = -math.inf
            for s in range(ns):
                Fs = slice_force(d, m, s, delta, ddelta, k, phi, dphi)
                total += Fs
                if Fs > top:
                    top = Fs
            if total > 0.0:
                factor[i, m] = top * ns / total


@nb.njit(cache=True, _nrt=False, nogil=True)
def mesh_channels_series(times, Y, d, force, deflection):
    """mesh_channels at every output sample: Y (samples, 2n) -> force, deflection (samples, meshes)."""
    n = d.n
    for s in range(times.shape[0]):
        mesh_channels(times[s], Y[s, :n], Y[s, n:], d, force[s], deflection[s])
