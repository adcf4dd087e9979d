"""Time series, logged chunk by chunk as columns on the "time" timeline:

    dofs/<g>/<body>                       one series per DOF, "<dof> [um]" or "[urad]"/"[mrad]"
    meshes/force/<stage|parallel>/<mesh>  mesh force [kN]
    meshes/dte/<stage|parallel>/<mesh>    dynamic transmission error [um]
    supports/<stage|shafts|bearings>/<c>  support forces [kN] (torques [kN m])
    channels/<name>                       results.channels (SI units)

The first chunk fixes the entities, the series names and their units (a body's theta in mrad
when it reaches 1 mrad in that chunk, else urad); every chunk then adds its samples.
"""
from __future__ import annotations

import numpy as np
import rerun as rr

from ...model_info import BEARING_GROUP
from .context import body_columns, place
from .style import DOF_COLORS, PALETTE, UNIT_FACTORS, entity, ns_times, shade, theta_unit, time_index, unit_factor


class SeriesWriter:
    def __init__(self, rec, info):
        self.rec, self.info = rec, info
        self.plan = None  # [(entity, values(chunk) -> (n,) or (n, k) display values)]
        self.sections = None  # what the blueprint shows, fixed by the first chunk

    def write(self, chunk) -> None:
        if self.plan is None:
            self.plan = []
            self.sections = {"dofs": self._dofs(chunk), "meshes": self._meshes(chunk),
                             "supports": self._supports(chunk), "channels": self._channels(chunk),
                             "mesh_dte": chunk.mesh_dte is not None}
        index = time_index(ns_times(chunk.time))
        for path, values in self.plan:
            data = np.ascontiguousarray(values(chunk), dtype=np.float64)
            self.rec.send_columns(path, indexes=index, columns=rr.Scalars.columns(scalars=data))

    def _add(self, path, values, names, colors):
        self.rec.log(path, rr.SeriesLines(names=names, colors=colors, aggregation_policy="MinMax"), static=True)
        self.plan.append((path, values))

    def _dofs(self, chunk):
        """{group: [(entity, body)]}"""
        groups = {}
        for body, cols in body_columns(chunk.dof_names).items():
            group, short = place(self.info, body)
            path = entity("dofs", group, short)
            units = [theta_unit(chunk.q[:, j]) if dof == "theta" else "um" for dof, j in cols]
            idx = [j for _, j in cols]
            factors = np.array([UNIT_FACTORS[u] for u in units])
            names = [f"{chunk.dof_names[j]} [{u}]" for (_, j), u in zip(cols, units)]
            self._add(path, lambda c, idx=idx, f=factors: c.q[:, idx] * f, names,
                      [DOF_COLORS.get(d, PALETTE[0]) for d, _ in cols])
            groups.setdefault(group, []).append((path, body))
        return groups

    def _meshes(self, chunk):
        """{group: [mesh]}"""
        groups = {}
        if chunk.mesh_force is None or not chunk.mesh_names:
            return groups
        for k, name in enumerate(chunk.mesh_names):
            con = self.info.connector(name)
            group, short = (con.group, con.short) if con is not None else ("parallel", name)
            color = [PALETTE[k % len(PALETTE)]]
            self._add(entity("meshes", "force", group, short),
                      lambda c, k=k: c.mesh_force[:, k] * UNIT_FACTORS["kN"], [f"{name} force [kN]"], color)
            if chunk.mesh_dte is not None:
                self._add(entity("meshes", "dte", group, short),
                          lambda c, k=k: c.mesh_dte[:, k] * UNIT_FACTORS["um"], [f"{name} DTE [um]"], color)
            groups.setdefault(group, []).append(name)
        return groups

    def _supports(self, chunk):
        """{group: [connector]}"""
        groups = {}
        for name, force in chunk.support_force.items():
            width = np.asarray(force).reshape(len(chunk.time), -1).shape[1]
            con = self.info.connector(name)
            group, short = (con.group, con.short) if con is not None else (BEARING_GROUP, name)
            dofs = list(chunk.support_dofs.get(name, [f"{i}" for i in range(width)]))
            if con is not None and con.schematic == "link" and dofs == ["theta"]:
                names = [f"{name} torque [kN m]"]
            else:
                names = [f"{name}.T [kN m]" if d == "theta" else f"{name}.F{d} [kN]" for d in dofs]
            factors = np.array([unit_factor(n) for n in names])
            base = PALETTE[sum(len(v) for v in groups.values()) % len(PALETTE)]  # one hue per connector
            self._add(entity("supports", group, short),
                      lambda c, name=name, f=factors: np.asarray(c.support_force[name], dtype=float).reshape(
                          len(c.time), -1) * f,
                      names, [shade(base, i) for i in range(len(dofs))])
            groups.setdefault(group, []).append(name)
        return groups

    def _channels(self, chunk):
        """[(entity, name)]"""
        out = []
        for k, name in enumerate(chunk.channels):
            path = entity("channels", name)
            self._add(path, lambda c, name=name: np.asarray(c.channels[name], dtype=float).reshape(len(c.time)),
                      [f"{name} [SI]"], [PALETTE[k % len(PALETTE)]])
            out.append((path, name))
        return out
