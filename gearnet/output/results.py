"""Results of a run: time, DOF names, displacements and velocities, and derived channels
(mesh forces, dynamic transmission errors, support forces) by connector name, with the model's
metadata (`info`, gearnet.output.model_info.ModelInfo) that sinks need to present them.

`to_pandas()` gives a DataFrame (channels as columns, time as the index; pandas from the export
extra). `v` is None when the run did not record velocities (its outputs left them out). Saved as
.npz holding at least `time` (n), `dof_names` (m) and `q` (n x m), and `v` (n x m) when recorded;
the writer is the .npz sink (gearnet.sinks.npz), `Results.load` the reader. The channels' names
and units: gearnet.output.channels.
"""
from __future__ import annotations

import json
from dataclasses import dataclass, field, replace

import numpy as np

from .model_info import ModelInfo


class ResultsMismatch(ValueError):
    """Results used with a model they are not of (another model's name or DOFs)."""


@dataclass
class Results:
    time: np.ndarray
    dof_names: list
    q: np.ndarray
    v: np.ndarray | None  # None: velocities not recorded
    mesh_names: list = field(default_factory=list)
    mesh_force: np.ndarray | None = None  # (n, meshes), N
    mesh_dte: np.ndarray | None = None  # (n, meshes), dynamic transmission error delta, m
    support_force: dict = field(default_factory=dict)  # name -> (n, k) force on the connector's first body
    # (a shaft's or coupling's theta column: its torque in the direction of power flow, analysis.power_flow)
    support_dofs: dict = field(default_factory=dict)  # name -> DOF types of those k columns
    channels: dict = field(default_factory=dict)  # other signals by name, each (n,): "loads.rotor_torque", "wind.speed"
    status: str = "ok"  # or the reason the run stopped early
    meta: dict = field(default_factory=dict)
    info: ModelInfo | None = None  # the model's bodies, DOFs, connectors, ... (None from an older .npz)

    def dof(self, name: str) -> np.ndarray:
        """Displacement history of one DOF by name (`stage1.planet2.theta`)."""
        try:
            return self.q[:, self.dof_names.index(name)]
        except ValueError:
            raise KeyError(f"no DOF {name!r}") from None

    def velocity(self, name: str) -> np.ndarray:
        """Velocity history of one DOF by name; ValueError when the run did not record velocities."""
        try:
            column = self.dof_names.index(name)
        except ValueError:
            raise KeyError(f"no DOF {name!r}") from None
        if self.v is None:
            raise ValueError(f"no velocity of {name!r}: these results hold no velocities (not recorded)")
        return self.v[:, column]

    def mesh(self, name: str) -> np.ndarray:
        return self.mesh_force[:, self.mesh_names.index(name)]

    def samples(self, start=None, stop=None) -> "Results":
        """The output samples [start, stop) as Results of their own (views, not copies): a chunk
        for a sink (gearnet.sinks)."""
        s = slice(start, stop)
        cut = lambda a: None if a is None else a[s]  # noqa: E731
        return replace(self, time=self.time[s], q=self.q[s], v=cut(self.v), mesh_force=cut(self.mesh_force),
                       mesh_dte=cut(self.mesh_dte), support_force={k: f[s] for k, f in self.support_force.items()},
                       channels={k: c[s] for k, c in self.channels.items()})

    @property
    def model_name(self) -> str | None:
        """The name of the model the results are of (from `info`, else `meta["model"]`)."""
        return self.info.name if self.info is not None else (self.meta or {}).get("model")

    def check_model(self, name: str, dof_names, source="results") -> None:
        """ResultsMismatch (one line naming `source` and both models) unless these are results of
        the model `name` with exactly these DOFs, in this order."""
        mine, theirs = list(dof_names), list(self.dof_names)
        other = self.model_name
        if other is not None and other != name:
            raise ResultsMismatch(f"{source}: results of model {other!r}, not of {name!r} "
                                  f"({len(theirs)} DOFs, the model has {len(mine)})")
        if theirs != mine:
            first = next((f"{a!r} where the model has {b!r}" for a, b in zip(theirs, mine) if a != b),
                         f"{len(theirs)} DOFs where the model has {len(mine)}")
            raise ResultsMismatch(f"{source}: results of model {other or '(unnamed)'!r} with other DOFs than "
                                  f"model {name!r}: {first}")

    def to_pandas(self, velocities: bool = False):
        """A pandas DataFrame, one row per output sample and one column per channel (the columns of
        the .csv and .parquet outputs, gearnet.output.table), indexed by time in s; the units in
        `df.attrs["units"]`. Needs pandas (`pip install gearnet[export]`)."""
        from .table import to_pandas
        return to_pandas(self, velocities)

    @classmethod
    def load(cls, path) -> "Results":
        with np.load(path, allow_pickle=False) as z:
            support = {k.split("/", 1)[1]: z[k] for k in z.files if k.startswith("support_force/")}
            dofs = {k.split("/", 1)[1]: [str(s) for s in z[k]] for k in z.files if k.startswith("support_dofs/")}
            channels = {k.split("/", 1)[1]: z[k] for k in z.files if k.startswith("channel/")}
            return cls(time=z["time"], dof_names=[str(s) for s in z["dof_names"]], q=z["q"],
                       v=z["v"] if "v" in z.files else None,
                       mesh_names=[str(s) for s in z["mesh_names"]] if "mesh_names" in z.files else [],
                       mesh_force=z["mesh_force"] if "mesh_force" in z.files else None,
                       mesh_dte=z["mesh_dte"] if "mesh_dte" in z.files else None,
                       support_force=support, support_dofs=dofs, channels=channels,
                       status=str(z["status"]) if "status" in z.files else "ok",
                       meta=json.loads(str(z["meta"])) if "meta" in z.files else {},
                       info=ModelInfo.from_dict(json.loads(str(z["info"]))) if "info" in z.files else None)
