"""A run as a Rerun recording (.rrd) with an arranged layout (blueprint).

    from gearnet.sinks.rerun_sink import write_recording
    write_recording(model, results, "run.rrd")        # then: rerun run.rrd

Entity layout (<g> is a body's planetary stage or "shafts" for the bodies of no stage; a body's
short name drops its "<stage>." prefix; all time data on the duration timeline "time"):

    info                                  TextDocument: run summary (static)
    dofs/<g>/<body>                       Scalars, one series per DOF of the body, named
                                          "<dof name> [um]" (x, y, z) or "[urad]"/"[mrad]" (theta)
    meshes/force/<stage|parallel>/<mesh>  Scalars: mesh force [kN]
    meshes/dte/<stage|parallel>/<mesh>    Scalars: dynamic transmission error [um]
    supports/<stage|shafts|bearings>/<c>  Scalars: support forces [kN] (torques [kN m])
    channels/<name>                       Scalars: results.channels (SI units)
    spectra/<g>/<body>/<x|y|theta>        BarChart on a Hz abscissa (static), [um] / [urad]
    spectra/<g>/<body>/peaks              TextDocument: labelled peak tables (Markdown)
    spectra/shaft_torques/<shaft>/torque  BarChart of the shaft torque [kN m], with .../peaks
    orbits/<g>/<body>/{startup,path,now}  LineStrips2D x-y paths [um] (static), moving Points2D
    schematic/<g>/<body>[/mark]           pitch circles at Transform3D-animated centres
    schematic/links                       shafts between bodies drawn apart (static)
    graph                                 GraphNodes + GraphEdges of bodies and connectors

2D views are y-down: every 2D entity is logged with y negated. Rerun draws no axis units, so
units are in series, view and document names.
"""
from __future__ import annotations

import math
import os
import uuid
from pathlib import Path

import networkx as nx
import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from ..components.bodies import Carrier, Gear
from ..components.mesh import Mesh

from ..analysis.spectrum import amplitude_spectrum, find_peaks, label_peaks, peak_table_markdown

APPLICATION_ID = "gearnet"
TIMELINE = "time"
UNIT_FACTORS = {"um": 1e6, "urad": 1e6, "mrad": 1e3, "kN": 1e-3, "kN m": 1e-3}
MRAD_ABOVE = 1e-3  # rad: a body whose |theta| reaches this shows theta in mrad, else urad
SCHEMATIC_FRAMES = 200
SCHEMATIC_FRACTION = 0.2  # largest scaled vibration / smallest pitch radius
MAX_ORBIT_POINTS = 20_000
MAX_PEAKS = 12
SPECTRUM_DOFS = ("x", "y", "theta")
GRAPH_SCALE = 450.0

DOF_COLORS = {"x": (228, 87, 61), "y": (62, 160, 85), "z": (66, 118, 220), "theta": (166, 92, 204)}
PALETTE = [(31, 119, 180), (255, 127, 14), (44, 160, 44), (214, 39, 40), (148, 103, 189),
           (140, 86, 75), (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207)]
KIND_COLORS = {"Sun": (240, 150, 30), "Planet": (50, 130, 210), "Ring": (150, 150, 150),
               "Carrier": (185, 175, 140), "Gear": (60, 170, 90), "Inertia": (200, 80, 160),
               "Ground": (60, 60, 60), "Mesh": (220, 60, 60), "Bearing": (120, 120, 220),
               "Shaft": (200, 160, 40)}


# --------------------------------------------------------------------------------------------
# public
# --------------------------------------------------------------------------------------------

def write_recording(model, results, path, spectra_skip=None, schematic_scale=None) -> Path:
    """Write `results` of `model` as a Rerun recording to `path` (.rrd) and return the path.

    spectra_skip: start-up seconds left out of spectra, orbit steady paths and the schematic's
    mean positions (default: the first 10 % of the run). schematic_scale: magnification of the
    vibration in the schematic (default: the largest vibration drawn at a fifth of the smallest
    pitch radius, rounded down to 1, 2 or 5 x 10^k).

    Written atomically: into a temporary file in the same folder, renamed once the stream is
    flushed and closed; on any exception (KeyboardInterrupt included) the temporary file is
    removed and `path` is left as it was.
    """
    path = Path(path)
    ctx = _Context(model, results, spectra_skip)
    tmp = path.with_name(f".{path.name}.{uuid.uuid4().hex[:12]}.tmp")
    rec = rr.RecordingStream(APPLICATION_ID, recording_id=f"{model.name}-{uuid.uuid4()}")
    try:
        rec.save(tmp)
        rec.send_recording_name(model.name)
        sections = {
            "dofs": _log_dofs(rec, ctx),
            "meshes": _log_meshes(rec, ctx),
            "supports": _log_supports(rec, ctx),
            "channels": _log_channels(rec, ctx),
            "spectra": _log_spectra(rec, ctx),
            "orbits": _log_orbits(rec, ctx),
            "schematic": _log_schematic(rec, ctx, schematic_scale),
        }
        _log_graph(rec, ctx)
        _log_info(rec, ctx, sections["schematic"])
        rec.send_blueprint(_blueprint(ctx, sections))
        rec.flush()
        rec.disconnect()
        os.replace(tmp, path)
    except BaseException:
        try:
            rec.disconnect()
        finally:
            tmp.unlink(missing_ok=True)
        raise
    return path


def unit_factor(name: str) -> float:
    """Display factor of a series named "... [unit]" (value shown = SI value * factor)."""
    unit = name.rsplit("[", 1)[1].rstrip("]") if "[" in name else ""
    return UNIT_FACTORS.get(unit, 1.0)


# --------------------------------------------------------------------------------------------
# context: names, groups, time
# --------------------------------------------------------------------------------------------

def _part(s) -> str:
    return rr.escape_entity_path_part(str(s))


class _Context:
    def __init__(self, model, results, skip):
        self.model, self.r, self.spec = model, results, model.spec
        t = np.asarray(results.time, dtype=float)
        if t.ndim != 1 or t.size < 1 or results.q.shape[0] != t.size:
            raise ValueError("write_recording: results.time and results.q do not match")
        self.t = t
        self.n = t.size
        self.times = np.rint(t * 1e9).astype(np.int64).astype("timedelta64[ns]")  # exact ns stamps
        duration = float(t[-1] - t[0])
        self.skip = 0.1 * duration if skip is None else float(skip)
        if not (self.skip >= 0 and math.isfinite(self.skip)):
            raise ValueError(f"write_recording: spectra_skip must be >= 0 s, got {skip!r}")
        step = np.diff(t)
        self.dt = duration / (self.n - 1) if self.n > 1 else 0.0
        self.uniform = self.n > 1 and self.dt > 0 and np.allclose(step, self.dt, rtol=1e-6, atol=0.0)
        self.i0 = int(np.searchsorted(t - t[0], self.skip - 1e-6 * max(self.dt, 1e-300)))
        self.skip_note = ""
        if self.i0 >= self.n:  # e.g. a run that stopped early: keep everything, and say so
            self.skip_note = f" (spectra_skip {self.skip:g} s is not shorter than the run: nothing skipped)"
            self.i0, self.skip = 0, 0.0
        self.body_dofs = {}  # body -> [(dof, column)] in results order
        for j, name in enumerate(results.dof_names):
            body, dof = name.rsplit(".", 1)
            self.body_dofs.setdefault(body, []).append((dof, j))
        self.characteristic = {k: v for k, v in model.characteristic_frequencies().items()
                               if abs(v) > 1e-9}

    def time_index(self):
        return [rr.TimeColumn(TIMELINE, duration=self.times)]

    def place(self, body):
        """(group, short name) of a body: its stage, else "shafts"."""
        b = self.spec.bodies.get(body)
        stage = getattr(b, "stage", None)
        if stage:
            short = body[len(stage) + 1:] if body.startswith(stage + ".") else body
            return stage, short
        return "shafts", body

    def connector_place(self, name, fallback):
        con = self.spec.connectors.get(name)
        stage = None
        for port in getattr(con, "ports", ()):
            b = self.spec.bodies.get(port)
            if getattr(b, "stage", None):
                stage = b.stage
                break
        if stage and type(con).__name__ != "Shaft":
            short = name[len(stage) + 1:] if name.startswith(stage + ".") else name
            return stage, short
        return fallback(con), name

    def series(self, body):
        """[(dof, column, unit, factor)] for the body's DOFs."""
        out = []
        for dof, j in self.body_dofs.get(body, []):
            if dof == "theta":
                unit = "mrad" if _absmax(self.r.q[:, j]) >= MRAD_ABOVE else "urad"
            else:
                unit = "um"
            out.append((dof, j, unit, UNIT_FACTORS[unit]))
        return out

    def path(self, *parts):
        return "/".join(_part(p) for p in parts)


def _absmax(x) -> float:
    x = np.abs(np.asarray(x, dtype=float))
    x = x[np.isfinite(x)]
    return float(x.max()) if x.size else 0.0


def _send_scalars(rec, ctx, entity, data, names, colors):
    data = np.ascontiguousarray(data, dtype=np.float64)
    rec.log(entity, rr.SeriesLines(names=names, colors=colors, aggregation_policy="MinMax"), static=True)
    rec.send_columns(entity, indexes=ctx.time_index(), columns=rr.Scalars.columns(scalars=data))


# --------------------------------------------------------------------------------------------
# time series
# --------------------------------------------------------------------------------------------

def _log_dofs(rec, ctx):
    """{group: [(entity, body)]}"""
    groups = {}
    for body in ctx.body_dofs:
        group, short = ctx.place(body)
        entity = ctx.path("dofs", group, short)
        series = ctx.series(body)
        data = ctx.r.q[:, [j for _, j, _, _ in series]] * np.array([f for *_, f in series])
        names = [f"{ctx.r.dof_names[j]} [{unit}]" for _, j, unit, _ in series]
        _send_scalars(rec, ctx, entity, data, names, [DOF_COLORS.get(d, PALETTE[0]) for d, *_ in series])
        groups.setdefault(group, []).append((entity, body))
    return groups


def _log_meshes(rec, ctx):
    """{group: [mesh]} with entities meshes/force/<group>/<short> and meshes/dte/..."""
    r = ctx.r
    groups = {}
    if r.mesh_force is None or not r.mesh_names:
        return groups
    for k, name in enumerate(r.mesh_names):
        con = ctx.spec.connectors.get(name)
        stage = getattr(ctx.spec.bodies.get(getattr(con, "gear_i", None)), "stage", None)
        group = stage or "parallel"
        short = name[len(stage) + 1:] if stage and name.startswith(stage + ".") else name
        color = [PALETTE[k % len(PALETTE)]]
        _send_scalars(rec, ctx, ctx.path("meshes", "force", group, short),
                      r.mesh_force[:, k] * UNIT_FACTORS["kN"], [f"{name} force [kN]"], color)
        if r.mesh_dte is not None:
            _send_scalars(rec, ctx, ctx.path("meshes", "dte", group, short),
                          r.mesh_dte[:, k] * UNIT_FACTORS["um"], [f"{name} DTE [um]"], color)
        groups.setdefault(group, []).append(name)
    return groups


def _shade(color, i):
    """The i-th shade of a colour: itself, lighter, darker, much lighter, ..."""
    mix = (0.0, 0.45, -0.4, 0.7)[i % 4]
    target = 255.0 if mix > 0 else 0.0
    return tuple(int(round(c + abs(mix) * (target - c))) for c in color)


def _support_kind(con):
    return "shafts" if type(con).__name__ == "Shaft" else "bearings"


def _log_supports(rec, ctx):
    """{group: [connector]}"""
    groups = {}
    for name, force in ctx.r.support_force.items():
        force = np.asarray(force, dtype=float).reshape(ctx.n, -1)
        group, short = ctx.connector_place(name, _support_kind)
        dofs = list(ctx.r.support_dofs.get(name, [f"{i}" for i in range(force.shape[1])]))
        if _support_kind(ctx.spec.connectors.get(name)) == "shafts" and dofs == ["theta"]:
            names = [f"{name} torque [kN m]"]
        else:
            names = [f"{name}.T [kN m]" if d == "theta" else f"{name}.F{d} [kN]" for d in dofs]
        factors = np.array([unit_factor(n) for n in names])
        base = PALETTE[sum(len(v) for v in groups.values()) % len(PALETTE)]  # one hue per connector
        _send_scalars(rec, ctx, ctx.path("supports", group, short), force * factors, names,
                      [_shade(base, i) for i in range(len(dofs))])
        groups.setdefault(group, []).append(name)
    return groups


def _log_channels(rec, ctx):
    """[(entity, name)]"""
    out = []
    for k, (name, values) in enumerate(ctx.r.channels.items()):
        entity = ctx.path("channels", name)
        _send_scalars(rec, ctx, entity, np.asarray(values, dtype=float).reshape(ctx.n),
                      [f"{name} [SI]"], [PALETTE[k % len(PALETTE)]])
        out.append((entity, name))
    return out


# --------------------------------------------------------------------------------------------
# spectra
# --------------------------------------------------------------------------------------------

def _spectrum_targets(ctx):
    """Sun, planets and external gears, in spec order."""
    return [n for n, b in ctx.spec.bodies.items() if isinstance(b, Gear) and not b.internal]


def _spectrum(ctx, x):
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


def _log_spectrum_block(rec, ctx, base, title, signals):
    """signals: [(leaf, label, unit, values)] -> one BarChart per signal and one peak document."""
    doc = [f"## {title}", "",
           f"Amplitude spectra (Hann window, linear detrend) of t >= {ctx.t[ctx.i0]:.6g} s "
           f"(the first {ctx.skip:.6g} s skipped{ctx.skip_note}), {ctx.n - ctx.i0} samples"
           + (f", resolution {1.0 / ((ctx.n - ctx.i0) * ctx.dt):.4g} Hz." if ctx.dt > 0 else "."),
           "Labels: combinations of the model's shaft and mesh frequencies (`f_<body>.shaft`, "
           "`f_<mesh>.mesh`).", ""]
    charts = []
    for leaf, label, unit, values in signals:
        res = _spectrum(ctx, values)
        doc.append(f"### {label} [{unit}]")
        if isinstance(res, str):
            doc += ["", f"No spectrum: {res}", ""]
            continue
        f, a, peaks = res
        entity = f"{base}/{_part(leaf)}"
        rec.log(entity, rr.BarChart(a, abscissa=f, widths=[float(f[1] - f[0])],
                                    color=DOF_COLORS.get(leaf, PALETTE[0])), static=True)
        charts.append((entity, f"{label} spectrum [{unit}] vs Hz"))
        doc += ["", peak_table_markdown(peaks) if peaks else "No peaks.", ""]
    doc_entity = f"{base}/peaks"
    rec.log(doc_entity, rr.TextDocument("\n".join(doc), media_type=rr.MediaType.MARKDOWN), static=True)
    return charts, (doc_entity, f"{title} peaks")


def _log_spectra(rec, ctx):
    """[(tab name, charts [(entity, view name)], docs [(entity, view name)])]"""
    out = []
    q = ctx.r.q
    for body in _spectrum_targets(ctx):
        group, short = ctx.place(body)
        signals = []
        for dof, j in ctx.body_dofs.get(body, []):
            if dof in SPECTRUM_DOFS:
                unit = "urad" if dof == "theta" else "um"
                signals.append((dof, ctx.r.dof_names[j], unit, q[:, j] * UNIT_FACTORS[unit]))
        if signals:
            charts, doc = _log_spectrum_block(rec, ctx, ctx.path("spectra", group, short), body, signals)
            out.append((body, charts, [doc]))
    shafts = [(name, f) for name, f in ctx.r.support_force.items()
              if type(ctx.spec.connectors.get(name)).__name__ == "Shaft"
              and list(ctx.r.support_dofs.get(name, ["theta"])) == ["theta"]]
    if shafts:
        charts, docs = [], []
        for name, f in shafts:
            c, d = _log_spectrum_block(rec, ctx, ctx.path("spectra", "shaft_torques", name), f"{name} torque",
                                       [("torque", f"{name} torque", "kN m",
                                         np.asarray(f, dtype=float).reshape(ctx.n) * UNIT_FACTORS["kN m"])])
            charts += c
            docs.append(d)
        out.append(("shaft torques", charts, docs))
    return out


# --------------------------------------------------------------------------------------------
# orbits
# --------------------------------------------------------------------------------------------

def _xy_columns(ctx, body):
    d = dict(ctx.body_dofs.get(body, []))
    return (d["x"], d["y"]) if "x" in d and "y" in d else None


def _log_orbits(rec, ctx):
    """[(origin, view name, visual bounds)]"""
    out = []
    stride = max(1, math.ceil(ctx.n / MAX_ORBIT_POINTS))
    for body in _spectrum_targets(ctx):
        cols = _xy_columns(ctx, body)
        if cols is None:
            continue
        group, short = ctx.place(body)
        base = ctx.path("orbits", group, short)
        xy = np.column_stack([ctx.r.q[:, cols[0]], -ctx.r.q[:, cols[1]]]) * UNIT_FACTORS["um"]  # y-down
        color = KIND_COLORS.get(ctx.spec.bodies[body].kind, PALETTE[0])
        if ctx.i0 > 0:
            rec.log(f"{base}/startup", rr.LineStrips2D([xy[:ctx.i0 + 1:stride]], colors=[(150, 150, 150)],
                                                       radii=rr.Radius.ui_points(0.75), draw_order=5.0),
                    static=True)
        rec.log(f"{base}/path", rr.LineStrips2D([xy[ctx.i0::stride]], colors=[color],
                                                radii=rr.Radius.ui_points(1.0), draw_order=10.0), static=True)
        rec.log(f"{base}/now", rr.Points2D.from_fields(radii=rr.Radius.ui_points(5.0), colors=[(255, 255, 255)],
                                                       draw_order=20.0), static=True)
        idx = np.arange(0, ctx.n, stride)
        rec.send_columns(f"{base}/now", indexes=[rr.TimeColumn(TIMELINE, duration=ctx.times[idx])],
                         columns=rr.Points2D.columns(positions=xy[idx]))
        frame = ctx.spec.bodies[body].frame
        axes = " (x radial, y tangential)" if ctx.spec.bodies[body].kind == "Planet" else ""
        where = f", {frame} frame" if frame else ""
        finite = xy[np.all(np.isfinite(xy), axis=1)]
        bounds = None
        if len(finite):
            lo, hi = finite.min(axis=0), finite.max(axis=0)
            pad = 0.08 * max(float(np.max(hi - lo)), 1e-9)
            bounds = rrb.VisualBounds2D(x_range=[lo[0] - pad, hi[0] + pad], y_range=[lo[1] - pad, hi[1] + pad])
        out.append((base, f"{body} orbit [um]{axes}{where}", bounds))
    return out


# --------------------------------------------------------------------------------------------
# schematic
# --------------------------------------------------------------------------------------------

def _rot(a):
    return np.cos(a), np.sin(a)


def _nice_floor(x):
    if not (x > 0 and math.isfinite(x)):
        return 1.0
    e = math.floor(math.log10(x))
    for m in (5, 2, 1):
        if m * 10.0 ** e <= x * (1 + 1e-12):
            return m * 10.0 ** e
    return 10.0 ** e


def _circle(r, n=96):
    a = np.linspace(0.0, 2 * math.pi, n + 1)
    return np.column_stack([r * np.cos(a), r * np.sin(a)])


def _schematic_groups(ctx):
    """Groups drawn side by side: each planetary stage, then each set of fixed-axis gears joined
    by meshes (spec order)."""
    spec = ctx.spec
    order = {n: i for i, n in enumerate(spec.bodies)}
    groups, placed = [], set()
    for st in spec.stages.values():
        members = [m for m in (st.sun, st.ring, st.carrier, *st.planets) if m in spec.bodies]
        groups.append(members)
        placed.update(members)
    g = nx.Graph()
    g.add_nodes_from(n for n, b in spec.bodies.items() if isinstance(b, Gear) and n not in placed)
    for con in spec.connectors.values():
        if isinstance(con, Mesh) and con.carrier is None and con.gear_i in g and con.gear_j in g:
            g.add_edge(con.gear_i, con.gear_j)
    for comp in sorted(nx.connected_components(g), key=lambda c: min(order[n] for n in c)):
        groups.append(sorted(comp, key=order.get))
    return groups


def _log_schematic(rec, ctx, scale):
    """dict(origin, name, bounds, scale)"""
    spec, r, model = ctx.spec, ctx.r, ctx.model
    pos0 = {n: np.asarray(p, dtype=float) for n, p in model.body_positions().items()}
    groups = _schematic_groups(ctx)
    drawn = [n for grp in groups for n in grp]
    radius = {}
    for n in drawn:
        b = spec.bodies[n]
        if isinstance(b, Gear):
            radius[n] = float(b.pitch_radius)
        else:  # carrier: its planets' centre radius
            arms = [np.hypot(*(pos0[p] - pos0[n])) for p in drawn if spec.bodies[p].frame == n and p != n]
            radius[n] = max(arms, default=0.0)
    # side-by-side placement of the groups
    rmax = max(radius.values(), default=0.1) or 0.1
    gap = 0.15 * rmax
    centre, x_right = {}, None
    lo, hi = np.array([np.inf, np.inf]), np.array([-np.inf, -np.inf])
    for grp in groups:
        glo = np.min([pos0[n] - radius[n] for n in grp], axis=0)
        ghi = np.max([pos0[n] + radius[n] for n in grp], axis=0)
        dx = 0.0 if x_right is None else x_right + gap - glo[0]
        for n in grp:
            centre[n] = pos0[n] + np.array([dx, 0.0])
        x_right = ghi[0] + dx
        lo = np.minimum(lo, glo + [dx, 0.0])
        hi = np.maximum(hi, ghi + [dx, 0.0])

    # vibration about the mean (steady part) in each body's frame axes, m
    idx = np.unique(np.linspace(0, ctx.n - 1, min(ctx.n, SCHEMATIC_FRAMES)).round().astype(int))
    t = ctx.t
    vib = {}
    for n in drawn:
        cols = _xy_columns(ctx, n)
        if cols is None:
            vib[n] = np.zeros((ctx.n, 2))
            continue
        xy = r.q[:, list(cols)]
        steady = xy[ctx.i0:][np.all(np.isfinite(xy[ctx.i0:]), axis=1)]
        vib[n] = xy - (steady.mean(axis=0) if len(steady) else 0.0)
    if scale is None:
        peak = max((_absmax(np.hypot(v[:, 0], v[:, 1])) for v in vib.values()), default=0.0)
        r_min = min((radius[n] for n in drawn if isinstance(spec.bodies[n], Gear)), default=0.1)
        scale = _nice_floor(SCHEMATIC_FRACTION * r_min / peak) if peak > 0 and math.isfinite(peak) else 1.0
    scale = float(scale)

    tf = t[idx]
    frame_times = [rr.TimeColumn(TIMELINE, duration=ctx.times[idx])]
    speeds = model.speeds
    for k, n in enumerate(drawn):
        b = spec.bodies[n]
        group, short = ctx.place(n)
        entity = ctx.path("schematic", group, short)
        a = float(getattr(b, "axis_angle", 0.0) or 0.0)
        ca, sa = math.cos(a), math.sin(a)
        d = vib[n][idx] * scale
        d = np.column_stack([ca * d[:, 0] - sa * d[:, 1], sa * d[:, 0] + ca * d[:, 1]])  # frame axes
        if b.frame is not None and b.frame in centre:
            phi = speeds.get(b.frame, 0.0) * tf
            p = pos0[n] - pos0[b.frame] + d
            c, s = _rot(phi)
            xy = centre[b.frame] + np.column_stack([c * p[:, 0] - s * p[:, 1], s * p[:, 0] + c * p[:, 1]])
        else:
            phi = np.zeros_like(tf)
            xy = centre[n] + d
        translation = np.column_stack([xy[:, 0], -xy[:, 1], np.zeros(len(idx))])  # y-down
        color = KIND_COLORS.get(b.kind, PALETTE[k % len(PALETTE)])
        rad = radius[n]
        label = rr.Points2D([(0.0, 0.0)], labels=[n], colors=[color], radii=rr.Radius.ui_points(1.0),
                            show_labels=True, draw_order=20.0)
        if isinstance(b, Carrier):
            planets = [pos0[p] - pos0[n] for p in drawn
                       if spec.bodies[p].frame == n and p != n and spec.bodies[p].kind == "Planet"]
            arms = [[(0.0, 0.0), (float(q[0]), -float(q[1]))] for q in planets]
            rec.log(f"{entity}/mark", rr.LineStrips2D(arms or [[(0, 0), (rad, 0)]], colors=[color],
                                                      radii=rr.Radius.ui_points(2.0), draw_order=5.0),
                    static=True)
            # label in the gap between the first two planets, turning with the arms
            ang = sorted(math.atan2(q[1], q[0]) % (2 * math.pi) for q in planets) or [0.0]
            gap = (ang[0] + (ang[1] if len(ang) > 1 else ang[0] + 2 * math.pi)) / 2
            at = (0.8 * rad * math.cos(gap), -0.8 * rad * math.sin(gap))
            rec.log(f"{entity}/mark", rr.Points2D([at], labels=[n], colors=[color], radii=rr.Radius.ui_points(3.0),
                                                  show_labels=True, draw_order=20.0), static=True)
            angle = phi  # the arms follow the planets' nominal positions
        else:
            if b.internal:  # ring: label on its rim, below the centre
                label = rr.Points2D([(0.0, rad)], labels=[n], colors=[color], radii=rr.Radius.ui_points(1.0),
                                    show_labels=True, draw_order=20.0)
            rec.log(entity, rr.LineStrips2D([_circle(rad)], colors=[color], radii=rr.Radius.ui_points(1.5),
                                            draw_order=10.0), label, static=True)
            tick = [(0.0, 0.0), (0.85 * rad, 0.0)] if not b.internal else [(0.92 * rad, 0.0), (1.08 * rad, 0.0)]
            rec.log(f"{entity}/mark", rr.LineStrips2D([tick], colors=[color], radii=rr.Radius.ui_points(1.0),
                                                      draw_order=10.0), static=True)
            dth = dict(ctx.body_dofs.get(n, []))
            angle = speeds.get(n, 0.0) * tf + (r.q[idx, dth["theta"]] if "theta" in dth else 0.0)
        rec.send_columns(entity, indexes=frame_times, columns=rr.Transform3D.columns(translation=translation))
        half = -0.5 * np.asarray(angle, dtype=float)  # display rotation is -angle (y-down)
        quat = np.column_stack([np.zeros_like(half), np.zeros_like(half), np.sin(half), np.cos(half)])
        rec.send_columns(f"{entity}/mark", indexes=frame_times, columns=rr.Transform3D.columns(quaternion=quat))

    # shafts joining bodies that are drawn apart
    links, labels = [], []
    for name, con in spec.connectors.items():
        if type(con).__name__ != "Shaft":
            continue
        a, b = con.ports
        if a in centre and b in centre and np.hypot(*(centre[a] - centre[b])) > 1e-9:
            links.append([(centre[a][0], -centre[a][1]), (centre[b][0], -centre[b][1])])
            labels.append(name)
    if links:
        rec.log("schematic/links", rr.LineStrips2D(links, labels=labels, colors=[(200, 160, 40)],
                                                   radii=rr.Radius.ui_points(1.0), draw_order=1.0), static=True)
    margin = 0.08 * float(max(hi - lo)) if np.all(np.isfinite(hi - lo)) else 0.1
    bounds = None
    if np.all(np.isfinite(lo)) and np.all(np.isfinite(hi)):
        bounds = rrb.VisualBounds2D(x_range=[lo[0] - margin, hi[0] + margin],
                                    y_range=[-hi[1] - margin, -lo[1] + margin])
    return {"origin": "schematic", "scale": scale, "bounds": bounds, "frames": int(len(idx)),
            "name": f"Schematic: vibration x{scale:g} (pitch circles, m)"}


# --------------------------------------------------------------------------------------------
# component graph, info
# --------------------------------------------------------------------------------------------

def _log_graph(rec, ctx):
    g = ctx.model.graph
    ids, labels, colors, radii = [], [], [], []
    for n, data in g.nodes(data=True):
        kind = data.get("kind", "Body")
        ids.append(str(n))
        labels.append(str(n))
        colors.append(KIND_COLORS.get(kind, PALETTE[0]))
        radii.append(12.0)
    edges = []
    for a, b, key, data in g.edges(keys=True, data=True):
        kind = data.get("kind", "Connector")
        cid = f"connector:{key}"
        ids.append(cid)
        labels.append(f"{key} ({kind})")
        colors.append(KIND_COLORS.get(kind, PALETTE[7]))
        radii.append(5.0)
        edges += [(str(a), cid), (cid, str(b))]
    # GraphEdges carry no labels in Rerun 0.41: each connector is a small node on its edge,
    # labelled "<name> (<type>)". Positions from a Kamada-Kawai layout (deterministic), y-down.
    h = nx.Graph()
    h.add_nodes_from(ids)
    h.add_edges_from(edges)
    try:
        layout = nx.kamada_kawai_layout(h, scale=GRAPH_SCALE)
    except Exception:  # pragma: no cover - no scipy, or a degenerate graph
        layout = nx.circular_layout(h, scale=GRAPH_SCALE)
    positions = [(1.8 * float(layout[i][0]), -float(layout[i][1])) for i in ids]  # wide views
    rec.log("graph", rr.GraphNodes(ids, labels=labels, colors=colors, radii=radii, show_labels=True,
                                   positions=positions),
            rr.GraphEdges(edges, graph_type="undirected"), static=True)


def _log_info(rec, ctx, schematic):
    r, m = ctx.r, ctx.model
    meta = r.meta or {}
    lines = [f"# {m.name}", "",
             f"- file: `{meta.get('file', getattr(m.spec, 'file', ''))}`",
             f"- status: **{r.status}**",
             f"- time: {ctx.t[0]:.6g} .. {ctx.t[-1]:.6g} s, {ctx.n} samples"
             + (f" every {ctx.dt:.6g} s" if ctx.uniform else " (non-uniform)"),
             f"- method: {meta.get('method', '?')}, dt {meta.get('dt', '?')}",
             f"- DOFs: {len(r.dof_names)}, meshes: {len(r.mesh_names)}, supports: {len(r.support_force)}, "
             f"channels: {len(r.channels)}",
             f"- spectra and steady orbits skip the first {ctx.skip:.6g} s{ctx.skip_note}",
             f"- schematic: vibration about the mean position magnified x{schematic['scale']:g}, "
             f"{schematic['frames']} frames",
             "- units: translations um, rotations urad/mrad (in the series names), forces kN, torques kN m",
             "", "| characteristic frequency | Hz |", "|:---|---:|"]
    lines += [f"| {k} | {v:.6g} |" for k, v in sorted(ctx.characteristic.items(), key=lambda kv: kv[1])]
    rec.log("info", rr.TextDocument("\n".join(lines), media_type=rr.MediaType.MARKDOWN), static=True)


# --------------------------------------------------------------------------------------------
# blueprint
# --------------------------------------------------------------------------------------------

def _key_channels(channels, most=3):
    """The channels for the overview: wind first, then loads, else the first ones."""
    rank = sorted(range(len(channels)), key=lambda i: (
        0 if channels[i][1].startswith("wind.") else 1 if channels[i][1].startswith("loads.") else 2, i))
    return [channels[i] for i in rank[:most]]


def _blueprint(ctx, s):
    sch = s["schematic"]
    schematic_view = rrb.Spatial2DView(origin=sch["origin"], name=sch["name"], visual_bounds=sch["bounds"])
    side = [rrb.GraphView(origin="graph", name="Component graph (connectors as small nodes)")]
    if s["meshes"]:
        side.append(rrb.TimeSeriesView(origin="meshes/force", name="Mesh forces [kN]"))
    if "shafts" in s["supports"]:
        side.append(rrb.TimeSeriesView(origin="supports/shafts", name="Shaft torques [kN m]"))
    bottom = [rrb.TextDocumentView(origin="info", name="Run")]
    key = _key_channels(s["channels"])
    if key:
        bottom.append(rrb.Vertical(*[rrb.TimeSeriesView(origin=e, name=f"{name} [SI]") for e, name in key]))
    side.append(rrb.Horizontal(*bottom))
    overview = rrb.Horizontal(schematic_view, rrb.Vertical(*side, row_shares=[3, 2, 2, 3][:len(side)]),
                              column_shares=[3, 2], name="Overview")

    ts_tabs = [rrb.Grid(*[rrb.TimeSeriesView(origin=e, name=f"{body} DOFs") for e, body in items], name=group)
               for group, items in s["dofs"].items()]
    if s["channels"]:
        ts_tabs.append(rrb.Grid(*[rrb.TimeSeriesView(origin=e, name=name) for e, name in s["channels"]],
                                name="channels"))
    time_series = rrb.Tabs(*ts_tabs, name="Time series")

    mb = []
    for group in s["meshes"]:
        mb.append(rrb.TimeSeriesView(origin=ctx.path("meshes", "force", group), name=f"{group} mesh forces [kN]"))
        if ctx.r.mesh_dte is not None:
            mb.append(rrb.TimeSeriesView(origin=ctx.path("meshes", "dte", group), name=f"{group} DTE [um]"))
    for group in s["supports"]:
        unit = "torques [kN m]" if group == "shafts" else "forces [kN]"
        mb.append(rrb.TimeSeriesView(origin=ctx.path("supports", group), name=f"{group} support {unit}"))
    tabs = [overview, time_series]
    if mb:
        tabs.append(rrb.Grid(*mb, name="Meshes & bearings"))

    spectra = []
    for name, charts, docs in s["spectra"]:
        bars = [rrb.BarChartView(origin=e, name=title) for e, title in charts]
        texts = [rrb.TextDocumentView(origin=e, name=title) for e, title in docs]
        if bars:
            spectra.append(rrb.Horizontal(rrb.Vertical(*bars), rrb.Vertical(*texts), column_shares=[3, 2],
                                          name=name))
        else:
            spectra.append(rrb.Vertical(*texts, name=name))
    if spectra:
        tabs.append(rrb.Tabs(*spectra, name="Spectra"))
    if s["orbits"]:
        tabs.append(rrb.Grid(*[rrb.Spatial2DView(origin=o, name=n, visual_bounds=b) for o, n, b in s["orbits"]],
                             name="Orbits"))
    return rrb.Blueprint(rrb.Tabs(*tabs, active_tab=0), rrb.BlueprintPanel(state="collapsed"),
                         rrb.SelectionPanel(state="collapsed"), rrb.TimePanel(state="collapsed", timeline=TIMELINE))
