"""The analysed window of a run: the start-up time that spectra, orbits and findings leave out.

One rule for every consumer (the report, the recording, the notebooks): the assembly's
`run.spectrum_skip` when it leaves at least a tenth of the run, else the first 10 % of the run.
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
