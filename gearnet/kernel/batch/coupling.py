"""Batched twin of gearnet.kernel.coupling: T = k g_b(phi) + c phi' outside the free play, lane by lane
(the contact test a select, no branch)."""
from __future__ import annotations

import numba as nb

from ..coupling import CP_A, CP_B, CP_C, CP_K, CP_PLAY
from ..laws import dead_band, in_contact


@nb.njit(cache=True, inline="always", _nrt=False)
def apply(t, q, v, d, f, tmp):
    B = q.shape[1]
    for c in range(d.cp_dof.shape[0]):
        ia = d.cp_dof[c, CP_A]
        ib = d.cp_dof[c, CP_B]
        for b in range(B):
            phi = q[ia, b] - q[ib, b]
            play = d.cp_par[c, CP_PLAY, b]
            T = d.cp_par[c, CP_K, b] * dead_band(phi, play) + d.cp_par[c, CP_C, b] * (v[ia, b] - v[ib, b])
            T = T if in_contact(phi, play) != 0.0 else 0.0
            f[ia, b] -= T
            f[ib, b] += T
