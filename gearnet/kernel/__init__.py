"""The compiled kernel: array schema, right-hand side and its blocks, RK4 loop (numba, cache=True).

numba keys each cached function on its own source file only, so a cached function that inlines
code from another kernel file would go stale when that file changes. The kernel's cache is
therefore dropped whenever any kernel source (gearnet.kernel.batch's too) differs from the one it
was compiled from: in __pycache__, and in NUMBA_CACHE_DIR when that is set (numba then caches
there instead).
"""
from __future__ import annotations

import hashlib
import os
from pathlib import Path

_HERE = Path(__file__).resolve().parent
_SOURCES = sorted(p.relative_to(_HERE).as_posix() for p in [*_HERE.glob("*.py"), *_HERE.glob("batch/*.py")])


def _cache_folders(source_folder: Path) -> list:
    """Where numba caches the functions of the modules in source_folder: its __pycache__, or the
    folder numba names in NUMBA_CACHE_DIR (numba.core.caching's get_suitable_cache_subpath:
    name_sha1(folder path))."""
    user = os.environ.get("NUMBA_CACHE_DIR")
    if not user:
        return [source_folder / "__pycache__"]
    folder = os.path.abspath(str(source_folder))
    named = f"{os.path.basename(folder)}_{hashlib.sha1(folder.encode()).hexdigest()}"
    return [source_folder / "__pycache__", Path(user) / named]


def _drop_stale_cache() -> None:
    digest = hashlib.sha256(b"".join(name.encode() + (_HERE / name).read_bytes() for name in _SOURCES)).hexdigest()
    for cache in _cache_folders(_HERE) + _cache_folders(_HERE / "batch"):
        stamp = cache / "gearnet_kernel.sha256"
        try:
            if stamp.is_file() and stamp.read_text() == digest:
                continue
            for f in list(cache.glob("*.nbi")) + list(cache.glob("*.nbc")):
                f.unlink(missing_ok=True)
            cache.mkdir(parents=True, exist_ok=True)
            stamp.write_text(digest)
        except OSError:  # a read-only install: numba falls back to its user cache dir
            pass


_drop_stale_cache()
