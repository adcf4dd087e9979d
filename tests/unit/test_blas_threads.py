"""gearnet.blas_threads: what must not depend on the machine's core count does not. The AR wind's
stationary start is a Cholesky factor (768 x 768 at dt = 0.1 s) that OpenBLAS computes on its threads;
on two threads its last bits differ from one thread's (measured: 2e-14), and a sweep's Dask workers
run on one (distributed's OPENBLAS_NUM_THREADS=1), so the factor is computed on one thread always."""
from __future__ import annotations

import numpy as np
import scipy.linalg  # noqa: F401 - scipy's BLAS loaded before the counts below (the wind's fit may load it)
from threadpoolctl import threadpool_info, threadpool_limits

from gearnet.physics import wind


def blas_threads() -> list:
    return [p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"]


def test_the_wind_is_bit_equal_whatever_the_callers_blas_thread_count():
    before = blas_threads()
    series = []
    for threads in (1, 2, 4):
        wind._stationary_factor.cache_clear()  # computed again under this thread count
        with threadpool_limits(threads, user_api="blas"):
            series.append(wind.generate_wind(11.0, 60.0, 0.1, "B", hub_height=90.0, seed=3)[1])
            assert blas_threads() == [threads] * len(before)  # the limit is lifted to the caller's after
    wind._stationary_factor.cache_clear()
    assert all(np.array_equal(series[0], s) for s in series[1:])
    assert blas_threads() == before
