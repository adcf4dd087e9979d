"""Rolling-element bearings: Hertz contact constants, kinematics and the element-force law.

Reference implementation in plain numpy/math (the compiled kernel is gearnet.kernel.rolling and is
checked against this module). SI units throughout: m, N, rad, s.

Model (docs/model.md section 3; Ren et al. (2015) Ren et al. 2015, section 3.2.1, eqs. 20-31, tilt term dropped)
-----------------------------------------------------------------------------------------------
(x, y, z) is the displacement of the inner ring relative to the outer ring, in a common frame.
Element j (j = 0 .. Z-1) sits at phi_j = cage_angle + 2 pi j / Z (Ren et al. (2015) eq. 23 with j = i - 1).
With A the unloaded distance between the inner and outer raceway curvature centres,

    w_r = A cos a0 + x cos phi_j + y sin phi_j       (radial component of the centre line)
    w_a = A sin a0 + z                               (axial component)
    S_j = sqrt(w_r^2 + w_a^2)                        (Ren et al. (2015) eq. 25)
    delta_j = S_j - A - c_r                          (Ren et al. (2015) eq. 27, c_r the radial clearance)
    f_j = K_c delta_j^n H(delta_j)                   (Ren et al. (2015) eq. 29; n = 3/2 ball, 10/9 roller)
    tan a'_j = w_a / w_r                             (Ren et al. (2015) eq. 28, loaded contact angle)

The force ON THE INNER RING is restoring (Ren et al. (2015) eq. 31 with the sign made explicit):

    F = -sum_j f_j (cos a'_j cos phi_j, cos a'_j sin phi_j, sin a'_j) = -sum_j f_j grad S_j,

so F = -grad U with U = sum K_c delta_j^(n+1) / (n+1): the contact law is conservative and its
tangent stiffness -dF/d(x, y, z) is symmetric.

Numerics: delta_j is evaluated without the cancellation of S - A - c_r (S ~ A >> delta):
S^2 - (A + c_r)^2 = 2 A (r cos a0 + z sin a0) + r^2 + z^2 - 2 A c_r - c_r^2, r = x cos phi + y sin phi,
so delta_j = [S^2 - (A + c_r)^2] / (S + A + c_r). For a0 = 0 and z = 0 this gives delta_j = r - c_r.

Sources
-------
- T. A. Harris, M. N. Kotzalas, Rolling Bearing Analysis, 5th ed. (2007), vol. 1 ("Essential
  Concepts"): curvature sums and the curvature difference F(rho) of ball/raceway contacts
  (ch. 2 and 6), the Hertz point-contact solution (ch. 6: kappa from F(rho) via the complete
  elliptic integrals, delta* = (2 K(e) / pi) (pi / (2 kappa^2 E(e)))^(1/3),
  delta = (delta*/2) [3 Q / (2 Sum rho) * 2 (1 - nu^2) / E]^(2/3) Sum rho, which for steel is
  Harris's delta = 2.79e-4 delta* Q^(2/3) Sum rho^(1/3) in mm and N), Palmgren's line contact
  delta = 3.84e-5 Q^0.9 / l^0.8 (mm, N), the series combination of the two raceway contacts
  and the Stribeck load distribution (ch. 7).
- B. J. Hamrock, D. E. Brewe, J. Lubr. Tech. 105 (1983) 171: the same point-contact stiffness
  written as K = pi kappa E' sqrt(R E(e) / (4.5 K(e)^3)), E' = E / (1 - nu^2), R = 1 / Sum rho
  (used as an independent cross-check in tests/test_rolling.py).
"""
from __future__ import annotations

import functools
import math
from typing import NamedTuple

import numpy as np

from ..disk_cache import on_disk

N_BALL = 1.5
N_ROLLER = 10.0 / 9.0

E_STEEL = 2.08e11
NU_STEEL = 0.3
# Palmgren's line-contact constant (Harris): Q = 8.06e4 l^(8/9) delta^(10/9) per raceway contact,
# Q in N, l and delta in mm. In SI: 8.06e4 N/mm^(10/9) * mm^(-8/9) = 8.06e4 * 1e3^(18/9)
# = 8.06e10 N m^(-2) -> Q [N] = 8.06e10 l[m]^(8/9) delta[m]^(10/9). Harris's steel: E = 2.075e11 Pa,
# nu = 0.3 (the 2.79e-4 / 3.84e-5 formulas are written for it).
PALMGREN_LINE_SI = 8.06e10
E_HARRIS = 2.075e11
NU_HARRIS = 0.3


# ----------------------------------------------------------------------------- Hertz contact


class PointContact(NamedTuple):
    """Hertz point contact of one ball with one raceway (Harris ch. 6)."""

    sum_rho: float   # curvature sum, 1/m
    F_rho: float     # curvature difference, -
    kappa: float     # ellipticity a / b, -
    K_ell: float     # complete elliptic integral of the first kind K(m), m = 1 - 1/kappa^2
    E_ell: float     # complete elliptic integral of the second kind E(m)
    a_star: float    # dimensionless semi-major axis
    b_star: float    # dimensionless semi-minor axis
    delta_star: float  # dimensionless approach
    K: float         # load-deflection constant Q = K delta^1.5, N/m^1.5


class BallBearingHertz(NamedTuple):
    inner: PointContact
    outer: PointContact
    K: float  # inner and outer contacts in series, N/m^1.5


def ball_race_curvature(D, d_m, f, alpha0, race):
    """(Sum rho, F(rho)) of a ball on the inner ('inner') or outer ('outer') raceway (Harris).

    gamma = D cos(alpha0) / d_m; body I is the ball (rho_I1 = rho_I2 = 2 / D), body II the raceway:
      inner: rho_II1 = (2/D) gamma/(1 - gamma)  (rolling direction, convex),
             rho_II2 = -1/(f D)                 (groove, concave)
      outer: rho_II1 = -(2/D) gamma/(1 + gamma) (concave), rho_II2 = -1/(f D)
      Sum rho = (1/D) (4 - 1/f +- 2 gamma/(1 -+ gamma)),
      F(rho)  = (1/f +- 2 gamma/(1 -+ gamma)) / (4 - 1/f +- 2 gamma/(1 -+ gamma))   (+ inner, - outer).
    f = r_groove / D is the groove conformity (> 0.5).
    """
    if not f > 0.5:
        raise ValueError(f"groove conformity f = r/D must exceed 0.5, got {f}")
    g = D * math.cos(alpha0) / d_m
    if race == "inner":
        t = 2.0 * g / (1.0 - g)
    elif race == "outer":
        t = -2.0 * g / (1.0 + g)
    else:
        raise ValueError(f"race must be 'inner' or 'outer', got {race!r}")
    denom = 4.0 - 1.0 / f + t
    return denom / D, (1.0 / f + t) / denom


def _F_of_kappa(kappa):
    """Harris: F(rho) = [(kappa^2 + 1) E - 2 K] / [(kappa^2 - 1) E], modulus^2 m = 1 - 1/kappa^2."""
    m = 1.0 - 1.0 / (kappa * kappa)
    from scipy.special import ellipe, ellipk  # imported when used: start-up
    E = ellipe(m)
    return ((kappa * kappa + 1.0) * E - 2.0 * ellipk(m)) / ((kappa * kappa - 1.0) * E)


def ellipticity(F_rho):
    """The ellipticity kappa = a/b >= 1 solving F(kappa) = F(rho) (brentq to machine precision)."""
    if not 0.0 <= F_rho < 1.0:
        raise ValueError(f"F(rho) must be in [0, 1), got {F_rho}")
    if F_rho < 1e-12:
        return 1.0
    hi = 2.0
    while _F_of_kappa(hi) < F_rho:  # F increases monotonically from 0 (kappa = 1) to 1 (kappa -> inf)
        hi *= 2.0
    from scipy.optimize import brentq  # imported when used: start-up
    return brentq(lambda k: _F_of_kappa(k) - F_rho, 1.0 + 1e-12, hi, xtol=1e-15, rtol=1e-15, maxiter=200)


def hertz_point_contact(sum_rho, F_rho, E=E_STEEL, nu=NU_STEEL, E2=None, nu2=None):
    """Hertz solution of a point contact with curvature sum `sum_rho` (1/m) and difference F(rho).

    Harris ch. 6 (both bodies of E, nu unless E2, nu2 are given):
      kappa from F(rho); m = 1 - 1/kappa^2; K = K(m), E = E(m)
      a* = (2 kappa^2 E / pi)^(1/3), b* = (2 E / (pi kappa))^(1/3),
      delta* = (2 K / pi) (pi / (2 kappa^2 E))^(1/3)
      delta = (delta*/2) [3 Q / (2 Sum rho) * s]^(2/3) Sum rho,  s = (1 - nu^2)/E + (1 - nu2^2)/E2
      => Q = K_c delta^(3/2),  K_c = (2 / delta*)^(3/2) (2 / (3 s)) / sqrt(Sum rho).
    """
    E2 = E if E2 is None else E2
    nu2 = nu if nu2 is None else nu2
    return PointContact(sum_rho, F_rho, *_point_contact_numbers(sum_rho, F_rho, E, nu, E2, nu2))


@on_disk  # scipy.optimize and scipy.special cost 0.25 s to import: kept between processes (gearnet.disk_cache)
def _point_contact_numbers(sum_rho, F_rho, E, nu, E2, nu2):
    """(kappa, K(m), E(m), a*, b*, delta*, K_c) of hertz_point_contact."""
    s = (1.0 - nu * nu) / E + (1.0 - nu2 * nu2) / E2
    kappa = ellipticity(F_rho)
    m = 1.0 - 1.0 / (kappa * kappa)
    from scipy.special import ellipe, ellipk
    Kk = float(ellipk(m))
    Ek = float(ellipe(m))
    a_star = (2.0 * kappa * kappa * Ek / math.pi) ** (1.0 / 3.0)
    b_star = (2.0 * Ek / (math.pi * kappa)) ** (1.0 / 3.0)
    delta_star = (2.0 * Kk / math.pi) * (math.pi / (2.0 * kappa * kappa * Ek)) ** (1.0 / 3.0)
    K = (2.0 / delta_star) ** 1.5 * (2.0 / (3.0 * s)) / math.sqrt(sum_rho)
    return kappa, Kk, Ek, a_star, b_star, delta_star, K


def series_constant(K_a, K_b, n):
    """Two contacts carrying the same load in series: delta = (Q/K_a)^(1/n) + (Q/K_b)^(1/n)
    -> K = [(1/K_a)^(1/n) + (1/K_b)^(1/n)]^(-n)."""
    return ((1.0 / K_a) ** (1.0 / n) + (1.0 / K_b) ** (1.0 / n)) ** (-n)


def hertz_ball_details(D, d_m, f_i, f_o, alpha0=0.0, E=E_STEEL, nu=NU_STEEL):
    """Inner and outer Hertz point contacts of a ball bearing and their series constant."""
    inner = hertz_point_contact(*ball_race_curvature(D, d_m, f_i, alpha0, "inner"), E=E, nu=nu)
    outer = hertz_point_contact(*ball_race_curvature(D, d_m, f_o, alpha0, "outer"), E=E, nu=nu)
    return BallBearingHertz(inner, outer, series_constant(inner.K, outer.K, N_BALL))


@functools.lru_cache(maxsize=256)  # a bearing's constant is asked for at every contact evaluation
def hertz_constant_ball(D, d_m, f_i, f_o, alpha0=0.0, E=E_STEEL, nu=NU_STEEL):
    """K_c (N/m^1.5) of a ball between both raceways: Q = K_c (delta_i + delta_o)^(3/2).

    D ball diameter, d_m pitch diameter (m), f_i, f_o groove conformities r_groove / D,
    alpha0 free contact angle (rad), E, nu of ball and rings (same steel). See hertz_point_contact.
    """
    return hertz_ball_details(D, d_m, f_i, f_o, alpha0, E, nu).K


def hertz_constant_line(l_eff, E=None, nu=NU_STEEL):
    """Palmgren's constant of ONE roller/raceway line contact, Q = K delta^(10/9), N/m^(10/9).

    Harris: delta = 3.84e-5 Q^0.9 / l^0.8 (mm, N) <=> Q = 8.06e4 l^(8/9) delta^(10/9) (mm, N);
    in SI K = 8.06e10 l^(8/9) with l in m (the mm -> m factors combine to 1e3^(18/9) = 1e6).
    The formula is empirical for bearing steel. With E given it is scaled by E'/E'_Harris,
    E' = E / (1 - nu^2): the form delta = c (Q/E')^0.9 / l^0.8 is the dimensionally consistent one.
    """
    K = PALMGREN_LINE_SI * l_eff ** (8.0 / 9.0)
    if E is not None:
        K *= (E / (1.0 - nu * nu)) / (E_HARRIS / (1.0 - NU_HARRIS * NU_HARRIS))
    return K


def hertz_constant_roller(l_eff, l_eff_outer=None, E=None, nu=NU_STEEL):
    """K_c (N/m^(10/9)) of a roller between both raceways, n = 10/9, contacts in series.

    l_eff the effective contact length at the inner raceway (and at the outer unless
    l_eff_outer is given), m. Equal lengths: K_c = 8.06e10 l^(8/9) / 2^(10/9) = 3.73e10 l^(8/9).
    """
    K_i = hertz_constant_line(l_eff, E, nu)
    K_o = hertz_constant_line(l_eff if l_eff_outer is None else l_eff_outer, E, nu)
    return series_constant(K_i, K_o, N_ROLLER)


def curvature_centre_distance(D, f_i, f_o):
    """A = (f_i + f_o - 1) D: unloaded distance of the raceway groove curvature centres (Harris)."""
    return (f_i + f_o - 1.0) * D


# ----------------------------------------------------------------------------- kinematics


def cage_speed(omega_inner, omega_outer, D, d_m, alpha0=0.0):
    """Cage (element set) angular speed for pure rolling, same unit as the ring speeds:
    [w_in (1 - g) + w_out (1 + g)] / 2, g = D cos(alpha0) / d_m. (Seed eq. 22 is w_out = 0 with
    r = (d_m - D)/2, R = (d_m + D)/2.)"""
    g = D * math.cos(alpha0) / d_m
    return 0.5 * (omega_inner * (1.0 - g) + omega_outer * (1.0 + g))


def vc_frequency(Z, f_cage, f_load=0.0):
    """Varying-compliance frequency Z |f_cage - f_load| (Hz if the speeds are in Hz): the rate at
    which elements pass the load direction (f_load its rotation speed, 0 for a fixed load)."""
    return Z * abs(f_cage - f_load)


# ----------------------------------------------------------------------------- element forces


def element_angles(cage_angle, Z):
    return cage_angle + 2.0 * math.pi * np.arange(Z) / Z


def _geometry(x, y, z, cage_angle, Z, clearance, alpha0, A):
    phi = element_angles(cage_angle, Z)
    c = np.cos(phi)
    s = np.sin(phi)
    r = x * c + y * s
    w_r = A * math.cos(alpha0) + r
    w_a = np.full_like(r, A * math.sin(alpha0) + z)
    S = np.hypot(w_r, w_a)
    B = A + clearance
    p = 2.0 * A * (r * math.cos(alpha0) + z * math.sin(alpha0)) + r * r + z * z  # S^2 - A^2
    delta = (p - (2.0 * A * clearance + clearance * clearance)) / (S + B)      # S - A - c_r
    return phi, c, s, w_r, w_a, S, delta


def element_forces(x, y, z, cage_angle, Z, Kc, n, clearance, alpha0, A):
    """Per element (delta_j, f_j, a'_j) arrays of length Z; see the module docstring.

    delta_j is the total elastic approach (negative: a gap), f_j = Kc delta_j^n H(delta_j) >= 0,
    a'_j = atan2(A sin a0 + z, A cos a0 + x cos phi_j + y sin phi_j).
    """
    phi, c, s, w_r, w_a, S, delta = _geometry(x, y, z, cage_angle, Z, clearance, alpha0, A)
    f = Kc * np.where(delta > 0.0, np.maximum(delta, 0.0) ** n, 0.0)
    return delta, f, np.arctan2(w_a, w_r)


def bearing_force(x, y, z, cage_angle, Z, Kc, n, clearance, alpha0, A):
    """(Fx, Fy, Fz) on the inner ring: -sum f_j (cos a'_j cos phi_j, cos a'_j sin phi_j, sin a'_j)."""
    phi, c, s, w_r, w_a, S, delta = _geometry(x, y, z, cage_angle, Z, clearance, alpha0, A)
    f = Kc * np.where(delta > 0.0, np.maximum(delta, 0.0) ** n, 0.0)
    ca = w_r / S  # cos a'_j
    sa = w_a / S  # sin a'_j
    return (-float(np.sum(f * ca * c)), -float(np.sum(f * ca * s)), -float(np.sum(f * sa)))


def bearing_stiffness(x, y, z, cage_angle, Z, Kc, n, clearance, alpha0, A):
    """Tangent stiffness K = -dF/d(x, y, z) (3x3, symmetric), analytic.

    With J_j = [[cos phi, sin phi, 0], [0, 0, 1]], w = (w_r, w_a), u = w / S:
    grad S = J^T u, hess S = J^T (I - u u^T) J / S, and
    K = sum_j [n Kc delta^(n-1) (grad S)(grad S)^T + f_j hess S] over loaded elements.
    """
    phi, c, s, w_r, w_a, S, delta = _geometry(x, y, z, cage_angle, Z, clearance, alpha0, A)
    m = delta > 0.0
    d, c, s, S = delta[m], c[m], s[m], S[m]
    ur, ua = w_r[m] / S, w_a[m] / S
    f = Kc * d ** n
    df = n * Kc * d ** (n - 1.0)
    # the 2x2 tangent in the (w_r, w_a) plane: df u u^T + f (I - u u^T) / S
    krr = df * ur * ur + f * (1.0 - ur * ur) / S
    kra = (df - f / S) * ur * ua
    kaa = df * ua * ua + f * (1.0 - ua * ua) / S
    kxy = float(np.sum(krr * c * s))
    kxz = float(np.sum(kra * c))
    kyz = float(np.sum(kra * s))
    return np.array([[float(np.sum(krr * c * c)), kxy, kxz],
                     [kxy, float(np.sum(krr * s * s)), kyz],
                     [kxz, kyz, float(np.sum(kaa))]])


def loaded_count(x, y, z, cage_angle, Z, Kc, n, clearance, alpha0, A):
    delta = _geometry(x, y, z, cage_angle, Z, clearance, alpha0, A)[-1]
    return int(np.count_nonzero(delta > 0.0))


def static_deflection(Fr_x, Fr_y, cage_angle, Z, Kc, n, clearance, alpha0, A, Fa=0.0,
                      tol=1e-10, max_iter=100):
    """Inner-ring displacement (x, y, z) under an external load (Fr_x, Fr_y, Fa) on the inner ring,
    outer ring fixed: solves bearing_force(x, y, z) + F_ext = 0 by Newton with backtracking.

    The start is Stribeck's estimate along the load, delta_max = c_r + (5 F / (Z Kc))^(1/n).
    Converged when |residual| <= tol |F_ext|. Raises RuntimeError if it does not converge (a load
    the contact geometry cannot carry).
    """
    F_ext = np.array([Fr_x, Fr_y, Fa], dtype=float)
    Fn = float(np.linalg.norm(F_ext))
    if Fn == 0.0:
        return 0.0, 0.0, 0.0
    args = (cage_angle, Z, Kc, n, clearance, alpha0, A)
    dmax = max(clearance, 0.0) + (5.0 * Fn / (Z * Kc)) ** (1.0 / n)
    q = F_ext / Fn * dmax
    if alpha0 == 0.0 and Fa == 0.0:
        q[2] = 0.0

    def residual(q):
        return np.array(bearing_force(q[0], q[1], q[2], *args)) + F_ext

    r = residual(q)
    for _ in range(max_iter):
        rn = float(np.linalg.norm(r))
        if rn <= tol * Fn:
            return float(q[0]), float(q[1]), float(q[2])
        K = bearing_stiffness(q[0], q[1], q[2], *args)
        # No loaded element yet (clearance) or a direction without stiffness: regularise.
        reg = 1e-12 * max(np.trace(K), Kc * dmax ** (n - 1.0))
        step = np.linalg.solve(K + reg * np.eye(3), r)  # -dF/dq = K  ->  dq = K^-1 r
        lam = 1.0
        while lam > 1e-8:
            q_new = q + lam * step
            r_new = residual(q_new)
            if np.linalg.norm(r_new) < rn:
                break
            lam *= 0.5
        q, r = q_new, r_new
    raise RuntimeError(f"static_deflection did not converge: |residual| = {np.linalg.norm(r):.3e} N")


def stribeck_ratio(Z, n=N_BALL, cage_angle=0.0):
    """Q_max Z / F_r for zero clearance, alpha0 = 0, load along x (closed form of the sum):
    delta_j = x cos phi_j -> F_r = Q_max sum_{cos phi_j > 0} cos^(n+1) phi_j."""
    phi = element_angles(cage_angle, Z)
    c = np.cos(phi)
    cmax = c.max()
    return Z * cmax ** n / float(np.sum(np.where(c > 0.0, np.maximum(c, 0.0) ** (n + 1.0), 0.0)))
