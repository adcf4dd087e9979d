"""The report as plain text."""
from __future__ import annotations

import textwrap

from ..analysis.peak_labels import UNEXPLAINED, UNRESOLVED, LabelCandidates, format_hz
from .findings import UM
from .peaks import UNRESOLVED_BINS
from .text import table


def render_text(report) -> str:
    """Report.to_text: frequencies, peaks, findings and notes."""
    w = report.window
    out = [f"gearnet report: {report.model}",
           f"reference: {report.source}",
           f"window: {w['t_start']:.4g} - {w['t_end']:.4g} s (start-up {w['skip']:.4g} s skipped, "
           f"{w['skip_source']}), output dt {w['dt'] * 1e3:.4g} ms, spectrum bin {w['df']:.4g} Hz",
           f"status of the run: {w['status']}", ""]

    out.append("1. Characteristic frequencies (paper: Ren et al. 2015; gearnet: from the model's kinematics "
               "and bearing data)")
    rows, foot = [], []
    for r in report.frequencies:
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
    tr = report.total_ratio
    if tr:
        txt = (f"total ratio f_{tr['output']} / f_{tr['input']} = {tr['output_hz']:.4g} / {tr['input_hz']:.4g} Hz "
               f"= {tr['ratio']:.2f} (speed-increasing; f_in / f_out = {1 / tr['ratio']:.5f})")
        if tr["paper_ratio"]:
            txt += f"; the paper's {tr['paper_from'][1]} / {tr['paper_from'][0]} gives {tr['paper_ratio']:.2f}"
        out.append(_wrap(txt, "", "  "))
    out.append("")

    df = w.get("peak_df") or w["df"]
    out.append(_wrap(f"2. Largest spectral peaks, {w['max_peaks']} per DOF (amplitudes in um; theta as r_b*theta, "
                     f"the displacement at the base circle, comparable with x, y, z; "
                     f"{w.get('peak_spectrum') or 'Hann, linear detrend'}; the same spectrum, peaks and labels "
                     f"as the recording's)", "", "   "))
    out.append(_wrap(f"labels: {LabelCandidates({}).rules(df)}. Candidate sets: "
                     + "; ".join(report.candidate_sets) + ".", "   ", "   "))
    out.append(_indent(table(["label f_<name>", "Hz", "same frequency as"],
                              [[l["name"], f"{l['hz']:.4f}", _short(l["also"], 2)] for l in report.labels], "lrl")))
    if report.natural:
        out.append(_wrap("natural frequencies (Hz; linearised at the static point; mode number as in gearnet "
                         "modes): " + ", ".join(f"{n['name'].split(' (')[0].removeprefix('mode ')}: {n['hz']:.2f}"
                                                for n in report.natural), "   ", "   "))
    rows = []
    for ch in report.peaks:
        res = ch.get("df") or df
        for i, p in enumerate(ch["peaks"]):
            label = p["label"] or (f"(below {UNRESOLVED_BINS} bins: {UNRESOLVED})" if p.get("unresolved")
                                   else UNEXPLAINED)
            if p["label"] and p.get("alternatives"):
                label += f" (or {', '.join(p['alternatives'])})"
            rows.append([ch["channel"] if i == 0 else "", format_hz(p["frequency_hz"], res),
                         f"{p['amplitude_m'] * UM:.3g}", label])
        if not ch["peaks"]:
            rows.append([ch["channel"], "-", "-", "no peaks"])
    out.append(_indent(table(["DOF", "f (Hz)", "amp (um)", "label"], rows, "lrrl")))
    out.append("")

    out.append("3. The paper's findings")
    for i, f in enumerate(report.findings):
        out.append(f"{'abcdefgh'[i]}. {f.claim}: {f.verdict.upper()}")
        out.append(_wrap(f"metric: {f.metric}", "   ", "           "))
        if f.rows:
            out.append(_indent(table(f.headers, f.rows)))
        out.append(_wrap(f"-> {f.verdict}: {f.summary}", "   ", "      "))
        out.append("")
    if report.notes:
        out.append("notes:")
        out += [_wrap(n, "- ", "  ") for n in report.notes]
    return "\n".join(out).rstrip() + "\n"


def _wrap(text, first, rest, width=110):
    return textwrap.fill(text, width=width, initial_indent=first, subsequent_indent=rest,
                         break_on_hyphens=False, break_long_words=False)


def _indent(text, n=3):
    return "\n".join(" " * n + line for line in text.splitlines())


def _short(names, k=3):
    if len(names) <= k:
        return ", ".join(names)
    return ", ".join(names[:k]) + f" (+{len(names) - k} more)"
