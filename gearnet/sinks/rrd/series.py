"""Time series of meshes, supports and channels, logged chunk by chunk as columns on the "time"
timeline (the DOFs need the whole run for their mean motion: gearnet.sinks.rrd.dofs):

    meshes/force/<stage|parallel>/<mesh>     mesh force [kN]
    meshes/dte/<stage|parallel>/<mesh>       dynamic transmission error [um]
    supports/<stage|shafts|bearings>/<c>/force    support forces Fx, Fy, Fz [kN]
    supports/<stage|shafts|bearings>/<c>/torque   support or shaft torque [kN m]
    channels/<name>                          results.channels in their display unit
                                             (load torques kN m, wind m/s, ...: style.channel_unit)

Forces and torques of one connector are two entities, so that they never share an axis. The
first chunk fixes the entities, the series names and their units; every chunk then adds its
samples, and each entity's display range is kept for its view's legend headroom.
"""
from __future__ import annotations

import numpy as np
import rerun as rr

from ...model_info import BEARING_GROUP
from .style import DOF_COLORS, PALETTE, UNIT_FACTORS, channel_unit, entity, ns_times, shade, time_index


class SeriesWriter:
    def __init__(self, rec, info):
        self.rec, self.info = rec, info
        self.plan = None  # [(entity, values(chunk) -> (n,) or (n, k) display values)]
        self.sections = None  # what the blueprint shows, fixed by the first chunk
        self.ranges = {}  # entity -> [lo, hi, number of series] of the display values

    def write(self, chunk) -> None:
        if self.plan is None:
            self.plan = []
            self.sections = {"meshes": self._meshes(chunk), "supports": self._supports(chunk),
                             "channels": self._channels(chunk), "mesh_dte": chunk.mesh_dte is not None}
        index = time_index(ns_times(chunk.time))
        for path, values in self.plan:
            data = np.ascontiguousarray(values(chunk), dtype=np.float64)
            self.rec.send_columns(path, indexes=index, columns=rr.Scalars.columns(scalars=data))
            track_range(self.ranges, path, data)

    def _add(self, path, values, names, colors):
        self.rec.log(path, rr.SeriesLines(names=names, colors=colors, aggregation_policy="MinMax"), static=True)
        self.plan.append((path, values))
        self.ranges[path] = [np.inf, -np.inf, len(names)]

    def _meshes(self, chunk):
        """{group: [(mesh, force entity, dte entity or None)]}"""
        groups = {}
        if chunk.mesh_force is None or not chunk.mesh_names:
            return groups
        for k, name in enumerate(chunk.mesh_names):
            con = self.info.connector(name)
            group, short = (con.group, con.short) if con is not None else ("parallel", name)
            color = [PALETTE[k % len(PALETTE)]]
            force = entity("meshes", "force", group, short)
            self._add(force, lambda c, k=k: c.mesh_force[:, k] * UNIT_FACTORS["kN"], [f"{name} force [kN]"], color)
            dte = None
            if chunk.mesh_dte is not None:
                dte = entity("meshes", "dte", group, short)
                self._add(dte, lambda c, k=k: c.mesh_dte[:, k] * UNIT_FACTORS["um"], [f"{name} DTE [um]"], color)
            groups.setdefault(group, []).append((name, force, dte))
        return groups

    def _supports(self, chunk):
        """{group: [(connector, [(entity, "force" | "torque")])]}"""
        groups = {}
        for name, force in chunk.support_force.items():
            width = np.asarray(force).reshape(len(chunk.time), -1).shape[1]
            con = self.info.connector(name)
            group, short = (con.group, con.short) if con is not None else (BEARING_GROUP, name)
            dofs = list(chunk.support_dofs.get(name, [f"{i}" for i in range(width)]))
            parts = []
            cols = [j for j, d in enumerate(dofs) if d != "theta"]
            if cols:
                path = entity("supports", group, short, "force")
                self._add(path, lambda c, name=name, cols=cols: _columns(c, name, cols) * UNIT_FACTORS["kN"],
                          [f"{name}.F{dofs[j]} [kN]" for j in cols],
                          [DOF_COLORS.get(dofs[j], shade(PALETTE[0], i)) for i, j in enumerate(cols)])
                parts.append((path, "force"))
            if "theta" in dofs:
                j = dofs.index("theta")
                path = entity("supports", group, short, "torque")
                label = f"{name} torque [kN m]" if dofs == ["theta"] else f"{name}.T [kN m]"
                self._add(path, lambda c, name=name, j=j: _columns(c, name, [j])[:, 0] * UNIT_FACTORS["kN m"],
                          [label], [DOF_COLORS["theta"] if len(dofs) > 1 else
                                    PALETTE[len(groups.get(group, [])) % len(PALETTE)]])
                parts.append((path, "torque"))
            groups.setdefault(group, []).append((name, parts))
        return groups

    def _channels(self, chunk):
        """[(entity, name, unit)]"""
        out = []
        for k, name in enumerate(chunk.channels):
            path = entity("channels", name)
            unit = channel_unit(name)
            factor = UNIT_FACTORS.get(unit, 1.0)
            self._add(path, lambda c, name=name, f=factor: np.asarray(c.channels[name], dtype=float).reshape(
                len(c.time)) * f, [f"{name} [{unit}]" if unit else name], [PALETTE[k % len(PALETTE)]])
            out.append((path, name, unit))
        return out


def _columns(chunk, name, cols):
    return np.asarray(chunk.support_force[name], dtype=float).reshape(len(chunk.time), -1)[:, cols]


def track_range(ranges, path, data):
    """Widen ranges[path] = [lo, hi, series] by the finite values of data."""
    finite = data[np.isfinite(data)]
    if finite.size:
        r = ranges[path]
        r[0], r[1] = min(r[0], float(finite.min())), max(r[1], float(finite.max()))
