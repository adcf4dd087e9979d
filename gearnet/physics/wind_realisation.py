"""A hub wind series that realises its bin (docs/model.md section 11.1).

IEC 61400-1 practice (TurbSim, Veers' spectral method) gives each 10-min series the bin's mean
exactly and the class's standard deviation sigma_1. `realise_wind` does the same for either model:

- ``model="kaimal"`` (default): single-point spectral synthesis (Veers 1988, SAND88-0152): Fourier
  amplitudes sqrt(2 S(f_k) df) of the one-sided Kaimal spectrum (IEC 61400-1 ed. 3 Annex C) at
  f_k = k / T_gen, k = 1 .. below Nyquist, random phases from ``numpy.random.default_rng(seed)``,
  one inverse real FFT.
- ``model="ar"``: the AR(p) process of Ren et al. (2015) (gearnet.physics.wind.generate_wind).

The raw zero-mean fluctuation x is then rescaled, as TurbSim does (Jonkman 2009, NREL/TP-500-46198,
section on the scaling of the time series): x is multiplied by sigma_1 / std_R(x), std_R its
standard deviation over the realisation period R = [w0, w0 + P], P = max(window, 600 s); then the
constant V - mean_W(x) is added, mean_W the time average over the analysed window W = [w0, w1]
(the piecewise-linear series the load interpolates, integrated exactly). So mean_W(v) = V to
rounding, std_R(v) = sigma_1, and when the window is 600 s or longer R = W and both hold over the
analysed window. A shorter window (a few seconds of a gearbox run) is the start of a 10-min
realisation, placed where the realisation's local mean is its own (`_offset`), so that the whole
realisation keeps the bin: its mean is the bin's, its standard deviation the share of the Kaimal
variance a window that short holds (scaling it to sigma_1 would amplify the high-frequency
turbulence several times). A series that would go below 0 m/s is clipped at 0 and scaled by V / mean_W (`_clipped`:
the mean stays exact); WindError if that leaves its standard deviation more than 2 % below sigma_1.
"""
from __future__ import annotations

import math
import numbers

import numpy as np

from . import wind

__all__ = ["MODELS", "REFERENCE_PERIOD", "MIN_MEAN", "MAX_MEAN", "MIN_INTENSITY", "MAX_INTENSITY", "MIN_HUB_HEIGHT",
           "MAX_HUB_HEIGHT", "MAX_SAMPLES",
           "WindError", "synthesise_kaimal", "time_average", "realise_wind"]

MODELS = ("kaimal", "ar")
#: s: the period over which sigma_1 holds (IEC 61400-1: 10-min mean and standard deviation).
REFERENCE_PERIOD = 600.0
#: m/s: below, a calm (no turbine runs below its cut-in of about 3 m/s, and Taylor's frozen turbulence,
#: behind the Kaimal spectrum in time, needs a mean wind well above the fluctuations).
MIN_MEAN = 1.0
#: m/s: the IEC class I extreme 3-s gust V_e50 = 1.4 V_ref = 70 m/s, the largest hub wind of any class.
MAX_MEAN = 70.0
#: sigma / V: from a steady wind (1e-6) to beyond any IEC class (class A at 3 m/s: 0.42); a Gaussian
#: wind with sigma > V goes negative.
MIN_INTENSITY, MAX_INTENSITY = 1e-6, 1.0
#: m: a hub below 1 m is no wind turbine's; 300 m is above the tallest built (about 170 m). The
#: Kaimal length saturates at 60 m anyway.
MIN_HUB_HEIGHT, MAX_HUB_HEIGHT = 1.0, 300.0
#: samples generated (the series, its 10-min realisation period): 27 h at 0.05 s, 5.5 h at 0.01 s.
MAX_SAMPLES = 2_000_000
#: relative shortfall of the standard deviation that clipping at 0 m/s may leave (the tests' tolerance).
STD_TOLERANCE = 0.02
#: samples x AR order of an AR series (its recursion's multiply-adds): a few seconds.
MAX_AR_WORK = 2e9


class WindError(ValueError):
    """A wind input that cannot be realised; `key` names the `wind:` key (the CLI: its option)."""

    def __init__(self, key, message):
        super().__init__(f"{key}: {message}")
        self.key, self.message = key, message


def synthesise_kaimal(n, dt, mean_speed, sigma, length, rng):
    """n samples (every dt s) of a zero-mean Gaussian series with the one-sided Kaimal spectrum,
    periodic over n dt: amplitudes sqrt(2 S(f_k) df) at f_k = k / (n dt), phases uniform on
    [0, 2 pi) drawn from `rng`; no DC and no Nyquist term. Its variance is the sum of S(f_k) df,
    which misses the spectrum below 1 / (n dt) and above the Nyquist frequency."""
    df = 1.0 / (n * dt)
    k = np.arange(1, (n - 1) // 2 + 1)
    s = wind.kaimal_spectrum(k * df, mean_speed, sigma, length)
    phases = rng.uniform(0.0, 2.0 * math.pi, k.size)
    spectrum = np.zeros(n // 2 + 1, dtype=complex)
    spectrum[1:k.size + 1] = 0.5 * n * np.sqrt(2.0 * s * df) * np.exp(1j * phases)
    return np.fft.irfft(spectrum, n)


def time_average(t, x, t0, t1):
    """(1 / (t1 - t0)) int_t0^t1 x dt of the piecewise-linear series (t, x), t0 < t1 inside t."""
    inside = (t > t0) & (t < t1)
    tt = np.concatenate([[t0], t[inside], [t1]])
    xx = np.concatenate([[np.interp(t0, t, x)], x[inside], [np.interp(t1, t, x)]])
    return float(np.sum(0.5 * (xx[1:] + xx[:-1]) * np.diff(tt)) / (t1 - t0))


def _std(t, x, t0, t1):
    """Standard deviation over [t0, t1]: the root time average of (x - its time average)^2."""
    m = time_average(t, x, t0, t1)
    return math.sqrt(max(time_average(t, (x - m) ** 2, t0, t1), 0.0))


def _offset(x, dt, w0, w1, period, n_shift):
    """The sample offset j < n_shift of the stretch x[j:] whose time average over the window
    [w0, w1] is closest to its average over the realisation period [w0, w0 + period]: a short window
    is placed where the realisation's local mean is its own, so that after the constant that makes
    the window's mean exact the rest of the 10-min realisation keeps the bin too."""
    t = np.arange(x.size) * dt
    c = np.concatenate([[0.0], np.cumsum(0.5 * (x[1:] + x[:-1]) * dt)])
    shifts = np.arange(n_shift) * dt
    shifts = shifts[w0 + period + shifts <= t[-1] * (1 + 1e-12)]

    def mean_over(a, b):
        return (np.interp(b + shifts, t, c) - np.interp(a + shifts, t, c)) / (b - a)

    return int(np.argmin(np.abs(mean_over(w0, w1) - mean_over(w0, w0 + period))))


def _clipped(t, v, v_mean, sigma, w0, w1, r1, key, seed):
    """v clipped at 0 m/s (a calm instant: no reversed flow) and scaled by V / mean_W, which keeps
    it non-negative and the window's mean exact; WindError when that leaves the standard deviation
    over the realisation period more than STD_TOLERANCE below sigma_1 (no longer the class's)."""
    below = float(np.mean(v < 0.0))
    v = np.maximum(v, 0.0)
    v *= v_mean / time_average(t, v, w0, w1)
    std = _std(t, v, w0, r1)
    if std < (1.0 - STD_TOLERANCE) * sigma:
        raise WindError(key, f"the wind would go below 0 m/s for {100 * below:.2g} % of the time (seed {seed}); "
                             f"clipped at 0 its standard deviation is {std:.3g} m/s, more than "
                             f"{100 * STD_TOLERANCE:g} % below sigma {sigma:.3g} m/s: the turbulence is too large for "
                             f"a mean of {v_mean:g} m/s; lower it or raise the mean")
    return v


def _ar_series(v_mean, sigma, dt, n, turbulence_class, intensity, hub_height, order, seed):
    """n samples of the AR process's fluctuation (gearnet.physics.wind.generate_wind), its work bounded."""
    try:
        p = wind.fit_ar(dt, order, v_mean, sigma, wind.kaimal_length(hub_height))[0].size
        if n * p > MAX_AR_WORK:
            raise WindError("duration", f"{n:.3g} samples at dt = {dt:g} s with AR order {p} are {n * p:.3g} "
                                        f"multiply-adds, over the limit of {MAX_AR_WORK:.0e}: use model kaimal or "
                                        "a shorter series")
        v = wind.generate_wind(v_mean, (n - 1) * dt, dt, turbulence_class, intensity, hub_height, order, seed)[1]
    except WindError:
        raise
    except ValueError as exc:  # an AR order that cannot be fitted at this dt
        raise WindError("dt" if order is None else "order", str(exc)) from None
    return v[:n] - v_mean


def _check(v_mean, intensity, hub_height, duration, dt, window, model, order, seed):
    if not MIN_MEAN <= v_mean <= MAX_MEAN:
        raise WindError("mean", f"{v_mean:g} m/s is outside {MIN_MEAN:g} .. {MAX_MEAN:g} m/s (a calm .. the IEC "
                                "class I extreme gust, the largest hub wind of any class)")
    if intensity is not None and not MIN_INTENSITY <= intensity <= MAX_INTENSITY:
        raise WindError("intensity", f"{intensity:g} is outside {MIN_INTENSITY:g} .. {MAX_INTENSITY:g} (a steady "
                                     "wind .. sigma = V)")
    if not MIN_HUB_HEIGHT <= hub_height <= MAX_HUB_HEIGHT:
        raise WindError("hub_height", f"{hub_height:g} m is outside {MIN_HUB_HEIGHT:g} .. {MAX_HUB_HEIGHT:g} m")
    if not wind.MIN_DT <= dt <= 10.0:
        raise WindError("dt", f"{dt:g} s is outside {wind.MIN_DT:g} .. 10 s")
    if not dt <= duration <= 1e7:
        raise WindError("duration", f"{duration:g} s must be at least dt ({dt:g} s) and at most 1e7 s")
    w0, w1 = window
    if not 0.0 <= w0 < w1 <= duration * (1 + 1e-12):
        raise WindError("window_start" if not 0.0 <= w0 < w1 else "window_end",
                        f"the analysed window {w0:g} .. {w1:g} s must satisfy 0 <= start < end <= duration "
                        f"({duration:g} s)")
    if model not in MODELS:
        raise WindError("model", f"{model!r} is not one of {', '.join(MODELS)}")
    if order is not None and model != "ar":
        raise WindError("order", f"an AR order applies to model ar only (the model is {model})")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, numbers.Integral) or seed < 0):
        raise WindError("seed", f"must be a non-negative integer, got {seed!r}")


def realise_wind(mean_speed, duration, dt, turbulence_class="B", intensity=None, hub_height=90.0, order=None,
                 seed=0, model="kaimal", window=None):
    """(t, v): the hub wind on t = 0, dt, .. up to the first sample at or after duration, realising
    its bin (module docstring).

    `window` (t0, t1) s is the analysed window (default: the whole series); the time average of v
    over it is mean_speed, and sigma_1 (kaimal_sigma) is the standard deviation over
    [t0, t0 + max(t1 - t0, 600 s)]. One seed gives the same series bit for bit. WindError (a
    ValueError with the key) for an input outside its range or a turbulence too large for the mean."""
    v_mean, duration, dt, hub_height = (float(x) for x in (mean_speed, duration, dt, hub_height))
    intensity = None if intensity is None else float(intensity)
    w0, w1 = (0.0, duration) if window is None else (float(window[0]), float(window[1]))
    _check(v_mean, intensity, hub_height, duration, dt, (w0, w1), model, order, seed)
    sigma = wind.kaimal_sigma(v_mean, turbulence_class, intensity)
    period = max(w1 - w0, REFERENCE_PERIOD)
    t_gen = max(duration, w0 + period)
    n = int(math.ceil(t_gen / dt * (1.0 - 1e-12))) + 1
    short = w1 - w0 < period * (1 - 1e-12)
    n_shift = int(round(period / dt)) if short else 1
    if n + n_shift > MAX_SAMPLES:
        raise WindError("duration", f"{duration:g} s at dt = {dt:g} s needs {n + n_shift:.3g} samples (the series, "
                                    f"its {REFERENCE_PERIOD:g} s realisation period), over the limit of "
                                    f"{MAX_SAMPLES:.0e} samples")
    t = np.arange(n) * dt
    if model == "kaimal":
        x = synthesise_kaimal(n, dt, v_mean, sigma, wind.kaimal_length(hub_height), np.random.default_rng(seed))
        x = np.concatenate([x, x[:n_shift]])  # periodic over n samples
    else:
        x = _ar_series(v_mean, sigma, dt, n + n_shift, turbulence_class, intensity, hub_height, order, seed)
    j = _offset(x, dt, w0, w1, period, n_shift) if short else 0
    x = x[j:j + n]
    x *= sigma / _std(t, x, w0, min(w0 + period, t[-1]))
    v = x + (v_mean - time_average(t, x, w0, w1))
    if v.min() < 0.0:
        v = _clipped(t, v, v_mean, sigma, w0, w1, min(w0 + period, t[-1]), "intensity" if intensity is not None
                     else "class", seed)
    n_keep = int(math.ceil(duration / dt * (1.0 - 1e-12))) + 1  # through duration: the window's end is covered
    t, v = t[:n_keep], v[:n_keep]
    return t, v
