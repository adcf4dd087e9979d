"""Characteristic frequencies against the paper's: the rows, the total ratio and the label set
(gearnet.analysis.peak_labels.label_set, the one the recording labels with too)."""
from __future__ import annotations

import math

from ..analysis.peak_labels import label_set  # noqa: F401 - part of gearnet.report

INCONSISTENT = 0.05  # a paper's value off its own z * f by more than this is flagged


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
                                      f"{60 * need:.4g} rpm (docs/model.md section 5); gearnet keeps the kinematics")
                else:
                    row["note"] = f"paper's z*f {implied:.4g} Hz"
                break
        if not row["note"] and row["diff_pct"] is not None and abs(row["diff_pct"]) > 1:
            row["note"] = f"differs by {row['diff_pct']:+.1f} %"
    return rows


def _total_ratio(model, reference, cf):
    """Fastest body's speed over the input body's, with the paper's ratio from its shaft
    frequencies where the reference has both; None without an input speed."""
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

