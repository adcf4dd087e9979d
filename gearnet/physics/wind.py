"""Stochastic hub wind speed and the aerodynamic input torque (docs/model.md section 4, Ren et al. (2015) section 3.1).

The hub wind speed is v(t) = V + u(t), where u is an autoregressive AR(p) process whose spectrum is
the IEC 61400-1 (ed. 3) Kaimal spectrum of the longitudinal component,

    S(f) = 4 sigma^2 (L/V) / (1 + 6 f L/V)^(5/3)          (one-sided, m^2/s^2/Hz),

with sigma = I_ref (0.75 V + 5.6 m/s) (normal turbulence model, I_ref = 0.16 / 0.14 / 0.12 for
class A / B / C) and L = 8.1 Lambda_1, Lambda_1 = 0.7 min(z_hub, 60 m).  The AR coefficients come
from the Yule-Walker equations on the Kaimal autocovariance R(k dt), so the process has the Kaimal
spectrum (strictly, its sampled, i.e. aliased, version) at the sample interval dt.

Default AR order
----------------
The Kaimal autocovariance decays slowly (like tau^-2; integral time scale L/V, about 30 s at
11 m/s), and an AR(p) fitted on lags 0..p reproduces the low-frequency end of the spectrum only
once p dt spans a good part of L/V.  With ``order=None`` the order is therefore chosen, for the
given dt, V, sigma and L, as the smallest order of the ladder 1, 2, 3, 4, 6, 8, 12, 16, 24, ...
(steps of about sqrt 2) whose exact AR spectrum lies within ``ORDER_TOL_DB`` = 0.5 dB of the
sampled Kaimal spectrum over ``ORDER_BAND`` = 0.005 .. 1 Hz (upper end limited to 0.8 of the
Nyquist frequency).  0.5 dB leaves 1 dB of the +/- 1.5 dB spectrum test tolerance for the
scatter of a ten-hour periodogram estimate and for aliasing (+0.4 dB at 1 Hz when dt = 0.1 s).
For V = 11 m/s, class B, z_hub = 90 m (L/V = 31 s) this gives p = 384 at dt = 0.1 s; see
``fit_ar``.  The model error shrinks with the span p dt of the fitted lags, so the order grows
like (L/V)/dt.  A fixed small order is not enough: AR(30) at dt = 0.1 s is 1.5 dB above Kaimal
near 0.02 Hz and 2.8 dB below it at 0.001 Hz.

The process starts from its exact stationary distribution: the first p samples are drawn from the
normal distribution with the Toeplitz covariance R(0..p-1) (which the Yule-Walker AR(p) process
reproduces exactly), so no burn-in is needed and the series is stationary from t = 0.

Aerodynamics (docs/model.md section 4, correcting Ren et al. (2015) eq. 18): P = 1/2 rho pi R^2 v^3 C_p,
T_in = P / omega, T_out = T_in / i (Ren et al. (2015) eq. 19), in gearnet.physics.aerodynamics (and
here by their old names).

All quantities are SI: m/s, m, s, Hz, W, N m, rad/s, kg/m^3.
"""

from __future__ import annotations

import functools
import math
import numbers
import warnings
from dataclasses import dataclass

import numpy as np

from ..blas_threads import one_blas_thread
from ..disk_cache import on_disk
from .aerodynamics import BETZ_LIMIT, aerodynamic_power, generator_torque, rotor_torque  # noqa: F401 (wind.*, as before)
from .checks import positive as _positive

__all__ = [
    "BETZ_LIMIT", "I_REF", "ORDER_BAND", "ORDER_TOL_DB", "MAX_ORDER", "kaimal_sigma", "kaimal_length",
    "kaimal_spectrum", "kaimal_autocovariance", "fit_ar", "ar_spectrum", "generate_wind",
    "aerodynamic_power", "rotor_torque", "generator_torque", "WindSeries",
]

#: Reference turbulence intensity at 15 m/s, IEC 61400-1 ed. 3 table 1.
I_REF = {"A": 0.16, "B": 0.14, "C": 0.12}

#: Frequency band (Hz) over which the default AR order must match the Kaimal spectrum.
ORDER_BAND = (0.005, 1.0)
#: Largest allowed deviation (dB) of the AR spectrum from the sampled Kaimal spectrum in ORDER_BAND.
ORDER_TOL_DB = 0.5
#: Largest order tried by the automatic order selection.
MAX_ORDER = 4096
MAX_SAMPLES = 10_000_000  # of a generated series
MIN_DT = 0.01  # s: finer steps need AR orders past MAX_ORDER (and add nothing below the rotor's band)

_ORDER_LADDER = tuple(sorted({1, 2, 3} | {m * 2 ** k for k in range(13) for m in (4, 6)}))
_ORDER_LADDER = tuple(p for p in _ORDER_LADDER if p <= MAX_ORDER)


# ---------------------------------------------------------------------------------------------
# validation helpers

def _order(order):
    if isinstance(order, bool) or not isinstance(order, numbers.Integral) or order < 1:
        raise ValueError(f"order must be a positive integer or None, got {order!r}")
    if order > MAX_ORDER:
        raise ValueError(f"order must be at most {MAX_ORDER}, got {order}")
    return int(order)


def _turbulence_class(turbulence_class):
    key = turbulence_class.upper() if isinstance(turbulence_class, str) else turbulence_class
    if key not in I_REF:
        raise ValueError(f"turbulence_class must be one of 'A', 'B', 'C', got {turbulence_class!r}")
    return key


# ---------------------------------------------------------------------------------------------
# Kaimal model

def kaimal_sigma(mean_speed, turbulence_class="B", intensity=None):
    """Standard deviation (m/s) of the longitudinal wind speed.

    IEC 61400-1 ed. 3 normal turbulence model: sigma = I_ref (0.75 V + 5.6 m/s), I_ref = 0.16 / 0.14 /
    0.12 for class A / B / C; or sigma = intensity * V when a turbulence intensity is given (which
    then overrides the class).
    """
    v = _positive("mean_speed", mean_speed)
    turbulence_class = _turbulence_class(turbulence_class)
    if intensity is not None:
        return _positive("intensity", intensity) * v
    return I_REF[turbulence_class] * (0.75 * v + 5.6)


def kaimal_length(hub_height):
    """Kaimal integral length L_u = 8.1 Lambda_1 (m), Lambda_1 = 0.7 min(z_hub, 60 m) (IEC 61400-1)."""
    return 8.1 * 0.7 * min(_positive("hub_height", hub_height), 60.0)


def kaimal_spectrum(f, mean_speed, sigma, length):
    """One-sided Kaimal spectrum S(f) = 4 sigma^2 (L/V) / (1 + 6 f L/V)^(5/3), m^2/s^2/Hz.

    ``f`` in Hz (scalar or array, f >= 0); the integral of S over 0 .. inf is sigma^2.
    """
    scale = _positive("length", length) / _positive("mean_speed", mean_speed)
    sigma = _positive("sigma", sigma)
    f = np.asarray(f, dtype=float)
    if np.any(f < 0) or not np.all(np.isfinite(f)):
        raise ValueError("frequencies must be finite and non-negative")
    s = 4.0 * sigma ** 2 * scale / (1.0 + 6.0 * f * scale) ** (5.0 / 3.0)
    return s if s.ndim else float(s)


def _rho(x):
    """Autocorrelation of the Kaimal spectrum at x = tau / (L/V), for scalar x >= 0.

    R(tau) / sigma^2 = (2/3) int_0^inf (1 + u)^(-5/3) cos(w u) du with w = 2 pi x / 6, evaluated by
    QUADPACK's Fourier-integral routine (QAWF); accurate to about 1e-10 against the closed form with
    the incomplete gamma function.
    """
    from scipy import integrate  # imported when used: start-up
    if x == 0.0:
        return 1.0
    w = 2.0 * math.pi * x / 6.0
    val, _ = integrate.quad(lambda u: (1.0 + u) ** (-5.0 / 3.0), 0.0, np.inf,
                            weight="cos", wvar=w, limlst=200)
    return 2.0 / 3.0 * val


def kaimal_autocovariance(lags_s, mean_speed, sigma, length):
    """Autocovariance R(tau) (m^2/s^2) of the Kaimal spectrum at lags ``lags_s`` (s; scalar or array).

    R(tau) = int_0^inf S(f) cos(2 pi f tau) df, by quadrature (see ``_rho``); R(0) = sigma^2,
    R(-tau) = R(tau), and the integral time scale int_0^inf R / sigma^2 is L/V.
    """
    scale = _positive("length", length) / _positive("mean_speed", mean_speed)
    sigma = _positive("sigma", sigma)
    lags = np.asarray(lags_s, dtype=float)
    if not np.all(np.isfinite(lags)):
        raise ValueError("lags must be finite")
    x = np.abs(lags) / scale
    r = np.array([_rho(float(xi)) for xi in x.ravel()]).reshape(x.shape) * sigma ** 2
    return r if r.ndim else float(r)


def _sampled_kaimal_spectrum(f, dt, scale, sigma, terms=400):
    """Spectrum of the Kaimal process sampled at dt: sum over k of S(|f + k/dt|) (aliasing).

    The f^(-5/3) tail beyond ``terms`` aliases is added in closed form.
    """
    fs = 1.0 / dt
    f = np.asarray(f, dtype=float)
    k = np.arange(1, terms + 1) * fs
    c = 4.0 * sigma ** 2 * scale

    def s(x):
        return c / (1.0 + 6.0 * x * scale) ** (5.0 / 3.0)

    total = s(f) + (s(np.abs(f[:, None] - k)) + s(f[:, None] + k)).sum(axis=1)
    tail = 2.0 * c * (6.0 * scale * fs) ** (-5.0 / 3.0) * 1.5 * (terms + 0.5) ** (-2.0 / 3.0)
    return total + tail


def ar_spectrum(f, phi, noise_var, dt):
    """One-sided spectrum (units^2/Hz) of x_n = sum_k phi_k x_(n-k) + e_n, var e = noise_var, at f Hz.

    S(f) = 2 dt noise_var / |1 - sum_k phi_k exp(-2 pi i f k dt)|^2, for 0 <= f <= 1/(2 dt).
    """
    phi = np.asarray(phi, dtype=float)
    f = np.asarray(f, dtype=float)
    z = np.exp(-2j * np.pi * np.multiply.outer(f, np.arange(1, phi.size + 1)) * dt)
    s = 2.0 * dt * noise_var / np.abs(1.0 - z @ phi) ** 2
    return s if s.ndim else float(s)


def _yule_walker(r, order):
    from scipy import linalg  # imported when used: start-up
    phi = linalg.solve_toeplitz(r[:order], r[1:order + 1])
    noise_var = float(r[0] - phi @ r[1:order + 1])
    phi.setflags(write=False)        # shared through the lru_cache
    return phi, noise_var


@functools.lru_cache(maxsize=32)
def _fit_cached(dt, order, scale):
    """Yule-Walker fit for unit variance and L/V = scale: (phi, unit noise variance, rho(0..p))."""
    phi, nv, r, worst_db = _fit_unit(dt, order, scale)
    if worst_db > ORDER_TOL_DB:
        warnings.warn(f"AR order {MAX_ORDER} still deviates by {worst_db:.2f} dB "
                      f"(> {ORDER_TOL_DB} dB) from the Kaimal spectrum at dt = {dt} s; using it anyway",
                      RuntimeWarning, stacklevel=3)
    return phi, nv, r


@on_disk  # 0.2-0.5 s of QUADPACK integrals at dt = 0.1 s: kept between processes (gearnet.disk_cache)
def _fit_unit(dt, order, scale):
    """_fit_cached's fit and the largest deviation (dB) of its AR spectrum from the sampled Kaimal
    spectrum over ORDER_BAND (0 for a given order)."""
    def correlation(n):
        return np.array([_rho(k * dt / scale) for k in range(n + 1)])

    if order is not None:
        r = correlation(order)
        r.setflags(write=False)
        phi, nv = _yule_walker(r, order)
        return phi, nv, r, 0.0

    f_lo, f_hi = ORDER_BAND
    f_hi = min(f_hi, 0.8 * 0.5 / dt)
    if f_hi <= f_lo:
        raise ValueError(f"dt = {dt} s is too coarse to choose an AR order; give the order or use "
                         f"dt < {0.4 / f_lo:g} s")
    f = np.geomspace(f_lo, f_hi, 240)
    target_db = 10.0 * np.log10(_sampled_kaimal_spectrum(f, dt, scale, 1.0))
    r = np.ones(1)
    for p in _ORDER_LADDER:
        if r.size < p + 1:
            n = r.size
            r = np.concatenate([r, [_rho(k * dt / scale) for k in range(n, p + 1)]])
        phi, nv = _yule_walker(r, p)
        dev = 10.0 * np.log10(ar_spectrum(f, phi, nv, dt)) - target_db
        worst_db = float(np.max(np.abs(dev)))
        if worst_db <= ORDER_TOL_DB:
            break
    r.setflags(write=False)
    return phi, nv, r, worst_db


def fit_ar(dt, order, mean_speed, sigma, length):
    """AR(p) coefficients phi (length p) and innovation variance (m^2/s^2) for the Kaimal spectrum.

    Yule-Walker (scipy.linalg.solve_toeplitz) on R(k dt), k = 0..p, so the AR process sampled at
    ``dt`` reproduces the Kaimal autocovariance at lags 0..p exactly and its spectrum approximates
    the (sampled) Kaimal spectrum.  ``order=None`` picks the smallest order from the ladder
    1, 2, 3, 4, 6, 8, 12, ... whose AR spectrum is within ORDER_TOL_DB of the sampled Kaimal spectrum
    over ORDER_BAND (see the module docstring; 384 for V = 11 m/s, L = 340.2 m, dt = 0.1 s).
    The model is x_n = sum_k phi[k-1] x_(n-k) + e_n.
    """
    dt = _positive("dt", dt)
    scale = _positive("length", length) / _positive("mean_speed", mean_speed)
    sigma = _positive("sigma", sigma)
    order = None if order is None else _order(order)
    phi, nv, _ = _fit_cached(dt, order, scale)
    if not nv > 0.0:
        raise ValueError(f"the Yule-Walker fit of order {phi.size} at dt = {dt} s is singular")
    return phi.copy(), nv * sigma ** 2


# ---------------------------------------------------------------------------------------------
# generation

def generate_wind(mean_speed, duration, dt, turbulence_class="B", intensity=None, hub_height=90.0,
                  order=None, seed=0):
    """Hub wind speed series (t, v): v = V + u, u the Kaimal AR process, sampled every dt seconds.

    t = 0, dt, 2 dt, ... up to ``duration`` (s).  ``turbulence_class`` 'A'/'B'/'C' sets sigma by the
    IEC normal turbulence model unless a turbulence ``intensity`` (sigma / V) is given;
    ``hub_height`` (m) sets the integral length; ``order`` None chooses the AR order automatically
    (see ``fit_ar``).  The process starts from its stationary distribution, and
    ``numpy.random.default_rng(seed)`` drives it, so one seed always gives the same series bit for
    bit (seed None: fresh entropy).  The series is Gaussian and is not clipped: with a low mean
    speed and high turbulence it can go negative (gearnet.physics.wind_realisation rescales it to
    its bin and clips it).
    """
    from .linear_filter import lfilter, lfiltic  # scipy.signal's, bit for bit, without its import
    v_mean = _positive("mean_speed", mean_speed)
    dt = _positive("dt", dt)
    duration = _positive("duration", duration)
    if duration < dt:
        raise ValueError(f"duration ({duration} s) must be at least dt ({dt} s)")
    sigma = kaimal_sigma(v_mean, turbulence_class, intensity)
    length = kaimal_length(hub_height)
    order = None if order is None else _order(order)
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, numbers.Integral)
                             or seed < 0):
        raise ValueError(f"seed must be a non-negative integer or None, got {seed!r}")

    problem = series_problem(duration, dt)
    if problem:
        raise ValueError(f"{problem[0]}: {problem[1]}")
    n = int(math.floor(duration / dt * (1.0 + 1e-12))) + 1
    phi, nv_unit, _ = _fit_cached(dt, order, length / v_mean)
    if not nv_unit > 0.0:
        raise ValueError(f"the Yule-Walker fit of order {phi.size} at dt = {dt} s is singular")
    p = phi.size

    rng = np.random.default_rng(seed)
    # Stationary start: x_0..x_(p-1) ~ N(0, toeplitz(rho_0..rho_(p-1))).
    chol = _stationary_factor(dt, order, length / v_mean)
    x0 = chol @ rng.standard_normal(p)
    m = max(n - p, 0)
    x = x0[:n]
    if m:
        e = rng.standard_normal(m) * math.sqrt(nv_unit)
        a = np.concatenate([[1.0], -phi])
        zi = lfiltic([1.0], a, x0[::-1])
        x = np.concatenate([x0, lfilter([1.0], a, e, zi=zi)[0]])
    t = np.arange(n) * dt
    return t, v_mean + sigma * x


@functools.lru_cache(maxsize=32)
def _stationary_factor(dt, order, scale):
    """Lower Cholesky factor of the stationary covariance of p consecutive unit-variance samples."""
    phi, _, r = _fit_cached(dt, order, scale)
    k = np.arange(phi.size)
    with one_blas_thread():  # the same last bits on any core count, and in a sweep's workers (see there)
        return np.linalg.cholesky(r[np.abs(k[:, None] - k[None, :])])  # toeplitz(r): no scipy.linalg at start-up


def series_problem(duration, dt):
    """(key, message) of a wind series too long or too finely sampled to generate, else None."""
    if dt < MIN_DT:
        return "dt", f"{dt:g} s is below the limit of {MIN_DT:g} s of the wind model"
    n = duration / dt + 1
    if n > MAX_SAMPLES:
        return "duration", (f"{duration:g} s at dt = {dt:g} s is {n:.3g} samples, over the limit of "
                            f"{MAX_SAMPLES:.0e} samples")
    return None


def check_series(t, v, what):
    t = np.asarray(t, dtype=float)
    v = np.asarray(v, dtype=float)
    if t.ndim != 1 or v.ndim != 1 or t.size != v.size or t.size == 0:
        raise ValueError(f"{what}: time and speed must be 1-D arrays of the same non-zero length")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(v))):
        raise ValueError(f"{what}: time and speed must be finite")
    if np.any(np.diff(t) <= 0):
        raise ValueError(f"{what}: time must be strictly increasing")
    return t, v


# ---------------------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class WindSeries:
    """A sampled wind speed series: t (s, strictly increasing) and v (m/s), float arrays."""

    t: np.ndarray
    v: np.ndarray

    def __post_init__(self):
        t, v = check_series(self.t, self.v, "WindSeries")
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "v", v)

    def speed_at(self, t):
        """Wind speed at time(s) t by linear interpolation, held constant outside [t_0, t_end]."""
        s = np.interp(np.asarray(t, dtype=float), self.t, self.v)
        return s if np.ndim(s) else float(s)
