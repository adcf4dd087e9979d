"""Kernel block of the speed-law torques T = -k w |w|, w = Omega + theta' (a k omega^2 generator;
gearnet.components.load_laws.SpeedSquaredTorque, docs/model.md section 8.8)."""
from __future__ import annotations

import numba as nb

from .arrays import Array

ARRAYS = (
    Array("sp_dof", "i8", ("nsp",), "theta DOF of each speed-law torque -k w |w|"),
    Array("sp_k", "f8", ("nsp",), "k, N m s^2 / rad^2"),
    Array("sp_w", "f8", ("nsp",), "nominal speed Omega, rad/s (w = Omega + theta')"),
)


@nb.njit(cache=True, inline="always", _nrt=False)
def apply(t, q, v, d, f):
    for k in range(d.sp_dof.shape[0]):
        w = d.sp_w[k] + v[d.sp_dof[k]]
        f[d.sp_dof[k]] -= d.sp_k[k] * w * abs(w)
