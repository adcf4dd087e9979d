"""The .csv sink: one row per output sample, one column per channel (gearnet.output.table), the
unit in each header ("time [s]", "stage1.sun.x [m]", "mesh12.force [N]", ...), comma separated,
values in Python's shortest round-trip form (read back equal). Needs no library beyond the
standard one.

The rows are streamed into a temporary file beside the target as the chunks arrive; close
renames it onto the target (atomic), abort removes it.
"""
from __future__ import annotations

import csv as _csv
from pathlib import Path

import numpy as np

from ..output.sink import Sink
from ..output.table import columns, header


class CsvSink(Sink):
    suffix = ".csv"

    def __init__(self, path, velocities: bool = False):
        super().__init__(path)
        self.velocities = bool(velocities)
        self.file = self.tmp = None
        self.names = None

    def open(self, info, meta: dict) -> None:
        self.check()  # the folder takes a file; no folder at the path
        self.only = (meta or {}).get("channels")  # the run's selected outputs (gearnet.output.selection)
        self.tmp = self.temporary()
        self.file = open(self.tmp, "w", newline="", encoding="utf-8")
        self.names = None

    def write(self, chunk) -> None:
        cols = columns(chunk, self.velocities, self.only)
        names = [c[0] for c in cols]
        if self.names is None:
            self.names = names
            _csv.writer(self.file).writerow([header(name, unit) for name, unit, _ in cols])
        elif names != self.names:
            raise ValueError("sink: a chunk's channels differ from the first chunk's")
        block = np.column_stack([c[2] for c in cols]) if cols else np.empty((0, 0))
        self.file.writelines(",".join(map(repr, row)) + "\n" for row in block.tolist())

    def close(self, status: str) -> Path:
        def finish():
            if self.names is None:
                raise ValueError("sink: no samples were written")
            self.file.close()
            self.file = None
        return self.commit(finish)

    def abort(self) -> None:
        f, self.file = self.file, None
        self.discard(lambda: f is not None and f.close())
