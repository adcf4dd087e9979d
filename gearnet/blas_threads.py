"""BLAS (OpenBLAS, through threadpoolctl) on one thread while inside `one_blas_thread()`.

Two uses. While a run streams: the post-pass's products of the states with the connectors' rows
are small, and OpenBLAS's threads would spin on the integrating core (measured, 1 s of the bundled
gearbox's post-pass: 0.09 s of wall and CPU on one thread, 0.09-0.12 s of wall and 0.17-0.23 s of
CPU on two). And where a result must not depend on the machine's core count: a factor computed on
several threads differs in its last bits from the same on one (the AR wind's stationary start,
gearnet.physics.wind), and a sweep's Dask workers run with one (distributed's pre-spawn
OPENBLAS_NUM_THREADS=1), so a case would differ from its `gearnet run`.

The limit is the process's: concurrent users (the lanes of a batch, on threads) share it, set by
the first and lifted by the last.
"""
from __future__ import annotations

import threading
from contextlib import contextmanager

_BLAS = {"users": 0, "limits": None}
_BLAS_LOCK = threading.Lock()


@contextmanager
def one_blas_thread():
    from threadpoolctl import threadpool_limits  # 4 ms; not at start-up
    with _BLAS_LOCK:
        if _BLAS["users"] == 0:
            _BLAS["limits"] = threadpool_limits(1, user_api="blas")
        _BLAS["users"] += 1
    try:
        yield
    finally:
        with _BLAS_LOCK:
            _BLAS["users"] -= 1
            if _BLAS["users"] == 0:
                _BLAS["limits"].restore_original_limits()
                _BLAS["limits"] = None
