"""Tests of gearnet.physics.wind: Kaimal AR wind speed (docs/model.md section 4, Ren et al. (2015) section 3.1).

Sources named in the tests: IEC 61400-1 ed. 3 (normal turbulence model, section 6.3.1.3; Kaimal
spectrum and integral scale, annex B), docs/model.md section 4 (P = 1/2 rho pi R^2 v^3 C_p, correcting
Ren et al. (2015) eq. 18), Ren et al. (2015) eq. 19 (T_in = P / omega, T_out = T_in / i).
"""

import math
import os

import numpy as np
import pytest
from scipy import integrate, signal

from gearnet.input import series
from gearnet.physics import wind

V = 11.0            # m/s, rated-ish mean wind speed
DT = 0.1            # s
HOUR = 3600.0       # s
SEEDS = range(10)   # 10 x 1 h = 10 h of wind in total
SIGMA = 0.14 * (0.75 * V + 5.6)     # class B: 1.939 m/s
LENGTH = 8.1 * 0.7 * 60.0           # z_hub = 90 m > 60 m: 340.2 m


@pytest.fixture(scope="module")
def ten_hours():
    """Ten independent one-hour series (class B, z_hub = 90 m, dt = 0.1 s)."""
    return np.array([wind.generate_wind(V, HOUR, DT, "B", hub_height=90.0, seed=s)[1]
                     for s in SEEDS])


# --- Kaimal model --------------------------------------------------------------------------

def test_kaimal_sigma_and_length():
    # Source: IEC 61400-1 ed. 3, NTM sigma_1 = I_ref (0.75 V_hub + b), b = 5.6 m/s, I_ref 0.16 / 0.14
    # / 0.12; Lambda_1 = 0.7 min(z, 60 m), L_u = 8.1 Lambda_1.  Hand values, tolerance 1e-12.
    assert wind.kaimal_sigma(11.0, "A") == pytest.approx(0.16 * 13.85, rel=1e-12)
    assert wind.kaimal_sigma(11.0, "B") == pytest.approx(1.939, rel=1e-12)
    assert wind.kaimal_sigma(11.0, "C") == pytest.approx(0.12 * 13.85, rel=1e-12)
    assert wind.kaimal_sigma(11.0, "b") == pytest.approx(1.939, rel=1e-12)
    assert wind.kaimal_sigma(11.0, "A", intensity=0.1) == pytest.approx(1.1, rel=1e-12)
    assert wind.kaimal_length(90.0) == pytest.approx(340.2, rel=1e-12)
    assert wind.kaimal_length(60.0) == pytest.approx(340.2, rel=1e-12)
    assert wind.kaimal_length(30.0) == pytest.approx(170.1, rel=1e-12)


def test_kaimal_spectrum_level_and_variance():
    # Source: the Kaimal formula; S(0) = 4 sigma^2 L/V, and int_0^inf S df = sigma^2 analytically
    # (int (1 + 6 f T)^(-5/3) df = 1/(4T)).  Tolerance 1e-12 for S(0), 1e-8 for the quadrature.
    assert wind.kaimal_spectrum(0.0, V, SIGMA, LENGTH) == pytest.approx(
        4 * SIGMA ** 2 * LENGTH / V, rel=1e-12)
    f = np.array([0.01, 0.1, 1.0])
    expected = 4 * SIGMA ** 2 * (LENGTH / V) / (1 + 6 * f * LENGTH / V) ** (5 / 3)
    np.testing.assert_allclose(wind.kaimal_spectrum(f, V, SIGMA, LENGTH), expected, rtol=1e-12)
    total, _ = integrate.quad(wind.kaimal_spectrum, 0, np.inf, args=(V, SIGMA, LENGTH),
                              epsabs=0, epsrel=1e-11, limit=200)
    assert total == pytest.approx(SIGMA ** 2, rel=1e-8)


def test_kaimal_autocovariance_against_closed_form():
    # Source: closed form R(tau) = sigma^2 (2/3) Re[e^(-iw) (-iw)^(2/3) Gamma(-2/3, -iw)],
    # w = 2 pi tau V / (6 L), evaluated with mpmath at 30 digits (V = 11, L = 340.2,
    # sigma = 1.939).  Tolerance 1e-8 relative plus 1e-9 sigma^2 absolute (QUADPACK's absolute
    # accuracy, about 2e-11 sigma^2 here); R(0) = sigma^2 exactly; R even in tau.
    lags = np.array([0.1, 1.0, 10.0, 30.0, 100.0, 1000.0])
    reference = np.array([3.6467338714461, 3.25414815211228, 1.90403318347734,
                          0.948098288263822, 0.237297557082657, 0.00361328303135872])
    r = wind.kaimal_autocovariance(lags, V, SIGMA, LENGTH)
    np.testing.assert_allclose(r, reference, rtol=1e-8, atol=1e-9 * SIGMA ** 2)
    assert wind.kaimal_autocovariance(0.0, V, SIGMA, LENGTH) == SIGMA ** 2
    np.testing.assert_array_equal(wind.kaimal_autocovariance(-lags, V, SIGMA, LENGTH), r)


# --- AR fit ----------------------------------------------------------------------------------

def _ar_autocovariance(phi, noise_var, nfft=2 ** 18):
    """AR autocovariance by the inverse FFT of noise_var / |A(e^iw)|^2 (independent of Yule-Walker)."""
    a = np.fft.rfft(np.concatenate([[1.0], -np.asarray(phi)]), n=nfft)
    return np.fft.irfft(noise_var / np.abs(a) ** 2, n=nfft)


def test_fit_ar_reproduces_autocovariance_at_first_lags():
    # Source: Yule-Walker property - the fitted AR(p) has the target autocovariance at lags 0..p.
    # The AR autocovariance is computed independently from (phi, noise_var) by an inverse FFT
    # of its spectrum (2^18 points, 7 h at dt = 0.1 s, far beyond the 33 s slowest pole).
    # Tolerance 1e-9 sigma^2 at lags 0..p (measured 2e-14).
    phi, noise_var = wind.fit_ar(DT, None, V, SIGMA, LENGTH)
    p = phi.size
    r_ar = _ar_autocovariance(phi, noise_var)[:p + 1]
    target = wind.kaimal_autocovariance(np.arange(p + 1) * DT, V, SIGMA, LENGTH)
    np.testing.assert_allclose(r_ar, target, rtol=0, atol=1e-9 * SIGMA ** 2)
    # A fixed order fits too: AR(8) at lags 0..8.
    phi8, nv8 = wind.fit_ar(DT, 8, V, SIGMA, LENGTH)
    assert phi8.shape == (8,)
    np.testing.assert_allclose(_ar_autocovariance(phi8, nv8)[:9], target[:9], rtol=0,
                               atol=1e-9 * SIGMA ** 2)


def test_default_order_is_smallest_within_half_a_db():
    # Source: the documented rule in gearnet.physics.wind - smallest ladder order whose AR spectrum is
    # within ORDER_TOL_DB = 0.5 dB of the sampled Kaimal spectrum on 0.005..1 Hz.  For V = 11 m/s,
    # L = 340.2 m, dt = 0.1 s that is 384; the ladder step below (256) misses the 0.5 dB.
    # Against the plain (unaliased) Kaimal spectrum the deviation stays below 0.5 dB + the
    # +0.39 dB of aliasing at 1 Hz, i.e. tolerance 0.9 dB.
    phi, nv = wind.fit_ar(DT, None, V, SIGMA, LENGTH)
    assert phi.size == 384
    f = np.geomspace(0.005, 1.0, 400)
    kaimal = wind.kaimal_spectrum(f, V, SIGMA, LENGTH)
    dev = 10 * np.log10(wind.ar_spectrum(f, phi, nv, DT) / kaimal)
    assert np.max(np.abs(dev)) < 0.9
    sampled = wind._sampled_kaimal_spectrum(f, DT, LENGTH / V, SIGMA)
    assert np.max(np.abs(10 * np.log10(wind.ar_spectrum(f, phi, nv, DT) / sampled))) <= 0.5
    phi256, nv256 = wind.fit_ar(DT, 256, V, SIGMA, LENGTH)
    assert np.max(np.abs(10 * np.log10(wind.ar_spectrum(f, phi256, nv256, DT) / sampled))) > 0.5


# --- generated series --------------------------------------------------------------------------

def test_time_grid_and_shape():
    t, v = wind.generate_wind(V, 60.0, 0.05, seed=1)
    assert t.shape == v.shape == (1201,)
    assert t[0] == 0.0 and t[-1] == pytest.approx(60.0, abs=1e-9)
    np.testing.assert_allclose(np.diff(t), 0.05, rtol=1e-9)
    # shorter than the AR order (768 at dt = 0.05 s): drawn from the stationary start alone
    t, v = wind.generate_wind(V, 1.0, 0.05, seed=1)
    assert t.shape == v.shape == (21,) and np.all(np.isfinite(v))
    t, v = wind.generate_wind(V, 0.05, 0.05, seed=1)
    assert t.shape == (2,)


def test_stationary_from_the_first_sample():
    # Source: stationarity of the AR process started from N(0, toeplitz(R(0..p-1))).  Over 1000
    # seeds of 40 s (400 samples, the AR order is 384), the ensemble variance at the first sample,
    # at the start of the recursion (index p) and at the end is sigma^2, and the mean square
    # one-step increment across the hand-over p-1 -> p is 2 (R(0) - R(dt)).  Tolerance 15 %
    # (sampling scatter 4.5 % rms); a wrongly ordered initial state gives an increment 20 x larger.
    p = wind.fit_ar(DT, None, V, SIGMA, LENGTH)[0].size
    x = np.array([wind.generate_wind(V, 40.0, DT, seed=s)[1] for s in range(1000)]) - V
    assert x.shape[1] > p + 1
    for i in (0, p, x.shape[1] - 1):
        assert np.mean(x[:, i] ** 2) == pytest.approx(SIGMA ** 2, rel=0.15)
    r0, r1 = SIGMA ** 2, wind.kaimal_autocovariance(DT, V, SIGMA, LENGTH)
    for i in (0, p - 1, x.shape[1] - 2):
        assert np.mean((x[:, i + 1] - x[:, i]) ** 2) == pytest.approx(2 * (r0 - r1), rel=0.15)


def test_mean_and_std_over_ten_hours(ten_hours):
    # Source: target V and sigma = I_ref (0.75 V + 5.6) (IEC 61400-1 NTM, class B).  Tolerance
    # 5 % each, over 10 x 1 h.  Sampling scatter over 10 h (measured over 200 one-hour series):
    # about 1 % for the mean and 1.4 % for the standard deviation (4.4 % for one hour).
    v = ten_hours.ravel()
    assert abs(v.mean() / V - 1) < 0.05
    assert abs(v.std() / SIGMA - 1) < 0.05


def _bands(lo=0.005, hi=1.0, per_decade=10, min_width=0.005):
    """Band edges 1/10 decade wide but never narrower than 0.005 Hz (6 bins of a 20-min Welch)."""
    edges = [lo]
    while edges[-1] < hi * (1 - 1e-12):
        edges.append(min(hi, max(edges[-1] * 10 ** (1 / per_decade), edges[-1] + min_width)))
    return np.array(edges)


def test_spectrum_over_ten_hours(ten_hours):
    # Source: Kaimal spectrum (IEC 61400-1 annex B).  Tolerance +/- 1.5 dB between 0.005 and 1 Hz.
    # Welch periodogram, 20-minute Hann segments with 50 % overlap (5 per hour), averaged over the
    # ten seeds (50 segments), then averaged over bands 1/10 decade wide but at least 0.005 Hz
    # (20 bands): a single Welch bin scatters by 0.65 - 0.75 dB rms, so over the 1195 bins the
    # largest single-bin excursion is 2.0 - 2.8 dB whatever the model.  The band averages scatter
    # by 0.05 - 0.4 dB rms; over 30 independent sets of ten seeds their largest deviation was
    # 0.34 - 0.92 dB (0.48 dB for seeds 0-9).  The fitted AR itself is within 0.5 dB of the sampled
    # Kaimal spectrum, and aliasing at dt = 0.1 s adds +0.39 dB at 1 Hz.
    f, pxx = signal.welch(ten_hours, fs=1 / DT, nperseg=int(1200 / DT), axis=-1)
    pxx = pxx.mean(axis=0)
    edges = _bands()
    assert edges.size == 21
    kaimal = wind.kaimal_spectrum(f, V, SIGMA, LENGTH)
    dev = []
    for lo, hi in zip(edges[:-1], edges[1:]):
        band = (f >= lo) & (f < hi)
        assert band.sum() >= 5
        dev.append(10 * np.log10(pxx[band].sum() / kaimal[band].sum()))
    assert np.max(np.abs(dev)) < 1.5, np.round(dev, 2)


def test_same_seed_same_series_different_seed_different():
    # Source: the API contract (numpy default_rng(seed)); exact equality.
    t1, v1 = wind.generate_wind(V, 600.0, DT, seed=7)
    t2, v2 = wind.generate_wind(V, 600.0, DT, seed=7)
    _, v3 = wind.generate_wind(V, 600.0, DT, seed=8)
    assert np.array_equal(t1, t2) and np.array_equal(v1, v2)
    assert not np.array_equal(v1, v3)
    assert np.max(np.abs(v1 - v3)) > 0.1 * SIGMA


def test_intensity_and_class_set_the_level():
    # Source: sigma scaling - the series is V + sigma x with the same unit process x for one seed,
    # so the fluctuations scale exactly with sigma (tolerance 1e-12 relative, 1e-12 m/s).
    _, vb = wind.generate_wind(V, 300.0, DT, "B", seed=3)
    _, va = wind.generate_wind(V, 300.0, DT, "A", seed=3)
    _, vi = wind.generate_wind(V, 300.0, DT, intensity=0.2, seed=3)
    np.testing.assert_allclose(va - V, (vb - V) * 0.16 / 0.14, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(vi - V, (vb - V) * 0.2 * V / SIGMA, rtol=1e-12, atol=1e-12)


# --- aerodynamics ------------------------------------------------------------------------------

def test_aerodynamic_power_hand_calculation():
    # Source: docs/model.md section 4, P = 1/2 rho pi R^2 v^3 C_p; hand calculation for R = 60 m,
    # v = 11 m/s, C_p = 0.45, rho = 1.225 kg/m^3: 0.5 * 1.225 * pi * 3600 * 1331 * 0.45
    # = 4 149 053.5 W.  Tolerance 1e-12 relative.
    expected = 0.5 * 1.225 * math.pi * 3600 * 1331 * 0.45
    assert expected == pytest.approx(4149053.5, abs=0.1)
    assert wind.aerodynamic_power(11.0, 60.0, 0.45) == pytest.approx(expected, rel=1e-12)
    assert wind.aerodynamic_power(11.0, 60.0, 0.45, air_density=1.225) == pytest.approx(
        expected, rel=1e-12)
    np.testing.assert_allclose(wind.aerodynamic_power(np.array([11.0, 22.0]), 60.0, 0.45),
                               [expected, 8 * expected], rtol=1e-12)
    np.testing.assert_allclose(wind.aerodynamic_power(11.0, 60.0, [0.45, 0.225]),
                               [expected, expected / 2], rtol=1e-12)
    # Seed eq. 19: T_in = P / omega, T_out = T_in / i.  Rotor at 1.6 rad/s, ratio 97.
    t_in = wind.rotor_torque(11.0, 1.6, 60.0, 0.45)
    assert t_in == pytest.approx(expected / 1.6, rel=1e-12)
    assert wind.generator_torque(t_in, 97.0) == pytest.approx(expected / 1.6 / 97.0, rel=1e-12)


# --- csv -----------------------------------------------------------------------------------------

def test_csv_round_trip(tmp_path):
    # Source: the API contract; exact float equality (17 significant digits), header time,speed.
    t, v = wind.generate_wind(V, 120.0, DT, seed=5)
    path = tmp_path / "wind.csv"
    series.write_wind_csv(path, t, v)
    assert path.read_text().splitlines()[0] == "time,speed"
    t2, v2 = series.read_wind_csv(path)
    assert np.array_equal(t, t2) and np.array_equal(v, v2)
    # overwrite in place; no temporary file left behind
    series.write_wind_csv(str(path), t[:10], v[:10] + 1)
    t3, v3 = series.read_wind_csv(str(path))
    assert np.array_equal(t3, t[:10]) and np.array_equal(v3, v[:10] + 1)
    assert sorted(os.listdir(tmp_path)) == ["wind.csv"]
    # one-row file
    series.write_wind_csv(path, [0.0], [9.5])
    t4, v4 = series.read_wind_csv(path)
    assert t4.tolist() == [0.0] and v4.tolist() == [9.5]


def test_csv_errors(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,v\n0,1\n")
    with pytest.raises(ValueError, match="header"):
        series.read_wind_csv(bad)
    bad.write_text("time,speed\n0,1\n0,2\n")
    with pytest.raises(ValueError, match="increasing"):
        series.read_wind_csv(bad)
    bad.write_text("time,speed\n0,1\n1,abc\n")
    with pytest.raises(ValueError) as exc:
        series.read_wind_csv(bad)
    assert "\n" not in str(exc.value)
    with pytest.raises(ValueError, match="same non-zero length"):
        series.write_wind_csv(tmp_path / "x.csv", [0.0, 1.0], [1.0])
    assert not (tmp_path / "x.csv").exists()


# --- WindSeries and validation ------------------------------------------------------------------

def test_wind_series_interpolation_clamped():
    ws = wind.WindSeries(t=[0.0, 1.0, 3.0], v=[10.0, 12.0, 8.0])
    assert ws.speed_at(0.5) == pytest.approx(11.0)
    assert ws.speed_at(2.0) == pytest.approx(10.0)
    assert ws.speed_at(-5.0) == 10.0 and ws.speed_at(99.0) == 8.0
    assert isinstance(ws.speed_at(0.5), float)
    np.testing.assert_allclose(ws.speed_at([0.0, 1.0, 3.0]), [10.0, 12.0, 8.0])
    with pytest.raises(ValueError, match="increasing"):
        wind.WindSeries(t=[0.0, 0.0], v=[1.0, 2.0])


@pytest.mark.parametrize("kwargs, match", [
    (dict(mean_speed=0.0), "mean_speed"),
    (dict(mean_speed=-3.0), "mean_speed"),
    (dict(mean_speed=float("nan")), "mean_speed"),
    (dict(duration=0.05), "at least dt"),
    (dict(dt=0.0), "dt"),
    (dict(turbulence_class="D"), "turbulence_class"),
    (dict(intensity=-0.1), "intensity"),
    (dict(hub_height=0.0), "hub_height"),
    (dict(order=0), "order"),
    (dict(order=2.5), "order"),
    (dict(seed=-1), "seed"),
    (dict(seed=1.5), "seed"),
])
def test_generate_wind_validation(kwargs, match):
    args = dict(mean_speed=V, duration=10.0, dt=0.1)
    args.update(kwargs)
    with pytest.raises(ValueError, match=match) as exc:
        wind.generate_wind(**args)
    assert "\n" not in str(exc.value)


def test_other_validation():
    for call in (lambda: wind.rotor_torque(11.0, 0.0, 60.0, 0.45),
                 lambda: wind.aerodynamic_power(11.0, 60.0, 0.6),
                 lambda: wind.aerodynamic_power(11.0, 60.0, [0.4, -0.1]),
                 lambda: wind.kaimal_sigma(11.0, "D", intensity=0.1),
                 lambda: wind.generate_wind(V, 1000.0, 100.0),
                 lambda: wind.aerodynamic_power(11.0, -60.0, 0.45),
                 lambda: wind.generator_torque(1e6, 0.0),
                 lambda: wind.kaimal_spectrum(-1.0, V, SIGMA, LENGTH),
                 lambda: wind.fit_ar(0.1, 0, V, SIGMA, LENGTH)):
        with pytest.raises(ValueError) as exc:
            call()
        assert "\n" not in str(exc.value)
