"""Amplitude spectrum, peak finding/refinement and peak labelling.

Tolerances and their source:
- bin-centred sine, Hann with coherent-gain correction: exact up to rounding (1e-9).
- raw peak bin: within one bin (0.5 Hz here) by construction of the DFT.
- refined frequency: within 0.1 bin (brief); measured for the log-parabola on an isolated sine:
  <= 0.016 bin over all offsets (0.012 bin at 163.7 Hz, offset 0.4 bin).
- refined amplitude: within 1 % (brief); measured with the Hann-kernel correction:
  <= 0.70 % over all offsets and phases (+0.65 % at 163.7 Hz); the plain log-parabola vertex
  would be 2.5 % high at 163.7 Hz and 3.8 % at half a bin, the raw bin 10 % / 15 % low.
- "hann" refinement (exact three-bin Hann estimate): measured ~1e-9; asserted at 1e-6.
"""
import numpy as np
import pytest

from gearnet.analysis.spectrum import Peak, amplitude_spectrum, find_peaks, label_peaks, peak_table_markdown

FS = 10_000.0
DT = 1.0 / FS
SKIP = 0.2
T_END = SKIP + 2.0  # 2 s kept -> 20000 samples, 0.5 Hz bins


def _signal():
    t = np.arange(round(T_END * FS)) * DT
    x = (1.0 * np.sin(2 * np.pi * 50.0 * t + 0.4)
         + 0.2 * np.sin(2 * np.pi * 163.7 * t + 1.1)
         + 3.0)  # constant, removed by the mean detrend
    x += 40.0 * np.exp(-t / 0.05) * np.sin(2 * np.pi * 700.0 * t) * (t < SKIP)  # start-up
    x[t < 0.05] += 25.0  # and a step during start-up
    return x


def test_axis_and_resolution():
    f, a = amplitude_spectrum(_signal(), DT, skip=SKIP)
    assert f.shape == a.shape == (10_001,)
    assert f[1] == pytest.approx(0.5, rel=1e-12)
    assert f[-1] == pytest.approx(FS / 2, rel=1e-12)


def test_bin_centred_sine_has_its_amplitude_and_constant_is_removed():
    t = np.arange(4000) * DT  # 0.4 s -> 2.5 Hz bins, 50 Hz on bin 20
    f, a = amplitude_spectrum(2.5 * np.cos(2 * np.pi * 50.0 * t + 0.3) + 7.0, DT)
    k = np.argmax(a)
    assert f[k] == pytest.approx(50.0)
    assert a[k] == pytest.approx(2.5, rel=1e-9)
    assert a[0] < 1e-9


def test_skip_removes_transient():
    x = _signal()
    f, a = amplitude_spectrum(x, DT, skip=SKIP)
    f_early, a_early = amplitude_spectrum(x, DT, skip=0.1)  # transient partly kept
    band, band_early = (f > 650) & (f < 750), (f_early > 650) & (f_early < 750)
    assert a[band].max() < 1e-6  # only leakage of the sines
    assert a_early[band_early].max() > 1e-4  # without the full skip the transient shows


def test_sum_of_sines_peaks():
    f, a = amplitude_spectrum(_signal(), DT, skip=SKIP)
    df = f[1] - f[0]
    peaks = find_peaks(f, a)
    assert len(peaks) == 2
    p50, p163 = peaks  # sorted by amplitude
    # raw bins within one bin
    for p, f0 in ((p50, 50.0), (p163, 163.7)):
        assert abs(f[np.argmin(np.abs(f - p.frequency_hz))] - f0) <= df
    # refined: within 0.1 bin (measured 0.012 bin at 163.7 Hz), amplitude within 1 %
    assert abs(p50.frequency_hz - 50.0) <= 0.1 * df
    assert abs(p163.frequency_hz - 163.7) <= 0.1 * df
    assert p50.amplitude == pytest.approx(1.0, rel=0.01)
    assert p163.amplitude == pytest.approx(0.2, rel=0.01)  # measured +0.65 %
    # raw bin at 163.5 Hz is scalloped by ~10 %: the correction matters
    assert a[np.argmin(np.abs(f - 163.5))] < 0.185

    exact = find_peaks(f, a, refine="hann")
    assert exact[1].frequency_hz == pytest.approx(163.7, abs=1e-6 * df)
    assert exact[1].amplitude == pytest.approx(0.2, rel=1e-6)
    assert exact[0].amplitude == pytest.approx(1.0, rel=1e-6)


def test_scalloping_sweep_log_parabola():
    n = 2000
    t = np.arange(n) * DT  # 5 Hz bins
    worst_f = worst_a = 0.0
    for off in np.linspace(-0.5, 0.5, 21):
        f0 = (40 + off) * 5.0
        for ph in (0.0, 1.3):
            f, a = amplitude_spectrum(0.7 * np.sin(2 * np.pi * f0 * t + ph), DT)
            p = find_peaks(f, a, max_peaks=1)[0]
            worst_f = max(worst_f, abs(p.frequency_hz - f0) / 5.0)
            worst_a = max(worst_a, abs(p.amplitude / 0.7 - 1))
    assert worst_f < 0.02  # measured 0.016 bin
    assert worst_a < 0.0075  # measured 0.70 %


def test_find_peaks_options():
    t = np.arange(20_000) * DT
    x = sum(amp * np.sin(2 * np.pi * fr * t) for fr, amp in
            ((100.0, 1.0), (102.0, 0.5), (300.0, 0.3), (400.0, 0.005)))
    f, a = amplitude_spectrum(x, DT)
    fr = sorted(round(p.frequency_hz, 3) for p in find_peaks(f, a))
    assert fr == [100.0, 102.0, 300.0]  # 0.005 is below 1 % of the largest
    assert len(find_peaks(f, a, min_relative_height=0.001)) == 4
    assert [round(p.frequency_hz) for p in find_peaks(f, a, max_peaks=2)] == [100, 102]
    sep = find_peaks(f, a, min_separation_hz=5.0)
    assert [round(p.frequency_hz) for p in sep] == [100, 300]
    assert find_peaks(f, np.zeros_like(a)) == []


def test_label_combinations():
    ch = {"a": 10.0, "b": 37.0, "idle": 0.0, "a_twin": 10.0}
    peaks = [Peak(10.02, 1.0), Peak(74.0, 0.5), Peak(27.0, 0.4), Peak(84.0, 0.3),
             Peak(3.3, 0.2)]
    out = label_peaks(peaks, ch, resolution_hz=0.1)
    assert [p.label for p in out] == ["f_a", "2 f_b", "f_b - f_a", "2 f_b + f_a", None]
    assert out[0].combination == [(1, "a")]
    assert out[1].combination == [(2, "b")]
    assert out[2].combination == [(1, "b"), (-1, "a")]
    assert out[3].combination == [(2, "b"), (1, "a")]
    assert out[4].combination is None
    assert peaks[0].label is None  # inputs untouched
    assert all("a_twin" not in (p.label or "") and "idle" not in (p.label or "") for p in out)


def test_label_preferences_and_tolerance():
    # lower order beats smaller error: f_b (order 1, err 0.02) over 2 f_a (order 2, err 0)
    out = label_peaks([Peak(20.0, 1.0)], {"a": 10.0, "b": 20.02}, resolution_hz=0.1)
    assert out[0].label == "f_b"
    # fewer terms beat lower error: f_c (err 0.05) over f_b - f_a (exact)
    out = label_peaks([Peak(11.0, 1.0)], {"a": 10.0, "b": 21.0, "c": 11.05},
                      resolution_hz=0.1)
    assert out[0].label == "f_c"
    # default tolerance: one bin (resolution_hz), never a share of the frequency (issue 8: the
    # old max(1.5 bins, 0.5 %) named nearly any peak)
    assert label_peaks([Peak(10.09, 1.0)], {"a": 10.0}, resolution_hz=0.1)[0].label == "f_a"
    assert label_peaks([Peak(10.14, 1.0)], {"a": 10.0}, resolution_hz=0.1)[0].label is None
    assert label_peaks([Peak(10.16, 1.0)], {"a": 10.0}, resolution_hz=0.1)[0].label is None
    assert label_peaks([Peak(1004.9, 1.0)], {"a": 1000.0}, resolution_hz=0.1)[0].kind == "unexplained"
    assert label_peaks([Peak(10.16, 1.0)], {"a": 10.0}, tolerance_hz=0.2)[0].label == "f_a"
    # max_order and max_terms
    assert label_peaks([Peak(60.0, 1.0)], {"a": 10.0}, max_order=5)[0].label is None
    assert label_peaks([Peak(60.0, 1.0)], {"a": 10.0}, max_order=6)[0].label == "6 f_a"
    assert label_peaks([Peak(27.0, 1.0)], {"a": 10.0, "b": 37.0}, max_terms=1)[0].label is None


def test_label_drivetrain_names():
    ch = {"stage1.carrier.shaft": 0.2833, "m12.mesh": 163.7, "b1.vc": 17.17,
          "stage1.carrier.body": 0.2833}
    f_pk = 2 * 163.7 + 17.17
    sideband = Peak(163.7 + 0.2833, 0.05)
    out = label_peaks([Peak(f_pk, 0.1), sideband], ch, resolution_hz=0.01)
    assert out[0].label == "2 f_m12.mesh + f_b1.vc"
    assert out[0].combination == [(2, "m12.mesh"), (1, "b1.vc")]
    # one bin (0.01 Hz) tells the carrier sideband from the mesh line (the old 0.5 %, 0.82 Hz
    # here, took it for the mesh line); a tolerance wider than the carrier frequency does not
    assert out[1].label == "f_m12.mesh + f_stage1.carrier.shaft"
    assert label_peaks([sideband], ch, tolerance_hz=0.5)[0].label == "f_m12.mesh"
    out = label_peaks([sideband], ch, tolerance_hz=0.01)
    assert out[0].label == "f_m12.mesh + f_stage1.carrier.shaft"


def test_end_to_end_and_table():
    f, a = amplitude_spectrum(_signal(), DT, skip=SKIP)
    peaks = label_peaks(find_peaks(f, a), {"line": 50.0, "m12.mesh": 163.7},
                        resolution_hz=f[1])
    assert [p.label for p in peaks] == ["f_line", "f_m12.mesh"]
    md = peak_table_markdown(peaks + [Peak(1.5, 0.01)])
    lines = md.splitlines()
    assert lines[0] == "| frequency (Hz) | amplitude | label |"
    assert len(lines) == 2 + 3
    assert lines[2] == "| 50 | 1 | f_line |"
    assert "f_m12.mesh" in lines[3] and "163.7" in lines[3]
    assert lines[4] == "| 1.5 | 0.01 |  |"


@pytest.mark.parametrize("kwargs, match", [
    (dict(x=np.ones(100), dt=DT, skip=0.0099), "samples left after skipping"),
    (dict(x=np.ones(100), dt=DT, skip=1.0), "0 samples left"),
    (dict(x=np.ones(5), dt=DT), "need at least"),
    (dict(x=np.ones(100), dt=0.0), "dt must be > 0"),
    (dict(x=np.ones(100), dt=float("nan")), "dt must be finite"),
    (dict(x=np.ones(100), dt=DT, skip=-1.0), "skip must be >= 0"),
    (dict(x=np.ones((10, 10)), dt=DT), "must be 1-D"),
    (dict(x=np.ones(100) * 1j, dt=DT), "must be real"),
    (dict(x=np.r_[np.ones(99), np.nan], dt=DT), "NaN"),
    (dict(x=np.ones(100), dt=DT, detrend="cubic"), "detrend"),
    (dict(x=np.ones(100), dt=DT, window="nosuchwindow"), "bad window"),
])
def test_spectrum_validation(kwargs, match):
    with pytest.raises(ValueError, match=match) as e:
        amplitude_spectrum(**kwargs)
    assert "\n" not in str(e.value)


def test_peaks_and_labels_validation():
    f = np.arange(10.0)
    with pytest.raises(ValueError, match="equal length"):
        find_peaks(f, np.ones(9))
    with pytest.raises(ValueError, match="uniformly spaced"):
        find_peaks(f ** 2, np.ones(10))
    with pytest.raises(ValueError, match="max_peaks"):
        find_peaks(f, np.ones(10), max_peaks=0)
    with pytest.raises(ValueError, match="refine"):
        find_peaks(f, np.ones(10), refine="cubic")
    with pytest.raises(ValueError, match="max_order"):
        label_peaks([], {"a": 1.0}, max_order=0)
    with pytest.raises(ValueError, match="finite"):
        label_peaks([], {"a": float("inf")})
    assert label_peaks([Peak(5.0, 1.0)], {})[0].label is None
