"""Kernel block of the torsional flexible couplings (docs/model.md section 8.6).

    phi = theta_a - theta_b,  T = k g_b(phi) + c phi'  (g_b the dead-band law; no torque, and no
    damping, inside the free play), applied as -T on body a and +T on body b.
"""
from __future__ import annotations

import numba as nb

from .arrays import Array
from .laws import dead_band, in_contact

CP_A, CP_B = 0, 1  # cp_dof columns: theta of body a, of body b
CP_K, CP_C, CP_PLAY = 0, 1, 2  # cp_par columns: N m/rad, N m s/rad, half-width of the free play (rad)
CP_NPAR = 3

ARRAYS = (
    Array("cp_dof", "i8", ("ncp", 2), "theta DOFs of the two bodies: columns CP_A, CP_B"),
    Array("cp_par", "f8", ("ncp", CP_NPAR), "columns CP_K, CP_C, CP_PLAY"),
)


@nb.njit(cache=True, inline="always", _nrt=False)
def coupling_torque(d, c, q, v):
    """(torque T transmitted from a to b, twist phi) of coupling c."""
    ia = d.cp_dof[c, CP_A]
    ib = d.cp_dof[c, CP_B]
    phi = q[ia] - q[ib]
    b = d.cp_par[c, CP_PLAY]
    if in_contact(phi, b) == 0.0:
        return 0.0, phi
    return d.cp_par[c, CP_K] * dead_band(phi, b) + d.cp_par[c, CP_C] * (v[ia] - v[ib]), phi


@nb.njit(cache=True, inline="always", _nrt=False)
def apply(t, q, v, d, f):
    for c in range(d.cp_dof.shape[0]):
        T, _ = coupling_torque(d, c, q, v)
        f[d.cp_dof[c, CP_A]] -= T
        f[d.cp_dof[c, CP_B]] += T


@nb.njit(cache=True, _nrt=False)
def coupling_channels_series(Y, d, torque, twist):
    """Per sample and coupling: the torque on body a (-T) and the twist phi. (samples, couplings)."""
    n = d.n
    for s in range(Y.shape[0]):
        for c in range(d.cp_dof.shape[0]):
            T, phi = coupling_torque(d, c, Y[s, :n], Y[s, n:])
            torque[s, c] = -T
            twist[s, c] = phi
