"""Peak labels: the simplest candidate line within the frequency resolution, or "unexplained".

Candidate sets (`LabelCandidates`; `LabelCandidates.for_model(info)` builds the model's):

- natural frequencies: each mode of the model alone, "mode 2 (2.35 Hz)" (numbered as in
  `gearnet modes`), one term of order 1. They do not combine: a resonance responds at its own
  frequency, and mode +/- shaft combinations (parametric sidebands) would add a line every few
  tenths of a hertz and so name any peak.
- harmonics: n f_c of each characteristic frequency (shaft, mesh, cage, VC), 1 <= n <= max_order
  (the model's mesh frequencies up to MESH_HARMONICS: the rectangular stiffness wave has strong
  high harmonics); one term, order n.
- two-term lines n f_a +/- m f_b: with `sidebands` given (the model's default) only the mesh
  sidebands, a mesh frequency's harmonics n <= max_order modulated by the shaft frequencies of the
  mesh's two gears, 1 <= m <= max_sideband; with `sidebands=None` every pair of names, each order
  up to max_order (the generic `label_peaks` default, as before).

The simplest candidate within the tolerance wins: fewest terms, then the lowest total order
sum |n_i|, then the smallest error; candidates as simple and also within the tolerance are kept as
`alternatives`. The tolerance is the frequency resolution: one bin of the spectrum the peak was
found in (`resolution_hz`), or `tolerance_hz` when given; with neither only exact matches count
(1e-6 relative). A peak with no candidate within it is "unexplained" (label None, kind
"unexplained"); with `unresolved_bins`, a peak below that many bins is "not resolved" (a line so
close to 0 Hz that the window cannot tell it from the drift) and is not labelled.
"""
from __future__ import annotations

import dataclasses
import itertools
import math
from dataclasses import dataclass

import numpy as np

EXACT = 1e-6  # relative tolerance when neither a resolution nor a tolerance is given
MAX_SIDEBAND = 3
MESH_HARMONICS = 20
UNEXPLAINED = "unexplained"
UNRESOLVED = "not resolved"


@dataclass(frozen=True)
class Peak:
    frequency_hz: float
    amplitude: float
    label: str | None = None
    combination: list | None = None  # [(n, name), (m, name)], signed integer orders, label order
    # "mode", "harmonic", "sideband", "combination", "unexplained", "unresolved"; None: not labelled
    kind: str | None = None
    error_hz: float | None = None  # candidate frequency - peak frequency
    tolerance_hz: float | None = None  # the tolerance it was labelled with
    alternatives: tuple = ()  # labels of other candidates as simple and within the tolerance


def label_set(characteristic, preferred=()):
    """One name per distinct frequency: [(name, Hz, [other names])], in the order of
    `characteristic`; the name is the first of `preferred` in the group, else the group's first.
    Frequencies within 1e-6 (relative) are one; ~0 Hz entries (a fixed ring) are dropped."""
    items = [(str(n), abs(float(f))) for n, f in characteristic.items()]
    top = max((f for _, f in items), default=0.0)
    groups = []
    for n, f in items:
        if f <= 1e-9 * top:
            continue
        for g in groups:
            if abs(g[1] - f) <= 1e-6 * max(g[1], f):
                g[2].append(n)
                break
        else:
            groups.append([n, f, [n]])
    preferred = list(preferred)
    out = []
    for _, f, members in groups:
        name = next((p for p in preferred if p in members), members[0])
        out.append((name, f, [m for m in members if m != name]))
    return out


def mode_name(number, hz) -> str:
    return f"mode {number} ({hz:.2f} Hz)"


class LabelCandidates:
    """The candidate lines peaks are labelled with (see the module docstring).

    characteristic: name -> Hz (the sign is dropped, 0 Hz ignored, of equal frequencies the first
    name kept); natural: name -> Hz, or a sequence of Hz named "mode k (f Hz)" from k = 1;
    sidebands: {carrier name: [modulator names]} or None for every pair.
    """

    def __init__(self, characteristic, natural=None, max_order=5, max_terms=2, sidebands=None,
                 max_sideband=MAX_SIDEBAND, unresolved_bins=0, harmonic_orders=None):
        self.max_order = _positive_int(max_order, "max_order")
        self.harmonic_orders = {str(n): _positive_int(k, f"harmonic_orders[{n!r}]")
                                for n, k in (harmonic_orders or {}).items()}
        self.max_terms = _positive_int(max_terms, "max_terms")
        self.max_sideband = _positive_int(max_sideband, "max_sideband")
        self.unresolved_bins = float(unresolved_bins)
        self.names, freqs = [], []
        for name, f in characteristic.items():
            f = abs(_finite(f, f"characteristic[{name!r}]"))
            if f == 0.0 or any(abs(f - g) <= 1e-9 * max(f, g) for g in freqs):
                continue  # 0 Hz, or the frequency of an earlier name
            self.names.append(str(name))
            freqs.append(f)
        self.freqs = np.asarray(freqs, dtype=float)
        if natural is None:
            natural = {}
        elif not isinstance(natural, dict):
            natural = {mode_name(k + 1, float(f)): f for k, f in enumerate(natural)}
        self.natural = {str(n): abs(_finite(f, f"natural[{n!r}]")) for n, f in natural.items()
                        if abs(_finite(f, f"natural[{n!r}]")) > 0}
        self.sidebands = None if sidebands is None else {
            str(c): [str(m) for m in mods if m in self.names and m != c]
            for c, mods in sidebands.items() if c in self.names}
        self._table = None

    # --- the model's ---------------------------------------------------------------------------
    @classmethod
    def for_model(cls, info, max_order=5, max_sideband=MAX_SIDEBAND, unresolved_bins=2,
                  mesh_harmonics=MESH_HARMONICS):
        """The candidates of a model (a gearnet.output.model_info.ModelInfo): one name per distinct
        characteristic frequency (the reference section's names preferred) with its harmonics
        (a mesh frequency's up to mesh_harmonics), the natural frequencies, and each mesh's
        sidebands by its two gears' shaft frequencies."""
        groups = label_set(info.characteristic_frequencies, preferred=info.reference_frequencies)
        alias = {m: name for name, _, also in groups for m in [name, *also]}
        characteristic = {name: f for name, f, _ in groups}
        natural = {mode_name(info.rigid_body_modes + k + 1, f): f for k, f in enumerate(info.natural_frequencies)}
        sidebands = {}
        for con in info.connectors:
            carrier = alias.get(f"{con.name}.mesh")
            if carrier is None:
                continue
            mods = sidebands.setdefault(carrier, [])
            for body in con.ports:
                m = alias.get(f"{body}.shaft")
                if m is not None and m not in mods:
                    mods.append(m)
        orders = {name: max(max_order, mesh_harmonics) for name in characteristic if name.endswith(".mesh")}
        return cls(characteristic, natural, max_order=max_order, max_terms=2, sidebands=sidebands,
                   max_sideband=max_sideband, unresolved_bins=unresolved_bins, harmonic_orders=orders)

    # --- description -----------------------------------------------------------------------------
    @property
    def lines_hz(self) -> list:
        """The base lines a spectrum must separate: the characteristic and natural frequencies."""
        return sorted(set(self.freqs.tolist()) | set(self.natural.values()))

    @property
    def sideband_spacings_hz(self) -> list:
        """The spacings a spectrum must resolve to tell a mesh line from its sidebands: the
        modulating frequencies of `sidebands`."""
        index = {n: i for i, n in enumerate(self.names)}
        return sorted({float(self.freqs[index[m]]) for mods in (self.sidebands or {}).values() for m in mods})

    def sets(self) -> list:
        """The candidate sets, one line each, for the peak tables."""
        out = []
        if self.natural:
            out.append(f"natural frequencies: {len(self.natural)} modes of the model, each alone")
        if self.names:
            text = f"harmonics n f of {len(self.names)} characteristic frequencies, n <= {self.max_order}"
            higher = sorted({k for n, k in self.harmonic_orders.items() if n in self.names and k != self.max_order})
            if higher and all(n.endswith(".mesh") for n in self.harmonic_orders):
                text += f" (mesh frequencies n <= {', '.join(map(str, higher))})"
            elif higher:
                text += " (" + ", ".join(f"{n} n <= {k}" for n, k in self.harmonic_orders.items()
                                         if n in self.names) + ")"
            out.append(text)
        if self.max_terms >= 2 and self.names:
            if self.sidebands is None:
                out.append(f"combinations of up to {self.max_terms} of them, each order <= {self.max_order}")
            elif any(self.sidebands.values()):
                out.append(f"mesh sidebands n f_mesh +/- m f_shaft of the mesh's gears, n <= {self.max_order}, "
                           f"m <= {self.max_sideband}")
        return out or ["none"]

    def rules(self, tolerance_hz=None) -> str:
        tol = "within the tolerance" if tolerance_hz is None else f"within +/-{tolerance_hz:.3g} Hz (one bin)"
        text = (f"the simplest candidate {tol} wins (fewest terms, then lowest order); no candidate: "
                f"{UNEXPLAINED}")
        if self.unresolved_bins:
            text += f"; below {self.unresolved_bins:g} bins: {UNRESOLVED}"
        return text

    # --- labelling -------------------------------------------------------------------------------
    def label(self, peaks, resolution_hz=None, tolerance_hz=None) -> list:
        """New Peaks (the inputs are not modified) with label, combination, kind, error_hz,
        tolerance_hz and alternatives."""
        if tolerance_hz is not None:
            tolerance_hz = _positive_finite(tolerance_hz, "tolerance_hz")
        if resolution_hz is not None:
            resolution_hz = _positive_finite(resolution_hz, "resolution_hz")
        freq, nterm, order, entries = self._candidates()
        out = []
        for p in peaks:
            fp = float(p.frequency_hz)
            tol = tolerance_hz if tolerance_hz is not None else (
                resolution_hz if resolution_hz is not None else EXACT * abs(fp))
            base = dataclasses.replace(p, label=None, combination=None, error_hz=None, tolerance_hz=tol,
                                       alternatives=())
            if resolution_hz is not None and fp < self.unresolved_bins * resolution_hz:
                out.append(dataclasses.replace(base, kind="unresolved"))
                continue
            err = freq - fp
            hit = np.flatnonzero(np.abs(err) <= tol)
            if hit.size == 0:
                out.append(dataclasses.replace(base, kind="unexplained"))
                continue
            rank = np.lexsort((np.abs(err[hit]), order[hit], nterm[hit]))  # the last key sorts first
            hit = hit[rank]
            best = hit[0]
            label, combination, kind = entries[best]
            same = [entries[k][0] for k in hit[1:] if nterm[k] == nterm[best] and order[k] == order[best]]
            out.append(dataclasses.replace(base, label=label, combination=combination, kind=kind,
                                           error_hz=float(err[best]),
                                           alternatives=tuple(dict.fromkeys(a for a in same if a != label))))
        return out

    def _candidates(self):
        """(freq, nterm, order, [(label, combination, kind)]) of every candidate line."""
        if self._table is not None:
            return self._table
        rows = []  # (freq, nterm, order, label, combination, kind)
        for name, f in self.natural.items():
            rows.append((f, 1, 1, name, [(1, name)], "mode"))
        for i, f in enumerate(self.freqs):
            for n in range(1, self.harmonic_orders.get(self.names[i], self.max_order) + 1):
                comb = [(n, self.names[i])]
                rows.append((n * f, 1, n, format_label(comb), comb, "harmonic"))
        if self.max_terms >= 2 and self.freqs.size >= 2:
            if self.sidebands is None:
                rows += self._combinations()
            else:
                rows += self._sidebands()
        freq = np.array([r[0] for r in rows], dtype=float)
        nterm = np.array([r[1] for r in rows], dtype=int)
        order = np.array([r[2] for r in rows], dtype=int)
        self._table = (freq, nterm, order, [(r[3], r[4], r[5]) for r in rows])
        return self._table

    def _sidebands(self):
        index = {n: i for i, n in enumerate(self.names)}
        rows = []
        for carrier, mods in self.sidebands.items():
            fc = self.freqs[index[carrier]]
            for mod in mods:
                fm = self.freqs[index[mod]]
                for n in range(1, self.max_order + 1):
                    for m in (*range(1, self.max_sideband + 1), *range(-self.max_sideband, 0)):
                        f = n * fc + m * fm
                        if f > 0:
                            comb = [(n, carrier), (m, mod)]
                            rows.append((f, 2, n + abs(m), format_label(comb), comb, "sideband"))
        return rows

    def _combinations(self):
        rows = []
        nz = [n for n in range(-self.max_order, self.max_order + 1) if n != 0]
        for t in range(2, min(self.max_terms, self.freqs.size) + 1):
            for combo in itertools.combinations(range(self.freqs.size), t):
                for coefs in itertools.product(nz, repeat=t):
                    f = float(np.dot(self.freqs[list(combo)], coefs))
                    if f <= 0:
                        continue
                    terms = sorted(zip(coefs, combo), key=lambda c: (c[0] < 0, -abs(c[0]) * self.freqs[c[1]]))
                    comb = [(int(n), self.names[i]) for n, i in terms]
                    rows.append((f, t, int(sum(abs(c) for c in coefs)), format_label(comb), comb, "combination"))
        return rows


def label_peaks(peaks, characteristic, max_order=5, max_terms=2, tolerance_hz=None, resolution_hz=None,
                *, natural=None, sidebands=None, max_sideband=MAX_SIDEBAND):
    """Label each peak with the simplest candidate (see the module docstring): harmonics of the
    `characteristic` frequencies, combinations of up to max_terms of them (or only `sidebands`),
    and the `natural` frequencies alone; the tolerance is resolution_hz (one bin) or tolerance_hz.

    Returns new Peaks with label such as "2 f_m12.mesh + f_b1.vc" (positive terms first, larger
    contribution first) and combination [(2, "m12.mesh"), (1, "b1.vc")]; a peak with no candidate
    within the tolerance gets label = combination = None and kind "unexplained".
    Without sidebands the candidate count grows as (names choose max_terms) * (2 max_order)^max_terms.
    """
    if not isinstance(characteristic, dict):
        raise ValueError("label_peaks: characteristic must be a dict name -> Hz")
    cand = LabelCandidates(characteristic, natural, max_order=max_order, max_terms=max_terms,
                           sidebands=sidebands, max_sideband=max_sideband)
    return cand.label(peaks, resolution_hz=resolution_hz, tolerance_hz=tolerance_hz)


def format_label(combination) -> str:
    """[(2, "m12.mesh"), (-1, "b1.vc")] -> "2 f_m12.mesh - f_b1.vc"."""
    parts = []
    for j, (n, name) in enumerate(combination):
        mag = abs(n)
        term = f"f_{name}" if mag == 1 else f"{mag} f_{name}"
        if j == 0:
            parts.append(term if n > 0 else f"-{term}")
        else:
            parts.append(("+ " if n > 0 else "- ") + term)
    return " ".join(parts)


def peak_label_text(p) -> str:
    """A peak's label as the tables print it: the label (with its alternatives), "unexplained",
    "not resolved", or "" for a peak never labelled."""
    if p.label is not None:
        return p.label + (f" (or {', '.join(p.alternatives)})" if p.alternatives else "")
    return {"unexplained": UNEXPLAINED, "unresolved": UNRESOLVED}.get(p.kind, "")


def hz_decimals(resolution_hz) -> int:
    """Decimals that print a frequency to its resolution: 0.333 Hz bins -> 1 ("325.0")."""
    if not (resolution_hz and resolution_hz > 0 and math.isfinite(resolution_hz)):
        return 3
    return max(0, math.ceil(-math.log10(resolution_hz) - 1e-9))


def format_hz(f, resolution_hz) -> str:
    return f"{f:.{hz_decimals(resolution_hz)}f}"


# ------------------------------------------------------------------------------------------------

def _positive_int(v, what):
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
        raise ValueError(f"label_peaks: {what} must be an integer >= 1, got {v!r}")
    return int(v)


def _finite(v, what, where="label_peaks"):
    """float(v), or ValueError naming `where` and `what` (also gearnet.analysis.spectrum's check)."""
    try:
        v = float(v)
    except (TypeError, ValueError):
        raise ValueError(f"{where}: {what} must be a number, got {v!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{where}: {what} must be finite, got {v}")
    return v


def _positive_finite(v, what, where="label_peaks"):
    v = _finite(v, what, where)
    if v <= 0:
        raise ValueError(f"{where}: {what} must be > 0, got {v:g}")
    return v
