"""Any output read back as Results: `gearnet.open(path, channels=None)`.

    r = gearnet.open("run.zarr")                                # everything (a Zarr store, gearnet[store])
    r = gearnet.open("run.npz", channels=["*.force", "gear1.*"])  # only these channels are read
    r.meta["complete"]                                          # False: a store of a run killed part-way

`channels` are names or glob patterns of the run's catalogue, gearnet.output.channels (`stage1.sun.x`,
`stage1.sun.x.velocity`, `mesh12.force`, `gear1_bearing.Fx`, `loads.rotor_torque`, `*.dte`), a
leading "!" leaving out what it matches (["*", "!*.velocity"]); `time` is always read. The
Results hold the DOFs, meshes and connectors of the channels read (their other channels NaN;
v None when the run did not record velocities) and the other channels read. A pattern that
matches nothing is a KeyError (gearnet.errors.UnknownChannel); one that is not a string, or empty,
gearnet.errors.PatternError.

A file that is damaged or not gearnet's (truncated, bytes changed, a chunk missing, an array of
another shape or type than its names say, metadata of the wrong type, NaN times) is refused with
gearnet.errors.ResultsFileError naming it: never read as results. An .npz member's declared shape
is checked against the bytes it holds before it is read, so a damaged header costs no memory.
"""
from __future__ import annotations

import os
import zipfile
from pathlib import Path

import numpy as np
from numpy.lib import format as npy

from .errors import GearnetError, ResultsFileError
from .files import shown
from .output import results_file as check
from .output.channels import clean_patterns
from .output.results import Results

READABLE = (".zarr", ".npz")


def open_results(path, channels=None) -> Results:
    """The Results saved at `path` (.zarr or .npz), only `channels` (None: all) read from disk."""
    if not isinstance(path, (str, os.PathLike)):
        raise ResultsFileError(f"gearnet.open: a path, not {type(path).__name__}")
    path = Path(path)
    patterns = None if channels is None else clean_patterns(channels)
    suffix = path.suffix.lower()
    if suffix not in READABLE:
        raise ResultsFileError(f"{shown(path)}: gearnet.open reads {' and '.join(READABLE)} outputs"
                               + (" (a .rrd recording is for the Rerun viewer)" if suffix == ".rrd" else ""))
    read = read_npz
    if suffix == ".zarr":
        from .sinks.zarr import read_store as read  # ImportError naming gearnet[store] without zarr
    if not path.exists():
        raise ResultsFileError(f"{shown(path)}: no such file")
    return read(path, patterns)


def read_npz(path: Path, patterns) -> Results:
    """An .npz of the .npz sink (gearnet.sinks.npz), checked member by member."""
    try:
        with zipfile.ZipFile(path) as archive:
            _check_headers(path, archive)
        with np.load(path, allow_pickle=False) as z:
            return _results(path, z, patterns)
    except GearnetError:
        raise
    except Exception as exc:  # noqa: BLE001 - the file's bytes decide: BadZipFile, a CRC, zlib.error, EOF, ...
        raise check.bad(path, "not a readable gearnet .npz", exc) from None


def _check_headers(path, archive: zipfile.ZipFile) -> None:
    """Every .npy member's header: a known format, no Python objects, a shape that its bytes hold."""
    for member in archive.infolist():
        if not member.filename.endswith(".npy"):
            continue
        with archive.open(member) as f:
            version = npy.read_magic(f)
            reader = npy.read_array_header_1_0 if version == (1, 0) else npy.read_array_header_2_0
            shape, _, dtype = reader(f)
            header_bytes = f.tell()
        if dtype.hasobject:
            raise check.bad(path, f"member {member.filename!r} holds Python objects")
        need = int(np.prod(shape, dtype=object)) * dtype.itemsize
        if need > member.file_size - header_bytes:
            raise check.bad(path, f"member {member.filename!r} declares shape {shape} ({need} bytes) but holds "
                                  f"{member.file_size - header_bytes} bytes")


def _results(path, z, patterns) -> Results:
    files = set(z.files)
    for key in ("time", "dof_names", "q"):
        if key not in files:
            raise check.bad(path, f"no {key!r} array: not a gearnet .npz")
    info = check.model_info(path, check.text(path, "info", z["info"])) if "info" in files else None
    meta = check.json_object(path, "meta", check.text(path, "meta", z["meta"])) if "meta" in files else {}
    meta["complete"] = check.flag(path, "complete", meta.get("complete", True))
    status = check.text(path, "status", z["status"]) if "status" in files else "ok"
    layout = _layout(path, z, info)
    t = check.times(path, z["time"])
    n, dofs = len(t), len(layout.dof_names)
    shapes = {"q": (n, dofs), "v": (n, dofs), "mesh_force": (n, len(layout.mesh_names)),
              "mesh_dte": (n, len(layout.mesh_names))}
    shapes.update({f"channel/{k}": (n,) for k in layout.channel_names})
    shapes.update({f"support_force/{k}": (n, len(d)) for k, d in layout.support_dofs.items()})
    arrays = {"time": t}

    def member(key):  # each member read once, checked against the names
        if key not in arrays:
            arrays[key] = check.samples(path, key, z[key], shapes[key])
        return arrays[key]

    if patterns is None:
        return Results(time=t, dof_names=list(layout.dof_names), q=member("q"),
                       v=member("v") if layout.velocities else None, mesh_names=list(layout.mesh_names),
                       mesh_force=member("mesh_force") if layout.mesh_arrays else None,
                       mesh_dte=member("mesh_dte") if layout.mesh_arrays else None,
                       support_force={k: member(f"support_force/{k}") for k in layout.support_dofs},
                       support_dofs={k: list(d) for k, d in layout.support_dofs.items()},
                       channels={k: member(f"channel/{k}") for k in layout.channel_names},
                       status=status, meta=meta, info=info)
    series = {}
    for c in layout.select(patterns):
        if c.field == "time":
            series[c.name] = t
        elif c.field == "channels":
            series[c.name] = member(f"channel/{c.key}")
        elif c.field == "support_force":
            series[c.name] = member(f"support_force/{c.key}")[:, c.column]
        else:
            series[c.name] = member(c.field)[:, c.column]
    return layout.assemble(series, status=status, meta=meta, info=info)


def _layout(path, z, info):
    """The channel layout of an .npz from its names alone (no samples read)."""
    from .output.channels import Layout, declared_units, dof_units
    dof_names = tuple(check.names(path, "dof_names", z["dof_names"]))
    supports = {k.split("/", 1)[1]: tuple(check.names(path, k, z[k])) for k in z.files if k.startswith("support_dofs/")}
    forces = {k.split("/", 1)[1] for k in z.files if k.startswith("support_force/")}
    if forces != set(supports):
        odd = sorted(forces ^ set(supports))[0]
        raise check.bad(path, f"connector {odd!r} has its forces or its DOF names but not both")
    if ("mesh_force" in z.files) != ("mesh_dte" in z.files):
        raise check.bad(path, "mesh_force and mesh_dte: one without the other")
    layout = Layout(dof_names, dof_units(dof_names, info),
                    mesh_names=(tuple(check.names(path, "mesh_names", z["mesh_names"]))
                                if "mesh_names" in z.files else ()),
                    mesh_arrays="mesh_force" in z.files, support_dofs=supports,
                    channel_names=tuple(k.split("/", 1)[1] for k in z.files if k.startswith("channel/")),
                    velocities="v" in z.files, units=declared_units(info))
    try:
        layout.channels  # noqa: B018 - ValueError when two channels would share a name
    except ValueError as exc:
        raise check.bad(path, "its channel names clash", exc) from None
    return layout
