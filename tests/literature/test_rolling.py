"""Rolling-element bearings: gearnet.physics.rolling_contact (reference) and gearnet.kernel.rolling (numba).

Sources and tolerances, per test:
- Hertz point contact of a 6205 ball bearing: hand calculation written out below (Harris,
  Rolling Bearing Analysis, ch. 6, with independently coded AGM elliptic integrals), to 1e-3;
  Harris's steel shortcut delta = 2.79e-4 delta* Q^(2/3) Sum rho^(1/3) (printed to 3 digits, for
  E = 2.075e11) to 0.5 %; Hamrock & Brewe's (1983) approximate kappa, K, E to 3 %.
- Palmgren line contact (Harris): Q = 8.06e4 l^(8/9) delta^(10/9) in N, mm, to 1e-12 (a definition).
- Stribeck (Harris ch. 7; also NSK's catalogue: Q_max = 4.37 F_r / (Z cos a) point contact,
  4.08 line contact): the exact large-Z limit 2 pi / int_{-pi/2}^{pi/2} cos^(n+1) = 4.3701 (n = 3/2),
  4.0850 (n = 10/9); for Z >= 30 within 1 % whatever the cage phase; for Z = 10..20 with an element
  on the load line (Stribeck's case) within 0.5 % (computed 4.364..4.379).
- tangent stiffness vs a central difference of the force: rel 1e-6.
- cage speed: exact formula identities (1e-14).
- numba kernel vs numpy reference on random states: rel 1e-12 of the force scale.
"""

import math

import numpy as np
import pytest
from scipy.special import gamma

from gearnet.kernel import rolling as kr
from gearnet.physics import rolling_contact as rb

deg = math.radians

# 6205 deep-groove ball bearing (brief): D = 7.938 mm, d_m = 39.04 mm, f_i = f_o = 0.52, steel.
D6205 = 7.938e-3
DM6205 = 39.04e-3
F6205 = 0.52
Z6205 = 9
A6205 = (0.52 + 0.52 - 1.0) * D6205  # 0.31752 mm


# ----------------------------------------------------------------------------- hand Hertz (6205)


def _agm_KE(m):
    """Complete elliptic integrals K(m), E(m) by the arithmetic-geometric mean (independent of scipy):
    a0 = 1, b0 = sqrt(1 - m), c0^2 = m; K = pi / (2 a_N); E = K (1 - sum 2^(k-1) c_k^2)."""
    a, b = 1.0, math.sqrt(1.0 - m)
    s = 0.5 * m  # 2^-1 c0^2
    p = 0.5
    for _ in range(40):
        c = 0.5 * (a - b)
        a, b = 0.5 * (a + b), math.sqrt(a * b)
        p *= 2.0
        s += p * c * c
        if c < 1e-17:
            break
    K = math.pi / (2.0 * a)
    return K, K * (1.0 - s)


def _hand_contact(sum_rho, F_rho, E=2.08e11, nu=0.3):
    """kappa by bisection on F(kappa) = [(k^2+1) E - 2 K] / [(k^2-1) E], then Harris's delta*."""
    lo, hi = 1.0 + 1e-9, 100.0
    for _ in range(200):
        k = 0.5 * (lo + hi)
        K, Ee = _agm_KE(1.0 - 1.0 / k**2)
        if ((k * k + 1) * Ee - 2 * K) / ((k * k - 1) * Ee) < F_rho:
            lo = k
        else:
            hi = k
    k = 0.5 * (lo + hi)
    K, Ee = _agm_KE(1.0 - 1.0 / k**2)
    dstar = 2 * K / math.pi * (math.pi / (2 * k * k * Ee)) ** (1 / 3)
    # delta = (delta*/2) [3 Q / (2 Sum rho) * 2 (1 - nu^2)/E]^(2/3) Sum rho  =>  Q = Kc delta^1.5
    Kc = (2 / dstar) ** 1.5 * E / (3 * (1 - nu**2)) / math.sqrt(sum_rho)
    return k, K, Ee, dstar, Kc


def test_hertz_6205_hand_calculation():
    # Hand calculation (Harris ch. 2 and 6), D = 7.938 mm, d_m = 39.04 mm, f = 0.52, a0 = 0:
    #   gamma = D / d_m = 7.938 / 39.04 = 0.2033299;  1/f = 1.923077
    #   inner: 2 gamma/(1 - gamma) = 0.5104495
    #     Sum rho_i = (4 - 1.923077 + 0.5104495) / 7.938 mm = 2.587373 / 7.938 = 0.3259477 /mm
    #     F(rho)_i  = (1.923077 + 0.5104495) / 2.587373 = 0.9405396
    #   outer: 2 gamma/(1 + gamma) = 0.3379454
    #     Sum rho_o = (4 - 1.923077 - 0.3379454) / 7.938 mm = 1.738978 / 7.938 = 0.2190700 /mm
    #     F(rho)_o  = (1.923077 - 0.3379454) / 1.738978 = 0.9115307
    #   kappa from F(rho) = [(k^2+1) E(m) - 2 K(m)] / [(k^2-1) E(m)], m = 1 - 1/k^2 (bisection,
    #   AGM integrals):
    #     inner: kappa = 9.340868, K = 3.628248, E = 1.017946, delta* = 0.6017979
    #     outer: kappa = 7.265522, K = 3.380769, E = 1.027335, delta* = 0.6609780
    #   delta* = (2 K / pi) (pi / (2 kappa^2 E))^(1/3)
    #   K_c = (2 / delta*)^1.5 * E / (3 (1 - nu^2)) / sqrt(Sum rho),  E/(3 (1-nu^2)) = 7.619048e10 Pa
    #     inner: (2/0.6017979)^1.5 = 6.058466; / sqrt(325.9477 /m) = 0.3355695 -> K_i = 2.556794e10
    #     outer: (2/0.6609780)^1.5 = 5.263190; / sqrt(219.0700 /m) = 0.3555992 -> K_o = 2.709403e10
    #   series, n = 3/2: K = [K_i^(-2/3) + K_o^(-2/3)]^(-3/2) = 9.302895e9 N/m^1.5
    # Literature for a 6205 cites a combined K_c of roughly 8-12e9 N/m^1.5: consistent; the single
    # raceway contacts are about 2.6-2.7e10 each.
    hand = dict(
        gamma=0.2033299, sri=325.9477, Fi=0.9405396, sro=219.0700, Fo=0.9115307,
        ki=9.340868, Kki=3.628248, Eki=1.017946, dsi=0.6017979, Ki=2.556794e10,
        ko=7.265522, Kko=3.380769, Eko=1.027335, dso=0.6609780, Ko=2.709403e10, K=9.302895e9,
    )
    HAND = dict(rel=1e-6)  # the hand numbers are written to 7 significant digits

    # 1. the hand chain, recomputed with the independent AGM/bisection code, reproduces the numbers
    g = D6205 / DM6205
    assert g == pytest.approx(hand["gamma"], **HAND)
    sri = (4 - 1 / F6205 + 2 * g / (1 - g)) / D6205
    sro = (4 - 1 / F6205 - 2 * g / (1 + g)) / D6205
    Fi = (1 / F6205 + 2 * g / (1 - g)) / (sri * D6205)
    Fo = (1 / F6205 - 2 * g / (1 + g)) / (sro * D6205)
    assert (sri, Fi, sro, Fo) == pytest.approx((hand["sri"], hand["Fi"], hand["sro"], hand["Fo"]), **HAND)
    ki, Kki, Eki, dsi, Ki = _hand_contact(sri, Fi)
    ko, Kko, Eko, dso, Ko = _hand_contact(sro, Fo)
    assert (ki, Kki, Eki, dsi, Ki) == pytest.approx(
        (hand["ki"], hand["Kki"], hand["Eki"], hand["dsi"], hand["Ki"]), **HAND)
    assert (ko, Kko, Eko, dso, Ko) == pytest.approx(
        (hand["ko"], hand["Kko"], hand["Eko"], hand["dso"], hand["Ko"]), **HAND)
    assert (Ki ** (-2 / 3) + Ko ** (-2 / 3)) ** -1.5 == pytest.approx(hand["K"], **HAND)

    # 2. the library against the hand calculation, 1e-3 (brief)
    h = rb.hertz_ball_details(D6205, DM6205, F6205, F6205, 0.0)
    assert h.inner.sum_rho == pytest.approx(hand["sri"], rel=1e-3)
    assert h.inner.F_rho == pytest.approx(hand["Fi"], rel=1e-3)
    assert h.inner.kappa == pytest.approx(hand["ki"], rel=1e-3)
    assert h.inner.delta_star == pytest.approx(hand["dsi"], rel=1e-3)
    assert h.outer.kappa == pytest.approx(hand["ko"], rel=1e-3)
    assert h.outer.delta_star == pytest.approx(hand["dso"], rel=1e-3)
    assert h.inner.K == pytest.approx(hand["Ki"], rel=1e-3)
    assert h.outer.K == pytest.approx(hand["Ko"], rel=1e-3)
    K = rb.hertz_constant_ball(D6205, DM6205, F6205, F6205, 0.0)
    assert K == pytest.approx(hand["K"], rel=1e-3)
    assert 8e9 < K < 12e9  # the literature range quoted in the brief
    # and in fact the solver agrees with the hand chain to ~machine precision
    assert K == pytest.approx(hand["K"], rel=1e-6)


def test_hertz_cross_checks_harris_shortcut_and_hamrock_brewe():
    h = rb.hertz_ball_details(D6205, DM6205, F6205, F6205, 0.0, E=2.075e11, nu=0.3)
    for c in (h.inner, h.outer):
        # Harris (steel, E = 2.075e11): delta[mm] = 2.79e-4 delta* Q^(2/3) Sum rho[1/mm]^(1/3)
        # -> K [N/mm^1.5] = (2.79e-4 delta*)^-1.5 Sum rho^-0.5; x 1e3^1.5 -> N/m^1.5. 2.79e-4 is
        # printed to 3 digits (exact 2.786e-4): 0.5 %.
        K_harris = (2.79e-4 * c.delta_star) ** -1.5 / math.sqrt(c.sum_rho * 1e-3) * 1e3 ** 1.5
        assert c.K == pytest.approx(K_harris, rel=5e-3)
        # The same K as Hamrock-Brewe write it: pi kappa E' sqrt(R E / (4.5 K^3)) (identity, 1e-12)
        Ep = 2.075e11 / (1 - 0.09)
        K_hb = math.pi * c.kappa * Ep * math.sqrt(c.E_ell / (c.sum_rho * 4.5 * c.K_ell ** 3))
        assert c.K == pytest.approx(K_hb, rel=1e-12)
        # F(rho) equation satisfied by the solved kappa
        assert rb._F_of_kappa(c.kappa) == pytest.approx(c.F_rho, rel=1e-13)
    # Hamrock-Brewe closed-form approximations (kappa = 1.0339 a^0.636, E = 1.0003 + 0.5968/a,
    # K = 1.5277 + 0.6023 ln a, a = R_y/R_x), inner contact of the 6205: they claim a few %.
    g = D6205 / DM6205
    Rx = 1 / (2 / D6205 + 2 * g / ((1 - g) * D6205))
    Ry = 1 / (2 / D6205 - 1 / (F6205 * D6205))
    a = Ry / Rx  # 32.63584
    kap = 1.0339 * a ** 0.636
    Ea = 1.0003 + 0.5968 / a
    Ka = 1.5277 + 0.6023 * math.log(a)
    assert h.inner.kappa == pytest.approx(kap, rel=3e-2)
    assert h.inner.E_ell == pytest.approx(Ea, rel=3e-3)
    assert h.inner.K_ell == pytest.approx(Ka, rel=3e-3)
    Khb = math.pi * kap * 2.075e11 / 0.91 * math.sqrt(Ea / (h.inner.sum_rho * 4.5 * Ka ** 3))
    assert h.inner.K == pytest.approx(Khb, rel=3e-2)


def test_hertz_sphere_limits():
    # Ball of radius R on a flat (Sum rho = 2/R, F(rho) = 0, kappa = 1, delta* = 1): classical Hertz
    # K = (4/3) E* sqrt(R), E* = E/(2(1-nu^2)) for two equal materials (Johnson, Contact Mechanics,
    # eq. 4.23). 1e-12.
    R = 5e-3
    c = rb.hertz_point_contact(2.0 / R, 0.0, E=2.08e11, nu=0.3)
    assert c.delta_star == pytest.approx(1.0, rel=1e-15)
    assert c.kappa == 1.0
    Estar = 2.08e11 / (2 * (1 - 0.09))
    assert c.K == pytest.approx(4 / 3 * Estar * math.sqrt(R), rel=1e-12)
    # kappa grows monotonically with F(rho)
    ks = [rb.ellipticity(F) for F in (0.1, 0.5, 0.9, 0.99)]
    assert all(a < b for a, b in zip(ks, ks[1:]))
    with pytest.raises(ValueError):
        rb.ball_race_curvature(D6205, DM6205, 0.49, 0.0, "inner")


def test_palmgren_roller_constant():
    # Harris: Q = 8.06e4 l^(8/9) delta^(10/9), N and mm. l = length = 10 mm, delta = 10 um:
    #   8.06e4 * 10^(8/9) * 0.01^(10/9) = 8.06e4 * 7.742637 * 5.994843e-3 = 3741.1 N
    length, d = 10e-3, 10e-6
    Q_mm = 8.06e4 * 10.0 ** (8 / 9) * (d * 1e3) ** (10 / 9)
    assert Q_mm == pytest.approx(3741.1, rel=1e-4)
    assert rb.hertz_constant_line(length) * d ** (10 / 9) == pytest.approx(Q_mm, rel=1e-12)
    # both raceways in series, equal length: / 2^(10/9) = / 2.160119
    assert rb.hertz_constant_roller(length) == pytest.approx(rb.hertz_constant_line(length) / 2 ** (10 / 9), rel=1e-12)
    # E scaling is exactly 1 at Harris's steel
    assert rb.hertz_constant_line(length, E=2.075e11, nu=0.3) == pytest.approx(rb.hertz_constant_line(length),
                                                                               rel=1e-14)


# ----------------------------------------------------------------------------- kinematics


def test_cage_speed_and_vc_frequency():
    g = D6205 / DM6205
    w = 2 * math.pi * 25.0
    # inner rotating, outer fixed: FTF = (w/2)(1 - D cos a / d_m)
    assert rb.cage_speed(w, 0.0, D6205, DM6205) == pytest.approx(0.5 * w * (1 - g), rel=1e-14)
    # Ren et al. (2015) eq. (22): w_b = w r / (R + r), r = (d_m - D)/2, R = (d_m + D)/2 (same thing)
    r, R = (DM6205 - D6205) / 2, (DM6205 + D6205) / 2
    assert rb.cage_speed(w, 0.0, D6205, DM6205) == pytest.approx(w * r / (R + r), rel=1e-14)
    # outer rotating, inner fixed
    assert rb.cage_speed(0.0, w, D6205, DM6205) == pytest.approx(0.5 * w * (1 + g), rel=1e-14)
    # both rings together: rigid rotation
    assert rb.cage_speed(w, w, D6205, DM6205) == pytest.approx(w, rel=1e-14)
    # contact angle enters through cos a0
    a0 = deg(25)
    assert rb.cage_speed(w, 0.0, D6205, DM6205, a0) == pytest.approx(0.5 * w * (1 - g * math.cos(a0)), rel=1e-14)
    # VC frequency: 9 balls, 25 Hz shaft, fixed load: 9 * 12.5 * (1 - 0.2033299) = 89.62539 Hz
    fc = rb.cage_speed(25.0, 0.0, D6205, DM6205)
    assert rb.vc_frequency(9, fc) == pytest.approx(89.62539, rel=1e-6)
    # load turning with a carrier at f_load
    assert rb.vc_frequency(9, fc, 3.0) == pytest.approx(9 * (fc - 3.0), rel=1e-14)
    assert rb.vc_frequency(9, 1.0, 3.0) == pytest.approx(18.0, rel=1e-14)


# ----------------------------------------------------------------------------- element law


def test_delta_reduces_to_radial_projection_for_alpha0_zero():
    # alpha0 = 0, z = 0: delta_j = x cos phi_j + y sin phi_j - c_r exactly (to round-off);
    # small z adds z^2 / (2 A) to second order.
    x, y, cr = 1.3e-5, -0.7e-5, 2e-6
    phi = rb.element_angles(0.3, 12)
    r = x * np.cos(phi) + y * np.sin(phi)
    for A in (1e-4, A6205, 1e-2):
        delta, f, ang = rb.element_forces(x, y, 0.0, 0.3, 12, 1e10, 1.5, cr, 0.0, A)
        np.testing.assert_allclose(delta, r - cr, rtol=0, atol=1e-20)
        assert np.all(ang == 0.0)
        z = 1e-7
        delta_z = rb.element_forces(x, y, z, 0.3, 12, 1e10, 1.5, cr, 0.0, A)[0]
        np.testing.assert_allclose(delta_z - (r - cr), z * z / (2 * (A + r)), rtol=1e-6)
    # the cancellation-free delta equals the literal S - A - c_r (to the latter's round-off)
    a0, A, z = deg(30), A6205, 3e-6
    delta = rb.element_forces(x, y, z, 0.3, 12, 1e10, 1.5, cr, a0, A)[0]
    S = np.hypot(A * math.sin(a0) + z, A * math.cos(a0) + r)
    np.testing.assert_allclose(delta, S - A - cr, rtol=0, atol=1e-18)


def test_force_is_restoring_and_matches_definition():
    Kc, n, cr, a0, A, Z = 9.3e9, 1.5, 1e-6, deg(20), A6205, 11
    x, y, z = 2e-5, 1e-5, 5e-6
    delta, f, ang = rb.element_forces(x, y, z, 0.2, Z, Kc, n, cr, a0, A)
    phi = rb.element_angles(0.2, Z)
    Fx, Fy, Fz = rb.bearing_force(x, y, z, 0.2, Z, Kc, n, cr, a0, A)
    assert Fx == pytest.approx(-np.sum(f * np.cos(ang) * np.cos(phi)), rel=1e-13)
    assert Fy == pytest.approx(-np.sum(f * np.cos(ang) * np.sin(phi)), rel=1e-13)
    assert Fz == pytest.approx(-np.sum(f * np.sin(ang)), rel=1e-13)
    assert Fx * x + Fy * y + Fz * z < 0  # restoring
    np.testing.assert_array_equal(f > 0, delta > 0)
    np.testing.assert_allclose(f[delta > 0], Kc * delta[delta > 0] ** 1.5, rtol=1e-14)
    # all clear inside the clearance
    assert rb.bearing_force(0.5e-6, 0.0, 0.0, 0.0, Z, Kc, n, cr, 0.0, A) == (0.0, 0.0, 0.0)


CASES = [  # (Z, n, clearance, alpha0, A, displacement)
    (9, 1.5, 0.0, 0.0, A6205, (1.2e-5, -0.4e-5, 0.0)),
    (9, 1.5, 3e-6, 0.0, A6205, (1.2e-5, 0.8e-5, 1e-6)),
    (14, 1.5, 2e-6, deg(25), 5e-4, (0.9e-5, -1.1e-5, 4e-6)),
    (20, 1.5, -2e-6, deg(40), 5e-4, (1e-6, 1e-6, -5e-7)),      # preload: every element loaded
    (16, 10 / 9, 1e-6, 0.0, 2e-2, (1.5e-5, 0.5e-5, 0.0)),      # roller (A is large for a roller)
    (16, 10 / 9, -3e-6, deg(15), 2e-2, (1.0e-5, -0.6e-5, 2e-6)),
]


@pytest.mark.parametrize("Z,n,cr,a0,A,q", CASES)
def test_tangent_matches_central_difference(Z, n, cr, a0, A, q):
    Kc = 9.3e9 if n == 1.5 else 6e8
    args = (0.37, Z, Kc, n, cr, a0, A)
    delta = rb.element_forces(*q, *args)[0]
    h = 1e-10
    assert np.min(np.abs(delta)) > 1e3 * h  # no element within the FD stencil of contact onset
    K = rb.bearing_stiffness(*q, *args)
    K_fd = np.zeros((3, 3))
    for k in range(3):
        dq = np.zeros(3)
        dq[k] = h
        Fp = np.array(rb.bearing_force(*(np.array(q) + dq), *args))
        Fm = np.array(rb.bearing_force(*(np.array(q) - dq), *args))
        K_fd[:, k] = -(Fp - Fm) / (2 * h)
    scale = np.max(np.abs(K))
    np.testing.assert_allclose(K, K_fd, rtol=0, atol=1e-6 * scale)
    np.testing.assert_allclose(K, K.T, rtol=0, atol=1e-13 * scale)  # conservative law
    assert np.all(np.linalg.eigvalsh(0.5 * (K + K.T)) > -1e-12 * scale)


# ----------------------------------------------------------------------------- Stribeck


def _stribeck_limit(n):
    """2 pi / int_{-pi/2}^{pi/2} cos^(n+1) psi dpsi = 2 pi Gamma((n+3)/2) / (sqrt(pi) Gamma((n+2)/2))."""
    return 2 * math.pi * gamma((n + 3) / 2) / (math.sqrt(math.pi) * gamma((n + 2) / 2))


def test_stribeck_limits():
    assert _stribeck_limit(1.5) == pytest.approx(4.370096, rel=1e-6)
    assert _stribeck_limit(10 / 9) == pytest.approx(4.084991, rel=1e-6)


@pytest.mark.parametrize("n,target", [(1.5, 4.37), (10 / 9, 4.08)])
@pytest.mark.parametrize("Z", [30, 45])
@pytest.mark.parametrize("phase", [0.0, 0.5])  # element on the load line / load midway between two
def test_stribeck_ratio_from_static_solution(n, target, Z, phase):
    # Zero clearance, alpha0 = 0, radial load F_r on the inner ring along x, outer ring fixed:
    # solve the static deflection with the full law, take the element loads.
    Kc = 9.3e9 if n == 1.5 else 6e8
    A = A6205 if n == 1.5 else 2e-2
    Fr = 2000.0
    cage = phase * 2 * math.pi / Z
    x, y, z = rb.static_deflection(Fr, 0.0, cage, Z, Kc, n, 0.0, 0.0, A)
    assert abs(y) < 1e-9 * abs(x) and z == 0.0
    assert np.allclose(rb.bearing_force(x, y, z, cage, Z, Kc, n, 0.0, 0.0, A), (-Fr, 0.0, 0.0), atol=1e-7 * Fr)
    f = rb.element_forces(x, y, z, cage, Z, Kc, n, 0.0, 0.0, A)[1]
    ratio = f.max() * Z / Fr
    assert ratio == pytest.approx(rb.stribeck_ratio(Z, n, cage), rel=1e-9)  # the closed-form sum
    assert ratio == pytest.approx(target, rel=1e-2)                          # brief: 1 % for Z >= 30
    assert ratio == pytest.approx(_stribeck_limit(n), rel=1e-2)


def test_stribeck_textbook_range():
    # Harris (after Stribeck 1901): with an element on the load line, Z / sum cos^(5/2) psi_j is
    # about 4.37 for Z between 10 and 20 (the 4.37 is NOT only a large-Z limit). Computed
    # 4.364 (Z = 11) .. 4.379 (Z = 10); 4.385 at Z = 9. With the load midway between two
    # elements the ratio is lower for small Z (4.04 at Z = 10, 4.29 at Z = 20).
    for Z in range(10, 21):
        assert rb.stribeck_ratio(Z, 1.5, 0.0) == pytest.approx(4.37, rel=5e-3)
    assert rb.stribeck_ratio(9, 1.5, 0.0) == pytest.approx(4.385208, rel=1e-6)
    assert rb.stribeck_ratio(10, 1.5, math.pi / 10) == pytest.approx(4.043205, rel=1e-6)


def test_static_deflection_with_clearance_and_angle():
    # With clearance, Newton must start from a loaded state; check equilibrium and the load
    # direction; with alpha0 > 0 and Fa the axial equilibrium too.
    for (Fx, Fy, Fa, a0, cr) in [(1500.0, -800.0, 0.0, 0.0, 5e-6), (1000.0, 0.0, 800.0, deg(25), 2e-6)]:
        args = (0.1, 12, 9.3e9, 1.5, cr, a0, 5e-4)
        x, y, z = rb.static_deflection(Fx, Fy, *args, Fa=Fa)
        F = rb.bearing_force(x, y, z, *args)
        np.testing.assert_allclose(F, (-Fx, -Fy, -Fa), atol=1e-8 * math.hypot(Fx, Fy, Fa))
        assert math.hypot(x, y) > cr


# ----------------------------------------------------------------------------- numba kernel


@pytest.mark.equivalence
def test_kernel_contact_force_equals_reference_on_random_states():
    """gearnet.kernel.rolling.contact_force (the compiled law the right-hand side calls) against
    gearnet.physics.rolling_contact.bearing_force and loaded_count: balls and rollers, clearance and preload,
    contact angles of both signs, random cage angles. Tolerance 1e-12 of the force scale: round-off
    (the two evaluate delta the same way, the kernel with a rotation recurrence for the angles)."""
    rng = np.random.default_rng(20150101)
    n_loaded_total = 0
    for _trial in range(200):
        roller = rng.random() < 0.3
        Z = int(rng.choice((9, 12, 16, 20)))
        a0 = 0.0 if (roller or rng.random() < 0.4) else rng.uniform(-0.7, 0.7)
        par = dict(Kc=6e8 if roller else 9.3e9, n=10 / 9 if roller else 1.5, clearance=rng.uniform(-3e-6, 6e-6),
                   alpha0=a0, A=2e-2 if roller else rng.uniform(2e-4, 6e-4),
                   cage_speed=rng.uniform(-300, 300), cage_phase=rng.uniform(0, 2 * math.pi))
        rb_par = kr.pack_rb_par(**par, Z=Z)[None, :]
        rows = 2 if (a0 and rng.random() < 0.5) else 1
        rb_int = np.array([[Z, rows]], dtype=np.int64)
        x, y = rng.uniform(-1.5e-5, 1.5e-5, 2)
        z = 0.0 if rng.random() < 0.3 else rng.uniform(-1.5e-5, 1.5e-5)
        t = rng.uniform(0, 2.0)
        args = (par["cage_phase"] + par["cage_speed"] * t, Z, par["Kc"], par["n"], par["clearance"], a0, par["A"])
        row_args = [args] if rows == 1 else [args, args[:5] + (-a0,) + args[6:]]  # the pair's second row at -a0
        ref = sum(np.array(rb.bearing_force(x, y, z, *a)) for a in row_args)
        Fx, Fy, Fz, nl = kr.contact_force(t, x, y, z, rb_par, rb_int, 0)
        scale = max(np.abs(ref).max(), 1e-300)
        np.testing.assert_allclose([Fx, Fy, Fz], ref, rtol=0, atol=1e-12 * scale)
        assert nl == sum(rb.loaded_count(x, y, z, *a) for a in row_args)
        n_loaded_total += nl
    assert n_loaded_total > 300  # the random states do load elements
