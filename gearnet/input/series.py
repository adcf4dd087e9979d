"""Series files: two-column CSV time series (a torque series, a wind speed record).

Readers check what they read (a header, two numbers a row, strictly increasing finite time);
the writer is atomic (gearnet.files).
"""
from __future__ import annotations

import csv
import warnings
from pathlib import Path

import numpy as np

from ..files import atomic_path
from ..physics.wind import check_series

WIND_CSV_HEADER = "time,speed"


MAX_CSV_BYTES = 200 * 1024 * 1024  # a series file larger than this is refused before it is read


def read_series_csv(path):
    """(t, value) from a two-column CSV with a header line; t strictly increasing, all finite.
    A regular file of at most MAX_CSV_BYTES only."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"file not found: {path}" if not path.exists() else f"{path}: not a regular file")
    size = path.stat().st_size
    if size > MAX_CSV_BYTES:
        raise ValueError(f"{path}: {size / 1e6:.0f} MB, over the limit of {MAX_CSV_BYTES / 1e6:.0f} MB "
                         "of a series file")
    with open(path, newline="") as fh:
        rows = list(csv.reader(fh))
    try:
        data = np.array([[float(r[0]), float(r[1])] for r in rows[1:] if r], dtype=float).reshape(-1, 2)
    except (ValueError, IndexError, OverflowError):
        raise ValueError(f"{path}: expected a header line, then rows of two numbers (time, value)") from None
    if not np.all(np.isfinite(data)):
        raise ValueError(f"{path}: every time and value must be a finite number")
    if len(data) < 2 or np.any(np.diff(data[:, 0]) <= 0):
        raise ValueError(f"{path}: needs at least two rows with strictly increasing time")
    return data[:, 0], data[:, 1]


def write_wind_csv(path, t, v):
    """Write a wind series as csv with the header ``time,speed`` (s, m/s), atomically.

    Values are written with 17 significant digits, so ``read_wind_csv`` gives back the same floats.
    """
    t, v = check_series(t, v, "wind series")
    with atomic_path(path) as tmp:
        with open(tmp, "w", newline="\n") as fh:
            fh.write(WIND_CSV_HEADER + "\n")
            np.savetxt(fh, np.column_stack([t, v]), fmt="%.17g", delimiter=",")


def read_wind_csv(path):
    """Read a csv written by ``write_wind_csv``: returns (t, v) float arrays (s, m/s)."""
    path = Path(path)
    with open(path, encoding="utf-8") as fh:
        header = fh.readline().strip()
        if header.replace(" ", "") != WIND_CSV_HEADER:
            raise ValueError(f"{path}: expected the header {WIND_CSV_HEADER!r}, got {header!r}")
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                data = np.loadtxt(fh, delimiter=",", ndmin=2, dtype=float)
        except ValueError as exc:
            raise ValueError(f"{path}: {str(exc).splitlines()[0]}") from None
    if data.size == 0 or data.shape[1] != 2:
        raise ValueError(f"{path}: expected rows of two numbers (time, speed)")
    try:
        return check_series(data[:, 0], data[:, 1], str(path))
    except ValueError as exc:
        raise ValueError(str(exc)) from None
