"""Results as flat named channels, one 1-D series of samples each, with its SI unit: the layout of
the Zarr store (gearnet.sinks.zarr) and the names that `gearnet.open(path, channels=[...])`
selects by (exact names or glob patterns: "*.force", "stage1.*").

    name                    example                      unit
    time                                                 s
    <dof>                   stage1.sun.x                 m, or rad for theta (DofInfo.unit)
    <dof>.v                 stage1.sun.x.v               m/s or rad/s
    <mesh>.force            mesh12.force                 N
    <mesh>.dte              mesh12.dte                   m (dynamic transmission error)
    <connector>.F<dof>      gear1_bearing.Fx             N, force on the connector's first body
    <connector>.T           main_shaft.T                 N m (its theta column)
    <other channel>         loads.rotor_torque           N m; wind.speed m/s; <coupling>.twist rad;
                                                         <bearing>.loaded_elements 1 (a count)

A selection keeps a DOF, a mesh or a connector when any of its channels is asked for; its other
channels (the velocity of a DOF whose displacement alone was asked for, ...) are NaN.
"""
from __future__ import annotations

import fnmatch
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..model_info import DOF_UNITS
from ..results import Results

TIME = "time"
VELOCITY_UNITS = {"m": "m/s", "rad": "rad/s"}
DOF_WORDS = {"x": "displacement x", "y": "displacement y", "z": "displacement z", "theta": "rotation theta"}


def dof_units(dof_names, info=None) -> tuple:
    """The SI unit of each DOF: the model's (DofInfo.unit), else by its type ("m", "rad")."""
    units = {d.name: d.unit for d in info.dofs} if info is not None else {}
    return tuple(units.get(d) or DOF_UNITS.get(d.rsplit(".", 1)[-1], "") for d in dof_names)


def other_channel_unit(name: str) -> str:
    """The unit of a post-pass or load channel by its name ("" when gearnet does not know it)."""
    if name.startswith("loads."):
        return "N m"
    if name == "wind.speed":
        return "m/s"
    if name.endswith(".twist"):
        return "rad"
    if name.endswith(".loaded_elements"):
        return "1"
    return ""


@dataclass(frozen=True)
class Channel:
    name: str
    unit: str
    field: str  # the Results field: time, q, v, mesh_force, mesh_dte, support_force, channels
    key: str = ""  # the DOF, mesh, connector or channel it belongs to
    column: int = 0  # its column in q, v, mesh_force, mesh_dte or support_force[key]

    def of(self, results: Results) -> np.ndarray:
        """This channel's samples in `results` (a view where possible)."""
        if self.field == "time":
            return np.asarray(results.time)
        if self.field == "channels":
            return np.asarray(results.channels[self.key]).reshape(len(results.time))
        if self.field == "support_force":
            return np.asarray(results.support_force[self.key]).reshape(len(results.time), -1)[:, self.column]
        return getattr(results, self.field)[:, self.column]


@dataclass(frozen=True)
class Layout:
    """The channels of a run: which DOFs, meshes, connectors and other channels, in Results order."""

    dof_names: tuple
    dof_units: tuple  # "m" or "rad" per DOF
    mesh_names: tuple = ()
    mesh_arrays: bool = True  # whether the Results carry mesh_force and mesh_dte (even for no mesh)
    support_dofs: dict = field(default_factory=dict)  # connector -> its DOF types, in column order
    channel_names: tuple = ()

    @classmethod
    def of(cls, results: Results) -> "Layout":
        supports = {}
        for name, force in results.support_force.items():
            width = np.asarray(force).reshape(len(results.time), -1).shape[1]
            supports[name] = tuple(results.support_dofs.get(name, [str(i) for i in range(width)]))
        return cls(tuple(results.dof_names), dof_units(results.dof_names, results.info), tuple(results.mesh_names), results.mesh_force is not None,
                   supports, tuple(results.channels))

    def to_dict(self) -> dict:
        return {"dof_names": list(self.dof_names), "dof_units": list(self.dof_units),
                "mesh_names": list(self.mesh_names), "mesh_arrays": self.mesh_arrays,
                "support_dofs": {k: list(v) for k, v in self.support_dofs.items()},
                "channel_names": list(self.channel_names)}

    @classmethod
    def from_dict(cls, d: dict) -> "Layout":
        return cls(tuple(d["dof_names"]), tuple(d["dof_units"]), tuple(d.get("mesh_names", ())),
                   bool(d.get("mesh_arrays", True)), {k: tuple(v) for k, v in d.get("support_dofs", {}).items()},
                   tuple(d.get("channel_names", ())))

    @cached_property
    def channels(self) -> tuple:
        """Every channel, time first; ValueError when two would share a name."""
        out = [Channel(TIME, "s", "time")]
        out += [Channel(d, u, "q", d, j) for j, (d, u) in enumerate(zip(self.dof_names, self.dof_units))]
        out += [Channel(f"{d}.v", VELOCITY_UNITS.get(u, f"{u}/s" if u else ""), "v", d, j)
                for j, (d, u) in enumerate(zip(self.dof_names, self.dof_units))]
        if self.mesh_arrays:
            out += [Channel(f"{m}.force", "N", "mesh_force", m, j) for j, m in enumerate(self.mesh_names)]
            out += [Channel(f"{m}.dte", "m", "mesh_dte", m, j) for j, m in enumerate(self.mesh_names)]
        for name, dofs in self.support_dofs.items():
            out += [Channel(f"{name}.T", "N m", "support_force", name, j) if d == "theta" else
                    Channel(f"{name}.F{d}", "N", "support_force", name, j) for j, d in enumerate(dofs)]
        out += [Channel(c, other_channel_unit(c), "channels", c) for c in self.channel_names]
        seen = set()
        for c in out:
            if c.name in seen:
                raise ValueError(f"two channels of these results would be named {c.name!r}")
            seen.add(c.name)
        return tuple(out)

    @cached_property
    def by_name(self) -> dict:
        return {c.name: c for c in self.channels}

    def select(self, patterns=None) -> list:
        """The channels named by `patterns` (names or globs; None: all), in layout order, time always
        first; KeyError naming a pattern that matches nothing, with the closest names."""
        if patterns is None:
            return list(self.channels)
        if isinstance(patterns, str):
            patterns = [patterns]
        chosen = {TIME}
        for p in patterns:
            hits = [c.name for c in self.channels if fnmatch.fnmatchcase(c.name, p)]
            if not hits:
                from ..input.suggest import did_you_mean
                raise KeyError(f"no channel {p!r}{did_you_mean(p, list(self.by_name))}")
            chosen.update(hits)
        return [c for c in self.channels if c.name in chosen]

    def assemble(self, series: dict, **fields) -> Results:
        """Results of the loaded `series` (channel name -> samples, `time` among them), the DOFs,
        meshes and connectors of the loaded channels alone, NaN for their channels not loaded.
        `fields`: status, meta, info."""
        time = np.asarray(series[TIME])
        n = len(time)
        loaded = [self.by_name[name] for name in series]

        def matrix(field_name, names):
            cols = {c.key: series[c.name] for c in loaded if c.field == field_name}
            out = np.full((n, len(names)), np.nan)
            for j, key in enumerate(names):
                if key in cols:
                    out[:, j] = cols[key]
            return out

        dofs = [d for d in self.dof_names if any(c.key == d and c.field in ("q", "v") for c in loaded)]
        meshes = [m for m in self.mesh_names if any(c.key == m and c.field.startswith("mesh_") for c in loaded)]
        support, support_dofs = {}, {}
        for name, kinds in self.support_dofs.items():
            cols = [c for c in loaded if c.field == "support_force" and c.key == name]
            if cols:
                support[name] = np.full((n, len(kinds)), np.nan)
                for c in cols:
                    support[name][:, c.column] = series[c.name]
                support_dofs[name] = list(kinds)
        return Results(time=time, dof_names=dofs, q=matrix("q", dofs), v=matrix("v", dofs), mesh_names=meshes,
                       mesh_force=matrix("mesh_force", meshes) if self.mesh_arrays else None,
                       mesh_dte=matrix("mesh_dte", meshes) if self.mesh_arrays else None,
                       support_force=support, support_dofs=support_dofs,
                       channels={c.key: np.asarray(series[c.name]) for c in loaded if c.field == "channels"},
                       **fields)


def long_name(channel: Channel, info=None) -> str:
    """A plain-words description of a channel, for the store's `long_name` attribute."""
    c = channel
    if c.field == "time":
        return "time"
    if c.field in ("q", "v"):
        body, dof = c.key.rsplit(".", 1) if "." in c.key else (c.key, "")
        words = DOF_WORDS.get(dof, dof)
        if c.field == "v":
            words = words.replace("displacement", "velocity").replace("rotation", "angular velocity")
        return f"{body} {words}" + (" (deviation from the nominal rotation)" if dof == "theta" else "")
    if c.field == "mesh_force":
        return f"{c.key} mesh force"
    if c.field == "mesh_dte":
        return f"{c.key} dynamic transmission error"
    if c.field == "support_force":
        con = info.connector(c.key) if info is not None else None
        on = f" on {con.ports[0]}" if con is not None and con.ports else ""
        what = "torque" if c.name.endswith(".T") else f"force {c.name.rsplit('.F', 1)[-1]}"
        return f"{c.key} {what}{on}"
    if c.name.startswith("loads."):
        return f"{c.name[len('loads.'):]} load torque"
    if c.name == "wind.speed":
        return "wind speed"
    if c.name.endswith(".loaded_elements"):
        return f"{c.name.rsplit('.', 1)[0]} loaded rolling elements"
    if c.name.endswith(".twist"):
        return f"{c.name.rsplit('.', 1)[0]} twist"
    return c.name
