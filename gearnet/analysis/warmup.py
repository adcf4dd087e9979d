"""Compile ahead what a run compiles on first use (`gearnet warmup`).

numba compiles each kernel when it is first called with new argument types and caches the machine
code (gearnet/kernel/__pycache__, or NUMBA_CACHE_DIR); the types are the same for every model (the
flat arrays of gearnet.kernel.schema), so warming up one model serves all. Which post-pass kernels
a model calls depends on its connector types, hence `warm_up` per model. `compile_timings` lists
what numba really compiled (its "numba:compile" event, raised on a cache miss only), so a warm
cache lists nothing.
"""
from __future__ import annotations

import time
from contextlib import contextmanager

import numpy as np

from ..run_settings import resolve_run_settings, warm_up_runs


@contextmanager
def compile_timings():
    """While inside: a list that gets (kernel, seconds) for each compile numba does, in the order
    they finish; a kernel compiled within another's compile (a callee) counts in the outer one."""
    from numba.core import event

    done, started = [], []

    class Timer(event.Listener):
        def on_start(self, ev):
            started.append(time.perf_counter())

        def on_end(self, ev):
            begun = started.pop()
            if not started:
                f = ev.data["dispatcher"].py_func
                done.append((f"{f.__module__}.{f.__qualname__}", time.perf_counter() - begun))

    listener = Timer()
    event.register("numba:compile", listener)
    try:
        yield done
    finally:
        event.unregister("numba:compile", listener)


def warm_up(model) -> None:
    """Compile (or load from the cache) what runs of `model` use: the static solve, a 10-sample run
    of each compiled loop with its post-pass (gearnet.run_settings.WARM_UP), the right-hand side
    the scipy methods call, and the rainflow counting (warm_rainflow)."""
    from ..kernel.rhs import state_derivative
    model.static()
    for method, given in warm_up_runs().items():
        model.simulate(settings=resolve_run_settings(None, {**given, "method": method}))
    y = model.initial_state()
    state_derivative(0.0, y, model.compiled.kernel, np.empty_like(y))
    warm_rainflow()


def warm_rainflow() -> None:
    """The turning points and the streamed counting of a recording's fatigue loads, and the
    four-point counting of the residue rule "repeated" (gearnet.physics.rainflow)."""
    from ..physics.rainflow import StreamingRainflow, TurningPoints, rainflow_of_reversals
    points = TurningPoints().add(np.sin(np.linspace(0.0, 20.0, 200)))
    StreamingRainflow([3.0]).add(points)
    rainflow_of_reversals(points, "repeated")
