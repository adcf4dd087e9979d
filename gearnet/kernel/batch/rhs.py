"""Batched twin of gearnet.kernel.rhs: M q'' = f(t, q, q') for B lanes at once, q and v (n, B).

Every statement of the scalar right-hand side that reads q[j] or an f8 parameter is a loop over the
lanes b, the innermost and contiguous index, so that the compiler vectorises it; `tmp` (NTMP, B)
is the scratch of the blocks' per-item temporaries. `forces` is generated from
gearnet.kernel.schema.BLOCKS like the scalar one: each block module must have its batched twin of
the same name in this package (gearnet.kernel.batch.<name>, its `apply(t, q, v, d, f, tmp)`), or
this module does not import. Same compiler flags as the scalar kernel (fastmath without the
no-NaN/no-inf assumptions).
"""
from __future__ import annotations

import importlib
import math

import numba as nb

from ..flags import FASTMATH
from ..schema import BLOCKS, UB_G, UB_INERTIA, UB_MASS, UB_MRHO, UB_PHASE, UB_SPEED, UB_THETA, UB_X, UB_Y

TWINS = tuple(importlib.import_module(f"{__package__}.{b.__name__.rsplit('.', 1)[1]}") for b in BLOCKS)
R_ROT_C, R_ROT_S = 0, 1  # rows of tmp for the turning frames' trig
NTMP = max([2] + [getattr(t, "NTMP", 0) for t in TWINS])
JIT = dict(cache=True, _nrt=False, error_model="numpy")


@nb.njit(inline="always", fastmath=FASTMATH, **JIT)
def _any_differs(x, y):
    for b in range(x.shape[0]):
        if x[b] != y[b]:
            return True
    return False


@nb.njit(inline="always", fastmath=FASTMATH, **JIT)
def core_forces(t, q, v, d, f, tmp):
    """f = f_const - [K C] [q; v] + gravity seen from turning frames, every lane."""
    n = d.n
    B = q.shape[1]
    for i in range(n):
        for b in range(B):
            f[i, b] = d.f_const[i, b]
        for p in range(d.kc_ptr[i], d.kc_ptr[i + 1]):
            j = d.kc_idx[p]
            if j < n:
                for b in range(B):
                    f[i, b] -= d.kc_val[p, b] * q[j, b]
            else:
                for b in range(B):
                    f[i, b] -= d.kc_val[p, b] * v[j - n, b]
    c = tmp[R_ROT_C]
    sn = tmp[R_ROT_S]
    for r in range(d.rot_rate.shape[0]):
        if r == 0 or _any_differs(d.rot_rate[r], d.rot_rate[r - 1]):
            for b in range(B):  # equal rates share their trig (a lane's equal rates give equal bits)
                a = d.rot_rate[r, b] * t
                c[b] = math.cos(a)
                sn[b] = math.sin(a)
        ix = d.rot_dof[r, 0]
        iy = d.rot_dof[r, 1]
        for b in range(B):
            fx = d.rot_f0[r, 0, b]
            fy = d.rot_f0[r, 1, b]
            f[ix, b] += c[b] * fx + sn[b] * fy
            f[iy, b] += -sn[b] * fx + c[b] * fy


def _forces_source() -> str:
    calls = "".join(f"    _block_{k}(t, q, v, d, f, tmp)  # {t.__name__}\n" for k, t in enumerate(TWINS))
    return ("def forces(t, q, v, d, f, tmp):\n"
            '    """Generalised forces f(t, q, q\') (n, B), unbalance inertia excluded."""\n'
            "    core_forces(t, q, v, d, f, tmp)\n" + calls)


FORCES_SOURCE = _forces_source()
globals().update({f"_block_{k}": t.apply for k, t in enumerate(TWINS)})
exec(compile(FORCES_SOURCE, __file__, "exec"), globals())
forces = nb.njit(fastmath=FASTMATH, **JIT)(forces)  # noqa: F821 (defined by exec)


@nb.njit(inline="always", **JIT)
def acceleration(t, q, v, d, a, tmp):
    """a = M^-1 f, every lane: gearnet.kernel.rhs.acceleration's unbalance, diagonal mass and the
    consistent mass's Cholesky solve, the lane the inner loop."""
    forces(t, q, v, d, a, tmp)
    B = q.shape[1]
    for u in range(d.ub_dof.shape[0]):
        ix = d.ub_dof[u, UB_X]
        iy = d.ub_dof[u, UB_Y]
        it = d.ub_dof[u, UB_THETA]
        for b in range(B):
            m = d.ub_par[u, UB_MASS, b]
            J = d.ub_par[u, UB_INERTIA, b]
            mr = d.ub_par[u, UB_MRHO, b]
            th = q[it, b] if it >= 0 else 0.0
            dth = v[it, b] if it >= 0 else 0.0
            phi = d.ub_par[u, UB_SPEED, b] * t + th + d.ub_par[u, UB_PHASE, b]
            c = math.cos(phi)
            s = math.sin(phi)
            w = d.ub_par[u, UB_SPEED, b] + dth
            fx = a[ix, b] + mr * w * w * c
            fy = a[iy, b] + mr * w * w * s
            if it < 0:
                a[ix, b] = fx
                a[iy, b] = fy
            else:
                ft = a[it, b] - mr * d.ub_par[u, UB_G, b] * c
                tdd = (ft + mr * (s * fx - c * fy) / m) / J
                a[ix, b] = fx + mr * s * tdd
                a[iy, b] = fy - mr * c * tdd
                a[it, b] = J * tdd
    for i in range(d.n):
        for b in range(B):
            a[i, b] *= d.inv_mass[i, b]
    nc = d.mc_dof.shape[0]
    for r in range(nc):
        dr = d.mc_dof[r]
        for p in range(d.mc_lo_ptr[r], d.mc_lo_ptr[r + 1]):
            col = d.mc_dof[d.mc_lo_idx[p]]
            for b in range(B):
                a[dr, b] -= d.mc_lo_val[p, b] * a[col, b]
        for b in range(B):
            a[dr, b] = a[dr, b] / d.mc_diag[r, b]
    for r in range(nc - 1, -1, -1):
        dr = d.mc_dof[r]
        for p in range(d.mc_up_ptr[r], d.mc_up_ptr[r + 1]):
            col = d.mc_dof[d.mc_up_idx[p]]
            for b in range(B):
                a[dr, b] -= d.mc_up_val[p, b] * a[col, b]
        for b in range(B):
            a[dr, b] = a[dr, b] / d.mc_diag[r, b]
