"""The .parquet sink (pyarrow, of the export extra): one row per output sample, one float64 column
per channel with its plain name (gearnet.output.table), the unit in each field's metadata
(`unit`), and in the file's metadata `gearnet.units` ({column: unit}), `gearnet.info` (the
ModelInfo as JSON), `gearnet.meta` (the run's metadata) and `gearnet.status`.

    import pyarrow.parquet as pq
    table = pq.read_table("run.parquet")               # or pandas.read_parquet
    table.schema.field("mesh12.force").metadata        # {b"unit": b"N"}

Each chunk is a row group, streamed into a temporary file beside the target; close writes the
footer (with the status) and renames it onto the target (atomic), abort removes it.
"""
from __future__ import annotations

import json
from pathlib import Path

from ..output.sink import Sink
from ..output.table import columns, require


class ParquetSink(Sink):
    suffix = ".parquet"

    def __init__(self, path, velocities: bool = False):
        super().__init__(path)
        self.pa = require("pyarrow", ".parquet")  # before any work: a one-line error without it
        self.pq = require("pyarrow.parquet", ".parquet")
        self.velocities = bool(velocities)
        self.writer = self.tmp = self.schema = None

    def open(self, info, meta: dict) -> None:
        self.check()  # the folder takes a file; no folder at the path
        self.info, self.meta = info, dict(meta or {})
        self.only = self.meta.get("channels")  # the run's selected outputs (gearnet.output.selection)
        self.tmp = self.temporary()
        self.writer = self.schema = None

    def _start(self, cols) -> None:
        pa = self.pa
        fields = [pa.field(name, pa.float64(), metadata={"unit": unit}) for name, unit, _ in cols]
        metadata = {"gearnet.units": json.dumps({name: unit for name, unit, _ in cols}),
                    "gearnet.meta": json.dumps(self.meta, default=str)}
        if self.info is not None:
            metadata["gearnet.info"] = json.dumps(self.info.to_dict())
        self.schema = pa.schema(fields, metadata=metadata)
        # No dictionary pages: samples of a float channel repeat seldom, and trying one per column cost
        # 0.36 CPU s per simulated s of the bundled gearbox against 0.057 s without, for a file 16 %
        # larger (18.9 against 15.9 MB per simulated s; snappy, the default codec, either way).
        self.writer = self.pq.ParquetWriter(self.tmp, self.schema, use_dictionary=False)

    def write(self, chunk) -> None:
        cols = columns(chunk, self.velocities, self.only)
        if self.writer is None:
            self._start(cols)
        elif [c[0] for c in cols] != self.schema.names:
            raise ValueError("sink: a chunk's channels differ from the first chunk's")
        pa = self.pa
        self.writer.write_table(pa.Table.from_arrays([pa.array(v, type=pa.float64()) for _, _, v in cols],
                                                     schema=self.schema))

    def close(self, status: str) -> Path:
        def finish():
            if self.writer is None:
                raise ValueError("sink: no samples were written")
            if hasattr(self.writer, "add_key_value_metadata"):
                self.writer.add_key_value_metadata({"gearnet.status": str(status)})
            self.writer.close()
            self.writer = None
        return self.commit(finish)

    def abort(self) -> None:
        writer, self.writer = self.writer, None
        self.discard(lambda: writer is not None and writer.close())
