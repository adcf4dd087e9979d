"""Orbits of the gear centres: the x-y vibration about the mean motion (gearnet.analysis.vibration,
above 5 Hz) in the body's axes [um], y flipped for the y-down 2D view, with a scale bar:

    orbits/<g>/<body>/startup   LineStrips2D of the skipped start-up (static, grey)
    orbits/<g>/<body>/path      LineStrips2D of the analysed window (static)
    orbits/<g>/<body>/now       Points2D moving on the "time" timeline
    orbits/<g>/<body>/scale     the scale bar (static): a labelled line of 1, 2 or 5 x 10^k um

2D views draw no axes: the bar's length, also in the view name, gives the scale. Computed from
the whole signal, at close.
"""
from __future__ import annotations

import math

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from ...analysis.vibration import VIBRATION_CUTOFF_HZ
from .dofs import split_columns
from .schematic import nice_floor
from .style import GREY, KIND_COLORS, PALETTE, TIMELINE, UNIT_FACTORS

MAX_ORBIT_POINTS = 20_000
SCALE_SHARE = 0.25  # the scale bar: about this share of the orbit's width


def log_orbits(rec, ctx):
    """[(origin, view name, visual bounds)]"""
    out = []
    stride = max(1, math.ceil(ctx.n / MAX_ORBIT_POINTS))
    split = split_columns(ctx)
    for body in ctx.spectrum_targets():
        cols = ctx.xy_columns(body)
        if cols is None:
            continue
        b = ctx.body(body)
        group, short = ctx.place(body)
        base = ctx.path("orbits", group, short)
        xy = np.column_stack([split[cols[0]][1], -split[cols[1]][1]]) * UNIT_FACTORS["um"]  # y-down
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
        axes = ", x radial, y tangential" if b.kind == "Planet" else ""
        where = f", {b.frame} frame" if b.frame else ""
        bounds, bar = _bounds_and_scale(xy[ctx.i0:])
        if bar is not None:
            (x0, y0), length = bar
            rec.log(f"{base}/scale", rr.LineStrips2D([[(x0, y0), (x0 + length, y0)]], colors=[(230, 230, 230)],
                                                     radii=rr.Radius.ui_points(1.5), labels=[f"{length:g} um"],
                                                     show_labels=True, draw_order=30.0), static=True)
        scale = f", bar = {bar[1]:g} um" if bar is not None else ""
        out.append((base, f"{body} orbit [um]{scale}: vibration > {VIBRATION_CUTOFF_HZ:g} Hz{axes}{where}", bounds))
    return out


def _bounds_and_scale(xy):
    """(VisualBounds2D around the analysed orbit with room for the bar below it, ((x, y) of the
    bar's left end, its length in um)), or (None, None) without finite samples."""
    finite = xy[np.all(np.isfinite(xy), axis=1)]
    if not len(finite):
        return None, None
    lo, hi = finite.min(axis=0), finite.max(axis=0)
    size = max(float(np.max(hi - lo)), 1e-9)
    length = nice_floor(SCALE_SHARE * size)
    pad = 0.08 * size
    y_bar = hi[1] + 2 * pad  # below the orbit (y-down)
    bounds = rrb.VisualBounds2D(x_range=[lo[0] - pad, hi[0] + pad], y_range=[lo[1] - pad, y_bar + 2 * pad])
    return bounds, ((float(lo[0]), float(y_bar)), float(length))
