"""Compiled contact force of a rolling-element bearing, read from flat arrays.

Same law as the reference gearnet.physics.rolling_contact (checked against it in tests/test_rolling.py); no
allocation and no Python objects inside, for the compiled right-hand side (gearnet.kernel.rhs),
which computes the relative displacement d = inner - outer of each bearing from its lowered rows.

Bearing b: rb_int[b] = (Z rolling elements per row, rows: 1, or 2 for a pair of rows at
+/- alpha0 sharing the element angles, then the five-row columns of gearnet.kernel.rolling_tilt);
rb_par[b] = [Kc, n, clearance, alpha0, A, cage_speed, cage_phase, c_radial, c_axial,
A cos alpha0, A sin alpha0, cos 2pi/Z, sin 2pi/Z, c_tilt]
(columns RB_* below; `pack_rb_par` builds a row): Kc N/m^n, n = 1.5 (ball) or 10/9 (roller),
clearance c_r m, alpha0 rad (negative: the axial load taken the other way), A m, the cage speed
rad/s relative to the frame of the bodies (for a planet bearing in the carrier frame: relative
to the carrier) and its phase rad, dampings N s/m (and N m s/rad for the tilt; applied by the
caller, linear viscous).

A bearing lowered with three rows (x, y, z of d = inner - outer: bodies without tilts, or a
self-aligning bearing) takes the law below; one with five (x, y, z, rx, ry) the five-DOF law of
gearnet.kernel.rolling_tilt (rb_int[b, RB_TILT] = 1), with its contacts in rb_contact.

Element j of Z sits at phi_j = cage_phase + cage_speed t + 2 pi j / Z. The contact force on the
inner ring is F = -sum_j f_j (cos a'_j cos phi_j, cos a'_j sin phi_j, sin a'_j).

Implementation notes: cos/sin phi_j come from a rotation recurrence (the caller's two trig calls
per cage, none per element); a bearing whose every element is clear is skipped after one square
root; an element is tested unloaded before any square root (S^2 <= (A + c_r)^2);
delta = [S^2 - (A + c_r)^2] / (S + A + c_r) avoids the cancellation of S - A - c_r;
delta^1.5 = delta sqrt(delta); a radial bearing at z = 0 needs no square root at all.
"""
from __future__ import annotations

import math

import numba as nb
import numpy as np

from .arrays import Array
from .flags import FASTMATH
from .rolling_tilt import RB_TILT, RC_NCOL, contact_force5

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
RB_CT = 13     # tilt damping, N m s/rad
RB_NPAR = 14
RB_Z = 0       # rb_int columns: elements per row, rows (1, or 2 for a pair at +/- alpha0), and
RB_ROWS = 1    # RB_TILT, RB_AXIAL, RB_C0, RB_NC of gearnet.kernel.rolling_tilt
RB_NINT = 6
ROW_X, ROW_Y, ROW_Z, ROW_RX, ROW_RY = 0, 1, 2, 3, 4  # rows of d = inner - outer: frame x, y, axial z, tilts
RB_REC = 6  # channels per bearing: Fx, Fy, Fz, Mx, My on the inner race, loaded elements (rolling_channels_series)

ARRAYS = (
    Array("rb_row_dof", "i8", ("nrb", 5, "slots"), "DOF indices of the rows ROW_X .. ROW_RY of d (three-row "
                                                   "bearings: ROW_RX, ROW_RY empty)"),
    Array("rb_row_w", "f8", ("nrb", 5, "slots"), "their coefficients"),
    Array("rb_par", "f8", ("nrb", RB_NPAR), "parameters, columns RB_KC ... RB_CT"),
    Array("rb_int", "i8", ("nrb", RB_NINT), "columns RB_Z, RB_ROWS, RB_TILT, RB_AXIAL, RB_C0, RB_NC"),
    Array("rb_contact", "f8", ("nrbc", RC_NCOL), "contacts of the five-row bearings: axial, radius, share, row sign"),
)


def pack_rb_par(Kc, n, clearance, alpha0, A, cage_speed, cage_phase=0.0, c_radial=0.0, c_axial=0.0, c_tilt=0.0, *, Z):
    """One rb_par row (Python helper for the assembler; not for the hot loop). The trailing
    columns are constants precomputed so that the kernel spends no trig on them."""
    return np.array([Kc, n, clearance, alpha0, A, cage_speed, cage_phase, c_radial, c_axial,
                     A * math.cos(alpha0), A * math.sin(alpha0), math.cos(2 * math.pi / Z), math.sin(2 * math.pi / Z),
                     c_tilt], dtype=np.float64)


@nb.njit(cache=True, inline="always", _nrt=False)
def _all_clear(x, y, Aca, pz, q0):
    """True if no element can be loaded whatever its angle: S^2 - A^2 = (r + A cos a0)^2 - (A cos a0)^2
    + pz is largest at r = |(x, y)| (A cos a0 >= 0), so compare that bound with (A + c_r)^2 - A^2."""
    R = math.sqrt(x * x + y * y)
    return (2.0 * Aca + R) * R + pz <= q0


@nb.njit(cache=True, inline="always", _nrt=False)
def _element(r, Aca, wa, pz, q0, B, Kc, n, is15):
    """One element at radial projection r: (f cos a' / 1, f sin a', loaded 0/1), with
    S^2 - A^2 = 2 A cos(a0) r + r^2 + pz and w_a = A sin(a0) + z of its row."""
    p = 2.0 * Aca * r + r * r + pz        # S^2 - A^2
    if p <= q0:                           # S <= A + c_r: not loaded
        return 0.0, 0.0, 0
    wr = Aca + r
    S = math.sqrt(wr * wr + wa * wa)
    inv = 1.0 / (S * (S + B))
    d = (p - q0) * S * inv                # = (S^2 - (A + c_r)^2) / (S + A + c_r)
    if is15:
        fj = Kc * d * math.sqrt(d)
    else:
        fj = Kc * d ** n
    g = fj * (S + B) * inv                # = f_j / S
    return g * wr, g * wa, 1


@nb.njit(cache=True, inline="always", _nrt=False)
def cage_angle(rb_par, b, t):
    """Angle of element 0 of bearing b at time t, in the frame of its bodies."""
    return rb_par[b, RB_CAGE_PHASE] + rb_par[b, RB_CAGE_SPEED] * t


@nb.njit(cache=True, inline="always", _nrt=False)
def contact_force(t, x, y, z, rb_par, rb_int, b):
    """Contact force (Fx, Fy, Fz) on the inner ring of bearing b at relative displacement
    (x, y, z), and the number of loaded elements. No damping."""
    ang = cage_angle(rb_par, b, t)
    return contact_force_cs(x, y, z, math.cos(ang), math.sin(ang), rb_par, rb_int, b)


@nb.njit(cache=True, inline="always", _nrt=False)
def contact_force_cs(x, y, z, c, s, rb_par, rb_int, b):
    """contact_force with the first element's angle given as (cos, sin): bearings that share a
    cage (the two rows of a pair, the planets' bearings) share these two trig calls."""
    Kc = rb_par[b, RB_KC]
    n = rb_par[b, RB_N]
    cl = rb_par[b, RB_CLEARANCE]
    a0 = rb_par[b, RB_ALPHA0]
    A = rb_par[b, RB_A]
    Z = rb_int[b, RB_Z]
    Aca = rb_par[b, RB_ACA]
    Asa = rb_par[b, RB_ASA]
    B = A + cl
    q0 = 2.0 * A * cl + cl * cl           # (A + c)^2 - A^2
    wa = Asa + z                          # axial component of the centre line, same for all j
    pz = 2.0 * Asa * z + z * z            # its share of S^2 - A^2
    if _all_clear(x, y, Aca, pz, q0) and (rb_int[b, RB_ROWS] == 1 or _all_clear(x, y, Aca, -2.0 * Asa * z + z * z, q0)):
        return 0.0, 0.0, 0.0, 0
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
        for _j in range(Z):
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
    two_rows = rb_int[b, RB_ROWS] == 2
    wb = -Asa + z                         # the second row of a pair, at -alpha0
    pzb = -2.0 * Asa * z + z * z
    for _j in range(Z):
        r = x * c + y * s
        gx, gz, k = _element(r, Aca, wa, pz, q0, B, Kc, n, is15)
        if two_rows:
            gx2, gz2, k2 = _element(r, Aca, wb, pzb, q0, B, Kc, n, is15)
            gx += gx2
            gz += gz2
            k += k2
        sx += gx * c
        sy += gx * s
        sz += gz
        nl += k
        cn = c * cd - s * sd
        s = s * cd + c * sd
        c = cn
    return -sx, -sy, -sz, nl


# --------------------------------------------------------------------------------------------
# the block: relative displacement from the rows, contact plus linear damping, post-pass

@nb.njit(cache=True, inline="always", _nrt=False)
def row_value(d, b, r, x):
    """Row r of bearing b applied to x (q for d, v for d')."""
    s = 0.0
    for k in range(d.rb_row_dof.shape[2]):
        s += d.rb_row_w[b, r, k] * x[d.rb_row_dof[b, r, k]]
    return s


@nb.njit(cache=True, inline="always", _nrt=False)
def bearing_force(d, b, q, v, c, s):
    """(Fx, Fy, Fz, loaded elements): force on the inner race of bearing b, the contact law at the
    cage angle (c, s) plus the linear damping c_r d' (radial) and c_a d' (axial)."""
    x = row_value(d, b, ROW_X, q)
    y = row_value(d, b, ROW_Y, q)
    z = row_value(d, b, ROW_Z, q)
    Fx, Fy, Fz, nl = contact_force_cs(x, y, z, c, s, d.rb_par, d.rb_int, b)
    cr = d.rb_par[b, RB_CR]
    Fx -= cr * row_value(d, b, ROW_X, v)
    Fy -= cr * row_value(d, b, ROW_Y, v)
    Fz -= d.rb_par[b, RB_CA] * row_value(d, b, ROW_Z, v)
    return Fx, Fy, Fz, nl


@nb.njit(cache=True, inline="always", _nrt=False)
def bearing_force5(d, b, q, v, c, s):
    """(Fx, Fy, Fz, Mx, My, loaded): force and moments on the inner race of a five-row bearing b,
    the five-DOF law at the cage angle (c, s) plus the linear damping (radial, axial, tilt)."""
    x = row_value(d, b, ROW_X, q)
    y = row_value(d, b, ROW_Y, q)
    z = row_value(d, b, ROW_Z, q)
    rx = row_value(d, b, ROW_RX, q)
    ry = row_value(d, b, ROW_RY, q)
    Fx, Fy, Fz, Mx, My, nl = contact_force5(x, y, z, rx, ry, c, s, d.rb_par, d.rb_int, d.rb_contact, b)
    cr = d.rb_par[b, RB_CR]
    ct = d.rb_par[b, RB_CT]
    Fx -= cr * row_value(d, b, ROW_X, v)
    Fy -= cr * row_value(d, b, ROW_Y, v)
    Fz -= d.rb_par[b, RB_CA] * row_value(d, b, ROW_Z, v)
    Mx -= ct * row_value(d, b, ROW_RX, v)
    My -= ct * row_value(d, b, ROW_RY, v)
    return Fx, Fy, Fz, Mx, My, nl


@nb.njit(cache=True, inline="always", _nrt=False)
def apply(t, q, v, d, f):
    """The bearings' forces added to f[:n]; when f has room for them (f[n:] of length RB_REC per
    bearing: gearnet.kernel.rk4 gives it on the first stage of a step), each bearing's channels
    are kept there as well, in the layout of rolling_channels_series."""
    nrb = d.rb_int.shape[0]
    keep = f.shape[0] >= d.n + RB_REC * nrb
    c0 = 1.0
    s0 = 0.0
    for b in range(nrb):
        if b == 0 or d.rb_par[b, RB_CAGE_SPEED] != d.rb_par[b - 1, RB_CAGE_SPEED] \
                or d.rb_par[b, RB_CAGE_PHASE] != d.rb_par[b - 1, RB_CAGE_PHASE]:
            ang = cage_angle(d.rb_par, b, t)  # a new cage: bearings of one cage share it
            c0 = math.cos(ang)
            s0 = math.sin(ang)
        if d.rb_int[b, RB_TILT] == 1:
            Fx, Fy, Fz, Mx, My, nl = bearing_force5(d, b, q, v, c0, s0)
            for k in range(d.rb_row_dof.shape[2]):
                f[d.rb_row_dof[b, ROW_X, k]] += Fx * d.rb_row_w[b, ROW_X, k]
                f[d.rb_row_dof[b, ROW_Y, k]] += Fy * d.rb_row_w[b, ROW_Y, k]
                f[d.rb_row_dof[b, ROW_Z, k]] += Fz * d.rb_row_w[b, ROW_Z, k]
                f[d.rb_row_dof[b, ROW_RX, k]] += Mx * d.rb_row_w[b, ROW_RX, k]
                f[d.rb_row_dof[b, ROW_RY, k]] += My * d.rb_row_w[b, ROW_RY, k]
        else:
            Fx, Fy, Fz, nl = bearing_force(d, b, q, v, c0, s0)
            Mx = 0.0
            My = 0.0
            for k in range(d.rb_row_dof.shape[2]):
                f[d.rb_row_dof[b, ROW_X, k]] += Fx * d.rb_row_w[b, ROW_X, k]
                f[d.rb_row_dof[b, ROW_Y, k]] += Fy * d.rb_row_w[b, ROW_Y, k]
                f[d.rb_row_dof[b, ROW_Z, k]] += Fz * d.rb_row_w[b, ROW_Z, k]
        if keep:
            at = d.n + RB_REC * b
            f[at] = Fx
            f[at + 1] = Fy
            f[at + 2] = Fz
            f[at + 3] = Mx
            f[at + 4] = My
            f[at + 5] = nl


@nb.njit(cache=True, _nrt=False, nogil=True, fastmath=FASTMATH)  # as the right-hand side: 0.6 times the time
def rolling_channels_series(times, Y, d, out):
    """Per sample and rolling bearing: force and moments on the inner race (Fx, Fy, Fz, Mx, My,
    contact + damping, in the bodies' frame; Mx = My = 0 for a three-row bearing) and the number of
    loaded elements. out (samples, bearings, 6)."""
    n = d.n
    for s in range(times.shape[0]):
        q = Y[s, :n]
        v = Y[s, n:]
        c0 = 1.0
        s0 = 0.0
        for b in range(d.rb_int.shape[0]):
            if b == 0 or d.rb_par[b, RB_CAGE_SPEED] != d.rb_par[b - 1, RB_CAGE_SPEED] \
                    or d.rb_par[b, RB_CAGE_PHASE] != d.rb_par[b - 1, RB_CAGE_PHASE]:
                ang = cage_angle(d.rb_par, b, times[s])  # a new cage: bearings of one cage share it, as in apply
                c0 = math.cos(ang)
                s0 = math.sin(ang)
            if d.rb_int[b, RB_TILT] == 1:
                Fx, Fy, Fz, Mx, My, nl = bearing_force5(d, b, q, v, c0, s0)
                out[s, b, 3] = Mx
                out[s, b, 4] = My
            else:
                Fx, Fy, Fz, nl = bearing_force(d, b, q, v, c0, s0)
            out[s, b, 0] = Fx
            out[s, b, 1] = Fy
            out[s, b, 2] = Fz
            out[s, b, 5] = nl
