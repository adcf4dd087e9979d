"""Results of slow pure functions of a few numbers, kept on disk between processes.

Two derived quantities of a model cost more to compute than everything else `gearnet info`
does: the AR wind fit (hundreds of Fourier integrals by QUADPACK, gearnet.physics.wind) and the
Hertz constants of ball bearings (elliptic integrals and a root find, gearnet.physics.rolling_contact).
Both are pure functions of a few numbers, so, as numba does for compiled code, their results are
kept in a cache folder and read back bit for bit by the next process (numpy's .npz, float64).

The key of an entry is the function's name, its arguments (exact: floats in hexadecimal), the source
of the module that defines it, and the numpy and scipy versions: an edit of that module or a new
scipy (a different QUADPACK) computes afresh. The folder is `GEARNET_CACHE_DIR`, else
`$XDG_CACHE_HOME/gearnet`, else `~/.cache/gearnet`; `GEARNET_CACHE_DIR=off` turns the cache off.
A folder that cannot be written, or an entry that cannot be read, only costs the computation.
"""
from __future__ import annotations

import functools
import hashlib
import numbers
import os
import sys
import uuid
from pathlib import Path

ENV = "GEARNET_CACHE_DIR"


def cache_folder() -> Path | None:
    """The cache folder, or None when GEARNET_CACHE_DIR=off."""
    given = os.environ.get(ENV)
    if given:
        return None if given.strip().lower() == "off" else Path(given)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "gearnet"


@functools.lru_cache(maxsize=None)
def _source_digest(module_name: str) -> str:
    import numpy
    import scipy
    h = hashlib.sha256()
    h.update(Path(sys.modules[module_name].__file__).read_bytes())
    h.update(f"numpy {numpy.__version__} scipy {scipy.__version__}".encode())
    return h.hexdigest()


def entry_path(func, args) -> Path | None:
    """Where the result of func(*args) is kept (None: the cache is off)."""
    folder = cache_folder()
    if folder is None:
        return None
    h = hashlib.sha256(_source_digest(func.__module__).encode())
    h.update(f"{func.__qualname__}({', '.join(map(_exact, args))})".encode())
    return folder / f"{func.__name__.strip('_')}-{h.hexdigest()[:32]}.npz"


def _exact(x) -> str:
    """An argument as text: None, an integer, or a float's exact hexadecimal form (a numpy float
    and a Python float of one value are one key)."""
    if x is None:
        return "None"
    if isinstance(x, numbers.Integral) and not isinstance(x, bool):
        return str(int(x))
    return float(x).hex()


def on_disk(func):
    """Decorator: func(*args) -> tuple of float64 arrays and floats, read from the cache folder when
    it holds the result, else computed and stored. Arguments must be positional numbers or None.
    Arrays come back read-only (a result is shared, as through functools.lru_cache)."""
    @functools.wraps(func)
    def cached(*args):
        path = entry_path(func, args)
        if path is not None:
            found = _read(path)
            if found is not None:
                return found
        result = func(*args)
        if path is not None:
            _write(path, result)
        return result
    cached.uncached = func
    return cached


def _read(path: Path):
    import numpy as np
    try:
        with np.load(path, allow_pickle=False) as z:
            n = int(z["n"])
            parts = []
            for i in range(n):
                a = z[f"v{i}"]
                if z[f"k{i}"] == 0:
                    parts.append(float(a))
                else:
                    a.setflags(write=False)
                    parts.append(a)
        return tuple(parts)
    except (OSError, KeyError, ValueError, EOFError):  # absent, partial or of another layout
        return None


def _write(path: Path, result) -> None:
    import numpy as np
    arrays = {"n": np.array(len(result))}
    for i, v in enumerate(result):
        scalar = not isinstance(v, np.ndarray)
        arrays[f"v{i}"] = np.asarray(v, dtype=np.float64)
        arrays[f"k{i}"] = np.array(0 if scalar else 1)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(f".{path.stem}.{os.getpid()}.{uuid.uuid4().hex[:12]}.tmp.npz")  # whole or not at all
        try:
            np.savez(tmp, **arrays)
            os.replace(tmp, path)
        finally:
            tmp.unlink(missing_ok=True)
    except OSError:  # a read-only or full disk: the next process computes again
        pass
