"""Batched twin of gearnet.kernel.rolling_tilt: the five-DOF contact law of the bearings whose rings
tilt, every lane at once. The loaded test (p > q0) is a select on the element's force, not a branch,
so that the loop over the lanes has no control flow; an element that is not loaded adds zeros (the
same sums as the scalar kernel's `continue`)."""
from __future__ import annotations

import math

import numba as nb

from ..rolling_tilt import (
    _A,
    _ACA,
    _ASA,
    _CD,
    _CL,
    _KC,
    _N,
    _SD,
    RB_AXIAL,
    RB_C0,
    RB_NC,
    RC_AXIAL,
    RC_RADIUS,
    RC_SHARE,
    RC_SIGN,
)
from .rolling_law import LAW_15, LAW_109, LAW_MIXED, law_mode, power_law, uniform_law

# rows of tmp it reads (the caller's) and writes
R_X, R_Y, R_Z, R_RX, R_RY, R_C, R_S, R_FX, R_FY, R_FZ, R_MX, R_MY = range(12)


@nb.njit(cache=True, inline="always", _nrt=False)
def _loaded_lanes(br, k, d, tmp, axial):
    """The number of lanes in which contact k at (tmp[R_C], tmp[R_S]) of bearing br is loaded."""
    B = tmp.shape[1]
    rb_par = d.rb_par
    x, y, z, rx, ry = tmp[R_X], tmp[R_Y], tmp[R_Z], tmp[R_RX], tmp[R_RY]
    c, s = tmp[R_C], tmp[R_S]
    count = 0
    for b in range(B):
        cl = rb_par[br, _CL, b]
        A = rb_par[br, _A, b]
        a = d.rb_contact[k, RC_AXIAL, b]
        R = d.rb_contact[k, RC_RADIUS, b]
        dr = (x[b] + a * ry[b]) * c[b] + (y[b] - a * rx[b]) * s[b]
        dz = z[b] + R * (rx[b] * s[b] - ry[b] * c[b]) if axial else 0.0
        asa = d.rb_contact[k, RC_SIGN, b] * rb_par[br, _ASA, b]
        p = 2.0 * (rb_par[br, _ACA, b] * dr + asa * dz) + dr * dr + dz * dz
        count += 1 if p > 2.0 * A * cl + cl * cl else 0
    return count


@nb.njit(cache=True, inline="always", _nrt=False)
def contact_force5(br, d, tmp):
    """tmp[R_FX .. R_MY] = (Fx, Fy, Fz, Mx, My) on the inner ring of five-row bearing br in every lane,
    at the displacements and tilts tmp[R_X .. R_RY], element 0 at the angle (tmp[R_C], tmp[R_S])
    (turned on in place). No damping."""
    B = tmp.shape[1]
    rb_par = d.rb_par
    Z = d.rb_int[br, 0]
    axial = d.rb_int[br, RB_AXIAL] == 1
    k0 = d.rb_int[br, RB_C0]
    k1 = k0 + d.rb_int[br, RB_NC]
    c, s = tmp[R_C], tmp[R_S]
    fx, fy, fz, mx, my = tmp[R_FX], tmp[R_FY], tmp[R_FZ], tmp[R_MX], tmp[R_MY]
    for b in range(B):
        fx[b] = 0.0
        fy[b] = 0.0
        fz[b] = 0.0
        mx[b] = 0.0
        my[b] = 0.0
    mode = uniform_law(rb_par[br, _N], True)
    for _j in range(Z):
        for k in range(k0, k1):
            if _loaded_lanes(br, k, d, tmp, axial) == 0:
                continue  # not loaded in any lane: it adds zeros
            if mode == LAW_15:  # a constant law: the loop specialised, no call left in it
                _add_contact(br, k, d, tmp, axial, LAW_15)
            elif mode == LAW_109:
                _add_contact(br, k, d, tmp, axial, LAW_109)
            else:
                _add_contact(br, k, d, tmp, axial, mode)
        for b in range(B):
            cd = rb_par[br, _CD, b]
            sd = rb_par[br, _SD, b]
            cn = c[b] * cd - s[b] * sd
            s[b] = s[b] * cd + c[b] * sd
            c[b] = cn
    for b in range(B):
        fx[b] = -fx[b]
        fy[b] = -fy[b]
        fz[b] = -fz[b]
        mx[b] = -mx[b]
        my[b] = -my[b]


@nb.njit(cache=True, inline="always", _nrt=False)
def _add_contact(br, k, d, tmp, axial, mode):
    """tmp[R_FX .. R_MY] += contact k at (tmp[R_C], tmp[R_S]) of bearing br, every lane."""
    B = tmp.shape[1]
    rb_par = d.rb_par
    rb_contact = d.rb_contact
    x, y, z, rx, ry = tmp[R_X], tmp[R_Y], tmp[R_Z], tmp[R_RX], tmp[R_RY]
    c, s = tmp[R_C], tmp[R_S]
    fx, fy, fz, mx, my = tmp[R_FX], tmp[R_FY], tmp[R_FZ], tmp[R_MX], tmp[R_MY]
    for b in range(B):
        Kc = rb_par[br, _KC, b]
        cl = rb_par[br, _CL, b]
        A = rb_par[br, _A, b]
        Bc = A + cl
        q0 = 2.0 * A * cl + cl * cl
        a = rb_contact[k, RC_AXIAL, b]
        R = rb_contact[k, RC_RADIUS, b]
        sg = rb_contact[k, RC_SIGN, b]
        cb = c[b]
        sb = s[b]
        dr = (x[b] + a * ry[b]) * cb + (y[b] - a * rx[b]) * sb
        dz = z[b] + R * (rx[b] * sb - ry[b] * cb) if axial else 0.0
        asa = sg * rb_par[br, _ASA, b]
        p = 2.0 * (rb_par[br, _ACA, b] * dr + asa * dz) + dr * dr + dz * dz
        wr = rb_par[br, _ACA, b] + dr
        wa = asa + dz
        S = math.sqrt(wr * wr + wa * wa)
        inv = 1.0 / (S * (S + Bc))
        dd = (p - q0) * S * inv
        dd = dd if p > q0 else 0.0
        n = rb_par[br, _N, b]
        f = power_law(Kc, dd, n, mode if mode != LAW_MIXED else law_mode(n, True))
        g = rb_contact[k, RC_SHARE, b] * f * (S + Bc) * inv
        g = g if p > q0 else 0.0
        gr = g * wr
        fx[b] += gr * cb
        fy[b] += gr * sb
        mx[b] -= a * sb * gr
        my[b] += a * cb * gr
        if axial:
            ga = g * wa
            fz[b] += ga
            mx[b] += R * sb * ga
            my[b] -= R * cb * ga
