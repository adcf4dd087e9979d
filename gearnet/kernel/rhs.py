"""The compiled right-hand side: M q'' = f(t, q, q'), reading only the flat arrays of KernelData.

No Python objects, dicts or allocation inside: `work` is the caller's scratch of length n.
Compiled without numba's reference counting (`_nrt=False`: nothing here allocates), and the force
sum with fused multiply-adds and reassociation allowed (gearnet.kernel.flags: never with the
no-NaN/no-inf assumptions, so that a diverging run is still seen as one).

`forces` is the core forces (the folded linear connectors and constant torques, gravity seen from
turning frames) followed by each block of gearnet.kernel.schema.BLOCKS (the nonlinear connectors',
then the load laws'); its source is generated from that list (FORCES_SOURCE) so that a new block
needs no edit here. numba inlines every block's `apply`.
"""
from __future__ import annotations

import math

import numba as nb

from .flags import FASTMATH
from .schema import BLOCKS, UB_G, UB_INERTIA, UB_MASS, UB_MRHO, UB_PHASE, UB_SPEED, UB_THETA, UB_X, UB_Y


@nb.njit(cache=True, inline="always", _nrt=False)
def core_forces(t, q, v, d, f):
    """f = f_const - [K C] [q; v] + gravity seen from turning frames."""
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


def _forces_source() -> str:
    calls = "".join(f"    _block_{k}(t, q, v, d, f)  # {b.__name__}\n" for k, b in enumerate(BLOCKS))
    return ("def forces(t, q, v, d, f):\n"
            '    """Generalised force vector f(t, q, q\') into f (length n), unbalance inertia excluded."""\n'
            "    core_forces(t, q, v, d, f)\n" + calls)


FORCES_SOURCE = _forces_source()
globals().update({f"_block_{k}": b.apply for k, b in enumerate(BLOCKS)})
# Compiled as part of this module (numba's cache is located by its file, and gearnet.kernel drops
# the cache whenever a kernel source, the block list included, changes).
exec(compile(FORCES_SOURCE, __file__, "exec"), globals())
forces = nb.njit(cache=True, _nrt=False, fastmath=FASTMATH)(forces)  # noqa: F821 (defined by exec)


@nb.njit(cache=True, _nrt=False, inline="always")
def acceleration(t, q, v, d, a):
    """a = M^-1 f: the diagonal of M, then the Cholesky factor of the block a consistent mass couples.
    An unbalanced body (centroid at rho from its axis, Ren et al. (2015) eqs. 14-17) couples its
    x, y, theta through the 3x3 mass block [[m, 0, -m rho s], [0, m, m rho c], [., ., J + m rho^2]]
    and feels m rho phi'^2 (c, s) and its weight's moment -m g rho c, phi = Omega t + theta + phase."""
    forces(t, q, v, d, a)
    nu = d.ub_dof.shape[0]
    for u in range(nu):
        ix = d.ub_dof[u, UB_X]
        iy = d.ub_dof[u, UB_Y]
        it = d.ub_dof[u, UB_THETA]
        m = d.ub_par[u, UB_MASS]
        J = d.ub_par[u, UB_INERTIA]
        mr = d.ub_par[u, UB_MRHO]
        th = q[it] if it >= 0 else 0.0
        dth = v[it] if it >= 0 else 0.0
        phi = d.ub_par[u, UB_SPEED] * t + th + d.ub_par[u, UB_PHASE]
        c = math.cos(phi)
        s = math.sin(phi)
        w = d.ub_par[u, UB_SPEED] + dth
        fx = a[ix] + mr * w * w * c
        fy = a[iy] + mr * w * w * s
        if it < 0:
            a[ix] = fx
            a[iy] = fy
            continue
        ft = a[it] - mr * d.ub_par[u, UB_G] * c
        # Eliminate x'' and y'' from the 3x3 block: J theta'' = f_t + rho s f_x - rho c f_y.
        # Written pre-multiplied by the diagonal mass, which the loop below divides out.
        tdd = (ft + mr * (s * fx - c * fy) / m) / J
        a[ix] = fx + mr * s * tdd
        a[iy] = fy - mr * c * tdd
        a[it] = J * tdd
    for i in range(d.n):
        a[i] *= d.inv_mass[i]
    # the DOFs a consistent mass couples: L L^T a = f in place, forward then back (gearnet.assembly.mass)
    nc = d.mc_dof.shape[0]
    for r in range(nc):
        s = a[d.mc_dof[r]]
        for p in range(d.mc_lo_ptr[r], d.mc_lo_ptr[r + 1]):
            s -= d.mc_lo_val[p] * a[d.mc_dof[d.mc_lo_idx[p]]]
        a[d.mc_dof[r]] = s / d.mc_diag[r]
    for r in range(nc - 1, -1, -1):
        s = a[d.mc_dof[r]]
        for p in range(d.mc_up_ptr[r], d.mc_up_ptr[r + 1]):
            s -= d.mc_up_val[p] * a[d.mc_dof[d.mc_up_idx[p]]]
        a[d.mc_dof[r]] = s / d.mc_diag[r]


@nb.njit(cache=True, _nrt=False, inline="always")
def state_derivative(t, y, d, dy):
    """First-order form y = [q, v], dy = [v, a] (the integrator contract)."""
    n = d.n
    q = y[:n]
    v = y[n:]
    for i in range(n):
        dy[i] = v[i]
    acceleration(t, q, v, d, dy[n:])
