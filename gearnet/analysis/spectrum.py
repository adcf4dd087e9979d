"""Amplitude spectra of simulated signals, their peaks, and peak labels from characteristic
frequencies (shaft, mesh, bearing frequencies and their combinations).

Typical use::

    f, a = amplitude_spectrum(x, dt, skip=0.5)
    peaks = label_peaks(find_peaks(f, a), {"m12.mesh": 163.7, "b1.vc": 17.17},
                        resolution_hz=f[1] - f[0])
    print(peak_table_markdown(peaks))

Conventions: one-sided AMPLITUDE spectrum (a sine of amplitude A shows a peak of height A, not
A/sqrt(2) nor A^2/2), frequencies in Hz, amplitude in the unit of the signal.
"""
from __future__ import annotations

import dataclasses
import itertools
import math
from dataclasses import dataclass

import numpy as np
import scipy.signal

MIN_SAMPLES = 8  # after the skip; fewer cannot give a spectrum with interpolable peaks

_DETRENDS = {"mean": "constant", "constant": "constant", "linear": "linear",
             None: None, "none": None}
_REFINES = ("log-parabola", "hann", None)


@dataclass(frozen=True)
class Peak:
    frequency_hz: float
    amplitude: float
    label: str | None = None
    combination: list | None = None  # [(n, name), (m, name)], signed integer orders, label order


# --------------------------------------------------------------------------------------------
# spectrum
# --------------------------------------------------------------------------------------------

def amplitude_spectrum(x, dt, skip=0.0, window="hann", detrend="mean"):
    """One-sided amplitude spectrum of a uniformly sampled real signal.

    x: samples (1-D, in their own unit); dt: sampling interval in s; skip: seconds dropped at
    the start (start-up transient): samples with t = i*dt >= skip are kept.
    window: "hann" (default; periodic Hann) or any scipy.signal.get_window spec; None or
    "boxcar" for none. detrend: "mean" (default; removes a constant), "linear", or None.

    Scaling: the windowed DFT is divided by the window's sum (coherent-gain correction) and
    doubled except at 0 Hz and at Nyquist, so a sine of amplitude A at a bin frequency shows a
    peak of height A. Between bins the Hann peak is lower (scalloping, up to 15 % at half a
    bin); find_peaks corrects it.

    Returns (freq_hz, amplitude), both of length n//2 + 1 with n the samples kept; the
    resolution is freq_hz[1] = 1/(n*dt).
    """
    x = np.asarray(x)
    if x.ndim != 1:
        raise ValueError(f"amplitude_spectrum: x must be 1-D, got shape {x.shape}")
    if np.iscomplexobj(x):
        raise ValueError("amplitude_spectrum: x must be real")
    try:
        x = x.astype(float)
    except (TypeError, ValueError):
        raise ValueError("amplitude_spectrum: x must be numeric") from None
    dt = _positive_finite(dt, "dt")
    skip = _finite(skip, "skip")
    if skip < 0:
        raise ValueError(f"amplitude_spectrum: skip must be >= 0 s, got {skip}")
    if detrend not in _DETRENDS:
        raise ValueError(f"amplitude_spectrum: detrend must be 'mean', 'linear' or None, "
                         f"got {detrend!r}")

    i0 = max(0, math.ceil(skip / dt - 1e-9))
    x = x[i0:]
    n = x.size
    if n < MIN_SAMPLES:
        raise ValueError(f"amplitude_spectrum: {n} samples left after skipping {skip:g} s "
                         f"(dt = {dt:g} s); need at least {MIN_SAMPLES}")
    if not np.all(np.isfinite(x)):
        raise ValueError("amplitude_spectrum: x contains NaN or inf after the skip")

    if _DETRENDS[detrend] is not None:
        x = scipy.signal.detrend(x, type=_DETRENDS[detrend])
    if window is None or (isinstance(window, str) and window.lower() in ("boxcar", "none")):
        w = np.ones(n)
    else:
        try:
            w = scipy.signal.get_window(window, n, fftbins=True)
        except (ValueError, TypeError) as e:
            msg = str(e).splitlines()[0] if str(e) else type(e).__name__
            raise ValueError(f"amplitude_spectrum: bad window {window!r}: {msg}") from None

    amp = np.abs(np.fft.rfft(x * w)) / w.sum()
    amp[1:] *= 2.0
    if n % 2 == 0:
        amp[-1] /= 2.0  # Nyquist bin is not mirrored
    return np.fft.rfftfreq(n, dt), amp


# --------------------------------------------------------------------------------------------
# peaks
# --------------------------------------------------------------------------------------------

def _hann_kernel(d):
    """|DFT of a periodic Hann window| at d bins off its centre, normalised to 1 at d = 0
    (large-n limit): sinc(d) / (1 - d^2)."""
    return np.sinc(d) / (1.0 - d * d)


def find_peaks(freq, amp, max_peaks=20, min_relative_height=0.01, min_separation_hz=None,
               *, refine="log-parabola"):
    """The largest local maxima of an amplitude spectrum, sorted by amplitude (largest first).

    Candidates are scipy.signal.find_peaks maxima with a prominence of at least
    min_relative_height times the largest amplitude above 0 Hz (the 0 Hz bin is never a peak);
    min_separation_hz, if given, keeps only the highest of maxima closer than that.

    refine (the spectrum is assumed to come from a Hann window, amplitude_spectrum's default):
      "log-parabola" (default): the peak's offset d from its bin (|d| <= 0.5 bin) from the
          parabola through the log amplitudes of the three bins; amplitude = bin amplitude /
          Hann kernel at d (the parabola's vertex alone overestimates by up to 3.8 %).
          Isolated sine: frequency within 0.016 bin, amplitude within 0.7 %.
      "hann": the exact three-bin Hann estimate d = 2 (a+ - a-) / (a- + 2 a0 + a+) with the
          same amplitude correction; isolated sine: <= 1e-6 (bin and relative; the residue is
          the negative-frequency image, ~1e-10 at bin 300).
      None: bin frequency and bin amplitude (use with other windows).
    Close peaks (within a few bins) bias every refinement.
    """
    freq = np.asarray(freq, dtype=float)
    amp = np.asarray(amp, dtype=float)
    if freq.ndim != 1 or freq.shape != amp.shape:
        raise ValueError(f"find_peaks: freq and amp must be 1-D of equal length, got shapes "
                         f"{freq.shape} and {amp.shape}")
    if freq.size < 3:
        raise ValueError(f"find_peaks: need at least 3 bins, got {freq.size}")
    if not (np.all(np.isfinite(freq)) and np.all(np.isfinite(amp))):
        raise ValueError("find_peaks: freq and amp must be finite")
    df = freq[1] - freq[0]
    if not df > 0 or not np.allclose(np.diff(freq), df, rtol=1e-6, atol=0.0):
        raise ValueError("find_peaks: freq must be increasing and uniformly spaced")
    if np.any(amp < 0):
        raise ValueError("find_peaks: amp must be >= 0 (an amplitude spectrum)")
    if isinstance(max_peaks, bool) or not isinstance(max_peaks, (int, np.integer)) \
            or max_peaks < 1:
        raise ValueError(f"find_peaks: max_peaks must be an integer >= 1, got {max_peaks!r}")
    if not 0.0 <= min_relative_height < 1.0:
        raise ValueError(f"find_peaks: min_relative_height must be in [0, 1), got "
                         f"{min_relative_height!r}")
    if refine not in _REFINES:
        raise ValueError(f"find_peaks: refine must be 'log-parabola', 'hann' or None, got "
                         f"{refine!r}")
    kwargs = {}
    if min_separation_hz is not None:
        sep = _positive_finite(min_separation_hz, "min_separation_hz", "find_peaks")
        kwargs["distance"] = max(1, math.ceil(sep / df - 1e-9))

    above0 = amp[freq > 0]
    ref = above0.max() if above0.size else 0.0
    if ref <= 0:
        return []
    idx, _ = scipy.signal.find_peaks(amp, prominence=min_relative_height * ref, **kwargs)
    idx = idx[freq[idx] > 0]
    if idx.size == 0:
        return []

    a_m, a_0, a_p = amp[idx - 1], amp[idx], amp[idx + 1]
    if refine is None:
        d = np.zeros(idx.size)
    elif refine == "hann":
        d = 2.0 * (a_p - a_m) / (a_m + 2.0 * a_0 + a_p)
    else:
        tiny = np.finfo(float).tiny
        lm, l0, lp = (np.log(np.maximum(v, tiny)) for v in (a_m, a_0, a_p))
        curv = lm - 2.0 * l0 + lp
        with np.errstate(divide="ignore", invalid="ignore"):
            d = np.where(curv < 0, 0.5 * (lm - lp) / curv, 0.0)
    d = np.clip(np.nan_to_num(d), -0.5, 0.5)
    f_pk = freq[idx] + d * df
    a_pk = a_0 if refine is None else a_0 / _hann_kernel(d)

    order = np.argsort(-a_pk, kind="stable")[:max_peaks]
    return [Peak(float(f_pk[k]), float(a_pk[k])) for k in order]


# --------------------------------------------------------------------------------------------
# labels
# --------------------------------------------------------------------------------------------

def label_peaks(peaks, characteristic, max_order=5, max_terms=2, tolerance_hz=None,
                resolution_hz=None):
    """Label each peak with the simplest combination of characteristic frequencies.

    characteristic: name -> frequency in Hz (the sign is dropped; 0 Hz entries are ignored;
    of names with equal frequencies, e.g. two bodies on one shaft, only the first is used).
    Candidates: n1 f_1 + n2 f_2 + ... with up to max_terms distinct names, integer orders
    1 <= |n_i| <= max_order and a positive sum (single terms n f_a, n >= 1, included).
    A peak matches a candidate within the tolerance: tolerance_hz if given, else the larger of
    1.5 * resolution_hz and 0.5 % of the peak frequency (only the 0.5 % if resolution_hz is
    None as well). Among matches the fewest terms win, then the lowest total order sum |n_i|,
    then the smallest error, then the earlier names.

    Returns new Peaks (the inputs are not modified) with label such as
    "2 f_m12.mesh + f_b1.vc" (positive terms first, larger contribution first) and combination
    [(2, "m12.mesh"), (1, "b1.vc")]; peaks that match nothing get label = combination = None.
    The candidate count grows as (names choose max_terms) * (2 max_order)^max_terms.
    """
    if isinstance(max_order, bool) or not isinstance(max_order, (int, np.integer)) \
            or max_order < 1:
        raise ValueError(f"label_peaks: max_order must be an integer >= 1, got {max_order!r}")
    if isinstance(max_terms, bool) or not isinstance(max_terms, (int, np.integer)) \
            or max_terms < 1:
        raise ValueError(f"label_peaks: max_terms must be an integer >= 1, got {max_terms!r}")
    if tolerance_hz is not None:
        tolerance_hz = _positive_finite(tolerance_hz, "tolerance_hz", "label_peaks")
    if resolution_hz is not None:
        resolution_hz = _positive_finite(resolution_hz, "resolution_hz", "label_peaks")

    names, freqs = [], []
    for name, f in characteristic.items():
        f = abs(_finite(f, f"characteristic[{name!r}]", "label_peaks"))
        if f == 0.0:
            continue
        if any(abs(f - g) <= 1e-9 * max(f, g) for g in freqs):
            continue  # same frequency as an earlier name
        names.append(str(name))
        freqs.append(f)
    freqs = np.asarray(freqs)

    cand = _candidates(freqs, max_order, min(max_terms, len(names)))
    out = []
    for p in peaks:
        fp = float(p.frequency_hz)
        if tolerance_hz is not None:
            tol = tolerance_hz
        else:
            tol = 0.005 * abs(fp)
            if resolution_hz is not None:
                tol = max(tol, 1.5 * resolution_hz)
        best = None
        for nterm, order, cf, combos, coefs in cand:  # in increasing (terms, order)
            err = np.abs(cf - fp)
            hit = np.flatnonzero(err <= tol)
            if hit.size:
                k = hit[np.argmin(err[hit])]  # first of equal errors: earlier names
                best = (combos[k], coefs[k])
                break
        if best is None:
            out.append(dataclasses.replace(p, label=None, combination=None))
            continue
        terms = [(int(n), int(i)) for n, i in zip(best[1], best[0])]
        terms.sort(key=lambda t: (t[0] < 0, -abs(t[0]) * freqs[t[1]]))
        combination = [(n, names[i]) for n, i in terms]
        out.append(dataclasses.replace(p, label=_format_label(combination),
                                       combination=combination))
    return out


def _candidates(freqs, max_order, max_terms):
    """Candidate groups (nterm, order, freq, name indices, orders), in increasing
    (nterm, order); within a group, in name order."""
    groups = []
    nz = [n for n in range(-max_order, max_order + 1) if n != 0]
    for t in range(1, max_terms + 1):
        combos = np.array(list(itertools.combinations(range(freqs.size), t)), dtype=int)
        coefs = np.array(list(itertools.product(nz, repeat=t)), dtype=int)
        # all (combo, coef) pairs, combo-major
        cf = (freqs[combos] @ coefs.T).ravel()  # (ncombo * ncoef,)
        cc = np.repeat(combos, len(coefs), axis=0)
        kk = np.tile(coefs, (len(combos), 1))
        keep = cf > 0
        cf, cc, kk = cf[keep], cc[keep], kk[keep]
        tot = np.abs(kk).sum(axis=1)
        for order in range(t, t * max_order + 1):
            sel = tot == order
            if sel.any():
                groups.append((t, order, cf[sel], cc[sel], kk[sel]))
    return groups


def _format_label(combination):
    parts = []
    for j, (n, name) in enumerate(combination):
        mag = abs(n)
        term = f"f_{name}" if mag == 1 else f"{mag} f_{name}"
        if j == 0:
            parts.append(term if n > 0 else f"-{term}")
        else:
            parts.append(("+ " if n > 0 else "- ") + term)
    return " ".join(parts)


# --------------------------------------------------------------------------------------------
# display
# --------------------------------------------------------------------------------------------

def peak_table_markdown(peaks):
    """Markdown table of peaks: frequency (Hz), amplitude, label (blank when unlabelled)."""
    lines = ["| frequency (Hz) | amplitude | label |", "|---:|---:|:---|"]
    for p in peaks:
        label = "" if p.label is None else str(p.label).replace("|", "\\|")
        lines.append(f"| {p.frequency_hz:.6g} | {p.amplitude:.4g} | {label} |")
    return "\n".join(lines)


# --------------------------------------------------------------------------------------------

def _finite(v, what, where="amplitude_spectrum"):
    try:
        v = float(v)
    except (TypeError, ValueError):
        raise ValueError(f"{where}: {what} must be a number, got {v!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{where}: {what} must be finite, got {v}")
    return v


def _positive_finite(v, what, where="amplitude_spectrum"):
    v = _finite(v, what, where)
    if v <= 0:
        raise ValueError(f"{where}: {what} must be > 0, got {v:g}")
    return v
