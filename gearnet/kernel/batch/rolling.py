"""Batched twin of gearnet.kernel.rolling: the rolling bearings' contact forces plus linear damping,
every lane at once (rows of `tmp` hold each lane's displacements, cage angle and sums).

The scalar block's branches become masks: a lane whose bearing is all clear (the scalar kernel skips
it) and an element that is not loaded add zeros through a select; the radial shortcut (alpha0 = 0,
z = 0) is taken for a bearing where every lane has it, the general law where none has, and both
with a per-lane select where the lanes differ. Same operations in the same order as the scalar
kernel, lane by lane.
"""
from __future__ import annotations

import math

import numba as nb

from ..rolling import (
    RB_A,
    RB_ACA,
    RB_ALPHA0,
    RB_ASA,
    RB_CA,
    RB_CAGE_PHASE,
    RB_CAGE_SPEED,
    RB_CD,
    RB_CLEARANCE,
    RB_CR,
    RB_CT,
    RB_KC,
    RB_N,
    RB_ROWS,
    RB_SD,
    RB_Z,
)
from ..rolling_tilt import RB_TILT
from .rolling_law import LAW_15, LAW_109, LAW_MIXED, LAW_POW, law_mode, power_law, uniform_law
from .rolling_tilt import R_C, R_FX, R_FY, R_FZ, R_MX, R_MY, R_RX, R_RY, R_S, R_X, R_Y, R_Z, contact_force5

R_C0, R_S0, R_V, R_CLEAR, R_RADIAL = range(12, 17)  # rows of tmp past rolling_tilt's
NTMP = 17
ROWS_TMP = (R_X, R_Y, R_Z, R_RX, R_RY)  # the tmp row of each row ROW_X .. ROW_RY of d
FORCE_TMP = (R_FX, R_FY, R_FZ, R_MX, R_MY)


@nb.njit(cache=True, inline="always", _nrt=False)
def row_values(d, br, r, x, out):
    """out = row r of bearing br applied to x (q or v), every lane."""
    B = x.shape[1]
    for b in range(B):
        out[b] = 0.0
    for k in range(d.rb_row_dof.shape[2]):
        j = d.rb_row_dof[br, r, k]
        for b in range(B):
            out[b] += d.rb_row_w[br, r, k, b] * x[j, b]


@nb.njit(cache=True, inline="always", _nrt=False)
def _clear_bound(x, y, Aca, pz, q0):
    """gearnet.kernel.rolling._all_clear: no element can be loaded whatever its angle."""
    R = math.sqrt(x * x + y * y)
    return (2.0 * Aca + R) * R + pz <= q0


@nb.njit(cache=True, inline="always", _nrt=False)
def contact_force3(br, d, tmp):
    """tmp[R_FX .. R_FZ] = the contact force on the inner ring of three-row bearing br in every lane,
    at tmp[R_X .. R_Z], element 0 at (tmp[R_C], tmp[R_S]) (turned on in place). No damping."""
    B = tmp.shape[1]
    p_ = d.rb_par
    Z = d.rb_int[br, RB_Z]
    two_rows = d.rb_int[br, RB_ROWS] == 2
    x, y, z = tmp[R_X], tmp[R_Y], tmp[R_Z]
    c, s = tmp[R_C], tmp[R_S]
    sx, sy, sz = tmp[R_FX], tmp[R_FY], tmp[R_FZ]
    clear, radial = tmp[R_CLEAR], tmp[R_RADIAL]
    n_clear = 0
    n_radial = 0
    for b in range(B):
        A = p_[br, RB_A, b]
        cl = p_[br, RB_CLEARANCE, b]
        Asa = p_[br, RB_ASA, b]
        Aca = p_[br, RB_ACA, b]
        q0 = 2.0 * A * cl + cl * cl
        zb = z[b]
        cb = _clear_bound(x[b], y[b], Aca, 2.0 * Asa * zb + zb * zb, q0) and \
            (not two_rows or _clear_bound(x[b], y[b], Aca, -2.0 * Asa * zb + zb * zb, q0))
        clear[b] = 1.0 if cb else 0.0
        n_clear += 1 if cb else 0
        rad = p_[br, RB_ALPHA0, b] == 0.0 and zb == 0.0
        radial[b] = 1.0 if rad else 0.0
        n_radial += 1 if rad else 0
        sx[b] = 0.0
        sy[b] = 0.0
        sz[b] = 0.0
    if n_clear == B:
        return
    mode_r = uniform_law(p_[br, RB_N], True)   # the radial shortcut takes exp-log for 10/9
    mode_g = uniform_law(p_[br, RB_N], False)  # the general law pow
    any_general = n_radial < B
    any_radial = n_radial > 0
    for _j in range(Z):
        if _loaded_lanes(br, d, tmp, two_rows) == 0:
            pass  # no lane loads it: it adds zeros
        elif mode_r == LAW_15 and mode_g == LAW_15:  # constant laws: the loop specialised, no call left in it
            _add_element(br, d, tmp, two_rows, any_radial, any_general, LAW_15, LAW_15)
        elif mode_r == LAW_109 and mode_g == LAW_POW:
            _add_element(br, d, tmp, two_rows, any_radial, any_general, LAW_109, LAW_POW)
        else:
            _add_element(br, d, tmp, two_rows, any_radial, any_general, mode_r, mode_g)
        for b in range(B):
            cd = p_[br, RB_CD, b]
            sd = p_[br, RB_SD, b]
            cn = c[b] * cd - s[b] * sd
            s[b] = s[b] * cd + c[b] * sd
            c[b] = cn
    for b in range(B):
        sx[b] = -sx[b]
        sy[b] = -sy[b]
        sz[b] = -sz[b]


@nb.njit(cache=True, inline="always", _nrt=False)
def _loaded_lanes(br, d, tmp, two_rows):
    """The number of lanes in which the element at (tmp[R_C], tmp[R_S]) of three-row bearing br is
    loaded (the scalar kernel's tests, before any square root)."""
    B = tmp.shape[1]
    p_ = d.rb_par
    x, y, z = tmp[R_X], tmp[R_Y], tmp[R_Z]
    c, s = tmp[R_C], tmp[R_S]
    clear, radial = tmp[R_CLEAR], tmp[R_RADIAL]
    count = 0
    for b in range(B):
        cl = p_[br, RB_CLEARANCE, b]
        A = p_[br, RB_A, b]
        Aca = p_[br, RB_ACA, b]
        Asa = p_[br, RB_ASA, b]
        q0 = 2.0 * A * cl + cl * cl
        zb = z[b]
        r = x[b] * c[b] + y[b] * s[b]
        rad = r - cl > 0.0
        gen = 2.0 * Aca * r + r * r + (2.0 * Asa * zb + zb * zb) > q0 or \
            (two_rows and 2.0 * Aca * r + r * r + (-2.0 * Asa * zb + zb * zb) > q0)
        loaded = (rad if radial[b] != 0.0 else gen) and clear[b] == 0.0
        count += 1 if loaded else 0
    return count


@nb.njit(cache=True, inline="always", _nrt=False)
def _add_element(br, d, tmp, two_rows, any_radial, any_general, mode_r, mode_g):
    """tmp[R_FX .. R_FZ] += the element at (tmp[R_C], tmp[R_S]) of three-row bearing br, every lane."""
    B = tmp.shape[1]
    p_ = d.rb_par
    x, y, z = tmp[R_X], tmp[R_Y], tmp[R_Z]
    c, s = tmp[R_C], tmp[R_S]
    sx, sy, sz = tmp[R_FX], tmp[R_FY], tmp[R_FZ]
    clear, radial = tmp[R_CLEAR], tmp[R_RADIAL]
    for b in range(B):
        Kc = p_[br, RB_KC, b]
        n = p_[br, RB_N, b]
        cl = p_[br, RB_CLEARANCE, b]
        cb = c[b]
        sb = s[b]
        fj = 0.0
        if any_radial:
            dd = x[b] * cb + y[b] * sb - cl
            fj = power_law(Kc, max(dd, 0.0), n, mode_r if mode_r != LAW_MIXED else law_mode(n, True))
            fj = fj if dd > 0.0 else 0.0
        gxs = 0.0
        gzs = 0.0
        if any_general:
            A = p_[br, RB_A, b]
            Aca = p_[br, RB_ACA, b]
            Asa = p_[br, RB_ASA, b]
            Bc = A + cl
            q0 = 2.0 * A * cl + cl * cl
            zb = z[b]
            r = x[b] * cb + y[b] * sb
            mode = mode_g if mode_g != LAW_MIXED else law_mode(n, False)
            gxs, gzs = _element(r, Aca, Asa + zb, 2.0 * Asa * zb + zb * zb, q0, Bc, Kc, n, mode)
            if two_rows:
                gx2, gz2 = _element(r, Aca, -Asa + zb, -2.0 * Asa * zb + zb * zb, q0, Bc, Kc, n, mode)
                gxs += gx2
                gzs += gz2
        use_r = radial[b] != 0.0
        live = clear[b] == 0.0
        # the radial law's f_j or the general law's sum over the rows, selected before the
        # products so that they fuse with the sums as the scalar kernel's do
        g = (fj if use_r else gxs) if live else 0.0
        sx[b] += g * cb
        sy[b] += g * sb
        sz[b] += (0.0 if use_r else gzs) if live else 0.0


@nb.njit(cache=True, inline="always", _nrt=False)
def _element(r, Aca, wa, pz, q0, Bc, Kc, n, mode):
    """gearnet.kernel.rolling._element without its branch: (g w_r, g w_a), zeros if not loaded."""
    p = 2.0 * Aca * r + r * r + pz
    wr = Aca + r
    S = math.sqrt(wr * wr + wa * wa)
    inv = 1.0 / (S * (S + Bc))
    dd = (p - q0) * S * inv
    fj = power_law(Kc, max(dd, 0.0), n, mode)
    g = fj * (S + Bc) * inv
    g = g if p > q0 else 0.0
    return g * wr, g * wa


@nb.njit(cache=True, inline="always", _nrt=False)
def _any_differs(x, y):
    for b in range(x.shape[0]):
        if x[b] != y[b]:
            return True
    return False


@nb.njit(cache=True, inline="always", _nrt=False)
def apply(t, q, v, d, f, tmp):
    B = q.shape[1]
    c0 = tmp[R_C0]
    s0 = tmp[R_S0]
    vr = tmp[R_V]
    p_ = d.rb_par
    for br in range(d.rb_int.shape[0]):
        if br == 0 or _any_differs(p_[br, RB_CAGE_SPEED], p_[br - 1, RB_CAGE_SPEED]) \
                or _any_differs(p_[br, RB_CAGE_PHASE], p_[br - 1, RB_CAGE_PHASE]):
            for b in range(B):  # a new cage: bearings of one cage share its trig
                ang = p_[br, RB_CAGE_PHASE, b] + p_[br, RB_CAGE_SPEED, b] * t
                c0[b] = math.cos(ang)
                s0[b] = math.sin(ang)
        for b in range(B):
            tmp[R_C, b] = c0[b]
            tmp[R_S, b] = s0[b]
        tilt = d.rb_int[br, RB_TILT] == 1
        nrows = 5 if tilt else 3
        for r in range(nrows):
            row_values(d, br, r, q, tmp[ROWS_TMP[r]])
        if tilt:
            contact_force5(br, d, tmp)
        else:
            contact_force3(br, d, tmp)
        for r in range(nrows):  # the linear damping: radial, radial, axial, tilt, tilt
            row_values(d, br, r, v, vr)
            col = RB_CR if r < 2 else (RB_CA if r == 2 else RB_CT)
            F = tmp[FORCE_TMP[r]]
            for b in range(B):
                F[b] -= p_[br, col, b] * vr[b]
        for k in range(d.rb_row_dof.shape[2]):
            for r in range(nrows):
                j = d.rb_row_dof[br, r, k]
                F = tmp[FORCE_TMP[r]]
                for b in range(B):
                    f[j, b] += F[b] * d.rb_row_w[br, r, k, b]
