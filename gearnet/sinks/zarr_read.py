"""A store of the .zarr sink (gearnet.sinks.zarr) read back as Results (`gearnet.open`), checked
(gearnet.output.results_file): the root's attributes of their types (`complete` true or false, JSON
strings of objects), each channel read a 1-D float array of the layout's, every chunk up to the
samples read present on disk (zarr reads a missing chunk as its fill value, NaN: a store with a
deleted chunk is refused, not read as NaNs), the times finite and non-decreasing. A damaged chunk
or metadata file is ResultsFileError naming the store.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import zarr
from zarr.storage import LocalStore

from ..errors import GearnetError
from ..output import results_file as check
from ..output.channels import TIME, Layout, select
from ..output.results import Results


def read_store(path, channels=None) -> Results:
    """A store's samples as Results, only the `channels` asked for (names or glob patterns, None:
    all) read from disk; an incomplete store gives what it holds. meta["complete"] says which."""
    path = Path(path)
    if not (path / "zarr.json").is_file():
        raise check.bad(path, "not a Zarr store (no zarr.json)")
    try:
        return _read(path, channels)
    except GearnetError:
        raise
    except Exception as exc:  # noqa: BLE001 - the store's bytes decide: bad JSON, a damaged chunk, ...
        raise check.bad(path, "not a readable gearnet store", exc) from None


def _read(path: Path, channels) -> Results:
    group = zarr.open_group(LocalStore(path, read_only=True), mode="r")
    attrs = group.attrs.asdict()
    meta = check.json_object(path, "meta", attrs.get("meta"), default={})
    meta["complete"] = check.flag(path, "complete", attrs.get("complete", False))
    status = check.text(path, "status", attrs.get("status", ""))
    if not meta["complete"]:
        status = f"incomplete (the run was killed or is still running; its status was {status!r})"
    info = check.model_info(path, attrs.get("model_info"))
    if "layout" not in attrs:  # killed before its first samples
        return Results(time=np.empty(0), dof_names=[], q=np.empty((0, 0)), v=np.empty((0, 0)),
                       status=status, meta=meta, info=info)
    try:
        layout = Layout.from_dict(_layout_dict(path, check.json_object(path, "layout", attrs["layout"])))
        layout.channels  # noqa: B018 - ValueError when two channels would share a name
    except GearnetError:
        raise
    except Exception as exc:  # noqa: BLE001 - a key missing, a value of the wrong type
        raise check.bad(path, "metadata 'layout' is not a channel layout", exc) from None
    written = layout.names
    if attrs.get("channels"):
        written = check.names(path, "channels", json.loads(check.text(path, "channels", attrs["channels"])))
        unknown = [n for n in written if n not in layout.by_name]
        if unknown or TIME not in written:
            raise check.bad(path, f"metadata 'channels' names {unknown[0]!r}, not in its layout" if unknown
                            else "metadata 'channels' has no 'time'")
    keep = set(written) if channels is None else {*select(written, channels), TIME}
    chosen = [c for c in layout.channels if c.name in keep]
    arrays = {}
    for c in chosen:
        if c.name not in group:
            raise check.bad(path, f"array {c.name!r} is missing")
        a = group[c.name]
        if not isinstance(a, zarr.Array) or a.ndim != 1 or a.dtype.kind != "f":
            raise check.bad(path, f"array {c.name!r} is not a 1-D float array")
        arrays[c.name] = a
    n = min(a.shape[0] for a in arrays.values())  # equal but for a store written by another tool
    for name, a in arrays.items():
        _check_chunks(path, name, a, n)
    series = {name: a[:n] for name, a in arrays.items()}
    series[TIME] = check.times(path, series[TIME])
    return layout.assemble(series, status=status, meta=meta, info=info)


def _layout_dict(path: Path, d: dict) -> dict:
    """The layout's JSON object, its lists of names checked (Layout.from_dict takes any iterable)."""
    for key in ("dof_names", "dof_units", "mesh_names", "channel_names"):
        if key in d or key in ("dof_names", "dof_units"):
            check.names(path, f"layout.{key}", d.get(key))
    if len(d["dof_units"]) != len(d["dof_names"]):
        raise check.bad(path, "metadata 'layout': dof_units and dof_names differ in length")
    supports = d.get("support_dofs", {})
    if not isinstance(supports, dict):
        raise check.bad(path, "metadata 'layout': support_dofs is not an object")
    for name, dofs in supports.items():
        check.names(path, f"layout.support_dofs.{name}", dofs)
    return d


def _check_chunks(path: Path, name: str, a, n: int) -> None:
    """Every chunk holding samples [0, n) of array `name` is a file of the store (a missing one
    would read as NaN)."""
    size = a.chunks[0]
    needed = math.ceil(n / size) if n else 0
    if not needed:
        return
    encoding = a.metadata.chunk_key_encoding
    separator = getattr(encoding, "separator", "/")
    prefix = "c" + separator if getattr(encoding, "name", "default") == "default" else ""
    folder = path / name
    top, _, first = f"{prefix}0".rpartition("/")
    try:  # the chunk files there are: a declared length beyond them is refused before any loop over it
        held = sum(1 for p in (folder / top if top else folder).iterdir() if p.name.startswith(first[:-1]))
    except OSError:
        held = 0
    if needed > held:
        raise check.bad(path, f"array {name!r} declares {n} samples, {needed} chunks, but holds {held} chunk files")
    missing = [i for i in range(needed) if not (folder / f"{prefix}{i}").is_file()]
    if missing:
        raise check.bad(path, f"array {name!r}: {len(missing)} of its {needed} chunks are missing "
                              f"(the first, chunk {missing[0]}, samples {missing[0] * size} on)")
