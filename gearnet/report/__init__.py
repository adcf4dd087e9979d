"""A model's run set against its reference paper: characteristic frequencies, the largest
spectral peaks with their labels, and the paper's qualitative findings checked by computation.

The model file's `reference:` section drives it::

    reference:
      frequencies: {<characteristic-frequency name>: <the paper's Hz>, ...}
      findings:
        planet: <body>
        stages: {low_speed: [bodies], intermediate: [bodies], high_speed: [bodies]}
        low_speed_band_hz: 200
        vc_bodies: [bodies]
        vc_frequencies: [<bearing>.vc, ...]

Typical use::

    report = build_report(model, results)
    print(report.to_text())
    json.dump(report.to_dict(), f)

Signals and conventions (all of them are printed in the report):
- analysed window: t >= t_0 + skip, skip = spec.run.spectrum_skip, else 10 % of the run.
- lateral x, y, axial z in m; the torsional DOF is shown as r_b theta (m), the displacement
  along the line of action at the base circle, so that it compares with the lateral ones.
- "detrended": the mean and the linear trend over the window removed (theta carries the
  drivetrain's rigid-body wander under the wind; the trend goes, slower wander stays).
- "vibration": detrended, then a zero-phase 4th-order Butterworth high-pass at 5 Hz (sosfiltfilt,
  even padding: the edge transient costs < 0.5 % of a sine's RMS over a 1.5 s window).
- spectra: gearnet.analysis.spectrum.amplitude_spectrum (Hann, one-sided amplitude) of the
  linearly detrended window.
- a planet's x, y are in the carrier frame (radial, tangential); the lateral magnitude
  sqrt(x^2 + y^2) does not depend on the frame.
"""
from __future__ import annotations

import math
import textwrap
from dataclasses import dataclass, field

import numpy as np
import scipy.signal

from ..analysis.spectrum import amplitude_spectrum, find_peaks, label_peaks
from ..analysis.window import startup_skip
from .text import table

HIGHPASS_HZ = 5.0  # "vibration" = above this
HIGHPASS_ORDER = 4
MAX_PEAKS = 6
VC_SEARCH_BINS = 2  # peak sought within +/- this many bins of the VC frequency
VC_FLOOR_BAND = 0.20  # local floor: median amplitude within +/- this fraction of it
VC_RATIO = 3.0  # present when peak / floor exceeds this
VC_MIN_FLOOR_BINS = 8  # fewer bins in the floor band: the window is too short to tell
LOW_BAND_SHARE = 0.5
PEAK_MIN_RELATIVE = 1e-3  # peak prominence floor, relative to the largest (theta's wander is 100x the rest)
UNRESOLVED_BINS = 2  # peaks below this many bins are left unlabelled
INCONSISTENT = 0.05  # a paper's value off its own z * f by more than this is flagged
LATERAL = ("x", "y")
UM = 1e6


# --------------------------------------------------------------------------------------------
# signals
# --------------------------------------------------------------------------------------------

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
        self.i0 = max(0, math.ceil(self.skip / self.dt - 1e-9))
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


# --------------------------------------------------------------------------------------------
# findings
# --------------------------------------------------------------------------------------------

@dataclass
class Finding:
    key: str
    claim: str  # the paper's statement
    metric: str  # how it is checked here
    held: bool | None  # None: could not be checked
    summary: str  # the numbers behind the verdict, one line
    headers: list = field(default_factory=list)
    rows: list = field(default_factory=list)  # formatted cells, for the text
    data: dict = field(default_factory=dict)  # the numbers, for JSON

    @property
    def verdict(self) -> str:
        return "n/a" if self.held is None else ("held" if self.held else "not held")

    def to_dict(self) -> dict:
        return {"key": self.key, "claim": self.claim, "metric": self.metric, "verdict": self.verdict,
                "held": self.held, "summary": self.summary, "data": self.data}


def _um(v, digits=2):
    return "-" if v is None else f"{v * UM:.{digits}f}"


def check_torsion_dominates(sig: Signals, bodies) -> Finding:
    """Finding a: per body, RMS of r_b theta vs the lateral magnitude and z, detrended and
    vibration (> 5 Hz); held when torsional > lateral and > axial for most bodies (vibration)."""
    claim = "torsional vibration larger than lateral and axial (paper 4.1, conclusion 2)"
    metric = (f"per body RMS of r_b*theta vs RMS of sqrt(x^2+y^2) and of z; detrended (mean and "
              f"linear trend removed) and vibration (plus high-pass > {HIGHPASS_HZ:g} Hz); held "
              f"when torsional > lateral and > axial for the majority of bodies, on the vibration numbers")
    per_body, rows = {}, []
    counts = {"detrended": 0, "vibration": 0}
    checked = 0
    for b in bodies:
        if not sig.has(b, "theta"):
            continue
        entry = {}
        for kind in counts:
            tors = sig.rms(b, "theta", kind)
            lat = sig.lateral_rms(b, kind)
            ax = sig.rms(b, "z", kind) if sig.has(b, "z") else None
            ok = all(v is None or tors > v for v in (lat, ax))
            counts[kind] += ok
            entry[kind] = {"torsional_m": tors, "lateral_m": lat, "axial_m": ax, "torsional_largest": ok}
        checked += 1
        per_body[b] = entry
        d, v = entry["detrended"], entry["vibration"]
        rows.append([b, _um(d["torsional_m"]), _um(d["lateral_m"]), _um(d["axial_m"]),
                     _um(v["torsional_m"]), _um(v["lateral_m"]), _um(v["axial_m"]),
                     "yes" if v["torsional_largest"] else "no"])
    if not checked:
        return Finding("torsion", claim, metric, None, "no body with theta and a base radius")
    held = {k: counts[k] > checked / 2 for k in counts}
    same = held["detrended"] == held["vibration"]
    summary = (f"torsional largest in {counts['vibration']} of {checked} bodies (vibration > "
               f"{HIGHPASS_HZ:g} Hz); {counts['detrended']} of {checked} detrended only, "
               f"{'same verdict' if same else 'the high-pass changes the verdict'}")
    headers = ["body", "tors (um)", "lat (um)", "axial (um)",
               f"tors >{HIGHPASS_HZ:g}Hz (um)", f"lat >{HIGHPASS_HZ:g}Hz (um)",
               f"axial >{HIGHPASS_HZ:g}Hz (um)", "tors largest"]
    data = {"bodies": per_body, "count_detrended": counts["detrended"], "count_vibration": counts["vibration"],
            "n_bodies": checked, "held_detrended": held["detrended"], "held_vibration": held["vibration"],
            "highpass_changes_verdict": not same, "highpass_hz": HIGHPASS_HZ}
    return Finding("torsion", claim, metric, held["vibration"], summary, headers, rows, data)


def check_stage_order(sig: Signals, stages, planet) -> Finding:
    """Finding b: planet < intermediate stage < high-speed stage in vibration amplitude.

    The paper states it in conclusion 2, about the angular vibration it calls the main one, so the
    verdict is on the torsional vibration r_b theta; the lateral one is printed beside it.
    """
    claim = "planet smallest, intermediate stage second, high-speed stage largest (conclusion 2)"
    metric = (f"RMS of the torsional vibration r_b theta (detrended, high-pass > {HIGHPASS_HZ:g} Hz), the "
              f"paper's main vibration; per stage its largest body; held when planet < intermediate < "
              f"high-speed. The lateral sqrt(x^2+y^2) is shown too")
    rows, data = [], {"stages": {}, "planet": planet}

    def entry(b):
        tors = sig.rms(b, "theta", "vibration") if sig.has(b, "theta") else None
        return {"body": b, "vibration_m": tors, "lateral_m": sig.lateral_rms(b, "vibration")}

    for stage, bodies in stages.items():
        vals = [entry(b) for b in bodies]
        vals = [e for e in vals if e["vibration_m"] is not None]
        if not vals:
            continue
        best = max(vals, key=lambda e: e["vibration_m"])
        lat = max((e for e in vals if e["lateral_m"] is not None), key=lambda e: e["lateral_m"], default=None)
        data["stages"][stage] = dict(best, all={e["body"]: e["vibration_m"] for e in vals},
                                     lateral_largest=lat)
        rows.append([stage, best["body"], _um(best["vibration_m"]),
                     f"{lat['body']} {_um(lat['lateral_m'])}" if lat else "-"])
    p = entry(planet)
    if p["vibration_m"] is not None:
        data["planet_vibration_m"] = p["vibration_m"]
        rows.append(["planet", planet, _um(p["vibration_m"]), f"{planet} {_um(p['lateral_m'])}"])
    headers = ["stage", "largest body", f"tors >{HIGHPASS_HZ:g}Hz (um)", f"largest lat >{HIGHPASS_HZ:g}Hz (um)"]
    st = data["stages"]
    if p["vibration_m"] is None or "intermediate" not in st or "high_speed" not in st:
        return Finding("stage_order", claim, metric, None, "planet, intermediate or high-speed stage missing",
                       headers, rows, data)
    a, b, c = p["vibration_m"], st["intermediate"]["vibration_m"], st["high_speed"]["vibration_m"]
    held = a < b < c
    lat = [p["lateral_m"], (st["intermediate"]["lateral_largest"] or {}).get("lateral_m"),
           (st["high_speed"]["lateral_largest"] or {}).get("lateral_m")]
    lat_order = (all(v is not None for v in lat) and lat[0] < lat[1] < lat[2])
    summary = (f"torsional: planet {a * UM:.2f} um {'<' if a < b else '>='} intermediate {b * UM:.2f} um "
               f"{'<' if b < c else '>='} high-speed {c * UM:.2f} um; the lateral order "
               f"{'holds' if lat_order else 'does not hold'} too")
    return Finding("stage_order", claim, metric, held, summary, headers, rows, data)


def check_low_band(sig: Signals, bodies, band_hz) -> Finding:
    """Finding c: share of sum A^2 of the low-speed stage's DOFs below band_hz; held when > 50 %
    on the vibration spectrum (bins >= 5 Hz); the share over all bins > 0 Hz is shown too."""
    claim = f"low-speed stage response mostly below {band_hz:g} Hz (paper 4.2, conclusion 1)"
    metric = (f"share of spectral energy sum(A^2) below {band_hz:g} Hz, summed over the stage's bodies "
              f"per DOF type; vibration: bins {HIGHPASS_HZ:g} Hz and up; all: bins above 0 Hz (includes "
              f"the rigid-body wander); held when the overall vibration share > {LOW_BAND_SHARE:.0%}")
    sums = {}
    for b in bodies:
        for d in sig.dofs(b):
            f, a = sig.spectrum(b, d)
            e = a * a
            s = sums.setdefault(d, np.zeros(4))
            s += [e[(f > 0) & (f < band_hz)].sum(), e[f > 0].sum(),
                  e[(f >= HIGHPASS_HZ) & (f < band_hz)].sum(), e[f >= HIGHPASS_HZ].sum()]
    if not sums:
        return Finding("low_band", claim, metric, None, "no DOFs of the low-speed stage")
    sums["overall"] = sum(sums.values())

    def share(lo, tot):
        return float(lo / tot) if tot > 0 else float("nan")

    rows, data = [], {"band_hz": band_hz, "shares": {}}
    for d, s in sums.items():
        sv, sa = share(s[2], s[3]), share(s[0], s[1])
        data["shares"][d] = {"vibration": sv, "all": sa}
        rows.append([d if d != "theta" else "r_b*theta", f"{100 * sv:.1f}", f"{100 * sa:.1f}"])
    sv, sa = data["shares"]["overall"]["vibration"], data["shares"]["overall"]["all"]
    held = sv > LOW_BAND_SHARE
    data["held_all_bins"] = sa > LOW_BAND_SHARE
    summary = (f"{100 * sv:.1f} % of the vibration energy (>= {HIGHPASS_HZ:g} Hz) is below {band_hz:g} Hz "
               f"({100 * sa:.1f} % over all bins, {'held' if sa > LOW_BAND_SHARE else 'not held'} there too)")
    headers = ["DOF", f"share <{band_hz:g}Hz, >={HIGHPASS_HZ:g}Hz bins (%)", "share, all bins (%)"]
    return Finding("low_band", claim, metric, held, summary, headers, rows, data)


def check_vc_presence(sig: Signals, vc_frequencies, bodies) -> Finding:
    """Finding d: each VC frequency {name: Hz} is present (peak / local floor > 3) in the x or y
    spectrum of at least one of the bodies. The peak is sought within +/- 2 bins of f_vc and
    inside the floor band; a floor band of fewer than VC_MIN_FLOOR_BINS bins (a short window)
    leaves the frequency unresolved and the verdict n/a."""
    claim = "bearing VC frequencies present in the intermediate shaft's lateral spectra (paper 4.2)"
    metric = (f"x and y spectra: largest amplitude within +/-{VC_SEARCH_BINS} bins of f_vc over the median "
              f"amplitude within +/-{VC_FLOOR_BAND:.0%} of f_vc (local floor); present when > {VC_RATIO:g}; "
              f"held when every f_vc is present in at least one body")
    rows, data, present_any, resolved = [], {"frequencies": {}}, {}, {}
    for name, fvc in vc_frequencies.items():
        fvc = abs(float(fvc))
        entries = []
        for b in bodies:
            for d in LATERAL:
                if not sig.has(b, d):
                    continue
                f, a = sig.spectrum(b, d)
                in_band = (f >= (1 - VC_FLOOR_BAND) * fvc) & (f <= (1 + VC_FLOOR_BAND) * fvc) & (f > 0)
                near = in_band & (np.abs(f - fvc) <= (VC_SEARCH_BINS + 0.5) * sig.df)
                if not near.any():
                    continue
                idx = np.flatnonzero(near)
                j = idx[int(np.argmax(a[idx]))]
                peak, floor = float(a[j]), float(np.median(a[in_band]))
                ratio = peak / floor if floor > 0 else (math.inf if peak > 0 else 0.0)
                ok = int(in_band.sum()) >= VC_MIN_FLOOR_BINS
                e = {"body": b, "dof": d, "peak_hz": float(f[j]), "peak_m": peak, "floor_m": floor,
                     "ratio": ratio, "floor_bins": int(in_band.sum()), "resolved": ok,
                     "present": ok and ratio > VC_RATIO}
                entries.append(e)
                rows.append([name, f"{fvc:.2f}", f"{b}.{d}", f"{e['peak_hz']:.2f}", _um(peak, 3), _um(floor, 3),
                             f"{ratio:.1f}", "yes" if e["present"] else ("no" if ok else "unresolved")])
        present_any[name] = any(e["present"] for e in entries)
        resolved[name] = bool(entries) and all(e["resolved"] for e in entries)
        data["frequencies"][name] = {"hz": fvc, "present": present_any[name], "resolved": resolved[name],
                                     "spectra": entries}
    headers = ["VC frequency", "f_vc (Hz)", "spectrum", "peak at (Hz)", "peak (um)", "floor (um)",
               "ratio", "present"]
    if not present_any:
        return Finding("vc", claim, metric, None, "no VC frequency or body to check", headers, rows, data)
    best = {n: max((e["ratio"] for e in data["frequencies"][n]["spectra"]), default=float("nan"))
            for n in present_any}
    summary = "; ".join(f"{n} {data['frequencies'][n]['hz']:.2f} Hz: best ratio {best[n]:.1f} "
                        f"({'present' if present_any[n] else ('absent' if resolved[n] else 'unresolved')})"
                        for n in present_any)
    if all(present_any.values()):
        held = True
    elif any(resolved[n] and not present_any[n] for n in present_any):
        held = False  # one resolved and absent is enough
    else:
        held = None
    if not all(resolved[n] or present_any[n] for n in present_any):
        summary += (f"; the spectrum bin {sig.df:.3g} Hz leaves fewer than {VC_MIN_FLOOR_BINS} bins in the "
                    f"+/-{VC_FLOOR_BAND:.0%} band: run longer")
    return Finding("vc", claim, metric, held, summary, headers, rows, data)


# --------------------------------------------------------------------------------------------
# frequencies and labels
# --------------------------------------------------------------------------------------------

def label_set(characteristic, preferred=()):
    """One name per distinct frequency: [(name, Hz, [other names])], in the order of
    `characteristic`; the name is the first of `preferred` in the group, else the group's first.
    Frequencies within 1e-6 (relative) are one; ~0 Hz entries (a fixed ring) are dropped."""
    items = [(n, abs(float(f))) for n, f in characteristic.items()]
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


def _mesh_gears(model, mesh_name, cf):
    """[(gear, teeth)] of this mesh and of every mesh with the same frequency (a planetary
    stage's sun-planet and ring-planet meshes share one), sun/pinion first."""
    f0 = cf.get(f"{mesh_name}.mesh")
    out = []
    for name, c in model.spec.connectors.items():
        if not hasattr(c, "gear_i"):
            continue
        f = cf.get(f"{name}.mesh")
        if name != mesh_name and (f is None or f0 is None or abs(f - f0) > 1e-6 * f0):
            continue
        for g in (c.gear_i, c.gear_j):
            z = getattr(model.spec.bodies[g], "teeth", None)
            if z and all(g != h for h, _ in out):
                out.append((g, int(z)))
    return out


def _frequency_rows(model, reference, cf):
    """Paper vs gearnet per reference frequency; for meshes also the paper's own z * f (the mesh
    frequency from the paper's value of the shaft, or carrier, that the teeth count against)."""
    rows = []
    for name, paper in reference.items():
        paper = float(paper)
        ours = cf.get(name)
        row = {"name": name, "paper_hz": paper, "gearnet_hz": None if ours is None else float(ours),
               "diff_hz": None, "diff_pct": None, "paper_implied_hz": None, "inconsistent": False,
               "note": "", "detail": ""}
        rows.append(row)
        if ours is None:
            row["note"] = "not a characteristic frequency of this model"
            continue
        row["diff_hz"] = paper - ours
        row["diff_pct"] = 100 * (paper - ours) / ours if ours else None
        if name.endswith(".mesh"):
            for gear, z in _mesh_gears(model, name[:-len(".mesh")], cf):
                rel = ours / z  # |f_gear - f_carrier| in gearnet
                src = next((n for n in reference if not n.endswith(".mesh") and n in cf
                            and abs(cf[n] - rel) <= 1e-6 * rel), None)
                if src is None:
                    continue
                implied = z * float(reference[src])
                off = (paper - implied) / implied
                row["paper_implied_hz"] = implied
                row["detail"] = (f"the paper's own z*f = {z} ({gear} teeth) x {float(reference[src]):g} Hz "
                                 f"({src}) = {implied:.4g} Hz")
                if abs(off) > INCONSISTENT:
                    need = paper / z
                    row["inconsistent"] = True
                    row["note"] = "INCONSISTENT in the paper"
                    row["detail"] += (f", not {paper:g} Hz; {paper:g} Hz would need {need:.4g} Hz = "
                                      f"{60 * need:.4g} rpm (MODEL.md section 5); gearnet keeps the kinematics")
                else:
                    row["note"] = f"paper's z*f {implied:.4g} Hz"
                break
        if not row["note"] and row["diff_pct"] is not None and abs(row["diff_pct"]) > 1:
            row["note"] = f"differs by {row['diff_pct']:+.1f} %"
    return rows


def _total_ratio(model, reference, cf):
    if model.spec.input_speed is None:
        return None
    inp = model.spec.input_speed[0]
    speeds = {b: abs(w) for b, w in model.speeds.items()}
    top = max(speeds.values())
    fastest = [b for b, w in speeds.items() if w >= top * (1 - 1e-9)]  # a pinion and its generator
    out = next((b for b in fastest if tuple(model.spec.bodies[b].dofs) == ("theta",)), fastest[0])
    if not speeds[inp] > 0:
        return None
    ratio = speeds[out] / speeds[inp]

    def ref_for(body):
        f = speeds[body] / (2 * math.pi)
        return next((n for n in reference if n.endswith(".shaft") and n in cf and abs(cf[n] - f) <= 1e-6 * f), None)

    ri, ro = ref_for(inp), ref_for(out)
    paper = float(reference[ro]) / float(reference[ri]) if ri and ro and float(reference[ri]) else None
    return {"input": inp, "output": out, "input_hz": speeds[inp] / (2 * math.pi),
            "output_hz": speeds[out] / (2 * math.pi), "ratio": ratio, "paper_ratio": paper,
            "paper_from": [ri, ro] if paper else None}


# --------------------------------------------------------------------------------------------
# the report
# --------------------------------------------------------------------------------------------

@dataclass
class Report:
    model: str
    source: str
    window: dict
    frequencies: list
    total_ratio: dict | None
    labels: list  # [{"name", "hz", "also"}]
    peaks: list  # [{"channel", "body", "dof", "unit", "peaks": [{"frequency_hz", "amplitude_m", "label"}]}]
    findings: list  # [Finding]
    notes: list = field(default_factory=list)

    def finding(self, key) -> Finding:
        return next(f for f in self.findings if f.key == key)

    def to_dict(self) -> dict:
        return _jsonable({
            "model": self.model, "source": self.source, "window": self.window,
            "frequencies": self.frequencies, "total_ratio": self.total_ratio, "labels": self.labels,
            "peaks": self.peaks, "findings": [f.to_dict() for f in self.findings], "notes": self.notes})

    def to_text(self) -> str:
        w = self.window
        out = [f"gearnet report: {self.model}",
               f"reference: {self.source}",
               f"window: {w['t_start']:.4g} - {w['t_end']:.4g} s (start-up {w['skip']:.4g} s skipped, "
               f"{w['skip_source']}), output dt {w['dt'] * 1e3:.4g} ms, spectrum bin {w['df']:.4g} Hz",
               f"status of the run: {w['status']}", ""]

        out.append("1. Characteristic frequencies (paper: Ren et al. 2015; gearnet: from the model's kinematics "
                   "and bearing data)")
        rows, foot = [], []
        for r in self.frequencies:
            note = r["note"]
            if r.get("detail"):
                foot.append(r["detail"])
                note = f"{note} [{len(foot)}]"
            rows.append([r["name"], f"{r['paper_hz']:.4f}", "-" if r["gearnet_hz"] is None else f"{r['gearnet_hz']:.4f}",
                         "-" if r["diff_hz"] is None else f"{r['diff_hz']:+.3f}",
                         "-" if r["diff_pct"] is None else f"{r['diff_pct']:+.1f}", note])
        out.append(table(["name", "paper (Hz)", "gearnet (Hz)", "paper-gearnet (Hz)", "(%)", "note"], rows,
                          "lrrrrl"))
        out += [_wrap(f"[{i + 1}] {t}", "", "    ") for i, t in enumerate(foot)]
        tr = self.total_ratio
        if tr:
            txt = (f"total ratio f_{tr['output']} / f_{tr['input']} = {tr['output_hz']:.4g} / {tr['input_hz']:.4g} Hz "
                   f"= {tr['ratio']:.2f} (speed-increasing; f_in / f_out = {1 / tr['ratio']:.5f})")
            if tr["paper_ratio"]:
                txt += f"; the paper's {tr['paper_from'][1]} / {tr['paper_from'][0]} gives {tr['paper_ratio']:.2f}"
            out.append(_wrap(txt, "", "  "))
        out.append("")

        out.append(_wrap(f"2. Largest spectral peaks, {w['max_peaks']} per DOF (amplitudes in um; theta as r_b*theta, "
                         f"the displacement at the base circle, comparable with x, y, z; spectra of the linearly "
                         f"detrended window, Hann)", "", "   "))
        out.append("   labels: integer combinations (up to 2 terms, order <= 5) of these frequencies, "
                   "tolerance max(1.5 bins, 0.5 %):")
        out.append(_indent(table(["label f_<name>", "Hz", "same frequency as"],
                                  [[l["name"], f"{l['hz']:.4f}", _short(l["also"], 2)] for l in self.labels], "lrl")))
        rows = []
        for ch in self.peaks:
            for i, p in enumerate(ch["peaks"]):
                label = p["label"] or ("(below 2 bins: not resolved)" if p.get("unresolved") else "?")
                m = p.get("mode_hz")
                if m is not None and p["label"] and abs(m - p["frequency_hz"]) < p["label_error_hz"]:
                    label = f"resonance? (label {p['label_error_hz']:.2f} Hz off: {p['label']})"
                rows.append([ch["channel"] if i == 0 else "", f"{p['frequency_hz']:.2f}",
                             f"{p['amplitude_m'] * UM:.3g}", "" if p.get("mode_hz") is None else f"{p['mode_hz']:.2f}",
                             label])
            if not ch["peaks"]:
                rows.append([ch["channel"], "-", "-", "", "no peaks"])
        out.append(_indent(table(["DOF", "f (Hz)", "amp (um)", "mode (Hz)", "label"], rows, "lrrrl")))
        out.append(_wrap("mode: a natural frequency of the model (linearised at the static point) within the label "
                         "tolerance; 'resonance?' where it is closer to the peak than the label's combination",
                         "   ", "   "))
        out.append("")

        out.append("3. The paper's findings")
        for i, f in enumerate(self.findings):
            out.append(f"{'abcdefgh'[i]}. {f.claim}: {f.verdict.upper()}")
            out.append(_wrap(f"metric: {f.metric}", "   ", "           "))
            if f.rows:
                out.append(_indent(table(f.headers, f.rows)))
            out.append(_wrap(f"-> {f.verdict}: {f.summary}", "   ", "      "))
            out.append("")
        if self.notes:
            out.append("notes:")
            out += [_wrap(n, "- ", "  ") for n in self.notes]
        return "\n".join(out).rstrip() + "\n"


def _radius(body):
    for attr in ("base_radius", "radius"):
        try:
            r = getattr(body, attr, None)
        except (AttributeError, TypeError, ValueError):
            r = None
        if r:
            return float(r)
    return None


def default_skip(model, results) -> tuple:
    """(skip in s, where it came from): gearnet.analysis.window.startup_skip of the model's run settings."""
    run = getattr(model.spec, "run", None) or {}
    return startup_skip(run.get("spectrum_skip"), results.time[0], results.time[-1])


def build_report(model, results, skip=None, max_peaks=MAX_PEAKS) -> Report:
    """Frequencies, peaks and the findings of `model.spec.reference` for one run of the model."""
    ref = getattr(model.spec, "reference", None) or {}
    if not ref:
        raise ValueError(f"report: model {model.name!r} has no reference section")
    freqs = ref.get("frequencies") or {}
    fnd = ref.get("findings") or {}
    notes = []
    if skip is None:
        skip, skip_source = default_skip(model, results)
    else:
        skip, skip_source = float(skip), "given"
    cf = model.characteristic_frequencies()
    stages = {k: list(v) for k, v in (fnd.get("stages") or {}).items()}
    bodies = list(dict.fromkeys(b for v in stages.values() for b in v))
    unknown = [b for b in bodies if b not in model.spec.bodies]
    if unknown:
        raise ValueError(f"report: findings name unknown bodies {unknown}")
    radii = {b: _radius(model.spec.bodies[b]) for b in bodies + list(fnd.get("vc_bodies") or [])}
    sig = Signals(results, radii, skip)
    status = getattr(results, "status", "ok")
    if status != "ok":
        notes.append(f"the run stopped early ({status}); numbers are of the part that ran")
    meta_model = (getattr(results, "meta", None) or {}).get("model")
    if meta_model and meta_model != model.name:
        notes.append(f"the results are of model {meta_model!r}, not {model.name!r}")
    for b, r in radii.items():
        if b in bodies and r is None and f"{b}.theta" in results.dof_names:
            notes.append(f"{b}: no base radius; its theta is left out")
    planets = [b for b in bodies if getattr(model.spec.bodies[b], "frame", None)
               and any(getattr(model.spec.bodies[b], "position", (0.0, 0.0)))]
    if planets:
        notes.append(f"{', '.join(planets)}: x, y are radial and tangential in the carrier frame, which turns at "
                     f"the nominal carrier speed; the tangential y therefore carries the carrier's torsional "
                     f"wander r_c*theta_c (rigid-body, under the wind), which the {HIGHPASS_HZ:g} Hz high-pass removes")
    missing = [b for b in bodies if not sig.dofs(b)]
    if missing:
        notes.append(f"no DOFs in the results for {missing}")

    # 1. frequencies
    freq_rows = _frequency_rows(model, freqs, cf)
    ratio = _total_ratio(model, freqs, cf)

    # 2. peaks
    labels = label_set(cf, preferred=list(freqs))
    label_map = {n: f for n, f, _ in labels}
    try:  # natural frequencies at the static operating point, to mark resonances
        modes = [float(f) for f in model.modes().frequency_hz if f > 0]
    except Exception as exc:  # noqa: BLE001 - a report without them is still a report
        modes = []
        notes.append(f"natural frequencies not available ({type(exc).__name__}: {exc})")
    peak_rows = []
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
            peak_rows.append({"channel": f"{b}.{'r_b*theta' if d == 'theta' else d}", "body": b, "dof": d,
                              "unit": "m" + (" (r_b*theta)" if d == "theta" else ""), "peaks": rows})

    # 3. findings
    findings = []
    if bodies:
        findings.append(check_torsion_dominates(sig, bodies))
        if fnd.get("planet"):
            findings.append(check_stage_order(sig, stages, fnd["planet"]))
        if "low_speed" in stages:
            findings.append(check_low_band(sig, stages["low_speed"], float(fnd.get("low_speed_band_hz", 200.0))))
    vc_names = list(fnd.get("vc_frequencies") or [])
    if vc_names:
        absent = [n for n in vc_names if n not in cf]
        if absent:
            raise ValueError(f"report: findings.vc_frequencies names unknown frequencies {absent}")
        findings.append(check_vc_presence(sig, {n: cf[n] for n in vc_names}, list(fnd.get("vc_bodies") or [])))

    window = {"t_start": sig.t0, "t_end": sig.t1, "skip": skip, "skip_source": skip_source, "dt": sig.dt,
              "df": sig.df, "n_samples": sig.n, "status": status, "max_peaks": max_peaks,
              "highpass_hz": HIGHPASS_HZ, "highpass": f"zero-phase Butterworth order {HIGHPASS_ORDER}",
              "spectrum": "Hann, one-sided amplitude, linear detrend"}
    return Report(model=model.name, source=str(ref.get("source", "")), window=window, frequencies=freq_rows,
                  total_ratio=ratio, labels=[{"name": n, "hz": f, "also": also} for n, f, also in labels],
                  peaks=peak_rows, findings=findings, notes=notes)


def main_report(path, results_path=None, t_end=None) -> str:
    """The report's text for a model file: from saved results (.npz), or from a run with the
    model's run defaults (spec.run: t_end, dt, output_dt; t_end overridable, s or '2 s')."""
    from .. import load
    from ..results import Results
    model = load(path)
    if results_path is not None:
        results = Results.load(results_path)
    else:
        run = dict(getattr(model.spec, "run", None) or {})
        if t_end is not None:
            from ..input.units import to_si
            run["t_end"] = to_si(t_end, "time")
        if not run.get("t_end"):
            raise ValueError(f"report: {path}: no t_end (give one, or set run.t_end in the model)")
        dt = run.get("dt") or 1e-5
        results = model.simulate(run["t_end"], dt=dt, output_dt=run.get("output_dt") or dt)
    return build_report(model, results).to_text()


# --------------------------------------------------------------------------------------------

def _wrap(text, first, rest, width=110):
    return textwrap.fill(text, width=width, initial_indent=first, subsequent_indent=rest,
                         break_on_hyphens=False, break_long_words=False)


def _indent(text, n=3):
    return "\n".join(" " * n + line for line in text.splitlines())


def _short(names, k=3):
    if len(names) <= k:
        return ", ".join(names)
    return ", ".join(names[:k]) + f" (+{len(names) - k} more)"


def _jsonable(x):
    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, (int, np.integer)):
        return int(x)
    if isinstance(x, (float, np.floating)):
        x = float(x)
        return x if math.isfinite(x) else None
    if isinstance(x, np.ndarray):
        return _jsonable(x.tolist())
    return x
