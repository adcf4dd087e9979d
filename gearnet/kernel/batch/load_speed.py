"""Batched twin of gearnet.kernel.load_speed: T = -k w |w|, w = Omega + theta', lane by lane."""
from __future__ import annotations

import numba as nb


@nb.njit(cache=True, inline="always", _nrt=False)
def apply(t, q, v, d, f, tmp):
    B = q.shape[1]
    for k in range(d.sp_dof.shape[0]):
        i = d.sp_dof[k]
        for b in range(B):
            w = d.sp_w[k, b] + v[i, b]
            f[i, b] -= d.sp_k[k, b] * w * abs(w)
