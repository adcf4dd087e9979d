"""Batched twin of gearnet.kernel.load_series: T(t) linearly interpolated on each lane's grid, held at
its ends. Branch-free: the interpolation at an index clamped into the grid, then the end values
selected where the scalar kernel returns them (the same values to the bit)."""
from __future__ import annotations

import numba as nb


@nb.njit(cache=True, inline="always", _nrt=False)
def apply(t, q, v, d, f, tmp):
    B = q.shape[1]
    for k in range(d.ts_dof.shape[0]):
        i = d.ts_dof[k]
        last = d.ts_len[k] - 1
        for b in range(B):
            x = (t - d.ts_t0[k, b]) / d.ts_dt[k, b]
            xc = min(max(x, 0.0), last - 1.0) if last >= 1 else 0.0
            j = int(xc)
            fr = x - j
            inner = d.ts_val[k, j, b] * (1.0 - fr) + d.ts_val[k, min(j + 1, last), b] * fr
            val = d.ts_val[k, 0, b] if x <= 0.0 else (d.ts_val[k, last, b] if x >= last else inner)
            f[i, b] += val
