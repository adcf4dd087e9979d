"""The compiled kernel: array schema, right-hand side and its blocks, RK4 loop (numba, cache=True).

numba keys each cached function on its own source file only, so a cached function that inlines
code from another kernel file would go stale when that file changes. The kernel's cache is
therefore dropped whenever any kernel source (gearnet.kernel.batch's too) differs from the one it
was compiled from.
"""
from __future__ import annotations

import hashlib
from pathlib import Path

_HERE = Path(__file__).resolve().parent
_SOURCES = sorted(p.relative_to(_HERE).as_posix() for p in [*_HERE.glob("*.py"), *_HERE.glob("batch/*.py")])


def _drop_stale_cache() -> None:
    digest = hashlib.sha256(b"".join(name.encode() + (_HERE / name).read_bytes() for name in _SOURCES)).hexdigest()
    cache = _HERE / "__pycache__"
    stamp = cache / "gearnet_kernel.sha256"
    try:
        if stamp.is_file() and stamp.read_text() == digest:
            return
        for pattern in ("__pycache__/*.nb[ic]", "batch/__pycache__/*.nb[ic]"):
            for f in _HERE.glob(pattern):
                f.unlink(missing_ok=True)
        cache.mkdir(exist_ok=True)
        stamp.write_text(digest)
    except OSError:  # a read-only install: numba falls back to its user cache dir
        pass


_drop_stale_cache()
