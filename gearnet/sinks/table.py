"""Results as a table: one row per output sample, one column per channel, each with its SI unit.
The layout of the .csv and .parquet sinks (gearnet.sinks.csv, gearnet.sinks.parquet) and of
`Results.to_pandas()`.

Columns, in this order (names plain; the CSV header adds " [unit]"):

    time                              s
    <dof>                             m or rad      every DOF ("stage1.sun.x", "gear4.theta")
    <dof>.velocity                    m/s, rad/s    only with velocities=True
    <mesh>.force, <mesh>.dte          N, m          mesh force and dynamic transmission error
    <support>.F<x|y|z>, <support>.T   N, N m        bearing, shaft and support loads on the first body
    <channel>                         its unit      loads.<name> (N m), wind.speed (m/s),
                                                    <bearing>.loaded_elements (1), <coupling>.twist (rad)

Velocities are left out by default: they double the table, and what is read from it (RMS, spectra,
orbits, loads) needs the displacements and forces; the .npz and .rrd outputs always hold them.
"""
from __future__ import annotations

import numpy as np

DOF_UNITS = {"x": "m", "y": "m", "z": "m", "theta": "rad"}
VELOCITY_UNITS = {"m": "m/s", "rad": "rad/s"}
# unit of a channel by the last part of its name, and by its first ("loads.<name>")
CHANNEL_SUFFIX_UNITS = {"loaded_elements": "1", "twist": "rad", "speed": "m/s", "torque": "N m", "force": "N",
                        "dte": "m"}
CHANNEL_PREFIX_UNITS = {"loads": "N m", "wind": "m/s"}
UNKNOWN_UNIT = "SI"


class ExportUnavailable(ImportError):
    """An optional library of the export extra is not installed."""


def require(module: str, what: str):
    """The module, or ExportUnavailable naming the extra (one line)."""
    import importlib
    try:
        return importlib.import_module(module)
    except ImportError:
        raise ExportUnavailable(f"install gearnet[export] for {what} ({module} is missing)") from None


def dof_unit(name: str) -> str:
    return DOF_UNITS.get(name.rsplit(".", 1)[-1], UNKNOWN_UNIT)


def channel_unit(name: str) -> str:
    """The SI unit of a channel of `Results.channels` ("loads.rotor_torque" -> "N m")."""
    prefix, _, _ = name.partition(".")
    suffix = name.rsplit(".", 1)[-1]
    return CHANNEL_PREFIX_UNITS.get(prefix) or CHANNEL_SUFFIX_UNITS.get(suffix, UNKNOWN_UNIT)


def columns(results, velocities: bool = False) -> list:
    """[(name, unit, values (n,))] of the table of `results`, in the order above."""
    n = len(results.time)
    q, v = np.asarray(results.q), np.asarray(results.v)
    out = [("time", "s", np.asarray(results.time, dtype=float))]
    out += [(d, dof_unit(d), q[:, j]) for j, d in enumerate(results.dof_names)]
    if velocities:
        out += [(f"{d}.velocity", VELOCITY_UNITS.get(dof_unit(d), UNKNOWN_UNIT), v[:, j])
                for j, d in enumerate(results.dof_names)]
    if results.mesh_force is not None:
        force, dte = np.asarray(results.mesh_force), np.asarray(results.mesh_dte)
        for m, name in enumerate(results.mesh_names):
            out += [(f"{name}.force", "N", force[:, m]), (f"{name}.dte", "m", dte[:, m])]
    for name, f in results.support_force.items():
        f = np.asarray(f, dtype=float).reshape(n, -1)
        dofs = list(results.support_dofs.get(name, [str(i) for i in range(f.shape[1])]))
        for k, d in enumerate(dofs):
            out.append((f"{name}.T", "N m", f[:, k]) if d == "theta" else (f"{name}.F{d}", "N", f[:, k]))
    out += [(name, channel_unit(name), np.asarray(c, dtype=float).reshape(n)) for name, c in results.channels.items()]
    names = [c[0] for c in out]
    if len(set(names)) != len(names):
        twice = sorted({x for x in names if names.count(x) > 1})
        raise ValueError(f"table: columns named twice: {twice}")
    return out


def header(name: str, unit: str) -> str:
    """The CSV header of a column: "stage1.sun.x [m]"."""
    return f"{name} [{unit}]"


def to_pandas(results, velocities: bool = False):
    """A pandas DataFrame: the columns above but time as the index ("time", s); units in
    `df.attrs["units"]` ({column: unit}, the index's under "time"), the model's name, the run's
    status and metadata in `df.attrs`."""
    pd = require("pandas", "Results.to_pandas()")
    cols = columns(results, velocities)
    data = {name: values for name, _, values in cols[1:]}
    df = pd.DataFrame(data, index=pd.Index(cols[0][2], name="time"))
    df.attrs["units"] = {name: unit for name, unit, _ in cols}
    df.attrs["model"] = results.model_name
    df.attrs["status"] = results.status
    df.attrs["meta"] = dict(results.meta or {})
    return df
