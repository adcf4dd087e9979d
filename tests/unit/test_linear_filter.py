"""gearnet.physics.linear_filter gives scipy.signal.lfilter's and lfiltic's results bit for bit
(np.array_equal, no tolerance): the wind series and the pitch's high-pass are the same numbers as
with scipy.signal, which gearnet no longer imports for them (start-up, issue 18)."""
from __future__ import annotations

import numpy as np
import pytest
from scipy import signal

from gearnet.physics import wind
from gearnet.physics.linear_filter import lfilter, lfiltic
from gearnet.physics.operating_curve import high_pass


def _stable_denominator(rng, order):
    """a (a[0] not 1 in general) of a stable real filter: poles inside the unit circle."""
    half = order // 2
    poles = rng.uniform(0.05, 0.995, half) * np.exp(1j * rng.uniform(0.0, np.pi, half))
    real = rng.uniform(-0.99, 0.99, order - 2 * half)
    return np.real(np.poly(np.concatenate([poles, np.conj(poles), real]))) * rng.uniform(0.3, 3.0)


@pytest.mark.parametrize("seed", range(40))
def test_random_filters_equal_scipy_bit_for_bit(seed):
    rng = np.random.default_rng(seed)
    a = _stable_denominator(rng, int(rng.integers(1, 50)))
    b = rng.standard_normal(int(rng.integers(1, 9)))
    x = rng.standard_normal(int(rng.integers(1, 4000))) * 10.0 ** rng.uniform(-3, 3)
    past = rng.standard_normal(int(rng.integers(0, a.size + 3)))
    zi = signal.lfiltic(b, a, past)
    assert np.array_equal(lfiltic(b, a, past), zi)
    y, zf = lfilter(b, a, x, zi=zi)
    y_ref, zf_ref = signal.lfilter(b, a, x, zi=zi)
    assert np.array_equal(y, y_ref) and np.array_equal(zf, zf_ref)
    assert np.array_equal(lfilter(b, a, x), signal.lfilter(b, a, x))


@pytest.mark.parametrize("dt, mean, order", [(0.05, 11.0, None), (0.1, 11.0, None), (0.05, 6.0, 12), (0.2, 20.0, 3)])
def test_the_wind_models_ar_filters_equal_scipy(dt, mean, order):
    """The filters generate_wind runs: b = [1], a = [1, -phi] of the Yule-Walker fit, the
    stationary start as the past outputs."""
    phi, _ = wind.fit_ar(dt, order, mean, 1.0, wind.kaimal_length(90.0))
    a = np.concatenate([[1.0], -phi])
    rng = np.random.default_rng(7)
    past, e = rng.standard_normal(phi.size), rng.standard_normal(20_000)
    zi = lfiltic([1.0], a, past[::-1])
    assert np.array_equal(zi, signal.lfiltic([1.0], a, past[::-1]))
    assert np.array_equal(lfilter([1.0], a, e, zi=zi)[0], signal.lfilter([1.0], a, e, zi=zi)[0])


def test_the_pitch_high_pass_equals_scipy():
    x = np.cumsum(np.random.default_rng(3).standard_normal(12_001))
    dt, tau = 0.05, 1.7
    expected = signal.lfilter([1.0], [1.0, -np.exp(-dt / tau)], np.diff(x, prepend=x[:1]))
    assert np.array_equal(high_pass(x, dt, tau), expected)


def test_bad_coefficients_are_refused():
    with pytest.raises(ValueError, match="a\\[0\\]"):
        lfilter([1.0], [0.0, 1.0], np.ones(3))
    with pytest.raises(ValueError, match="zi"):
        lfilter([1.0], [1.0, -0.5], np.ones(3), zi=np.zeros(2))
    with pytest.raises(ValueError, match="1-D"):
        lfilter([1.0], [1.0, -0.5], np.ones((2, 2)))
