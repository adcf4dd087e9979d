"""Kernel block of the constant-power torques T = P / w, w = Omega + theta'
(gearnet.components.load_laws.ConstantPowerTorque, docs/model.md section 14)."""
from __future__ import annotations

import numba as nb

from .arrays import Array

ARRAYS = (
    Array("pw_dof", "i8", ("npw",), "theta DOF of each constant-power torque P / w"),
    Array("pw_p", "f8", ("npw",), "P, W (negative: braking along a positive w)"),
    Array("pw_w", "f8", ("npw",), "nominal speed Omega, rad/s (w = Omega + theta')"),
)


@nb.njit(cache=True, inline="always", _nrt=False)
def apply(t, q, v, d, f):
    for k in range(d.pw_dof.shape[0]):
        f[d.pw_dof[k]] += d.pw_p[k] / (d.pw_w[k] + v[d.pw_dof[k]])
