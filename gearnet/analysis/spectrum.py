"""Amplitude spectra of simulated signals (periodogram, or Welch where the window allows), their
peaks, the band to show and the dB scale; peak labels come from gearnet.analysis.peak_labels.

Typical use::

    f, a = amplitude_spectrum(x, dt, skip=0.5)
    peaks = label_peaks(find_peaks(f, a), {"m12.mesh": 163.7, "b1.vc": 17.17},
                        resolution_hz=f[1] - f[0])
    print(peak_table_markdown(peaks, resolution_hz=f[1] - f[0]))

    spec, peaks = spectrum_peaks(x, dt, LabelCandidates.for_model(results.info))  # what the
    # report and the recording both show: one spectrum, one peak list, one labelling

Conventions: one-sided AMPLITUDE spectrum (a sine of amplitude A shows a peak of height A, not
A/sqrt(2) nor A^2/2), frequencies in Hz, amplitude in the unit of the signal.

Which spectrum (`analysed_spectrum`): Welch's average (scipy.signal.welch, Hann segments, 50 %
overlap, each segment linearly detrended) when the window holds at least MIN_WELCH_SEGMENTS
segments long enough to separate the lines that matter, else the periodogram of the whole
linearly detrended window (one Hann segment). The lines that matter: the label candidates' base
lines (characteristic and natural frequencies) from SEPARATE_FROM_HZ (5 Hz, the vibration band:
below it cage lines 0.003 Hz apart would ask for the whole of any window), and a mesh line from
its sidebands (the spacing: the modulating shaft frequencies). Two lines are separated when two
bins apart (the Hann main-lobe half-width); pairs closer than two bins of the whole window cannot
be separated by any segment and set no requirement. Welch's power spectrum is scaled to
amplitude: a = sqrt(2 P) ("spectrum" scaling, P the mean square per bin), so a sine of amplitude
A still shows A; the averaging lowers the scatter of the broadband floor, not the lines.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import scipy.signal

from .peak_labels import (  # noqa: F401
    LabelCandidates,
    Peak,
    _finite,
    _positive_finite,
    format_hz,
    label_peaks,
    label_set,  # re-exported, and the input checks
    peak_label_text,
)

SPECTRUM = "amplitude_spectrum"  # what the input checks name
MIN_SAMPLES = 8  # after the skip; fewer cannot give a spectrum with interpolable peaks

_DETRENDS = {"mean": "constant", "constant": "constant", "linear": "linear",
             None: None, "none": None}
_REFINES = ("log-parabola", "hann", None)
MERGE_BINS = 2  # local maxima this close (the Hann main-lobe half-width) are one peak
MIN_WELCH_SEGMENTS = 4
SEPARATION_BINS = 2  # two lines are told apart when this many bins apart (Hann)
SEPARATE_FROM_HZ = 5.0  # lines below (the mean motion's band, gearnet.analysis.vibration) set no segment length
PEAK_MIN_RELATIVE = 1e-3  # peak prominence floor, relative to the largest (theta's wander is 100x the rest)
BAND_MESH_MULTIPLE = 3  # the band with content: up to this many times the highest mesh frequency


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
    dt = _positive_finite(dt, "dt", SPECTRUM)
    skip = _finite(skip, "skip", SPECTRUM)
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
               *, refine="log-parabola", merge_bins=MERGE_BINS):
    """The largest local maxima of an amplitude spectrum, sorted by amplitude (largest first).

    Candidates are scipy.signal.find_peaks maxima with a prominence of at least
    min_relative_height times the largest amplitude above 0 Hz (the 0 Hz bin is never a peak).
    Maxima within merge_bins bins of a higher one are the same peak (default 2, the Hann
    main-lobe half-width: one line cannot show two resolved maxima closer than that) and are
    dropped; min_separation_hz, if given, keeps only the highest of maxima closer than that.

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
    if isinstance(merge_bins, bool) or not isinstance(merge_bins, (int, np.integer)) or merge_bins < 0:
        raise ValueError(f"find_peaks: merge_bins must be an integer >= 0, got {merge_bins!r}")
    distance = int(merge_bins) + 1
    if min_separation_hz is not None:
        sep = _positive_finite(min_separation_hz, "min_separation_hz", "find_peaks")
        distance = max(distance, math.ceil(sep / df - 1e-9))
    kwargs = {"distance": distance} if distance > 1 else {}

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
# the analysed spectrum: periodogram or Welch, one for the report and the recording
# --------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Spectrum:
    freq_hz: np.ndarray
    amplitude: np.ndarray
    resolution_hz: float  # the bin width
    segments: int  # 1: the periodogram of the whole window
    segment_s: float  # the length of a segment (the whole window for the periodogram)

    @property
    def method(self) -> str:
        if self.segments == 1:
            return f"periodogram: one Hann window of {self.segment_s:.4g} s, linear detrend"
        return (f"Welch: {self.segments} Hann segments of {self.segment_s:.4g} s, 50 % overlap, "
                f"linear detrend per segment")


def welch_amplitude_spectrum(x, dt, nperseg):
    """Welch's averaged spectrum as amplitude (module docstring): Hann segments of nperseg
    samples, 50 % overlap, each linearly detrended; returns (freq_hz, amplitude, segments)."""
    x = np.asarray(x, dtype=float)
    nperseg = int(nperseg)
    if not 8 <= nperseg <= x.size:
        raise ValueError(f"welch_amplitude_spectrum: nperseg must be in [8, {x.size}], got {nperseg}")
    noverlap = nperseg // 2
    f, p = scipy.signal.welch(x, fs=1.0 / dt, window="hann", nperseg=nperseg, noverlap=noverlap,
                              detrend="linear", scaling="spectrum", return_onesided=True)
    return f, power_to_amplitude(p, nperseg), 1 + (x.size - nperseg) // (nperseg - noverlap)


def power_to_amplitude(p, nperseg):
    """One-sided amplitude of a one-sided "spectrum"-scaled Welch power spectrum p (bins first):
    sqrt(2 P), but sqrt(P) at 0 Hz and at an even segment's Nyquist bin, which are not folded."""
    amp = np.sqrt(2.0 * np.asarray(p, dtype=float))
    amp[0] = np.sqrt(p[0])
    if int(nperseg) % 2 == 0:
        amp[-1] = np.sqrt(p[-1])
    return amp


def welch_segment(n, dt, lines_hz=(), spacings_hz=(), min_segments=MIN_WELCH_SEGMENTS) -> int:
    """Samples per segment: the shortest that separates the lines and the spacings (module
    docstring) if the window holds min_segments of them with 50 % overlap, else n (one segment:
    the periodogram)."""
    full_df = 1.0 / (n * dt)
    nyquist = 0.5 / dt
    lines = sorted({abs(float(f)) for f in lines_hz if SEPARATE_FROM_HZ <= abs(float(f)) <= nyquist})
    gaps = [b - a for a, b in zip(lines, lines[1:])] + [abs(float(s)) for s in spacings_hz]
    gaps = [g for g in gaps if g >= SEPARATION_BINS * full_df]  # the others no segment separates
    if not gaps:
        return n
    nperseg = math.ceil(SEPARATION_BINS / (min(gaps) * dt))
    if nperseg < 8 or 1 + (n - nperseg) // max(1, nperseg - nperseg // 2) < min_segments:
        return n
    return nperseg


def analysed_spectrum(x, dt, lines_hz=(), spacings_hz=()) -> Spectrum:
    """The spectrum the peaks are read from: Welch where the window allows, else the periodogram
    of the linearly detrended window (module docstring). x: the analysed window only."""
    x = np.asarray(x, dtype=float)
    n = x.size
    nperseg = welch_segment(n, dt, lines_hz, spacings_hz) if n >= MIN_SAMPLES else n
    if nperseg >= n:
        f, a = amplitude_spectrum(x, dt, 0.0, detrend="linear")
        return Spectrum(f, a, float(f[1] - f[0]), 1, n * dt)
    if not np.all(np.isfinite(x)):
        raise ValueError("amplitude_spectrum: x contains NaN or inf after the skip")
    f, a, segments = welch_amplitude_spectrum(x, dt, nperseg)
    return Spectrum(f, a, float(f[1] - f[0]), segments, nperseg * dt)


def spectrum_peaks(x, dt, candidates, max_peaks, min_relative_height=PEAK_MIN_RELATIVE):
    """(Spectrum, labelled peaks, largest first): the analysed spectrum of the window x, its
    peaks and their labels from `candidates` (a LabelCandidates) within one bin."""
    spec = analysed_spectrum(x, dt, candidates.lines_hz, candidates.sideband_spacings_hz)
    return spec, labelled_peaks(spec, candidates, max_peaks, min_relative_height)


def labelled_peaks(spec, candidates, max_peaks, min_relative_height=PEAK_MIN_RELATIVE):
    """The peaks of a Spectrum, largest first, labelled from `candidates` within one bin: the
    one peak reading of spectrum_peaks, also for a spectrum averaged as a run streams
    (gearnet.analysis.welch)."""
    try:
        found = find_peaks(spec.freq_hz, spec.amplitude, max_peaks=max_peaks,
                           min_relative_height=min_relative_height)
    except ValueError:  # fewer than 3 bins, a flat spectrum
        found = []
    return candidates.label(found, resolution_hz=spec.resolution_hz)


def band_limit_hz(characteristic, nyquist_hz) -> float:
    """The band with content: BAND_MESH_MULTIPLE times the highest mesh frequency ("<mesh>.mesh"),
    else times the highest characteristic frequency, at most the Nyquist frequency."""
    mesh = [abs(float(f)) for n, f in characteristic.items() if str(n).endswith(".mesh")]
    top = max(mesh or [abs(float(f)) for f in characteristic.values()] or [0.0])
    return float(min(nyquist_hz, BAND_MESH_MULTIPLE * top)) if top > 0 else float(nyquist_hz)


def amplitude_db(amp, reference, floor_db=0.0):
    """20 log10(amp / reference), no lower than floor_db (amplitudes below the reference times
    10^(floor_db/20) show at the floor, so that bars start at the floor, not at -inf)."""
    amp = np.asarray(amp, dtype=float)
    with np.errstate(divide="ignore"):
        db = 20.0 * np.log10(np.maximum(amp, 0.0) / float(reference))
    return np.maximum(db, floor_db)


# --------------------------------------------------------------------------------------------
# display
# --------------------------------------------------------------------------------------------

def peak_table_markdown(peaks, resolution_hz=None, unit=None):
    """Markdown table of peaks: frequency (Hz), amplitude, label. With resolution_hz the
    frequencies are printed to it and amplitudes to 3 digits; a labelled peak without a candidate
    reads "unexplained" (a peak never labelled: blank)."""
    amp_head = "amplitude" if unit is None else f"amplitude ({unit})"
    lines = [f"| frequency (Hz) | {amp_head} | label |", "|---:|---:|:---|"]
    for p in peaks:
        label = peak_label_text(p).replace("|", "\\|")
        if resolution_hz is None:
            lines.append(f"| {p.frequency_hz:.6g} | {p.amplitude:.4g} | {label} |")
        else:
            lines.append(f"| {format_hz(p.frequency_hz, resolution_hz)} | {p.amplitude:.3g} | {label} |")
    return "\n".join(lines)


# --------------------------------------------------------------------------------------------

__all__ = ["LabelCandidates", "Peak", "Spectrum", "amplitude_db", "amplitude_spectrum", "analysed_spectrum",
           "band_limit_hz", "find_peaks", "label_peaks", "label_set", "labelled_peaks", "peak_table_markdown",
           "power_to_amplitude", "spectrum_peaks", "welch_amplitude_spectrum", "welch_segment"]
