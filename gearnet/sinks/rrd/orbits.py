"""Orbits of the gear centres, x-y in the body's axes [um], y flipped for the y-down 2D view:

    orbits/<g>/<body>/startup   LineStrips2D of the skipped start-up (static, grey)
    orbits/<g>/<body>/path      LineStrips2D of the steady part (static)
    orbits/<g>/<body>/now       Points2D moving on the "time" timeline

Computed from the whole signal, at close.
"""
from __future__ import annotations

import math

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from .style import GREY, KIND_COLORS, PALETTE, TIMELINE, UNIT_FACTORS

MAX_ORBIT_POINTS = 20_000


def log_orbits(rec, ctx):
    """[(origin, view name, visual bounds)]"""
    out = []
    stride = max(1, math.ceil(ctx.n / MAX_ORBIT_POINTS))
    for body in ctx.spectrum_targets():
        cols = ctx.xy_columns(body)
        if cols is None:
            continue
        b = ctx.body(body)
        group, short = ctx.place(body)
        base = ctx.path("orbits", group, short)
        xy = np.column_stack([ctx.r.q[:, cols[0]], -ctx.r.q[:, cols[1]]]) * UNIT_FACTORS["um"]  # y-down
        color = KIND_COLORS.get(b.kind, PALETTE[0])
        if ctx.i0 > 0:
            rec.log(f"{base}/startup", rr.LineStrips2D([xy[:ctx.i0 + 1:stride]], colors=[GREY],
                                                       radii=rr.Radius.ui_points(0.75), draw_order=5.0),
                    static=True)
        rec.log(f"{base}/path", rr.LineStrips2D([xy[ctx.i0::stride]], colors=[color],
                                                radii=rr.Radius.ui_points(1.0), draw_order=10.0), static=True)
        rec.log(f"{base}/now", rr.Points2D.from_fields(radii=rr.Radius.ui_points(5.0), colors=[(255, 255, 255)],
                                                       draw_order=20.0), static=True)
        idx = np.arange(0, ctx.n, stride)
        rec.send_columns(f"{base}/now", indexes=[rr.TimeColumn(TIMELINE, duration=ctx.times[idx])],
                         columns=rr.Points2D.columns(positions=xy[idx]))
        axes = " (x radial, y tangential)" if b.kind == "Planet" else ""
        where = f", {b.frame} frame" if b.frame else ""
        finite = xy[np.all(np.isfinite(xy), axis=1)]
        bounds = None
        if len(finite):
            lo, hi = finite.min(axis=0), finite.max(axis=0)
            pad = 0.08 * max(float(np.max(hi - lo)), 1e-9)
            bounds = rrb.VisualBounds2D(x_range=[lo[0] - pad, hi[0] + pad], y_range=[lo[1] - pad, hi[1] + pad])
        out.append((base, f"{body} orbit [um]{axes}{where}", bounds))
    return out
