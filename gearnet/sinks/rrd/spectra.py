"""Amplitude spectra of the steady part of the run, on a Hz abscissa, with labelled peak tables:

    spectra/<g>/<body>/<x|y|theta>        BarChart [um] / [urad] (static)
    spectra/<g>/<body>/peaks              TextDocument: the peak tables (Markdown)
    spectra/shaft_torques/<shaft>/torque  BarChart of the shaft torque [kN m], with .../peaks

Computed from the whole signal, at close.
"""
from __future__ import annotations

import numpy as np
import rerun as rr

from ...analysis.spectrum import amplitude_spectrum, find_peaks, label_peaks, peak_table_markdown
from .style import DOF_COLORS, PALETTE, UNIT_FACTORS, markdown, part

MAX_PEAKS = 12
SPECTRUM_DOFS = ("x", "y", "theta")


def spectrum(ctx, x):
    """(freq, amp, peaks) of the steady part of x, or an error string."""
    if not ctx.uniform:
        return "the output times are not uniformly spaced"
    try:
        f, a = amplitude_spectrum(np.asarray(x, dtype=float)[ctx.i0:], ctx.dt, skip=0.0, detrend="linear")
        try:
            peaks = find_peaks(f, a, max_peaks=MAX_PEAKS)
        except ValueError:
            peaks = []
        peaks = label_peaks(peaks, ctx.characteristic, resolution_hz=float(f[1] - f[0]))
        return f, a, peaks
    except ValueError as e:
        return str(e)


def log_spectrum_block(rec, ctx, base, title, signals):
    """signals: [(leaf, label, unit, values)] -> one BarChart per signal and one peak document."""
    doc = [f"## {title}", "",
           f"Amplitude spectra (Hann window, linear detrend) of t >= {ctx.t[ctx.i0]:.6g} s "
           f"(the first {ctx.skip:.6g} s skipped{ctx.skip_note}), {ctx.n - ctx.i0} samples"
           + (f", resolution {1.0 / ((ctx.n - ctx.i0) * ctx.dt):.4g} Hz." if ctx.dt > 0 else "."),
           "Labels: combinations of the model's shaft and mesh frequencies (`f_<body>.shaft`, "
           "`f_<mesh>.mesh`).", ""]
    charts = []
    for leaf, label, unit, values in signals:
        res = spectrum(ctx, values)
        doc.append(f"### {label} [{unit}]")
        if isinstance(res, str):
            doc += ["", f"No spectrum: {res}", ""]
            continue
        f, a, peaks = res
        path = f"{base}/{part(leaf)}"
        rec.log(path, rr.BarChart(a, abscissa=f, widths=[float(f[1] - f[0])],
                                  color=DOF_COLORS.get(leaf, PALETTE[0])), static=True)
        charts.append((path, f"{label} spectrum [{unit}] vs Hz"))
        doc += ["", peak_table_markdown(peaks) if peaks else "No peaks.", ""]
    doc_entity = f"{base}/peaks"
    rec.log(doc_entity, markdown("\n".join(doc)), static=True)
    return charts, (doc_entity, f"{title} peaks")


def log_spectra(rec, ctx):
    """[(tab name, charts [(entity, view name)], docs [(entity, view name)])]"""
    out = []
    q = ctx.r.q
    for body in ctx.spectrum_targets():
        group, short = ctx.place(body)
        signals = []
        for dof, j in ctx.body_dofs.get(body, []):
            if dof in SPECTRUM_DOFS:
                unit = "urad" if dof == "theta" else "um"
                signals.append((dof, ctx.r.dof_names[j], unit, q[:, j] * UNIT_FACTORS[unit]))
        if signals:
            charts, doc = log_spectrum_block(rec, ctx, ctx.path("spectra", group, short), body, signals)
            out.append((body, charts, [doc]))
    shafts = []
    for name, f in ctx.r.support_force.items():
        con = ctx.info.connector(name)
        if con is not None and con.schematic == "link" and list(ctx.r.support_dofs.get(name, ["theta"])) == ["theta"]:
            shafts.append((name, f))
    if shafts:
        charts, docs = [], []
        for name, f in shafts:
            c, d = log_spectrum_block(rec, ctx, ctx.path("spectra", "shaft_torques", name), f"{name} torque",
                                      [("torque", f"{name} torque", "kN m",
                                        np.asarray(f, dtype=float).reshape(ctx.n) * UNIT_FACTORS["kN m"])])
            charts += c
            docs.append(d)
        out.append(("shaft torques", charts, docs))
    return out
