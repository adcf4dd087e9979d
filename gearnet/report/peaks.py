"""The largest spectral peaks of each DOF, labelled with combinations of the characteristic
frequencies and marked where a natural frequency of the model is near."""
from __future__ import annotations

from ..analysis.spectrum import find_peaks, label_peaks

MAX_PEAKS = 6
PEAK_MIN_RELATIVE = 1e-3  # peak prominence floor, relative to the largest (theta's wander is 100x the rest)
UNRESOLVED_BINS = 2  # peaks below this many bins are left unlabelled


def peak_rows(sig, bodies, label_map, modes, max_peaks=MAX_PEAKS) -> list:
    """Per DOF of `bodies` in `sig` (a Signals): {"channel", "body", "dof", "unit", "peaks"}.

    label_map: {name: Hz} to label with; modes: natural frequencies in Hz (a peak's mode_hz is the
    nearest within max(1.5 bins, 0.5 %), else None)."""
    out = []
    for b in bodies:
        for d in sig.dofs(b):
            f, a = sig.spectrum(b, d)
            found = find_peaks(f, a, max_peaks=max_peaks, min_relative_height=PEAK_MIN_RELATIVE)
            pk = label_peaks(found, label_map, max_order=5, max_terms=2, resolution_hz=sig.df)
            rows = []
            for p in pk:
                tol = max(1.5 * sig.df, 0.005 * p.frequency_hz)
                mode = min(modes, key=lambda m: abs(m - p.frequency_hz), default=None)
                unresolved = p.frequency_hz < UNRESOLVED_BINS * sig.df
                err = (None if not p.combination else
                       abs(sum(n * label_map[nm] for n, nm in p.combination) - p.frequency_hz))
                rows.append({"frequency_hz": p.frequency_hz, "amplitude_m": p.amplitude,
                             "label_error_hz": None if unresolved else err,
                             "label": None if unresolved else p.label,
                             "combination": None if unresolved or not p.combination
                             else [list(c) for c in p.combination],
                             "unresolved": unresolved,
                             "mode_hz": mode if mode is not None and abs(mode - p.frequency_hz) <= tol else None})
            out.append({"channel": f"{b}.{'r_b*theta' if d == 'theta' else d}", "body": b, "dof": d,
                        "unit": "m" + (" (r_b*theta)" if d == "theta" else ""), "peaks": rows})
    return out
