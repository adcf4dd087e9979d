"""The linear filters of the wind model (the AR process) and of the pitch's high-pass, without
scipy.signal: importing scipy.signal costs about 1.5 s (it parses the docstrings of its 600
functions at import), more than `gearnet info` may take in all (issue 18).

`lfilter` is scipy.signal.lfilter's direct form II transposed for float64 data along one axis,
operation for operation (scipy/signal/_lfilter.c.in, DOUBLE_filt: b and a zero-padded to one
length and divided by a[0], then per sample y = z_0 + b_0 x, z_j = z_(j+1) + x b_(j+1) - y a_(j+1)),
and `lfiltic` scipy.signal.lfiltic's initial state for past outputs, so both give scipy's result
bit for bit (tests/unit/test_linear_filter.py compares them over random filters and the wind
model's AR fits).
"""
from __future__ import annotations

import numba as nb
import numpy as np

__all__ = ["lfilter", "lfiltic"]


def _coefficients(b, a):
    """b and a (float64, 1-D) zero-padded to one length; ValueError as scipy's for bad ones."""
    b = np.atleast_1d(np.asarray(b, dtype=float))
    a = np.atleast_1d(np.asarray(a, dtype=float))
    if b.ndim != 1 or b.size == 0 or a.ndim != 1 or a.size == 0:
        raise ValueError("filter coefficients b and a must be non-empty 1-D arrays")
    if a[0] == 0.0:
        raise ValueError("the first filter coefficient a[0] must be non-zero")
    n = max(a.size, b.size)
    if n < 2:
        raise ValueError("a filter of order 0 (a gain) needs no filtering: multiply by b[0] / a[0]")
    bz, az = np.zeros(n), np.zeros(n)
    bz[:b.size] = b
    az[:a.size] = a
    a0 = az[0]
    return bz / a0, az / a0


def lfilter(b, a, x, zi=None):
    """scipy.signal.lfilter(b, a, x, zi=zi) of 1-D float64 x: y, or (y, zf) when zi is given
    (zi: the max(len(a), len(b)) - 1 delays, e.g. from lfiltic)."""
    bz, az = _coefficients(b, a)
    x = np.ascontiguousarray(x, dtype=float)
    if x.ndim != 1:
        raise ValueError(f"x must be 1-D, got shape {x.shape}")
    z = np.zeros(bz.size - 1) if zi is None else np.array(zi, dtype=float).reshape(-1)
    if z.size != bz.size - 1:
        raise ValueError(f"zi must hold {bz.size - 1} values, got {z.size}")
    y = np.empty_like(x)
    _df2t(bz, az, x, y, z)
    return y if zi is None else (y, z)


def lfiltic(b, a, y):
    """scipy.signal.lfiltic(b, a, y): the delays of lfilter for past outputs y (y[0] the latest),
    past inputs zero."""
    b = np.atleast_1d(np.asarray(b, dtype=float))
    a = np.atleast_1d(np.asarray(a, dtype=float))
    n, m = a.size - 1, b.size - 1
    y = np.asarray(y, dtype=float).reshape(-1)
    if y.size < n:
        y = np.concatenate((y, np.zeros(n - y.size)))
    x = np.zeros(m)
    zi = np.zeros(max(m, n))
    for k in range(m):  # scipy's order of operations: the input part, then the output part
        zi[k] = np.sum(b[k + 1:] * x[:m - k], axis=0)
    for k in range(n):
        zi[k] -= np.sum(a[k + 1:] * y[:n - k], axis=0)
    if a[0] != 1.0:
        if a[0] == 0.0:
            raise ValueError("the first filter coefficient a[0] must be non-zero")
        zi /= a[0]
    return zi


@nb.njit(cache=True)
def _df2t(b, a, x, y, z):
    """Direct form II transposed, in scipy's order of operations (no fused multiply-add, no
    reassociation: numba's default); z (len(b) - 1 delays) is advanced in place."""
    m = b.shape[0]
    for k in range(x.shape[0]):
        xn = x[k]
        yn = z[0] + b[0] * xn
        for j in range(m - 2):
            z[j] = z[j + 1] + xn * b[j + 1] - yn * a[j + 1]
        z[m - 2] = xn * b[m - 1] - yn * a[m - 1]
        y[k] = yn
