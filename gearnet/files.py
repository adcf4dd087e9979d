"""Atomic file writes: every output appears whole at its path or not at all.

The data go to a uniquely named temporary file in the destination folder (so that two writers
of one path never share a temporary), which replaces the target once complete (os.replace is
atomic on one file system). On any exception, KeyboardInterrupt included, the temporary file is
removed and an older file at the target survives intact.
"""
from __future__ import annotations

import os
import uuid
from contextlib import contextmanager
from pathlib import Path

TMP_TAG = ".tmp"


def temporary_path(path) -> Path:
    """A fresh hidden temporary path beside `path`, ending in the same suffix (numpy's savez
    appends `.npz` to a name without it)."""
    path = Path(path)
    return path.with_name(f".{path.name}.{uuid.uuid4().hex[:12]}{TMP_TAG}{path.suffix}")


@contextmanager
def atomic_path(path):
    """Yield a temporary path to write; on success it replaces `path`, on failure it is removed.

        with atomic_path("run.npz") as tmp:
            np.savez(tmp, ...)
    """
    path = Path(path)
    tmp = temporary_path(path)
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise

