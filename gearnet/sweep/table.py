"""The sweep's table: one row per case in a Parquet file, rewritten whole and atomically (a
temporary file renamed, gearnet.files) each time a case finishes, so that a sweep stopped at any
moment leaves a valid table of every case finished until then.

Columns, in order: `case` (its number in the sweep), `label`, `status` (ok, diverged or failed),
`error` (why, for the others), the varied keys (SI numbers, or the value as written), `wall_time`
and `cpu_time` (s, the integration alone; CPU time of the worker process), `rtf` (simulated s per
wall s), `simulated_time`, the run settings
(`t_end`, `dt`, `output_dt`, `method`), `skip` (the start-up left out of the statistics),
`samples`, then per channel `<channel>.mean`, `.std`, `.min`, `.max`, `.rms` (gearnet.sweep.channels),
and the bookkeeping: `hash`, `in_sweep`, `store`, `worker`, `load_time`, `warmup_time`,
`total_time`, `finished`, `gearnet_version`, `traceback`. `DataFrame.attrs["gearnet"]` holds
the sweep's name, files and the units of the channels and of the varied keys.
"""
from __future__ import annotations

import json
from pathlib import Path

from ..files import atomic_path
from .deps import require

FIRST = ("case", "label", "status", "error")
RUN = ("wall_time", "cpu_time", "rtf", "simulated_time", "t_end", "dt", "output_dt", "method", "skip", "samples")
LAST = ("hash", "in_sweep", "store", "store_error", "worker", "load_time", "warmup_time", "total_time", "finished",
        "gearnet_version", "traceback")
META_KEY = "gearnet"


def open_sweep(path):
    """The table of a sweep (`gearnet sweep`'s Parquet file) as a pandas DataFrame."""
    require("pandas", "pyarrow")
    import pandas as pd
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"no sweep table at {path}")
    df = pd.read_parquet(path)
    meta = _read_meta(path)
    if meta:
        df.attrs[META_KEY] = meta
    return df


def read_rows(path) -> tuple:
    """({hash: row dict}, meta) of an existing table; ({}, {}) when there is none."""
    path = Path(path)
    if not path.is_file():
        return {}, {}
    import pandas as pd
    df = open_sweep(path)
    if "hash" not in df.columns:
        raise ValueError(f"{path} is not a gearnet sweep table (no 'hash' column)")
    rows = {}
    for rec in df.to_dict("records"):
        rows[rec["hash"]] = {k: v for k, v in rec.items() if not (pd.api.types.is_scalar(v) and pd.isna(v))}
    return rows, df.attrs.get(META_KEY, {})


def write_table(path, rows: list, varied: list, channels: list, meta: dict, integers=()) -> None:
    """Write the rows (dicts) atomically, columns in the table's order: `channels` (the names whose
    statistics are in the rows) give the statistics columns; `integers` are varied keys of whole
    numbers (kept as integers where a case does not set them)."""
    require("pandas", "pyarrow")
    import pandas as pd

    from .channels import STATS
    df = pd.DataFrame.from_records(rows)
    stats = [f"{ch}.{s}" for ch in channels for s in STATS]
    clash = sorted(set(stats) & (set(varied) | set(FIRST) | set(RUN) | set(LAST)))
    if clash:
        raise ValueError(f"sweep table: the column {clash[0]!r} is both a varied key and a statistic")
    stats = [c for c in stats if c in df.columns]
    known = set(FIRST) | set(RUN) | set(LAST) | set(varied) | set(stats)
    order = [c for c in (*FIRST, *varied, *RUN) if c in df.columns] + stats
    order += [c for c in df.columns if c not in known] + [c for c in LAST if c in df.columns]
    df = df[order]
    for col in ("error", "store", "store_error", "traceback", "label", "method", "worker", "status", "hash",
                "finished", "gearnet_version"):
        if col in df.columns:
            df[col] = df[col].astype("string")
    for col in ("case", "samples", *integers):
        if col in df.columns and _whole(df[col]):
            df[col] = df[col].astype("Int64")
    path = Path(path)
    with atomic_path(path) as tmp:
        _write_parquet(df, tmp, meta)


def _whole(column) -> bool:
    """A numeric column of whole numbers (with gaps): kept as integers."""
    import pandas as pd
    if not pd.api.types.is_numeric_dtype(column) or pd.api.types.is_bool_dtype(column):
        return False
    values = column.dropna()
    return len(values) > 0 and bool((values == values.round()).all())


def _write_parquet(df, path, meta) -> None:
    import pyarrow as pa
    import pyarrow.parquet as pq
    table = pa.Table.from_pandas(df, preserve_index=False)
    extra = {b"gearnet.sweep": json.dumps(meta, default=str).encode()}
    table = table.replace_schema_metadata({**(table.schema.metadata or {}), **extra})
    pq.write_table(table, str(path))


def _read_meta(path) -> dict:
    import pyarrow.parquet as pq
    md = pq.read_schema(str(path)).metadata or {}
    raw = md.get(b"gearnet.sweep")
    return json.loads(raw) if raw else {}
