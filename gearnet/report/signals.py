"""The analysed window of a run's DOFs: detrended, high-passed ("vibration") and spectra."""
from __future__ import annotations

import math

import numpy as np
import scipy.signal

from ..analysis.spectrum import amplitude_spectrum
from ..analysis.vibration import VIBRATION_CUTOFF_HZ
from ..analysis.window import first_sample

HIGHPASS_HZ = VIBRATION_CUTOFF_HZ  # "vibration" = above this (the recording's vibration views too)
HIGHPASS_ORDER = 4
LATERAL = ("x", "y")


class Signals:
    """The analysed window of a run's DOFs, in m (theta as r_b theta).

    results: anything with `time`, `dof_names`, `dof(name)`; radii: {body: r_b in m} for the
    bodies whose theta is wanted; skip: seconds dropped from the start of `time`.
    """

    def __init__(self, results, radii, skip):
        t = np.asarray(results.time, dtype=float)
        if t.size < 16:
            raise ValueError(f"report: {t.size} output samples are too few for spectra")
        self.dt = float(t[1] - t[0])
        if not self.dt > 0 or not np.allclose(np.diff(t), self.dt, rtol=1e-6, atol=1e-12):
            raise ValueError("report: the results' time axis must be uniformly spaced")
        self.skip = float(skip)
        self.i0 = first_sample(t, self.skip)  # the recording's window too
        if t.size - self.i0 < 16:
            raise ValueError(f"report: skipping {self.skip:g} s of a {t[-1] - t[0]:g} s run "
                             f"leaves {t.size - self.i0} samples")
        self.t0, self.t1 = float(t[self.i0]), float(t[-1])
        self.n = t.size - self.i0
        self.df = 1.0 / (self.n * self.dt)
        self.results = results
        self.radii = dict(radii)
        self._names = set(results.dof_names)
        self._sos = scipy.signal.butter(HIGHPASS_ORDER, HIGHPASS_HZ, "highpass", fs=1.0 / self.dt,
                                        output="sos")
        self._cache = {}

    def has(self, body, dof) -> bool:
        return f"{body}.{dof}" in self._names and (dof != "theta" or self.radii.get(body))

    def dofs(self, body) -> list:
        return [d for d in ("x", "y", "z", "theta") if self.has(body, d)]

    def raw(self, body, dof) -> np.ndarray:
        x = np.asarray(self.results.dof(f"{body}.{dof}"), dtype=float)[self.i0:]
        if dof == "theta":
            x = x * self.radii[body]
        if not np.all(np.isfinite(x)):
            raise ValueError(f"report: {body}.{dof} is not finite in the analysed window")
        return x

    def detrended(self, body, dof) -> np.ndarray:
        key = ("d", body, dof)
        if key not in self._cache:
            self._cache[key] = scipy.signal.detrend(self.raw(body, dof), type="linear")
        return self._cache[key]

    def vibration(self, body, dof) -> np.ndarray:
        key = ("v", body, dof)
        if key not in self._cache:
            self._cache[key] = scipy.signal.sosfiltfilt(self._sos, self.detrended(body, dof), padtype="even")
        return self._cache[key]

    def spectrum(self, body, dof):
        key = ("s", body, dof)
        if key not in self._cache:
            self._cache[key] = amplitude_spectrum(self.raw(body, dof), self.dt, 0.0, detrend="linear")
        return self._cache[key]

    def rms(self, body, dof, kind) -> float:
        x = self.vibration(body, dof) if kind == "vibration" else self.detrended(body, dof)
        return float(np.sqrt(np.mean(x * x)))

    def lateral_rms(self, body, kind) -> float | None:
        """RMS of sqrt(x^2 + y^2) = sqrt(rms_x^2 + rms_y^2); None without x and y."""
        parts = [self.rms(body, d, kind) for d in LATERAL if self.has(body, d)]
        return float(math.sqrt(sum(p * p for p in parts))) if parts else None

