"""Compiled rolling-element bearing forces for many bearings, read from flat arrays.

Same law as the reference gearnet.rolling (checked against it in tests/test_rolling.py); no
allocation and no Python objects inside, so these functions can be called from the compiled
right-hand side.

Array layout, bearing b of nb:
  rb_dof[b, 0:3]  int64  DOF indices of the inner body's x, y, z
  rb_dof[b, 3:6]  int64  DOF indices of the outer body's x, y, z
                  (-1 where absent or ground: that coordinate is 0 and receives no force;
                  a bearing with no z DOFs is purely radial in the state, z = 0)
  rb_int[b, 0]    int64  Z, number of rolling elements
  rb_par[b, :]    float64 [Kc, n, clearance, alpha0, A, cage_speed, cage_phase, c_radial, c_axial]
                  (columns RB_KC .. RB_CA below); Kc N/m^n, n = 1.5 (ball) or 10/9 (roller),
                  clearance c_r m, alpha0 rad, A m, cage speed rad/s and phase rad, the
                  cage speed relative to the frame of the DOFs (for a planet bearing in the carrier
                  frame: relative to the carrier), dampings N s/m.

d = inner - outer (x, y, z) from q, d' likewise from v. Element j of Z sits at
phi_j = cage_phase + cage_speed t + 2 pi j / Z. The force on the inner body is

  F = -sum_j f_j (cos a'_j cos phi_j, cos a'_j sin phi_j, sin a'_j) - (c_r x', c_r y', c_a z'),

added at the inner DOFs and subtracted at the outer DOFs. The damping is a simple linear viscous
model on the relative velocity, acting whether or not elements are loaded (no contact damping
law per element).

Implementation notes: cos/sin phi_j come from a rotation recurrence (3 trig calls per bearing,
none per element); a bearing whose every element is clear is skipped after one square root; an
element is tested unloaded before any square root (S^2 <= (A + c_r)^2); one division per loaded
element;
delta = [S^2 - (A + c_r)^2] / (S + A + c_r) avoids the cancellation of S - A - c_r;
delta^1.5 = delta sqrt(delta) when n == 1.5, pow otherwise.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

TWO_PI = 2.0 * math.pi

RB_KC = 0
RB_N = 1
RB_CLEARANCE = 2
RB_ALPHA0 = 3
RB_A = 4
RB_CAGE_SPEED = 5
RB_CAGE_PHASE = 6
RB_CR = 7
RB_CA = 8
RB_ACA = 9     # A cos(alpha0), precomputed
RB_ASA = 10    # A sin(alpha0)
RB_CD = 11     # cos and sin of the pitch 2 pi / Z
RB_SD = 12
RB_NPAR = 13

# rolling_channels columns
CH_FX = 0
CH_FY = 1
CH_FZ = 2
CH_NLOADED = 3


def pack_rb_par(Kc, n, clearance, alpha0, A, cage_speed, cage_phase=0.0, c_radial=0.0, c_axial=0.0, *, Z):
    """One rb_par row (Python helper for the assembler; not for the hot loop). The trailing
    columns are constants precomputed so that the kernel spends no trig on them."""
    return np.array([Kc, n, clearance, alpha0, A, cage_speed, cage_phase, c_radial, c_axial,
                     A * math.cos(alpha0), A * math.sin(alpha0), math.cos(2 * math.pi / Z), math.sin(2 * math.pi / Z)],
                    dtype=np.float64)


@nb.njit(cache=True, inline="always")
def _relative(rb_dof, b, x):
    """(dx, dy, dz) = inner - outer from the state vector x (q or v)."""
    i0 = rb_dof[b, 0]
    i1 = rb_dof[b, 1]
    i2 = rb_dof[b, 2]
    o0 = rb_dof[b, 3]
    o1 = rb_dof[b, 4]
    o2 = rb_dof[b, 5]
    dx = (x[i0] if i0 >= 0 else 0.0) - (x[o0] if o0 >= 0 else 0.0)
    dy = (x[i1] if i1 >= 0 else 0.0) - (x[o1] if o1 >= 0 else 0.0)
    dz = (x[i2] if i2 >= 0 else 0.0) - (x[o2] if o2 >= 0 else 0.0)
    return dx, dy, dz


@nb.njit(cache=True, inline="always")
def _apply(rb_dof, b, f, Fx, Fy, Fz):
    """f[inner] += F, f[outer] -= F."""
    i = rb_dof[b, 0]
    if i >= 0:
        f[i] += Fx
    i = rb_dof[b, 1]
    if i >= 0:
        f[i] += Fy
    i = rb_dof[b, 2]
    if i >= 0:
        f[i] += Fz
    i = rb_dof[b, 3]
    if i >= 0:
        f[i] -= Fx
    i = rb_dof[b, 4]
    if i >= 0:
        f[i] -= Fy
    i = rb_dof[b, 5]
    if i >= 0:
        f[i] -= Fz


@nb.njit(cache=True, inline="always")
def _alpha_terms(A, a0):
    """(A cos a0, A sin a0); no trig for a0 = 0, one sin otherwise (0 <= a0 < pi/2)."""
    if a0 == 0.0:
        return A, 0.0
    sa0 = math.sin(a0)
    return A * math.sqrt(1.0 - sa0 * sa0), A * sa0


@nb.njit(cache=True, inline="always")
def _angles(rb_par, b, t, Z):
    """cos, sin of the first element's angle and of the pitch 2 pi / Z (3 trig calls; the pitch
    from its half angle: cos = 1 - 2 sin^2(pi/Z), sin = 2 sin(pi/Z) cos(pi/Z))."""
    ang = rb_par[b, RB_CAGE_PHASE] + rb_par[b, RB_CAGE_SPEED] * t
    sh = math.sin(math.pi / Z)
    return (math.cos(ang), math.sin(ang), 1.0 - 2.0 * sh * sh, 2.0 * sh * math.sqrt(1.0 - sh * sh))


@nb.njit(cache=True, inline="always")
def _all_clear(x, y, Aca, pz, q0):
    """True if no element can be loaded whatever its angle: S^2 - A^2 = (r + A cos a0)^2 - (A cos a0)^2
    + pz is largest at r = |(x, y)| (A cos a0 >= 0), so compare that bound with (A + c_r)^2 - A^2."""
    R = math.sqrt(x * x + y * y)
    return (2.0 * Aca + R) * R + pz <= q0


@nb.njit(cache=True, inline="always")
def contact_force(t, x, y, z, rb_par, rb_int, b):
    """Contact force (Fx, Fy, Fz) on the inner ring of bearing b at relative displacement
    (x, y, z), and the number of loaded elements. No damping."""
    ang = rb_par[b, RB_CAGE_PHASE] + rb_par[b, RB_CAGE_SPEED] * t
    return contact_force_cs(x, y, z, math.cos(ang), math.sin(ang), rb_par, rb_int, b)


@nb.njit(cache=True, inline="always")
def contact_force_cs(x, y, z, c, s, rb_par, rb_int, b):
    """contact_force with the first element's angle given as (cos, sin): bearings that share a
    cage (the two rows of a pair, the planets' bearings) share these two trig calls."""
    Kc = rb_par[b, RB_KC]
    n = rb_par[b, RB_N]
    cl = rb_par[b, RB_CLEARANCE]
    a0 = rb_par[b, RB_ALPHA0]
    A = rb_par[b, RB_A]
    Z = rb_int[b, 0]
    Aca = rb_par[b, RB_ACA]
    Asa = rb_par[b, RB_ASA]
    B = A + cl
    q0 = 2.0 * A * cl + cl * cl           # (A + c)^2 - A^2
    wa = Asa + z                          # axial component of the centre line, same for all j
    pz = 2.0 * Asa * z + z * z            # its share of S^2 - A^2
    if _all_clear(x, y, Aca, pz, q0):
        return 0.0, 0.0, 0.0, 0
    wa2 = wa * wa
    cd = rb_par[b, RB_CD]
    sd = rb_par[b, RB_SD]
    is15 = n == 1.5
    sx = 0.0                              # sum f_j cos a'_j cos phi_j
    sy = 0.0
    sz = 0.0
    nl = 0
    if a0 == 0.0 and z == 0.0:
        # Radial bearing without axial offset: S = A + r exactly, delta = r - c_r, a'_j = 0.
        inv_n = 1.0 / 9.0 if n == 10.0 / 9.0 else n - 1.0
        for j in range(Z):
            d = x * c + y * s - cl
            if d > 0.0:
                if is15:
                    fj = Kc * d * math.sqrt(d)
                elif n == 10.0 / 9.0:
                    fj = Kc * d * math.exp(math.log(d) * inv_n)  # d^(10/9), cheaper than pow
                else:
                    fj = Kc * d ** n
                sx += fj * c
                sy += fj * s
                nl += 1
            cn = c * cd - s * sd
            s = s * cd + c * sd
            c = cn
        return -sx, -sy, 0.0, nl
    for j in range(Z):
        r = x * c + y * s
        p = 2.0 * Aca * r + r * r + pz   # S^2 - A^2
        if p > q0:                        # S > A + c_r: loaded
            wr = Aca + r
            S = math.sqrt(wr * wr + wa2)
            inv = 1.0 / (S * (S + B))
            d = (p - q0) * S * inv        # = (S^2 - (A + c_r)^2) / (S + A + c_r)
            if is15:
                fj = Kc * d * math.sqrt(d)
            else:
                fj = Kc * d ** n
            g = fj * (S + B) * inv        # = f_j / S
            sz += g * wa
            g *= wr
            sx += g * c
            sy += g * s
            nl += 1
        cn = c * cd - s * sd
        s = s * cd + c * sd
        c = cn
    return -sx, -sy, -sz, nl


@nb.njit(cache=True)
def rolling_forces(t, q, v, rb_dof, rb_par, rb_int, f):
    """Add every bearing's contact + viscous force to f (inner DOFs +F, outer DOFs -F)."""
    for b in range(rb_int.shape[0]):
        x, y, z = _relative(rb_dof, b, q)
        vx, vy, vz = _relative(rb_dof, b, v)
        Fx, Fy, Fz, nl = contact_force(t, x, y, z, rb_par, rb_int, b)
        cr = rb_par[b, RB_CR]
        ca = rb_par[b, RB_CA]
        _apply(rb_dof, b, f, Fx - cr * vx, Fy - cr * vy, Fz - ca * vz)


@nb.njit(cache=True)
def rolling_channels(t, q, v, rb_dof, rb_par, rb_int, out):
    """Post-pass: out[b] = (Fx, Fy, Fz, number of loaded elements), F the total force (contact +
    damping) the bearing applies to its inner body, i.e. exactly what rolling_forces adds there.
    Pass v = zeros for the contact force alone."""
    for b in range(rb_int.shape[0]):
        x, y, z = _relative(rb_dof, b, q)
        vx, vy, vz = _relative(rb_dof, b, v)
        Fx, Fy, Fz, nl = contact_force(t, x, y, z, rb_par, rb_int, b)
        out[b, CH_FX] = Fx - rb_par[b, RB_CR] * vx
        out[b, CH_FY] = Fy - rb_par[b, RB_CR] * vy
        out[b, CH_FZ] = Fz - rb_par[b, RB_CA] * vz
        out[b, CH_NLOADED] = nl


@nb.njit(cache=True)
def rolling_channels_series(times, Q, V, rb_dof, rb_par, rb_int, out):
    """rolling_channels at every output sample: Q, V (samples, n) -> out (samples, nb, 4)."""
    for k in range(times.shape[0]):
        rolling_channels(times[k], Q[k], V[k], rb_dof, rb_par, rb_int, out[k])


@nb.njit(cache=True)
def rolling_tangent(t, q, rb_dof, rb_par, rb_int, K):
    """K[b] = -dF/dd (3x3, symmetric) of bearing b's contact force, d = inner - outer (analytic;
    damping excluded: it is diag(c_r, c_r, c_a) on d'). Stamp it as
    +K at (inner, inner) and (outer, outer), -K at (inner, outer) and (outer, inner).

    Per loaded element, u = (w_r, w_a) / S, J = [[cos phi, sin phi, 0], [0, 0, 1]]:
    K += n Kc delta^(n-1) (J^T u)(J^T u)^T + f J^T (I - u u^T) J / S.
    """
    for b in range(rb_int.shape[0]):
        x, y, z = _relative(rb_dof, b, q)
        Kc = rb_par[b, RB_KC]
        n = rb_par[b, RB_N]
        cl = rb_par[b, RB_CLEARANCE]
        a0 = rb_par[b, RB_ALPHA0]
        A = rb_par[b, RB_A]
        Z = rb_int[b, 0]
        Aca, Asa = _alpha_terms(A, a0)
        B = A + cl
        q0 = 2.0 * A * cl + cl * cl
        wa = Asa + z
        pz = 2.0 * Asa * z + z * z
        kxx = 0.0
        kxy = 0.0
        kyy = 0.0
        kxz = 0.0
        kyz = 0.0
        kzz = 0.0
        c, s, cd, sd = _angles(rb_par, b, t, Z)
        if _all_clear(x, y, Aca, pz, q0):
            Z = 0
        for j in range(Z):
            r = x * c + y * s
            p = 2.0 * Aca * r + r * r + pz
            if p > q0:
                wr = Aca + r
                S = math.sqrt(wr * wr + wa * wa)
                d = (p - q0) / (S + B)
                if n == 1.5:
                    sq = math.sqrt(d)
                    fj = Kc * d * sq
                    dfj = 1.5 * Kc * sq
                else:
                    dn1 = d ** (n - 1.0)
                    fj = Kc * dn1 * d
                    dfj = n * Kc * dn1
                ur = wr / S
                ua = wa / S
                # radial-radial, radial-axial, axial-axial entries in the (w_r, w_a) plane
                krr = dfj * ur * ur + fj * (1.0 - ur * ur) / S
                kra = dfj * ur * ua - fj * ur * ua / S
                kaa = dfj * ua * ua + fj * (1.0 - ua * ua) / S
                kxx += krr * c * c
                kxy += krr * c * s
                kyy += krr * s * s
                kxz += kra * c
                kyz += kra * s
                kzz += kaa
            cn = c * cd - s * sd
            s = s * cd + c * sd
            c = cn
        K[b, 0, 0] = kxx
        K[b, 0, 1] = kxy
        K[b, 1, 0] = kxy
        K[b, 1, 1] = kyy
        K[b, 0, 2] = kxz
        K[b, 2, 0] = kxz
        K[b, 1, 2] = kyz
        K[b, 2, 1] = kyz
        K[b, 2, 2] = kzz
