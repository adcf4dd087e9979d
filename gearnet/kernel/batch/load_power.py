"""Batched twin of gearnet.kernel.load_power: T = P / w, w = Omega + theta', lane by lane."""
from __future__ import annotations

import numba as nb


@nb.njit(cache=True, inline="always", _nrt=False)
def apply(t, q, v, d, f, tmp):
    B = q.shape[1]
    for k in range(d.pw_dof.shape[0]):
        i = d.pw_dof[k]
        for b in range(B):
            f[i, b] += d.pw_p[k, b] / (d.pw_w[k, b] + v[i, b])
