"""A second process that compiles the post-pass kernels while a cold run compiles its own loop.

A first run compiles, one after the other on one core: the right-hand side at the load's static
solve, the integration loop, then the post-pass kernels (the rolling bearings' and the meshes'
channels) and the rainflow counting. The post-pass kernels need no static solve and no loop,
only the compiled model's arrays, so on the first compile of a run (gearnet.cli.stages) this
module starts `python -m gearnet.analysis.compile_helper FILE [--set ...]`, which lowers the model,
calls each connector group's post-pass on two samples of a zero state and counts a short
rainflow, so numba compiles and caches them on the other core, while the run compiles its
right-hand side (by far the longest compile). The run waits for the helper before it compiles its
loop (`wait`, in gearnet.cli.stages.compile_kernels), then loads the post-pass kernels from
numba's cache.

The helper changes nothing the run computes or prints: the kernels and their cache are numba's;
a helper that fails, or is not done within WAIT_SECONDS, costs only the time (the run then
compiles what it lacks itself). It ends with the run that started it.
"""
from __future__ import annotations

import atexit
import os
import subprocess
import sys

WAIT_SECONDS = 300.0
_helper: subprocess.Popen | None = None


def start(source, overrides=()) -> None:
    """Start the helper for the assembly at `source` (a path or bundled name) once per process."""
    global _helper
    if _helper is not None or os.environ.get("GEARNET_COMPILE_HELPER", "") == "off":
        return
    args = [sys.executable, "-m", __name__, str(source)]
    for o in overrides or ():
        args += ["--set", o]
    try:
        _helper = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                   stderr=subprocess.DEVNULL)
    except OSError:  # no process to spare: the run compiles everything itself
        return
    atexit.register(_stop)


def wait() -> None:
    """Wait for a running helper (nothing without one)."""
    global _helper
    if _helper is None or _helper.returncode is not None:
        return
    try:
        _helper.wait(WAIT_SECONDS)
    except subprocess.TimeoutExpired:
        _stop()


def _stop() -> None:
    if _helper is not None and _helper.poll() is None:
        _helper.kill()
        _helper.wait()


def warm_post_pass(source, overrides=()) -> None:
    """Compile (or load from numba's cache) the post-pass kernels of `source`'s connector types
    and the rainflow counting, without a static solve."""
    import numpy as np

    from ..analysis.warmup import warm_rainflow
    from ..assembly.graph import validate
    from ..assembly.kinematics import nominal_speeds
    from ..assembly.lower import lower
    from ..assembly.parse import load_spec
    from ..errors import SpecErrors
    from ..layout import Layout
    errors: list = []
    spec = load_spec(source, errors=errors, overrides=list(overrides))
    validate(spec, errors)
    if errors:
        raise SpecErrors(errors)
    layout = Layout(spec.bodies, nominal_speeds(spec))
    choices = {n: c.initial_choice(spec.bodies) for n, c in spec.connectors.items()}
    cm = lower(spec, layout, {n: v for n, v in choices.items() if v is not None})
    times = np.zeros(2)
    Y = np.zeros((2, 2 * len(cm.dof_names)))
    for group in cm.groups.values():
        group.cls.post_pass(cm, group, times, Y)
    warm_rainflow()


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    source, overrides = argv[0], argv[2::2]
    warm_post_pass(source, overrides)
    return 0


if __name__ == "__main__":
    sys.exit(main())
