"""A DOF's time series split into its mean motion and its vibration about it.

    mean, vib = split_motion(x, dt)      # x = mean + vib, sample for sample

mean motion: the motion below VIBRATION_CUTOFF_HZ (5 Hz, the report's high-pass too): the linear
trend of the whole record plus a zero-phase 4th-order Butterworth low-pass (scipy sosfiltfilt) of
what is left, padded at both ends by point reflection over three cut-off periods, so that a
record ending on a drift (a free drivetrain's wander) does not bend at its ends. For a planet in the
carrier frame that is its static deflection and the carrier's rigid wander under the wind (y near
-3000 um); for a turning body the drivetrain's torsional swing. vibration: the rest, x - mean (mesh,
bearing and shaft orders, modes above the cut-off), which the recording's default views show.

A record too short for the filter (or sampled too coarsely for the cut-off) keeps only its mean
as the mean motion.
"""
from __future__ import annotations

import math

import numpy as np
import scipy.signal

VIBRATION_CUTOFF_HZ = 5.0
FILTER_ORDER = 4


def split_motion(x, dt, cutoff_hz=VIBRATION_CUTOFF_HZ):
    """(mean motion, vibration) of a uniformly sampled 1-D signal; both float64, x = mean + vib.
    Non-finite samples (a diverged run) are left in the vibration, the mean motion there is 0."""
    x = np.asarray(x, dtype=float)
    mean = np.zeros_like(x)
    ok = np.isfinite(x)
    if not ok.any():
        return mean, x.copy()
    n_ok = int(np.argmin(ok)) if not ok.all() else x.size  # the finite head of the record
    if n_ok == 0:
        return mean, x.copy()
    head = x[:n_ok]
    mean[:n_ok] = _mean_motion(head, float(dt), float(cutoff_hz))
    return mean, x - mean


def _mean_motion(x, dt, cutoff_hz):
    n = x.size
    if not (dt > 0 and cutoff_hz < 0.5 / dt) or n < 4:
        return np.full(n, x.mean())
    sos = scipy.signal.butter(FILTER_ORDER, cutoff_hz, "lowpass", fs=1.0 / dt, output="sos")
    if n <= 3 * (2 * len(sos) + 1):  # scipy's shortest padding
        return np.full(n, x.mean())
    padlen = min(n - 1, math.ceil(3.0 / (cutoff_hz * dt)))
    t = np.arange(n, dtype=float)
    slope, offset = np.polyfit(t, x, 1)
    trend = offset + slope * t
    return trend + scipy.signal.sosfiltfilt(sos, x - trend, padtype="odd", padlen=padlen)
