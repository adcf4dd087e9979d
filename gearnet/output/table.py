"""Results as a table: one row per output sample, one column per channel of the run's catalogue
(gearnet.output.channels: names, units, order), each with its SI unit. The layout of the .csv and
.parquet sinks (gearnet.sinks.csv, gearnet.sinks.parquet) and of `Results.to_pandas()`.

Columns, in this order (names plain; the CSV header adds " [unit]"):

    time                                  s
    <dof>                                 m or rad      every DOF ("stage1.sun.x", "gear4.theta")
    <dof>.velocity                        m/s, rad/s    only with velocities=True (and recorded)
    <mesh>.force, then <mesh>.dte         N, m          mesh forces and dynamic transmission errors
    <connector>.Fx, .Fy, .Fz, .T          N, N m        bearing and support loads on the first body; a
                                                        shaft's .T in the direction of power flow
    <channel>                             its unit      loads.<name> (N m, on its body, + along +theta),
                                                        wind.speed (m/s), <bearing>.loaded_elements (1),
                                                        <coupling>.twist (rad)

Velocities are left out by default: they double the table, and what is read from it (RMS, spectra,
orbits, loads) needs the displacements and forces; the .npz, .zarr and .rrd outputs hold them
when the run recorded them.
"""
from __future__ import annotations

import numpy as np

from .channels import Layout


class ExportUnavailable(ImportError):
    """An optional library of the export extra is not installed."""


def require(module: str, what: str):
    """The module, or ExportUnavailable naming the extra (one line)."""
    import importlib
    try:
        return importlib.import_module(module)
    except ImportError:
        raise ExportUnavailable(f"install gearnet[export] for {what} ({module} is missing)") from None


def columns(results, velocities: bool = False, only=None) -> list:
    """[(name, unit, values (n,))] of the table of `results`, in catalogue order; the velocities
    only when asked for (and recorded); `only`: the channel names a run's outputs selected
    (gearnet.output.selection: meta["channels"]), which decide alone, time always. ValueError when two
    columns would share a name."""
    keep = None if only is None else {*only, "time"}
    return [(c.name, c.unit, np.asarray(c.of(results), dtype=float)) for c in Layout.of(results).channels
            if (c.name in keep if keep is not None else velocities or c.field != "v")]


def header(name: str, unit: str) -> str:
    """The CSV header of a column: "stage1.sun.x [m]" (the bare name when its unit is unknown)."""
    return f"{name} [{unit}]" if unit else name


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
