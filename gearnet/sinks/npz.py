"""The .npz sink: plain arrays, read back with `Results.load` (or `np.load`).

Holds `time` (n), `dof_names` (m), `q` (n x m) and `v` (n x m, when the run recorded velocities),
`mesh_names`, `mesh_force` and `mesh_dte` (n x meshes), `support_force/<name>` (n x k) with
`support_dofs/<name>`, `channel/<name>` (n), `status`, `meta` (JSON) and `info` (the ModelInfo as
JSON, when the results carry one): the file `np.savez(path, **npz_arrays(results))` writes.

Streamed in bounded memory: at open a temporary folder is made beside the path (gearnet.files);
each chunk's samples are appended to one raw file per array there. At close the .npz (an
uncompressed zip64 archive of .npy files, as np.savez writes it) is written in that folder entry
by entry, each sample array as an .npy header with its final shape followed by its raw file
copied in blocks, and then renamed onto the path (atomic); the folder is removed. Memory stays at
a few MB whatever the run's length; the disk holds the samples twice at most, while closing.
`abort()`, or a close that fails, removes the folder and leaves an older file at the path intact.
"""
from __future__ import annotations

import json
import os
import shutil
import zipfile
from dataclasses import replace
from pathlib import Path

import numpy as np
from numpy.lib import format as npy

from ..files import remove_path, temporary_path
from ..output.sink import Sink, channel_signature, check_same_channels, check_shapes, write_all

COPY_BLOCK = 4 * 2**20  # bytes per copy from a raw file into the archive
ARCHIVE = "results.npz"  # the archive's name inside the temporary folder


def npz_arrays(results) -> dict:
    """The arrays of the .npz format for `results` (its status, meta and info included), in the
    order of the file's entries."""
    arrays = {"time": results.time, "dof_names": np.array(results.dof_names), "q": results.q}
    if results.v is not None:
        arrays["v"] = results.v
    arrays.update({"mesh_names": np.array(results.mesh_names, dtype=str), "status": np.array(results.status),
                   "meta": np.array(json.dumps(results.meta))})
    if results.info is not None:
        arrays["info"] = np.array(json.dumps(results.info.to_dict()))
    if results.mesh_force is not None:
        arrays["mesh_force"] = results.mesh_force
        arrays["mesh_dte"] = results.mesh_dte
    for name, c in results.channels.items():
        arrays[f"channel/{name}"] = c
    for name, f in results.support_force.items():
        arrays[f"support_force/{name}"] = f
        arrays[f"support_dofs/{name}"] = np.array(results.support_dofs[name], dtype=str)
    return arrays


def is_samples(key: str) -> bool:
    """Whether the .npz entry `key` holds one row per output sample."""
    return key in ("time", "q", "v", "mesh_force", "mesh_dte") or key.startswith(("channel/", "support_force/"))


class SampleFile:
    """One array's samples, appended to a raw file (C order, the first chunk's dtype)."""

    def __init__(self, path: Path, first: np.ndarray):
        self.path, self.dtype, self.row_shape, self.rows = path, first.dtype, first.shape[1:], 0
        self.file = open(path, "wb")

    def append(self, key: str, values) -> None:
        values = np.asarray(values)
        if values.shape[1:] != self.row_shape:
            raise ValueError(f"sink: a chunk's {key} has rows of shape {values.shape[1:]}, "
                             f"the first chunk's {self.row_shape}")
        self.file.write(np.ascontiguousarray(values, dtype=self.dtype).data)
        self.rows += len(values)

    def copy_into(self, archive: zipfile.ZipFile, entry: str) -> None:
        """The .npy entry: a header with the final shape, then the raw samples in blocks."""
        self.file.close()
        header = {"descr": npy.dtype_to_descr(self.dtype), "fortran_order": False,
                  "shape": (self.rows, *self.row_shape)}
        with archive.open(entry, "w", force_zip64=True) as out, open(self.path, "rb") as raw:
            npy.write_array_header_1_0(out, header)
            shutil.copyfileobj(raw, out, COPY_BLOCK)
        self.path.unlink()  # the disk holds each sample array twice only while it is copied

    def close(self) -> None:
        try:
            self.file.close()
        except OSError:  # its flush on a full disk: the folder is removed next (NpzSink.abort)
            pass


class NpzSink(Sink):
    suffix = ".npz"

    def __init__(self, path, **options):
        super().__init__(path, **options)
        self.folder = None  # the temporary folder; None before open and after close or abort
        self.entries = None

    def open(self, info, meta: dict) -> None:
        self.check()  # the folder takes a file; no folder at the path
        self.info, self.meta = info, dict(meta or {})
        self.entries = None  # .npz key -> SampleFile or small array, in the file's order
        self.signature = None
        self.folder = temporary_path(self.path)
        self.folder.mkdir()

    def write(self, chunk) -> None:
        if self.folder is None:
            raise ValueError("npz sink: write() before open() or after close()")
        check_shapes(chunk)
        if self.entries is None:
            self._start(chunk)
        else:
            check_same_channels(chunk, self.signature)
        for key, values in npz_arrays(chunk).items():
            if is_samples(key):
                self.entries[key].append(key, values)

    def close(self, status: str) -> Path:
        if self.folder is None:
            raise ValueError("npz sink: close() before open(), or twice")
        try:
            if self.entries is None:
                raise ValueError("sink: no samples were written")
            self.entries["status"] = np.array(str(status))
            archive_path = self.folder / ARCHIVE
            with zipfile.ZipFile(archive_path, mode="w", compression=zipfile.ZIP_STORED, allowZip64=True) as archive:
                for key, entry in self.entries.items():
                    if isinstance(entry, SampleFile):
                        entry.copy_into(archive, f"{key}.npy")
                    else:
                        with archive.open(f"{key}.npy", "w", force_zip64=True) as out:
                            npy.write_array(out, entry, allow_pickle=False)
            os.replace(archive_path, self.path)
        except BaseException:
            self.abort()
            raise
        self.abort()  # the folder, now without the archive
        return self.path

    def abort(self) -> None:
        folder, self.folder = self.folder, None
        if folder is None:
            return
        for entry in (self.entries or {}).values():
            if isinstance(entry, SampleFile):
                entry.close()
        self.entries = None
        if folder.exists():
            remove_path(folder)

    def _start(self, first) -> None:
        """The entries of the file, from the first chunk: a raw file per sample array, the names
        as they are (small), the metadata of open."""
        self.signature = channel_signature(first)
        info = self.info if self.info is not None else first.info
        arrays = npz_arrays(replace(first, meta=self.meta, info=info))
        self.entries = {}
        for i, (key, values) in enumerate(arrays.items()):
            self.entries[key] = SampleFile(self.folder / f"{i}.raw", np.asarray(values)) if is_samples(key) else values


def save_npz(results, path) -> Path:
    """Write whole Results as .npz, atomically (what `Results.save` does)."""
    return write_all(NpzSink(path), results)
