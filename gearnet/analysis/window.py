"""The analysed window of a run: the start-up time that spectra, orbits and findings leave out.

One rule for every consumer (the report, the recording, the notebooks): the assembly's
`run.spectrum_skip` when it leaves at least a tenth of the run, else the first 10 % of the run;
the window starts at `first_sample`. Both then read their peaks from the same spectrum of it
(gearnet.analysis.spectrum.spectrum_peaks: linear detrend, Hann).
"""
from __future__ import annotations

DEFAULT_SKIP_FRACTION = 0.10
SKIP_SOURCE_SPEC = "spec.run.spectrum_skip"


def startup_skip(spectrum_skip, t_start, t_end) -> tuple:
    """(skip in s, where it came from) for a run over [t_start, t_end] s."""
    span = float(t_end - t_start)
    if spectrum_skip is not None and 0 <= float(spectrum_skip) < 0.9 * span:
        return float(spectrum_skip), SKIP_SOURCE_SPEC
    return DEFAULT_SKIP_FRACTION * span, f"{DEFAULT_SKIP_FRACTION:.0%} of the run"


def first_sample(t, skip) -> int:
    """Index of the first sample of the analysed window: the first t_i with t_i - t_0 >= skip (to
    1e-6 of a step, so that a skip of a whole number of steps starts on that step). The report's
    signals and the recording both start their window here."""
    import numpy as np
    t = np.asarray(t, dtype=float)
    if t.size < 2:
        return 0
    step = (t[-1] - t[0]) / (t.size - 1)
    return int(np.searchsorted(t - t[0], float(skip) - 1e-6 * max(step, 1e-300)))
