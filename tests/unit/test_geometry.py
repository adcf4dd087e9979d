"""Unit tests of gearnet.physics.gear_geometry against hand calculations.

Gear data: Ren et al. (2015) (Ren et al. 2015) Table 1:
  planetary (spur): ring 123, sun 27, planet 48 teeth, m = 12 mm, alpha = 22.5 deg
  intermediate (helical): gear 1 104, gear 2 23, m_n = 10 mm, beta = 13.5 deg, alpha_n = 22.5 deg
  high speed (helical): gear 3 98, gear 4 25, m_n = 6.5 mm, beta = 15 deg, alpha_n = 20 deg

Tolerances: the hand-calculated values below are written to 7 significant digits, so they are
checked to rel 1e-6 unless a test says otherwise; identities that hold exactly in floating point
(up to round-off) are checked to 1e-12.
"""

import math

import numpy as np
import pytest

from gearnet.physics import gear_geometry as g

deg = math.radians
HAND = dict(rel=1e-6)  # 7 significant digits in the hand calculations


# ----------------------------------------------------------------------------- basic geometry


def test_spur_transverse_equals_normal():
    # beta = 0: alpha_t = alpha_n, m_t = m_n, beta_b = 0 (exact identities, tol 1e-15 round-off).
    assert g.transverse_pressure_angle(deg(22.5), 0.0) == pytest.approx(deg(22.5), abs=1e-15)
    assert g.transverse_module(12e-3, 0.0) == pytest.approx(12e-3, abs=1e-18)
    assert g.base_helix_angle(deg(22.5), 0.0) == pytest.approx(0.0, abs=1e-15)


def test_planetary_base_radii():
    # m = 12 mm, alpha = 22.5 deg, cos 22.5 deg = 0.9238795
    # sun:    r = 27 * 12 / 2 = 162 mm, rb = 162 * 0.9238795 = 149.6685 mm
    # planet: r = 48 * 12 / 2 = 288 mm, rb = 288 * 0.9238795 = 266.0773 mm
    # ring:   r = 123 * 12 / 2 = 738 mm, rb = 738 * 0.9238795 = 681.8231 mm
    m, a = 12e-3, deg(22.5)
    assert g.pitch_radius(27, m, 0.0) == pytest.approx(0.162, rel=1e-12)
    assert g.base_radius(27, m, a, 0.0) == pytest.approx(0.1496685, **HAND)
    assert g.base_radius(48, m, a, 0.0) == pytest.approx(0.2660773, **HAND)
    assert g.base_radius(123, m, a, 0.0) == pytest.approx(0.6818231, **HAND)


def test_intermediate_stage_helical_geometry():
    # beta = 13.5 deg: cos beta = 0.9723699; tan 22.5 deg = 0.4142136
    # tan alpha_t = 0.4142136 / 0.9723699 = 0.4259835 -> alpha_t = 0.4027034 rad (23.07321 deg)
    # cos alpha_t = 0.9200049; m_t = 10 / 0.9723699 = 10.28415 mm
    # gear 1: r = 104 * 10.28415 / 2 = 534.7759 mm, rb = 534.7759 * 0.9200049 = 491.9964 mm
    # gear 2: r =  23 * 10.28415 / 2 = 118.2677 mm, rb = 118.2677 * 0.9200049 = 108.8069 mm
    # tan beta_b = tan 13.5 deg * cos alpha_t = 0.2400788 * 0.9200049 = 0.2208737
    #   -> beta_b = 12.45515 deg
    m, an, b = 10e-3, deg(22.5), deg(13.5)
    assert g.transverse_pressure_angle(an, b) == pytest.approx(0.4027034, **HAND)
    assert g.transverse_module(m, b) == pytest.approx(10.28415e-3, **HAND)
    assert g.pitch_radius(104, m, b) == pytest.approx(0.5347759, **HAND)
    assert g.base_radius(104, m, an, b) == pytest.approx(0.4919964, **HAND)
    assert g.base_radius(23, m, an, b) == pytest.approx(0.1088069, **HAND)
    assert math.degrees(g.base_helix_angle(an, b)) == pytest.approx(12.45515, **HAND)


def test_high_speed_stage_helical_geometry():
    # beta = 15 deg: cos beta = 0.9659258; tan 20 deg = 0.3639702
    # tan alpha_t = 0.3639702 / 0.9659258 = 0.3768097 -> alpha_t = 20.64690 deg, cos = 0.9357712
    # m_t = 6.5 / 0.9659258 = 6.729295 mm
    # gear 3: r = 98 * 6.729295 / 2 = 329.7355 mm, rb = 329.7355 * 0.9357712 = 308.5570 mm
    # gear 4: r = 25 * 6.729295 / 2 =  84.11619 mm, rb = 84.11619 * 0.9357712 = 78.71351 mm
    m, an, b = 6.5e-3, deg(20.0), deg(15.0)
    assert math.degrees(g.transverse_pressure_angle(an, b)) == pytest.approx(20.64690, **HAND)
    assert g.base_radius(98, m, an, b) == pytest.approx(0.3085570, **HAND)
    assert g.base_radius(25, m, an, b) == pytest.approx(0.07871351, **HAND)


def test_tip_radius_external_and_internal():
    # planet: 288 + 12 = 300 mm; ring: 738 - 12 = 726 mm (exact up to round-off, 1e-12).
    assert g.tip_radius(48, 12e-3, 0.0) == pytest.approx(0.300, rel=1e-12)
    assert g.tip_radius(123, 12e-3, 0.0, internal=True) == pytest.approx(0.726, rel=1e-12)


def test_planetary_center_distances_consistent():
    # z_s + 2 z_p = 27 + 96 = 123 = z_r, so
    # sun-planet  a = (27 + 48) * 12 / 2 = 450 mm
    # ring-planet a = (123 - 48) * 12 / 2 = 450 mm   (exact identity, tol 1e-12)
    m = 12e-3
    a_sp = g.center_distance(27, 48, m, 0.0)
    a_rp = g.center_distance(48, 123, m, 0.0, internal=True)
    assert 27 + 2 * 48 == 123
    assert a_sp == pytest.approx(0.450, rel=1e-12)
    assert a_rp == pytest.approx(a_sp, rel=1e-12)


def test_helical_center_distance():
    # intermediate: a = (104 + 23) * 10.28415 / 2 = 653.0436 mm
    assert g.center_distance(104, 23, 10e-3, deg(13.5)) == pytest.approx(0.6530436, **HAND)


# ----------------------------------------------------------------------------- contact ratios


def test_contact_ratio_standard_20deg_spur_pair():
    # z1 = z2 = 20, m = 1, alpha = 20 deg (textbook value 1.557):
    # ra = 11, rb = 10 cos 20 = 9.396926, sqrt(121 - 88.30222) = 5.718198
    # a sin alpha = 20 * 0.3420201 = 6.840403; p_b = pi cos 20 = 2.952131
    # eps = (2 * 5.718198 - 6.840403) / 2.952131 = 1.556838      (tol 1e-3 as briefed; also 1e-6)
    eps = g.transverse_contact_ratio(20, 20, 1.0, deg(20.0), 0.0)
    assert eps == pytest.approx(1.557, abs=1e-3)
    assert eps == pytest.approx(1.556838, **HAND)
    # Scale invariance: the same pair at m = 1 mm (tol: round-off, 1e-12)
    assert g.transverse_contact_ratio(20, 20, 1e-3, deg(20.0), 0.0) == pytest.approx(eps, rel=1e-12)


def test_contact_ratio_ring_planet():
    # planet z1 = 48, ring z2 = 123, m = 12 mm, alpha = 22.5 deg (internal formula):
    # rb1 = 266.0773, ra1 = 300 -> sqrt(300^2 - 266.0773^2) = 138.5744 mm
    # rb2 = 681.8231, ra2 = 726 -> sqrt(726^2 - 681.8231^2) = 249.3858 mm
    # a sin alpha = 450 * 0.3826834 = 172.2075 mm; p_b = pi * 12 * 0.9238795 = 34.82944 mm
    # eps = (138.5744 - 249.3858 + 172.2075) / 34.82944 = 1.762767
    eps = g.transverse_contact_ratio(48, 123, 12e-3, deg(22.5), 0.0, internal=True)
    assert eps == pytest.approx(1.762767, **HAND)


def test_contact_ratio_sun_planet_and_helical_stages_in_range():
    # All seed meshes have 1 < eps_alpha < 2 (so the rectangular wave applies). Values (this code,
    # cross-checked with the formula by hand to 4 digits): sun-planet 1.582, gear 1-2 1.545,
    # gear 3-4 1.646.
    sp = g.transverse_contact_ratio(27, 48, 12e-3, deg(22.5), 0.0)
    i12 = g.transverse_contact_ratio(23, 104, 10e-3, deg(22.5), deg(13.5))
    i34 = g.transverse_contact_ratio(25, 98, 6.5e-3, deg(20.0), deg(15.0))
    assert sp == pytest.approx(1.582, abs=1e-3)
    assert i12 == pytest.approx(1.545, abs=1e-3)
    assert i34 == pytest.approx(1.646, abs=1e-3)
    # symmetric in z1, z2 for an external pair (tol 1e-12 round-off)
    assert g.transverse_contact_ratio(48, 27, 12e-3, deg(22.5), 0.0) == pytest.approx(sp, rel=1e-12)


def test_overlap_ratio():
    # b = 0.1 m, m_n = 10 mm, beta = 13.5 deg: 0.02334454 / 0.03141593 = 0.7430797
    assert g.overlap_ratio(0.1, 10e-3, deg(13.5)) == pytest.approx(0.7430797, **HAND)
    assert g.overlap_ratio(0.1, 10e-3, 0.0) == 0.0


# ----------------------------------------------------------------------------- stiffness, damping


def test_iso6336_mesh_stiffness():
    # c_gamma_alpha = 1.4e10 * (0.75 * 1.6 + 0.25) = 1.4e10 * 1.45 = 2.03e10 N/m^2
    # k = 2.03e10 * 0.1 = 2.03e9 N/m (exact decimal arithmetic, tol 1e-12)
    assert g.iso6336_mesh_stiffness(0.1, 1.6) == pytest.approx(2.03e9, rel=1e-12)
    # c' = 14 N/(mm um) in SI
    assert g.C_PRIME_STEEL == pytest.approx(14.0 / (1e-3 * 1e-6), rel=1e-12)


def test_mesh_damping_hand_and_fixed_gear():
    # k = 1e9, J_i = 1 kg m^2, rb_i = 0.1 m, J_j = inf (fixed ring):
    # m_e = 1 / (0.01 / 1 + 0) = 100 kg; c = 2 * 0.05 * sqrt(1e9 * 100) = 31622.78 N s/m
    c = g.mesh_damping(1e9, 1.0, 0.1, math.inf, 0.5, 0.05)
    assert c == pytest.approx(31622.78, **HAND)
    # two equal gears: m_e halves -> c / sqrt(2) (tol 1e-12 round-off)
    c2 = g.mesh_damping(1e9, 1.0, 0.1, 1.0, 0.1, 0.05)
    assert c2 == pytest.approx(c / math.sqrt(2.0), rel=1e-12)
    with pytest.raises(ValueError):
        g.mesh_damping(1e9, math.inf, 0.1, math.inf, 0.1, 0.05)


# ----------------------------------------------------------------------------- planetary phasing


def test_assembly_condition_three_planets():
    # (27 + 123) = 150 = 3 * 50: three equally spaced planets fit
    # psi = 0, 100, 200 deg: 150 * 100 / 360 = 41.67 -> not an integer
    assert g.planet_assembly_ok(27, 123, g.equally_spaced(3))
    assert not g.planet_assembly_ok(27, 123, np.radians([0.0, 100.0, 200.0]))
    # 150 / 4 = 37.5: four equally spaced planets do not fit
    assert not g.planet_assembly_ok(27, 123, g.equally_spaced(4))


def test_equally_spaced():
    # 2 pi k / 3 (tol 1e-15 round-off)
    np.testing.assert_allclose(g.equally_spaced(3), [0.0, 2 * math.pi / 3, 4 * math.pi / 3],
                               rtol=0, atol=1e-15)
    with pytest.raises(ValueError):
        g.equally_spaced(0)


def test_planet_phases_seed_in_phase():
    # z_s = 27, z_r = 123, 3 equal planets: 27 / 3 = 9 and 123 / 3 = 41 whole cycles ->
    # all planets mesh in phase (phases 0, round-off snapped; tol 1e-12).
    sun, ring = g.planet_mesh_phases(27, 123, g.equally_spaced(3))
    np.testing.assert_allclose(sun, 0.0, atol=1e-12)
    np.testing.assert_allclose(ring, 0.0, atol=1e-12)
    assert np.all((sun >= 0) & (sun < 1)) and np.all((ring >= 0) & (ring < 1))


def test_planet_phases_sequential():
    # z_s = 31, z_r = 89 (sum 120 = 5 * 24), 5 equal planets, psi_n - psi_1 = 2 pi k / 5:
    # sun:  frac(31 k / 5)  = frac(6.2 k)   -> 0, 0.2, 0.4, 0.6, 0.8
    # ring: frac(-89 k / 5) = frac(-17.8 k) -> 0, 0.2, 0.4, 0.6, 0.8
    # (tol 1e-9: products of ~1e2 cycles carry ~1e-13 round-off)
    psi = g.equally_spaced(5)
    assert g.planet_assembly_ok(31, 89, psi)
    sun, ring = g.planet_mesh_phases(31, 89, psi)
    np.testing.assert_allclose(sun, [0.0, 0.2, 0.4, 0.6, 0.8], atol=1e-9)
    np.testing.assert_allclose(ring, [0.0, 0.2, 0.4, 0.6, 0.8], atol=1e-9)
    # measured from planet 1: rotating all planets by 0.3 rad changes nothing
    sun2, ring2 = g.planet_mesh_phases(31, 89, psi + 0.3)
    np.testing.assert_allclose(sun2, sun, atol=1e-9)
    np.testing.assert_allclose(ring2, ring, atol=1e-9)


def test_planet_phases_unequal():
    # z_s = 27, z_r = 123, psi = 0, 120, 252 deg (150 * 252 / 360 = 105, assembles):
    # sun:  frac(27 * 252 / 360) = frac(18.9)    = 0.9
    # ring: frac(-123 * 252 / 360) = frac(-86.1) = 0.9
    psi = np.radians([0.0, 120.0, 252.0])
    assert g.planet_assembly_ok(27, 123, psi)
    sun, ring = g.planet_mesh_phases(27, 123, psi)
    np.testing.assert_allclose(sun, [0.0, 0.0, 0.9], atol=1e-9)
    np.testing.assert_allclose(ring, [0.0, 0.0, 0.9], atol=1e-9)


# ----------------------------------------------------------------------------- stiffness tables


def test_constant_table():
    np.testing.assert_array_equal(g.stiffness_table("constant", n_points=64), np.ones(64))


@pytest.mark.parametrize("eps", [1.2, 1.557, 1.76])
def test_rectangular_table_mean_ratio_and_duty(eps):
    n = 2048
    t = g.stiffness_table("rectangular", n_points=n, eps_alpha=eps)
    assert t.shape == (n,)
    # mean is renormalised to 1 (tol 1e-12: round-off of a 2048-term sum)
    assert t.mean() == pytest.approx(1.0, abs=1e-12)
    # plateaus survive the smoothing, so k_double / k_single = 2 (tol 1e-12 round-off)
    assert t.max() / t.min() == pytest.approx(2.0, rel=1e-12)
    # unsmoothed k_single = 1 / (1 + (eps - 1)(2 - 1)) = 1 / eps; the raised-cosine ramps are
    # antisymmetric about the switches, so only the sampling of the ramps changes the mean:
    # tol 1e-3 (ramp of 0.02 cycles sampled at 1/2048)
    assert t.min() == pytest.approx(1.0 / eps, rel=1e-3)
    # double contact (above the midpoint) for the fraction eps - 1 of the cycle, starting at 0;
    # tol 2 samples
    mid = 0.5 * (t.max() + t.min())
    assert np.mean(t > mid) == pytest.approx(eps - 1.0, abs=2.0 / n)
    # ramps span tau = +/-0.01 about each switch: tau = 0.02 is on the double plateau and
    # tau = 0.98 on the single one (tol 1e-12 round-off)
    assert t[round(0.02 * n)] == pytest.approx(t.max(), rel=1e-12)
    assert t[round(0.98 * n)] == pytest.approx(t.min(), rel=1e-12)


def test_rectangular_table_is_smooth():
    # raised-cosine ramp of width w: max slope = (k_d - k_s) pi / (2 w) per cycle, so adjacent
    # samples differ by at most that / n (plus 1e-12 round-off); a hard edge would jump k_d - k_s.
    n, w, eps = 2048, 0.02, 1.6
    t = g.stiffness_table("rectangular", n_points=n, eps_alpha=eps, edge_width=w)
    jump = np.abs(np.diff(np.append(t, t[0])))  # periodic
    bound = (t.max() - t.min()) * math.pi / (2 * w) / n
    assert jump.max() <= bound + 1e-12
    # hard wave (edge_width = 0) for comparison has a full jump
    hard = g.stiffness_table("rectangular", n_points=n, eps_alpha=eps, edge_width=0.0)
    assert np.abs(np.diff(hard)).max() == pytest.approx(hard.max() - hard.min(), rel=1e-12)
    assert hard.mean() == pytest.approx(1.0, abs=1e-12)


def test_rectangular_table_other_ratio():
    # k_d / k_s = 1.5 (tol 1e-12 round-off)
    t = g.stiffness_table("rectangular", eps_alpha=1.5, double_to_single=1.5)
    assert t.mean() == pytest.approx(1.0, abs=1e-12)
    assert t.max() / t.min() == pytest.approx(1.5, rel=1e-12)


def test_rectangular_table_errors():
    with pytest.raises(ValueError, match="not implemented"):
        g.stiffness_table("rectangular", eps_alpha=2.1)
    with pytest.raises(ValueError, match="Fourier"):
        g.stiffness_table("rectangular", eps_alpha=2.0)
    with pytest.raises(ValueError, match="exceed 1"):
        g.stiffness_table("rectangular", eps_alpha=0.95)
    with pytest.raises(ValueError, match="eps_alpha"):
        g.stiffness_table("rectangular")
    with pytest.raises(ValueError, match="edge_width"):
        g.stiffness_table("rectangular", eps_alpha=1.01, edge_width=0.02)
    with pytest.raises(ValueError, match="unknown"):
        g.stiffness_table("triangular")


def test_fourier_table():
    # k/k_mean = 1 + 0.1 cos(2 pi tau) + 0.05 sin(2 pi tau) + 0.02 cos(4 pi tau)
    # tau = 0:    1 + 0.1 + 0 + 0.02   = 1.12
    # tau = 0.25: 1 + 0 + 0.05 - 0.02  = 1.03
    # tau = 0.5:  1 - 0.1 + 0 + 0.02   = 0.92
    # mean over whole samples of a cycle is exactly 1 (tol 1e-12 round-off)
    n = 1024
    t = g.stiffness_table("fourier", n_points=n, fourier=[(0.1, 0.05), (0.02, 0.0)])
    assert t.mean() == pytest.approx(1.0, abs=1e-12)
    assert t[0] == pytest.approx(1.12, abs=1e-12)
    assert t[n // 4] == pytest.approx(1.03, abs=1e-12)
    assert t[n // 2] == pytest.approx(0.92, abs=1e-12)


def test_fourier_table_errors():
    with pytest.raises(ValueError, match="<= 0"):
        g.stiffness_table("fourier", fourier=[(1.5, 0.0)])
    with pytest.raises(ValueError):
        g.stiffness_table("fourier")
    with pytest.raises(ValueError, match="Nyquist"):
        g.stiffness_table("fourier", n_points=8, fourier=[(0.0, 0.0)] * 3 + [(0.1, 0.0)])


# ----------------------------------------------------------------------------- bodies


def test_mass_inertia_disc():
    # solid: R = 0.1 m, b = 0.05 m, rho = 7850 kg/m^3:
    #   m = 7850 * pi * 0.01 * 0.05 = 12.33075 kg; J = 12.33075 * 0.01 / 2 = 0.06165376 kg m^2
    m, J = g.mass_inertia_disc(0.1, 0.05, 7850.0)
    assert m == pytest.approx(12.33075, **HAND)
    assert J == pytest.approx(0.06165376, **HAND)
    # annular, bore 0.05 m: m = 7850 * pi * 0.0075 * 0.05 = 9.248063 kg;
    #   J = 9.248063 * (0.01 + 0.0025) / 2 = 0.05780040 kg m^2
    m, J = g.mass_inertia_disc(0.1, 0.05, 7850.0, bore_radius=0.05)
    assert m == pytest.approx(9.248063, **HAND)
    assert J == pytest.approx(0.05780040, **HAND)
    with pytest.raises(ValueError):
        g.mass_inertia_disc(0.1, 0.05, 7850.0, bore_radius=0.1)
