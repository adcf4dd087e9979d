"""Honest peak labels (issue 8): a signal built from known lines and natural frequencies, every
label checked; the candidate sets, the tolerance of one bin, unexplained and unresolved peaks,
one entry per peak, frequencies printed to the resolution; Welch spectra, the band, dB.

Tolerances: refined Hann peak frequencies are within 0.02 bin of an isolated line
(tests/unit/test_spectrum.py), so a line lies well inside the one-bin tolerance; Welch's
amplitude of a bin-centred sine is exact to 1e-7 (the per-segment detrend: measured 6e-9), 1 %
off-bin (the log-parabola's amplitude correction, as for the periodogram).
"""
import math

import numpy as np
import pytest

from gearnet.analysis.peak_labels import LabelCandidates, Peak, format_hz, hz_decimals, label_peaks, peak_label_text
from gearnet.analysis.spectrum import (
    amplitude_db,
    analysed_spectrum,
    band_limit_hz,
    find_peaks,
    peak_table_markdown,
    spectrum_peaks,
    welch_amplitude_spectrum,
    welch_segment,
)
from gearnet.analysis.vibration import split_motion
from gearnet.output.model_info import ConnectorInfo, ModelInfo

FS = 2000.0
DT = 1.0 / FS

# a drivetrain of two gears on shafts at 7.25 Hz and 1.5 Hz, meshing at 163.7 Hz, with a bearing VC
# line, and natural frequencies at 52.3 Hz (mode 2, after one rigid-body mode) and 271.9 Hz
CHARACTERISTIC = {"g1.shaft": 7.25, "g2.shaft": 1.5, "m.mesh": 163.7, "g1_bearing.vc": 61.7,
                  "g1_bearing.cage": 0.7154, "g2.body": 1.5}
NATURAL = (52.3, 271.9)
INFO = ModelInfo(name="pair", file="", connectors=(
    ConnectorInfo("m", "Mesh", ("g1", "g2"), "parallel", "m", "N", "mesh"),
    ConnectorInfo("g1_bearing", "RollingBearing", ("g1", "ground"), "bearings", "g1_bearing", "N", "none")),
    characteristic_frequencies=CHARACTERISTIC, natural_frequencies=NATURAL, rigid_body_modes=1)

# (frequency, amplitude, the label it must get)
LINES = [
    (163.7, 1.0, "f_m.mesh"),
    (2 * 163.7, 0.6, "2 f_m.mesh"),
    (163.7 + 7.25, 0.3, "f_m.mesh + f_g1.shaft"),                  # a mesh sideband of gear 1's shaft
    (2 * 163.7 - 2 * 1.5, 0.25, "2 f_m.mesh - 2 f_g2.shaft"),      # and of gear 2's, order 2
    (52.3, 0.5, "mode 2 (52.30 Hz)"),                              # a natural frequency, alone
    (271.9, 0.2, "mode 3 (271.90 Hz)"),
    (61.7, 0.15, "f_g1_bearing.vc"),
    (3 * 61.7, 0.12, "3 f_g1_bearing.vc"),                         # a harmonic
    (97.13, 0.4, None),                                            # no candidate within a bin: unexplained
    (61.7 + 7.25, 0.1, None),                                      # VC +/- shaft is no candidate set
]


def _signal(t_end=8.0, seed=0):
    t = np.arange(round(t_end * FS)) * DT
    rng = np.random.default_rng(seed)
    x = sum(a * np.sin(2 * np.pi * f * t + rng.uniform(0, 2 * np.pi)) for f, a, _ in LINES)
    return x + 1e-4 * rng.standard_normal(t.size) + 0.3 * t  # a floor and a drift (detrended)


def test_every_label_of_known_lines_and_natural_frequencies():
    cand = LabelCandidates.for_model(INFO)
    spec, peaks = spectrum_peaks(_signal(), DT, cand, max_peaks=len(LINES))
    assert len(peaks) == len(LINES)  # one entry per line: no bin of a line is a second peak
    for f0, a0, label in LINES:
        p = min(peaks, key=lambda p: abs(p.frequency_hz - f0))
        assert abs(p.frequency_hz - f0) < 0.05 * spec.resolution_hz
        assert p.amplitude == pytest.approx(a0, rel=0.02)
        assert p.label == label, (f0, p)
        if label is None:
            assert p.kind == "unexplained" and peak_label_text(p) == "unexplained"
        else:
            assert abs(p.error_hz) <= spec.resolution_hz and p.tolerance_hz == spec.resolution_hz
    kinds = {p.label: p.kind for p in peaks}
    assert kinds["mode 2 (52.30 Hz)"] == "mode" and kinds["2 f_m.mesh"] == "harmonic"
    assert kinds["f_m.mesh + f_g1.shaft"] == "sideband"
    assert cand.sets() == ["natural frequencies: 2 modes of the model, each alone",
                           "harmonics n f of 5 characteristic frequencies, n <= 5 (mesh frequencies n <= 20)",
                           "mesh sidebands n f_mesh +/- m f_shaft of the mesh's gears, n <= 5, m <= 3"]


def test_the_natural_frequency_beats_a_high_order_harmonic():
    # the case: the 2.44 Hz peak of the first torsional mode (2.35 Hz) in 0.333 Hz bins was
    # "3 f_gear1_bearing.cage" (3 x 0.7154 Hz = 2.15 Hz, inside the old 1.5 bins)
    cand = LabelCandidates({"gear1_bearing.cage": 0.7154, "gear1.shaft": 1.574}, {"mode 2 (2.35 Hz)": 2.35})
    [p] = cand.label([Peak(2.44, 1.0)], resolution_hz=1 / 3)
    assert p.label == "mode 2 (2.35 Hz)" and p.kind == "mode"
    # simplest wins: a mode (order 1) over 2 f (order 2), fewest terms over the smaller error
    [p] = cand.label([Peak(3.148, 1.0)], resolution_hz=1 / 3)
    assert p.label == "2 f_gear1.shaft"
    [p] = LabelCandidates({"a": 10.0, "b": 0.7}, {"mode 2 (20.6 Hz)": 20.6}).label([Peak(20.7, 1.0)], 0.2)
    assert p.label == "mode 2 (20.6 Hz)"  # not 2 f_a + f_b (exact, but two terms)


def test_alternatives_unresolved_and_tolerance():
    cand = LabelCandidates({"a": 10.0, "b": 10.3}, unresolved_bins=2)
    [p] = cand.label([Peak(10.15, 1.0)], resolution_hz=0.25)
    assert p.label == "f_a" and p.alternatives == ("f_b",)  # as simple, also within the bin
    assert peak_label_text(p) == "f_a (or f_b)"
    [p] = cand.label([Peak(0.4, 1.0)], resolution_hz=0.25)  # below 2 bins
    assert p.label is None and p.kind == "unresolved" and peak_label_text(p) == "not resolved"
    [p] = cand.label([Peak(10.5, 1.0)], resolution_hz=0.1)  # 0.2 Hz from f_b: two bins off
    assert p.kind == "unexplained"
    with pytest.raises(ValueError, match="max_sideband"):
        LabelCandidates({"a": 1.0}, max_sideband=0)
    assert label_peaks([Peak(60.0, 1.0)], {"a": 10.0}, max_order=6)[0].label == "6 f_a"  # exact only


def test_frequencies_printed_to_the_resolution():
    assert hz_decimals(0.28) == 1 and hz_decimals(1.0) == 0 and hz_decimals(0.05) == 2
    assert format_hz(325.031, 0.28) == "325.0"
    cand = LabelCandidates({"m.mesh": 325.0})
    md = peak_table_markdown(cand.label([Peak(325.031, 2.34567), Peak(411.2, 0.5)], resolution_hz=0.28),
                             resolution_hz=0.28, unit="um")
    assert md.splitlines()[0] == "| frequency (Hz) | amplitude (um) | label |"
    assert md.splitlines()[2] == "| 325.0 | 2.35 | f_m.mesh |"
    assert md.splitlines()[3] == "| 411.2 | 0.5 | unexplained |"


def test_maxima_within_the_main_lobe_are_one_peak():
    # a broad peak with a ripple: maxima two bins apart (one line's Hann main lobe is +/-2 bins)
    f = np.arange(200) * 0.5
    a = np.full(200, 1e-3)
    a[100:105] = [0.5, 1.0, 0.6, 0.8, 0.3]
    a[150:153] = [0.2, 0.5, 0.2]  # 49 bins away: its own
    found = find_peaks(f, a, max_peaks=10)
    assert [int(p.frequency_hz) for p in found] == [50, 75]  # bins 101 and 151 (refined)
    assert len(find_peaks(f, a, max_peaks=10, merge_bins=0)) == 3
    with pytest.raises(ValueError, match="merge_bins"):
        find_peaks(f, a, merge_bins=-1)


def test_welch_where_the_window_allows():
    x = _signal(t_end=60.0)
    cand = LabelCandidates.for_model(INFO)
    assert cand.sideband_spacings_hz == [1.5, 7.25]
    nper = welch_segment(x.size, DT, cand.lines_hz, cand.sideband_spacings_hz)
    # the closest lines from 5 Hz: 52.3 and 61.7 Hz; a mesh line and its sidebands by gear 2's
    # 1.5 Hz: the finer, two bins of 0.75 Hz
    assert nper < x.size and 1 / (nper * DT) <= 1.5 / 2 and 1 / ((nper + 1) * DT) < 1.5 / 2 < 1 / ((nper - 1) * DT)
    spec = analysed_spectrum(x, DT, cand.lines_hz, cand.sideband_spacings_hz)
    assert spec.segments >= 4 and "Welch" in spec.method and spec.resolution_hz == pytest.approx(1 / (nper * DT))
    short = analysed_spectrum(_signal(t_end=2.0), DT, cand.lines_hz, cand.sideband_spacings_hz)
    assert short.segments == 1 and "periodogram" in short.method  # 2 s cannot hold 4 such segments
    assert analysed_spectrum(x, DT).segments == 1  # no lines given: the periodogram
    # lines below 5 Hz set no segment length (cage lines 0.003 Hz apart would take any window)
    assert welch_segment(x.size, DT, [0.1322, 0.1355, 20.0, 40.0]) == math.ceil(2 / (20.0 * DT))
    # a sine of amplitude A shows A (bin-centred: exact)
    t = np.arange(40_000) * DT
    f, a, k = welch_amplitude_spectrum(2.5 * np.sin(2 * np.pi * 50.0 * t), DT, 4000)
    assert k == 19 and a[np.argmax(a)] == pytest.approx(2.5, rel=1e-7) and f[np.argmax(a)] == 50.0


def test_band_and_db():
    assert band_limit_hz(CHARACTERISTIC, 1000.0) == pytest.approx(3 * 163.7)
    assert band_limit_hz(CHARACTERISTIC, 400.0) == 400.0
    assert band_limit_hz({"a.shaft": 10.0}, 1000.0) == 30.0
    db = amplitude_db(np.array([1.0, 1e-3, 1e-5, 0.0]), 1e-3)
    assert db.tolist() == pytest.approx([60.0, 0.0, 0.0, 0.0])


def test_split_motion_vibration_about_the_mean_motion():
    t = np.arange(40_000) * DT
    drift = -3e-3 + 1e-3 * t + 5e-4 * np.sin(2 * np.pi * 0.4 * t)  # a planet's rigid wander
    vib = 1e-5 * np.sin(2 * np.pi * 163.7 * t)
    mean, v = split_motion(drift + vib, DT)
    assert np.array_equal(mean + v, drift + vib) or np.allclose(mean + v, drift + vib, rtol=0, atol=1e-18)
    inner = slice(2000, -2000)
    assert np.abs(v - vib)[inner].max() < 0.02 * 1e-5
    assert np.abs(mean - drift)[inner].max() < 0.02 * 1e-5
    m, v = split_motion(np.r_[np.ones(10), np.nan], DT)  # short and diverged: the mean only
    assert np.allclose(m[:10], 1.0) and np.isnan(v[-1])
